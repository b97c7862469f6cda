"""Input errors that name the field, the value and the allowed range — one or several at once.

An :class:`InputError` carries one or more :class:`Problem` records. Each keeps its numeric
bounds (``lo``/``hi``, SI) beside the words, so that the case-file edge can restate a problem in
the key and unit the user wrote (``gearset.module_mm = 0 … > 0.01 (mm)``). Errors pickle (they
cross process pools and Dask intact).
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, replace

__all__ = ["InputError", "ModelValidityWarning", "Problem", "Problems", "check_range", "describe_range", "restate", "suggest"]


@dataclass(frozen=True)
class Problem:
    """One invalid input: ``field`` = ``value`` where ``allowed`` holds.

    ``lo``, ``hi``, ``lo_open``, ``hi_open``, ``integer`` repeat a numeric range in numbers (in
    the field's own unit) so that it can be converted to another unit; ``None`` when the rule is
    not a range.
    """

    field: str
    value: object
    allowed: str
    hint: str = ""
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    integer: bool = False

    def message(self) -> str:
        msg = f"{self.field} = {_show(self.value)} is invalid: allowed {self.allowed}."
        return msg + (f" {self.hint}" if self.hint else "")


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


class InputError(ValueError):
    """Invalid user input.

    Parameters
    ----------
    field : str
        Dotted name of the offending field, e.g. ``"gearset.module_m"``.
    value : object
        The value that was given.
    allowed : str
        The allowed range or set, in words, e.g. ``"> 0"``.
    hint : str, optional
        What to do about it.
    problems : sequence of Problem, optional
        Several problems at once (then ``field``/``value``/``allowed``/``hint`` are those of the
        first); use :meth:`from_problems`.

    Attributes
    ----------
    problems : tuple of Problem
        Every problem, in the order found.
    """

    def __init__(self, field: str = "", value=None, allowed: str = "", hint: str = "", *,
                 problems=(), **bounds):
        probs = tuple(problems) or (Problem(field, value, allowed, hint, **bounds),)
        self.problems = probs
        first = probs[0]
        self.field, self.value, self.allowed, self.hint = first.field, first.value, first.allowed, first.hint
        if len(probs) == 1:
            text = first.message()
        else:
            text = f"{len(probs)} problems:\n" + "\n".join("  " + p.message() for p in probs)
        super().__init__(text)

    @classmethod
    def from_problems(cls, problems) -> "InputError":
        """One error carrying every problem of ``problems`` (a non-empty sequence)."""
        return cls(problems=tuple(problems))

    def __reduce__(self):
        # the default reduce passes only the message to __init__: rebuild from the problems
        return (_rebuild, (self.problems,))


def _rebuild(problems):
    return InputError(problems=problems)


class Problems:
    """Collects problems so that a validator reports all of them at once.

    Examples
    --------
    >>> p = Problems()
    >>> p.range("a", -1, lo=0); p.range("b", 2, hi=1)
    >>> p.raise_if_any()   # doctest: +SKIP   (raises one InputError with both problems)
    """

    def __init__(self):
        self.items: list[Problem] = []

    def __bool__(self) -> bool:
        return bool(self.items)

    def add(self, field, value, allowed, hint=""):
        self.items.append(Problem(field, value, allowed, hint))

    def range(self, field, value, **kw) -> bool:
        """:func:`check_range` that records instead of raising; returns True if valid."""
        try:
            check_range(field, value, **kw)
        except InputError as exc:
            self.items.extend(exc.problems)
            return False
        return True

    def extend(self, exc: InputError):
        self.items.extend(exc.problems)

    def raise_if_any(self):
        if self.items:
            raise InputError.from_problems(self.items)


def check_range(field: str, value, *, lo=None, hi=None, lo_open=False, hi_open=False,
                integer=False) -> None:
    """Raise :class:`InputError` unless ``value`` is a real number (not bool, not str), finite,
    with ``lo (<|<=) value (<|<=) hi`` (and integral if ``integer``)."""
    bounds = dict(lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open, integer=integer)
    allowed = describe_range(lo, hi, lo_open, hi_open, integer)
    if isinstance(value, (bool, str, bytes)) or not _is_real(value):
        raise InputError(field, value, allowed, **bounds)
    v = float(value)
    if not math.isfinite(v) or (integer and not v.is_integer()):
        raise InputError(field, value, allowed, **bounds)
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise InputError(field, value, allowed, **bounds)
    if hi is not None and (v > hi or (hi_open and v == hi)):
        raise InputError(field, value, allowed, **bounds)


def _is_real(value) -> bool:
    import numbers

    if isinstance(value, numbers.Real):
        return True
    try:  # NumPy 0-d arrays and the like
        float(value)
    except (TypeError, ValueError, OverflowError):
        return False
    return getattr(value, "ndim", 1) == 0


def describe_range(lo, hi, lo_open=False, hi_open=False, integer=False, unit: str = "") -> str:
    """The words of a range: ``"a finite number > 0 and <= 2 (mm)"``."""
    kind = "an integer" if integer else "a finite number"
    parts = []
    if lo is not None:
        parts.append(f"{'>' if lo_open else '>='} {lo:g}")
    if hi is not None:
        parts.append(f"{'<' if hi_open else '<='} {hi:g}")
    return kind + (" " + " and ".join(parts) if parts else "") + (f" ({unit})" if unit else "")


def restate(problem: Problem, field: str, value, to_edge=None, unit: str = "") -> Problem:
    """``problem`` renamed to ``field`` = ``value`` with its range converted by ``to_edge``
    (SI → the user's unit, monotonic increasing) and labelled ``unit``."""
    if problem.lo is None and problem.hi is None and not problem.integer:
        return replace(problem, field=field, value=value)
    conv = to_edge or (lambda v: v)
    lo = None if problem.lo is None else _tidy(conv(problem.lo))
    hi = None if problem.hi is None else _tidy(conv(problem.hi))
    allowed = describe_range(lo, hi, problem.lo_open, problem.hi_open, problem.integer, unit)
    return replace(problem, field=field, value=value, allowed=allowed, lo=lo, hi=hi)


def _tidy(v: float) -> float:
    # 1e-05 m -> 0.01 mm, not 0.010000000000000002
    return float(f"{v:.12g}")


def suggest(name: str, choices) -> str:
    """A 'did you mean' hint for an unknown key, or an empty string."""
    close = difflib.get_close_matches(str(name), [str(c) for c in choices], n=1, cutoff=0.6)
    return f"Did you mean {close[0]!r}?" if close else ""


class ModelValidityWarning(UserWarning):
    """A model (fit, correlation, closed form) is used outside the domain its source states.

    The result is still computed; a run reports each distinct warning once, in its log and in the
    report's summary (:mod:`planetherm.validation.validity`).
    """

