"""Validation ranges of the dynamics parameter records (both sides of each stated boundary), the
stiffness-wave operations by hand, and the Duffing reference oscillator's field by hand."""
import dataclasses
import math

import numpy as np
import pytest

from planetherm.dynamics import MeshStiffness, reference_parameters, with_parameter
from planetherm.dynamics.oscillators import DuffingFactory, duffing_jacobian, duffing_rhs, duffing_system
from planetherm.errors import InputError


# --------------------------------------------------------------------------- MeshStiffness
def test_mesh_stiffness_record_checks():
    with pytest.raises(InputError, match="kind"):
        MeshStiffness("table", mean_n_per_m=1e8)
    with pytest.raises(InputError, match="sin_n_per_m"):
        MeshStiffness.fourier(1e8, (1e7, 2e6), (1e6,))
    with pytest.raises(InputError, match="mean_n_per_m"):
        MeshStiffness.fourier(0.0)
    assert MeshStiffness.fourier(1e-300).mean == 1e-300  # > 0 is the whole condition
    with pytest.raises(InputError, match="values_n_per_m"):
        MeshStiffness.sampled((0.0,), (1e8,))  # one phase only
    with pytest.raises(InputError, match="values_n_per_m"):
        MeshStiffness.sampled((0.0, 0.5, 1.0), (1e8, 2e8))
    with pytest.raises(InputError, match="values_n_per_m"):
        MeshStiffness.sampled((0.0, 1.0), (1e8, 0.0))


def test_rectangular_wave_contact_ratio_range_and_levels():
    """k_double on [0, ε − 1), k_single on [ε − 1, 1) for 1 < ε < 2: ε = 1.6, k_s = 4e8,
    k_d = 7e8: k(0.3) = 7e8, k(0.7) = k(0.9) = 4e8 (the jump sits at 1.6 − 1, which is
    0.6000000000000001 in binary, so 0.6 itself is not probed),
    mean = 0.6 · 7e8 + 0.4 · 4e8 = 5.8e8."""
    for eps in (1.0, 2.0):
        with pytest.raises(InputError, match="contact_ratio"):
            MeshStiffness.rectangular(4e8, 7e8, eps)
    k = MeshStiffness.rectangular(4e8, 7e8, 1.6)
    np.testing.assert_allclose(k([0.3, 0.7, 0.9]), [7e8, 4e8, 4e8], rtol=1e-15)
    assert k.mean == pytest.approx(5.8e8, rel=1e-14)


def test_sampled_wave_scaled_and_in_series():
    """Scaling multiplies every sample; series with k_T: 1/k_c = 1/k + 1/k_T (model.md §8):
    k = 2e8, k_T = 6e8 → 1.5e8; k = 3e8 → 2e8."""
    k = MeshStiffness.sampled((0.0, 0.5, 0.5, 1.0), (2e8, 2e8, 3e8, 3e8))
    s = k.scaled(2.5)
    assert s.kind == "sampled" and s.phases == k.phases
    np.testing.assert_allclose(s.values_n_per_m, [5e8, 5e8, 7.5e8, 7.5e8], rtol=1e-15)
    c = k.in_series_with(6e8)
    assert c.kind == "sampled" and c.phases == k.phases
    np.testing.assert_allclose(c.values_n_per_m, [1.5e8, 1.5e8, 2e8, 2e8], rtol=1e-14)


# --------------------------------------------------------------------------- MeshParameters
@pytest.fixture(scope="module")
def ref():
    return reference_parameters()


def test_mesh_parameter_ranges(ref):
    sp = ref.sun_planet
    with pytest.raises(InputError, match="sun_planet.half_backlash_m"):
        dataclasses.replace(sp, half_backlash_m=-1e-9)
    assert dataclasses.replace(sp, half_backlash_m=0.0).half_backlash_m == 0.0
    with pytest.raises(InputError, match="sun_planet.transmission_error_sin_m"):
        dataclasses.replace(sp, transmission_error_cos_m=(1e-6, 2e-6), transmission_error_sin_m=(0.0,))
    with pytest.raises(InputError, match="sun_planet.damping_ratio"):
        dataclasses.replace(sp, damping_ratio=-1e-6)
    assert dataclasses.replace(sp, damping_ratio=0.0).damping_ratio == 0.0
    for eps in (0.999, 3.0):
        with pytest.raises(InputError, match="sun_planet.contact_ratio"):
            dataclasses.replace(sp, contact_ratio=eps)
    assert dataclasses.replace(sp, contact_ratio=1.0).contact_ratio == 1.0


