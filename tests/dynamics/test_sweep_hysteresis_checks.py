"""Argument checks of the sweep drivers and the hysteresis comparison on hand-built sweeps whose
distances are computed by hand (Hausdorff distance of the scaled stroboscopic sets; range
difference / tol_irregular for two irregular motions of the same kind)."""
import numpy as np
import pytest

from planetherm.dynamics import bifurcation, reference_parameters
from planetherm.dynamics.operating_map import (MOTION_TYPES, PlanetaryOperatingFactory, _execute, motion_type,
                                               operating_map)
from planetherm.dynamics.oscillators import DuffingFactory
from planetherm.dynamics.sweep import BifurcationResult
from planetherm.dynamics.updown import UpDownResult, hysteresis_intervals, up_down_sweep
from planetherm.errors import InputError


# --------------------------------------------------------------------------- bifurcation()
def test_bifurcation_argument_checks():
    f = DuffingFactory()
    with pytest.raises(InputError, match="values"):
        bifurcation(f, ["a", "b"], executor="serial")
    with pytest.raises(InputError, match="direction"):
        bifurcation(f, [1.0], direction="sideways", executor="serial")
    with pytest.raises(InputError, match="executor"):
        bifurcation(f, [1.0], executor="threads")
    for name in ("rtol", "atol", "tol"):
        for bad in (0.0, 1.0, float("nan")):
            with pytest.raises(InputError, match=name):
                bifurcation(f, [1.0], executor="serial", **{name: bad})
    # inside (0, 1) on both sides: accepted (an empty sweep computes nothing)
    for ok in (1e-300, 0.999):
        r = bifurcation(f, [], executor="serial", rtol=ok, tol=ok)
        assert r.values.size == 0


# --------------------------------------------------------------------------- hysteresis comparison
def _sweep(direction, strobe, period, motion):
    strobe = np.asarray(strobe, float)
    k = strobe.shape[0]
    return BifurcationResult("omega", np.arange(1.0, k + 1.0), direction, strobe, np.zeros(k), np.zeros(k),
                             list(motion), np.asarray(period), np.zeros((k, 2), int), np.zeros((k, 2, 3)))


# four grid values, two Poincaré points of a 2-state system each; every component spans [0, 1]
# over both sweeps, so the scale is 1 and the distances are the raw ones
UP = [[[0, 0], [0, 0]], [[0, 0], [0, 0]], [[0.2, 0.2], [0.6, 0.6]], [[np.nan, 0], [0, 0]]]
DOWN = [[[0, 0], [0, 0]], [[1, 1], [1, 1]], [[0.25, 0.2], [0.6, 0.62]], [[0.5, 0.5], [0.5, 0.5]]]


def test_hysteresis_distances_and_intervals_by_hand():
    """k = 0 equal (0); k = 1 P1 at (0, 0) vs P1 at (1, 1): Hausdorff √2; k = 2 both chaotic:
    per-component ranges differ by max(|0.2 − 0.25|, |0.6 − 0.62|) = 0.05, /tol_irregular 0.1
    = 0.5 (same: <= 1, although the Hausdorff distance 0.05 exceeds tol); k = 3 a NaN: inf.
    Intervals: [2, 2] with neighbours (1, 3), and [4, 4] with (3, 4) at the grid end."""
    up = _sweep("up", UP, [1, 1, 0, 1], ["period-1", "period-1", "chaos", "period-1"])
    down = _sweep("down", DOWN, [1, 1, 0, 1], ["period-1", "period-1", "chaos", "period-1"])
    dist, disagree, intervals = hysteresis_intervals(up, down, tol=1e-3, tol_irregular=0.1)
    np.testing.assert_allclose(dist[:3], [0.0, np.sqrt(2.0), 0.5], rtol=1e-14)
    assert dist[3] == np.inf
    np.testing.assert_array_equal(disagree, [False, True, False, True])
    assert [(i.inner, i.outer) for i in intervals] == [((2.0, 2.0), (1.0, 3.0)), ((4.0, 4.0), (3.0, 4.0))]
    assert intervals[0].up_motion == "period-1" and intervals[0].down_motion == "period-1"
    res = UpDownResult(up, down, dist, disagree, intervals)
    np.testing.assert_array_equal(res.values, [1.0, 2.0, 3.0, 4.0])
    assert "no hysteresis" not in res.table()


