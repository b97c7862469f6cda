"""Planetary model: linear limit, modes, energy, friction power, Jacobian, parameters."""
import dataclasses

import numpy as np
import pytest

from planetherm.dynamics import (MeshStiffness, friction_power, integrate, linear_matrices,
                                 mechanical_energy, mesh_quantities, natural_frequencies,
                                 pack_parameters, planetary_jacobian, planetary_rhs,
                                 reference_parameters, static_state, switch_phases,
                                 with_parameter)
from planetherm.errors import InputError

from dynamics_helpers import linear_parameters, rattling_parameters


def _jac(p, t, y):
    J = np.zeros((y.size, y.size))
    planetary_jacobian(t, y, p, J)
    return J


def test_jacobian_matches_finite_differences():
    params = rattling_parameters(omega=1.1)
    p = pack_parameters(params)
    rng = np.random.default_rng(1)
    for t in (0.3, 2.0, 4.1):
        y = static_state(params) + 0.3 * rng.standard_normal(8)
        J = _jac(p, t, y)
        Jn = np.zeros_like(J)
        for k in range(y.size):
            e = np.zeros_like(y)
            e[k] = 1e-7
            a, b = np.zeros_like(y), np.zeros_like(y)
            planetary_rhs(t, y + e, p, a)
            planetary_rhs(t, y - e, p, b)
            Jn[:, k] = (a - b) / 2e-7
        np.testing.assert_allclose(J, Jn, atol=1e-6)


def test_static_state_is_equilibrium_for_constant_stiffness():
    params = dataclasses.replace(linear_parameters(), omega=0.7)
    sp = dataclasses.replace(params.sun_planet, transmission_error_cos_m=(),
                             transmission_error_sin_m=(), half_backlash_m=2e-6)
    params = dataclasses.replace(params, sun_planet=sp)
    p = pack_parameters(params)
    d = np.zeros(8)
    planetary_rhs(0.4, static_state(params), p, d)
    np.testing.assert_allclose(d, 0.0, atol=1e-12)


@pytest.mark.parametrize("n_planets", [3, 4, 5])
def test_natural_frequencies_and_planetary_mode_structure(n_planets):
    params = linear_parameters(n_planets=n_planets, damping_ratio=0.0)
    p = pack_parameters(params)
    m = n_planets + 1
    A = _jac(p, 0.0, static_state(params))[m:, :m]
    w_rel = np.sort(np.sqrt(np.linalg.eigvals(-A).real))
    w_abs, modes = natural_frequencies(params)
    np.testing.assert_allclose(w_rel, np.sort(w_abs), rtol=1e-10)
    # Lin & Parker (1999): torsional rotational modes (distinct) and one planet-mode frequency of
    # multiplicity N − 1 in which sun and carrier do not move
    groups = np.split(np.sort(w_abs), np.nonzero(np.diff(np.sort(w_abs)) > 1e-8)[0] + 1)
    mult = sorted(len(g) for g in groups)
    assert mult == [1, 1, n_planets - 1]
    w_planet = [g for g in groups if len(g) == n_planets - 1][0][0]
    for k in np.nonzero(np.abs(w_abs - w_planet) < 1e-8)[0]:
        v = modes[:, k]
        assert abs(v[0]) < 1e-8 * np.abs(v).max() and abs(v[-1]) < 1e-8 * np.abs(v).max()
        assert abs(v[1:-1].sum()) < 1e-8 * np.abs(v).max()


def test_linear_forced_response_equals_analytic_amplitude():
    params = linear_parameters(n_planets=3, damping_ratio=0.05, te_m=1e-6)
    params = dataclasses.replace(params, omega=0.83)
    p = pack_parameters(params)
    Om, T = params.omega, params.mesh_period
    n = params.n_planets
    M, K, C = linear_matrices(params)
    a = params.sun_planet.transmission_error_cos_m[0] / params.reference_length
    g = [np.r_[1.0, -np.eye(n)[i], -1.0] for i in range(n)]
    rhs = sum((K_sp + 1j * Om * c_sp) * a * gi for gi, K_sp, c_sp in
              zip(g, [params.sun_planet.stiffness.mean / params.reference_stiffness] * n,
                  [p[8]] * n))
    X = np.linalg.solve(-Om ** 2 * M + 1j * Om * C + K, rhs)
    d_analytic = np.array([gi @ X - a for gi in g])  # complex amplitude of δ_si
    te = np.linspace(300 * T, 310 * T, 10 * 64, endpoint=False)
    sol = integrate(planetary_rhs, static_state(params), (0.0, te[-1] + T), p, t_eval=te,
                    rtol=1e-10, atol=1e-12)
    d = mesh_quantities(p, te, sol.y).deflection_all[0]
    d_num = 2.0 * np.mean(d * np.exp(-1j * Om * te)[:, None], axis=0)
    np.testing.assert_allclose(d_num, d_analytic, rtol=1e-6)


