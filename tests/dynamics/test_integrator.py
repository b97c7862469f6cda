"""Compiled Dormand–Prince 5(4) and 8(5,3) against scipy's solve_ivp (RK45, DOP853)."""
import numpy as np
import pytest

from planetherm.dynamics import (integrate, ode_function, pack_parameters, planetary_rhs,
                                 static_state, switch_instants, switch_phases)
from planetherm.errors import InputError

from dynamics_helpers import LORENZ_P, lorenz, rattling_parameters, switched_oscillator


def test_lorenz_matches_solve_ivp_step_for_step():
    te = np.linspace(0.0, 10.0, 41)
    a = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 10.0), LORENZ_P, t_eval=te, rtol=1e-10,
                  atol=1e-12)
    b = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 10.0), LORENZ_P, t_eval=te, rtol=1e-10,
                  atol=1e-12, backend="scipy")
    assert a.success and b.success
    assert a.nfev == b.nfev  # same tableau, same controller
    np.testing.assert_allclose(a.y, b.y, rtol=0, atol=1e-9)


def test_exact_stops_at_switching_instants():
    p = np.array([1.7])
    kw = dict(rtol=1e-10, atol=1e-12)
    stop = integrate(switched_oscillator, [1.0, 0.0], (0.0, 50.0), p, switch_period=1.7,
                     switch_phases=[0.0, 0.3], **kw)
    ref = integrate(switched_oscillator, [1.0, 0.0], (0.0, 50.0), p, switch_period=1.7,
                    switch_phases=[0.0, 0.3], backend="scipy", **kw)
    blind = integrate(switched_oscillator, [1.0, 0.0], (0.0, 50.0), p, **kw)
    np.testing.assert_allclose(stop.y_final, ref.y_final, rtol=1e-8, atol=1e-10)
    assert blind.nfev > 1.5 * stop.nfev  # stepping over the jumps costs rejected steps


def test_switch_instants():
    ts = switch_instants(0.0, 3.0, 1.0, [0.0, 0.25])
    np.testing.assert_allclose(ts, [0.25, 1.0, 1.25, 2.0, 2.25])


def test_planetary_model_matches_solve_ivp_200_mesh_periods():
    """Friction on, rectangular stiffness wave, backlash with contact loss, 200 mesh periods."""
    params = rattling_parameters(omega=1.3)
    p = pack_parameters(params)
    assert params.friction_coefficient > 0
    T = params.mesh_period
    y0 = static_state(params)
    kw = dict(rtol=1e-10, atol=1e-12, switch_period=T, switch_phases=switch_phases(params))
    a = integrate(planetary_rhs, y0, (0.0, 200 * T), p, **kw)
    b = integrate(planetary_rhs, y0, (0.0, 200 * T), p, backend="scipy", **kw)
    rel = np.max(np.abs(a.y_final - b.y_final)) / np.max(np.abs(b.y_final))
    assert rel < 1e-7, rel
    # the run did exercise contact loss (deflection below the half backlash somewhere)
    from planetherm.dynamics import mesh_quantities
    te = np.linspace(150 * T, 200 * T, 2001)
    c = integrate(planetary_rhs, y0, (0.0, 200 * T), p, t_eval=te, **kw)
    mq = mesh_quantities(p, te, c.y)
    b_sp = params.sun_planet.half_backlash_m / params.reference_length
    assert mq.deflection_all[0].min() < b_sp


def test_dense_output_is_fourth_order_accurate():
    te = np.linspace(0.0, 2.0, 101)
    a = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 2.0), LORENZ_P, t_eval=te, rtol=1e-11,
                  atol=1e-13)
    b = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 2.0), LORENZ_P, t_eval=te, rtol=1e-6,
                  atol=1e-9)
    assert np.max(np.abs(a.y - b.y)) < 1e-3


def test_bad_inputs_raise_input_error():
    with pytest.raises(InputError):
        integrate(lorenz, [1.0, 1.0, 1.0], (1.0, 0.0), LORENZ_P)
    with pytest.raises(InputError):
        integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 1.0), LORENZ_P, backend="matlab")


@ode_function
def dead_zone_oscillator(t, y, p, d):
    """x'' = −f(x; b) with the backlash dead zone f (model.md §9), unit stiffness; p = (b,)."""
    b = p[0]
    d[0] = y[1]
    d[1] = -(y[0] - b) if y[0] > b else (-(y[0] + b) if y[0] < -b else 0.0)


