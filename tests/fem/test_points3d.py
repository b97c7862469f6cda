"""Locating points in a tetrahedral mesh (sampled mutation campaign, docs/testing.md):
points a little outside the discrete boundary take the nearest element, points far outside are
refused. Reference: a nodal temperature linear in y only, T = 300 + 1000 y K, on the extruded
square [0, 0.04]² × [0, 0.02] m; moving a point along +x out of the face x = 0.04 m does not
change the field there, and the nearest-element value may differ from it only by the clipping of
the barycentric coordinates, at most the gradient times the distance (1000 K/m × 0.6 h)."""
import numpy as np
import pytest

from planetherm.fem.points3d import TetLocator
from planetherm.fem.simple_meshes import unit_square_mesh
from planetherm.geometry.mesh3d import extrude


@pytest.fixture(scope="module")
def block():
    mesh = extrude(unit_square_mesh(2, size=0.04), 0.02, 2)
    return mesh, TetLocator(mesh)


def _values(mesh, cells, X):
    t = 300.0 + 1000.0 * mesh.p[1]
    lam = np.vstack([1.0 - X.sum(axis=0), X])
    return np.einsum("kn,kn->n", lam, t[mesh.t[:, cells]])


def test_points_just_outside_take_the_nearest_element(block):
    mesh, loc = block
    h = loc._h
    n = 20   # many at once: the distance test is per point, not over the set
    y = np.linspace(0.002, 0.038, n)
    pts = np.vstack([np.full(n, 0.04 + 0.6 * h), y, np.full(n, 0.01)])
    cells, X = loc.locate(pts, outside="nearest")
    assert np.allclose(_values(mesh, cells, X), 300.0 + 1000.0 * y, rtol=0, atol=1000.0 * 0.6 * h)
    with pytest.raises(ValueError, match="outside the mesh"):
        loc.locate(pts, outside="raise")


def test_points_far_outside_are_refused(block):
    mesh, loc = block
    with pytest.raises(ValueError, match="farther than"):
        loc.locate(np.array([[0.04 + 10 * loc._h], [0.02], [0.01]]), outside="nearest")


def test_default_distance_limit_is_two_median_edge_lengths():
    """One tetrahedron with legs a = 10 mm along the axes (its edge node 0 → node 1 is a, so the
    median edge length is a and the default limit 2a = 20 mm). A point beyond node 0 along
    −(1, 1, 1) has reference coordinates −s/a (1, 1, 1): the clipped barycentric point is node 0,
    at s√3 from it. s√3 = 1.5a is taken (nearest element), s√3 = 2.5a is refused (by hand)."""
    from skfem import MeshTet1

    a = 0.01
    mesh = MeshTet1(np.array([[0.0, a, 0.0, 0.0], [0.0, 0.0, a, 0.0], [0.0, 0.0, 0.0, a]]), np.array([[0], [1], [2], [3]]))
    loc = TetLocator(mesh)
    near = -(1.5 * a / np.sqrt(3)) * np.ones((3, 1))
    cells, X = loc.locate(near, outside="nearest")
    assert cells.tolist() == [0] and np.allclose(X, 0.0, atol=1e-15)  # node 0
    with pytest.raises(ValueError, match="farther than 0.02 m"):
        loc.locate(-(2.5 * a / np.sqrt(3)) * np.ones((3, 1)), outside="nearest")
