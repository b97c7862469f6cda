"""2D finite-element meshes of sun, planet and ring with named boundaries (gmsh).

By default a whole gear is its one-pitch sector (:mod:`.mesh_sector`, gmsh with periodic cuts)
rotated z times and merged (:mod:`.mesh_merge`); ``from_sector=False`` meshes the whole outline
with gmsh instead, as described below (same element sizes, not the same nodes).

Each gear is meshed in its own frame (see :mod:`planetherm.geometry.profile`): the cutter-generated
tooth outline, plus the bore (sun, planet) or the outer rim (ring). Every outline piece becomes one
gmsh spline through its sample points and every circle four arcs; the curve tags are recorded as
they are created and turned into skfem facet sets:

* per tooth ``i``: ``drive_flank_<i>``, ``coast_flank_<i>``, ``tip_<i>``, ``root_<i>``
  (``root_i`` is the space between tooth ``i`` and ``i+1``);
* their unions ``drive_flank``, ``coast_flank``, ``tip``, ``root``;
* ``bore`` (sun, planet) or ``outer`` (ring rim).

Element size (first-order triangles, Frontal-Delaunay): h_near = ``size_factor``·0.1·m within
0.15 m of the tooth outline, growing linearly to h_far = ``size_factor``·0.5·m at 1.5 m from it
(gmsh Distance + Threshold fields); round the bore at most 1/96 of its circumference.
The distances are fixed lengths, so halving ``size_factor``
quarters the element size everywhere → about four times the elements.

The gmsh session, the size fields and reading the mesh back are in :mod:`.gmsh_session`.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import numbers

import numpy as np

from planetherm.errors import InputError

from .gmsh_session import MM, elements, generate_sized, gmsh_model, read_nodes
from .profile import PIECES, gear_outline

__all__ = ["gear_mesh", "MeshSizes", "mesh_sizes", "MeshQuality", "mesh_quality",
           "BOUNDARY_UNIONS"]

#: Union boundary names of every gear mesh (plus "bore" or "outer").
BOUNDARY_UNIONS = PIECES

_CIRCLE_SEGMENTS = 96  # minimum elements round the bore / rim at size_factor = 1


@dataclass(frozen=True)
class MeshSizes:
    """Target element sizes of a gear mesh (m).

    ``near_m`` up to ``dist_min_m`` from the tooth outline, linear growth to ``far_m`` at
    ``dist_max_m`` and beyond; on the bore / rim circle at most ``circle_m`` (at least
    96 elements round the circle), growing back to ``far_m`` over ten such elements.
    """

    near_m: float
    far_m: float
    dist_min_m: float
    dist_max_m: float
    circle_m: float


def mesh_sizes(gearset, gear: str, size_factor: float = 1.0, *, near_size_coef: float = 0.1,
               far_size_coef: float = 0.5) -> MeshSizes:
    """Element sizes of ``gear`` for ``size_factor`` (module notes); coefficients are multiples of m."""
    for name, v in (("size_factor", size_factor), ("near_size_coef", near_size_coef),
                    ("far_size_coef", far_size_coef)):
        if isinstance(v, bool) or not (isinstance(v, numbers.Real) and math.isfinite(v) and v > 0):
            raise InputError(name, v, "a finite number > 0")
    if far_size_coef < near_size_coef:
        raise InputError("far_size_coef", far_size_coef, f">= near_size_coef = {near_size_coef}")
    if size_factor * far_size_coef > 5:
        raise InputError("size_factor", size_factor,
                         f"<= {5 / far_size_coef:g} (far element size at most 5 m)")
    m = gearset.module_m
    _check_element_count(gearset, gear, size_factor, size_factor * near_size_coef * m,
                         size_factor * far_size_coef * m)
    circle = 2 * math.pi * _circle_radius(gearset, gear) / _CIRCLE_SEGMENTS
    return MeshSizes(size_factor * near_size_coef * m, size_factor * far_size_coef * m,
                     0.15 * m, 1.5 * m, size_factor * min(far_size_coef * m, circle))


# upper estimate of the whole gear's 2-D triangles (it counts about 2.5 times the real number:
# 6.2e6 for the ring at size factor 0.177, which has 1.2e6 nodes); beyond, memory runs out
MAX_ELEMENTS = 30_000_000


def _check_element_count(gearset, gear, size_factor, near, far):
    """Refuse a mesh that would exceed :data:`MAX_ELEMENTS`, estimated before gmsh runs:
    a 1.5 m band along the teeth at ``near``, the rest of the disc at ``far`` (equilateral
    triangles, area √3/4·h²)."""
    from .involute import gear_radii

    r = gear_radii(gearset, gear)
    r_out = max(r.tip_m, r.root_m, _circle_radius(gearset, gear))
    band = 2 * math.pi * max(r.tip_m, r.root_m) * 1.5 * gearset.module_m
    tri = math.sqrt(3) / 4
    n = band / (tri * near ** 2) + math.pi * r_out ** 2 / (tri * far ** 2)
    if n > MAX_ELEMENTS:
        raise InputError("size_factor", size_factor,
                         f"a size factor giving at most {MAX_ELEMENTS:.0e} elements (upper estimate)",
                         f"About {n:.2g} elements estimated for the {gear}; use a larger size factor.")


def _circle_radius(gearset, gear):
    if gear == "ring":
        return gearset.ring_outer_radius_m
    if gear == "sun":
        return gearset.bore_radius_sun_m
    if gear == "planet":
        return gearset.bore_radius_planet_m
    raise InputError("gear", gear, "one of 'sun', 'planet', 'ring'")


@dataclass(frozen=True)
class MeshQuality:
    """Quality summary of a triangle mesh.

    Attributes
    ----------
    n_elements, n_nodes : int
    min_angle_deg : float
        Smallest interior angle of all triangles (degrees).
    max_aspect_ratio : float
        Largest circumradius / (2 · inradius) (1 for an equilateral triangle).
    mean_aspect_ratio : float
    min_edge_m, max_edge_m : float
        Shortest and longest element edge (m).
    area_m2 : float
        Total area (m²).
    """

    n_elements: int
    n_nodes: int
    min_angle_deg: float
    max_aspect_ratio: float
    mean_aspect_ratio: float
    min_edge_m: float
    max_edge_m: float
    area_m2: float


def mesh_quality(mesh) -> MeshQuality:
    """Quality summary of a first-order triangle mesh (skfem ``MeshTri``)."""
    p, t = mesh.p, mesh.t
    a, b, c = (p[:, t[k]] for k in range(3))
    la = np.linalg.norm(b - c, axis=0)   # edge opposite vertex a
    lb = np.linalg.norm(c - a, axis=0)
    lc = np.linalg.norm(a - b, axis=0)
    area = 0.5 * np.abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    # angles by the law of cosines
    ang = np.arccos(np.clip(np.stack([(lb**2 + lc**2 - la**2) / (2 * lb * lc),
                                      (la**2 + lc**2 - lb**2) / (2 * la * lc),
                                      (la**2 + lb**2 - lc**2) / (2 * la * lb)]), -1.0, 1.0))
    s = 0.5 * (la + lb + lc)
    r_in = area / s
    r_circ = la * lb * lc / (4 * area)
    ar = r_circ / (2 * r_in)
    edges = np.concatenate([la, lb, lc])
    return MeshQuality(int(t.shape[1]), int(p.shape[1]), float(np.degrees(ang.min())),
                       float(ar.max()), float(ar.mean()), float(edges.min()), float(edges.max()),
                       float(area.sum()))


def gear_mesh(gearset, gear: str, size_factor: float = 1.0, sector: bool = False, *,
              near_size_coef: float = 0.1, far_size_coef: float = 0.5,
              shaper_teeth: int | None = None, outline_refine: float = 2.0,
              from_sector: bool = True):
    """First-order triangle mesh of one whole gear, or of one tooth pitch, with named boundaries.

    Parameters
    ----------
    gearset : GearSet
    gear : {"sun", "planet", "ring"}
    size_factor : float
        Scales every element size (convergence studies); 1 → about m/10 at the flanks and m/2
        away from the teeth.
    sector : bool
        One tooth pitch −π/z ≤ θ ≤ π/z (tooth 0 and half a tooth space on either side) with the
        boundaries ``drive_flank``, ``coast_flank``, ``tip``, ``root`` (both half spaces), their
        ``<piece>_0`` copies, ``bore`` / ``outer``, and the radial cuts ``cut_start``
        (θ = −π/z) and ``cut_end`` (θ = +π/z), whose nodes are those of ``cut_start`` rotated by
        2π/z (see :mod:`planetherm.geometry.mesh_sector`).
    near_size_coef, far_size_coef : float
        Element sizes near/far from the teeth as multiples of the module (before ``size_factor``).
    shaper_teeth : int, optional
        Teeth of the ring's pinion-type cutter (ring only; default
        :data:`~planetherm.geometry.profile.DEFAULT_SHAPER_TEETH`).
    outline_refine : float
        Density of the outline sample points that define each gmsh spline (2 → 32 per flank,
        20 per fillet; the mesh nodes then lie within 10 nm of the exact involute).
    from_sector : bool
        Whole gear only: build it as z rotated copies of the meshed sector merged at the cuts
        (:mod:`planetherm.geometry.mesh_merge`; the default, ~z times faster) instead of meshing
        the whole outline with gmsh. Either way the element sizes follow :func:`mesh_sizes`.

    Returns
    -------
    skfem.MeshTri
        Nodes in m, in the gear's own frame (tooth 0 on +x); ``mesh.boundaries`` as in the module
        notes (and the cuts for a sector).
    """
    if gear not in ("sun", "planet", "ring"):
        raise InputError("gear", gear, "one of 'sun', 'planet', 'ring'")
    for name, flag in (("sector", sector), ("from_sector", from_sector)):
        if not isinstance(flag, (bool, np.bool_)):
            raise InputError(name, flag, "True or False")
    sizes = mesh_sizes(gearset, gear, size_factor, near_size_coef=near_size_coef,
                       far_size_coef=far_size_coef)
    circle_name, circle_r = ("outer" if gear == "ring" else "bore"), _circle_radius(gearset, gear)
    if sector or from_sector:
        from .mesh_merge import merge_sectors, sector_to_skfem
        from .mesh_sector import run_gmsh_sector, sector_outline

        pieces, z, _ = sector_outline(gearset, gear, refine=outline_refine,
                                      shaper_teeth=shaper_teeth)
        p, t, curve_elems, pairs = run_gmsh_sector(pieces, z, circle_r, circle_name, sizes,
                                                   f"planetherm_{gear}_sector")
        mesh, pairs, halves = sector_to_skfem(p, t, curve_elems, circle_name, pairs)
        return mesh if sector else merge_sectors(mesh, pairs, halves, z, circle_name)
    outline = gear_outline(gearset, gear, refine=outline_refine, shaper_teeth=shaper_teeth)
    p, t, curve_elems = _run_gmsh(outline, circle_r, sizes, f"planetherm_{gear}")
    return _to_skfem(p, t, curve_elems, circle_name, outline.z)


def _run_gmsh(outline, circle_r, sizes, model_name):
    """Build the geometry, mesh it and return (nodes (2, n) m, triangles (3, nt), curve line elements).

    ``curve_elems`` maps a boundary name (e.g. ``("drive_flank", 3)`` or ``("bore", None)``) to
    an (n, 2) array of node indices of its line elements, in the numbering of ``nodes``.
    """
    with gmsh_model(model_name) as gmsh:
        geo = gmsh.model.geo
        names = {}            # curve tag -> (piece, tooth index) as created
        first = last = None
        outline_curves = []
        teeth = outline.teeth
        for tooth in teeth:
            for piece in PIECES:
                pts = tooth.piece(piece) * MM
                if first is None:
                    first = last = geo.addPoint(pts[0, 0], pts[0, 1], 0.0)
                tags = [last] + [geo.addPoint(x, y, 0.0) for x, y in pts[1:-1]]
                closing = tooth is teeth[-1] and piece == PIECES[-1]
                end = first if closing else geo.addPoint(pts[-1, 0], pts[-1, 1], 0.0)
                curve = geo.addSpline(tags + [end])
                names[curve] = (piece, tooth.index)
                outline_curves.append(curve)
                last = end
        rc = circle_r * MM
        centre = geo.addPoint(0.0, 0.0, 0.0)
        cpts = [geo.addPoint(rc * math.cos(k * math.pi / 2), rc * math.sin(k * math.pi / 2), 0.0)
                for k in range(4)]
        circle_curves = [geo.addCircleArc(cpts[k], centre, cpts[(k + 1) % 4]) for k in range(4)]
        circle_name = "outer" if outline.internal else "bore"
        for c in circle_curves:
            names[c] = (circle_name, None)
        teeth_loop = geo.addCurveLoop(outline_curves)
        circle_loop = geo.addCurveLoop(circle_curves)
        loops = [circle_loop, teeth_loop] if outline.internal else [teeth_loop, circle_loop]
        surface = geo.addPlaneSurface(loops)
        geo.synchronize()
        # the bore / rim circle: at least _CIRCLE_SEGMENTS elements round it (area accuracy)
        generate_sized(gmsh, sizes, outline_curves, circle_curves, circle_sampling=200)
        xy, lookup = read_nodes(gmsh)
        tri = elements(gmsh, 2, surface, 2, 3, lookup)
        curve_elems = {}
        for curve, key in names.items():
            lines = elements(gmsh, 1, curve, 1, 2, lookup)
            curve_elems[key] = (np.vstack((curve_elems[key], lines)) if key in curve_elems
                                else lines)
        return xy, tri, curve_elems


class FacetLookup:
    """Map node pairs (line elements) to facet indices of a skfem triangle mesh.

    skfem stores ``mesh.facets`` as a (2, n_facets) array, each column sorted; the pair (i, j)
    is found by a sorted integer key i·n + j (vectorised, no Python dict).
    """

    def __init__(self, mesh):
        facets = mesh.facets.astype(np.int64)
        self._n = mesh.p.shape[1]
        keys = facets[0] * self._n + facets[1]
        self._order = np.argsort(keys)
        self._keys = keys[self._order]

    def __call__(self, pairs) -> np.ndarray:
        """Sorted facet indices of the node pairs ``pairs`` ((n, 2) int); raises if one is missing."""
        ij = np.sort(np.asarray(pairs, dtype=np.int64).reshape(-1, 2), axis=1)
        if ij.size and ij.min() < 0:
            raise RuntimeError("a boundary line element uses a node outside the triangles")
        k = ij[:, 0] * self._n + ij[:, 1]
        pos = np.minimum(np.searchsorted(self._keys, k), self._keys.size - 1)
        if np.any(self._keys[pos] != k):
            raise RuntimeError("a boundary line element is not a facet of the triangle mesh")
        return np.sort(self._order[pos])


def _to_skfem(p, t, curve_elems, circle_name, z):
    """skfem MeshTri with unused nodes dropped, triangles counter-clockwise, named facet sets."""
    from skfem import MeshTri

    from .mesh_merge import compact

    p_new, t_new, remap = compact(p, t)
    mesh = MeshTri(p_new, t_new)

    lookup = FacetLookup(mesh)

    def facet_indices(lines):
        return lookup(remap[lines])

    boundaries = {}
    unions = {name: [] for name in PIECES}
    for (name, i), lines in curve_elems.items():
        f = facet_indices(lines)
        if i is None:
            boundaries[name] = f
        else:
            boundaries[f"{name}_{i}"] = f
            unions[name].append(f)
    for name, parts in unions.items():
        boundaries[name] = np.sort(np.concatenate(parts))
    named = np.concatenate([boundaries[k] for k in (*PIECES, circle_name)])
    outer = mesh.boundary_facets()
    if named.size != outer.size or not np.array_equal(np.sort(named), np.sort(outer)):
        raise RuntimeError("named boundaries do not cover the mesh boundary exactly once")
    # order: unions and the circle first, then the per-tooth sets tooth by tooth
    ordered = {k: boundaries[k] for k in (*PIECES, circle_name)}
    for i in range(z):
        for name in PIECES:
            ordered[f"{name}_{i}"] = boundaries[f"{name}_{i}"]
    return mesh.with_boundaries(ordered)