@ode_function
def dead_zone_boundaries(t, y, p, g):
    g[0] = y[0] - p[0]
    g[1] = y[0] + p[0]


def _dead_zone_exact(t, b, v):
    """Closed form of dead_zone_oscillator from (x, x') = (b, v > 0): x = b + v sin t on [0, π],
    dead zone crossed at −v for 2b/v, x = −b − v sin(t − t2) for π, back at +v for 2b/v; period
    2π + 4b/v."""
    t = np.mod(t, 2 * np.pi + 4 * b / v)
    t2 = np.pi + 2 * b / v
    t3 = t2 + np.pi
    x = np.where(t <= np.pi, b + v * np.sin(t),
                 np.where(t <= t2, b - v * (t - np.pi),
                          np.where(t <= t3, -b - v * np.sin(t - t2), -b + v * (t - t3))))
    return x


@pytest.mark.parametrize("method", ["rk45", "dop853"])
def test_switching_functions_at_backlash_kinks_keep_accuracy_and_save_rejections(method):
    """A rejected step across a kink of the field in the state is retried up to just past the
    located root: fewer rejected steps, and the closed-form solution is still met."""
    b, v, periods = 0.3, 1.0, 25
    P = 2 * np.pi + 4 * b / v
    te = np.linspace(0.0, periods * P, 2001)
    kw = dict(t_eval=te, rtol=1e-10, atol=1e-12, method=method)
    blind = integrate(dead_zone_oscillator, [b, v], (0.0, periods * P), np.array([b]), **kw)
    cut = integrate(dead_zone_oscillator, [b, v], (0.0, periods * P), np.array([b]),
                    events=dead_zone_boundaries, n_events=2, **kw)
    exact = _dead_zone_exact(te, b, v)
    for sol in (blind, cut):
        assert sol.success
        # 100 kinks met with the error test in charge; the neutral oscillator's phase error
        # grows with time (measured 0.4–2.1e-7 over the four runs)
        assert np.max(np.abs(sol.y[:, 0] - exact)) < 5e-7
        np.testing.assert_allclose(sol.y_final, [b, v], atol=5e-7)
    assert cut.ncuts >= 2 * periods  # the kinks were found (4 per period; not all need a cut)
    assert cut.nrejected < 0.5 * blind.nrejected, (cut.nrejected, blind.nrejected)
    assert cut.nfev < blind.nfev


def test_dop853_matches_scipy_dop853_step_for_step():
    """Same tableau (scipy's dop853_coefficients), error norm and controller as scipy's DOP853:
    over 10 time units of the chaotic Lorenz flow only identical steps agree to 1e-11."""
    te = np.linspace(0.0, 10.0, 41)
    kw = dict(t_eval=te, rtol=1e-10, atol=1e-12, method="dop853")
    a = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 10.0), LORENZ_P, **kw)
    b = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 10.0), LORENZ_P, backend="scipy", **kw)
    assert a.success and b.success
    np.testing.assert_allclose(a.y, b.y, rtol=0, atol=1e-11)  # 7th-order dense output too
    rk = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 10.0), LORENZ_P, rtol=1e-10, atol=1e-12)
    assert a.nfev < 0.5 * rk.nfev  # the 8th-order pair on a smooth flow at a tight tolerance


@pytest.mark.parametrize("method", ["rk45", "dop853"])
def test_accepted_steps_are_counted_as_scipys_stepper_takes_them(method):
    """naccepted is the number of steps scipy's own stepper (RK45 or DOP853, stepped by hand)
    takes over the same span: same tableau and controller, so the same steps; and so the same
    rejected steps and evaluations. scipy's stepper counts 2 evaluations to start (f(t0) and the
    initial-step probe) and n_stages per attempted step (n_stages − 1 stages and f at the new
    point; 6 for RK45, 12 for DOP853), so its rejections are (nfev − 2)/n_stages − steps
    (measured 4 for RK45 and 48 for DOP853 here)."""
    from scipy.integrate import DOP853, RK45

    def fun(t, y):
        out = np.empty(3)
        lorenz(t, np.ascontiguousarray(y), LORENZ_P, out)
        return out

    stepper = {"rk45": RK45, "dop853": DOP853}[method](fun, 0.0, [1.0, 1.0, 1.0], 10.0, rtol=1e-10, atol=1e-12)
    steps = 0
    while stepper.status == "running":
        stepper.step()
        steps += 1
    sol = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 10.0), LORENZ_P, rtol=1e-10, atol=1e-12, method=method)
    assert sol.naccepted == steps
    n_stages = {"rk45": 6, "dop853": 12}[method]
    assert sol.nfev == stepper.nfev
    assert (stepper.nfev - 2) % n_stages == 0
    rejected = (stepper.nfev - 2) // n_stages - steps
    assert rejected > 0 and sol.nrejected == rejected


