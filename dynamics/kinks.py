"""Where to cut a rejected Runge–Kutta step that crossed a kink of the vector field in the state.

A kink (continuous field, jumping Jacobian: a backlash boundary) costs an explicit Runge–Kutta
step its order, so the error test rejects the step that straddles it, often several times over,
because the controller assumes the error of a smooth piece (∝ h^{p+1}). Given switching
functions ``g(t, y, p, out)`` whose zeros are the kinks, the kernels retry such a step up to just
past the earliest root of a ``g`` that changed sign over it; the root is found by regula falsi,
Illinois variant (Dahlquist & Björck, *Numerical Methods*, §6.2), on an interpolant of the
rejected step: the 4th-order continuous extension of Dormand–Prince 5(4) (coefficients ``Q``)
or the cubic Hermite interpolant of the step's end values and slopes (Hairer, Nørsett & Wanner,
*Solving ODEs I*, §II.6). The cut only steers the step size; accuracy stays with the error test.
"""
from __future__ import annotations

import numba

__all__ = ["CUT_MARGIN", "CUT_MAX", "MAX_CUTS", "cut_fraction"]

#: a cut step ends this fraction of the step past the located root: the kink is crossed by a
#: sliver, on which the tangent of the variational equations (whose right-hand side jumps there)
#: is only first-order accurate; 1e-3 cost the LLE more steps than it saved, 1e-6 does not
CUT_MARGIN = 1e-6
#: cuts that keep more than this fraction of the step are not worth a retry
CUT_MAX = 0.9
#: retries per step up to a located kink (more were never used in the planetary benchmark)
MAX_CUTS = 2


@numba.njit(cache=True, error_model="numpy", inline="always")
def _interpolate(kind, x, h, y, ynew, Q, f0, f1, out):
    """State at t + x h: ``kind`` 0 the quartic extension y + h x Σ Q[:, k] x^k, 1 Hermite."""
    if kind == 0:
        for i in range(y.size):
            out[i] = y[i] + h * x * (Q[i, 0] + x * (Q[i, 1] + x * (Q[i, 2] + x * Q[i, 3])))
    else:
        h00 = (1.0 + 2.0 * x) * (1.0 - x) ** 2
        h10 = x * (1.0 - x) ** 2
        h01 = x * x * (3.0 - 2.0 * x)
        h11 = x * x * (x - 1.0)
        for i in range(y.size):
            out[i] = h00 * y[i] + h10 * h * f0[i] + h01 * ynew[i] + h11 * h * f1[i]


@numba.njit(cache=True, error_model="numpy")
def cut_fraction(g, n_g, t, h, y, ynew, p, kind, Q, f0, f1, ytmp, g0, g1, gm):
    """Fraction of the rejected step [t, t + h] at which to retry it (earliest root of the
    switching functions plus :data:`CUT_MARGIN`), or 2.0 when none changes sign over it.

    ``kind`` 0: interpolate with the continuous-extension coefficients ``Q`` (n, 4); 1: with
    the cubic Hermite interpolant of (y, f0) and (ynew, f1)."""
    g(t, y, p, g0)
    g(t + h, ynew, p, g1)
    first = 2.0
    for c in range(n_g):
        a0, b0 = g0[c], g1[c]
        if a0 == 0.0 or not (a0 * b0 < 0.0):
            continue
        lo, hi, glo, ghi = 0.0, 1.0, a0, b0
        side = 0
        x = lo
        for _ in range(12):
            x = (lo * ghi - hi * glo) / (ghi - glo)
            if x >= first or hi - lo < 1e-7:
                break
            _interpolate(kind, x, h, y, ynew, Q, f0, f1, ytmp)
            g(t + x * h, ytmp, p, gm)
            gx = gm[c]
            if gx == 0.0:
                break
            if gx * glo > 0.0:
                lo, glo = x, gx
                if side == -1:
                    ghi *= 0.5
                side = -1
            else:
                hi, ghi = x, gx
                if side == 1:
                    glo *= 0.5
                side = 1
        x = hi if hi - lo < 1e-7 else x
        if x < first:
            first = x
    if first > 1.0:
        return 2.0
    return first + CUT_MARGIN
