"""VTU / XDMF export of temperature, displacement and stress for ParaView.

The only module of :mod:`planetherm.fem` that imports meshio (file I/O is
kept out of the numerical core).  Fields are written at the mesh vertices:
temperature ``T`` [K], displacement ``u`` [m] (3 components, z = 0 for a
plane solution) and the vertex-averaged stresses ``sigma_xx``, ``sigma_yy``,
``sigma_xy``, ``sigma_zz`` (3D: also ``sigma_yz``, ``sigma_xz``),
``von_mises`` [Pa] (see :meth:`ThermoelasticSolution.nodal_stress`).
Triangles for plane meshes, tetrahedra for 3D ones.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["to_meshio", "write_vtu", "write_xdmf"]


def to_meshio(heat=None, elastic=None, point_data=None):
    """Build a ``meshio.Mesh`` from a heat and/or thermoelastic solution."""
    import meshio

    if heat is None and elastic is None:
        raise ValueError("give heat=HeatSolution and/or elastic=ThermoelasticSolution")
    mesh = (heat or elastic).mesh
    if heat is not None and elastic is not None and (
            heat.mesh.p.shape != elastic.mesh.p.shape or not np.array_equal(heat.mesh.p, elastic.mesh.p)):
        raise ValueError("heat and elastic solutions live on different meshes")
    nv = mesh.nvertices  # MeshTri2 stores vertices first, then edge nodes
    dim = mesh.dim()
    points = (mesh.p[:, :nv] if dim == 3 else np.vstack([mesh.p[:, :nv], np.zeros((1, nv))])).T
    data = {}
    if heat is not None:
        data["T"] = heat.nodal_temperature
    if elastic is not None:
        u = elastic.nodal_displacement
        data["u"] = (u if dim == 3 else np.vstack([u, np.zeros((1, u.shape[1]))])).T
        for name, value in elastic.nodal_stress().items():
            data[name if name == "von_mises" else "sigma_" + name[1:]] = value
    for name, value in (point_data or {}).items():
        value = np.asarray(value)
        if value.shape[0] != mesh.nvertices:
            raise ValueError(f"point_data[{name!r}] has {value.shape[0]} rows; "
                             f"expected {mesh.nvertices} (vertices)")
        data[name] = value
    cell = "tetra" if dim == 3 else "triangle"
    return meshio.Mesh(points, [(cell, mesh.t.T.astype(np.int64))], point_data=data)


def write_vtu(path, heat=None, elastic=None, point_data=None) -> Path:
    """Write a VTU file (XML unstructured grid) and return its path."""
    import meshio

    path = Path(path)
    meshio.write(path, to_meshio(heat, elastic, point_data), file_format="vtu")
    return path


def write_xdmf(path, heat=None, elastic=None, point_data=None) -> Path:
    """Write an XDMF file (HDF5 heavy data if h5py is installed, else inline XML)."""
    import meshio

    try:
        import h5py  # noqa: F401
        data_format = "HDF"
    except ImportError:
        data_format = "XML"
    path = Path(path)
    meshio.xdmf.write(path, to_meshio(heat, elastic, point_data), data_format=data_format)
    return path
