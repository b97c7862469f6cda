"""fem/thermoelastic.py: temperature given as nodal arrays, partially fixed walls, von Mises of a
clamped body, nodal stress of a callable temperature, and the input errors.

Closed forms (Timoshenko & Goodier, Theory of Elasticity, 3rd ed., §150-151), plane stress
unless stated, E, nu, alpha of the steel fixture, dT = T - T_ref:

* uniform dT, free body: eps = alpha dT I, no stress; with the rigid modes removed about the
  centroid x_c (module docstring) u = alpha dT (x - x_c); with rollers u_x = 0 on x = 0 and
  u_y = 0 on y = 0 instead, u = alpha dT x.
* dT = a + b x, free plate: stress-free (compatible thermal strain, §151), u_x = alpha (a x
  + b x^2 / 2 - b y^2 / 2) + c1, u_y = alpha (a + b x) y + c2 (quadratic: exact in P2);
  plane strain: same in-plane state with alpha -> (1 + nu) alpha, sigma_zz = -E alpha dT.
* uniform dT, every wall clamped: u = 0, sigma_xx = sigma_yy = -E alpha dT / (1 - nu) (plane
  stress), von Mises |sigma_xx|; plane strain sigma_xx = sigma_yy = sigma_zz = -E alpha dT /
  (1 - 2 nu), hydrostatic, von Mises 0.

Solutions in the FE space (linear in P1, quadratic in P2) are reproduced up to the round-off
of the direct solve: on these <= 50-dof meshes cond(K) < 1e4, so relative errors < 1e4 * 2.2e-16
~ 2e-12; asserted 1e-9 (margin for the rigid-mode projection and stress recovery sums).
"""
import numpy as np
import pytest
from skfem import Basis, ElementTriP2

from planetherm.fem import FixedDisplacement, FixedTemperature, solve_heat, solve_thermoelastic
from planetherm.fem.thermoelastic import PLANES, lame_parameters
from planetherm.fem.simple_meshes import unit_square_mesh

RT = 1e-9
DT = 100.0
WALLS = ["left", "right", "bottom", "top"]


def _mat(steel):
    return (steel.youngs_modulus_pa, steel.poisson_ratio, steel.thermal_expansion_per_k,
            steel.reference_temperature_k)


def test_lame_parameters_by_hand():
    # E = 200 GPa, nu = 0.25, alpha = 1e-5 /K: mu = E / 2.5 = 80 GPa;
    # plane stress lam = E nu / (1 - nu^2) = 50e9 / 0.9375, beta = E alpha / 0.75;
    # plane strain lam = E nu / (1.25 * 0.5) = 80 GPa, beta = E alpha / 0.5 = 4e6 Pa/K
    lam_s, mu, beta_s = lame_parameters(200e9, 0.25, 1e-5, "stress")
    assert (lam_s, mu, beta_s) == pytest.approx((50e9 / 0.9375, 80e9, 2e6 / 0.75), rel=1e-15)
    lam, mu, beta = lame_parameters(200e9, 0.25, 1e-5, "strain")
    assert (lam, mu, beta) == pytest.approx((80e9, 80e9, 4e6), rel=1e-15)
    with pytest.raises(ValueError, match=r"plane = 'shell'; allowed: \('stress', 'strain'\)"):
        lame_parameters(200e9, 0.25, 1e-5, "shell")
    # a plane read from a case file is a new string object, equal but not identical
    read = "".join(["str", "ess"])
    assert read is not PLANES[0] and lame_parameters(200e9, 0.25, 1e-5, read) == (lam_s, 80e9, beta_s)


def test_uniform_p1_nodal_array_on_a_free_body(steel):
    E, nu, a, t0 = _mat(steel)
    mesh = unit_square_mesh(2)
    T = np.full(mesh.nvertices, t0 + DT)                    # P1 vertex values
    sol = solve_thermoelastic(mesh, T, steel, solver="direct")
    assert sol.rigid_body == "mean-motion free" and sol.order == 1
    exact = a * DT * (mesh.p - 0.5)                          # centroid (0.5, 0.5)
    assert np.abs(sol.nodal_displacement - exact).max() <= RT * a * DT
    pts = np.array([[0.1, 0.6, 0.85], [0.3, 0.5, 0.9]])
    assert np.abs(sol.stress(pts)).max() <= RT * E * a * DT   # the array's field at points
    assert sol.strain(pts)[:2] == pytest.approx(np.full((2, 3), a * DT), rel=RT)


