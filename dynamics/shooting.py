"""Periodic orbits by shooting on the stroboscopic map, with Floquet multipliers.

A k-periodic orbit of a system forced with period T is a fixed point of the k-fold stroboscopic
map P^k(y) = φ(kT; 0, y): Newton's method solves G(y) = P^k(y) − y = 0 with the Jacobian
G_y = M − I, where M = ∂φ(kT; 0, y)/∂y is the monodromy matrix. M is integrated with the
variational equations Φ' = J(t, y) Φ, Φ(0) = I (one tangent column at a time, by the compiled
integrator's variational mode, or by the system's fused ``[f, J v]`` right-hand side), so no
second integrator and no finite differences are needed (Seydel, *Practical Bifurcation and
Stability Analysis*, 3rd ed. 2010, §7.3; Nayfeh & Balachandran, *Applied Nonlinear Dynamics*,
1995, §3.2 and §5.4). The eigenvalues of M at the fixed point are the Floquet multipliers; the
orbit is asymptotically stable when all lie inside the unit circle.

Why no saltation matrix is needed. At a switching surface the fundamental matrix jumps by the
saltation matrix S = I + (f⁺ − f⁻) ∂t_s/∂y (Leine & Nijmeijer, *Dynamics and Bifurcations of
Non-Smooth Mechanical Systems*, 2004, §2.5), with ∂t_s/∂y = −n^T/(n^T f⁻) for a surface
h(y) = 0. S = I whenever either factor vanishes:

* backlash (dead zone |δ| = b) and friction on the elastic load μ k |f(δ)|: the vector field is
  continuous in the state (only its Jacobian jumps), f⁺ = f⁻;
* the mesh-stiffness wave and the friction direction jump in time only, at instants
  (n + φ_k) T that do not depend on the state, so ∂t_s/∂y = 0; the integrator stops exactly at
  them and the variational equations are integrated piece by piece.

Hence M is the product of the smooth pieces' fundamental matrices and the variational equations
alone give it (model.md §9). A system with state-dependent jumps of the field (impacts with a
restitution law) would need S and is not covered.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .integrator import (MODE_PLAIN, MODE_VARIATIONAL, _MESSAGES, _as_jac, _as_rhs,
                         _prepare_switches, dopri_kernel)
from .response import ForcedSystem

__all__ = ["PeriodicOrbit", "monodromy", "periodic_orbit", "orbit_samples", "floquet_stability"]

_EMPTY = np.zeros(0)
_EMPTY2 = np.zeros((0, 0))


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit of a forced system.

    ``state`` (n,) the orbit's state at t = 0 (mod kT), ``period_multiple`` k, ``period`` kT
    (in the system's time unit), ``monodromy`` (n, n), ``multipliers`` (n,) complex Floquet
    multipliers sorted by decreasing modulus, ``stable`` (all |μ| < 1), ``residual``
    ‖P^k(y) − y‖∞, ``iterations`` Newton iterations, ``converged``, ``nfev``.
    """

    state: np.ndarray
    period_multiple: int
    period: float
    monodromy: np.ndarray
    multipliers: np.ndarray
    stable: bool
    residual: float
    iterations: int
    converged: bool
    nfev: int = 0

    @property
    def spectral_radius(self) -> float:
        return float(np.max(np.abs(self.multipliers)))


def floquet_stability(M):
    """Floquet multipliers of a monodromy matrix (sorted by decreasing modulus) and the verdict
    ``stable`` = all |μ| < 1."""
    mu = np.linalg.eigvals(np.asarray(M, float))
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    return mu, bool(np.all(np.abs(mu) < 1.0))


def _switches(system):
    return _prepare_switches(system.period, system.switch_phases, ())


def _flow(system, y0, t0, t1, rtol, atol):
    """Plain flow φ(t1; t0, y0) by the compiled integrator; returns (y1, nfev)."""
    y = np.array(y0, dtype=np.float64).ravel().copy()
    sw_p, sw_ph, sw_t = _switches(system)
    stats = np.array([0, 0, 0, 0, 50_000_000], dtype=np.int64)
    dopri_kernel(_as_rhs(system.rhs), _as_jac(None), MODE_PLAIN, float(t0), float(t1), y,
                 np.ascontiguousarray(system.p, dtype=np.float64), rtol, atol, -1.0, np.inf,
                 sw_p, sw_ph, sw_t, _EMPTY, _EMPTY2, 0, stats)
    if stats[3] != 0:
        raise FloatingPointError(f"integration failed: {_MESSAGES[int(stats[3])]}")
    return y, int(stats[0])


