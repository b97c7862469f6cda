"""Period-by-period runs of any ODE: stroboscopic sampling and the largest Lyapunov exponent.

Two generic methods (Benettin, Galgani, Giorgilli & Strelcyn 1980, Meccanica 15; Wolf et al. 1985):

* **variational** (when a Jacobian is given): integrate ``y' = f(t, y)`` together with one tangent
  vector ``v' = J(t, y) v`` and renormalise ``v`` after every interval. Exact for piecewise-linear
  fields that stay continuous (backlash, time-only switches): the saltation matrix is the identity
  (model.md §9).
* **two-trajectory** (no Jacobian): a companion trajectory at distance ``d0`` is integrated with
  the reference one (in one augmented system, so both take the same steps) and pulled back to
  distance ``d0`` along the current separation after every interval.

λ₁ = (1 / (K T)) Σ_k ln(‖v_k‖) over the K averaged intervals of length T.
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from numba import types

from .integrator import (JAC_TYPE, MODE_PAIR, MODE_PLAIN, MODE_VARIATIONAL, RHS_TYPE, _MESSAGES,
                         _as_events, _as_jac, _as_rhs, _prepare_switches, dopri_core,
                         method_code)
from .dop853 import dop853_core

__all__ = ["largest_lyapunov", "LyapunovResult", "periodic_run", "PeriodicRun"]


@numba.njit(cache=True, inline="always")
def _span(method, f, jac, mode, t0, t1, y, p, rtol, atol, h, max_step, sw_period, sw_phases,
          sw_times, t_eval, y_eval, i_eval, stats, g, n_g, n_err):
    """One interval with the kernel of ``method`` (0 RK45, 1 DOP853)."""
    if method == 1:
        return dop853_core(f, jac, mode, t0, t1, y, p, rtol, atol, h, max_step, sw_period,
                           sw_phases, sw_times, t_eval, y_eval, i_eval, stats, g, n_g, n_err)
    return dopri_core(f, jac, mode, t0, t1, y, p, rtol, atol, h, max_step, sw_period, sw_phases,
                      sw_times, t_eval, y_eval, i_eval, stats, g, n_g, n_err)


def _periodic_kernel(f, jac, fa, fused, mode, x, v0, p, t0, period, n_periods, n_plain, n_skip,
                     rtol, atol, max_step, sw_period, sw_phases, sw_times, n_dense, d0, strobe_out,
                     dense_out, stats, g, n_g, tangent_error, method):
    n = x.size
    # tangent_error False: the steps follow the state alone and the tangent is the derivative
    # of those steps (internal numerical differentiation, Bock 1981); True keeps it in the norm
    n_err_aug = n if (mode == 1 and not tangent_error) else 0
    y_plain = x.copy()
    y_aug = np.empty(2 * n)
    dense_aug = np.empty((max(n_dense, 1), 2 * n))
    dense_plain = np.empty((max(n_dense, 1), n))
    t_dense = np.empty(max(n_dense, 1))
    empty_t = np.empty(0)
    h = -1.0
    logsum = 0.0
    augmented = False
    for k in range(n_periods):
        ta = t0 + k * period
        tb = t0 + (k + 1) * period
        if mode != 0 and k == n_plain:
            augmented = True
            nv = 0.0
            for i in range(n):
                nv += v0[i] * v0[i]
            nv = np.sqrt(nv)
            for i in range(n):
                y_aug[i] = y_plain[i]
                if mode == 1:
                    y_aug[n + i] = v0[i] / nv
                else:
                    y_aug[n + i] = y_plain[i] + d0 * v0[i] / nv
        record = k >= n_skip
        nd = n_dense if record else 0
        for j in range(nd):
            t_dense[j] = ta + period * j / n_dense
        tev = t_dense[:nd] if nd > 0 else empty_t
        if augmented:
            if fused:  # fa(t, [y, v]) = [f, J v] in one call: a plain ODE of twice the size
                h, _ = _span(method, fa, jac, 0, ta, tb, y_aug, p, rtol, atol, h, max_step,
                             sw_period, sw_phases, sw_times, tev, dense_aug, 0, stats, g, n_g,
                             n_err_aug)
            else:
                h, _ = _span(method, f, jac, mode, ta, tb, y_aug, p, rtol, atol, h, max_step,
                             sw_period, sw_phases, sw_times, tev, dense_aug, 0, stats, g, n_g,
                             n_err_aug)
            for i in range(n):
                y_plain[i] = y_aug[i]
            for j in range(nd):
                for i in range(n):
                    dense_out[(k - n_skip) * n_dense + j, i] = dense_aug[j, i]
            s = 0.0
            if mode == 1:
                for i in range(n):
                    s += y_aug[n + i] ** 2
                s = np.sqrt(s)
                for i in range(n):
                    y_aug[n + i] /= s
                if record:
                    logsum += np.log(s)
            else:
                for i in range(n):
                    s += (y_aug[n + i] - y_aug[i]) ** 2
                s = np.sqrt(s)
                for i in range(n):
                    y_aug[n + i] = y_aug[i] + (y_aug[n + i] - y_aug[i]) * (d0 / s)
                if record:
                    logsum += np.log(s / d0)
        else:
            h, _ = _span(method, f, jac, 0, ta, tb, y_plain, p, rtol, atol, h, max_step,
                         sw_period, sw_phases, sw_times, tev, dense_plain, 0, stats, g, n_g, 0)
            for j in range(nd):
                for i in range(n):
                    dense_out[(k - n_skip) * n_dense + j, i] = dense_plain[j, i]
        if record:
            for i in range(n):
                strobe_out[k - n_skip, i] = y_plain[i]
        if stats[3] != 0:
            break
    for i in range(n):
        x[i] = y_plain[i]
    return logsum


_PERIODIC_SIGNATURE = types.float64(
    RHS_TYPE, JAC_TYPE, RHS_TYPE, types.boolean, types.int64, types.float64[::1], types.float64[::1], types.float64[::1],
    types.float64, types.float64, types.int64, types.int64, types.int64, types.float64,
    types.float64, types.float64, types.float64, types.float64[::1], types.float64[::1],
    types.int64, types.float64, types.float64[:, ::1], types.float64[:, ::1], types.int64[::1],
    RHS_TYPE, types.int64, types.boolean, types.int64)
#: compiled period loop (cached on disk for every right-hand side)
periodic_kernel = numba.njit(_PERIODIC_SIGNATURE, cache=True)(_periodic_kernel)


@dataclass
class PeriodicRun:
    """Result of :func:`periodic_run`.

    ``strobe`` (K, n): state at t0 + (k + 1) T for the recorded periods; ``dense`` (K·m, n) m
    samples per recorded period (start included); ``t_dense`` their instants; ``lle`` the largest
    Lyapunov exponent (per unit of t, ``nan`` if not requested); ``y_final``; counters.
    """

    strobe: np.ndarray
    t_strobe: np.ndarray
    dense: np.ndarray
    t_dense: np.ndarray
    lle: float
    lle_method: str
    y_final: np.ndarray
    nfev: int
    naccepted: int
    nrejected: int
    status: int
    message: str
    #: rejected steps retried up to a located kink (``events``)
    ncuts: int = 0


def periodic_run(f, y0, p, period, n_periods, *, n_skip=0, t0=0.0, lyapunov=None, n_plain=None,
                 jac=None, d0=1e-8, n_dense=0, rtol=1e-6, atol=1e-9, max_step=np.inf,
                 switch_period=0.0, switch_phases=(), switch_times=(), max_steps=50_000_000,
                 tangent=None, variational_rhs=None, events=None, n_events=0,
                 tangent_error=True, method="rk45"):
    """Integrate ``n_periods`` intervals of length ``period``; record after the first ``n_skip``.

    Parameters
    ----------
    lyapunov : None (no exponent), ``"variational"`` (needs ``jac``), ``"benettin"``, or
        ``"auto"`` (variational when ``jac`` is given).
    n_plain : periods integrated without tangent/companion (default ``n_skip // 2``): the
        tangent vector aligns over ``n_skip - n_plain`` periods before averaging starts.
    d0 : initial separation of the Benettin companion trajectory.
    n_dense : dense samples per recorded period.
    tangent : initial tangent direction (default: all ones).
    variational_rhs : optional ``fa(t, [y, v], p, out)`` writing ``[f(t, y), J(t, y) v]`` (a
        numba function of :data:`RHS_SIGNATURE` on the doubled state); when given, the
        variational method calls it instead of ``f`` and ``jac`` separately (same equations,
        one pass).
    events, n_events : switching functions of the state's kinks (see
        :func:`~planetherm.dynamics.integrator.integrate`); they only steer the step size.
    tangent_error : variational method: the tangent vector enters the error norm (True) or the
        steps are chosen by the state alone and the tangent follows them (False: internal
        numerical differentiation, Bock 1981).
    method : ``"rk45"`` (Dormand–Prince 5(4)) or ``"dop853"`` (Dormand–Prince 8(5,3)).
    """
    fc, jc = _as_rhs(f), _as_jac(jac)
    fused = variational_rhs is not None
    fa = _as_rhs(variational_rhs) if fused else fc
    if lyapunov == "auto":
        lyapunov = "variational" if (jac is not None or fused) else "benettin"
    mode = {None: MODE_PLAIN, "variational": MODE_VARIATIONAL, "benettin": MODE_PAIR}[lyapunov]
    fused = fused and mode == MODE_VARIATIONAL
    if mode == MODE_VARIATIONAL and jac is None and not fused:
        from planetherm.errors import InputError
        raise InputError("jac", None, "a Jacobian for lyapunov='variational'")
    x = np.array(y0, dtype=np.float64).ravel().copy()
    n = x.size
    v0 = np.ones(n) if tangent is None else np.asarray(tangent, float).ravel().copy()
    p = np.ascontiguousarray(np.asarray(p, dtype=np.float64).ravel())
    n_rec = int(n_periods) - int(n_skip)
    n_plain = int(n_skip) // 2 if n_plain is None else int(n_plain)
    sw_p, sw_ph, sw_t = _prepare_switches(switch_period, switch_phases, switch_times)
    strobe = np.zeros((n_rec, n))
    dense = np.zeros((n_rec * int(n_dense), n))
    stats = np.array([0, 0, 0, 0, int(max_steps), 0], dtype=np.int64)
    ev, n_ev = _as_events(events, n_events)
    logsum = periodic_kernel(fc, jc, fa, fused, mode, x, v0, p, float(t0), float(period),
                             int(n_periods), n_plain, int(n_skip), float(rtol), float(atol),
                             float(max_step), sw_p, sw_ph, sw_t, int(n_dense), float(d0), strobe,
                             dense, stats, ev, n_ev, bool(tangent_error), method_code(method))
    n_avg = int(n_periods) - max(int(n_skip), n_plain)
    lle = logsum / (n_avg * period) if (mode != MODE_PLAIN and n_avg > 0) else np.nan
    k = np.arange(int(n_skip), int(n_periods))
    t_strobe = t0 + (k + 1) * period
    t_dense = t0 + (k[:, None] * period + np.arange(int(n_dense))[None, :] * period
                    / max(int(n_dense), 1)).ravel() if n_dense else np.zeros(0)
    status = int(stats[3])
    return PeriodicRun(strobe, t_strobe, dense, t_dense, float(lle), lyapunov or "none", x,
                       int(stats[0]), int(stats[1]), int(stats[2]), status, _MESSAGES[status],
                       int(stats[5]))


@dataclass
class LyapunovResult:
    """Largest Lyapunov exponent ``lle`` (1/unit of t), its ``method``, and the final state."""

    lle: float
    method: str
    y_final: np.ndarray
    nfev: int


def largest_lyapunov(f, y0, p, *, t_transient, t_average, renormalization_interval, jac=None,
                     method="auto", d0=1e-8, rtol=1e-9, atol=1e-12, t0=0.0, switch_period=0.0,
                     switch_phases=(), switch_times=(), alignment=None):
    """Largest Lyapunov exponent of any ODE ``y' = f(t, y; p)`` (numba ``f(t, y, p, dydt)``).

    Parameters
    ----------
    t_transient : time discarded before averaging (the tangent vector is aligned over its last
        half, or over ``alignment`` time units).
    t_average : averaging time.
    renormalization_interval : T between renormalisations (use the forcing period of a forced
        system so that stroboscopic points come for free).
    jac : Jacobian ``jac(t, y, p, J)``; with ``method="auto"`` it selects the variational method,
        without it the two-trajectory (Benettin) method with separation ``d0``.

    Returns
    -------
    LyapunovResult
    """
    T = float(renormalization_interval)
    n_skip = int(round(t_transient / T))
    n_avg = max(1, int(round(t_average / T)))
    n_align = n_skip // 2 if alignment is None else int(round(alignment / T))
    run = periodic_run(f, y0, p, T, n_skip + n_avg, n_skip=n_skip, t0=t0, lyapunov=method,
                       n_plain=n_skip - n_align, jac=jac, d0=d0, rtol=rtol, atol=atol,
                       switch_period=switch_period, switch_phases=switch_phases,
                       switch_times=switch_times)
    return LyapunovResult(run.lle, run.lle_method, run.y_final, run.nfev)
