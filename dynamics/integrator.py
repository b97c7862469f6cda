"""Adaptive Dormand–Prince 5(4) integrator compiled with numba; it knows nothing of gears.

Dormand & Prince (1980), "A family of embedded Runge–Kutta formulae", J. Comput. Appl. Math. 6;
the Butcher tableau, error weights and the 4th-order continuous extension are taken from
:class:`scipy.integrate.RK45` itself, and the step-size controller copies scipy's (Hairer, Nørsett &
Wanner, *Solving ODEs I*, §II.4), so that both backends of :func:`integrate` take the same steps
for the same problem.

Any ODE ``y' = f(t, y; p)`` is accepted as a numba function ``f(t, y, p, dydt)`` writing into
``dydt`` (signature :data:`RHS_SIGNATURE`), optionally with a Jacobian ``jac(t, y, p, J)``
(:data:`JAC_SIGNATURE`). Both are passed to the compiled kernels as first-class function pointers,
which keeps the kernels cacheable on disk (``numba.njit(cache=True)``) whatever the right-hand
side.

Time-only discontinuities of the vector field (a rectangular mesh-stiffness wave, a friction
direction that flips at the pitch point) are handled by *exact stops*: steps never straddle a
switching instant, and the vector field is evaluated strictly inside the current smooth piece
(stage times are clamped to ``[t_k + τ, t_{k+1} − τ]`` with τ ≈ 64 ε max(1, |t|)), so the side of
the jump is never left to rounding.

Kinks of the vector field in the *state* (a backlash boundary: continuous field, jumping
Jacobian) may be given as switching functions ``g(t, y, p, out)``: a step rejected across a sign
change of one of them is retried up to just past its root (:mod:`.kinks`) instead of being
shrunk blindly by a controller that assumes h⁵ error behaviour. They only steer the step size.
The 8(5,3) pair with the same interface is in :mod:`planetherm.dynamics.dop853`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np
from numba import types
from scipy.integrate._ivp.rk import RK45 as _RK45

from .kinks import CUT_MAX, MAX_CUTS, cut_fraction
from .scipy_backend import switch_instants

__all__ = [
    "RHS_SIGNATURE",
    "JAC_SIGNATURE",
    "ode_function",
    "ode_jacobian",
    "Solution",
    "integrate",
    "switch_instants",
]

#: ``f(t, y, p, dydt) -> None``: all arrays float64, C-contiguous.
RHS_SIGNATURE = types.void(types.float64, types.float64[::1], types.float64[::1], types.float64[::1])
#: ``jac(t, y, p, J) -> None`` with ``J[i, j] = ∂f_i/∂y_j`` (fill every entry).
JAC_SIGNATURE = types.void(types.float64, types.float64[::1], types.float64[::1],
                           types.float64[:, ::1])
RHS_TYPE = types.FunctionType(RHS_SIGNATURE)
JAC_TYPE = types.FunctionType(JAC_SIGNATURE)

# Tableau of scipy's RK45 (Dormand–Prince 5(4), FSAL): identical arithmetic in both backends.
_C = np.ascontiguousarray(_RK45.C, dtype=np.float64)
_A = np.ascontiguousarray(_RK45.A, dtype=np.float64)
_B = np.ascontiguousarray(_RK45.B, dtype=np.float64)
_E = np.ascontiguousarray(_RK45.E, dtype=np.float64)
_P = np.ascontiguousarray(_RK45.P, dtype=np.float64)
# scalar copies for the unrolled stages (numba freezes module-level floats as constants)
(C2, C3, C4, C5) = (float(_C[1]), float(_C[2]), float(_C[3]), float(_C[4]))
A21 = float(_A[1, 0])
A31, A32 = float(_A[2, 0]), float(_A[2, 1])
A41, A42, A43 = float(_A[3, 0]), float(_A[3, 1]), float(_A[3, 2])
A51, A52, A53, A54 = (float(v) for v in _A[4, :4])
A61, A62, A63, A64, A65 = (float(v) for v in _A[5, :5])
B1, B3, B4, B5, B6 = float(_B[0]), float(_B[2]), float(_B[3]), float(_B[4]), float(_B[5])
E1, E3, E4, E5, E6, E7 = (float(_E[0]), float(_E[2]), float(_E[3]), float(_E[4]),
                          float(_E[5]), float(_E[6]))
assert _B[1] == 0.0 and _E[1] == 0.0 and np.all(_P[1] == 0.0)
_SAFETY = 0.9
_MIN_FACTOR = 0.2
_MAX_FACTOR = 10.0
_ERR_EXP = -1.0 / 5.0

#: ``mode`` argument of the kernels: plain ODE, ODE + one tangent vector (variational equations),
#: ODE for two nearby trajectories at once (Benettin).
MODE_PLAIN, MODE_VARIATIONAL, MODE_PAIR = 0, 1, 2

STATUS_OK, STATUS_MAX_STEPS, STATUS_STEP_TOO_SMALL, STATUS_NOT_FINITE = 0, 1, 2, 3
_MESSAGES = {
    STATUS_OK: "The solver successfully reached the end of the integration interval.",
    STATUS_MAX_STEPS: "Maximum number of steps exceeded.",
    STATUS_STEP_TOO_SMALL: "Required step size is less than spacing between numbers.",
    STATUS_NOT_FINITE: "The state became non-finite.",
}


def ode_function(func):
    """Compile ``func(t, y, p, dydt)`` for :func:`integrate` (cached numba, :data:`RHS_SIGNATURE`)."""
    return numba.njit(RHS_SIGNATURE, cache=True)(func)


def ode_jacobian(func):
    """Compile ``func(t, y, p, J)`` as a Jacobian for :func:`integrate` (:data:`JAC_SIGNATURE`)."""
    return numba.njit(JAC_SIGNATURE, cache=True)(func)


@numba.njit(JAC_SIGNATURE, cache=True)
def no_jacobian(t, y, p, J):  # pragma: no cover - placeholder when no Jacobian is used
    J[:, :] = 0.0


@numba.njit(RHS_SIGNATURE, cache=True)
def no_events(t, y, p, out):  # pragma: no cover - placeholder when no switching function is used
    pass


def _as_rhs(f):
    """Return a numba dispatcher compiled for :data:`RHS_SIGNATURE`."""
    if isinstance(f, numba.core.registry.CPUDispatcher):
        if tuple(RHS_SIGNATURE.args) not in f.signatures:
            f.compile(RHS_SIGNATURE)
        return f
    return numba.njit(RHS_SIGNATURE)(f)


#: ``method`` names of the compiled kernels (codes passed to the period loop)
METHODS = {"rk45": 0, "dop853": 1}


def method_code(method):
    """Kernel code of ``method`` ("rk45" or "dop853"); anything else → InputError."""
    if method not in METHODS:
        from planetherm.errors import InputError
        raise InputError("method", method, "'rk45' (Dormand–Prince 5(4)) or 'dop853' (8(5,3))")
    return METHODS[method]


def _as_events(events, n_events):
    """(compiled switching function, count) for the kernels; (no_events, 0) without one."""
    if events is None:
        return no_events, 0
    if isinstance(n_events, bool) or not isinstance(n_events, (int, np.integer)) or n_events < 1:
        from planetherm.errors import InputError
        raise InputError("n_events", n_events, "an integer >= 1 when events is given")
    return _as_rhs(events), int(n_events)


def _as_jac(jac):
    if jac is None:
        return no_jacobian
    if isinstance(jac, numba.core.registry.CPUDispatcher):
        if tuple(JAC_SIGNATURE.args) not in jac.signatures:
            jac.compile(JAC_SIGNATURE)
        return jac
    return numba.njit(JAC_SIGNATURE)(jac)


# --------------------------------------------------------------------------------------------
# compiled kernels
# --------------------------------------------------------------------------------------------
@numba.njit(cache=True, error_model="numpy")
def _next_switch(t, sw_period, sw_phases, sw_times):
    """First switching instant strictly after ``t`` (``inf`` if none)."""
    tol = 64.0 * 2.220446049250313e-16 * max(1.0, abs(t))
    best = np.inf
    if sw_period > 0.0 and sw_phases.size > 0:
        n = np.floor(t / sw_period) - 1.0
        found = False
        for cyc in range(3):
            for k in range(sw_phases.size):
                ts = (n + cyc + sw_phases[k]) * sw_period
                if ts > t + tol:
                    best = ts
                    found = True
                    break
            if found:
                break
    for k in range(sw_times.size):  # sorted
        if sw_times[k] > t + tol:
            if sw_times[k] < best:
                best = sw_times[k]
            break
    return best


@numba.njit(cache=True, error_model="numpy", inline="always")
def _eval(f, jac, mode, t, y, p, out, xa, xb, da, db, J):
    """Right-hand side of the (possibly augmented) system."""
    if mode == 0:
        f(t, y, p, out)
        return 1
    n = xa.size
    for i in range(n):
        xa[i] = y[i]
        xb[i] = y[n + i]
    f(t, xa, p, da)
    if mode == 1:
        jac(t, xa, p, J)
        for i in range(n):
            out[i] = da[i]
            s = 0.0
            for j in range(n):
                s += J[i, j] * xb[j]
            out[n + i] = s
        return 1
    f(t, xb, p, db)
    for i in range(n):
        out[i] = da[i]
        out[n + i] = db[i]
    return 2


@numba.njit(cache=True, error_model="numpy", inline="always")
def _initial_step(f, jac, mode, t, y, p, k1, ytmp, kout, xa, xb, da, db, J, rtol, atol, span,
                  seg_lo, seg_hi, tau, max_step, error_order, stats):
    """First step of a method whose error estimate is of order ``error_order``: scipy's
    select_initial_step (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4); ``k1`` = f(t, y)."""
    n_all = y.size
    d0 = 0.0
    d1 = 0.0
    for i in range(n_all):
        sc = atol + abs(y[i]) * rtol
        d0 += (y[i] / sc) ** 2
        d1 += (k1[i] / sc) ** 2
    d0 = np.sqrt(d0 / n_all)
    d1 = np.sqrt(d1 / n_all)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, span, seg_hi - t)
    for i in range(n_all):
        ytmp[i] = y[i] + h0 * k1[i]
    te = min(max(t + h0, seg_lo + tau), seg_hi - tau)
    stats[0] += _eval(f, jac, mode, te, ytmp, p, kout, xa, xb, da, db, J)
    d2 = 0.0
    for i in range(n_all):
        sc = atol + abs(y[i]) * rtol
        d2 += ((kout[i] - k1[i]) / sc) ** 2
    d2 = np.sqrt(d2 / n_all) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (error_order + 1.0))
    return min(100.0 * h0, h1, span, max_step)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _dense_coefficients(k1, k3, k4, k5, k6, k7, Q):
    """Coefficients of scipy's 4th-order continuous extension on the current step."""
    for i in range(k1.size):
        for k in range(4):
            Q[i, k] = (k1[i] * _P[0, k] + k3[i] * _P[2, k] + k4[i] * _P[3, k]
                       + k5[i] * _P[4, k] + k6[i] * _P[5, k] + k7[i] * _P[6, k])


