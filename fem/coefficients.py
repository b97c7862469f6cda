"""Evaluation of constant-or-callable coefficients at quadrature points."""
from __future__ import annotations

import numpy as np

__all__ = ["at_points", "at_quadrature"]


def at_points(coefficient, x: np.ndarray, name: str = "coefficient") -> np.ndarray:
    """Evaluate ``coefficient`` (number or callable of ``x`` (dim, N)) at ``x``.

    Returns an array of shape ``(N,)``.
    """
    x = np.asarray(x, dtype=float)
    n = x.shape[1]
    if callable(coefficient):
        value = np.asarray(coefficient(x), dtype=float)
        if value.shape == ():
            value = np.full(n, float(value))
        if value.shape != (n,):
            raise ValueError(
                f"{name}: callable returned shape {value.shape}, expected ({n},) "
                "for x of shape (dim, N)")
    else:
        value = np.full(n, float(coefficient))
    if not np.all(np.isfinite(value)):
        raise ValueError(f"{name}: non-finite values")
    return value


def at_quadrature(coefficient, basis, name: str = "coefficient") -> np.ndarray:
    """Evaluate a coefficient at the global quadrature points of ``basis``.

    Returns an array of shape ``(nelems, nqp)`` accepted by ``skfem.asm``.
    """
    x = np.asarray(basis.global_coordinates())  # (dim, nelems, nqp)
    shape = x.shape[1:]
    return at_points(coefficient, x.reshape(x.shape[0], -1), name).reshape(shape)
