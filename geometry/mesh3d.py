"""3D gear meshes: the plane gmsh mesh extruded over the face width into tetrahedra.

The plane triangle mesh (:func:`planetherm.geometry.mesh.gear_mesh`) is copied to the layer planes
z_0 = 0 < z_1 < … < z_L = b and every triangle × layer prism is split into three tetrahedra.
The split follows the global node numbering (each quadrilateral side of a prism is cut along the
diagonal from the lower-numbered bottom node to the higher-numbered top node), so the two prisms
that share a side cut it the same way and the mesh is conforming without any search (the
"sorted-vertex" prism subdivision; Dompierre, Labbé, Vallet & Camarero, *How to subdivide pyramids,
prisms and hexaedra into tetrahedra*, IMR 1999, §3).

Layer planes, graded toward the end faces where the end-face convection makes the axial gradient
steepest (a cosine / Chebyshev spacing blended with the uniform one)::

    z_k = b [ (1 - g) k/L + g (1 - cos(pi k / L)) / 2 ],   k = 0..L,  0 <= g <= 1.

Boundary names: every plane boundary (``drive_flank_3``, ``tip``, ``outer``, …) names the side
faces swept by its edges; ``end_face_0`` (z = 0) and ``end_face_1`` (z = b) are added.
Node numbering: node ``i`` of the plane mesh on layer ``k`` is node ``i + k·n_plane``.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from planetherm.errors import InputError

__all__ = ["extrude", "layer_positions", "gear_mesh_3d", "END_FACES"]

END_FACES = ("end_face_0", "end_face_1")


def layer_positions(face_width_m: float, layers: int, grading: float = 1.0) -> np.ndarray:
    """Axial positions z_0..z_L (m) of the layer planes (module notes)."""
    if isinstance(face_width_m, bool) or not (isinstance(face_width_m, numbers.Real)
                                              and math.isfinite(face_width_m) and face_width_m > 0):
        raise InputError("face_width_m", face_width_m, "a finite number > 0 (m)")
    if isinstance(layers, bool) or not isinstance(layers, numbers.Integral) or not 1 <= layers <= 1000:
        raise InputError("layers", layers, "an integer from 1 to 1000")
    if isinstance(grading, bool) or not (isinstance(grading, numbers.Real) and 0 <= grading <= 1):
        raise InputError("grading", grading, "a number from 0 (uniform) to 1 (cosine)")
    s = np.arange(layers + 1) / layers
    z = face_width_m * ((1 - grading) * s + grading * 0.5 * (1 - np.cos(np.pi * s)))
    z[0], z[-1] = 0.0, face_width_m
    return z


def _facet_lookup(mesh):
    """Map sorted node triples to facet indices of a skfem tetrahedral mesh."""
    facets = np.sort(mesh.facets.astype(np.int64), axis=0)
    n = np.int64(mesh.p.shape[1])
    if n > 2_000_000:  # n^3 must fit in int64
        raise InputError("mesh nodes", int(n), "at most 2e6 for the 3D facet lookup")
    keys = (facets[0] * n + facets[1]) * n + facets[2]
    order = np.argsort(keys)
    skeys = keys[order]

    def find(tri):
        tri = np.sort(np.asarray(tri, dtype=np.int64), axis=0)
        k = (tri[0] * n + tri[1]) * n + tri[2]
        pos = np.minimum(np.searchsorted(skeys, k), skeys.size - 1)
        if np.any(skeys[pos] != k):
            raise RuntimeError("an extruded boundary triangle is not a facet of the mesh")
        return np.sort(order[pos])

    return find


def extrude(mesh2d, face_width_m: float, layers: int = 6, grading: float = 1.0):
    """Extrude a named-boundary triangle mesh over ``face_width_m`` into a tetrahedral mesh.

    Parameters
    ----------
    mesh2d : skfem.MeshTri
        Plane mesh (m) with ``boundaries`` (name → facet indices).
    face_width_m : float
        Extrusion length b (m) along +z.
    layers : int
        Number of layers L (3 tetrahedra per triangle and layer).
    grading : float
        0 uniform layers, 1 cosine spacing toward both end faces (module notes).

    Returns
    -------
    skfem.MeshTet
        Nodes (3, n_plane·(L+1)) in m; boundaries: the plane names on the side faces plus
        ``end_face_0`` and ``end_face_1``.
    """
    from skfem import MeshTet

    z = layer_positions(face_width_m, layers, grading)
    p2, t2 = np.asarray(mesh2d.p, dtype=float), np.sort(np.asarray(mesh2d.t, dtype=np.int64), axis=0)
    n2 = p2.shape[1]
    p = np.vstack([np.tile(p2, layers + 1), np.repeat(z, n2)[None, :]])
    a, b, c = t2  # sorted: a < b < c
    tets = []
    for k in range(layers):
        lo, hi = k * n2, (k + 1) * n2
        tets += [np.vstack([a + lo, b + lo, c + lo, c + hi]),
                 np.vstack([a + lo, b + lo, b + hi, c + hi]),
                 np.vstack([a + lo, a + hi, b + hi, c + hi])]
    t = np.hstack(tets)
    x = p[:, t]
    vol = np.einsum("ij,ij->j", np.cross((x[:, 1] - x[:, 0]).T, (x[:, 2] - x[:, 0]).T).T,
                    x[:, 3] - x[:, 0])
    neg = vol < 0
    t[[1, 2]] = np.where(neg, t[[2, 1]], t[[1, 2]])
    mesh = MeshTet(np.ascontiguousarray(p), np.ascontiguousarray(t))

    find = _facet_lookup(mesh)
    boundaries = {}
    for name, facets in (mesh2d.boundaries or {}).items():
        e = np.sort(mesh2d.facets[:, facets].astype(np.int64), axis=0)  # i < j
        i, j = e
        side = []
        for k in range(layers):
            lo, hi = k * n2, (k + 1) * n2
            # the quad (i, j, j', i') is cut along i-j' (module notes)
            side += [np.vstack([i + lo, j + lo, j + hi]), np.vstack([i + lo, i + hi, j + hi])]
        boundaries[name] = find(np.hstack(side))
    boundaries[END_FACES[0]] = find(t2)
    boundaries[END_FACES[1]] = find(t2 + layers * n2)
    named = np.unique(np.concatenate(list(boundaries.values())))
    if not np.array_equal(named, np.sort(mesh.boundary_facets())):
        raise RuntimeError("named boundaries do not cover the 3D mesh boundary")
    return mesh.with_boundaries(boundaries)


def gear_mesh_3d(gearset, gear: str, size_factor: float = 1.0, layers: int = 6,
                 sector: bool = False, *, grading: float = 1.0, **plane_options):
    """Tetrahedral mesh of one gear over its face width (module notes).

    Parameters
    ----------
    gearset : GearSet
    gear : {"sun", "planet", "ring"}
    size_factor : float
        Plane element size factor (see :func:`planetherm.geometry.mesh.gear_mesh`).
    layers : int
        Layers over the face width ``gearset.face_width_m``.
    sector : bool
        One tooth pitch with cyclic symmetry. Not available yet: the plane sector meshes exist
        (``gear_mesh(..., sector=True)``) but the FE periodicity is plane only (raises
        ``InputError``).
    grading : float
        Layer grading toward the end faces (0 uniform … 1 cosine).
    **plane_options
        Passed to :func:`~planetherm.geometry.mesh.gear_mesh`.

    Returns
    -------
    skfem.MeshTet
        Nodes in m, gear frame (tooth 0 on +x, axis along z from 0 to b).
    """
    if sector:
        raise InputError("sector", sector, "False (3D sector models need a 3D cyclic "
                         "periodicity, not yet available)")
    from .mesh import gear_mesh

    plane = gear_mesh(gearset, gear, size_factor, **plane_options)
    return extrude(plane, gearset.face_width_m, layers, grading)
