"""Trend tools for the claims: least-squares fits, slopes, monotonicity, ordering, maxima.

Pure functions on 1-D arrays (any consistent units); nothing here knows about gears or claims.
Data that cannot carry a verdict (too few points, non-finite values) raises
:class:`InsufficientData`, which the ``check_*`` functions of
:mod:`planetherm.validation.claims` turn into an "inconclusive" verdict; other
:class:`~planetherm.errors.InputError` (mismatched lengths, x <= 0 for a log fit) propagate.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from planetherm.errors import InputError

__all__ = [
    "InsufficientData", "Fit", "fit_linear", "fit_log", "secant_slopes", "is_monotone",
    "decreasing_slope", "ordered", "pointwise_greater", "maximum_position",
]


class InsufficientData(InputError):
    """Data not usable for a verdict (too few points, non-finite values).

    The ``check_*`` functions of :mod:`planetherm.validation.claims` turn it into an
    "inconclusive" verdict; other
    :class:`~planetherm.errors.InputError` (mismatched lengths, bad labels) propagate.
    """


def _arr(name: str, values, n: int | None = None, min_len: int = 1) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    if a.ndim != 1:
        raise InputError(name, f"array of shape {a.shape}", "a 1-D sequence")
    if n is not None and a.size != n:
        raise InputError(name, f"{a.size} values", f"{n} values (one per point)")
    if a.size < min_len:
        raise InsufficientData(name, f"{a.size} point(s)", f"at least {min_len} points")
    if not np.all(np.isfinite(a)):
        bad = np.flatnonzero(~np.isfinite(a)).tolist()
        raise InsufficientData(name, f"non-finite values at indices {bad}", "finite values")
    return a


class Fit(NamedTuple):
    """Least-squares fit ``y = intercept + slope * f(x)`` and its coefficient of determination."""

    intercept: float
    slope: float
    r2: float


def fit_linear(x, y) -> Fit:
    """Least-squares line ``y = a + b x``; ``R^2 = 1 - SS_res/SS_tot`` (1 for exact data)."""
    x = _arr("x", x, min_len=2)
    y = _arr("y", y, n=x.size)
    b, a = np.polyfit(x, y, 1)
    res = y - (a + b * x)
    ss_res, ss_tot = float(res @ res), float(((y - y.mean()) ** 2).sum())
    # constant data: exact when the residuals are round-off of the data's own size (an absolute
    # 1e-30 called a constant 5.0 inexact: its residuals are ~1e-15)
    exact = ss_res <= y.size * (1e-12 * max(1.0, float(np.max(np.abs(y))))) ** 2
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else (1.0 if exact else 0.0)
    return Fit(float(a), float(b), float(r2))


def fit_log(x, y) -> Fit:
    """Least-squares ``y = a + b ln x`` (x > 0), e.g. T2's ``T = a + b ln n``."""
    x = _arr("x", x, min_len=2)
    if np.any(x <= 0):
        raise InputError("x", x.tolist(), "values > 0 for a logarithmic fit")
    return fit_linear(np.log(x), y)


def secant_slopes(x, y) -> np.ndarray:
    """Slopes ``dy/dx`` between neighbouring points, after sorting by x."""
    x = _arr("x", x, min_len=2)
    y = _arr("y", y, n=x.size)
    i = np.argsort(x, kind="stable")
    return np.diff(y[i]) / np.diff(x[i])


def is_monotone(y, increasing: bool = True, strict: bool = False, tol: float = 0.0) -> bool:
    """True if ``y`` never steps against the direction by more than ``tol`` (same units as y)."""
    d = np.diff(_arr("y", y))
    if not increasing:
        d = -d
    return bool(np.all(d > tol) if strict else np.all(d >= -tol))


def decreasing_slope(x, y, strict: bool = True, tol: float = 0.0) -> bool:
    """True if the secant slopes fall along x (a rising curve at a falling rate).

    ``strict`` requires each slope to be below the previous one (a straight line fails);
    otherwise a slope may exceed the previous one by up to ``tol`` (units of dy/dx).
    """
    d = np.diff(secant_slopes(x, y))
    return bool(np.all(d < 0) if strict else np.all(d <= tol))


def ordered(*series, tol: float = 0.0) -> tuple[bool, float]:
    """Pointwise ``series[0] > series[1] > ...`` with margin ``> tol``; returns (ok, min margin)."""
    arrs = [_arr(f"series[{i}]", s) for i, s in enumerate(series)]
    for i, a in enumerate(arrs[1:], 1):
        if a.size != arrs[0].size:
            raise InputError(f"series[{i}]", f"{a.size} values", f"{arrs[0].size} values")
    margin = min(float(np.min(a - b)) for a, b in zip(arrs, arrs[1:]))
    return margin > tol, margin


def pointwise_greater(a, b, tol: float = 0.0) -> tuple[bool, float]:
    """``a > b + tol`` at every point; returns (ok, min(a - b))."""
    return ordered(a, b, tol=tol)


def maximum_position(s, y) -> tuple[float, float]:
    """Where ``y`` peaks along ``s``: (s at the maximum, its fraction of the range of s)."""
    s = _arr("s", s, min_len=1)
    y = _arr("y", y, n=s.size)
    k = int(np.argmax(y))
    span = float(s.max() - s.min())
    return float(s[k]), (float(s[k] - s.min()) / span if span > 0 else 0.0)
