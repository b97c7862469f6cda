"""3D patch tests: uniform temperature rise of a body free, sliding on a wall, or radially held.

References (closed forms, Timoshenko & Goodier, *Theory of Elasticity*, 3rd ed., §150-151):

* free body: u = alpha dT (x - x_c), zero stress (x_c the centroid; the six rigid modes are
  removed with zero mean translation and rotation);
* a wall x = 1 held in x only: u = alpha dT (x - 1, y - y_c, z - z_c), zero stress;
* a hollow cylinder a < r < b, u_r(b) = 0 (radial support), all other surfaces free: the
  plane-stress Lamé solution u_r = A r + B/r is an exact 3D solution because sigma_r + sigma_theta
  is uniform, so eps_z is uniform and u_z = eps_z (z - z_c); with B = -A b^2,
  A = (1 + nu) alpha dT / ((1 + nu) + (1 - nu) b^2/a^2) and
  eps_z = alpha dT - 2 nu (A - alpha dT)/(1 - nu). The polygonal FE boundary cannot carry it
  exactly: with P2 elements the error is dominated by the O(h^2) polygonal boundary, so it must
  fall at rate 2 on halving h (measured 2.1 from n = 2 to 4, 2.3 from 4 to 8).
"""
import meshio
import numpy as np
import pytest

from planetherm.fem import FixedDisplacement, RadialSupport, solve_thermoelastic, write_vtu
from planetherm.fem.simple_meshes import annulus_mesh, unit_square_mesh
from planetherm.geometry.mesh3d import extrude

DT = 80.0


def test_an_unloaded_free_3d_body_stays_put_and_its_pins_carry_nothing(steel):
    """T = T_ref and no body force: the load is zero, so u = 0 and the pins' reaction share is 0
    by definition (not a ratio of zeros), as in the plane solution."""
    mesh = extrude(unit_square_mesh(2, size=0.05), 0.02, 2)
    sol = solve_thermoelastic(mesh, steel.reference_temperature_k, steel, order=1)
    assert sol.rigid_body == "mean-motion free"
    assert sol.pin_reaction_relative == 0.0
    assert np.abs(sol.displacement(mesh.p[:, :5])).max() == 0.0


@pytest.mark.parametrize("order", [1, 2])
@pytest.mark.parametrize("shape", ["box", "annulus"])
def test_uniform_heating_free_3d_body(steel, order, shape, tmp_path):
    if shape == "box":
        mesh, center = extrude(unit_square_mesh(2, size=0.05), 0.02, 2), np.array([0.025, 0.025, 0.01])
    else:
        mesh, center = extrude(annulus_mesh(0.01, 0.05, 2), 0.03, 2), np.array([0.0, 0.0, 0.015])
    sol = solve_thermoelastic(mesh, steel.reference_temperature_k + DT, steel, order=order)
    assert sol.rigid_body == "mean-motion free"
    assert sol.pin_reaction_relative < 1e-10  # the pins carry no load: free expansion
    a, E = steel.thermal_expansion_per_k, steel.youngs_modulus_pa
    pts = mesh.p[:, ::3]
    u_ref = a * DT * (pts - center[:, None])
    scale = a * DT * np.max(np.abs(pts - center[:, None]))
    assert np.max(np.abs(sol.displacement(pts) - u_ref)) < 1e-10 * scale
    assert np.max(np.abs(sol.stress(pts))) < 1e-8 * E * a * DT  # round-off of E alpha dT
    nodal = sol.nodal_stress()
    assert np.max(np.abs(nodal["von_mises"])) < 1e-8 * E * a * DT
    out = meshio.read(write_vtu(tmp_path / "free.vtu", elastic=sol))
    assert out.cells[0].type == "tetra" and out.point_data["u"].shape == (mesh.nvertices, 3)
    assert np.allclose(out.point_data["u"].T, sol.nodal_displacement, rtol=0, atol=1e-15)


def test_wall_held_in_x_only(steel):
    mesh = extrude(unit_square_mesh(2), 1.0, 2)
    sol = solve_thermoelastic(mesh, steel.reference_temperature_k + DT, steel,
                              fixed=[FixedDisplacement("right", ux=0.0, uy=None, uz=None)])
    assert sol.rigid_body == "3 rigid modes free"  # y, z translation, rotation about x
    assert sol.pin_reaction_relative < 1e-10
    a = steel.thermal_expansion_per_k
    x = mesh.p
    u_ref = a * DT * np.vstack([x[0] - 1.0, x[1] - 0.5, x[2] - 0.5])
    assert np.max(np.abs(sol.displacement(x) - u_ref)) < 1e-10 * a * DT
    assert np.max(np.abs(sol.stress(x[:, ::4]))) < 1e-8 * steel.youngs_modulus_pa * a * DT


def test_radial_support_lame_cylinder(steel):
    ra, rb, length = 0.02, 0.05, 0.02
    nu, a = steel.poisson_ratio, steel.thermal_expansion_per_k
    A = (1 + nu) * a * DT / ((1 + nu) + (1 - nu) * rb ** 2 / ra ** 2)
    eps_z = a * DT - 2 * nu * (A - a * DT) / (1 - nu)
    errors = []
    for n in (2, 4):
        mesh = extrude(annulus_mesh(ra, rb, n), length, n)
        sol = solve_thermoelastic(mesh, steel.reference_temperature_k + DT, steel,
                                  fixed=[RadialSupport("outer")], order=2)
        assert sol.rigid_body == "2 rigid modes free"  # z translation, rotation about z
        assert sol.pin_reaction_relative < 1e-10
        x = mesh.p
        r = np.hypot(x[0], x[1])
        ur = sol.radial_displacement(x)
        outer = np.isclose(r, rb)
        assert np.max(np.abs(ur[outer])) < 1e-12 * a * DT * rb  # the support holds exactly
        ref = np.vstack([A * r - A * rb ** 2 / r, np.zeros_like(r), eps_z * (x[2] - length / 2)])
        got = np.vstack([ur, sol.circumferential_displacement(x), sol.axial_displacement(x)])
        errors.append(np.max(np.abs(got - ref)) / np.max(np.abs(ref)))
    assert errors[1] < 0.02, errors  # 1.5 % at n = 4
    assert np.log2(errors[0] / errors[1]) > 1.8, errors
