"""3D thermoelasticity with the temperature given as a nodal array (sampled mutation campaign,
docs/testing.md). Reference: a free body with a temperature linear in the coordinates has a
compatible thermal strain and no thermal stress (Timoshenko & Goodier, Theory of Elasticity,
3rd ed., §150). Its displacement is quadratic, so P2 elements hold it exactly (P1 ones only in
the limit h → 0) and the P1 nodal temperatures represent the linear field exactly: the stress
must be round-off."""
import numpy as np
import pytest

from planetherm.fem import solve_thermoelastic
from planetherm.fem.simple_meshes import unit_square_mesh
from planetherm.geometry.mesh3d import extrude


def test_free_body_with_a_linear_nodal_temperature_is_stress_free(steel):
    mesh = extrude(unit_square_mesh(2, size=0.05), 0.02, 2)
    x, y, z = mesh.p
    t = steel.reference_temperature_k + 40.0 + 800.0 * x - 500.0 * y + 1000.0 * z   # K, linear
    sol = solve_thermoelastic(mesh, t, steel, order=2)
    e, a = steel.youngs_modulus_pa, steel.thermal_expansion_per_k
    scale = e * a * float(np.ptp(t))
    assert np.max(np.abs(sol.stress(mesh.p[:, ::3]))) < 1e-8 * scale
    # and it is not the constant field: the body bends its shape (ε_xx varies with y and z)
    u = sol.displacement(mesh.p)
    assert np.ptp(u[2]) > 0.1 * a * float(np.ptp(t)) * 0.02
    # stress-free, so the total strain is the thermal strain α (T − T_ref) δ_ij, shear included
    pts = mesh.p[:, ::3]
    eps = sol.strain(pts)
    ref = a * (t[::3] - steel.reference_temperature_k)
    tol = 1e-8 * a * float(np.ptp(t))
    for i in range(3):
        np.testing.assert_allclose(eps[i], ref, rtol=0, atol=tol)
    assert np.max(np.abs(eps[3:])) < tol      # ε_yz, ε_xz, ε_xy


def test_free_body_cooled_below_the_reference_contracts(steel):
    """Uniform cooling ΔT = −40 K of a free body: u = α ΔT x exactly (no stress), the same closed
    form as heating with the sign of ΔT (Timoshenko & Goodier §150)."""
    mesh = extrude(unit_square_mesh(2, size=0.05), 0.02, 2)
    dt = -40.0
    sol = solve_thermoelastic(mesh, steel.reference_temperature_k + dt, steel, order=1)
    eps = sol.strain(mesh.p[:, ::3])
    a = steel.thermal_expansion_per_k
    for i in range(3):
        np.testing.assert_allclose(eps[i], a * dt, rtol=1e-8)
    assert np.max(np.abs(eps[3:])) < 1e-8 * a * abs(dt)