@pytest.mark.parametrize("plane", ["stress", "strain"])
def test_linear_p2_nodal_array_is_stress_free(steel, plane):
    E, nu, a, t0 = _mat(steel)
    mesh = unit_square_mesh(1)
    x = Basis(mesh, ElementTriP2()).doflocs                  # the 25 P2 dofs
    T = t0 + 40.0 + 80.0 * x[0]                              # dT = 40 + 80 x
    sol = solve_thermoelastic(mesh, T, steel, plane=plane, order=2, solver="direct")
    pts = np.array([[0.2, 0.55, 0.8], [0.7, 0.4, 0.15]])
    dT = 40.0 + 80.0 * pts[0]
    ae = a if plane == "stress" else (1 + nu) * a
    eps = sol.strain(pts)
    assert eps[0] == pytest.approx(ae * dT, rel=RT)
    assert eps[1] == pytest.approx(ae * dT, rel=RT)
    assert np.abs(eps[2]).max() <= RT * ae * 120.0
    s = sol.stress(pts)
    assert np.abs(s[:3]).max() <= RT * E * a * 120.0
    szz = np.zeros(3) if plane == "stress" else -E * a * dT
    assert s[3] == pytest.approx(szz, abs=RT * E * a * 120.0)


def test_nodal_stress_of_a_callable_linear_temperature(steel):
    # plane strain, dT = 40 + 80 x: in-plane stresses 0, sigma_zz = -E alpha dT at every vertex
    E, nu, a, t0 = _mat(steel)
    mesh = unit_square_mesh(1)
    sol = solve_thermoelastic(mesh, lambda x: t0 + 40.0 + 80.0 * x[0], steel, plane="strain",
                              order=2, solver="direct")
    ns = sol.nodal_stress()
    scale = E * a * 120.0
    for name in ("sxx", "syy", "sxy"):
        assert np.abs(ns[name]).max() <= RT * scale
    assert ns["szz"] == pytest.approx(-E * a * (40.0 + 80.0 * mesh.p[0]), abs=RT * scale)
    # von Mises of (0, 0, 0, szz): |szz|
    assert ns["von_mises"] == pytest.approx(E * a * (40.0 + 80.0 * mesh.p[0]), abs=RT * scale)


def test_rollers_on_two_walls_give_free_expansion_from_the_corner(steel):
    E, nu, a, t0 = _mat(steel)
    mesh = unit_square_mesh(2)
    fixed = [FixedDisplacement("left", ux=0.0, uy=None), FixedDisplacement("bottom", ux=None, uy=0.0)]
    sol = solve_thermoelastic(mesh, t0 + DT, steel, fixed=fixed, solver="direct")
    assert sol.rigid_body == "fixed"
    assert np.abs(sol.nodal_displacement - a * DT * mesh.p).max() <= RT * a * DT
    assert np.abs(sol.stress(np.array([[0.3], [0.6]]))).max() <= RT * E * a * DT


def test_von_mises_of_a_clamped_body(steel):
    E, nu, a, t0 = _mat(steel)
    mesh = unit_square_mesh(2)
    pts = np.array([[0.2, 0.5, 0.7], [0.4, 0.5, 0.9]])
    ps = solve_thermoelastic(mesh, t0 + DT, steel, fixed=WALLS, plane="stress", solver="direct")
    s_ps = E * a * DT / (1 - nu)                  # 207e9 * 11.5e-6 * 100 / 0.7 = 340.07 MPa
    s = ps.stress(pts)
    assert s[0] == pytest.approx(np.full(3, -s_ps), rel=RT)
    assert s[1] == pytest.approx(np.full(3, -s_ps), rel=RT)
    assert np.abs(s[2]).max() <= RT * s_ps and np.all(s[3] == 0.0)
    assert ps.von_mises(pts) == pytest.approx(np.full(3, s_ps), rel=RT)
    pe = solve_thermoelastic(mesh, t0 + DT, steel, fixed=WALLS, plane="strain", solver="direct")
    s_pe = E * a * DT / (1 - 2 * nu)
    s = pe.stress(pts)
    for i in (0, 1, 3):
        assert s[i] == pytest.approx(np.full(3, -s_pe), rel=RT)
    assert np.abs(pe.von_mises(pts)).max() <= 1e-6 * s_pe    # sqrt of a round-off difference


