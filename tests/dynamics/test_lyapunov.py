"""Largest Lyapunov exponent, generic ODEs."""
import numpy as np
import pytest

from planetherm.dynamics import largest_lyapunov, ode_function, ode_jacobian

from dynamics_helpers import LORENZ_LLE, LORENZ_P, lorenz, lorenz_jac


@pytest.mark.parametrize("method", ["variational", "benettin"])
def test_lorenz_lle_matches_sprott(method):
    res = largest_lyapunov(lorenz, [1.0, 1.0, 1.0], LORENZ_P, t_transient=50.0,
                           t_average=2000.0, renormalization_interval=1.0, jac=lorenz_jac,
                           method=method)
    assert res.lle == pytest.approx(LORENZ_LLE, abs=0.02)


@ode_function
def damped_oscillator(t, y, p, d):
    d[0] = y[1]
    d[1] = -y[0] - 2.0 * p[0] * y[1]


@ode_jacobian
def damped_oscillator_jac(t, y, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -1.0
    J[1, 1] = -2.0 * p[0]


def test_linear_oscillator_lle_is_minus_zeta_omega():
    zeta = 0.05
    for jac in (damped_oscillator_jac, None):
        res = largest_lyapunov(damped_oscillator, [1.0, 0.0], np.array([zeta]),
                               t_transient=20 * np.pi, t_average=400 * np.pi,
                               renormalization_interval=2 * np.pi, jac=jac, d0=1e-6)
        assert res.lle == pytest.approx(-zeta, rel=1e-3), (jac, res.method)


def test_variational_lle_across_located_backlash_kinks_equals_floquet_exponent():
    """Period-1 rattling orbit (single-sided impacts: every period crosses the backlash kinks):
    the variational LLE with the switching functions steering the steps equals ln|μ|max / T of
    the Floquet multipliers (shooting at rtol 1e-12; test_shooting checks that monodromy
    against finite differences of scipy's DOP853). The dominant multiplier is real and
    separated (|μ| 0.918 against 0.569), so 200 averaged periods leave no finite-time bias
    above 1e-8 — a tangent carried wrongly across the kinks would show at 1e-3 and more."""
    from planetherm.dynamics import periodic_orbit, periodic_run, planetary_system, steady_response

    from dynamics_helpers import rattling_parameters

    system = planetary_system(rattling_parameters(omega=0.7))
    T = system.period
    warm = steady_response(system, n_transient=300, n_record=4, n_dense=32, lyapunov=None)
    orbit = periodic_orbit(system, warm.strobe[-1], rtol=1e-12, atol=1e-14)
    assert orbit.converged
    floquet = np.log(np.max(np.abs(orbit.multipliers)))
    run = periodic_run(system.rhs, orbit.state, system.p, T, 300, n_skip=100, n_plain=50,
                       lyapunov="variational", jac=system.jac,
                       variational_rhs=system.variational_rhs, switch_period=T,
                       switch_phases=system.switch_phases, events=system.events,
                       n_events=system.n_events, rtol=1e-8, atol=1e-11)
    assert run.ncuts > 100  # the kinks were met and located
    assert run.lle * T == pytest.approx(floquet, rel=1e-5)


@ode_function
def uniform_growth(t, y, p, d):
    d[0] = p[0] * y[0]
    d[1] = p[0] * y[1]


@ode_jacobian
def uniform_growth_jac(t, y, p, J):
    J[0, 0] = p[0]
    J[0, 1] = 0.0
    J[1, 0] = 0.0
    J[1, 1] = p[0]


@pytest.mark.parametrize("method", ["variational", "benettin"])
def test_lle_from_a_given_tangent_is_exact_from_the_first_period(method):
    """y' = λ y in the plane: every tangent grows by exactly e^{λT} per period, so with averaging
    from the first period (n_skip = n_plain = 0) the LLE is λ only if the user's tangent (3, 4)
    is normalised by its Euclidean norm 5 (a wrong start length L adds ln(5/L)/(K T))."""
    from planetherm.dynamics import periodic_run

    lam, T, K = -0.5, 1.0, 4
    run = periodic_run(uniform_growth, [1.0, 2.0], np.array([lam]), T, K, n_skip=0, n_plain=0,
                       lyapunov=method, jac=uniform_growth_jac, tangent=[3.0, 4.0], d0=1e-6,
                       rtol=1e-11, atol=1e-14)
    assert run.lle == pytest.approx(lam, abs=1e-8)


@pytest.mark.parametrize("lyapunov", [None, "variational"])
def test_dense_samples_of_a_periodic_run_are_the_harmonic_response(lyapunov):
    """periodic_run's dense samples at t0 + kT + jT/n_dense (and the strobe at the period ends)
    on the linear oscillator x'' + 2ζx' + x = F cos Ωt started on its steady orbit are the closed
    form x = Re[X e^{iΩt}], X = F/(1 − Ω² + 2iζΩ) (tolerance: 100 × rtol of a few periods)."""
    from planetherm.dynamics.lyapunov import periodic_run
    from planetherm.dynamics.oscillators import duffing_system

    zeta, F, Om = 0.05, 0.1, 0.9
    s = duffing_system(zeta=zeta, gamma=0.0, force=F, omega=Om)
    X = F / (1 - Om ** 2 + 2j * zeta * Om)

    def exact(t):
        z = X * np.exp(1j * Om * np.asarray(t))
        return np.stack([z.real, (1j * Om * z).real], axis=-1)

    run = periodic_run(s.rhs, exact(0.0), s.p, s.period, 4, n_skip=1, n_dense=8, rtol=1e-10, atol=1e-12,
                       jac=s.jac if lyapunov else None, lyapunov=lyapunov)
    assert run.dense.shape == (3 * 8, 2)
    np.testing.assert_allclose(run.t_dense, (1 + np.arange(24) / 8) * s.period, rtol=1e-14)
    np.testing.assert_allclose(run.dense, exact(run.t_dense), rtol=0, atol=1e-8 * abs(X) * Om)
    np.testing.assert_allclose(run.strobe, exact(run.t_strobe), rtol=0, atol=1e-8 * abs(X) * Om)
