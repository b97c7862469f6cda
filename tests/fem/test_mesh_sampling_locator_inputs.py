"""Input checks of the simple meshes, the profile sampling and the point locators.

References: the documented ranges (annulus 0 < r_inner < r_outer, n_radial >= 1; disc radius
> 0; base radius > 0; at least 2 line points; outside in {"nearest", "raise"}; points (2, N)
in the plane, (3, N) in 3D, one point may be given as a (dim,) vector); mesh counts by hand.
"""
import numpy as np
import pytest

from planetherm.fem import FixedTemperature, solve_heat
from planetherm.fem.points import PointLocator
from planetherm.fem.points3d import TetLocator
from planetherm.fem.sampling import line_points, profile_along, sample_along
from planetherm.fem.simple_meshes import annulus_mesh, disc_mesh, unit_square_mesh
from planetherm.geometry.mesh3d import extrude


@pytest.mark.parametrize("ri,ro", [(0.0, 1.0), (-0.1, 1.0), (1.0, 1.0), (2.0, 1.0)])
def test_annulus_radii_must_satisfy_0_lt_ri_lt_ro(ri, ro):
    with pytest.raises(ValueError, match=r"annulus radii .* need 0 < r_inner < r_outer"):
        annulus_mesh(ri, ro, 1, 8)


def test_annulus_layer_count_limit():
    with pytest.raises(ValueError, match=r"n_radial = 0: must be >= 1"):
        annulus_mesh(0.5, 1.0, 0, 8)
    m = annulus_mesh(0.5, 1.0, 1, 8)          # the limit n_radial = 1 is allowed
    # one layer of 8 quads: 2 x 8 vertices, 2 x 8 triangles, 8 edges on each wall
    assert m.nvertices == 16 and m.t.shape[1] == 16
    assert m.boundaries["inner"].size == 8 and m.boundaries["outer"].size == 8


@pytest.mark.parametrize("radius", [0.0, -1.0])
def test_disc_radius_must_be_positive(radius):
    with pytest.raises(ValueError, match=r"disc radius = .* must be > 0"):
        disc_mesh(radius)


def test_disc_rim_lies_on_the_circle():
    m = disc_mesh(0.2, nrefs=1)
    rim = np.unique(m.facets[:, m.boundaries["rim"]])
    assert np.allclose(np.hypot(*m.p[:, rim]), 0.2, rtol=1e-14, atol=0)


def test_sampling_rejects_a_non_callable_field():
    with pytest.raises(TypeError, match=r"field must be a callable of points \(2, N\) or a HeatSolution"):
        sample_along(42.0, np.zeros((2, 3)))


def test_sampling_of_a_heat_solution_uses_its_temperature():
    # T = 300 + 100 x on the unit square (left 300 K, right 400 K): linear, exact in P1
    mesh = unit_square_mesh(1)
    hs = solve_heat(mesh, 10.0, [FixedTemperature("left", 300.0), FixedTemperature("right", 400.0)])
    pts = np.array([[0.25, 0.6], [0.5, 0.1]])
    assert sample_along(hs, pts) == pytest.approx([325.0, 360.0], rel=1e-13)


