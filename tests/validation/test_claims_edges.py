"""validation/claims.py, trends.py, regimes.py: verdicts on empty inputs, bad ids and malformed
arrays. An empty mapping carries no evidence, so the only correct verdict is "inconclusive"
(claims.py module notes: "data missing ... or the claim not testable on these data"), with the
reason naming the missing input; malformed input is a clear InputError naming the field.
"""
import numpy as np
import pytest

from planetherm.errors import InputError
from planetherm.validation import claims as cl
from planetherm.validation.regimes import regime_intervals
from planetherm.validation.trends import InsufficientData, ordered

RPM = [1000.0, 2000.0, 5000.0, 10000.0]
TORQUE = [100.0, 200.0, 300.0]


def _inconclusive(r, cid, field, allowed):
    assert r.id == cid and r.verdict == cl.INCONCLUSIVE
    assert r.claim == cl.CLAIMS_BY_ID[cid].claim
    assert r.evidence == f"not testable on these data: {field} = {{}} is invalid: allowed {allowed}."
    assert r.numbers == {}


def test_t1_without_locations_is_inconclusive():
    _inconclusive(cl.check_t1({}), "T1", "temperatures", "at least one location")


def test_t2_t3_without_series_are_inconclusive():
    _inconclusive(cl.check_t2(RPM, {}), "T2", "series", "at least one series")
    _inconclusive(cl.check_t3(TORQUE, {}), "T3", "series", "at least one series")


def test_b3_needs_series_on_both_sweeps():
    """No speed series: the log-trend part has nothing to judge -> inconclusive, even with a valid
    torque series; and the other way round."""
    good = {"sp": [1.0, 2.0, 3.0]}
    _inconclusive(cl.check_b3(RPM, {}, TORQUE, good), "B3", "series", "at least one series")
    speed_ok = {"sp": list(1.0 + np.log(np.array(RPM) / 1000.0))}
    _inconclusive(cl.check_b3(RPM, speed_ok, TORQUE, {}), "B3", "series", "at least one series")


def test_b1_without_profiles_is_inconclusive_and_a_missing_expectation_is_an_error():
    _inconclusive(cl.check_b1({}, {}, 1e-3), "B1", "profiles", "at least one mesh")
    s = [0.0, 1e-3, 2e-3]
    with pytest.raises(InputError, match=r"expected_m\['PR'\]") as exc:
        cl.check_b1({"PR": (s, [1.0, 2.0, 3.0])}, {"SP": 2e-3}, 1e-4)
    assert exc.value.field == "expected_m['PR']"
    assert not isinstance(exc.value, InsufficientData)  # a caller error, not "inconclusive"


def test_b2_k1_without_sweeps_are_inconclusive():
    _inconclusive(cl.check_b2({}), "B2", "sweeps", "at least one sweep")
    _inconclusive(cl.check_k1({}), "K1", "sweeps", "at least one sweep")


def test_k2_without_series_is_inconclusive():
    _inconclusive(cl.check_k2(RPM, {}, TORQUE, {}), "K2", "series", "at least one series")


def test_k2_with_a_series_on_one_sweep_only_is_judged_on_it():
    """A falling speed series and no torque series: nums is not empty, so a verdict is given."""
    r = cl.check_k2(RPM, {"SP": [4.0, 3.0, 2.0, 1.0]}, TORQUE, {})
    assert r.verdict == cl.HOLDS
    assert r.numbers["speed_SP_monotone"] is True
    assert r.numbers["speed_SP_change_rel"] == pytest.approx((1.0 - 4.0) / 4.0, rel=1e-15)


def test_k2_relative_change_is_refused_only_for_a_zero_first_value():
    """change_rel = (k_last − k_first)/k_first: undefined (None) when the first value of the sorted
    sweep is 0, and still given when a later one is 0 (a falling series 4, 0, 0, 0 → −1 by hand)."""
    r = cl.check_k2(RPM, {"SP": [4.0, 0.0, 0.0, 0.0]}, TORQUE, {"SP": [0.0, 1.0, 2.0]})
    assert r.verdict == cl.HOLDS
    assert r.numbers["speed_SP_change_rel"] == -1.0
    assert r.numbers["torque_SP_change_rel"] is None


def test_n2_without_sweeps_is_inconclusive():
    _inconclusive(cl.check_n2({}), "N2", "sweeps", "at least one sweep")


def test_complete_refuses_an_unknown_claim_id():
    bogus = cl.ClaimResult("T9", "made up", cl.HOLDS, "x")
    with pytest.raises(InputError, match=r"ClaimResult.id = 'T9' is invalid: allowed T1, T2") as exc:
        cl.complete([bogus])
    assert exc.value.allowed == ", ".join(c.id for c in cl.CLAIMS)


def test_trends_refuse_two_dimensional_series():
    with pytest.raises(InputError, match=r"series\[0\] = 'array of shape \(2, 2\)'.*a 1-D sequence"):
        ordered([[1.0, 2.0], [3.0, 4.0]], [1.0, 2.0])


def test_ordered_refuses_series_of_different_lengths():
    with pytest.raises(InputError, match=r"series\[2\] = '2 values' is invalid: allowed 3 values") as exc:
        ordered([3.0, 3.0, 3.0], [2.0, 2.0, 2.0], [1.0, 1.0])
    assert exc.value.field == "series[2]"
    # equal lengths: the minimum neighbour margin, min(3-2, 2-1) = 1 by hand
    assert ordered([3.0, 3.0, 3.0], [2.0, 2.0, 2.0], [1.0, 1.0, 1.0]) == (True, 1.0)


def test_t1_with_a_short_ring_series_is_an_error_not_a_verdict():
    with pytest.raises(InputError, match=r"series\[2\]"):
        cl.check_t1({"pitch": ([3.0, 4.0], [2.0, 3.0], [1.0])})


def test_regime_labels_must_match_the_points():
    with pytest.raises(InputError, match=r"labels = '2 labels' is invalid: allowed 3 labels \(one per point\)"):
        regime_intervals([1.0, 2.0, 3.0], ["P1", "P1"])
    with pytest.raises(InputError, match=r"original = '1 labels'"):
        cl.check_n3([1.0, 2.0], ["P1"], ["P1", "P1"], 1.5)
