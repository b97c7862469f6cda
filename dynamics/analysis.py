"""Analyses of a forced response: spectra, motion classification, impact states.

Generic functions on arrays (stroboscopic points, sampled signals); nothing here knows of gears
except :func:`impact_state`, which takes a mesh deflection history and its half backlash.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "spectrum",
    "Spectrum",
    "detect_period",
    "best_period",
    "zero_one_test",
    "classify_motion",
    "MotionClass",
    "impact_state",
    "ImpactState",
    "IMPACT_STATES",
]


@dataclass
class Spectrum:
    """One-sided amplitude spectrum: ``frequency`` (cycles per unit of t), ``amplitude``."""

    frequency: np.ndarray
    amplitude: np.ndarray


def spectrum(t, x, window="hann"):
    """Amplitude spectrum of a uniformly sampled signal (mean removed).

    Amplitudes are corrected for the window's coherent gain, so a pure sine of amplitude A that
    falls on a bin shows A.
    """
    t = np.asarray(t, float)
    x = np.asarray(x, float) - np.mean(x)
    n = x.size
    dt = (t[-1] - t[0]) / (n - 1)
    w = np.hanning(n) if window == "hann" else np.ones(n)
    X = np.fft.rfft(x * w)
    amp = 2.0 * np.abs(X) / np.sum(w)
    return Spectrum(np.fft.rfftfreq(n, dt), amp)


def _period_defects(points, n_max, scale=None):
    if isinstance(n_max, bool) or not isinstance(n_max, (int, np.integer)) or n_max < 1:
        from planetherm.errors import InputError

        raise InputError("n_max", n_max, "an integer >= 1 (forcing periods)")
    pts = np.asarray(points, float)
    if pts.ndim == 1:
        pts = pts[:, None]
    ref = float(np.max(np.abs(pts))) if scale is None else float(scale)
    ref = ref if ref > 0 else 1.0
    K = pts.shape[0]
    out = np.full(n_max + 1, np.inf)
    for n in range(1, min(n_max, K - 1) + 1):
        out[n] = np.max(np.abs(pts[n:] - pts[:-n])) / ref
    return out


def detect_period(points, n_max=64, tol=1e-4, scale=None):
    """Smallest n ≤ n_max with max_k ‖P_{k+n} − P_k‖∞ ≤ tol · scale, else 0.

    ``points``: stroboscopic (Poincaré) points, shape (K,) or (K, d); K ≥ 2 n_max + 1 is advised.
    ``scale`` defaults to max |P| (the size of the state).
    """
    d = _period_defects(points, n_max, scale)
    ok = np.nonzero(d <= tol)[0]
    return int(ok[0]) if ok.size else 0


def best_period(points, n_max=64, scale=None):
    """n ≤ n_max with the smallest return defect (used when the points have not settled)."""
    d = _period_defects(points, n_max, scale)
    # prefer the smallest n within a factor 2 of the best defect (a multiple of the period)
    best = np.min(d[1:])
    return int(np.nonzero(d <= 2 * best + 1e-300)[0][0])


def zero_one_test(x, n_c=100, seed=0):
    """Gottwald–Melbourne 0–1 test for chaos (correlation method, Gottwald & Melbourne 2009,
    SIAM J. Appl. Dyn. Syst. 8). Returns K ≈ 0 for regular, ≈ 1 for chaotic dynamics (median
    over ``n_c`` random c ∈ (π/5, 4π/5))."""
    x = np.asarray(x, float)
    x = x - x.mean()
    N = x.size
    ncut = N // 10
    rng = np.random.default_rng(seed)
    cs = rng.uniform(np.pi / 5, 4 * np.pi / 5, n_c)
    j = np.arange(1, N + 1)
    n = np.arange(1, ncut + 1)
    # all c at once (rows): the per-c loop of small arrays cost 20 ms per chaotic sweep point
    arg = np.outer(cs, j)
    pc = np.cumsum(x * np.cos(arg), axis=1)
    qc = np.cumsum(x * np.sin(arg), axis=1)
    M = np.empty((n_c, ncut))
    for i, k in enumerate(n):
        M[:, i] = np.mean((pc[:, k:] - pc[:, :-k]) ** 2 + (qc[:, k:] - qc[:, :-k]) ** 2, axis=1)
    Vosc = np.mean(x) ** 2 * (1 - np.cos(np.outer(cs, n))) / (1 - np.cos(cs))[:, None]
    D = M - Vosc
    # Pearson correlation of (n, D_c) for every c; K = 0 where D_c is constant
    nm = n - n.mean()
    Dm = D - D.mean(axis=1, keepdims=True)
    flat = np.std(D, axis=1) == 0
    with np.errstate(invalid="ignore", divide="ignore"):
        Ks = (Dm @ nm) / np.sqrt(np.sum(Dm ** 2, axis=1) * np.sum(nm ** 2))
    Ks[flat] = 0.0
    return float(np.median(Ks))


MOTION_KINDS = ("periodic", "quasi-periodic", "chaotic")


@dataclass
class MotionClass:
    """``kind`` one of periodic / quasi-periodic / chaotic; ``period`` n (0 if not periodic);
    ``label`` e.g. "period-2"; the evidence: ``lle``, ``zero_one`` K."""

    kind: str
    period: int
    label: str
    lle: float
    zero_one: float


def classify_motion(points, lle=None, *, n_max=64, tol=1e-4, lle_tol=None, period=None,
                    zero_one_threshold=0.5):
    """Classify a steady motion from its stroboscopic points (model.md §9).

    period-n: the points repeat after n ≤ ``n_max`` forcing periods (:func:`detect_period`);
    otherwise chaotic if the largest Lyapunov exponent ``lle`` (per unit of t, with the forcing
    ``period`` to make it per period) exceeds ``lle_tol`` (default 0.01 per forcing period), or,
    without an exponent, if the 0–1 test gives K > ``zero_one_threshold``; else quasi-periodic.
    """
    pts = np.asarray(points, float)
    n = detect_period(pts, n_max=n_max, tol=tol)
    first = pts if pts.ndim == 1 else pts[:, 0]
    K = zero_one_test(first) if (n == 0 and first.size >= 100) else np.nan
    lam = np.nan if lle is None else float(lle)
    if n > 0:
        return MotionClass("periodic", n, f"period-{n}", lam, K)
    per_period = lam * (period if period is not None else 1.0)
    thr = 0.01 if lle_tol is None else lle_tol
    if lle is not None and np.isfinite(lam):
        if per_period < -thr:
            # contracting but not settled within tol: periodic, period from the best return
            m = best_period(pts, n_max)
            return MotionClass("periodic", m, f"period-{m}", lam, K)
        chaotic = per_period > thr
    else:
        chaotic = bool(K > zero_one_threshold)
    if chaotic:
        return MotionClass("chaotic", 0, "chaotic", lam, K)
    return MotionClass("quasi-periodic", 0, "quasi-periodic", lam, K)


IMPACT_STATES = ("none", "tangential", "single-sided", "double-sided")


@dataclass
class ImpactState:
    """Impact state of one mesh: ``state`` in :data:`IMPACT_STATES`; ``min_deflection``,
    ``max_deflection``; time fractions in drive-side ``contact`` (δ > b), ``separation``
    (|δ| ≤ b) and ``back_contact`` (δ < −b)."""

    state: str
    min_deflection: float
    max_deflection: float
    contact: float
    separation: float
    back_contact: float

    @property
    def code(self) -> int:
        return IMPACT_STATES.index(self.state)


def impact_state(deflection, half_backlash, tangential_band):
    """Impact state of a mesh from its deflection history (model.md §9).

    none: min δ > b + β; tangential (grazing): |min δ − b| ≤ β; single-sided: −b < min δ < b − β;
    double-sided: min δ ≤ −b (checked first: back contact is never called grazing, even for
    b < β). Fractions from the (uniformly sampled) history.

    The grazing band β = ``tangential_band`` is an absolute length in the units of δ and b — in
    the dimensionless dynamics a fraction of the characteristic length b_c, the same for every
    system compared. A fixed band makes the state depend only on min δ − b as long as there is
    no back contact, so a pure backlash shift (δ and b moved together) cannot relabel a motion;
    a band proportional to b would.
    """
    d = np.asarray(deflection, float).ravel()
    b = float(half_backlash)
    lo, hi = float(d.min()), float(d.max())
    band = float(tangential_band)
    if lo <= -b:
        state = "double-sided"
    elif lo > b + band:
        state = "none"
    elif abs(lo - b) <= band:
        state = "tangential"
    else:
        state = "single-sided"
    return ImpactState(state, lo, hi, float(np.mean(d > b)), float(np.mean(np.abs(d) <= b)),
                       float(np.mean(d < -b)))
