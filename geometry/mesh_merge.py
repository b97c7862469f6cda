"""Sector meshes as skfem meshes, and whole gears by rotating and merging the sector (numpy).

A whole gear of z teeth is z copies of the one-pitch sector of :mod:`.mesh_sector`, copy k
rotated by 2πk/z. The ``cut_start`` nodes of copy k are the ``cut_end`` nodes of copy k − 1
(the sector's periodic node pairs), so they are not duplicated: the merged mesh has
z·(n − n_cut) nodes, numbered copy by copy, and copy k's nodes are the rotated sector nodes
(bit-for-bit the same arithmetic for every node of a copy). Tooth k's boundaries are copy k's
flanks and tip; ``root_k`` (the space between teeth k and k + 1) is copy k's ``root_end`` half
and copy k + 1's ``root_start`` half.
"""
from __future__ import annotations

import math

import numpy as np

from .profile import PIECES

__all__ = ["compact", "sector_to_skfem", "merge_sectors", "set_connectivity"]


def set_connectivity(mesh, like=None):
    """Give a triangle mesh skfem's facet connectivity (``facets``, ``t2f``, ``f2t``), built
    from 1D integer keys instead of skfem's row-wise ``np.unique(axis=1)``.

    The arrays are identical to what skfem 12 builds lazily (``Mesh.build_entities`` and
    ``Mesh.build_inverse``: facets = the lexicographically sorted unique sorted node pairs,
    ``f2t[0]`` / ``f2t[1]`` the first / last triangle in the facet-major flattening of t2f,
    −1 on the boundary; tested equal), ~5x faster at 1e6 nodes where skfem's took ~6 s.
    ``like`` copies the arrays of another mesh with the same triangles instead.
    """
    if like is not None:
        facets, t2f, f2t = like._facets, like._t2f, like._f2t
    else:
        t = mesh.t.astype(np.int64)
        n = np.int64(mesh.p.shape[1])
        pairs = np.hstack([t[list(ix)] for ix in mesh.elem.refdom.facets])   # (2, 3 nt)
        lo, hi = np.minimum(pairs[0], pairs[1]), np.maximum(pairs[0], pairs[1])
        keys, inverse = np.unique(lo * n + hi, return_inverse=True)
        facets = np.ascontiguousarray(np.vstack((keys // n, keys % n)).astype(mesh.t.dtype))
        t2f = inverse.reshape(len(mesh.elem.refdom.facets), t.shape[1])
        e = t2f.ravel()
        tri = np.tile(np.arange(t.shape[1]), t2f.shape[0])
        order = np.argsort(e, kind="stable")
        es = e[order]
        start = np.flatnonzero(np.r_[True, es[1:] != es[:-1]])
        end = np.r_[start[1:], es.size] - 1
        f2t = np.zeros((2, keys.size), dtype=np.int32)
        f2t[0] = tri[order[start]]
        f2t[1] = tri[order[end]]
        f2t[1, f2t[0] == f2t[1]] = -1
    mesh._facets, mesh._t2f, mesh._f2t = facets, t2f, f2t
    return mesh


def compact(p, t):
    """Drop nodes no triangle uses and orient the triangles counter-clockwise.

    Returns (p (2, n'), t (3, nt), remap (old node -> new node or -1)).
    """
    used, t_new = np.unique(t, return_inverse=True)
    t_new = t_new.reshape(t.shape).T
    remap = np.full(p.shape[1], -1, dtype=np.int64)
    remap[used] = np.arange(used.size)
    p_new = np.ascontiguousarray(p[:, used])
    a, b, c = (p_new[:, t_new[k]] for k in range(3))
    neg = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0
    t_new[1, neg], t_new[2, neg] = t_new[2, neg].copy(), t_new[1, neg].copy()
    return p_new, np.ascontiguousarray(t_new), remap


def _check_cover(mesh, boundaries, names):
    named = np.concatenate([boundaries[k] for k in names])
    outer = mesh.boundary_facets()
    if named.size != outer.size or not np.array_equal(np.sort(named), np.sort(outer)):
        raise RuntimeError("named boundaries do not cover the mesh boundary exactly once")


def sector_to_skfem(p, t, curve_elems, circle_name, pairs):
    """skfem MeshTri of the sector with named facet sets, and its (image, source) node pairs.

    Boundaries: the unions of :data:`~planetherm.geometry.profile.PIECES` (``root`` = both half
    spaces), the per-tooth sets ``<piece>_0``, the wall circle, ``cut_start`` and ``cut_end``.
    """
    from skfem import MeshTri

    from .mesh import FacetLookup

    p_new, t_new, remap = compact(p, t)
    mesh = MeshTri(p_new, t_new)
    lookup = FacetLookup(mesh)
    f = {key: lookup(remap[lines]) for key, lines in curve_elems.items()}
    root = np.sort(np.concatenate([f[("root_start", 0)], f[("root_end", 0)]]))
    boundaries = {"coast_flank": f[("coast_flank", 0)], "tip": f[("tip", 0)],
                  "drive_flank": f[("drive_flank", 0)], "root": root,
                  circle_name: f[(circle_name, None)],
                  "cut_start": f[("cut_start", None)], "cut_end": f[("cut_end", None)]}
    for name in PIECES:
        boundaries[f"{name}_0"] = boundaries[name]
    _check_cover(mesh, boundaries, (*PIECES, circle_name, "cut_start", "cut_end"))
    pairs_new = remap[np.asarray(pairs, dtype=np.int64)]
    if np.any(pairs_new < 0):
        raise RuntimeError("a periodic node is not used by any triangle")
    # facet sets of the two root halves, for merging
    halves = {"root_start": f[("root_start", 0)], "root_end": f[("root_end", 0)]}
    return mesh.with_boundaries(boundaries), pairs_new, halves


def merge_sectors(sector, pairs, halves, z: int, circle_name: str):
    """The whole gear: ``z`` rotated copies of ``sector`` merged at the cuts (module notes).

    Parameters
    ----------
    sector : skfem.MeshTri
        From :func:`sector_to_skfem` (boundaries as named there).
    pairs : (m, 2) int array
        (image on ``cut_end``, source on ``cut_start``) node pairs of the sector.
    halves : dict
        Facet indices of the sector's ``root_start`` and ``root_end`` halves.
    z : int
        Number of copies (teeth).

    Returns
    -------
    skfem.MeshTri with the boundaries of :func:`planetherm.geometry.mesh.gear_mesh`.
    """
    from skfem import MeshTri

    from .mesh import FacetLookup

    p, t = sector.p, sector.t
    n = p.shape[1]
    img, src = pairs[:, 0], pairs[:, 1]
    keep = np.ones(n, dtype=bool)
    keep[src] = False
    n_keep = int(keep.sum())
    local = np.full(n, -1, dtype=np.int64)
    local[keep] = np.arange(n_keep)
    # global node of sector node i in copy k: k n_keep + local[i]; a cut_start node is the
    # paired cut_end node of copy k - 1
    k = np.arange(z, dtype=np.int64)[:, None]
    G = k * n_keep + local[None, :]
    G[:, src] = ((k - 1) % z) * n_keep + local[img][None, :]
    angles = 2.0 * math.pi * np.arange(z) / z
    c, s = np.cos(angles)[:, None], np.sin(angles)[:, None]
    pk = p[:, keep]
    P = np.empty((2, z, n_keep))
    P[0] = c * pk[0] - s * pk[1]
    P[1] = s * pk[0] + c * pk[1]
    T = G[:, t]                                   # (z, 3, nt)
    mesh = MeshTri(P.reshape(2, -1), np.ascontiguousarray(T.transpose(1, 0, 2).reshape(3, -1)))
    set_connectivity(mesh)
    lookup = FacetLookup(mesh)
    facets = sector.facets

    def copies(fsel):
        """Facet indices of the sector facets ``fsel`` in every copy, shape (z, len)."""
        nodes = G[:, facets[:, fsel]]             # (z, 2, m)
        pairs_k = nodes.transpose(0, 2, 1).reshape(-1, 2)
        idx = lookup(pairs_k)                     # sorted; map back per copy
        out = np.empty((z, len(fsel)), dtype=np.int64)
        # lookup sorts its result: recover the per-copy sets by the copy of each facet's nodes
        copy_of = _copy_of_facets(mesh, idx, n_keep, z)
        for kk in range(z):
            sel = idx[copy_of == kk]
            if sel.size != len(fsel):
                raise RuntimeError("merged facets do not split into per-copy sets")
            out[kk] = sel
        return out

    per = {name: copies(sector.boundaries[name]) for name in ("coast_flank", "tip", "drive_flank")}
    r_end = copies(halves["root_end"])
    r_start = copies(halves["root_start"])
    circ = copies(sector.boundaries[circle_name])
    boundaries = {}
    for name in ("coast_flank", "tip", "drive_flank"):
        boundaries[name] = np.sort(per[name].ravel())
    roots = [np.sort(np.concatenate([r_end[i], r_start[(i + 1) % z]])) for i in range(z)]
    boundaries["root"] = np.sort(np.concatenate(roots))
    boundaries[circle_name] = np.sort(circ.ravel())
    ordered = {k_: boundaries[k_] for k_ in (*PIECES, circle_name)}
    for i in range(z):
        for name in PIECES:
            ordered[f"{name}_{i}"] = roots[i] if name == "root" else per[name][i]
    _check_cover(mesh, ordered, (*PIECES, circle_name))
    return set_connectivity(mesh.with_boundaries(ordered), like=mesh)


def _copy_of_facets(mesh, facet_idx, n_keep, z):
    """Copy number of each facet: the copy owning its larger node index.

    A facet on a cut belongs to no sector boundary, so every boundary facet of copy k has at
    least one node numbered in copy k; its other node is in copy k or (cut node) k − 1, or in
    copy z − 1 for copy 0's cut_start nodes."""
    f = mesh.facets[:, facet_idx]
    ka, kb = f[0] // n_keep, f[1] // n_keep
    # wrap-around: copy 0 facets may use copy z-1 nodes (its cut_start nodes)
    wrap = (np.maximum(ka, kb) == z - 1) & (np.minimum(ka, kb) == 0)
    return np.where(wrap, 0, np.maximum(ka, kb))
