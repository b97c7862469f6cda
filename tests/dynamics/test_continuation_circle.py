"""Continuation and shooting on systems with closed-form answers: the equilibria of
x' = −(x² + λ² − 1) (a closed branch, the unit circle, with two folds), a wall in the parameter,
the forced free particle x'' + 2ζx' = F cos Ωt (singular M − I), a constant force (no periodic
orbit), and a finite-time escape (integration failure)."""
from dataclasses import dataclass

import numba
import numpy as np
import pytest

from planetherm.dynamics.continuation import continue_orbits
from planetherm.dynamics.integrator import JAC_SIGNATURE, RHS_SIGNATURE, integrate
from planetherm.dynamics.oscillators import DuffingFactory, duffing_system
from planetherm.dynamics.response import ForcedSystem
from planetherm.dynamics.shooting import monodromy, periodic_orbit
from planetherm.errors import InputError


@numba.njit(RHS_SIGNATURE)
def _circle(t, y, p, d):
    d[0] = -(y[0] * y[0] + p[0] * p[0] - 1.0)


@numba.njit(JAC_SIGNATURE)
def _circle_jac(t, y, p, J):
    J[0, 0] = -2.0 * y[0]


@dataclass(frozen=True)
class Circle:
    """λ → x' = −(x² + λ² − 1) with period T = 1 (no forcing): every equilibrium x = ±√(1 − λ²)
    is a 1-periodic orbit; the branch is the unit circle in (x, λ), folds at λ = ±1, multiplier
    μ = exp(−2xT) (linearisation x' = −2x* ξ). ``wall``: the factory refuses λ > wall."""

    wall: float = np.inf
    name = "lam"

    def __call__(self, lam):
        if lam > self.wall:
            raise InputError("lam", lam, f"<= {self.wall}")
        return ForcedSystem(_circle, _circle_jac, np.array([float(lam)]), 1.0, np.zeros(0), np.array([1.0]))


def _bound_g(newton_tol):
    """The corrector stops at |G| = |x(T) − x0| <= tol·max(1, |x|); near an equilibrium
    G = −g (1 − e^{−2xT})/(2x) with g = x² + λ² − 1, smallest factor at x = 1, T = 1:
    (1 − e^{−2})/2 = 0.432, so |g| <= tol/0.432 (+ rtol 1e-10 of the flow)."""
    return newton_tol / ((1 - np.exp(-2.0)) / 2) + 1e-10


def test_closed_branch_is_the_unit_circle_with_two_folds():
    calls = []
    br = continue_orbits(Circle(), 0.0, [1.0], stop=(-2.0, 2.0), step=0.2, max_step=0.3,
                         min_cos_turn=0.95, progress=lambda *a: calls.append(a))
    assert br.stop_reason == "closed branch"
    x, lam = br.states[:, 0], br.values
    tol_g = _bound_g(1e-9)
    np.testing.assert_allclose(x ** 2 + lam ** 2 - 1.0, 0.0, atol=tol_g)
    # the branch went all the way round: both halves of the circle, both ends of λ
    assert x.min() < -0.99 and x.max() == pytest.approx(1.0, abs=tol_g)
    assert lam.min() < -0.99 and lam.max() > 0.99
    # closed: the last point is back within half a step (max_step) of the first
    assert np.hypot(x[-1] - x[0], lam[-1] - lam[0]) < 0.5 * 0.3
    # Floquet: μ = exp(−2x T), stable exactly on the upper half (x > 0); the orbit is the
    # equilibrium itself, so its amplitude is |x| and its stroboscopic point is x
    np.testing.assert_allclose(br.multipliers[:, 0].real, np.exp(-2.0 * x), rtol=1e-8)
    far = np.abs(x) > 1e-3
    np.testing.assert_array_equal(br.stable[far], x[far] > 0)
    np.testing.assert_allclose(br.amplitude[:, 0], np.abs(x), atol=1e-9)
    np.testing.assert_allclose(br.strobe[:, 0, 0], x, atol=1e-9)
    # folds at λ = ±1 (x = 0), each with the multiplier +1 = exp(−2 x_fold T)
    folds = br.special_points("fold")
    assert sorted(round(f.value) for f in folds) == [-1, 1] and len(br.special) == 2
    for f in folds:
        assert abs(abs(f.value) - 1.0) < tol_g
        assert abs(f.state[0]) < 1e-4
        assert f.critical.real == pytest.approx(np.exp(-2.0 * f.state[0]), rel=1e-8)
        assert f.period_multiple == 1
    # progress(k, n_points, value, step, iterations) once per accepted point after the first
    assert len(calls) == lam.size - 1
    assert [c[1] for c in calls] == list(range(2, lam.size + 1))
    np.testing.assert_array_equal([c[2] for c in calls], lam[1:])
    assert all(c[0] == 1 and 0 < c[3] <= 0.3 for c in calls)