def monodromy(system: ForcedSystem, y0, period_multiple=1, *, t0=0.0, rtol=1e-10, atol=1e-12):
    """State and monodromy matrix of the k-fold stroboscopic map at ``y0``.

    Integrates the variational equations v' = J(t, y) v for each unit vector e_j over
    [t0, t0 + kT] with the compiled integrator (mode "variational": the state and one tangent
    column in one augmented system, exact stops at the switching instants), or with the system's
    fused ``variational_rhs`` when it has one. Without a Jacobian the columns are central finite
    differences of the flow (step 1e-6 max(1, |y|)).

    Returns
    -------
    (y_end, M, nfev): φ(t0 + kT; t0, y0) (n,), M (n, n), function evaluations.
    """
    y0 = np.array(y0, dtype=np.float64).ravel()
    n = y0.size
    t1 = float(t0) + int(period_multiple) * float(system.period)
    p = np.ascontiguousarray(system.p, dtype=np.float64)
    sw_p, sw_ph, sw_t = _switches(system)
    M = np.empty((n, n))
    nfev = 0
    if system.jac is None and system.variational_rhs is None:
        y_end, nf = _flow(system, y0, t0, t1, rtol, atol)
        nfev += nf
        for j in range(n):
            h = 1e-6 * max(1.0, abs(y0[j]))
            e = np.zeros(n)
            e[j] = h
            yp, a = _flow(system, y0 + e, t0, t1, rtol, atol)
            ym, b = _flow(system, y0 - e, t0, t1, rtol, atol)
            M[:, j] = (yp - ym) / (2 * h)
            nfev += a + b
        return y_end, M, nfev
    fused = system.variational_rhs is not None
    f = _as_rhs(system.variational_rhs if fused else system.rhs)
    jac = _as_jac(None if fused else system.jac)
    mode = MODE_PLAIN if fused else MODE_VARIATIONAL
    ends = np.empty((n, n))
    for j in range(n):
        ya = np.zeros(2 * n)
        ya[:n] = y0
        ya[n + j] = 1.0
        stats = np.array([0, 0, 0, 0, 50_000_000], dtype=np.int64)
        dopri_kernel(f, jac, mode, float(t0), t1, ya, p, rtol, atol, -1.0, np.inf, sw_p, sw_ph,
                     sw_t, _EMPTY, _EMPTY2, 0, stats)
        if stats[3] != 0:
            raise FloatingPointError(f"integration failed: {_MESSAGES[int(stats[3])]}")
        nfev += int(stats[0])
        ends[j] = ya[:n]
        M[:, j] = ya[n:]
    # every column carries the same state; their spread is the integration error
    return ends.mean(axis=0), M, nfev


def periodic_orbit(system: ForcedSystem, guess, period_multiple=1, *, tol=1e-9, max_iter=30,
                   rtol=1e-10, atol=1e-12, n_settle=0) -> PeriodicOrbit:
    """Periodic orbit of ``period_multiple`` forcing periods by Newton shooting (Seydel 2010,
    §7.3): Newton on P^k(y) − y = 0 with the Jacobian M − I, M the monodromy matrix from the
    variational equations.

    No saltation matrix is needed (module docstring): the planetary vector field is continuous
    and piecewise smooth in the state (backlash dead zone, friction on the elastic load), so
    f⁺ = f⁻ on the state-dependent kinks, and the stiffness-wave and friction-direction jumps
    happen at state-independent instants, so ∂t_s/∂y = 0; in both cases S = I.

    Parameters
    ----------
    system : any :class:`ForcedSystem` (its ``jac`` or ``variational_rhs`` gives the
        variational equations; without either the monodromy is finite-differenced).
    guess : initial state (n,) at t = 0, e.g. a stroboscopic point of a brute-force run.
    period_multiple : k, the orbit's period in forcing periods (k-periodic orbit).
    tol : convergence when ‖P^k(y) − y‖∞ ≤ tol · max(1, ‖y‖∞).
    n_settle : forcing periods integrated from ``guess`` before Newton starts (a crude guess
        of a stable orbit is improved by letting it settle).
    rtol, atol : integration tolerances (tight: the Newton residual cannot beat them).

    Returns
    -------
    PeriodicOrbit
        ``converged`` False (with the last iterate) when Newton did not converge.
    """
    k = int(period_multiple)
    if k < 1:
        from planetherm.errors import InputError
        raise InputError("period_multiple", period_multiple, "an integer >= 1")
    y = np.array(guess, dtype=np.float64).ravel().copy()
    nfev = 0
    if n_settle > 0:
        y, nf = _flow(system, y, 0.0, n_settle * system.period, rtol, atol)
        nfev += nf
    res = np.inf
    M = np.eye(y.size)
    it = 0
    for it in range(1, max_iter + 1):
        y_end, M, nf = monodromy(system, y, k, rtol=rtol, atol=atol)
        nfev += nf
        G = y_end - y
        res = float(np.max(np.abs(G)))
        if res <= tol * max(1.0, float(np.max(np.abs(y)))):
            break
        try:
            dy = np.linalg.solve(M - np.eye(y.size), -G)
        except np.linalg.LinAlgError:
            dy = np.linalg.lstsq(M - np.eye(y.size), -G, rcond=None)[0]
        # damped step: backlash kinks make the map only piecewise smooth, so a full Newton step
        # from far away may overshoot into another piece
        step = 1.0
        for _ in range(8):
            y_try = y + step * dy
            ye, nf = _flow(system, y_try, 0.0, k * system.period, rtol, atol)
            nfev += nf
            if np.max(np.abs(ye - y_try)) < res or step < 0.02:
                break
            step *= 0.5
        y = y_try
    else:
        it = max_iter
    converged = res <= tol * max(1.0, float(np.max(np.abs(y))))
    mu, stable = floquet_stability(M)
    return PeriodicOrbit(y, k, k * float(system.period), M, mu, stable, res, it, bool(converged),
                         nfev)


def orbit_samples(system: ForcedSystem, orbit: PeriodicOrbit, n_samples=64, *, rtol=1e-10,
                  atol=1e-12):
    """The orbit sampled at ``n_samples`` uniform instants over its period: (t (m,), Y (m, n))."""
    from .integrator import integrate

    t = np.linspace(0.0, orbit.period, int(n_samples), endpoint=False)
    sol = integrate(system.rhs, orbit.state, (0.0, orbit.period), system.p, t_eval=t, rtol=rtol,
                    atol=atol, switch_period=system.period, switch_phases=system.switch_phases)
    return t, sol.y
