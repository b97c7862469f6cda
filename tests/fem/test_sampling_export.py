"""Sampling along flanks / the line of action, and VTU/XDMF export."""
import meshio
import numpy as np
import pytest

from planetherm.fem import (Convection, HeatFlux, line_points, profile_along, sample_along,
                            solve_heat, solve_thermoelastic, write_vtu, write_xdmf)
from planetherm.fem.simple_meshes import annulus_mesh

A, B, K, Q, H, T_INF = 0.05, 0.10, 46.0, 2e4, 500.0, 343.15


def exact(r):  # closed-form log solution (see test_heat_annulus.py)
    return T_INF + Q * A / (H * B) + (Q * A / K) * np.log(B / r)


@pytest.fixture(scope="module")
def solved():
    mesh = annulus_mesh(A, B, 8, curved=True)
    heat = solve_heat(mesh, K, [HeatFlux("inner", Q), Convection("outer", H, T_INF)], order=2)
    steel = type("Steel", (), dict(youngs_modulus_pa=207e9, poisson_ratio=0.3,
                                   thermal_expansion_per_k=11.5e-6,
                                   reference_temperature_k=293.15))()
    elastic = solve_thermoelastic(mesh, heat, steel)
    return heat, elastic


def test_profile_along_a_radial_line(solved):
    heat, elastic = solved
    rb = 0.045  # a base radius inside the body
    pts = line_points((A * np.cos(0.2), A * np.sin(0.2)), (B * np.cos(0.2), B * np.sin(0.2)), 21)
    prof = profile_along(heat, pts, base_radius_m=rb)
    assert prof.arc_length_m[-1] == pytest.approx(B - A, rel=1e-12)
    assert np.allclose(prof.radius_m, np.linspace(A, B, 21))
    assert np.allclose(prof.roll_angle_rad, np.sqrt((prof.radius_m / rb) ** 2 - 1))
    assert np.max(np.abs(prof.values - exact(prof.radius_m))) < 1e-3  # K
    # displacement projected on a direction (e.g. the line-of-action normal)
    n = np.array([np.cos(0.2), np.sin(0.2)])
    un = sample_along(lambda x: elastic.normal_displacement(x, n), pts)
    assert np.allclose(un, elastic.radial_displacement(pts), rtol=1e-10, atol=1e-18)
    # the free body expands outward under the positive temperature rise
    assert np.all(elastic.radial_displacement(pts) > 0)


def test_points_outside_mesh(solved):
    heat, _ = solved
    # points inside the body pass outside="raise" and give the closed form (P2 on a curved mesh)
    r = np.linspace(A * 1.01, B * 0.99, 9)
    inside = np.vstack([r * np.cos(0.3), r * np.sin(0.3)])
    assert np.max(np.abs(heat.temperature(inside, outside="raise") - exact(r))) < 1e-3  # K
    with pytest.raises(ValueError, match="outside the mesh"):
        heat.temperature(np.array([[0.2], [0.0]]), outside="raise")
    with pytest.raises(ValueError, match="farther than"):
        heat.temperature(np.array([[0.2], [0.0]]))


def test_vtu_and_xdmf_export(solved, tmp_path):
    heat, elastic = solved
    path = write_vtu(tmp_path / "gear.vtu", heat=heat, elastic=elastic)
    m = meshio.read(path)
    assert m.points.shape[0] == heat.mesh.nvertices
    assert set(m.point_data) >= {"T", "u", "sigma_xx", "sigma_yy", "sigma_xy", "von_mises"}
    # float64 both ways: the written fields are the solved ones, to the bit
    np.testing.assert_array_equal(m.point_data["T"], heat.nodal_temperature)
    np.testing.assert_array_equal(m.point_data["u"][:, :2].T, elastic.nodal_displacement)
    p2 = write_xdmf(tmp_path / "gear.xdmf", heat=heat, elastic=elastic)
    np.testing.assert_array_equal(meshio.read(p2).point_data["T"], heat.nodal_temperature)


@pytest.mark.parametrize("shape", [(3, 4), (2,), (2, 0)])
def test_sampling_refuses_points_that_are_not_two_by_n(solved, shape):
    """sample_along takes points as (2, N), N >= 1: 3D points, a flat pair or no points get the
    clear error naming the expected and the given shape, not a failure deep inside."""
    heat, _ = solved
    with pytest.raises(ValueError, match=r"points must have shape \(2, N\)"):
        sample_along(heat, np.zeros(shape))
