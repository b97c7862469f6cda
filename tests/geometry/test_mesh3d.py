"""Extruded 3D gear meshes: volume, side and end-face areas, names, layer grading, conformity.

References: the plane mesh's own area and boundary lengths times the face width (an extrusion
of a polygonal mesh is exact), the closed-form layer positions of geometry/mesh3d.py, and
conformity (every interior triangle shared by exactly two tetrahedra, checked by skfem's
facet-to-element map: boundary facets are exactly those with one neighbour).
"""
import numpy as np
import pytest
from skfem import Basis, ElementTetP1, ElementTriP1, FacetBasis

from planetherm.errors import InputError
from planetherm.geometry.gearset import GearSet
from planetherm.geometry.mesh import gear_mesh
from planetherm.geometry.mesh3d import END_FACES, extrude, gear_mesh_3d, layer_positions

GS = GearSet()


def _area(mesh, facets):
    return float(FacetBasis(mesh, ElementTetP1(), facets=facets).dx.sum())


def _length(mesh2d, name):
    e = mesh2d.facets[:, mesh2d.boundaries[name]]
    return float(np.linalg.norm(mesh2d.p[:, e[1]] - mesh2d.p[:, e[0]], axis=0).sum())


@pytest.mark.parametrize("gear", ["sun", "ring"])
def test_extruded_gear_volume_areas_and_names(gear):
    plane = gear_mesh(GS, gear, size_factor=3.0)
    solid = extrude(plane, GS.face_width_m, 4)
    b = GS.face_width_m
    assert type(solid).__name__ == "MeshTet1"
    area = float(Basis(plane, ElementTriP1()).dx.sum())
    vol = float(Basis(solid, ElementTetP1()).dx.sum())
    assert vol == pytest.approx(area * b, rel=1e-12)
    assert set(solid.boundaries) == set(plane.boundaries) | set(END_FACES)
    for name in ("drive_flank", "drive_flank_0", "tip", "outer" if gear == "ring" else "bore"):
        assert _area(solid, solid.boundaries[name]) == pytest.approx(_length(plane, name) * b, rel=1e-12)
    for name in END_FACES:
        assert _area(solid, solid.boundaries[name]) == pytest.approx(area, rel=1e-12)
    # conforming: the boundary facets are exactly the named ones (checked in extrude) and every
    # tetrahedron has positive volume
    x = solid.p[:, solid.t]
    vols = np.einsum("ij,ij->j", np.cross((x[:, 1] - x[:, 0]).T, (x[:, 2] - x[:, 0]).T).T, x[:, 3] - x[:, 0])
    assert np.all(vols > 0)
    assert solid.boundary_facets().size == sum(solid.boundaries[n].size for n in
                                               ("drive_flank", "coast_flank", "tip", "root",
                                                "outer" if gear == "ring" else "bore", *END_FACES))


def test_layer_positions_graded_toward_end_faces():
    z = layer_positions(0.03, 6)
    ref = 0.03 * 0.5 * (1 - np.cos(np.pi * np.arange(7) / 6))  # cosine spacing (module notes)
    assert np.allclose(z, ref, rtol=0, atol=1e-15)
    dz = np.diff(z)
    assert dz[0] < dz[2] and dz[-1] < dz[3] and dz[0] == pytest.approx(dz[-1])
    assert np.allclose(np.diff(layer_positions(0.03, 4, grading=0.0)), 0.0075)


def test_gear_mesh_3d_and_bad_input():
    solid = gear_mesh_3d(GS, "sun", size_factor=3.0, layers=2)
    assert solid.p.shape[0] == 3 and np.isclose(solid.p[2].max(), GS.face_width_m)
    with pytest.raises(InputError, match="sector"):
        gear_mesh_3d(GS, "sun", sector="yes")
    with pytest.raises(InputError, match="layers"):
        layer_positions(0.03, 0)
    with pytest.raises(InputError, match="grading"):
        layer_positions(0.03, 4, grading=1.5)


@pytest.mark.parametrize("gear", ["sun", "planet", "ring"])
def test_3d_sector_rotated_is_the_3d_whole_gear(gear):
    # Reference: the whole gear of the same size factor (geometry/mesh_merge: the plane sector
    # rotated z times). Its 3D mesh must be the 3D sector rotated z times, tetrahedron for
    # tetrahedron (module notes of geometry/mesh3d.py), and the sector's cut faces must match
    # under the rotation 2π/z triangle for triangle (not only node for node).
    from scipy.spatial import cKDTree

    sector = gear_mesh_3d(GS, gear, 3.0, 2, sector=True)
    whole = gear_mesh_3d(GS, gear, 3.0, 2)
    z = GS.teeth(gear)
    b = GS.face_width_m
    vol_s = float(Basis(sector, ElementTetP1()).dx.sum())
    assert vol_s * z == pytest.approx(float(Basis(whole, ElementTetP1()).dx.sum()), rel=1e-12)

    def rotate(x, a):
        return np.vstack([np.cos(a) * x[0] - np.sin(a) * x[1], np.sin(a) * x[0] + np.cos(a) * x[1], x[2]])

    tree = cKDTree(whole.p.T)
    scale = float(np.ptp(whole.p, axis=1).max())
    keys = set()
    for k in range(z):
        d, j = tree.query(rotate(sector.p, 2 * np.pi * k / z).T)
        assert d.max() < 1e-9 * scale
        keys |= {tuple(sorted(c)) for c in j[sector.t].T.tolist()}
    assert keys == {tuple(sorted(c)) for c in whole.t.T.tolist()}
    # cut faces: the triangles of cut_end are those of cut_start rotated by one pitch
    start, end = (sector.facets[:, sector.boundaries[n]] for n in ("cut_start", "cut_end"))
    d, j = cKDTree(sector.p.T).query(rotate(sector.p, 2 * np.pi / z).T)
    on = d < 1e-9 * scale
    assert {tuple(sorted(j[f])) for f in start.T} == {tuple(sorted(f)) for f in end.T.tolist()}
    assert on[np.unique(start)].all()
    assert _area(sector, sector.boundaries["cut_start"]) == pytest.approx(
        _area(sector, sector.boundaries["cut_end"]), rel=1e-12)
    assert np.isclose(sector.p[2].max(), b)