def test_dop853_exact_stops_match_scipy_dop853():
    p = np.array([1.7])
    kw = dict(rtol=1e-10, atol=1e-12, switch_period=1.7, switch_phases=[0.0, 0.3],
              method="dop853")
    stop = integrate(switched_oscillator, [1.0, 0.0], (0.0, 50.0), p, **kw)
    ref = integrate(switched_oscillator, [1.0, 0.0], (0.0, 50.0), p, backend="scipy", **kw)
    np.testing.assert_allclose(stop.y_final, ref.y_final, rtol=1e-9, atol=1e-11)


def test_bad_method_and_events_raise_input_error():
    with pytest.raises(InputError, match="method"):
        integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 1.0), LORENZ_P, method="rk4")
    with pytest.raises(InputError, match="n_events"):
        integrate(dead_zone_oscillator, [0.3, 1.0], (0.0, 1.0), np.array([0.3]),
                  events=dead_zone_boundaries, n_events=0)


@ode_function
def root_growth(t, y, p, d):
    """y' = √(t + 1/4): defined for t ≥ −1/4 only (NaN before)."""
    d[0] = np.sqrt(t + 0.25)


@pytest.mark.parametrize("method", ["rk45", "dop853"])
def test_first_evaluation_is_at_t0_when_a_switch_is_near(method):
    """The first right-hand side evaluation is at t0 even with a switching instant 0.5 after it
    (it is only clamped away from the segment ends by round-off, 64 ε max(1, |t|)): y' = √(t + 1/4)
    from y(0) = 0 has the closed form y = (2/3)[(t + 1/4)^{3/2} − 1/8] (an evaluation at t < −1/4
    would give NaN). y' does not depend on y (a quadrature: no error propagation), so the global
    error is at most the sum of the accepted steps' local error bounds, N (atol + rtol max |y|)."""
    sol = integrate(root_growth, [0.0], (0.0, 2.0), None, t_eval=np.array([0.5, 2.0]), rtol=1e-10,
                    atol=1e-12, switch_times=[0.5], method=method)
    exact = 2.0 / 3.0 * ((np.array([0.5, 2.0]) + 0.25) ** 1.5 - 0.125)
    assert sol.success
    np.testing.assert_allclose(sol.y[:, 0], exact, rtol=0, atol=sol.naccepted * (1e-12 + 1e-10 * exact[-1]))


@ode_function
def staircase_field(t, y, p, d):
    """y' = 1 before t = 1/2, 2 until t = 1, 3 after: jumps at the two switching instants."""
    d[0] = 1.0 if t < 0.5 else (2.0 if t < 1.0 else 3.0)


@pytest.mark.parametrize("method", ["rk45", "dop853"])
def test_steps_end_on_every_listed_switching_instant(method):
    """With the jumps of y' listed as switching instants, every step lies inside one smooth piece,
    where a Runge–Kutta step integrates a constant exactly: y(2) = 0.5·1 + 0.5·2 + 1·3 = 4.5 to
    round-off, with no rejected step (a step across a jump has an O(1) error estimate and is
    rejected). The first switch strictly after t is the next one, not a past one: 0.7 after 0.5."""
    from planetherm.dynamics.integrator import _next_switch

    sol = integrate(staircase_field, [0.0], (0.0, 2.0), None, t_eval=np.array([2.0]), rtol=1e-6,
                    atol=1e-9, switch_times=[0.5, 1.0], method=method)
    assert sol.success and sol.nrejected == 0
    assert sol.y[0, 0] == pytest.approx(4.5, rel=1e-14, abs=0)
    assert _next_switch(0.5, 0.0, np.empty(0), np.array([0.2, 0.5, 0.7, 1.0])) == 0.7


