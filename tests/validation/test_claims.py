"""validation/claims.py: each verdict function on constructed data, holding and not holding."""
import json
import math

import numpy as np
import pytest

from planetherm.errors import InputError
from planetherm.validation import claims as cl
from planetherm.validation.claims import DOES_NOT_HOLD, HOLDS, INCONCLUSIVE

RPM = np.array([1000, 2000, 4000, 6000, 8000, 10000, 12000, 14000, 16000, 18000, 20000.0])
TORQUE = np.linspace(100.0, 360.0, 8)


def logT(a=330.0, b=8.0):
    return a + b * np.log(RPM)


def jsonable(r):
    json.dumps(r.to_dict(), allow_nan=False)
    return r


# ---------- data and result type ----------

def test_claims_table_matches_paper_claims():
    ids = [c.id for c in cl.CLAIMS]
    assert ids == ["T1", "T2", "T3", "D1", "B1", "B2", "B3", "K1", "K2", "N1", "N2", "N3", "N4", "N5"]
    assert all(c.claim and c.test for c in cl.CLAIMS)
    assert "R^2 >= 0.98" in cl.CLAIMS_BY_ID["T2"].test


def test_claim_result_validates_and_is_json_safe():
    r = cl.ClaimResult("T1", "x", HOLDS, "e", {"a": np.float64(1.5), "b": float("nan"),
                                             "c": np.arange(2), "d": (np.int64(3), math.inf)})
    assert r.numbers == {"a": 1.5, "b": None, "c": [0, 1], "d": [3, None]}
    jsonable(r)
    with pytest.raises(InputError):
        cl.ClaimResult("T1", "x", "maybe", "e")


def test_complete_gives_one_verdict_per_claim():
    t1 = cl.check_t1({"pitch": ([3.0, 3.0, 3.0], [2.0, 2.0, 2.0], [1.0, 1.0, 1.0])})
    full = cl.complete([t1], reason="skipped by --quick")
    assert [r.id for r in full] == [c.id for c in cl.CLAIMS]
    assert full[0] is t1 and all(r.verdict == INCONCLUSIVE for r in full[1:])
    assert full[5].evidence == "skipped by --quick."
    with pytest.raises(InputError):
        cl.complete([t1, t1])


def test_tools_are_reexported_from_claims():
    # code that imports the tools from claims (claims.regime_intervals, ...) keeps working
    from planetherm.validation import regimes, trends
    for mod in (trends, regimes):
        for name in mod.__all__:
            assert getattr(cl, name) is getattr(mod, name), name


# ---------- T1-T3 ----------

def test_t1():
    ts, tp, tr = 360 + RPM / 1e3, 350 + RPM / 1e3, 340 + RPM / 1e3
    ok = cl.check_t1({"pitch": (ts, tp, tr), "bore": (ts - 5, tp - 5, tr - 5)})
    assert ok.verdict == HOLDS and ok.numbers["min_margin_pitch_k"] == pytest.approx(10.0)
    tr_bad = tr.copy()
    tr_bad[-1] = tp[-1] + 1
    bad = cl.check_t1({"pitch": (ts, tp, tr_bad), "bore": (ts, tp, tr)})
    assert bad.verdict == DOES_NOT_HOLD and "pitch" in bad.evidence
    nan = cl.check_t1({"pitch": (ts, tp, np.full_like(tr, np.nan))})
    assert nan.verdict == INCONCLUSIVE and "non-finite" in nan.evidence
    jsonable(ok), jsonable(bad), jsonable(nan)


def test_t1_by_default_needs_a_strict_order_with_no_slack():
    """The default margin is 0 K: a ring 0.5 K warmer than the planet at one point (a margin of
    −0.5 K) breaks "sun > planet > ring", and so do equal temperatures (margin 0, not > 0)."""
    ts, tp, tr = np.array([360.0, 361.0]), np.array([350.0, 351.0]), np.array([340.0, 351.5])
    assert cl.check_t1({"pitch": (ts, tp, tr)}).verdict == DOES_NOT_HOLD
    assert cl.check_t1({"pitch": (ts, tp, np.array([340.0, 351.0]))}).verdict == DOES_NOT_HOLD
    assert cl.check_t1({"pitch": (ts, tp, np.array([340.0, 350.9]))}).verdict == HOLDS


