"""validation/regimes.py: regime and impact labels, regime runs and chaotic intervals."""
import math

import numpy as np
import pytest

from planetherm.errors import InputError
from planetherm.validation import regimes as rg


def test_regime_labels():
    for lab, kind, n in [("P1", "periodic", 1), ("period-2", "periodic", 2), ("4T", "periodic", 4),
                         ("periodic", "periodic", None), ("QP", "quasi-periodic", None),
                         ("quasi-periodic", "quasi-periodic", None), ("C", "chaotic", None),
                         ("chaos", "chaotic", None), ("transient", "unknown", None),
                         ("P10", "periodic", 10), ("12T", "periodic", 12),
                         # a period is 1 or more forcing periods: these name no motion
                         ("P0", "unknown", None), ("0T", "unknown", None), ("P01", "unknown", None)]:
        assert rg.regime_kind(lab) == kind and rg.regime_period(lab) == n
    assert rg.regime_complexity("P2") < rg.regime_complexity("P4") < rg.regime_complexity("QP") \
        < rg.regime_complexity("C")
    assert math.isnan(rg.regime_complexity("??"))
    iv = rg.regime_intervals([3, 1, 2, 4, 5], ["QP", "P1", "period-1", "C", "chaos"])
    assert iv == [("P1", 1.0, 2.0), ("QP", 3.0, 3.0), ("C", 4.0, 5.0)]
    assert rg.impact_state(0) == "no impact" and rg.impact_state("SI") == "single-sided"
    with pytest.raises(InputError):
        rg.impact_state("sometimes")


def test_chaotic_interval():
    x = np.arange(10.0)
    lle = np.where((x >= 3) & (x <= 5), 0.2, -0.1)
    c = rg.chaotic_interval(x, lle, threshold=0.01)
    assert c == (3.0, 3.0, 5.0, 3)
    assert rg.chaotic_interval(x, -np.ones(10)) == (0.0, None, None, 0)
