"""Adaptive Dormand–Prince 8(5,3) ("DOP853") compiled with numba, same interface as the 5(4) kernel.

Hairer, Nørsett & Wanner, *Solving ODEs I* (2nd ed.), §II.10 and the Fortran code DOP853: the
coefficients (12 stages, FSAL, the 5th- and 3rd-order error estimators combined as
``‖e5‖² / sqrt(‖e5‖² + 0.01 ‖e3‖²)``, the 7th-order continuous extension with three extra
stages) are read from :mod:`scipy.integrate._ivp.dop853_coefficients`, and the step-size control
copies :class:`scipy.integrate.DOP853` (error exponent −1/8), so that this kernel takes scipy's
steps on a smooth problem.

Everything else is :func:`planetherm.dynamics.integrator._dopri_core`'s: exact stops at the
switching instants with stage times clamped inside the current smooth piece, the augmented modes
(variational, pair), the error norm over the first ``n_err`` components, and the switching
functions ``g`` of state kinks (:mod:`.kinks`; the root is located on the cubic Hermite
interpolant of the rejected step, which costs no extra evaluation).
"""
from __future__ import annotations

import numba
import numpy as np
from numba import types
from scipy.integrate._ivp import dop853_coefficients as _dc

from .integrator import (_ERR_EXP, _KERNEL_ARGS, _MAX_FACTOR, _MIN_FACTOR, _SAFETY, RHS_TYPE,
                         _eval, _initial_step, _next_switch)
from .kinks import CUT_MAX, MAX_CUTS, cut_fraction

__all__ = ["dop853_core"]

_NS = _dc.N_STAGES  # 12
_A = np.ascontiguousarray(_dc.A, dtype=np.float64)  # (16, 16): 12 stages, row 12 unused, 3 extra
_B = np.ascontiguousarray(_dc.B, dtype=np.float64)
_C = np.ascontiguousarray(_dc.C, dtype=np.float64)
_E3 = np.ascontiguousarray(_dc.E3, dtype=np.float64)
_E5 = np.ascontiguousarray(_dc.E5, dtype=np.float64)
_D = np.ascontiguousarray(_dc.D, dtype=np.float64)  # (4, 16)
assert _dc.N_STAGES_EXTENDED == 16 and _dc.INTERPOLATOR_POWER == 7
_ERR_EXP8 = -1.0 / 8.0  # scipy: -1 / (error_estimator_order + 1)
assert _ERR_EXP == -1.0 / 5.0  # the 5(4) kernel's; DOP853 has its own


@numba.njit(cache=True, error_model="numpy", inline="always")
def _stage(K, s, h, y, ytmp, n_all):
    """ytmp = y + h Σ_{j<s} A[s, j] K[j]."""
    for i in range(n_all):
        acc = 0.0
        for j in range(s):
            acc += _A[s, j] * K[j, i]
        ytmp[i] = y[i] + h * acc