def test_t2():
    ok = cl.check_t2(RPM, {"sun_pitch": logT(), "ring_bore": logT(310.0, 4.0)})
    assert ok.verdict == HOLDS and ok.numbers["sun_pitch_r2"] == pytest.approx(1.0)
    linear = cl.check_t2(RPM, {"sun_pitch": 330 + 0.004 * RPM})  # rises, but not at a falling rate
    assert linear.verdict == DOES_NOT_HOLD and "slope decreasing: no" in linear.evidence
    falling = cl.check_t2(RPM, {"sun_pitch": logT(400.0, -3.0)})
    assert falling.verdict == DOES_NOT_HOLD
    short = cl.check_t2(RPM[:2], {"sun_pitch": logT()[:2]})
    assert short.verdict == INCONCLUSIVE
    # three speeds are the fewest that test a curve (two fit any curve exactly): decided
    three = cl.check_t2(RPM[[0, 5, 10]], {"sun_pitch": logT()[[0, 5, 10]]})
    assert three.verdict == HOLDS


def test_t3():
    ok = cl.check_t3(TORQUE, {"sun_pitch": 340 + 0.1 * TORQUE})
    assert ok.verdict == HOLDS
    curved = cl.check_t3(TORQUE, {"sun_pitch": 340 + 1e-3 * (TORQUE - 100) ** 2 * np.sign(TORQUE - 250)})
    assert curved.verdict == DOES_NOT_HOLD
    with pytest.raises(InputError):  # wrong length is a programming error, not a verdict
        cl.check_t3(TORQUE, {"sun_pitch": TORQUE[:-1]})


# ---------- D1, B1-B3, K1-K2 ----------

def test_d1():
    s = np.linspace(0.0, 5e-3, 20)
    fe = 10e-6 + 4e-3 * s
    ok = cl.check_d1(s, fe * 1.05, fe)
    assert ok.verdict == HOLDS
    assert ok.numbers["rel_gap_max"] == pytest.approx(0.05 * fe.max() / fe.max(), rel=1e-9)
    below = cl.check_d1(s, fe * 0.97, fe)
    assert below.verdict == DOES_NOT_HOLD and "below FE" in below.evidence
    bumpy = fe.copy()
    bumpy[10] -= 0.2 * np.ptp(fe)
    assert cl.check_d1(s, fe * 1.2, bumpy).verdict == DOES_NOT_HOLD


def test_b1():
    s = np.linspace(0.0, 0.01, 21)
    sp = (s, 1e-6 + 1e-4 * s)                     # rises to the end of engagement
    pr = (s, 1e-6 + 1e-4 * s - (s - 0.009) ** 2)  # peaks just before the end
    ok = cl.check_b1({"SP": sp, "PR": pr}, {"SP": 0.01, "PR": 0.009}, 5e-4)
    assert ok.verdict == HOLDS and ok.numbers["SP_s_max_fraction"] == pytest.approx(1.0)
    early = (s, 1e-6 - 1e-2 * (s - 0.002) ** 2)   # peaks near the start
    bad = cl.check_b1({"SP": sp, "PR": early}, {"SP": 0.01, "PR": 0.009}, {"SP": 5e-4, "PR": 5e-4})
    assert bad.verdict == DOES_NOT_HOLD and "PR" in bad.evidence


def test_b2_and_k1():
    sp, pr = 20e-6 + RPM * 1e-10, 15e-6 + RPM * 1e-10
    assert cl.check_b2({"speed": (sp, pr), "torque": (sp[:8], pr[:8])}).verdict == HOLDS
    assert cl.check_b2({"speed": (pr, sp)}).verdict == DOES_NOT_HOLD
    k_sp, k_pr = 3.0e8 - RPM * 100, 3.5e8 - RPM * 100
    assert cl.check_k1({"speed": (k_sp, k_pr)}).verdict == HOLDS
    crossing = k_sp.copy()
    crossing[-1] = k_pr[-1] + 1
    r = cl.check_k1({"speed": (crossing, k_pr)})
    assert r.verdict == DOES_NOT_HOLD and "1 point(s)" in r.evidence


def test_b3():
    ok = cl.check_b3(RPM, {"SP": 1e-6 * np.log(RPM)}, TORQUE, {"SP": 1e-8 * TORQUE})
    assert ok.verdict == HOLDS
    bad = cl.check_b3(RPM, {"SP": 1e-6 * np.log(RPM)}, TORQUE, {"SP": -1e-8 * TORQUE})
    assert bad.verdict == DOES_NOT_HOLD and "torque_SP" in bad.evidence


def test_k2():
    ok = cl.check_k2(RPM, {"SP": 3e8 - RPM * 10}, TORQUE, {"SP": 2e8 + TORQUE * 1e4})
    assert ok.verdict == HOLDS
    bad = cl.check_k2(RPM, {"SP": 3e8 + RPM * 10}, TORQUE, {"SP": 2e8 + TORQUE * 1e4})
    assert bad.verdict == DOES_NOT_HOLD and "not falling with speed" in bad.evidence


# ---------- N1-N5 ----------

OMEGA = np.linspace(1000.0, 12000.0, 12)


