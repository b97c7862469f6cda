"""Classification, spectra and impact states on constructed signals and known systems."""
import numpy as np
import pytest

from planetherm.dynamics import (classify_motion, detect_period, impact_state,
                                 periodic_run, spectrum, zero_one_test)
from planetherm.dynamics.analysis import best_period

from dynamics_helpers import duffing, duffing_jac


def logistic(r, n=1000, skip=5000, x=0.3):
    for _ in range(skip):
        x = r * x * (1 - x)
    out = np.empty(n)
    for k in range(n):
        x = r * x * (1 - x)
        out[k] = x
    return out


@pytest.mark.parametrize("n", [1, 2, 3, 7, 16, 64])
def test_detect_period_on_constructed_sequences(n):
    rng = np.random.default_rng(n)
    base = rng.standard_normal((n, 3))
    pts = np.tile(base, (200 // n + 2, 1))[:max(200, 2 * 64 + 1)]
    assert detect_period(pts, n_max=64) == n
    assert classify_motion(pts).label == f"period-{n}"


def test_logistic_map_periods_and_chaos():
    assert detect_period(logistic(3.2)) == 2
    assert detect_period(logistic(3.5)) == 4
    assert detect_period(logistic(3.83)) == 3  # period-3 window
    chaos = classify_motion(logistic(4.0, n=2000))
    assert chaos.kind == "chaotic" and chaos.zero_one > 0.9


def test_quasi_periodic_two_incommensurate_frequencies():
    k = np.arange(2000)
    pts = np.c_[np.cos(2 * np.pi * np.sqrt(2) * k), np.sin(2 * np.pi * np.sqrt(2) * k)]
    m = classify_motion(pts)
    assert m.kind == "quasi-periodic" and m.zero_one < 0.2
    # with an LLE ≈ 0 it is quasi-periodic as well
    assert classify_motion(pts, lle=0.0).kind == "quasi-periodic"


def test_duffing_period_one_and_chaos_with_lle():
    """Ueda/Guckenheimer–Holmes Duffing x'' + δx' − x + x³ = γ cos ωt: δ = 0.3, ω = 1.2;
    γ = 0.20 gives a period-1 orbit, γ = 0.50 is chaotic."""
    T = 2 * np.pi / 1.2
    regular = periodic_run(duffing, [1.0, 0.0], np.array([0.3, 0.20, 1.2]), T, 400, n_skip=200,
                           lyapunov="variational", jac=duffing_jac, rtol=1e-9, atol=1e-12)
    m = classify_motion(regular.strobe, regular.lle, period=T)
    assert m.kind == "periodic" and m.period == 1 and regular.lle < 0
    chaotic = periodic_run(duffing, [1.0, 0.0], np.array([0.3, 0.50, 1.2]), T, 1200,
                           n_skip=200, lyapunov="variational", jac=duffing_jac, rtol=1e-9,
                           atol=1e-12)
    m = classify_motion(chaotic.strobe, chaotic.lle, period=T)
    assert m.kind == "chaotic" and chaotic.lle > 0.05


def test_spectrum_amplitude_and_frequency():
    t = np.linspace(0, 100, 10001)
    x = 0.7 * np.sin(2 * np.pi * 2.0 * t) + 0.2 * np.cos(2 * np.pi * 5.0 * t)
    sp = spectrum(t, x)
    k = np.argmax(sp.amplitude)
    assert sp.frequency[k] == pytest.approx(2.0, abs=0.02)
    assert sp.amplitude[k] == pytest.approx(0.7, rel=0.02)


def test_impact_states():
    t = np.linspace(0, 1, 10001)
    b = 1.0
    band = 0.02
    assert impact_state(3.0 + 0.5 * np.sin(2 * np.pi * t), b, band).state == "none"
    assert impact_state(2.0 + 1.0 * np.sin(2 * np.pi * t), b, band).state == "tangential"
    s = impact_state(1.5 + 1.0 * np.sin(2 * np.pi * t), b, band)
    assert s.state == "single-sided" and 0 < s.separation < 0.5 and s.back_contact == 0
    # back contact is double-sided even when the backlash is inside the grazing band
    assert impact_state(0.5 * np.sin(2 * np.pi * t), 0.01, band).state == "double-sided"
    s = impact_state(3.0 * np.sin(2 * np.pi * t), b, band)
    assert s.state == "double-sided" and s.back_contact > 0
    assert s.contact + s.separation + s.back_contact == pytest.approx(1.0)


def test_backlash_shift_without_back_contact_keeps_the_impact_state():
    # a pure backlash shift moves δ and b together (the motion of δ − b is the same); with no back
    # contact the state depends only on min δ − b against the fixed grazing band (model.md §9)
    t = np.linspace(0, 1, 2001)
    band = 0.02
    for base in (3.0, 2.01, 2.04, 1.6):  # none, tangential, none (0.04 above b), single-sided at b = 1
        d = base + 1.0 * np.sin(2 * np.pi * t)
        for shift in (0.05, 0.3, 2.0):
            a, b = impact_state(d, 1.0, band), impact_state(d + shift, 1.0 + shift, band)
            assert a.state == b.state and a.state != "double-sided"
    # min δ − b = 0.04: outside the fixed band at any b; a band of 0.02 b (the old rule) would call
    # it grazing once b ≥ 2 — the relabelling this test guards against
    d = 2.04 + np.sin(2 * np.pi * t)
    assert impact_state(d + 2.0, 3.0, band).state == "none"


def _zero_one_loop(x, n_c=100, seed=0):
    """Gottwald & Melbourne (2009), correlation method, written out one c at a time (the
    reference for the vectorised zero_one_test)."""
    x = np.asarray(x, float)
    x = x - x.mean()
    N = x.size
    ncut = N // 10
    cs = np.random.default_rng(seed).uniform(np.pi / 5, 4 * np.pi / 5, n_c)
    j = np.arange(1, N + 1)
    n = np.arange(1, ncut + 1)
    Ks = []
    for c in cs:
        pc = np.cumsum(x * np.cos(j * c))
        qc = np.cumsum(x * np.sin(j * c))
        M = np.array([np.mean((pc[k:] - pc[:-k]) ** 2 + (qc[k:] - qc[:-k]) ** 2) for k in n])
        D = M - np.mean(x) ** 2 * (1 - np.cos(n * c)) / (1 - np.cos(c))
        Ks.append(0.0 if np.std(D) == 0 else np.corrcoef(n, D)[0, 1])
    return float(np.median(Ks))


def test_zero_one_test_equals_the_one_c_at_a_time_definition():
    rng = np.random.default_rng(5)
    logistic = [0.3]
    for _ in range(299):
        logistic.append(3.97 * logistic[-1] * (1 - logistic[-1]))  # chaotic map
    signals = (np.array(logistic), np.sin(0.7 * np.arange(250)) + np.sin(np.sqrt(2) * np.arange(250)),
               rng.standard_normal(200), np.ones(120))
    for x in signals:
        assert zero_one_test(x) == pytest.approx(_zero_one_loop(x), abs=1e-12)


def test_chaos_needs_an_lle_that_exceeds_the_tolerance():
    """classify_motion: a non-periodic sequence is chaotic only if its LLE per forcing period
    *exceeds* lle_tol (docstring); exactly at the tolerance it is quasi-periodic."""
    x = np.cos(2 * np.pi * np.sqrt(2) * np.arange(400))   # irrational rotation: never repeats
    at = classify_motion(x, 0.01, period=1.0, lle_tol=0.01)
    above = classify_motion(x, 0.0101, period=1.0, lle_tol=0.01)
    assert at.kind == "quasi-periodic" and above.kind == "chaotic"


def test_zero_one_verdict_is_strict_at_its_threshold():
    """Without an exponent the 0–1 test decides: chaotic only if K > threshold (the docstring's
    strict inequality), so a motion whose K equals the threshold is quasi-periodic, and one just
    below it chaotic. The points: a logistic-map orbit at r = 4 (chaotic, not periodic)."""
    x = np.empty(2000)
    x[0] = 0.3
    for i in range(1, x.size):
        x[i] = 4.0 * x[i - 1] * (1.0 - x[i - 1])
    K = zero_one_test(x)
    assert classify_motion(x, zero_one_threshold=K).kind == "quasi-periodic"
    assert classify_motion(x, zero_one_threshold=np.nextafter(K, -np.inf)).kind == "chaotic"


@pytest.mark.parametrize("pts, period", [
    # defects by hand (scale max|P| = 1): d1 = 1, d2 = max(.15, .05, .1, 0) = .15, d3 = .9,
    # d4 = max(.1, .05, .1) = .1: the best is d4, but d2 ≤ 2 d4, so the shorter period 2
    ([0, 1, .15, 1, .1, 1, .2, 1, .2], 2),
    # d2 = max(.21, .11, .11, .11) = .21, d4 = max(.1, 0, 0) = .1: d2 > 2 d4 (just), so period 4
    ([0, 1, .21, 1, .1, 1, .21, 1, .1], 4),
])
def test_best_period_prefers_the_shortest_within_a_factor_two(pts, period):
    """best_period (docstring): the smallest n ≤ n_max whose return defect is within a factor 2
    of the best, so that a multiple of the period does not win by round-off. A contracting
    motion (LLE < 0) that has not settled within tol is classified with it."""
    assert best_period(np.array(pts, float), n_max=4) == period
    cls = classify_motion(np.array(pts, float), -1.0, n_max=4, period=1.0)
    assert (cls.kind, cls.period, cls.label) == ("periodic", period, f"period-{period}")


@pytest.mark.parametrize("n_max", [0, -3, 2.5, True])
def test_a_period_limit_below_one_is_refused_by_name(n_max):
    """n_max counts forcing periods: an integer >= 1, else an InputError naming it (not NumPy's
    "zero-size array" from deep inside best_period)."""
    from planetherm.errors import InputError

    pts = np.tile([0.0, 1.0], 50)
    for f in (detect_period, best_period):
        with pytest.raises(InputError, match="n_max") as exc:
            f(pts, n_max=n_max)
        assert exc.value.field == "n_max" and exc.value.value == n_max
