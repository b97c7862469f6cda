"""Gear geometry: the gear set, involute maths, planetary layout, checks (and gmsh meshes).

Pure numpy except :mod:`planetherm.geometry.mesh` and :mod:`planetherm.geometry.mesh_sector`, the
only modules that import gmsh.
"""
from .gearset import GEARS, GearSet
from .involute import (MESHES, GearRadii, MeshGeometry, base_tooth_thickness, gear_radii, inv,
                       inv_inverse, mesh_geometry, operating_pressure_angle, tooth_thickness)
from .planetary import MeshPhasing, carrier_radius_m, mesh_phasing, planet_angles_rad, speed_ratio
from .checks import Check, check_gearset, geometry_checks
from .profile import GearOutline, HalfTooth, ToothOutline, gear_outline, half_tooth

__all__ = [
    "GEARS", "GearSet", "MESHES", "GearRadii", "MeshGeometry", "base_tooth_thickness", "gear_radii",
    "inv", "inv_inverse", "mesh_geometry", "operating_pressure_angle", "tooth_thickness",
    "MeshPhasing", "carrier_radius_m", "mesh_phasing", "planet_angles_rad", "speed_ratio",
    "Check", "check_gearset", "geometry_checks", "GearOutline", "HalfTooth", "ToothOutline",
    "gear_outline", "half_tooth", "gear_mesh", "mesh_quality", "MeshQuality", "write_mesh", "read_mesh",
    "gear_mesh_3d", "extrude",
]


def __getattr__(name):
    # gmsh is imported only when a mesh is asked for
    if name in ("gear_mesh", "mesh_quality", "MeshQuality"):
        from . import mesh

        return getattr(mesh, name)
    if name in ("gear_mesh_3d", "extrude"):
        from . import mesh3d

        return getattr(mesh3d, name)
    if name in ("write_mesh", "read_mesh"):
        from . import mesh_io

        return getattr(mesh_io, name)
    raise AttributeError(name)
