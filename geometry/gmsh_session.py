"""The gmsh plumbing shared by the plane gear meshes: the session, the element-size fields and
reading the mesh back.

gmsh runs headless (General.Terminal = 0), only from the main thread (it is not thread-safe), and
is finalized on every path when this module initialised it. Geometry is handed to gmsh in
millimetres (its default tolerances are absolute) and nodes come back in metres.

Element sizes (gmsh reference manual, "Specifying mesh element sizes": Distance + Threshold fields,
their Min as the background mesh): ``near`` within ``dist_min`` of the tooth outline, growing
linearly to ``far`` at ``dist_max``; ``circle`` on the bore / rim circle, growing to ``far`` over ten
of its own sizes.
"""
from __future__ import annotations

from contextlib import contextmanager
import threading

import numpy as np

__all__ = ["MM", "gmsh_model", "generate_sized", "read_nodes", "elements"]

MM = 1.0e3  # gmsh works in millimetres


@contextmanager
def gmsh_model(model_name: str):
    """Yield the ``gmsh`` module with a fresh model ``model_name``; clean up on every path."""
    if threading.current_thread() is not threading.main_thread():
        raise RuntimeError("gear_mesh must be called from the main thread (gmsh is not thread-safe)")
    import gmsh

    owns = not gmsh.isInitialized()
    if owns:
        gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add(model_name)
        yield gmsh
    finally:
        if owns:
            gmsh.finalize()
        else:
            gmsh.model.remove()


def generate_sized(gmsh, sizes, outline_curves, circle_curves, circle_sampling: int) -> None:
    """Set the size fields of :class:`~planetherm.geometry.mesh.MeshSizes` (m) and mesh in 2D.

    ``circle_sampling`` is the number of sample points of the circle's Distance field.
    """
    field = gmsh.model.mesh.field
    dist = field.add("Distance")
    field.setNumbers(dist, "CurvesList", outline_curves)
    field.setNumber(dist, "Sampling", 40)
    thr = field.add("Threshold")
    field.setNumber(thr, "InField", dist)
    field.setNumber(thr, "SizeMin", sizes.near_m * MM)
    field.setNumber(thr, "SizeMax", sizes.far_m * MM)
    field.setNumber(thr, "DistMin", sizes.dist_min_m * MM)
    field.setNumber(thr, "DistMax", sizes.dist_max_m * MM)
    cdist = field.add("Distance")
    field.setNumbers(cdist, "CurvesList", circle_curves)
    field.setNumber(cdist, "Sampling", circle_sampling)
    cthr = field.add("Threshold")
    field.setNumber(cthr, "InField", cdist)
    field.setNumber(cthr, "SizeMin", sizes.circle_m * MM)
    field.setNumber(cthr, "SizeMax", sizes.far_m * MM)
    field.setNumber(cthr, "DistMin", 0.0)
    field.setNumber(cthr, "DistMax", 10 * sizes.circle_m * MM)
    both = field.add("Min")
    field.setNumbers(both, "FieldsList", [thr, cthr])
    field.setAsBackgroundMesh(both)
    # sizes come from the background field alone (not from points, boundaries or curvature)
    for opt, val in (("Mesh.MeshSizeExtendFromBoundary", 0), ("Mesh.MeshSizeFromPoints", 0),
                     ("Mesh.MeshSizeFromCurvature", 0), ("Mesh.Algorithm", 6),
                     ("Mesh.ElementOrder", 1)):
        gmsh.option.setNumber(opt, val)
    gmsh.model.mesh.generate(2)


def read_nodes(gmsh):
    """(nodes (2, n) in m, lookup from gmsh node tag to column index)."""
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    lookup = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
    lookup[node_tags.astype(np.int64)] = np.arange(node_tags.size)
    return coords.reshape(-1, 3)[:, :2].T / MM, lookup


def elements(gmsh, dim, tag, gmsh_type, n_nodes, lookup):
    """(n, n_nodes) node indices of the elements of type ``gmsh_type`` on entity (dim, tag)."""
    types, _, nodes = gmsh.model.mesh.getElements(dim, tag)
    out = [np.asarray(n, dtype=np.int64).reshape(-1, n_nodes) for ty, n in zip(types, nodes)
           if ty == gmsh_type]
    if not out:
        raise RuntimeError(f"gmsh produced no elements of type {gmsh_type} on entity ({dim}, {tag})")
    return lookup[np.vstack(out)]