def test_a_wall_in_the_parameter_ends_the_branch_by_step_reduction():
    """The factory refuses λ > 0.5: every predictor beyond it fails (the corrector catches the
    InputError), the step halves below min_step and the branch ends just short of the wall,
    still on the circle."""
    br = continue_orbits(Circle(wall=0.5), 0.0, [1.0], stop=(-2.0, 2.0), step=0.2, max_step=0.2,
                         min_step=1e-4)
    assert br.stop_reason == "step below min_step"
    assert np.all(br.values <= 0.5)
    # the last failed step h_f lay in [min_step, 2 min_step) and its predictor λ + h_f t_λ
    # (|t_λ| <= 1) crossed the wall: the branch ends less than 2 min_step short of it
    assert 0.0 <= 0.5 - br.values[-1] < 2e-4
    np.testing.assert_allclose(br.states[:, 0] ** 2 + br.values ** 2 - 1, 0.0, atol=_bound_g(1e-9))


def test_no_accepted_step_ends_at_once():
    """min_cos_turn > 1 rejects every step: h halves 0.1 → 0.05 → 0.025 → 0.0125 → 0.00625 <
    0.01 and the branch is the start point alone."""
    br = continue_orbits(Circle(), 0.0, [1.0], stop=(-2.0, 2.0), step=0.1, min_step=0.01,
                         min_cos_turn=1.01)
    assert br.stop_reason == "step below min_step"
    np.testing.assert_array_equal(br.values, [0.0])
    assert br.states[0, 0] == pytest.approx(1.0, abs=1e-9)


def test_continuation_argument_checks():
    for d in (0, 2, "up"):
        with pytest.raises(InputError, match="direction"):
            continue_orbits(DuffingFactory(), 1.0, [0.0, 0.0], stop=(0.5, 1.5), direction=d)


# --------------------------------------------------------------------------- shooting
@numba.njit(RHS_SIGNATURE)
def _push(t, y, p, d):
    d[0] = y[1]
    d[1] = p[0]


