"""planetherm.fem -- plane and 3D finite-element heat conduction and thermoelasticity
on scikit-fem meshes with named boundaries (triangles, or tetrahedra such as the
extruded gears of :mod:`planetherm.geometry.mesh3d`).

The package knows nothing of gears: it takes an ``skfem`` triangular mesh
(``mesh.boundaries``: name -> facet indices), coefficients and boundary data.

Front doors
-----------
solve_heat(mesh, conductivity, bcs, end_faces=None, order=1, ...) -> HeatSolution
solve_thermoelastic(mesh, temperature, material, fixed=(), plane="stress", t_ref=None, ...)
    -> ThermoelasticSolution
Periodicity(angle_rad, source, image): solve on one sector of a cyclically symmetric body
    (``periodicity=`` of both solvers, plane and 3D; fields then evaluate anywhere on the whole
    body)
sample_along(field, points), profile_along(field, points, ...) -> Profile
write_vtu(path, heat=None, elastic=None), write_xdmf(...)  (meshio, imported lazily)
"""
from .boundary import Convection, EndFaces, FixedDisplacement, FixedTemperature, HeatFlux
from .heat import HeatBalance, HeatSolution, solve_heat
from .material import ElasticMaterial
from .periodic import Periodicity
from .sampling import Profile, line_points, profile_along, sample_along
from .solvers import DIRECT_MAX_DOFS, SolverError, SolverReport, solve_linear
from .thermoelastic import ThermoelasticSolution, solve_thermoelastic
from .thermoelastic3d import RadialSupport, ThermoelasticSolution3D, solve_thermoelastic_3d


def write_vtu(path, heat=None, elastic=None, **kwargs):
    """Write T, u and stress to a VTU file; see :func:`planetherm.fem.export.write_vtu`."""
    from .export import write_vtu as _write
    return _write(path, heat=heat, elastic=elastic, **kwargs)


def write_xdmf(path, heat=None, elastic=None, **kwargs):
    """Write T, u and stress to an XDMF file; see :func:`planetherm.fem.export.write_xdmf`."""
    from .export import write_xdmf as _write
    return _write(path, heat=heat, elastic=elastic, **kwargs)


__all__ = [
    "solve_heat", "HeatSolution", "HeatBalance",
    "HeatFlux", "Convection", "FixedTemperature", "EndFaces", "FixedDisplacement",
    "solve_thermoelastic", "ThermoelasticSolution", "ElasticMaterial", "Periodicity",
    "solve_thermoelastic_3d", "ThermoelasticSolution3D", "RadialSupport",
    "solve_linear", "SolverError", "SolverReport", "DIRECT_MAX_DOFS",
    "sample_along", "profile_along", "line_points", "Profile",
    "write_vtu", "write_xdmf",
]