def test_undamped_frictionless_free_vibration_conserves_energy():
    params = reference_parameters(damping_ratio=0.0, friction_coefficient=0.0,
                                  sun_torque_n_m=0.0,
                                  sun_planet_stiffness=MeshStiffness.constant(6e8),
                                  planet_ring_stiffness=MeshStiffness.constant(7e8))
    p = pack_parameters(params)
    y0 = np.zeros(8)
    y0[0], y0[1], y0[4], y0[6] = 3.0, -1.5, 0.2, -0.1  # beyond the backlash: impacts
    te = np.linspace(0.0, 300.0, 3001)
    sol = integrate(planetary_rhs, y0, (0.0, 300.0), p, t_eval=te, rtol=1e-11, atol=1e-13)
    E = mechanical_energy(params, te, sol.y)
    mq = mesh_quantities(p, te, sol.y)
    assert np.mean(mq.dead_zone_all == 0.0) > 0.05  # separations happened
    assert np.ptp(E) / E[0] < 1e-6  # measured 4e-8 (error control across the backlash kinks)


def test_friction_power_never_positive():
    params = rattling_parameters(omega=0.9, friction_coefficient=0.08)
    p = pack_parameters(params)
    T = params.mesh_period
    te = np.linspace(100 * T, 110 * T, 4001)
    sol = integrate(planetary_rhs, static_state(params), (0.0, 110 * T), p, t_eval=te,
                    switch_period=T, switch_phases=switch_phases(params))
    P_nom = friction_power(params, te, sol.y, include_vibration=False)
    assert P_nom.max() <= 1e-14 and P_nom.min() < 0.0
    # with the vibration velocities too, wherever the nominal sliding dominates
    P = friction_power(params, te, sol.y)
    assert np.mean(P <= 1e-14) > 0.95
    # a sign error in the friction forces would make it positive
    bad = p.copy()
    bad[7] = -bad[7]  # friction coefficient slot of the packed vector
    assert friction_power(params, te, sol.y, include_vibration=False, packed=bad).max() > 0.0


def test_switch_phases_and_stiffness_wave():
    params = reference_parameters()
    k = params.sun_planet.stiffness
    eps = params.sun_planet.contact_ratio
    assert k(0.1 * (eps - 1)) == pytest.approx(1.75 * k(0.99))
    assert k.mean == pytest.approx(14e9 * 0.03 * (0.75 * eps + 0.25))
    ph = switch_phases(params)
    assert np.any(np.isclose(ph, eps - 1.0))
    assert params.sun_planet.s_c_m > params.sun_planet.s_a_m


def test_parameter_replacement_and_validation():
    params = reference_parameters()
    q = with_parameter(params, "backlash", 40e-6)
    assert q.sun_planet.half_backlash_m == 40e-6 and q.planet_ring.half_backlash_m == 40e-6
    w = 2 * np.pi * 5000 / 60
    assert with_parameter(params, "sun_speed_rad_per_s", w).sun_speed_from_omega() == \
        pytest.approx(w)
    with pytest.raises(InputError):
        with_parameter(params, "no_such_field", 1.0)
    with pytest.raises(InputError):
        dataclasses.replace(params, omega=-1.0)
    with pytest.raises(InputError):
        MeshStiffness.sampled((0.0, 0.5), (1.0, 2.0))


def test_builder_from_geometry_matches_reference_set():
    geometry = pytest.importorskip("planetherm.geometry")
    case = pytest.importorskip("planetherm.case")
    if not hasattr(geometry, "mesh_geometry") or not hasattr(case, "load_case"):
        pytest.skip("geometry/case not available")
    from planetherm.dynamics import planetary_parameters

    c = case.load_case()
    built = planetary_parameters(c.gearset, c.material, sun_torque_n_m=100.0)
    ref = reference_parameters()
    for name in ("s_a_m", "s_c_m", "loa_length_m", "base_pitch_m", "contact_ratio"):
        assert getattr(built.sun_planet, name) == pytest.approx(getattr(ref.sun_planet, name),
                                                                rel=1e-9, abs=1e-12), name
        assert getattr(built.planet_ring, name) == pytest.approx(
            getattr(ref.planet_ring, name), rel=1e-9, abs=1e-12), name
    assert built.sun_mass_kg == pytest.approx(ref.sun_mass_kg)
    assert built.carrier_mass_kg == pytest.approx(ref.carrier_mass_kg)


