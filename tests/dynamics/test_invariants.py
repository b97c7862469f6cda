"""Dynamics invariants that a wrong model breaks: back-side contact, planet phasing from an
independent derivation, state continuation through a fold (hysteresis with harmonic-balance
references)."""
import dataclasses
import math

import numpy as np
import pytest

import planetherm
from planetherm.dynamics import (IndexSweep, MeshStiffness, bifurcation, mesh_quantities, pack_parameters,
                                 planetary_parameters, planetary_rhs, reference_parameters)
from planetherm.geometry import mesh_phasing

from dynamics_helpers import hardening_duffing


# ---------------------------------------------------------------------------------------------
# back-side contact
# ---------------------------------------------------------------------------------------------
def _accelerations(params, delta_bar):
    """d(y')/dτ of the dimensionless model at rest with every sun–planet deflection = δ̄ (all
    w_i = 0, so every planet–ring mesh sits at δ = 0, inside its dead zone)."""
    p = pack_parameters(params)
    n = params.n_planets
    y = np.zeros(2 * (n + 1))
    y[0] = delta_bar
    d = np.zeros_like(y)
    planetary_rhs(0.0, y, p, d)
    return d[n + 1:].copy()


def test_back_side_contact_force_mirrors_the_drive_side():
    # Dead zone (model.md §9): F = k(δ − b) for δ > b, 0 for |δ| ≤ b, k(δ + b) for δ < −b. With
    # constant stiffness, no friction, no TE and zero velocities the accelerations are affine in
    # the three equal SP forces: a(δ) = a(0) + F(δ)·v. Hence a(b + ε) − a(0) = −[a(−b − ε) − a(0)]
    # ≠ 0, and a(±(b − ε)) = a(0) (no force inside the backlash).
    params = reference_parameters(half_backlash_m=30e-6, friction_coefficient=0.0, damping_ratio=0.05,
                                  sun_planet_stiffness=MeshStiffness.constant(5e8),
                                  planet_ring_stiffness=MeshStiffness.constant(6e8))
    b = params.sun_planet.half_backlash_m / params.reference_length
    a0 = _accelerations(params, 0.0)
    for eps in (0.1 * b, 0.7 * b):
        drive = _accelerations(params, b + eps) - a0
        back = _accelerations(params, -b - eps) - a0
        assert np.max(np.abs(drive)) > 1e-3 * np.max(np.abs(a0) + 1.0)
        assert np.allclose(back, -drive, rtol=1e-9, atol=1e-12)
        # F ∝ the penetration beyond the backlash: doubling ε doubles the change
    assert np.allclose(_accelerations(params, -b - 0.2 * b) - a0, 2 * (_accelerations(params, -b - 0.1 * b) - a0),
                       rtol=1e-9, atol=1e-12)
    for inside in (0.9 * b, -0.9 * b):
        assert np.allclose(_accelerations(params, inside), a0, rtol=0, atol=1e-14)


# ---------------------------------------------------------------------------------------------
# phasing: a sequentially phased set, lags from tooth passage (not from the code's formula)
# ---------------------------------------------------------------------------------------------
def _passage_lags(z_sun, z_ring, n):
    """Mesh lags of planet i behind planet 1 (fractions of a mesh period), from tooth passage in
    the carrier frame: the sun turns counter-clockwise, so the next sun tooth reaches planet i
    (at ψ_i = 2πi/N) after frac(z_s ψ_i/2π) tooth pitches; the ring turns clockwise, so its next
    tooth reaches ψ_i after ceil(z_r ψ_i/2π) − z_r ψ_i/2π = frac(−z_r ψ_i/2π) pitches; both meshes
    pass one tooth per mesh period (Parker & Lin, J. Mech. Des. 126 (2004) 365, eqs. 1–2)."""
    i = np.arange(n)
    sun = np.array([(z_sun * k / n) % 1.0 for k in i])
    ring = np.array([math.ceil(z_ring * k / n) - z_ring * k / n for k in i])
    return sun, ring


def _lag_differences(phases):
    """Lags of planet i relative to planet 1 from model phases (lags γ_i, φ_i = frac(Ωτ/2π − γ_i))."""
    g = np.asarray(phases, float)
    return np.mod(g - g[0], 1.0)


def _close_mod1(a, b, tol=1e-9):
    d = np.mod(np.asarray(a) - np.asarray(b) + 0.5, 1.0) - 0.5
    return np.all(np.abs(d) < tol)


