"""gmsh mesh of one tooth pitch of a gear with periodic cut lines (cyclic symmetry).

The sector is the wedge −π/z ≤ θ ≤ π/z of the gear frame (tooth 0 on +x): tooth 0 with the half
tooth spaces on either side, down to the bore (sun, planet) or out to the rim (ring). The two
straight radial cuts run through the middles of the tooth spaces, where the outline is the root
land (a circle arc), so each half of the sector is the mirror image of the other and the whole
gear is the sector rotated z times. The cut at +π/z is meshed as the image of the cut at −π/z
under the rotation by 2π/z (``gmsh.model.mesh.setPeriodic``, gmsh reference manual §6.4
"periodic meshing"; tutorial t18), so that its nodes are the rotated nodes of the other one.

The element-size fields are those of the whole gear (:func:`planetherm.geometry.mesh.mesh_sizes`):
distance to the tooth outline and to the bore / rim circle. Inside the wedge the nearest point of
the whole gear's outline always lies in the wedge (the outline is symmetric about both cut lines,
and the wedge is the fundamental domain of the reflections in them), so the sector's size field
equals the whole gear's and the sector is a true piece of a whole-gear mesh.

Named curve pieces (keys of the returned ``curve_elems``): ``("coast_flank", 0)``, ``("tip", 0)``,
``("drive_flank", 0)``, ``("root_end", 0)`` (drive fillet to the +π/z cut), ``("root_start", 0)``
(the −π/z cut to the coast fillet), ``(circle, None)``, ``("cut_start", None)`` (θ = −π/z) and
``("cut_end", None)`` (θ = +π/z).
"""
from __future__ import annotations

import math

import numpy as np

from .gmsh_session import MM, elements, generate_sized, gmsh_model, read_nodes
from .profile import gear_outline

__all__ = ["sector_outline", "run_gmsh_sector", "CUT_START", "CUT_END"]

#: Boundary names of the two cuts: ``CUT_END`` = rotation of ``CUT_START`` by 2π/z.
CUT_START, CUT_END = "cut_start", "cut_end"

def _rotate(points, angle):
    c, s = math.cos(angle), math.sin(angle)
    p = np.asarray(points, dtype=float)
    return np.column_stack((c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]))


def sector_outline(gearset, gear: str, *, refine: float = 2.0, shaper_teeth=None):
    """The outline pieces of the sector, each an (n, 2) array (m), in the order
    root_start, coast_flank, tip, drive_flank, root_end (counter-clockwise).

    ``root_end`` is the first half of tooth space 0 (drive fillet to the middle of the space at
    θ = π/z); ``root_start`` is the second half of the space before tooth 0, rotated back by one
    pitch, from θ = −π/z to the coast fillet. The end of ``root_end`` is the exact rotation of
    the start of ``root_start`` by 2π/z.
    """
    outline = gear_outline(gearset, gear, refine=refine, shaper_teeth=shaper_teeth)
    z = outline.z
    pitch = 2.0 * math.pi / z
    tooth = outline.teeth[0]
    root = tooth.root
    ang = np.arctan2(root[:, 1], root[:, 0])
    m = int(np.argmin(np.abs(ang - math.pi / z)))
    if abs(ang[m] - math.pi / z) > 1e-9:
        raise RuntimeError(f"no outline point in the middle of the tooth space (closest "
                           f"{abs(ang[m] - math.pi / z):.2e} rad away)")
    root_end = root[:m + 1].copy()
    root_start = _rotate(root[m:], -pitch)
    root_start[-1] = tooth.coast_flank[0]
    # the cut points: on the root circle at -π/z, and its exact image at +π/z
    r_mid = float(np.hypot(*root[m]))
    root_start[0] = (r_mid * math.cos(-math.pi / z), r_mid * math.sin(-math.pi / z))
    root_end[-1] = _rotate(root_start[:1], pitch)[0]
    return (root_start, tooth.coast_flank, tooth.tip, tooth.drive_flank, root_end), z, outline