def test_per_planet_backlash_needs_one_value_per_planet(ref):
    sp = dataclasses.replace(ref.sun_planet, half_backlash_m=(1e-5, 2e-5))
    with pytest.raises(InputError, match="sun_planet.half_backlash_m"):
        sp.backlash_per_planet(3)
    np.testing.assert_array_equal(sp.backlash_per_planet(2), [1e-5, 2e-5])


def test_end_of_active_line_is_start_plus_contact_ratio_base_pitches(ref):
    """s_E = s_A + ε_α p_b (model.md §2); standard gears z = 24/36, m = 2 mm, α = 20°, x = 0:
    s_E = √(r_as² − r_bs²) = √(26² − (24 cos 20°)²) mm (ISO 21771)."""
    sp = ref.sun_planet
    assert sp.s_e_m == pytest.approx(sp.s_a_m + sp.contact_ratio * sp.base_pitch_m, rel=1e-15)
    assert sp.s_e_m == pytest.approx(math.sqrt(0.026 ** 2 - (0.024 * math.cos(math.radians(20))) ** 2), rel=1e-12)


# --------------------------------------------------------------------------- PlanetaryParameters
def test_planetary_parameter_ranges(ref):
    with pytest.raises(InputError, match="n_planets"):
        dataclasses.replace(ref, n_planets=0)
    with pytest.raises(InputError, match="sun_planet_phases"):
        dataclasses.replace(ref, sun_planet_phases=(0.0, 0.5))
    for nm in ("sun_mass_kg", "planet_mass_kg", "carrier_mass_kg", "carrier_base_radius_m"):
        with pytest.raises(InputError, match=nm):
            dataclasses.replace(ref, **{nm: 0.0})
    with pytest.raises(InputError, match="friction_coefficient"):
        dataclasses.replace(ref, friction_coefficient=-1e-9)
    assert dataclasses.replace(ref, friction_coefficient=0.0).friction_coefficient == 0.0


def test_carrier_torque_default_balances_and_explicit_value_is_kept(ref):
    """Ring fixed: T_c = T_s (1 + z_r/z_s) = 100 · (1 + 96/24) = 500 N m; an explicit value wins."""
    assert ref.carrier_torque == pytest.approx(500.0, rel=1e-15)
    assert dataclasses.replace(ref, carrier_torque_n_m=321.0).carrier_torque == 321.0


def test_stiffness_scale_scales_both_meshes_and_keeps_the_scales(ref):
    """with_parameter("stiffness_scale", f): both mesh waves × f, k̄ frozen at the original (so ω_n
    and Ω keep their meaning)."""
    p2 = with_parameter(ref, "stiffness_scale", 1.5)
    assert p2.sun_planet.stiffness.mean == pytest.approx(1.5 * ref.sun_planet.stiffness.mean, rel=1e-14)
    assert p2.planet_ring.stiffness.mean == pytest.approx(1.5 * ref.planet_ring.stiffness.mean, rel=1e-14)
    assert p2.reference_stiffness == ref.reference_stiffness
    assert p2.natural_frequency_rad_per_s == ref.natural_frequency_rad_per_s
    for bad in ("no_such_field", "sun_planet.no_such_field", "carrier.damping_ratio"):
        with pytest.raises(InputError, match="parameter"):
            with_parameter(ref, bad, 1.0)


# --------------------------------------------------------------------------- Duffing reference
def test_duffing_field_and_jacobian_by_hand():
    """x'' + 2ζx' + αx + γx³ = F cos Ωt; p = [ζ, α, γ, F, Ω] = [0.1, 1, 2, 0.3, 2], t = 0.4,
    y = (0.5, −0.2): x'' = 0.3 cos 0.8 + 0.04 − 0.5 − 0.25; J = [[0, 1], [−α − 3γx², −2ζ]]
    = [[0, 1], [−2.5, −0.2]]. The compiled functions' Python bodies (``py_func``) are the same
    source."""
    p = np.array([0.1, 1.0, 2.0, 0.3, 2.0])
    y = np.array([0.5, -0.2])
    d = np.full(2, np.nan)
    duffing_rhs.py_func(0.4, y, p, d)
    np.testing.assert_allclose(d, [-0.2, 0.3 * math.cos(0.8) + 0.04 - 0.5 - 0.25], rtol=1e-15)
    J = np.full((2, 2), np.nan)
    duffing_jacobian.py_func(0.4, y, p, J)
    np.testing.assert_allclose(J, [[0.0, 1.0], [-2.5, -0.2]], rtol=1e-15)


def test_duffing_input_checks():
    for om in (0.0, -1.0):
        with pytest.raises(InputError, match="omega"):
            duffing_system(omega=om)
    assert duffing_system(omega=1e-3).period == pytest.approx(2 * math.pi / 1e-3, rel=1e-15)
    with pytest.raises(InputError, match="parameter"):
        DuffingFactory("beta")
