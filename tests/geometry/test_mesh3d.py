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
        gear_mesh_3d(GS, "sun", sector=True)
    with pytest.raises(InputError, match="layers"):
        layer_positions(0.03, 0)
    with pytest.raises(InputError, match="grading"):
        layer_positions(0.03, 4, grading=1.5)