def test_profile_base_radius_limit_and_roll_angle():
    pts = np.array([[0.5, 1.0, 2.0], [0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"base_radius_m = 0.0 m: must be > 0"):
        profile_along(lambda x: x[0], pts, base_radius_m=0.0)
    with pytest.raises(ValueError, match=r"base_radius_m = -1.0 m"):
        profile_along(lambda x: x[0], pts, base_radius_m=-1.0)
    prof = profile_along(lambda x: x[0], pts, base_radius_m=1.0)
    # phi = sqrt((r / r_b)^2 - 1) (Litvin & Fuentes §10.2): nan inside r_b, 0 on it, sqrt(3) at 2 r_b
    assert np.isnan(prof.roll_angle_rad[0])
    assert prof.roll_angle_rad[1:] == pytest.approx([0.0, np.sqrt(3.0)], rel=1e-15)
    assert prof.arc_length_m == pytest.approx([0.0, 0.5, 1.5], rel=1e-15)
    assert prof.radius_m == pytest.approx([0.5, 1.0, 2.0], rel=1e-15)


def test_line_points_needs_two_points():
    with pytest.raises(ValueError, match=r"n = 1: need at least 2 points"):
        line_points((0.0, 0.0), (1.0, 1.0), 1)
    x = line_points((0.0, 1.0), (2.0, 3.0), 2)          # the limit n = 2: the two end points
    assert np.array_equal(x, [[0.0, 2.0], [1.0, 3.0]])
    x = line_points((0.0, 1.0), (2.0, 3.0), 3)
    assert np.array_equal(x[:, 1], [1.0, 2.0])


def test_plane_locator_point_shapes_and_outside_mode():
    mesh = unit_square_mesh(1)
    loc = PointLocator(mesh)
    cells, X = loc.locate(np.array([0.2, 0.1]))          # one point as a (2,) vector
    assert cells.shape == (1,) and X.shape == (2, 1)
    # the reference coordinates map back onto the point (affine map of the found triangle)
    a, b, c = (mesh.p[:, mesh.t[i, cells[0]]] for i in range(3))
    assert a + X[0, 0] * (b - a) + X[1, 0] * (c - a) == pytest.approx([0.2, 0.1], abs=1e-15)
    with pytest.raises(ValueError, match=r"points must have shape \(2, N\); got \(3, 2\)"):
        loc.locate(np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"points must have shape \(2, N\); got \(3,\)"):
        loc.locate(np.zeros(3))
    with pytest.raises(ValueError, match=r"outside='clip'; allowed: 'nearest', 'raise'"):
        loc.locate(np.array([[0.2], [0.1]]), outside="clip")


def test_tet_locator_point_shapes_and_outside_mode():
    mesh = extrude(unit_square_mesh(1), 0.5, 1, grading=0.0)
    loc = TetLocator(mesh)
    cells, X = loc.locate(np.array([0.2, 0.3, 0.1]))     # one point as a (3,) vector
    assert cells.shape == (1,) and X.shape == (3, 1)
    v = mesh.p[:, mesh.t[:, cells[0]]]
    x = v[:, 0] + (v[:, 1:] - v[:, :1]) @ X[:, 0]
    assert x == pytest.approx([0.2, 0.3, 0.1], abs=1e-15)
    with pytest.raises(ValueError, match=r"points must have shape \(3, N\); got \(2, 4\)"):
        loc.locate(np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"points must have shape \(3, N\); got \(2, 1\)"):
        loc.locate(np.zeros(2))
    with pytest.raises(ValueError, match=r"outside='inside'; allowed: 'nearest', 'raise'"):
        loc.locate(np.array([0.2, 0.3, 0.1]), outside="inside")


def test_default_outside_distance_is_two_median_edge_lengths():
    """The locator's default limit for points outside the mesh is two median edge lengths
    (locate's docstring): on the uniformly refined unit square (2⁴ cells per side) the edges of
    the triangles' first side are 1/16 or √2/16 long, counted here from the vertex coordinates;
    a point half the limit right of x = 1 is mapped onto the mesh (its clamped image may lie a
    little farther than the true distance), one at 1.05 × the limit is refused (the clamped image
    is never nearer than the true distance)."""
    from planetherm.fem.points import PointLocator
    from planetherm.fem.simple_meshes import unit_square_mesh

    mesh = unit_square_mesh(4)
    e = mesh.p[:, mesh.t[1]] - mesh.p[:, mesh.t[0]]
    limit = 2.0 * float(np.median(np.hypot(e[0], e[1])))
    assert limit in (pytest.approx(2 / 16, rel=1e-12), pytest.approx(2 * 2 ** 0.5 / 16, rel=1e-12))
    loc = PointLocator(mesh)
    cells, _ = loc.locate(np.array([[1.0 + 0.5 * limit], [0.5]]))
    assert cells[0] >= 0
    with pytest.raises(ValueError, match="farther than"):
        loc.locate(np.array([[1.0 + 1.05 * limit], [0.5]]))


def test_curved_locator_inverts_the_isoparametric_map_to_round_off():
    """On a quadratic (curved) annulus mesh the affine guess misses by the edges' sagitta, so the
    locator refines the reference coordinates by Newton's method on the isoparametric map
    (PointLocator._inverse): mapped back, F(X) must be the point to round-off. Tolerance: Newton
    stops at |ΔX| < 1e-13 in reference units, which is < 1e-13 × the element size (< 0.03 m) in
    metres; the affine guess alone is off by up to 3 mm on these coarse curved cells."""
    from planetherm.fem.points import PointLocator
    from planetherm.fem.simple_meshes import annulus_mesh

    mesh = annulus_mesh(0.05, 0.11, 2, curved=True)
    loc = PointLocator(mesh)
    rng = np.random.default_rng(7)
    r, th = rng.uniform(0.052, 0.108, 40), rng.uniform(0.0, 2 * np.pi, 40)
    x = np.vstack([r * np.cos(th), r * np.sin(th)])
    cells, X = loc.locate(x, outside="raise")
    back = loc.mapping.F(X[:, :, None], cells)[:, :, 0]
    np.testing.assert_allclose(back, x, rtol=0, atol=1e-13 * 0.03)