def test_n1():
    labels = ["P1", "P1", "P2", "QP", "QP", "C", "C", "P4", "QP", "C", "C", "P2"]
    lle = np.array([-1, -1, -1, 0, 0, 1, 1, -1, 0, 1, 1, -1.0]) * 0.1
    ok = cl.check_n1(OMEGA, labels, lle, lle_threshold=0.01)
    assert ok.verdict == HOLDS and ok.numbers["chaotic_labels_with_positive_lle"] == "4/4"
    assert ok.numbers["regimes"][0] == ["P1", 1000.0, 2000.0]
    # kinds P P P QP QP C C P QP C C P: changes at 3→4, 5→6, 7→8, 8→9, 9→10, 11→12 (by hand)
    assert ok.numbers["kind_transitions"] == 6 and "chaotic with 6 transitions" in ok.evidence
    no_chaos = cl.check_n1(OMEGA, ["P1"] * 6 + ["QP"] * 6, -np.ones(12))
    assert no_chaos.verdict == DOES_NOT_HOLD and "no chaotic" in no_chaos.evidence
    starts_chaotic = cl.check_n1(OMEGA, ["C"] + labels[1:], lle)
    # the evidence names the lowest-Ω regime (chaotic here; the highest-Ω one is period-2)
    assert starts_chaotic.verdict == DOES_NOT_HOLD
    assert "lowest-Omega regime is chaotic, not periodic" in starts_chaotic.evidence
    unknown = cl.check_n1(OMEGA, ["?"] * 12, lle)
    assert unknown.verdict == INCONCLUSIVE
    jsonable(ok)


def test_n2():
    orig = ["no impact"] * 6 + ["single-sided"] * 6
    therm = ["no impact"] * 4 + ["single-sided"] * 8
    ok = cl.check_n2({"omega": (OMEGA, orig, therm)})
    assert ok.verdict == HOLDS and ok.numbers["omega_no_impact_to_single_sided_at"] == [5000.0, 6000.0]
    assert cl.check_n2({"omega": (OMEGA, orig, orig)}).verdict == DOES_NOT_HOLD
    # the evidence lists the first five such Ω, then "..." if there are more
    five = cl.check_n2({"omega": (OMEGA, ["no impact"] * 12, ["single-sided"] * 5 + ["no impact"] * 7)})
    assert "omega at 1000, 2000, 3000, 4000, 5000." in five.evidence
    six = cl.check_n2({"omega": (OMEGA, ["no impact"] * 12, ["single-sided"] * 6 + ["no impact"] * 6)})
    assert "omega at 1000, 2000, 3000, 4000, 5000 ..." in six.evidence and "6000" not in six.evidence
    assert six.numbers["omega_no_impact_to_single_sided_at"] == [1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6000.0]
    always = ["double-sided"] * 12
    assert cl.check_n2({"omega": (OMEGA, always, always)}).verdict == INCONCLUSIVE
    # the impact-free points of the original, counted by hand: 6 of orig above; none of a run
    # that only rattles on one side or grazes (every state but "no impact" counts as an impact)
    assert ok.numbers["omega_no_impact_points_original"] == 6
    one_side = ["single-sided"] * 6 + ["tangential"] * 6
    n = cl.check_n2({"omega": (OMEGA, one_side, one_side)})
    assert n.numbers["omega_no_impact_points_original"] == 0 and n.verdict == INCONCLUSIVE


def test_n3():
    orig = ["P1", "P1", "P2", "QP", "P2", "QP", "P4", "QP", "P8", "QP", "P4", "QP"]
    therm = ["P1", "P1", "P2", "QP", "P2", "QP", "P2", "P1", "P4", "P2", "P2", "QP"]
    ok = cl.check_n3(OMEGA, orig, therm, omega_high=7000.0)
    assert ok.verdict == HOLDS
    assert ok.numbers["qp_to_periodic_at"] == [8000.0, 10000.0]
    # P4 → P2 at 7000, P8 → P4 at 9000, P4 → P2 at 11000 rad/s: three lower periods
    assert ok.numbers["period_reduced_at"] == [7000.0, 9000.0, 11000.0]
    assert "(2 QP -> periodic, 3 lower period)" in ok.evidence
    # the bands split at 7000 rad/s (Ω < 7000 low, Ω ≥ 7000 high), six points each; by hand:
    # low 1000–6000 unchanged; high 7000–11000 all simpler, 12000 QP = QP
    assert ok.numbers["low_band"] == dict(n=6, changed=0, simpler=0, richer=0, fraction_changed=0.0)
    assert ok.numbers["high_band"] == dict(n=6, changed=5, simpler=5, richer=0, fraction_changed=5 / 6)
    # the same changes at low frequency instead: does not hold
    flipped_o, flipped_t = orig[::-1], therm[::-1]
    assert cl.check_n3(OMEGA, flipped_o, flipped_t, omega_high=7000.0).verdict == DOES_NOT_HOLD
    assert cl.check_n3(OMEGA, orig, therm, omega_high=1e6).verdict == INCONCLUSIVE  # empty band
    # one simplification at high Ω and no complication is enough (at least one, more than the
    # complications; 0 changes below): P2 → P1 at 12000 rad/s only
    one = cl.check_n3(OMEGA, ["P2"] * 12, ["P2"] * 11 + ["P1"], omega_high=7000.0)
    assert one.verdict == HOLDS and one.numbers["period_reduced_at"] == [12000.0]


