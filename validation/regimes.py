"""Regime and impact labels of the dynamics, their runs along a parameter, and chaotic intervals.

Regime labels: ``"P<n>"`` (also ``"period-n"``, ``"nT"``, ``"periodic"``) for period-n motion,
``"QP"`` (``"quasi-periodic"``) and ``"C"`` (``"chaos"``, ``"chaotic"``).
Impact states: ``"no impact"``, ``"tangential"``, ``"single-sided"``, ``"double-sided"``
(or 0, 1, 2).
"""
from __future__ import annotations

import math
import re
from typing import NamedTuple

import numpy as np

from planetherm.errors import InputError
from planetherm.validation.trends import _arr

__all__ = [
    "PERIODIC", "QUASI_PERIODIC", "CHAOTIC", "UNKNOWN", "regime_kind", "regime_period",
    "regime_complexity", "regime_intervals", "ChaoticInterval", "chaotic_interval",
    "NO_IMPACT", "TANGENTIAL", "SINGLE_SIDED", "DOUBLE_SIDED", "impact_state",
]

PERIODIC, QUASI_PERIODIC, CHAOTIC, UNKNOWN = "periodic", "quasi-periodic", "chaotic", "unknown"
# a period is a whole number of forcing periods, 1 or more: "P0", "0T", "P01" name no motion
_PERIOD = re.compile(r"^(?:p|period|periodic)[\s_-]*([1-9]\d*)?$|^([1-9]\d*)\s*t$")
_QP = {"qp", "quasi-periodic", "quasiperiodic", "quasi periodic", "quasi_periodic"}
_CHAOS = {"c", "ch", "chaos", "chaotic"}


def regime_kind(label) -> str:
    """``"periodic"``, ``"quasi-periodic"``, ``"chaotic"`` or ``"unknown"`` for a regime label."""
    t = str(label).strip().lower()
    if _PERIOD.match(t):
        return PERIODIC
    if t in _QP:
        return QUASI_PERIODIC
    if t in _CHAOS:
        return CHAOTIC
    return UNKNOWN


def regime_period(label) -> int | None:
    """The period n of a periodic label (``"P2"``, ``"period-2"``, ``"2T"``), else None."""
    m = _PERIOD.match(str(label).strip().lower())
    if not m:
        return None
    n = m.group(1) or m.group(2)
    return int(n) if n else None


def regime_complexity(label) -> float:
    """Ordering of regimes: period n -> n (1 if unstated), QP -> 1e3, chaos -> 1e6, unknown NaN."""
    kind = regime_kind(label)
    if kind == PERIODIC:
        return float(regime_period(label) or 1)
    return {QUASI_PERIODIC: 1e3, CHAOTIC: 1e6}.get(kind, math.nan)


def _labels(name, labels, n) -> list[str]:
    out = [str(v) for v in labels]
    if len(out) != n:
        raise InputError(name, f"{len(out)} labels", f"{n} labels (one per point)")
    return out


def regime_intervals(x, labels) -> list[tuple[str, float, float]]:
    """Runs of equal regime along x (sorted): ``[(label, x_first, x_last), ...]``.

    Labels are normalised (``"P2"``, ``"QP"``, ``"C"``, or the label itself when unknown).
    """
    x = _arr("x", x)
    lab = _labels("labels", labels, x.size)
    i = np.argsort(x, kind="stable")

    def norm(v):
        k = regime_kind(v)
        if k == PERIODIC:
            n = regime_period(v)
            return f"P{n}" if n else "P"
        return {QUASI_PERIODIC: "QP", CHAOTIC: "C"}.get(k, v)

    out = []
    for j in i:
        name = norm(lab[j])
        if out and out[-1][0] == name:
            out[-1][2] = float(x[j])
        else:
            out.append([name, float(x[j]), float(x[j])])
    return [tuple(r) for r in out]


class ChaoticInterval(NamedTuple):
    """Extent of chaos along a parameter: total length, first and last chaotic value, count."""

    length: float
    onset: float | None
    exit: float | None
    n_points: int


def chaotic_interval(x, lle, threshold: float = 0.0) -> ChaoticInterval:
    """Where ``LLE > threshold`` along x: each sample owns half the gap to its neighbours.

    Parameters
    ----------
    x : array
        Control parameter (mesh frequency Omega in rad/s, or torque), any order.
    lle : array
        Largest Lyapunov exponent at each x (any consistent unit).
    threshold : float
        LLE above which the motion counts as chaotic (0 in theory; a small positive value
        guards against the finite-time estimate's noise).
    """
    x = _arr("x", x)
    lle = _arr("lle", lle, n=x.size)
    i = np.argsort(x, kind="stable")
    x, lle = x[i], lle[i]
    edges = np.concatenate([[x[0]], 0.5 * (x[1:] + x[:-1]), [x[-1]]])
    widths = np.diff(edges)
    chaos = lle > threshold
    if not chaos.any():
        return ChaoticInterval(0.0, None, None, 0)
    return ChaoticInterval(float(widths[chaos].sum()), float(x[chaos][0]), float(x[chaos][-1]),
                           int(chaos.sum()))


NO_IMPACT, TANGENTIAL, SINGLE_SIDED, DOUBLE_SIDED = "no impact", "tangential", "single-sided", "double-sided"
_IMPACT = {
    NO_IMPACT: {"no impact", "no-impact", "no_impact", "none", "ni", "0", "no"},
    TANGENTIAL: {"tangential", "grazing", "tangential impact"},
    SINGLE_SIDED: {"single-sided", "single sided", "single_sided", "single", "si", "1",
                   "one-sided", "single-sided impact"},
    DOUBLE_SIDED: {"double-sided", "double sided", "double_sided", "double", "di", "2",
                   "two-sided", "double-sided impact"},
}


def impact_state(label) -> str:
    """Normalise an impact state to ``"no impact"``, ``"tangential"`` (grazing), ``"single-sided"``
    or ``"double-sided"`` (the four states of the study, after its ref. 35)."""
    t = str(label).strip().lower()
    for state, names in _IMPACT.items():
        if t in names:
            return state
    raise InputError("impact state", label, "no impact | tangential | single-sided | double-sided (or 0, 1, 2)")
