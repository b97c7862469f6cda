"""One-tooth sector meshes (periodic cuts) and whole gears merged from the rotated sector."""
import math

import numpy as np
import pytest
from skfem import MeshTri

from planetherm.geometry.gearset import GearSet
from planetherm.geometry.mesh import gear_mesh, mesh_quality
from planetherm.geometry.mesh_merge import set_connectivity
from planetherm.geometry.profile import PIECES, gear_outline

GEARS = ("sun", "planet", "ring")
GS = GearSet()


def _nodes(mesh, name):
    return np.unique(mesh.facets[:, mesh.boundaries[name]])


@pytest.mark.parametrize("gear", GEARS)
def test_sector_cuts_match_under_the_rotation_by_one_pitch(gear):
    mesh, z = gear_mesh(GS, gear, 1.5, sector=True), GS.teeth(gear)
    a, b = _nodes(mesh, "cut_start"), _nodes(mesh, "cut_end")
    assert a.size == b.size >= 3
    c, s = math.cos(2 * math.pi / z), math.sin(2 * math.pi / z)
    rot = np.array([[c, -s], [s, c]]) @ mesh.p[:, a]
    # every rotated cut_start node is a cut_end node (to round-off: they are set as rotations)
    d = np.min(np.linalg.norm(rot[:, :, None] - mesh.p[:, b][:, None, :], axis=0), axis=1)
    assert d.max() < 1e-15
    # the cuts are radial lines at -π/z and +π/z
    assert np.allclose(np.arctan2(*mesh.p[::-1, a]), -math.pi / z, atol=1e-12)
    circle = "outer" if gear == "ring" else "bore"
    assert set(mesh.boundaries) == {*PIECES, circle, "cut_start", "cut_end"} | {f"{p}_0" for p in PIECES}


@pytest.mark.parametrize("gear", GEARS)
def test_whole_gear_is_z_rotated_sectors(gear):
    # Reference: area of the exact profile (shoelace on a 20x finer outline, as test_mesh.py);
    # the merged mesh has z (n - n_cut) nodes, z times the sector's triangles and area.
    sector, full = gear_mesh(GS, gear, 1.5, sector=True), gear_mesh(GS, gear, 1.5)
    z = GS.teeth(gear)
    n_cut = _nodes(sector, "cut_start").size
    assert full.nvertices == z * (sector.nvertices - n_cut)
    assert full.nelements == z * sector.nelements
    assert mesh_quality(full).area_m2 == pytest.approx(z * mesh_quality(sector).area_m2, rel=1e-12)
    r_c = {"sun": GS.bore_radius_sun_m, "planet": GS.bore_radius_planet_m,
           "ring": GS.ring_outer_radius_m}[gear]
    teeth = gear_outline(GS, gear, refine=20).area()
    exact = math.pi * r_c ** 2 - teeth if gear == "ring" else teeth - math.pi * r_c ** 2
    assert mesh_quality(full).area_m2 == pytest.approx(exact, rel=1e-3)
    # tooth k's flank is the sector's flank rotated by 2πk/z
    k = z // 3
    c, s = math.cos(2 * math.pi * k / z), math.sin(2 * math.pi * k / z)
    ref = np.sort(np.round(np.array([[c, -s], [s, c]]) @ sector.p[:, _nodes(sector, "drive_flank")], 12), axis=1)
    got = np.sort(np.round(full.p[:, _nodes(full, f"drive_flank_{k}")], 12), axis=1)
    assert np.array_equal(ref, got)


def test_fast_connectivity_equals_skfem():
    mesh = gear_mesh(GS, "sun", 1.5)
    ref = MeshTri(mesh.p, mesh.t)                      # skfem builds its own, lazily
    mine = set_connectivity(MeshTri(mesh.p, mesh.t))
    for name in ("facets", "t2f", "f2t"):
        assert np.array_equal(getattr(ref, name), getattr(mine, name))