def test_phasing_of_a_sequentially_phased_set():
    # 22/35/92, N = 3: (z_s + z_r)/N = 38 (assembly), z_s/N = 7 1/3 → sequential phasing with
    # lags 0, 1/3, 2/3 on both meshes (Parker & Lin's case z_s/N ∉ ℤ); a sign error in either
    # mesh's lag gives 0, 2/3, 1/3.
    case = planetherm.load_case()
    gs = dataclasses.replace(case.gearset, z_sun=22, z_planet=35, z_ring=92)
    sun, ring = _passage_lags(22, 92, 3)
    assert _close_mod1(sun, [0, 1 / 3, 2 / 3]) and _close_mod1(ring, [0, 1 / 3, 2 / 3])
    ph = mesh_phasing(gs)
    # MeshPhasing holds phases at t = 0 (advancing with time): a lag γ lowers the phase by γ
    assert _close_mod1(np.mod(ph.sun_planet[0] - ph.sun_planet, 1.0), sun)
    assert _close_mod1(np.mod(ph.planet_ring[0] - ph.planet_ring, 1.0), ring)
    params = planetary_parameters(gs, case.material, sun_torque_n_m=100.0)
    assert _close_mod1(_lag_differences(params.sun_planet_phases), sun)
    assert _close_mod1(_lag_differences(params.planet_ring_phases), ring)


@pytest.mark.parametrize("n_planets", [3, 4, 5])
def test_reference_parameters_phasing_from_tooth_passage(n_planets):
    # 24/96: N = 3, 4 in phase; N = 5: z_s/N = 4.8, lags 0, 0.8, 0.6, 0.4, 0.2 (sun and ring alike)
    sun, ring = _passage_lags(24, 96, n_planets)
    p = reference_parameters(n_planets=n_planets)
    assert _close_mod1(_lag_differences(p.sun_planet_phases), sun)
    assert _close_mod1(_lag_differences(p.planet_ring_phases), ring)
    if n_planets == 5:
        assert _close_mod1(sun, [0, 0.8, 0.6, 0.4, 0.2])


# ---------------------------------------------------------------------------------------------
# continuation: hysteresis of a hardening Duffing oscillator
# ---------------------------------------------------------------------------------------------
ZETA, BETA, FORCE = 0.02, 0.5, 0.08


def _harmonic_balance_amplitudes(omega):
    """One-term harmonic balance x = A cos(ωt − φ): [(1 − ω² + ¾βA²)² + (2ζω)²] A² = F², a cubic in
    u = A² (Nayfeh & Mook, Nonlinear Oscillations (1979) §4.1). Returns the real positive roots."""
    c = 0.75 * BETA
    k = 1 - omega ** 2
    roots = np.roots([c * c, 2 * k * c, k * k + (2 * ZETA * omega) ** 2, -FORCE ** 2])
    u = np.sort(roots[(np.abs(roots.imag) < 1e-12) & (roots.real > 0)].real)
    return np.sqrt(u)


def test_up_and_down_sweeps_follow_the_two_branches_through_the_fold():
    # Between the two folds (ω ≈ 1.12 … 1.35 here) the hardening Duffing oscillator has two
    # stable periodic orbits. An up-sweep that carries its state stays on the large branch until
    # the upper fold, a down-sweep on the small one until the lower fold; without continuation
    # both start from rest at every point and coincide. References: harmonic balance. Tolerance:
    # the one-term balance neglects the third harmonic, A_3 ≈ βA³/(4(9ω² − 1)) ≤ 0.05 here, and
    # the strobe amplitude √(x² + (v/ω)²) is off by at most ~(1 + 3)A_3 → 4·A_3 + 1e-3.
    omegas = np.round(np.arange(0.95, 1.551, 0.04), 10)
    folds = [w for w in np.arange(0.9, 1.6, 0.001)
             if _harmonic_balance_amplitudes(w).size != _harmonic_balance_amplitudes(w + 0.001).size]
    fac = IndexSweep(hardening_duffing, (ZETA, BETA, FORCE, 1.0), 3, 0.0, (0.0, 0.0), period_index=3)
    kw = dict(executor="serial", chunks=1, n_transient=300, n_record=8, n_dense=1, lyapunov=None,
              rtol=1e-8, atol=1e-10)
    up = bifurcation(fac, omegas, parameter="omega", direction="up", **kw)
    down = bifurcation(fac, omegas, parameter="omega", direction="down", **kw)

    def amplitude(res, j):
        s = res.strobe[j]
        return float(np.mean(np.hypot(s[:, 0], s[:, 1] / omegas[j])))

    bistable = 0
    for j, w in enumerate(omegas):
        roots = _harmonic_balance_amplitudes(w)
        if min(abs(w - f) for f in folds) < 0.05:
            continue   # next to a fold the approach to the orbit is slow (a ghost): not asserted
        a_up, a_down = amplitude(up, j), amplitude(down, j)
        a3 = BETA * roots.max() ** 3 / (4 * (9 * w * w - 1))
        tol = 4 * a3 + 1e-3
        if roots.size == 3:   # two stable branches and the unstable middle one
            bistable += 1
            assert abs(a_up - roots[2]) <= tol, (w, a_up, roots)
            assert abs(a_down - roots[0]) <= tol, (w, a_down, roots)
        else:
            assert abs(a_up - roots[0]) <= tol and abs(a_down - roots[0]) <= tol, (w, a_up, a_down, roots)
    assert len(folds) == 2 and bistable >= 3   # the sweep really crosses the hysteresis interval


