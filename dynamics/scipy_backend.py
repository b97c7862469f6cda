"""Reference backend of :func:`~planetherm.dynamics.integrator.integrate`: scipy's solve_ivp
restarted on every smooth piece between switching instants, the field evaluated strictly inside
each piece (the compiled kernels are tested against it)."""
from __future__ import annotations

import numpy as np

__all__ = ["switch_instants", "integrate_scipy"]


def switch_instants(t0, t1, switch_period=0.0, switch_phases=(), switch_times=()):
    """All switching instants strictly inside ``(t0, t1)``, sorted.

    ``switch_period`` T > 0 with ``switch_phases`` φ_k ∈ [0, 1) gives the instants (n + φ_k) T;
    ``switch_times`` are extra absolute instants.
    """
    out = [np.asarray(switch_times, dtype=float).ravel()]
    phases = np.asarray(switch_phases, dtype=float).ravel()
    if switch_period > 0 and phases.size:
        n0 = int(np.floor(t0 / switch_period)) - 1
        n1 = int(np.ceil(t1 / switch_period)) + 1
        cyc = np.arange(n0, n1 + 1)
        out.append(((cyc[:, None] + phases[None, :]) * switch_period).ravel())
    ts = np.unique(np.concatenate(out))
    tol = 64 * np.finfo(float).eps * np.maximum(1.0, np.abs(ts))
    return ts[(ts > t0 + tol) & (ts < t1 - tol)]


def integrate_scipy(f, y, t0, t1, p, te, rtol, atol, sw_period, sw_phases, sw_times, max_step,
                    start, method="RK45"):
    """Reference backend: solve_ivp(method) on each smooth piece, f evaluated inside the piece."""
    import time

    from scipy.integrate import solve_ivp

    edges = np.concatenate(([t0], switch_instants(t0, t1, sw_period, sw_phases, sw_times), [t1]))
    y_eval = np.zeros((te.size, y.size))
    nfev = nacc = 0
    status = 0
    buf = np.zeros(y.size)
    for a, b in zip(edges[:-1], edges[1:]):
        tau_a = 64 * np.finfo(float).eps * max(1.0, abs(a))
        tau_b = 64 * np.finfo(float).eps * max(1.0, abs(b))
        lo, hi = a + tau_a, b - tau_b

        def fun(t, yy, lo=lo, hi=hi):
            out = np.empty_like(buf)
            f(min(max(t, lo), hi), np.ascontiguousarray(yy), p, out)
            return out

        sel = (te >= a) & (te <= b) if a == t0 else (te > a) & (te <= b)
        ts = te[sel]
        seg_t = ts if (ts.size and ts[-1] == b) else np.append(ts, b)
        res = solve_ivp(fun, (a, b), y, method=method, rtol=rtol, atol=atol, t_eval=seg_t,
                        max_step=max_step)
        nfev += res.nfev
        # a piece that fails before its first output instant returns res.t as an empty list;
        # the output instants it did reach are kept
        reached = np.size(res.t)
        nacc += reached
        k = min(reached, ts.size)
        if k:
            y_eval[np.flatnonzero(sel)[:k]] = np.asarray(res.y)[:, :k].T
        if res.status != 0:
            status = 3
            break
        y = res.y[:, -1].copy()
    from .integrator import _MESSAGES, Solution  # the front end imports this module first

    return Solution(te, y_eval, y, int(nfev), int(nacc), 0, status, _MESSAGES[status], "scipy",
                    time.perf_counter() - start)