@ode_function
def undefined_after_half(t, y, p, d):
    """y' = 1 for t ≤ 1/2 and NaN after: a vector field that stops existing at t = 1/2."""
    d[0] = 1.0 if t <= 0.5 else np.nan


@pytest.mark.parametrize("method", ["rk45", "dop853"])
def test_a_field_that_turns_non_finite_stops_with_the_non_finite_status(method):
    """Every step across t = 1/2 has a non-finite error estimate, so the step halves down to the
    minimum step and the solver stops with status 3 ("non-finite"), not 0, keeping the last
    accepted state: y = t there (the exact solution up to 1/2), so 0 < y_final ≤ 1/2."""
    sol = integrate(undefined_after_half, [0.0], (0.0, 1.0), None, method=method)
    assert sol.status == 3 and not sol.success
    assert "non-finite" in sol.message
    assert 0.4 < sol.y_final[0] <= 0.5 + 1e-12
    assert sol.nrejected > 10  # the halvings down to the minimum step


@pytest.mark.parametrize("method", ["rk45", "dop853"])
def test_a_first_step_of_zero_or_below_is_chosen_automatically(method):
    """first_step None or ≤ 0 means "choose it" (the docstring's contract): the same steps as
    scipy's stepper with its own select_initial_step, so the same accepted-step count and state."""
    kw = dict(rtol=1e-8, atol=1e-10, method=method)
    auto = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 2.0), LORENZ_P, **kw)
    for first in (0.0, -0.5):
        sol = integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 2.0), LORENZ_P, first_step=first, **kw)
        assert (sol.naccepted, sol.nrejected, sol.nfev) == (auto.naccepted, auto.nrejected, auto.nfev)
        np.testing.assert_array_equal(sol.y_final, auto.y_final)
    # a given positive first step is taken as the first step: a different step sequence
    assert integrate(lorenz, [1.0, 1.0, 1.0], (0.0, 2.0), LORENZ_P, first_step=1e-9, **kw).nfev != auto.nfev


@ode_function
def unit_rate(t, y, p, d):
    """y' = 1: every Runge–Kutta step is exact (error estimate 0), so no step is rejected."""
    d[0] = 1.0


@pytest.mark.parametrize("method", ["rk45", "dop853"])
def test_the_step_budget_stops_with_the_max_steps_status(method):
    """``max_steps`` bounds the steps (the docstring of ``integrate``): with y' = 1, steps fixed
    at 0.01 (first and largest step) and a budget of 10 steps on (0, 1), the solver stops with
    status 1 ("Maximum number of steps exceeded.", scipy's wording) after exactly 10 accepted
    steps, at y = 10 × 0.01 = 0.1 by hand; a budget of 100 steps reaches t = 1 with status 0."""
    kw = dict(first_step=0.01, max_step=0.01, method=method)
    short = integrate(unit_rate, [0.0], (0.0, 1.0), None, max_steps=10, **kw)
    assert short.status == 1 and not short.success
    assert short.message == "Maximum number of steps exceeded."
    assert (short.naccepted, short.nrejected) == (10, 0)
    assert short.y_final[0] == pytest.approx(0.1, abs=1e-15)
    full = integrate(unit_rate, [0.0], (0.0, 1.0), None, max_steps=100, **kw)
    assert full.status == 0 and full.naccepted == 100 and full.y_final[0] == pytest.approx(1.0, abs=1e-13)


def test_without_output_instants_only_the_final_state_is_returned():
    """t_eval None: no output rows (t (0,), y (0, n)), only y_final — also for a span that does
    not start at 0. y' = √(t + 1/4) from y(1) = 0: y(2) = (2/3)(2.25^{3/2} − 1.25^{3/2}) by hand."""
    sol = integrate(root_growth, [0.0], (1.0, 2.0), None, rtol=1e-10, atol=1e-12)
    assert sol.success and sol.t.shape == (0,) and sol.y.shape == (0, 1)
    assert sol.y_final[0] == pytest.approx(2.0 / 3.0 * (2.25 ** 1.5 - 1.25 ** 1.5), rel=1e-8)
