"""Thermal stiffness and the coupled mesh stiffness (analytic/coupling.py, docs/model.md §8),
and the linearised backlash change called as a user would (analytic/backlash.py)."""
import math

import numpy as np

from planetherm.analytic.backlash import linearised_backlash_change
from planetherm.analytic.coupling import coupled_stiffness, thermal_stiffness


def test_thermal_stiffness_is_force_over_the_displacement_magnitude():
    """k_T = F_n/|δ_T| (the study's reading): displacements of flank size (µm) by hand,
    1000 N / 2 µm = 5e8 N/m, receding (−4 µm) the same as approaching, and ∞ for δ_T = 0."""
    k = thermal_stiffness(np.array([1000.0, 1000.0, 1000.0]), np.array([2e-6, -4e-6, 0.0]))
    np.testing.assert_allclose(k[:2], [5e8, 2.5e8], rtol=1e-15)
    assert k[2] == np.inf
    # a displacement above 1 m (no gear has one) is divided by the same rule
    assert thermal_stiffness(10.0, 2.5) == 4.0


def test_coupled_stiffness_is_the_series_spring():
    """1/k_c = 1/k_m + 1/k_T: 3e8 and 6e8 N/m in series give 2e8 N/m; k_T = ∞ leaves k_m."""
    np.testing.assert_allclose(coupled_stiffness(3e8, 6e8), 2e8, rtol=1e-15)
    assert coupled_stiffness(3e8, thermal_stiffness(1000.0, 0.0)) == 3e8


def test_linearised_backlash_change_by_hand_with_and_without_a_centre_distance_change():
    """model.md §8 with α_w = 0.35 rad and µm-size increments (Δa omitted means Δa = 0):
    internal Δj = Δe_b2 − Δs_b1 + 2α_w(Δr_b2 − Δr_b1) − 2 sin α_w Δa
             = 5 − 2 + 0.7·(3 − 1) = 4.4 µm, and 4.4 − 2 sin 0.35 µm with Δa = 1 µm;
    external Δj = (Δp_b − Δs_b2) − Δs_b1 − 2α_w(Δr_b1 + Δr_b2) + 2 sin α_w Δa
             = 5 − 2 − 0.7·4 = 0.2 µm, and 0.2 + 2 sin 0.35 µm with Δa = 1 µm."""
    args = (0.35, 1e-6, 3e-6, 2e-6, 5e-6)
    s = 2 * math.sin(0.35) * 1e-6
    np.testing.assert_allclose(linearised_backlash_change(True, *args), 4.4e-6, rtol=1e-12)
    np.testing.assert_allclose(linearised_backlash_change(True, *args, 1e-6), 4.4e-6 - s, rtol=1e-12)
    np.testing.assert_allclose(linearised_backlash_change(False, *args), 0.2e-6, rtol=1e-9)
    np.testing.assert_allclose(linearised_backlash_change(False, *args, 1e-6), 0.2e-6 + s, rtol=1e-12)