def _dop853_core(f, jac, mode, t0, t1, y, p, rtol, atol, h, max_step, sw_period, sw_phases,
                 sw_times, t_eval, y_eval, i_eval, stats, g, n_g, n_err):
    """DOP853 version of :func:`~planetherm.dynamics.integrator._dopri_core` (same arguments,
    same ``stats`` and return value)."""
    n_all = y.size
    n = n_all if mode == 0 else n_all // 2
    xa = np.empty(n)
    xb = np.empty(n)
    da = np.empty(n)
    db = np.empty(n)
    J = np.zeros((n, n))
    K = np.empty((16, n_all))
    k1 = np.empty(n_all)
    ytmp = np.empty(n_all)
    ynew = np.empty(n_all)
    F = np.empty((7, n_all))
    eps = 2.220446049250313e-16
    ne = n_all if (n_err <= 0 or n_err > n_all) else n_err
    g0 = np.empty(max(n_g, 1))
    g1 = np.empty(max(n_g, 1))
    gm = np.empty(max(n_g, 1))
    kout = np.empty(n_all)

    t = t0
    seg_lo = -np.inf
    seg_hi = _next_switch(t, sw_period, sw_phases, sw_times)
    tau = 64.0 * eps * max(1.0, abs(t))
    te = min(max(t, seg_lo + tau), seg_hi - tau)
    stats[0] += _eval(f, jac, mode, te, y, p, k1, xa, xb, da, db, J)

    if h <= 0.0:  # scipy's select_initial_step with the 7th-order error estimator
        h = _initial_step(f, jac, mode, t, y, p, k1, ytmp, kout, xa, xb, da, db, J, rtol, atol,
                          t1 - t0, seg_lo, seg_hi, tau, max_step, 7, stats)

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
                K[0, i] = k1[i]
            for s in range(1, _NS):
                _stage(K, s, h, y, ytmp, n_all)
                te = min(max(t + _C[s] * h, seg_lo + tau), seg_hi - tau)
                stats[0] += _eval(f, jac, mode, te, ytmp, p, kout, xa, xb, da, db, J)
                for i in range(n_all):
                    K[s, i] = kout[i]
            for i in range(n_all):
                acc = 0.0
                for j in range(_NS):
                    acc += _B[j] * K[j, i]
                ynew[i] = y[i] + h * acc
            te = min(max(t + h, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, ynew, p, kout, xa, xb, da, db, J)
            for i in range(n_all):
                K[_NS, i] = kout[i]
            e5 = 0.0
            e3 = 0.0
            for i in range(ne):
                sc = atol + max(abs(y[i]), abs(ynew[i])) * rtol
                a5 = 0.0
                a3 = 0.0
                for j in range(_NS + 1):
                    a5 += _E5[j] * K[j, i]
                    a3 += _E3[j] * K[j, i]
                e5 += (a5 / sc) ** 2
                e3 += (a3 / sc) ** 2
            if e5 == 0.0 and e3 == 0.0:
                en = 0.0
            else:
                en = h * e5 / np.sqrt((e5 + 0.01 * e3) * ne)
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
                    fac = min(_MAX_FACTOR, _SAFETY * en ** _ERR_EXP8)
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
                theta = cut_fraction(g, n_g, t, h, y, ynew, p, 1, F, k1, kout, ytmp, g0, g1, gm)
                if theta < CUT_MAX:
                    h = max(theta * h, min_step)
                    cuts += 1
                    if stats.size > 5:
                        stats[5] += 1
                    continue
            h = max(h * max(_MIN_FACTOR, _SAFETY * en ** _ERR_EXP8), min_step)
            rejected = True
            stats[2] += 1

        # accepted step [t, t + h]; 7th-order dense output on it (three more stages)
        t_new = t_stop if landing else t + h
        if i_eval < n_eval and t_eval[i_eval] <= t_new:
            for s in range(_NS + 1, 16):
                _stage(K, s, h, y, ytmp, n_all)
                te = min(max(t + _C[s] * h, seg_lo + tau), seg_hi - tau)
                stats[0] += _eval(f, jac, mode, te, ytmp, p, kout, xa, xb, da, db, J)
                for i in range(n_all):
                    K[s, i] = kout[i]
            for i in range(n_all):
                dy = ynew[i] - y[i]
                F[0, i] = dy
                F[1, i] = h * K[0, i] - dy
                F[2, i] = 2.0 * dy - h * (K[_NS, i] + K[0, i])
                for r in range(4):
                    acc = 0.0
                    for j in range(16):
                        acc += _D[r, j] * K[j, i]
                    F[3 + r, i] = h * acc
            while i_eval < n_eval and t_eval[i_eval] <= t_new:
                if t_eval[i_eval] == t_new:
                    for i in range(n_all):
                        y_eval[i_eval, i] = ynew[i]
                else:
                    x = (t_eval[i_eval] - t) / h
                    for i in range(n_all):
                        acc = 0.0
                        for r in range(6, -1, -1):  # scipy's Dop853DenseOutput
                            acc += F[r, i]
                            acc *= x if (6 - r) % 2 == 0 else 1.0 - x
                        y_eval[i_eval, i] = y[i] + acc
                i_eval += 1
        for i in range(n_all):
            y[i] = ynew[i]
        stats[1] += 1
        nsteps += 1
        t = t_new
        h = h_next
        if landing and t_stop == seg_hi and t < t1:
            seg_lo = seg_hi
            seg_hi = _next_switch(t, sw_period, sw_phases, sw_times)
            tau = 64.0 * eps * max(1.0, abs(t))
            te = min(max(t, seg_lo + tau), seg_hi - tau)
            stats[0] += _eval(f, jac, mode, te, y, p, k1, xa, xb, da, db, J)
        else:
            for i in range(n_all):
                k1[i] = K[_NS, i]
    return h, i_eval


_CORE_SIGNATURE = types.Tuple((types.float64, types.int64))(
    *_KERNEL_ARGS, RHS_TYPE, types.int64, types.int64)
#: compiled DOP853 kernel (signature of :data:`~planetherm.dynamics.integrator.dopri_core`)
dop853_core = numba.njit(_CORE_SIGNATURE, cache=True, error_model="numpy")(_dop853_core)