def _dopri_core(f, jac, mode, t0, t1, y, p, rtol, atol, h, max_step, sw_period, sw_phases,
                sw_times, t_eval, y_eval, i_eval, stats, g, n_g, n_err):
    """Integrate ``y`` in place from ``t0`` to ``t1`` (> t0).

    Writes the dense-output state at ``t_eval[i_eval:]`` (sorted, inside ``[t0, t1]``) into the
    rows of ``y_eval``. ``h`` is the proposed first step (``<= 0``: choose it). Updates
    ``stats = [nfev, naccepted, nrejected, status, max_steps(, event cuts)]`` and returns
    ``(next_h, i_eval)``. ``g`` with ``n_g > 0`` switching functions: a rejected step across
    which one of them changes sign is retried up to just past its root
    (:func:`~planetherm.dynamics.kinks.cut_fraction`).
    ``n_err`` > 0: only the first ``n_err`` components enter the error norm.
    """
    n_all = y.size
    n = n_all if mode == 0 else n_all // 2
    xa = np.empty(n)
    xb = np.empty(n)
    da = np.empty(n)
    db = np.empty(n)
    J = np.zeros((n, n))
    k1 = np.empty(n_all)
    k2 = np.empty(n_all)
    k3 = np.empty(n_all)
    k4 = np.empty(n_all)
    k5 = np.empty(n_all)
    k6 = np.empty(n_all)
    k7 = np.empty(n_all)
    ytmp = np.empty(n_all)
    ynew = np.empty(n_all)
    Q = np.empty((n_all, 4))
    eps = 2.220446049250313e-16
    ne = n_all if (n_err <= 0 or n_err > n_all) else n_err
    g0 = np.empty(max(n_g, 1))
    g1 = np.empty(max(n_g, 1))
    gm = np.empty(max(n_g, 1))

    t = t0
    seg_lo = -np.inf
    seg_hi = _next_switch(t, sw_period, sw_phases, sw_times)
    # the starting instant may itself be a switch: evaluate on its right side
    tau = 64.0 * eps * max(1.0, abs(t))
    te = min(max(t, seg_lo + tau), seg_hi - tau)
    stats[0] += _eval(f, jac, mode, te, y, p, k1, xa, xb, da, db, J)

    if h <= 0.0:
        h = _initial_step(f, jac, mode, t, y, p, k1, ytmp, k2, xa, xb, da, db, J, rtol, atol,
                          t1 - t0, seg_lo, seg_hi, tau, max_step, 4, stats)

    n_eval = t_eval.size
    while i_eval < n_eval and t_eval[i_eval] <= t0:
        for i in range(n_all):
            y_eval[i_eval, i] = y[i]
        i_eval += 1

    max_steps = stats[4]
    nsteps = 0
    while t < t1:
        if nsteps >= max_steps:
            stats[3] = 1
            return h, i_eval
        t_stop = min(t1, seg_hi)
        min_step = 10.0 * eps * max(abs(t), 1e-300)
        h = min(max(h, min_step), max_step)
        rejected = False
        cuts = 0
        while True:
            h_natural = h
            landing = t + h >= t_stop
            if landing:
                h = t_stop - t
            tau = 64.0 * eps * max(1.0, abs(t + h))
            for i in range(n_all):
                ytmp[i] = y[i] + h * A21 * k1[i]
            te = min(max(t + C2 * h, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, ytmp, p, k2, xa, xb, da, db, J)
            for i in range(n_all):
                ytmp[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i])
            te = min(max(t + C3 * h, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, ytmp, p, k3, xa, xb, da, db, J)
            for i in range(n_all):
                ytmp[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i])
            te = min(max(t + C4 * h, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, ytmp, p, k4, xa, xb, da, db, J)
            for i in range(n_all):
                ytmp[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
            te = min(max(t + C5 * h, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, ytmp, p, k5, xa, xb, da, db, J)
            for i in range(n_all):
                ytmp[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i]
                                      + A65 * k5[i])
            te = min(max(t + h, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, ytmp, p, k6, xa, xb, da, db, J)
            for i in range(n_all):
                ynew[i] = y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i]
                                      + B6 * k6[i])
            stats[0] += _eval(f, jac, mode, te, ynew, p, k7, xa, xb, da, db, J)
            ss = 0.0
            for i in range(ne):
                sc = atol + max(abs(y[i]), abs(ynew[i])) * rtol
                ei = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i]
                          + E7 * k7[i]) / sc
                ss += ei * ei
            en = np.sqrt(ss / ne)
            if not np.isfinite(en):
                if h <= min_step:
                    stats[3] = 3
                    return h, i_eval
                h = max(h * _MIN_FACTOR, min_step)
                rejected = True
                stats[2] += 1
                continue
            if en < 1.0:
                if en == 0.0:
                    fac = _MAX_FACTOR
                else:
                    fac = min(_MAX_FACTOR, _SAFETY * en ** _ERR_EXP)
                if rejected:
                    fac = min(1.0, fac)
                h_next = h * fac
                if landing and not rejected:
                    h_next = max(h_next, h_natural)
                break
            if h <= min_step:
                stats[3] = 2
                return h, i_eval
            if n_g > 0 and cuts < MAX_CUTS:
                _dense_coefficients(k1, k3, k4, k5, k6, k7, Q)
                theta = cut_fraction(g, n_g, t, h, y, ynew, p, 0, Q, k1, k7, ytmp, g0, g1, gm)
                if theta < CUT_MAX:
                    h = max(theta * h, min_step)
                    cuts += 1
                    if stats.size > 5:
                        stats[5] += 1
                    continue
            h = max(h * max(_MIN_FACTOR, _SAFETY * en ** _ERR_EXP), min_step)
            rejected = True
            stats[2] += 1

        # accepted step [t, t + h]; dense output on it
        t_new = t_stop if landing else t + h
        if i_eval < n_eval and t_eval[i_eval] <= t_new:
            _dense_coefficients(k1, k3, k4, k5, k6, k7, Q)
            while i_eval < n_eval and t_eval[i_eval] <= t_new:
                if t_eval[i_eval] == t_new:
                    for i in range(n_all):
                        y_eval[i_eval, i] = ynew[i]
                else:
                    x = (t_eval[i_eval] - t) / h
                    for i in range(n_all):
                        y_eval[i_eval, i] = y[i] + h * x * (
                            Q[i, 0] + x * (Q[i, 1] + x * (Q[i, 2] + x * Q[i, 3])))
                i_eval += 1
        for i in range(n_all):
            y[i] = ynew[i]
        stats[1] += 1
        nsteps += 1
        t = t_new
        h = h_next
        if landing and t_stop == seg_hi and t < t1:
            # crossed a switching instant: new smooth piece, re-evaluate f on its right side
            seg_lo = seg_hi
            seg_hi = _next_switch(t, sw_period, sw_phases, sw_times)
            tau = 64.0 * eps * max(1.0, abs(t))
            te = min(max(t, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, y, p, k1, xa, xb, da, db, J)
        else:
            for i in range(n_all):
                k1[i] = k7[i]
    return h, i_eval


_KERNEL_ARGS = (
    RHS_TYPE, JAC_TYPE, types.int64, types.float64, types.float64, types.float64[::1],
    types.float64[::1], types.float64, types.float64, types.float64, types.float64, types.float64,
    types.float64[::1], types.float64[::1], types.float64[::1], types.float64[:, ::1], types.int64,
    types.int64[::1])
_CORE_SIGNATURE = types.Tuple((types.float64, types.int64))(
    *_KERNEL_ARGS, RHS_TYPE, types.int64, types.int64)
#: kernel with switching functions ``g`` (``n_g`` of them) and ``n_err`` error components
dopri_core = numba.njit(_CORE_SIGNATURE, cache=True, error_model="numpy")(_dopri_core)


def dopri_kernel(f, jac, mode, t0, t1, y, p, rtol, atol, h, max_step, sw_period, sw_phases,
                 sw_times, t_eval, y_eval, i_eval, stats):
    """:data:`dopri_core` from Python without switching functions, every component in the
    error norm (the former kernel's call)."""
    return dopri_core(f, jac, mode, t0, t1, y, p, rtol, atol, h, max_step, sw_period, sw_phases,
                      sw_times, t_eval, y_eval, i_eval, stats, no_events, 0, 0)


# --------------------------------------------------------------------------------------------
# Python front end
# --------------------------------------------------------------------------------------------
@dataclass
class Solution:
    """Result of :func:`integrate` (after :class:`scipy.integrate.OdeResult`).

    ``t`` (m,), ``y`` (m, n) the states at ``t_eval`` (row per instant), ``y_final`` the state at
    ``t_span[1]``; counters ``nfev``, ``naccepted``, ``nrejected``; ``status`` 0 on success.
    """

    t: np.ndarray
    y: np.ndarray
    y_final: np.ndarray
    nfev: int
    naccepted: int
    nrejected: int
    status: int
    message: str
    backend: str
    wall_time_s: float = field(default=0.0)
    #: rejected steps retried up to a located kink (``events``; counted apart from ``nrejected``)
    ncuts: int = 0

    @property
    def success(self) -> bool:
        return self.status == 0


def _prepare_switches(switch_period, switch_phases, switch_times):
    phases = np.sort(np.mod(np.asarray(switch_phases, dtype=float).ravel(), 1.0))
    phases = np.ascontiguousarray(np.unique(phases))
    times = np.ascontiguousarray(np.sort(np.asarray(switch_times, dtype=float).ravel()))
    return float(switch_period) if phases.size else 0.0, phases, times


def integrate(f, y0, t_span, p=None, *, t_eval=None, rtol=1e-6, atol=1e-9, jac=None,
              switch_period=0.0, switch_phases=(), switch_times=(), backend="numba",
              first_step=None, max_step=np.inf, max_steps=50_000_000, events=None, n_events=0,
              method="rk45"):
    """Integrate ``y' = f(t, y; p)`` with Dormand–Prince 5(4) (or 8(5,3)) and exact stops at
    switching instants.

    Parameters
    ----------
    f : numba function ``f(t, y, p, dydt)`` (or a Python function of that form, compiled here).
    y0 : array (n,) initial state.
    t_span : (t0, t1), t1 > t0.
    p : float array of parameters passed through to ``f`` (default: empty).
    t_eval : sorted instants in ``[t0, t1]`` for output (dense 4th-order interpolation;
        exact at step ends). Default: only the final state.
    rtol, atol : error tolerances (scipy's norm: RMS of err/(atol + rtol max(|y|, |y_new|))).
    jac : optional Jacobian (unused by the explicit method, accepted for a uniform call).
    switch_period, switch_phases : instants (n + φ_k)·T where the vector field may jump in time.
    switch_times : extra absolute switching instants.
    events : optional numba function ``g(t, y, p, out)`` (:data:`RHS_SIGNATURE`) writing
        ``n_events`` switching functions whose zeros are kinks of the vector field in the state
        (e.g. a backlash boundary). A rejected step across which one changes sign is retried up
        to just past its root; accuracy stays with the error test (numba backend only).
    method : ``"rk45"`` (Dormand–Prince 5(4), scipy's RK45 step for step) or ``"dop853"``
        (Dormand–Prince 8(5,3), :mod:`planetherm.dynamics.dop853`; scipy's DOP853 with the
        scipy backend).
    first_step : initial step (unit of t); None or ≤ 0: chosen as scipy's ``select_initial_step``
        (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4).
    max_step : largest step (unit of t).
    backend : ``"numba"`` (compiled kernel) or ``"scipy"`` (:func:`scipy.integrate.solve_ivp`,
        ``method="RK45"``, restarted on every smooth piece between switching instants).

    Returns
    -------
    Solution
    """
    import time

    y = np.array(y0, dtype=np.float64).ravel().copy()
    p = np.ascontiguousarray(np.zeros(0) if p is None else np.asarray(p, dtype=np.float64).ravel())
    t0, t1 = float(t_span[0]), float(t_span[1])
    if not t1 > t0:
        from planetherm.errors import InputError
        raise InputError("t_span", t_span, "t_span[1] > t_span[0]")
    te = np.ascontiguousarray(np.zeros(0) if t_eval is None else np.asarray(t_eval, float).ravel())
    if te.size and (np.any(np.diff(te) < 0) or te[0] < t0 or te[-1] > t1):
        from planetherm.errors import InputError
        raise InputError("t_eval", "...", "sorted instants inside t_span")
    sw_period, sw_phases, sw_times = _prepare_switches(switch_period, switch_phases, switch_times)
    start = time.perf_counter()
    if backend == "numba":
        fc, jc = _as_rhs(f), _as_jac(jac)
        y_eval = np.zeros((te.size, y.size))
        stats = np.array([0, 0, 0, 0, int(max_steps), 0], dtype=np.int64)
        h0 = -1.0 if first_step is None else float(first_step)
        ev, n_ev = _as_events(events, n_events)
        core = dopri_core
        if method_code(method) == 1:
            from .dop853 import dop853_core as core
        core(fc, jc, 0, t0, t1, y, p, float(rtol), float(atol), h0, float(max_step),
             sw_period, sw_phases, sw_times, te, y_eval, 0, stats, ev, n_ev, 0)
        status = int(stats[3])
        return Solution(te, y_eval, y, int(stats[0]), int(stats[1]), int(stats[2]), status,
                        _MESSAGES[status], "numba", time.perf_counter() - start, int(stats[5]))
    if backend == "scipy":
        from .scipy_backend import integrate_scipy

        return integrate_scipy(f, y, t0, t1, p, te, rtol, atol, sw_period, sw_phases, sw_times,
                               max_step, start, {0: "RK45", 1: "DOP853"}[method_code(method)])
    from planetherm.errors import InputError
    raise InputError("backend", backend, "'numba' or 'scipy'")