def test_temperature_array_errors(steel):
    mesh = unit_square_mesh(1)             # 9 vertices, 25 P2 dofs
    with pytest.raises(ValueError, match=r"temperature array must be 1D nodal values; got shape \(3, 3\)"):
        solve_thermoelastic(mesh, np.full((3, 3), 300.0), steel)
    with pytest.raises(ValueError, match=r"temperature array has 10 values; expected 9 \(P1 vertices\) or 25 \(P2 dofs\)"):
        solve_thermoelastic(mesh, np.full(10, 300.0), steel)
    bad = np.full(9, 300.0)
    bad[4] = np.nan
    with pytest.raises(ValueError, match="temperature contains non-finite values"):
        solve_thermoelastic(mesh, bad, steel)


def test_a_heat_solution_must_live_on_the_same_mesh(steel):
    bcs = [FixedTemperature("left", 300.0), FixedTemperature("right", 300.0)]
    hs = solve_heat(unit_square_mesh(1), 10.0, bcs, solver="direct")
    with pytest.raises(ValueError, match="temperature: the HeatSolution lives on a different mesh"):
        solve_thermoelastic(unit_square_mesh(2), hs, steel)
    # an equal copy of the mesh (same nodes and cells) is accepted: T = 300 K uniform,
    # T_ref = 293.15 K -> eps = alpha * 6.85 K
    sol = solve_thermoelastic(unit_square_mesh(1), hs, steel, solver="direct")
    a = steel.thermal_expansion_per_k
    assert sol.strain(np.array([[0.3], [0.3]]))[0] == pytest.approx(a * 6.85, rel=RT)


def test_solver_argument_errors(steel):
    mesh = unit_square_mesh(1)
    with pytest.raises(TypeError, match=r"fixed entries must be boundary names or FixedDisplacement; got 3"):
        solve_thermoelastic(mesh, 300.0, steel, fixed=["left", 3])
    with pytest.raises(ValueError, match=r"plane = 'shell'"):
        solve_thermoelastic(mesh, 300.0, steel, plane="shell")
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(ValueError, match=r"t_ref = .* K out of range: must be > 0 K"):
            solve_thermoelastic(mesh, 300.0, steel, t_ref=bad)
    # just above the limit is accepted
    assert solve_thermoelastic(mesh, 300.0, steel, t_ref=1e-300, solver="direct").t_ref == 1e-300
    with pytest.raises(ValueError, match=r"body_force returned shape \(3, 12\); expected \(2, N\)"):
        # unit_square_mesh(1): 8 triangles x 3 quadrature points (order 2) = 24; (3, 12) is wrong
        solve_thermoelastic(mesh, 300.0, steel, body_force=lambda x: np.zeros((3, 12)))
    with pytest.raises(ValueError, match=r"body_force returned shape \(3, 24\)"):
        solve_thermoelastic(mesh, 300.0, steel, body_force=lambda x: np.zeros((3, x.shape[1])))
    with pytest.raises(TypeError, match=r"periodicity must be a Periodicity; got 0.5"):
        solve_thermoelastic(mesh, 300.0, steel, periodicity=0.5)


def test_polar_components_are_undefined_at_the_centre(steel):
    sol = solve_thermoelastic(unit_square_mesh(1), 300.0, steel, solver="direct")
    with pytest.raises(ValueError, match="radial/circumferential components undefined at the centre point"):
        sol.radial_displacement(np.array([[0.5], [0.5]]), center=(0.5, 0.5))
    with pytest.raises(ValueError, match="undefined at the centre point"):
        sol.hoop_stress(np.array([[0.2, 0.0], [0.3, 0.0]]))