@numba.njit(JAC_SIGNATURE)
def _push_jac(t, y, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = 0.0
    J[1, 1] = 0.0


@dataclass(frozen=True)
class Push:
    """λ → x'' = c (constant force c = 0.3, period T = λ): v(T) − v0 = cT ≠ 0, no periodic orbit."""

    name = "T"

    def __call__(self, period):
        return ForcedSystem(_push, _push_jac, np.array([0.3]), float(period), np.zeros(0), np.zeros(2))


def test_forced_free_particle_orbit_by_least_squares():
    """x'' + 2ζx' = F cos Ωt (α = 0): M = [[1, ·], [0, e^{−2ζT}]] exactly (the variational
    equations keep the first column e_1), so M − I is singular and the Newton step is the
    minimum-norm least-squares one, which leaves x0 alone. Periodic velocity
    v = A cos Ωt + B sin Ωt with A = 2ζF/(Ω² + 4ζ²) (mean-free, so x is periodic for any x0):
    ζ = 0.1, F = 0.5, Ω = 1.3: v0 = 0.1/1.73. Multipliers 1 and e^{−2ζT}: not asymptotically
    stable."""
    zeta, F, om = 0.1, 0.5, 1.3
    system = duffing_system(zeta=zeta, alpha=0.0, gamma=0.0, force=F, omega=om)
    orbit = periodic_orbit(system, [0.7, 0.0])
    assert orbit.converged
    assert orbit.state[0] == pytest.approx(0.7, abs=1e-12)
    assert orbit.state[1] == pytest.approx(2 * zeta * F / (om ** 2 + 4 * zeta ** 2), abs=1e-9)
    mu = np.sort(np.abs(orbit.multipliers))
    np.testing.assert_allclose(mu, [np.exp(-2 * zeta * 2 * np.pi / om), 1.0], rtol=1e-9)
    assert not orbit.stable


def test_no_periodic_orbit_is_reported_not_converged():
    """x'' = c (c = 0.3, T = 2): G = (v0 T + cT²/2, cT), the second row never vanishes, so the
    residual stays cT = 0.6 (exact up to round-off and rtol) and all max_iter iterations are used.
    M − I = [[0, T], [0, 0]] exactly: the least-squares step is dy = (0, −(v0 + cT/2)). No trial
    step lowers the residual, so the damping halves the step until it is below 0.02: 1/64 of it
    is taken each time, v0 = −(cT/2)(1 − (63/64)^k) after k iterations, x0 untouched.
    Continuation from this system refuses the guess."""
    orbit = periodic_orbit(Push()(2.0), [0.0, 0.0], max_iter=4)
    assert not orbit.converged and orbit.iterations == 4
    assert orbit.residual == pytest.approx(0.6, rel=1e-9)
    assert orbit.state[0] == 0.0
    assert orbit.state[1] == pytest.approx(-0.3 * (1 - (63 / 64) ** 4), rel=1e-9)
    with pytest.raises(InputError, match="guess"):
        continue_orbits(Push(), 2.0, [0.0, 0.0], stop=(1.0, 3.0))


ESCAPE = dict(zeta=0.0, alpha=1.0, gamma=-1.0, force=0.0, omega=1.0)  # x'' = −x + x³


def test_finite_time_escape_raises_a_floating_point_error():
    """Softening Duffing from x0 = 10: energy v²/2 + x²/2 − x⁴/4 = −2450 < 1/4, beyond the
    saddle at x = 1, so x → ∞ in finite time (≈ ∫ dx/√(x⁴/2 − 4900 ...) < 1): the flow over one
    period T = 2π cannot be completed."""
    system = duffing_system(**ESCAPE, y0=(10.0, 0.0))
    with pytest.raises(FloatingPointError, match="integration failed"):
        periodic_orbit(system, [10.0, 0.0], n_settle=1)
    with pytest.raises(FloatingPointError, match="integration failed"):
        monodromy(system, [10.0, 0.0])


def test_scipy_backend_reports_a_failed_piece():
    """The reference backend on the same escape, with output at t = 0 and a switching instant
    at T/2: the first piece fails and status 3 is returned."""
    system = duffing_system(**ESCAPE, y0=(10.0, 0.0))
    sol = integrate(system.rhs, system.y0, (0.0, system.period), system.p, backend="scipy",
                    t_eval=np.array([0.0, 4.0, 6.0]), switch_period=system.period,
                    switch_phases=np.array([0.5]))
    assert sol.status == 3 and sol.backend == "scipy"
    assert sol.message != "The solver successfully reached the end of the integration interval."
    # no piece was completed: the final state is the start of the failed piece
    np.testing.assert_array_equal(sol.y_final, [10.0, 0.0])


def test_scipy_backend_failing_before_its_first_output_is_a_failed_solution():
    """Without output instants the failed first piece returns no points at all (solve_ivp gives
    res.t = []): still a Solution with status 3, not an AttributeError; with output at t = 0 the
    state reached there (the initial state) is kept in y."""
    system = duffing_system(**ESCAPE, y0=(10.0, 0.0))
    kw = dict(backend="scipy", switch_period=system.period, switch_phases=np.array([0.5]))
    sol = integrate(system.rhs, system.y0, (0.0, system.period), system.p, **kw)
    assert sol.status == 3 and not sol.success
    kept = integrate(system.rhs, system.y0, (0.0, system.period), system.p, t_eval=np.array([0.0, 4.0]), **kw)
    assert kept.status == 3
    np.testing.assert_array_equal(kept.y[0], [10.0, 0.0])


class _Escaping:
    """Picklable Ω → the escaping softening Duffing above (x0 = 10 beyond the saddle)."""

    name = "omega"

    def __call__(self, omega):
        return duffing_system(**dict(ESCAPE, omega=omega), y0=(10.0, 0.0))


def test_a_sweep_point_whose_integration_stops_is_an_error_not_a_motion():
    """The escape stops the integrator (status ≠ 0) long before the recorded periods: the unreached
    strobe points stay 0 and used to be classified as period-1. The sweep must refuse the point,
    naming the swept value and the integrator's status."""
    from planetherm.dynamics import bifurcation

    with pytest.raises(InputError, match=r"omega = 1\.0.*stopped \(status [123]"):
        bifurcation(_Escaping(), [1.0], parameter="omega", executor="serial", n_transient=2, n_record=4,
                    lyapunov=None)