def test_irregular_motions_of_different_kinds_are_compared_by_hausdorff():
    """k = 2 as above but chaos (up) against quasi-periodic (down): the Hausdorff distance of the
    two point sets, max over points of the nearest distance = 0.05 (from (0.2, 0.2) to
    (0.25, 0.2)), > tol: they disagree; with tol_irregular = 0.04 the same-kind comparison gives
    0.05/0.04 = 1.25 > 1 (different)."""
    up = _sweep("up", UP[2:3], [0], ["chaos"])
    down = _sweep("down", DOWN[2:3], [0], ["quasi-periodic"])
    dist, disagree, _ = hysteresis_intervals(up, down)
    # scale of this one-point sweep: component 0 spans [0.2, 0.6], component 1 [0.2, 0.62]
    a = np.array([[0.2, 0.2], [0.6, 0.6]]) / [0.4, 0.42]
    b = np.array([[0.25, 0.2], [0.6, 0.62]]) / [0.4, 0.42]
    hd = max(min(np.linalg.norm(p - q) for q in b) for p in a)
    hd = max(hd, max(min(np.linalg.norm(p - q) for q in a) for p in b))
    assert dist[0] == pytest.approx(hd, rel=1e-14) and disagree[0]
    down_same = _sweep("down", DOWN[2:3], [0], ["chaos"])
    dist, disagree, _ = hysteresis_intervals(up, down_same, tol_irregular=0.04)
    assert dist[0] == pytest.approx((0.05 / 0.4) / 0.04, rel=1e-12) and disagree[0]


def test_agreeing_sweeps_have_no_interval_and_say_so():
    up = _sweep("up", UP[:1], [1], ["period-1"])
    down = _sweep("down", DOWN[:1], [1], ["period-1"])
    dist, disagree, intervals = hysteresis_intervals(up, down)
    assert intervals == () and not disagree.any()
    assert "(no hysteresis: both sweeps agree everywhere)" in UpDownResult(up, down, dist, disagree, ()).table()


def test_up_down_sweep_rejects_an_unknown_executor():
    with pytest.raises(InputError, match="executor"):
        up_down_sweep(DuffingFactory(), [1.0, 1.1], executor="threads")


# --------------------------------------------------------------------------- operating maps
def test_motion_type_codes():
    """Codes into MOTION_TYPES = (P1, Pk, QP, chaos, failed); any failed status wins."""
    assert MOTION_TYPES[motion_type("periodic", 1)] == "P1"
    assert MOTION_TYPES[motion_type("periodic", 2)] == "Pk"
    assert MOTION_TYPES[motion_type("quasi-periodic", 0)] == "QP"
    assert MOTION_TYPES[motion_type("chaotic", 0)] == "chaos"
    for st in (1, 2, 3, -1):
        assert MOTION_TYPES[motion_type("periodic", 1, st)] == "failed"
    assert _execute([], "serial", None, None, None, 0, None) == []


def test_operating_map_argument_checks():
    f = PlanetaryOperatingFactory(reference_parameters())
    for speeds, torques, name in (([], [10.0], "speeds_rad_per_s"), ([100.0, 0.0], [10.0], "speeds_rad_per_s"),
                                  ([100.0], [np.nan], "torques_n_m"), ([100.0], [-1.0], "torques_n_m")):
        with pytest.raises(InputError, match=name):
            operating_map(f, speeds, torques, executor="serial")
    with pytest.raises(InputError, match="executor"):
        operating_map(f, [100.0], [10.0], executor="threads")


def test_operating_map_of_parameters_wraps_them_with_frozen_scales():
    """A PlanetaryParameters is wrapped in a PlanetaryOperatingFactory: Ω of each speed is
    ω_m/ω_n with ω_m = z_r ω_s/(1 + z_r/z_s) (model.md §1) and ω_n = √(k̄/m_e) of the given set."""
    p = reference_parameters()
    w = 300.0
    m = operating_map(p, [w], [50.0], executor="serial", n_transient=2, n_record=2, lyapunov=None, n_dense=2)
    om_m = 96 * w / (1 + 96 / 24)
    m_e = p.sun_mass_kg * p.planet_mass_kg / (p.sun_mass_kg + p.planet_mass_kg)
    assert m.omega[0] == pytest.approx(om_m / np.sqrt(p.sun_planet.stiffness.mean / m_e), rel=1e-13)
    assert m.motion.shape == (1, 1) and m.motion[0, 0] >= 0