def test_t3_counts_a_rise_only_above_round_off_of_the_data():
    """A straight line in torque rises only if b·(max T − min T) > 1e-9·max |θ| (RISE_RTOL): at
    350 K the bar is 3.5e-7 K, so a rise of 1e-8 K over the range is round-off-sized and T3 does
    not hold, while one of 1e-5 K does."""
    torque = np.array([100.0, 200.0, 300.0])
    for rise_k, verdict in ((1e-8, DOES_NOT_HOLD), (1e-5, HOLDS)):
        theta = 350.0 + rise_k * (torque - 100.0) / 200.0
        assert cl.check_t3(torque, {"sun": theta}, r2_min=0.9).verdict == verdict, rise_k


def test_n4():
    lle_o = np.where((OMEGA >= 4000) & (OMEGA <= 9000), 0.1, -0.1)
    lle_t = np.where((OMEGA >= 5000) & (OMEGA <= 8000), 0.1, -0.1)
    ok = cl.check_n4(OMEGA, lle_o, lle_t, threshold=0.01)
    assert ok.verdict == HOLDS
    assert (ok.numbers["length_original"], ok.numbers["length_thermal"]) == (6000.0, 4000.0)
    bad = cl.check_n4(OMEGA, lle_t, lle_o, threshold=0.01)
    assert bad.verdict == DOES_NOT_HOLD and "starts earlier" in bad.evidence
    gone = cl.check_n4(OMEGA, lle_o, -np.ones(12), threshold=0.01)
    assert gone.verdict == HOLDS and gone.numbers["onset_thermal"] is None
    none = cl.check_n4(OMEGA, -np.ones(12), -np.ones(12))
    assert none.verdict == INCONCLUSIVE
    jsonable(gone)


def test_n5():
    torque = np.linspace(100.0, 360.0, 8)
    orig = ["P1", "P1", "QP", "P1", "P1", "QP", "P1", "P1"]
    therm = ["QP", "QP", "P1", "P1", "P1", "QP", "P1", "P1"]  # changes only below 230 N m
    ok = cl.check_n5(torque, orig, therm, torque_low=230.0)
    assert ok.verdict == HOLDS and ok.numbers["periodic_to_qp_at_n_m"] == [100.0, pytest.approx(137.142857)]
    same = cl.check_n5(torque, orig, orig, torque_low=230.0)
    assert same.verdict == DOES_NOT_HOLD and "no periodic -> quasi-periodic" in same.evidence
    high_only = ["P1", "P1", "QP", "P1", "P1", "QP", "QP", "QP"]
    assert cl.check_n5(torque, orig, high_only, torque_low=230.0).verdict == DOES_NOT_HOLD


def test_n1_needs_three_omega_values():
    """N1 asks for a sequence with at least two transitions: two Ω values cannot show one, so
    two points leave it inconclusive (too little data), not 'does not hold'."""
    r = cl.check_n1([0.5, 1.0], ["period-1", "chaotic"], [-0.1, 0.05])
    assert r.verdict == INCONCLUSIVE


def test_a_flat_temperature_is_no_rise():
    """T3 asks for a linear rise with torque, T2 for a logarithmic one with speed: an exactly
    constant series fits perfectly (R² = 1 by the convention for exact data), and its fitted
    slope is round-off of either sign (here +1.9e-16 K/(N·m) for T3), which is no rise."""
    assert cl.check_t3(TORQUE, {"sun_pitch": 340.0 + 0 * TORQUE}).verdict == DOES_NOT_HOLD
    assert cl.check_t2(RPM, {"sun_pitch": 340.0 + 0 * RPM}).verdict == DOES_NOT_HOLD
    # B1's "Δj grows along the line of action": a constant Δj does not grow, wherever its maximum
    s = np.linspace(0.0, 0.01, 21)
    flat = cl.check_b1({"SP": (s, 2e-6 + 0 * s)}, {"SP": 0.0}, 0.02)
    assert flat.verdict == DOES_NOT_HOLD and "does not grow" in flat.evidence