# ---------------------------------------------------------------------------------------------
# mesh damping reaches the equations of motion
# ---------------------------------------------------------------------------------------------
def _velocity_response(params, zd, wd):
    """Change of d(y')/dτ from rest when the state has only velocities z̄' = zd, w̄_i' = wd."""
    p = pack_parameters(params)
    n = params.n_planets
    y = np.zeros(2 * (n + 1))
    d0, d1 = np.zeros_like(y), np.zeros_like(y)
    planetary_rhs(0.0, y, p, d0)
    y[n + 1], y[n + 2:] = zd, wd
    planetary_rhs(0.0, y, p, d1)
    return (d1 - d0)[n + 1:]


def _damped_constant_meshes(zeta=0.06):
    """No backlash or friction, constant k_sp = 5e8 and k_pr = 7e8 N/m, damping ratio ζ; with the
    dimensionless planet–ring damping c̄_pr = 2ζ√(k_pr m_p)/(m_e ω_n) (dynamics/model.py docstring)."""
    params = reference_parameters(half_backlash_m=0.0, friction_coefficient=0.0, damping_ratio=zeta,
                                  sun_planet_stiffness=MeshStiffness.constant(5e8),
                                  planet_ring_stiffness=MeshStiffness.constant(7e8))
    c_pr = 2 * zeta * math.sqrt(7e8 * params.planet_mass_kg) / (params.equivalent_mass_kg
                                                                  * params.natural_frequency_rad_per_s)
    return params, zeta, c_pr


def test_mesh_damping_forces_in_the_equations_of_motion():
    # model.md §9: ζ = c/(2 m_e ω_n), ω_n = √(k̄/m_e), k̄ = mean k_sp → dimensionless SP damping
    # c̄_sp = c/(m_e ω_n) = 2ζ. Planet–ring: c = 2ζ√(k_pr m_p) (dynamics/model.py docstring) →
    # c̄_pr = 2ζ√(k_pr m_p)/(m_e ω_n). With no backlash (b = 0: f = 0 at δ = 0) only damping
    # acts at rest: z̄' = v loads every SP mesh with F̄ = c̄_sp v, so (relative coordinates,
    # z̈ = ẍ_s − 2ẍ_c, ẅ_i = ẍ_pi − ẍ_c) Δz̄'' = −(m_e/m_s) N F̄ − 2(m_e/m_c) N F̄ and
    # Δw̄_i'' = (m_e/m_p) F̄ − (m_e/m_c) N F̄; z̄' = w̄' = v loads only the PR meshes.
    params, zeta, c_pr = _damped_constant_meshes()
    n, me = params.n_planets, params.equivalent_mass_kg
    ms, mp, mc = params.sun_mass_kg, params.planet_mass_kg, params.carrier_mass_kg
    assert params.reference_stiffness == pytest.approx(5e8, rel=1e-12)
    v = 0.3
    f = 2 * zeta * v
    a = _velocity_response(params, v, 0.0)
    assert a[0] == pytest.approx(-(me / ms) * n * f - 2 * (me / mc) * n * f, rel=1e-9)
    assert np.allclose(a[1:], (me / mp) * f - (me / mc) * n * f, rtol=1e-9, atol=0)
    f = c_pr * v
    a = _velocity_response(params, v, v)
    # PR meshes only: m_p ẍ_pi = −F_r, m_c ẍ_c = +N F_r → ẅ_i = −(m_e/m_p)F̄ − (m_e/m_c)N F̄, z̈ = −2(m_e/m_c)N F̄
    assert a[0] == pytest.approx(-2 * (me / mc) * n * f, rel=1e-9)
    assert np.allclose(a[1:], -(me / mp) * f - (me / mc) * n * f, rtol=1e-9, atol=0)


def test_mesh_quantities_report_each_meshs_deflection_rate_and_force():
    # the post-processed mesh table (mesh_quantities) against model.md §9 by hand, without
    # backlash (f = δ) or transmission error: δ̄_s = z̄ − w̄_i, δ̄_r = w̄_i and their rates from
    # z̄', w̄_i'; F̄ = κ f + c̄ δ̄' with κ = k/k̄ (1 for SP, 7/5 for PR), c̄_sp = 2ζ and
    # c̄_pr = 2ζ√(k_pr m_p)/(m_e ω_n) (the damping of the test above)
    params, zeta, c_pr = _damped_constant_meshes()
    n = params.n_planets
    z, w, zd, wd = 0.2, 0.05, 0.3, -0.1
    y = np.concatenate([[z], np.full(n, w), [zd], np.full(n, wd)])
    q = mesh_quantities(pack_parameters(params), [0.0], y[None, :])
    sp, pr = q.mesh("sun_planet"), q.mesh("planet_ring")
    for name, d, delta, rate, kap, c in (("SP", sp, z - w, zd - wd, 1.0, 2 * zeta), ("PR", pr, w, wd, 1.4, c_pr)):
        for field, value in (("deflection", delta), ("deflection_rate", rate), ("stiffness", kap),
                             ("force", kap * delta + c * rate)):
            np.testing.assert_allclose(d[field], np.full((1, n), value), rtol=1e-12, atol=0,
                                       err_msg=f"{name} {field}")
