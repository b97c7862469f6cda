"""Shooting: periodic orbits and Floquet multipliers against closed forms and an independent
monodromy (finite differences of scipy's DOP853 flow)."""
import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from planetherm.dynamics import (MeshStiffness, linear_matrices, mesh_quantities, ode_function,
                                 pack_parameters, planetary_system, reference_parameters,
                                 steady_response)
from planetherm.dynamics.oscillators import duffing_system
from planetherm.dynamics.shooting import monodromy, orbit_samples, periodic_orbit
from planetherm.errors import InputError

from dynamics_helpers import rattling_parameters


def scipy_monodromy(system, y0, k=1, rel_step=1e-5):
    """Independent monodromy: central differences of the flow of solve_ivp(DOP853, rtol 1e-12),
    restarted at every switching instant with the field evaluated strictly inside each piece.

    Step 1e-5 (was 1e-6): across the backlash kinks the flow's error is ~1e-11, i.e. 1e-5 in a
    difference quotient of step 1e-6 (measured on "rattling": a rounding-level change of the
    right-hand side moved M[0, 4] by 1.7e-5 while the variational monodromy at rtol 1e-10,
    1e-12 and 1e-13 agreed to 1.4e-8); at 1e-5 the quotient is within 7e-7 of the rtol-1e-13
    variational one and the O(h²) truncation stays ~1e-10."""
    T = system.period
    ph = np.asarray(system.switch_phases, float)
    sw = np.sort(((np.arange(k)[:, None] + ph[None, :]) * T).ravel())
    edges = np.unique(np.concatenate(([0.0], sw[(sw > 0) & (sw < k * T)], [k * T])))

    def flow(y):
        y = np.array(y, float)
        for a, b in zip(edges[:-1], edges[1:]):
            lo, hi = a + 1e-13 * max(1, a), b - 1e-13 * max(1, b)

            def fun(t, yy):
                out = np.empty_like(yy)
                system.rhs(min(max(t, lo), hi), np.ascontiguousarray(yy), system.p, out)
                return out

            y = solve_ivp(fun, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
        return y

    y0 = np.asarray(y0, float)
    n = y0.size
    M = np.empty((n, n))
    for j in range(n):
        h = rel_step * max(1.0, np.max(np.abs(y0)))
        e = np.zeros(n)
        e[j] = h
        M[:, j] = (flow(y0 + e) - flow(y0 - e)) / (2 * h)
    return M


def test_linear_oscillator_orbit_is_harmonic_response_and_multipliers_are_exp_eigenvalues():
    zeta, F, Om = 0.05, 0.1, 0.9
    orbit = periodic_orbit(duffing_system(zeta=zeta, gamma=0.0, force=F, omega=Om), [0.0, 0.0])
    # closed form of x'' + 2ζx' + x = F cos Ωt: x = Re[X e^{iΩt}], X = F/(1 − Ω² + 2iζΩ)
    X = F / (1 - Om ** 2 + 2j * zeta * Om)
    np.testing.assert_allclose(orbit.state, [X.real, (1j * Om * X).real], rtol=1e-9)
    # multipliers exp(λ T) with λ = −ζ ± i√(1 − ζ²), T = 2π/Ω
    lam = -zeta + 1j * np.sqrt(1 - zeta ** 2)
    mu = np.exp(np.array([lam, lam.conjugate()]) * 2 * np.pi / Om)
    np.testing.assert_allclose(np.sort_complex(orbit.multipliers), np.sort_complex(mu),
                               rtol=1e-8)
    assert orbit.converged and orbit.stable and orbit.iterations <= 3


def _loaded_linear_planetary(omega):
    """Constant stiffness, backlash 5 µm, full torque, first-harmonic TE of 0.2 µm: the meshes
    never leave drive-side contact, so the model is linear (checked below)."""
    p = reference_parameters(half_backlash_m=5e-6, damping_ratio=0.05, friction_coefficient=0.0,
                             sun_planet_stiffness=MeshStiffness.constant(6.0e8),
                             planet_ring_stiffness=MeshStiffness.constant(7.0e8), omega=omega)
    sp = dataclasses.replace(p.sun_planet, transmission_error_cos_m=(0.2e-6,),
                             transmission_error_sin_m=(0.0,))
    return dataclasses.replace(p, sun_planet=sp)


def test_planetary_linear_limit_orbit_and_multipliers_equal_closed_form():
    params = _loaded_linear_planetary(0.83)
    system = planetary_system(params)
    orbit = periodic_orbit(system, system.y0)
    assert orbit.converged
    t, Y = orbit_samples(system, orbit, 256)
    p = pack_parameters(params)
    mq = mesh_quantities(p, t, Y)
    b = params.sun_planet.backlash_per_planet(params.n_planets)[0] / params.reference_length
    assert mq.deflection_all.min() > 1.2 * b  # backlash never reached: the linear limit holds
    # closed form from the independently built absolute-coordinate M, K, C (model.linear_matrices)
    n, Om = params.n_planets, params.omega
    M, K, C = linear_matrices(params)
    a = params.sun_planet.transmission_error_cos_m[0] / params.reference_length
    g = [np.r_[1.0, -np.eye(n)[i], -1.0] for i in range(n)]
    ks = params.sun_planet.stiffness.mean / params.reference_stiffness
    rhs = sum((ks + 1j * Om * p[8]) * a * gi for gi in g)
    Xa = np.linalg.solve(-Om ** 2 * M + 1j * Om * C + K, rhs)
    d_analytic = np.array([gi @ Xa - a for gi in g])
    d_num = 2.0 * np.mean(mq.deflection_all[0] * np.exp(-1j * Om * t)[:, None], axis=0)
    np.testing.assert_allclose(d_num, d_analytic, rtol=1e-7)
    # Floquet multipliers = exp(λ_i T) of the first-order absolute system, rigid mode removed
    m = n + 2
    A = np.block([[np.zeros((m, m)), np.eye(m)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = np.linalg.eigvals(A)
    lam = lam[np.abs(lam) > 1e-8 * np.max(np.abs(lam))]  # the double zero of the rigid mode
    mu_ref = np.exp(lam * params.mesh_period)
    np.testing.assert_allclose(np.sort_complex(orbit.multipliers), np.sort_complex(mu_ref),
                               atol=1e-9)
    assert orbit.stable


@pytest.mark.parametrize("case", ["time-varying stiffness, in contact", "rattling"])
def test_monodromy_equals_independent_scipy_monodromy(case):
    """Time-only switches of the rectangular stiffness wave and friction arms (ISO wave of the
    reference set), and — for "rattling" — contact loss on every mesh: no saltation matrix is
    needed because the field is continuous in the state and the switches depend on time only."""
    if case == "rattling":
        params = rattling_parameters(omega=0.7)
    else:
        params = reference_parameters(sun_torque_n_m=300.0, half_backlash_m=5e-6, omega=0.7)
    system = planetary_system(params)
    warm = steady_response(system, n_transient=300, n_record=4, n_dense=32, lyapunov=None)
    orbit = periodic_orbit(system, warm.strobe[-1])
    assert orbit.converged
    states = steady_response(system, n_transient=0, n_record=1, n_dense=256, lyapunov=None,
                             y0=orbit.state).impacts["sun_planet"]
    expected = "single-sided" if case == "rattling" else "none"
    assert all(s.state == expected for s in states)
    M_ref = scipy_monodromy(system, orbit.state)
    np.testing.assert_allclose(orbit.monodromy, M_ref, atol=2e-6 * np.max(np.abs(M_ref)))
    mu_ref = np.linalg.eigvals(M_ref)
    np.testing.assert_allclose(np.sort(np.abs(orbit.multipliers)), np.sort(np.abs(mu_ref)),
                               atol=1e-5)


def test_unstable_orbit_is_found_and_flagged():
    """At Ω = 1.1 the rattling set settles on a period-4 motion, while shooting from its
    stroboscopic point converges to the coexisting period-1 orbit, which must then be unstable
    (else the brute-force run would have settled on it)."""
    system = planetary_system(rattling_parameters(omega=1.1))
    warm = steady_response(system, n_transient=300, n_record=64, n_dense=16, lyapunov=None)
    assert warm.motion.period != 1
    orbit = periodic_orbit(system, warm.strobe[-1])
    assert orbit.converged and not orbit.stable and orbit.spectral_radius > 1.0
    y_end, _, _ = monodromy(system, orbit.state)
    np.testing.assert_allclose(y_end, orbit.state, atol=1e-8 * max(1, np.abs(orbit.state).max()))


def test_bad_period_multiple_is_rejected():
    with pytest.raises(InputError, match="period_multiple"):
        periodic_orbit(duffing_system(), [0.0, 0.0], period_multiple=0)


def test_finite_difference_monodromy_counts_every_flow_it_integrates():
    """Without a Jacobian the monodromy is central differences of 2n + 1 flows (the base one and
    y0 ± h e_j, h = 1e-6 max(1, |y0_j|)); its f-evaluation count must be theirs summed, each
    counted by the public integrator on the same span and tolerances, and M must equal the
    Jacobian-based monodromy of the same Duffing system to the differences' truncation error."""
    from planetherm.dynamics import integrate

    with_jac = duffing_system(zeta=0.1, gamma=1.0, force=0.3, omega=1.2)
    system = dataclasses.replace(with_jac, jac=None)
    y0 = np.array([0.3, -0.2])
    y_end, M, nfev = monodromy(system, y0, rtol=1e-10, atol=1e-12)
    starts = [y0]
    for j in range(2):
        e = np.zeros(2)
        e[j] = 1e-6 * max(1.0, abs(y0[j]))
        starts += [y0 + e, y0 - e]
    ref = sum(integrate(system.rhs, y, (0.0, system.period), system.p, rtol=1e-10, atol=1e-12).nfev
              for y in starts)
    assert nfev == ref
    _, M_jac, _ = monodromy(with_jac, y0, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(M, M_jac, atol=1e-5 * np.max(np.abs(M_jac)))


@ode_function
def duffing_with_tangent(t, y, p, d):
    """[x, x', v1, v2]' = [f(t, x), J(t, x) v] of planetherm's Duffing (x'' + 2ζx' + αx + γx³ =
    F cos Ωt, p = [ζ, α, γ, F, Ω]), the variational equations written out by hand."""
    d[0] = y[1]
    d[1] = p[3] * np.cos(p[4] * t) - 2.0 * p[0] * y[1] - p[1] * y[0] - p[2] * y[0] * y[0] * y[0]
    d[2] = y[3]
    d[3] = (-p[1] - 3.0 * p[2] * y[0] * y[0]) * y[2] + (-2.0 * p[0]) * y[3]


def test_variational_monodromy_counts_every_flow_it_integrates():
    """With a Jacobian the monodromy integrates the state with one tangent column e_j per column;
    its f-evaluation count must be the n augmented flows' summed, each counted by the public
    integrator on the hand-written augmented system over the same span and tolerances."""
    from planetherm.dynamics import integrate

    system = duffing_system(zeta=0.1, gamma=1.0, force=0.3, omega=1.2)
    y0 = np.array([0.3, -0.2])
    _, _, nfev = monodromy(system, y0, rtol=1e-10, atol=1e-12)
    ref = sum(integrate(duffing_with_tangent, np.concatenate((y0, e)), (0.0, system.period), system.p,
                        rtol=1e-10, atol=1e-12).nfev for e in np.eye(2))
    assert nfev == ref


def test_periodic_orbit_counts_the_settling_flow_and_the_monodromy():
    """Linear Duffing (γ = 0): the periodic orbit is x = Re(X e^{iΩt}), X = F/(1 − Ω² + 2iζΩ), so
    started on it with one settling period Newton converges at the first monodromy. The orbit's
    f-evaluation count must then be the settling flow's plus the n augmented flows' from the
    settled state, each counted by the public integrator at periodic_orbit's tolerances."""
    from planetherm.dynamics import integrate

    zeta, force, omega = 0.1, 0.3, 1.2
    system = duffing_system(zeta=zeta, gamma=0.0, force=force, omega=omega)
    X = force / (1 - omega ** 2 + 2j * zeta * omega)
    guess = np.array([X.real, -omega * X.imag])
    orbit = periodic_orbit(system, guess, n_settle=1, rtol=1e-10, atol=1e-12)
    assert orbit.converged and orbit.iterations == 1
    kw = dict(rtol=1e-10, atol=1e-12)
    settle = integrate(system.rhs, guess, (0.0, system.period), system.p, **kw)
    ref = settle.nfev + sum(integrate(duffing_with_tangent, np.concatenate((settle.y_final, e)),
                                      (0.0, system.period), system.p, **kw).nfev for e in np.eye(2))
    assert orbit.nfev == ref
    # the closed-form orbit, to one period's integration error at rtol 1e-10 (|y| < 1): below the
    # Newton tolerance 1e-9
    np.testing.assert_allclose(orbit.state, guess, rtol=0, atol=1e-9)


def test_an_exact_periodic_orbit_converges_at_zero_tolerance():
    """The documented test is ‖P^k(y) − y‖∞ ≤ tol·max(1, ‖y‖∞), with ≤: the unforced damped
    oscillator's rest state is a fixed point of the flow in exact arithmetic (every stage of the
    integrator is 0), so its residual is exactly 0 and it is a converged orbit even at tol = 0."""
    orbit = periodic_orbit(duffing_system(zeta=0.05, gamma=0.0, force=0.0, omega=1.0), [0.0, 0.0], tol=0.0)
    assert orbit.residual == 0.0
    assert orbit.converged
