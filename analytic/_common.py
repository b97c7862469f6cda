"""Shared helpers of :mod:`planetherm.analytic` (private): input checks and geometry imports."""
from __future__ import annotations

import numpy as np

from planetherm.errors import InputError

__all__ = ["InputError", "positive", "nonnegative", "choice", "as_array", "geometry"]


def as_array(x):
    """``x`` as a float ndarray (scalars become 0-d arrays)."""
    return np.asarray(x, dtype=float)


def positive(field: str, value, hint: str = ""):
    """``value`` as an array; :class:`InputError` unless every entry is finite and > 0."""
    a = as_array(value)
    if a.size == 0 or not np.all(np.isfinite(a)) or np.any(a <= 0):
        bad = a if a.ndim == 0 else a[~(np.isfinite(a) & (a > 0))][:1]
        # reshape: NumPy 2 refuses float() of a one-element 1-D array (a TypeError, not this error)
        raise InputError(field, float(bad.reshape(())) if bad.size == 1 else value, "> 0 (finite)", hint)
    return a


def nonnegative(field: str, value, hint: str = ""):
    """``value`` as an array; :class:`InputError` unless every entry is finite and >= 0."""
    a = as_array(value)
    if a.size == 0 or not np.all(np.isfinite(a)) or np.any(a < 0):
        bad = a if a.ndim == 0 else a[~(np.isfinite(a) & (a >= 0))][:1]
        raise InputError(field, float(bad.reshape(())) if bad.size == 1 else value, ">= 0 (finite)", hint)
    return a


def choice(field: str, value: str, allowed) -> str:
    """``value`` if it is one of ``allowed``, else :class:`InputError` naming the choices."""
    if value not in allowed:
        from planetherm.errors import suggest

        raise InputError(field, value, "one of " + ", ".join(map(repr, allowed)),
                         suggest(str(value), allowed))
    return value


class _Geometry:
    """Lazy access to :mod:`planetherm.geometry` (public names first, module files as fallback)."""

    def __getattr__(self, name):
        import importlib

        for mod in ("planetherm.geometry", "planetherm.geometry.involute",
                    "planetherm.geometry.planetary", "planetherm.geometry.gearset"):
            try:
                m = importlib.import_module(mod)
            except ImportError:
                continue
            if hasattr(m, name):
                return getattr(m, name)
        raise AttributeError(f"planetherm.geometry has no {name!r}")


geometry = _Geometry()
