"""Pseudo-arclength continuation of periodic orbits in a parameter, with bifurcation detection.

Unknowns X = (y, λ): the orbit's state at t = 0 and the parameter (Ω, a torque, any value a
factory λ → :class:`ForcedSystem` takes). Along the branch G(y, λ) = P^k(y; λ) − y = 0, with
G_y = M − I from the variational equations (:func:`~planetherm.dynamics.shooting.monodromy`) and
G_λ by a central difference of the flow. Keller's pseudo-arclength method (Keller 1977, in
*Applications of Bifurcation Theory*; Seydel 2010, §4.5; Allgower & Georg, *Numerical
Continuation Methods*, 1990, ch. 2): tangent t = null vector of [G_y G_λ] (SVD), predictor
X + h t, corrector Newton on [G(X); t·(X − X_pred)] = 0, so that folds (λ turning back) are passed
like any other point. The step adapts to the corrector's iterations and to the turn of the
tangent.

Test functions between consecutive points (Seydel 2010, §5.4 and §7.4; Kuznetsov, *Elements of
Applied Bifurcation Theory*, 3rd ed. 2004, §10.2):

* fold (multiplier +1): the λ-component of the tangent changes sign;
* period doubling (multiplier −1): det(M + I) changes sign (complex pairs contribute |μ + 1|²);
* Neimark–Sacker (a complex pair crosses |μ| = 1): the number of non-real multipliers outside the
  unit circle changes; test function |μ_c| − 1 of the largest non-real pair.

Each event is located by regula falsi (Illinois) on the arclength from the last point before
it. At a period doubling the branch is switched to the doubled orbit: with v the eigenvector of
μ = −1, the 2k-periodic orbit is found from y* + ε v with the constraint v·(y − y*) = ε
(Seydel 2010, §7.6.1) and continued in its turn.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .shooting import _flow, floquet_stability, monodromy, periodic_orbit

__all__ = ["SpecialPoint", "Branch", "continue_orbits", "ContinuationSettings"]


@dataclass(frozen=True)
class ContinuationSettings:
    """Step control (arclength in the joint (y, λ) space), Newton and integration tolerances."""

    step: float = 0.01
    min_step: float = 1e-6
    max_step: float = 0.05
    max_points: int = 400
    newton_tol: float = 1e-9
    max_newton: int = 8
    min_cos_turn: float = 0.97
    rtol: float = 1e-10
    atol: float = 1e-12
    fd_step: float = 1e-6
    refine_iterations: int = 12


@dataclass(frozen=True)
class SpecialPoint:
    """A detected bifurcation: ``kind`` "fold" | "period-doubling" | "neimark-sacker";
    ``value`` λ, ``state`` (n,), ``multipliers`` (n,), ``critical`` the multiplier that crossed,
    ``eigenvector`` its (real part) eigenvector, ``index`` the branch point before it,
    ``period_multiple`` k of the orbit."""

    kind: str
    value: float
    state: np.ndarray
    multipliers: np.ndarray
    critical: complex
    eigenvector: np.ndarray
    index: int
    period_multiple: int


@dataclass(frozen=True)
class Branch:
    """A continued branch of k-periodic orbits.

    ``values`` (K,) λ, ``states`` (K, n) states at t = 0, ``strobe`` (K, k, n) the k stroboscopic
    points of each orbit, ``amplitude`` (K, n) max |y_i| over the orbit, ``multipliers`` (K, n),
    ``stable`` (K,), ``special`` detected bifurcations, ``children`` branches switched to at
    period doublings, ``stop_reason``, ``nfev``, ``wall_time_s``.
    """

    parameter: str
    period_multiple: int
    values: np.ndarray
    states: np.ndarray
    strobe: np.ndarray
    amplitude: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    special: tuple = ()
    children: tuple = ()
    stop_reason: str = ""
    nfev: int = 0
    wall_time_s: float = 0.0

    def all_branches(self):
        """This branch and every branch switched to from it, depth first."""
        out = [self]
        for c in self.children:
            out += c.all_branches()
        return out

    def special_points(self, kind=None):
        return [s for b in self.all_branches() for s in b.special if kind in (None, s.kind)]


@dataclass
class _Point:
    X: np.ndarray
    M: np.ndarray
    t: np.ndarray
    J: np.ndarray = None


class _Problem:
    """G(y, λ) = P^k(y; λ) − y and its derivatives for one factory and k."""

    def __init__(self, factory, k, s: ContinuationSettings):
        self.factory, self.k, self.s = factory, int(k), s
        self.nfev = 0

    def residual_and_jacobian(self, X):
        y, lam = X[:-1], float(X[-1])
        system = self.factory(lam)
        y_end, M, nf = monodromy(system, y, self.k, rtol=self.s.rtol, atol=self.s.atol)
        h = self.s.fd_step * max(1.0, abs(lam))
        yp, a = _flow(self.factory(lam + h), y, 0.0, self.k * self.factory(lam + h).period,
                      self.s.rtol, self.s.atol)
        ym, b = _flow(self.factory(lam - h), y, 0.0, self.k * self.factory(lam - h).period,
                      self.s.rtol, self.s.atol)
        self.nfev += nf + a + b
        J = np.hstack([M - np.eye(y.size), ((yp - ym) / (2 * h))[:, None]])
        return y_end - y, J, M

    def tangent(self, J, reference):
        t = np.linalg.svd(J)[2][-1]
        if np.dot(t, reference) < 0:
            t = -t
        return t / np.linalg.norm(t)

    def residual(self, X):
        """G(y, λ) alone (one plain flow)."""
        system = self.factory(float(X[-1]))
        y_end, nf = _flow(system, X[:-1], 0.0, self.k * system.period, self.s.rtol, self.s.atol)
        self.nfev += nf
        return y_end - X[:-1]

    def _converged(self, G, X):
        return np.max(np.abs(G)) <= self.s.newton_tol * max(1.0, float(np.max(np.abs(X[:-1]))))

    def correct(self, X_pred, t, J_chord=None):
        """Corrector on [G; t·(X − X_pred)] = 0; returns (point or None, iterations).

        With ``J_chord`` (the Jacobian at the previous point) a chord iteration first: one
        factorisation, one plain flow per iteration, the monodromy only at the converged point
        (about n times cheaper per iteration); full Newton if the chord stalls."""
        from scipy.linalg import lu_factor, lu_solve

        if J_chord is not None:
            X = X_pred.copy()
            try:
                lu = lu_factor(np.vstack([J_chord, t[None, :]]))
                last = np.inf
                for it in range(1, self.s.max_newton + 3):
                    G = self.residual(X)
                    if not np.all(np.isfinite(G)):
                        break
                    if self._converged(G, X):
                        G, J, M = self.residual_and_jacobian(X)
                        if self._converged(G, X):
                            return _Point(X, M, self.tangent(J, t), J), it
                        break
                    dX = lu_solve(lu, -np.concatenate([G, [np.dot(t, X - X_pred)]]))
                    size = float(np.max(np.abs(dX)))
                    if not size < 0.5 * last:  # not contracting fast enough: full Newton
                        break
                    last = size
                    X = X + dX
            except (FloatingPointError, ValueError, np.linalg.LinAlgError):
                pass
        X = X_pred.copy()
        for it in range(1, self.s.max_newton + 1):
            try:
                G, J, M = self.residual_and_jacobian(X)
            except (FloatingPointError, ValueError):  # ValueError: InputError of the factory
                return None, it
            if not np.all(np.isfinite(G)):
                return None, it
            if self._converged(G, X):
                return _Point(X, M, self.tangent(J, t), J), it
            A = np.vstack([J, t[None, :]])
            rhs = -np.concatenate([G, [np.dot(t, X - X_pred)]])
            try:
                dX = np.linalg.solve(A, rhs)
            except np.linalg.LinAlgError:
                return None, it
            X = X + dX
        return None, self.s.max_newton


def _n_complex_outside(mu):
    c = np.abs(mu.imag) > 1e-7 * np.maximum(np.abs(mu), 1e-300)
    return int(np.sum(c & (np.abs(mu) > 1.0)))


def _psi(kind, pt: _Point):
    if kind == "fold":
        return float(pt.t[-1])
    mu = np.linalg.eigvals(pt.M)
    if kind == "period-doubling":
        return float(np.real(np.prod(mu + 1.0)))
    c = mu[np.abs(mu.imag) > 1e-7 * np.maximum(np.abs(mu), 1e-300)]
    return float(np.max(np.abs(c)) - 1.0) if c.size else -1.0


def _events(a: _Point, b: _Point):
    out = []
    if np.sign(a.t[-1]) != np.sign(b.t[-1]):
        out.append("fold")
    if np.sign(_psi("period-doubling", a)) != np.sign(_psi("period-doubling", b)):
        out.append("period-doubling")
    mua, mub = np.linalg.eigvals(a.M), np.linalg.eigvals(b.M)
    if _n_complex_outside(mua) != _n_complex_outside(mub):
        out.append("neimark-sacker")
    return out


def _locate(prob: _Problem, kind, a: _Point, b: _Point, h_ab, index):
    """Regula falsi (Illinois) on the arclength s ∈ (0, h_ab) from ``a`` for the event."""
    s0, s1 = 0.0, h_ab
    f0, f1 = _psi(kind, a), _psi(kind, b)
    best = b if abs(f1) < abs(f0) else a
    side = 0
    for _ in range(prob.s.refine_iterations):
        if f1 == f0:
            break
        s = s1 - f1 * (s1 - s0) / (f1 - f0)
        if not (min(s0, s1) < s < max(s0, s1)):
            s = 0.5 * (s0 + s1)
        pt, _ = prob.correct(a.X + s * a.t, a.t, a.J)
        if pt is None:
            break
        fs = _psi(kind, pt)
        best = pt
        if abs(fs) < 1e-12 or abs(s1 - s0) < 1e-12 * max(1.0, h_ab):
            break
        if np.sign(fs) == np.sign(f1):
            s1, f1 = s, fs
            if side == -1:
                f0 *= 0.5
            side = -1
        else:
            s0, f0 = s, fs
            if side == 1:
                f1 *= 0.5
            side = 1
    mu, vec = np.linalg.eig(best.M)
    target = {"fold": 1.0, "period-doubling": -1.0}.get(kind)
    if target is None:
        cplx = np.abs(mu.imag) > 1e-7 * np.abs(mu)
        j = int(np.argmin(np.where(cplx, np.abs(np.abs(mu) - 1.0), np.inf)))
    else:
        j = int(np.argmin(np.abs(mu - target)))
    v = np.real(vec[:, j])
    v = v / np.linalg.norm(v)
    order = np.argsort(-np.abs(mu), kind="stable")
    return SpecialPoint(kind, float(best.X[-1]), best.X[:-1].copy(), mu[order], complex(mu[j]),
                        v, int(index), prob.k)


def _strobe_and_amplitude(factory, X, k, s, n_samples=64):
    from .integrator import integrate

    system = factory(float(X[-1]))
    T = system.period
    t = np.linspace(0.0, k * T, k * n_samples + 1)
    sol = integrate(system.rhs, X[:-1], (0.0, k * T), system.p, t_eval=t, rtol=s.rtol,
                    atol=s.atol, switch_period=T, switch_phases=system.switch_phases)
    Y = sol.y
    return Y[n_samples::n_samples][:k], np.max(np.abs(Y), axis=0)


def _switch_to_doubled(prob: _Problem, sp: SpecialPoint, bounds, eps_rel=1e-2):
    """Solve the 2k-periodic orbit near the period doubling ``sp`` (module docstring)."""
    prob2 = _Problem(prob.factory, 2 * prob.k, prob.s)
    v = sp.eigenvector
    y_star = sp.state
    n = y_star.size
    for eps in (eps_rel, 0.3 * eps_rel, 3 * eps_rel):
        amp = eps * max(1.0, float(np.max(np.abs(y_star))))
        X = np.concatenate([y_star + amp * v, [sp.value]])
        for _ in range(prob.s.max_newton + 4):
            try:
                G, J, M = prob2.residual_and_jacobian(X)
            except (FloatingPointError, ValueError):
                break
            c = np.dot(v, X[:n] - y_star) - amp
            scale = max(1.0, float(np.max(np.abs(X[:n]))))
            if np.max(np.abs(G)) <= prob.s.newton_tol * scale and abs(c) < 1e-12 * scale:
                if not (bounds[0] <= X[-1] <= bounds[1]):
                    break
                ref = np.concatenate([v, [0.0]])
                pt = _Point(X, M, prob2.tangent(J, ref), J)
                prob.nfev += prob2.nfev
                return prob2, pt
            A = np.vstack([J, np.concatenate([v, [0.0]])[None, :]])
            try:
                X = X + np.linalg.solve(A, -np.concatenate([G, [c]]))
            except np.linalg.LinAlgError:
                break
            if not np.all(np.isfinite(X)):
                break
    prob.nfev += prob2.nfev
    return None, None


def _split(y_half, y) -> float:
    """Split max|P^{k/2}(y) − y| of a doubled orbit, relative to max|y| above 1 and absolute below
    (as a mixed rtol/atol), so that a small-amplitude orbit is not read as split by its round-off."""
    return float(np.max(np.abs(y_half - y))) / max(1.0, float(np.max(np.abs(y))))


def _known_rejoin(children, value, max_step) -> bool:
    """Whether a doubled branch of ``children`` already rejoined its parent at the doubling at
    ``value``: it ended by rejoining within two maximum steps of it (a bubble's second doubling)."""
    return any(c.stop_reason.startswith("rejoined") and abs(c.values[-1] - value) < 2 * max_step
               for c in children)


def _run(prob: _Problem, first: _Point, bounds, parameter, doublings_left, switch_doubling,
         progress=None, doubled=False):
    s = prob.s
    split = []
    start = time.perf_counter()
    pts = [first]
    h = s.step
    reason = "max_points"
    specials = []
    while len(pts) < s.max_points:
        a = pts[-1]
        pt, iters = prob.correct(a.X + h * a.t, a.t, a.J)
        ok = pt is not None and np.dot(pt.t, a.t) >= s.min_cos_turn
        if not ok:
            h *= 0.5
            if h < s.min_step:
                reason = "step below min_step"
                break
            continue
        for kind in _events(a, pt):
            specials.append(_locate(prob, kind, a, pt, h, len(pts) - 1))
        pts.append(pt)
        if progress is not None:
            progress(prob.k, len(pts), float(pt.X[-1]), h, iters)
        if not (bounds[0] <= pt.X[-1] <= bounds[1]):
            reason = "left the parameter range"
            break
        if len(pts) > 10 and np.linalg.norm(pt.X - first.X) < 0.5 * h:
            reason = "closed branch"
            break
        if doubled:
            # a doubled branch ends where it rejoins the period-k/2 branch (at another period
            # doubling of it): the split ‖P^{k/2}(y) − y‖ has a deep minimum there, beyond
            # which the corrector would follow the parent or the orbit's time-shifted copy
            system = prob.factory(float(pt.X[-1]))
            y = pt.X[:-1]
            y_half, nf = _flow(system, y, 0.0, prob.k // 2 * system.period, s.rtol, s.atol)
            prob.nfev += nf
            split.append(_split(y_half, y))
            if split[-1] < 1e-7 or (len(split) >= 3 and split[-2] < min(split[-3], split[-1])
                                    and split[-2] < 0.05 * max(split)):
                reason = "rejoined the period-k/2 branch"
                break
        h = min(h * 1.5, s.max_step) if iters <= 4 else (h * 0.7 if iters >= 8 else h)
    X = np.array([p.X for p in pts])
    k = prob.k
    strobe, amp = zip(*(_strobe_and_amplitude(prob.factory, x, k, s) for x in X))
    mus, stab = zip(*(floquet_stability(p.M) for p in pts))
    children = []
    if switch_doubling and doublings_left > 0:
        for sp in specials:
            if sp.kind != "period-doubling":
                continue
            if _known_rejoin(children, sp.value, s.max_step):
                continue
            prob2, pt2 = _switch_to_doubled(prob, sp, bounds)
            if prob2 is not None:
                children.append(_run(prob2, pt2, bounds, parameter, doublings_left - 1,
                                     switch_doubling, progress, doubled=True))
    return Branch(parameter, k, X[:, -1].copy(), X[:, :-1].copy(), np.array(strobe),
                  np.array(amp), np.array(mus), np.array(stab, bool), tuple(specials),
                  tuple(children), reason, prob.nfev, time.perf_counter() - start)


def continue_orbits(factory, start, guess, *, stop, parameter=None, period_multiple=1,
                    direction=1, settings=None, n_settle=0, switch_doubling=True,
                    max_doublings=1, progress=None, **setting_overrides) -> Branch:
    """Continue the k-periodic orbit through ``start`` over the parameter range ``stop``.

    Parameters
    ----------
    factory : callable λ → :class:`ForcedSystem` (:class:`~planetherm.dynamics.PlanetarySweep`
        for Ω or torque, :class:`~planetherm.dynamics.oscillators.DuffingFactory`, ...).
    start : λ of the first orbit; ``guess`` its approximate state at t = 0 (refined by
        :func:`~planetherm.dynamics.shooting.periodic_orbit`, after ``n_settle`` periods).
    stop : (λ_min, λ_max): continuation ends when the branch leaves this range.
    direction : +1 to start towards increasing λ, −1 towards decreasing λ.
    settings : :class:`ContinuationSettings` (or its fields as keywords).
    switch_doubling, max_doublings : at each period doubling, switch to and continue the
        doubled orbit, down to ``max_doublings`` levels of the cascade.
    progress : optional ``progress(k, n_points, value, step, newton_iterations)`` called after
        every accepted point.

    Returns
    -------
    Branch
        with ``special`` (folds, period doublings, Neimark–Sacker points) and ``children``.
    """
    from planetherm.errors import InputError

    s = settings or ContinuationSettings()
    if setting_overrides:
        import dataclasses

        s = dataclasses.replace(s, **setting_overrides)
    lo, hi = float(min(stop)), float(max(stop))
    if not lo <= float(start) <= hi:
        raise InputError("start", start, f"inside stop = [{lo:g}, {hi:g}]")
    if direction not in (1, -1):
        raise InputError("direction", direction, "+1 or -1")
    parameter = parameter or getattr(factory, "name", None) or "parameter"
    orbit = periodic_orbit(factory(float(start)), guess, period_multiple, tol=s.newton_tol,
                           rtol=s.rtol, atol=s.atol, n_settle=n_settle)
    if not orbit.converged:
        raise InputError("guess", "...", "a state near a periodic orbit",
                         f"shooting did not converge (residual {orbit.residual:.2e})")
    prob = _Problem(factory, period_multiple, s)
    X0 = np.concatenate([orbit.state, [float(start)]])
    _, J, M = prob.residual_and_jacobian(X0)
    ref = np.zeros(X0.size)
    ref[-1] = direction
    first = _Point(X0, M, prob.tangent(J, ref), J)
    return _run(prob, first, (lo, hi), parameter, int(max_doublings), switch_doubling, progress)