def _ramp_stiffness(k0):
    """k(φ) = k0 (1 + φ/2) on [0, 1): invertible, so the model's stiffness reveals its phase."""
    return MeshStiffness.sampled((0.0, 1.0), (k0, 1.5 * k0))


def _circular_gap(a, b):
    d = np.mod(np.asarray(a, float) - np.asarray(b, float), 1.0)
    return np.minimum(d, 1.0 - d)


@pytest.mark.parametrize("which", ["reference", "sequential"])
def test_mesh_phases_at_t0_equal_geometry_phasing(which):
    """The compiled model's mesh phase of every planet at τ = 0 is geometry's MeshPhasing
    (absolute phases at t = 0), and planet 1's ring–sun phase difference is ph.ring_sun."""
    geometry = pytest.importorskip("planetherm.geometry")
    case = pytest.importorskip("planetherm.case")
    from planetherm.dynamics import planetary_parameters

    c = case.load_case()
    gs = c.gearset if which == "reference" else geometry.GearSet(
        z_sun=25, z_planet=35, z_ring=95, n_planets=4)
    ph = geometry.mesh_phasing(gs)
    if which == "sequential":
        assert np.ptp(ph.delay) > 0.1  # the planets really are phased sequentially
    k0 = 5.0e8
    params = planetary_parameters(gs, c.material, sun_torque_n_m=100.0,
                                  sun_planet_stiffness=_ramp_stiffness(k0),
                                  planet_ring_stiffness=_ramp_stiffness(k0))
    p = pack_parameters(params)
    n = params.n_planets
    mq = mesh_quantities(p, np.zeros(1), static_state(params, p)[None, :])
    kbar = params.reference_stiffness
    phase = (mq.stiffness_all[:, 0, :] * kbar / k0 - 1.0) / 0.5  # (mesh, planet)
    assert phase.shape == (2, n)
    np.testing.assert_array_less(_circular_gap(phase[0], ph.sun_planet), 1e-9)
    np.testing.assert_array_less(_circular_gap(phase[1], ph.planet_ring), 1e-9)
    assert _circular_gap(phase[1, 0] - phase[0, 0], ph.ring_sun) < 1e-9
    # and the phases advance by one per mesh period: half a period later they read +0.5
    mq2 = mesh_quantities(p, np.array([0.5 * params.mesh_period]),
                          static_state(params, p)[None, :])
    phase2 = (mq2.stiffness_all[:, 0, :] * kbar / k0 - 1.0) / 0.5
    np.testing.assert_array_less(_circular_gap(phase2[0], np.add(ph.sun_planet, 0.5)), 1e-9)
    np.testing.assert_array_less(_circular_gap(phase2[1], np.add(ph.planet_ring, 0.5)), 1e-9)


def test_fused_tangent_equals_rhs_and_jacobian_product():
    """planetary_tangent(t, [y, v]) = [f(t, y), J(t, y) v] (friction, TE, contact loss)."""
    from planetherm.dynamics.model import planetary_tangent

    rng = np.random.default_rng(7)
    for params in (rattling_parameters(omega=1.1), linear_parameters()):
        p = pack_parameters(params)
        for t in (0.3, 2.0, 4.1, 7.7):
            y = static_state(params) + 0.3 * rng.standard_normal(8)
            v = rng.standard_normal(8)
            f = np.zeros(8)
            planetary_rhs(t, y, p, f)
            out = np.zeros(16)
            planetary_tangent(t, np.concatenate([y, v]), p, out)
            np.testing.assert_allclose(out[:8], f, rtol=1e-13, atol=1e-13)
            np.testing.assert_allclose(out[8:], _jac(p, t, y) @ v, rtol=1e-12, atol=1e-12)


def test_fused_variational_lle_equals_jacobian_lle():
    from planetherm.dynamics import periodic_run, switch_phases
    from planetherm.dynamics.model import planetary_tangent

    params = rattling_parameters(omega=1.3)
    p = pack_parameters(params)
    T = params.mesh_period
    kw = dict(n_skip=40, n_plain=20, lyapunov="variational", jac=planetary_jacobian,
              switch_period=T, switch_phases=switch_phases(params))
    a = periodic_run(planetary_rhs, static_state(params), p, T, 100, **kw)
    b = periodic_run(planetary_rhs, static_state(params), p, T, 100,
                     variational_rhs=planetary_tangent, **kw)
    # same equations, same steps; only the rounding order differs
    assert a.nfev == b.nfev
    assert a.lle == pytest.approx(b.lle, rel=1e-6, abs=1e-10)
    np.testing.assert_allclose(a.strobe, b.strobe, rtol=1e-8, atol=1e-10)


