"""validation/gci.py: the bracketing fallback of the observed order, its failure branches, the
``monotonic`` property and non-numeric input.

Reference throughout: Celik et al. (2008), J. Fluids Eng. 130, 078001, eq. (3), rewritten (as in
the module notes) as ``eps32/eps21 = F(p) = r21^p (r32^p - s)/(r21^p - s)``. A root of this
closed form, found here by hand-written bisection, is the order any correct solver must return.
"""
import math

import pytest

from planetherm.errors import InputError
from planetherm.validation.gci import grid_convergence, observed_order


def _bisect(f, a, b, tol=1e-14):
    """Plain bisection (independent of the module's fixed point and of scipy's brentq)."""
    fa = f(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
        if b - a < tol:
            break
    return 0.5 * (a + b)


def test_q_undefined_in_the_fixed_point_falls_back_to_bracketing():
    """eps32/eps21 = 1 + 2^-52 with r21 = 2, r32 = 1.3: the first iterate is p0 = ln(ratio)/ln 2
    ~ 3.2e-16, where 1.3**p0 rounds to exactly 1.0, so r32^p - s = 0 and q(p) is undefined
    (gci.py line 182). The bracketing fallback must then find the root of eq. (3):
    with s = +1 and ratio ~ 1, F(p) = 1 <=> 2.6^p - 2*2^p + 1 = 0 (positive root by bisection)."""
    ratio = 1.0 + 2.0 ** -52
    p0 = math.log(ratio) / math.log(2.0)
    assert 1.3 ** p0 == 1.0  # the construction: q(p0) is undefined in floating point
    p, it = observed_order(2.0, 1.3, 1.0, ratio)
    p_ref = _bisect(lambda q: 2.6 ** q - 2.0 * 2.0 ** q + 1.0, 0.5, 5.0)
    # brentq's xtol = 1e-12 on p; the 2^-52 in the ratio moves the root by ~1e-16
    assert p == pytest.approx(p_ref, abs=2e-12)
    assert p_ref == pytest.approx(2.2041507, abs=1e-6)  # 2.6^2.2041507 = 2*2^2.2041507 - 1 (by hand)
    assert it == 500  # the fallback reports the iteration limit it exhausted


def test_fallback_grid_without_sign_change_gives_none():
    """s = -1, |eps32/eps21| = 1 + 1e-9, r21 = 2, r32 = 1.3. Then
    g(p) = |1e-9 + ln((2^p + 1)/(1.3^p + 1))| / ln 2 < p on all of [1e-4, 100], because
    ln((1 + 2^-p)/(1 + 1.3^p)) < -1e-9 there (at p = 1e-4 it is ~ -4.8e-5, and it falls with p).
    So p - g(p) > 0 on the whole bracketing grid (1e-4 .. 100): with the fixed point cut to one
    iteration (max_iter=1, tol=0), the fallback has no sign change and must return None."""
    p, it = observed_order(2.0, 1.3, 1.0, -(1.0 + 1e-9), tol=0.0, max_iter=1)
    assert p is None and it == 1
    # the same sequence with the default iteration settles on its tiny fixed point (< 1e-4,
    # below the fallback's grid): p = (1e-9 + q(p))/ln 2 with q(p) ~ p (ln 2 - ln 1.3)/2
    p_fp, _ = observed_order(2.0, 1.3, 1.0, -(1.0 + 1e-9))
    c = (math.log(2.0) - math.log(1.3)) / 2.0
    # the stop |Δp| ≤ tol = 1e-12 is absolute for p < 1; the map contracts by L = c/ln 2 ≈ 0.31,
    # so the iterate is within L/(1 − L)·tol ≈ 4.5e-13 of the fixed point (q's linearisation: O(p²))
    assert p_fp == pytest.approx(1e-9 / (math.log(2.0) - c), rel=0, abs=4.5e-13)


def test_overflow_on_the_fallback_grid_is_skipped_not_raised():
    """r21 = 1e10: 1e10**p overflows (OverflowError) for p > 30.8 on the fallback grid (gci.py
    lines 209-211); as above (s = -1, |ratio| = 1 + 1e-9) there is no sign change before it,
    so the result is None, never an exception."""
    with pytest.raises(OverflowError):
        1e10 ** 31.0  # the construction: Python float pow raises beyond ~1.8e308
    p, it = observed_order(1e10, 2.0, 1.0, -(1.0 + 1e-9), tol=0.0, max_iter=1)
    assert p is None and it == 1


def test_monotonic_property_follows_the_classification():
    """Celik Table 1, column 1 (monotonic) and column 3 (oscillatory, R < 0)."""
    h = [(1.0 / n) ** 0.5 for n in (18000, 8000, 4500)]
    mono = grid_convergence(h, (6.063, 5.972, 5.863))
    assert mono.convergence == "monotonic" and mono.monotonic is True
    h3 = [(1.0 / n) ** 0.5 for n in (18000, 4500, 980)]
    osc = grid_convergence(h3, (6.0042, 5.9624, 6.0909))
    assert osc.convergence == "oscillatory" and osc.monotonic is False
    # grid-independent: not flagged but not monotonic either
    same = grid_convergence([1.0, 2.0, 4.0], [3.0, 3.0, 3.0])
    assert same.monotonic is False and same.flagged is False


@pytest.mark.parametrize("h, phi", [(["a", 2.0, 3.0], [1.0, 2.0, 3.0]),
                                    ([1.0, 2.0, 3.0], [1.0, None, 3.0]),
                                    (5.0, [1.0, 2.0, 3.0])])
def test_non_numeric_input_names_both_sequences(h, phi):
    with pytest.raises(InputError, match=r"h, phi = .* sequences of real numbers") as exc:
        grid_convergence(h, phi)
    assert exc.value.field == "h, phi"


def test_linear_convergence_on_unequal_ratios_has_order_one():
    """phi = 10 + h on h = 1, 2, 3 (r21 = 2, r32 = 1.5): exact first-order convergence, so
    eps21 = eps32 = 1 and F(p) = 2^p (1.5^p - 1)/(2^p - 1) = 1 <=> 3^p - 2*2^p + 1 = 0, root p = 1
    (3 - 4 + 1 = 0). Richardson: phi_ext = (2*11 - 12)/(2 - 1) = 10 (Celik eq. 4)."""
    g = grid_convergence([1.0, 2.0, 3.0], [11.0, 12.0, 13.0])
    assert g.convergence == "monotonic"
    assert g.order == pytest.approx(1.0, abs=1e-9)
    assert g.extrapolated == pytest.approx(10.0, abs=1e-8)


def test_equal_differences_on_equal_ratios_have_no_positive_order():
    """eps32 = eps21 with r21 = r32 = 2: eq. (3) reads p = |ln 1 + ln((2^p − 1)/(2^p − 1))|/ln 2 = 0,
    so p − g(p) = p > 0 for every p > 0 and no positive order exists; on unequal ratios the same
    differences have the root p = 1 found by bracketing (3^p − 2·2^p + 1 = 0 above)."""
    assert observed_order(2.0, 2.0, 1.0, 1.0)[0] is None
    assert observed_order(2.0, 1.5, 1.0, 1.0)[0] == pytest.approx(1.0, abs=1e-9)
