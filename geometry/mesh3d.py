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

Sectors (cyclic symmetry). The plane sector's cuts ``cut_start`` and ``cut_end`` sweep the side
faces of the same names; their nodes match under the rotation 2π/z about the z axis layer by
layer. For the quadrilaterals of the two cuts to be split alike (so that the P1 and P2 traces,
not only the nodes, match under the rotation) the diagonals are chosen by a *rank* of the plane
nodes instead of their numbers (:func:`cyclic_rank`): every node takes the rank of the node of
the wedge −π/z ≤ θ < π/z it is a rotated copy of (a ``cut_end`` node that of its ``cut_start``
node), and those wedge nodes are ranked by their coordinates (x, then y). Any per-node rank gives
a conforming mesh (the rule only needs the same order on both sides of every interior edge);
equal ranks on an edge (a node and its own image, e.g. the chord of a short bore arc) are ordered
by polar angle, the source clockwise of its image, which both triangles of the edge agree on
(the sector angle is below π). A whole gear built from the rotated sector
(:mod:`.mesh_merge`) gets the same ranks on every copy, so that the 3D whole gear is the 3D
sector rotated z times, tetrahedron for tetrahedron, and the sector model reproduces it to
round-off.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from planetherm.errors import InputError

__all__ = ["extrude", "layer_positions", "gear_mesh_3d", "cyclic_rank", "END_FACES"]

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


def _by_rank(nodes, rank, p):
    """The columns of ``nodes`` (k, m) reordered by increasing rank; equal ranks (a source node
    and its image, on a boundary edge such as a one-element bore arc) by increasing polar angle
    about the axis relative to the column's centroid (the source lies clockwise of its image),
    which is the same in every rotated copy."""
    x = p[:, nodes]                                       # (2, k, m)
    mid = np.arctan2(x[1].mean(axis=0), x[0].mean(axis=0))
    rel = np.angle(np.exp(1j * (np.arctan2(x[1], x[0]) - mid)))
    order = np.lexsort((rel, rank[nodes]), axis=0)
    return np.take_along_axis(nodes, order, axis=0)


def cyclic_rank(mesh2d, z: int):
    """Ranks of the nodes of a plane mesh that repeats under rotations by 2π/z about the origin
    (one sector −π/z ≤ θ ≤ π/z, or a whole gear built from it): every node takes the rank of its
    class, the node of the wedge −π/z ≤ θ < π/z it is a rotated copy of; the classes are ordered by
    the coordinates of that node (module notes), so a sector and its whole gear get the same ranks.
    Raises ``RuntimeError`` if the mesh is not cyclic."""
    from scipy.spatial import cKDTree

    pitch = 2 * math.pi / z
    x = np.asarray(mesh2d.p, dtype=float)
    scale = float(np.ptp(x, axis=1).max())
    # wedge index, the wedge half-open at +π/z (a node on that cut is the next wedge's)
    k = np.floor((np.arctan2(x[1], x[0]) + 0.5 * pitch) / pitch + 1e-9)
    a = -k * pitch
    back = np.vstack([np.cos(a) * x[0] - np.sin(a) * x[1], np.sin(a) * x[0] + np.cos(a) * x[1]])
    reps = np.flatnonzero(k % z == 0)
    d, j = cKDTree(back[:, reps].T).query(back.T)
    if d.max() > 1e-9 * scale:
        raise RuntimeError(f"the mesh does not repeat under rotations by 2π/{z} (a node "
                           f"{d.max():.2e} m from every node of the first wedge)")
    order = np.lexsort((back[1, reps], back[0, reps]))
    rank_of_rep = np.empty(reps.size, dtype=np.int64)
    rank_of_rep[order] = np.arange(reps.size)
    return rank_of_rep[j]


def extrude(mesh2d, face_width_m: float, layers: int = 6, grading: float = 1.0, rank=None):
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
    rank : ndarray (n_plane,), optional
        Order of the plane nodes that picks the diagonals (module notes); default the node
        numbers. The vertices of every triangle must have different ranks.

    Returns
    -------
    skfem.MeshTet
        Nodes (3, n_plane·(L+1)) in m; boundaries: the plane names on the side faces plus
        ``end_face_0`` and ``end_face_1``.
    """
    from skfem import MeshTet

    z = layer_positions(face_width_m, layers, grading)
    p2 = np.asarray(mesh2d.p, dtype=float)
    n2 = p2.shape[1]
    rank = np.arange(n2) if rank is None else np.asarray(rank)
    if rank.shape != (n2,):
        raise InputError("rank", rank.shape, f"one rank per plane node ({n2},)")
    t2 = _by_rank(np.asarray(mesh2d.t, dtype=np.int64), rank, p2)
    p = np.vstack([np.tile(p2, layers + 1), np.repeat(z, n2)[None, :]])
    a, b, c = t2  # sorted by rank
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
        e = _by_rank(mesh2d.facets[:, facets].astype(np.int64), rank, p2)  # rank i < rank j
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
    """Tetrahedral mesh of one gear, or of one tooth pitch, over its face width (module notes).

    Parameters
    ----------
    gearset : GearSet
    gear : {"sun", "planet", "ring"}
    size_factor : float
        Plane element size factor (see :func:`planetherm.geometry.mesh.gear_mesh`).
    layers : int
        Layers over the face width ``gearset.face_width_m``.
    sector : bool
        One tooth pitch −π/z ≤ θ ≤ π/z: the plane sector extruded, with the side faces
        ``cut_start`` and ``cut_end`` whose nodes (and triangles) match under the rotation 2π/z
        about the z axis (solve it with ``fem.Periodicity(2π/z, "cut_start", "cut_end")``).
        False: the whole gear, the 3D sector rotated z times (module notes).
    grading : float
        Layer grading toward the end faces (0 uniform … 1 cosine).
    **plane_options
        Passed to :func:`~planetherm.geometry.mesh.gear_mesh`.

    Returns
    -------
    skfem.MeshTet
        Nodes in m, gear frame (tooth 0 on +x, axis along z from 0 to b).
    """
    if not isinstance(sector, (bool, np.bool_)):
        raise InputError("sector", sector, "True or False")
    from .mesh import gear_mesh

    if plane_options.get("from_sector", True) is False:
        if sector:
            raise InputError("from_sector", False, "True for a sector")
        return extrude(gear_mesh(gearset, gear, size_factor, **plane_options), gearset.face_width_m,
                       layers, grading)
    plane = gear_mesh(gearset, gear, size_factor, sector=sector, **plane_options)
    return extrude(plane, gearset.face_width_m, layers, grading,
                   rank=cyclic_rank(plane, gearset.teeth(gear)))