def _te(mesh, phi):
    """e(φ) = Σ a_h cos 2πhφ + b_h sin 2πhφ (parameters docstring), in metres."""
    h = np.arange(1, len(mesh.transmission_error_cos_m) + 1)
    arg = 2 * np.pi * np.outer(phi, h)
    return (np.cos(arg) @ np.asarray(mesh.transmission_error_cos_m)
            + np.sin(arg) @ np.asarray(mesh.transmission_error_sin_m))


def _twenty_harmonic_set(omega=1.3):
    """Rattling set with a 20-harmonic Fourier stiffness (as the run's chain stiffness) and a
    two-harmonic TE on both meshes."""
    params = rattling_parameters(omega=omega)
    rng = np.random.default_rng(3)
    k0 = params.sun_planet.stiffness.mean
    st = MeshStiffness.fourier(k0, 0.1 * k0 * rng.standard_normal(20) / np.arange(1, 21),
                               0.1 * k0 * rng.standard_normal(20) / np.arange(1, 21))
    sp = dataclasses.replace(params.sun_planet, stiffness=st, transmission_error_cos_m=(3e-6, 1e-6),
                             transmission_error_sin_m=(1e-6, -5e-7))
    pr = dataclasses.replace(params.planet_ring, stiffness=st.scaled(1.2),
                             transmission_error_cos_m=(2e-6,), transmission_error_sin_m=(1e-6,))
    return dataclasses.replace(params, sun_planet=sp, planet_ring=pr)


def test_stiffness_and_te_waves_equal_their_series_after_many_mesh_periods():
    """κ(t) and δ from the packed model (one cos/sin pair of Ωt per evaluation, each mesh's angle
    by the addition theorem; the stiffness harmonics from one recurrence-built basis of Ωt and
    phase-rotated coefficients) against MeshStiffness.__call__ and the TE series evaluated with
    numpy's cos/sin of every harmonic, up to 10⁴ mesh periods (where Ωt/2π is large)."""
    params = _twenty_harmonic_set()
    p = pack_parameters(params)
    n, T, bc = params.n_planets, params.mesh_period, params.reference_length
    kbar = params.reference_stiffness
    t = np.concatenate([np.linspace(0, 3 * T, 97), 1e4 * T + np.linspace(0, T, 31)])
    y = static_state(params, p)
    Y = np.tile(y, (t.size, 1))
    mq = mesh_quantities(p, t, Y)
    for j, (mesh, gam) in enumerate(((params.sun_planet, params.sun_planet_phases),
                                     (params.planet_ring, params.planet_ring_phases))):
        for i in range(n):
            phi = np.mod(params.omega * t / (2 * np.pi) - gam[i], 1.0)
            np.testing.assert_allclose(mq.stiffness_all[j][:, i], mesh.stiffness(phi) / kbar,
                                       rtol=1e-10)
            x = y[0] - y[1 + i] if j == 0 else y[1 + i]
            np.testing.assert_allclose(mq.deflection_all[j][:, i], x - _te(mesh, phi) / bc,
                                       rtol=0, atol=1e-10 * max(1.0, abs(x)))


def test_switching_functions_are_the_backlash_boundaries():
    """planetary_switching = (δ_s − b_s, δ_s + b_s, δ_r − b_r, δ_r + b_r) per planet, with δ by
    hand from model.md §9 (δ_si = z − w_i − e_si, δ_ri = w_i − e_ri) and the TE series."""
    from planetherm.dynamics.model import planetary_switching

    params = _twenty_harmonic_set()
    p = pack_parameters(params)
    n, bc = params.n_planets, params.reference_length
    b_s = params.sun_planet.backlash_per_planet(n) / bc
    b_r = params.planet_ring.backlash_per_planet(n) / bc
    rng = np.random.default_rng(11)
    for _ in range(6):
        y = static_state(params, p) + 0.5 * rng.standard_normal(2 * n + 2)
        t = float(rng.uniform(0, 500 * params.mesh_period))
        g = np.zeros(4 * n)
        planetary_switching(t, y, p, g)
        cyc = params.omega * t / (2 * np.pi)
        for i in range(n):
            e_s = _te(params.sun_planet, [cyc - params.sun_planet_phases[i]])[0] / bc
            e_r = _te(params.planet_ring, [cyc - params.planet_ring_phases[i]])[0] / bc
            d_s, d_r = y[0] - y[1 + i] - e_s, y[1 + i] - e_r
            np.testing.assert_allclose(g[4 * i:4 * i + 4],
                                       [d_s - b_s[i], d_s + b_s[i], d_r - b_r[i], d_r + b_r[i]],
                                       rtol=1e-12, atol=1e-12)