def run_gmsh_sector(pieces, z, circle_r, circle_name, sizes, model_name):
    """Mesh the sector; return (nodes (2, n) m, triangles (nt, 3), curve_elems, periodic pairs).

    ``pairs`` is an (m, 2) int array of node indices (image on ``cut_end``, source on
    ``cut_start``); the image nodes are set to the exact rotation of their sources.
    """
    names_in_order = ("root_start", "coast_flank", "tip", "drive_flank", "root_end")
    pitch = 2.0 * math.pi / z
    with gmsh_model(model_name) as gmsh:
        geo = gmsh.model.geo
        names = {}
        outline_curves = []
        first = last = None
        for name, pts_m in zip(names_in_order, pieces):
            pts = pts_m * MM
            if first is None:
                first = last = geo.addPoint(pts[0, 0], pts[0, 1], 0.0)
            tags = [last] + [geo.addPoint(x, y, 0.0) for x, y in pts[1:-1]]
            end = geo.addPoint(pts[-1, 0], pts[-1, 1], 0.0)
            curve = geo.addSpline(tags + [end])
            names[curve] = (name, 0)
            outline_curves.append(curve)
            last = end
        root_a, root_b = first, last          # outline ends at -π/z and +π/z
        rc = circle_r * MM
        centre = geo.addPoint(0.0, 0.0, 0.0)
        ca = geo.addPoint(rc * math.cos(-math.pi / z), rc * math.sin(-math.pi / z), 0.0)
        cb = geo.addPoint(rc * math.cos(math.pi / z), rc * math.sin(math.pi / z), 0.0)
        cut_a = geo.addLine(root_a, ca)       # both cuts from the root circle to the wall circle
        cut_b = geo.addLine(root_b, cb)
        arc = geo.addCircleArc(cb, centre, ca)
        names[cut_a] = ("cut_start", None)
        names[cut_b] = ("cut_end", None)
        names[arc] = (circle_name, None)
        loop = geo.addCurveLoop(outline_curves + [cut_b, arc, -cut_a])
        surface = geo.addPlaneSurface([loop])
        geo.synchronize()
        c, s = math.cos(pitch), math.sin(pitch)
        gmsh.model.mesh.setPeriodic(1, [cut_b], [cut_a],
                                    [c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])
        # the whole gear's circle Distance field samples 200 points round the circle
        generate_sized(gmsh, sizes, outline_curves, [arc], circle_sampling=max(20, int(200 * 4 / z) + 1))
        xy, lookup = read_nodes(gmsh)
        tri = elements(gmsh, 2, surface, 2, 3, lookup)
        curve_elems = {key: elements(gmsh, 1, curve, 1, 2, lookup) for curve, key in names.items()}
        _, img_tags, src_tags, _ = gmsh.model.mesh.getPeriodicNodes(1, cut_b)
        pairs = np.column_stack((lookup[np.asarray(img_tags, dtype=np.int64)],
                                 lookup[np.asarray(src_tags, dtype=np.int64)]))
    # the corner nodes of the cuts are geometry points: pair them too (gmsh lists the curve's
    # own nodes; the end points belong to the point entities)
    pairs = _complete_pairs(xy, curve_elems[("cut_start", None)], curve_elems[("cut_end", None)],
                            pairs, pitch)
    xy[:, pairs[:, 0]] = _rotate(xy[:, pairs[:, 1]].T, pitch).T
    return xy, tri, curve_elems, pairs


def _complete_pairs(xy, lines_src, lines_img, pairs, pitch):
    """All node pairs (image, source) of the two cuts, matched by rotating the sources."""
    from scipy.spatial import cKDTree

    src = np.unique(lines_src)
    img = np.unique(lines_img)
    if src.size != img.size:
        raise RuntimeError(f"periodic cuts have {src.size} and {img.size} nodes")
    rot = _rotate(xy[:, src].T, pitch)
    d, j = cKDTree(xy[:, img].T).query(rot)
    scale = float(np.ptp(xy[:, src], axis=1).max()) or 1.0
    if d.max() > 1e-9 * scale or np.unique(j).size != j.size:
        raise RuntimeError(f"periodic cut nodes do not match under the rotation (max distance "
                           f"{d.max():.2e} m)")
    out = np.column_stack((img[j], src))
    known = {tuple(p) for p in np.asarray(pairs).tolist()}
    if known and not known <= {tuple(p) for p in out.tolist()}:
        raise RuntimeError("gmsh's periodic node pairs disagree with the geometric matching")
    return out
