"""Kinematic identities (model.md §1) and Hertz line contact against a hand-worked example (§2)."""
import math

import numpy as np
import pytest

from planetherm.analytic import (carrier_frame_speeds, effective_modulus, hertz_line_contact, load_share,
                                 mesh_contact_speeds, mesh_frequency_hz, youngs_modulus_at_temperature)
from planetherm.errors import InputError
from planetherm.geometry.involute import gear_radii, mesh_geometry


def test_speed_ratio_and_equal_pitch_line_speeds(case):
    gs = case.gearset
    w = carrier_frame_speeds(1000.0, gs.z_sun, gs.z_planet, gs.z_ring)
    # ω_s/ω_c = 1 + z_r/z_s (Willis, ring fixed; model.md §1): 1 + 96/24 = 5
    assert w.sun / w.carrier == pytest.approx(1 + gs.z_ring / gs.z_sun, rel=1e-14)
    assert w.sun / w.carrier == pytest.approx(5.0, rel=1e-14)
    # pitch-line speeds in the carrier frame are equal on sun, planet and ring: ω_i^c r_i
    v = [abs(w.of(g)) * gear_radii(gs, g).pitch_m for g in ("sun", "planet", "ring")]
    assert v[0] == pytest.approx(v[1], rel=1e-14) and v[1] == pytest.approx(v[2], rel=1e-14)
    # f_m = z_r ω_c/2π = z_s ω_s^c/2π
    assert w.mesh_frequency_hz == pytest.approx(gs.z_sun * w.sun_c / (2 * math.pi), rel=1e-14)
    assert mesh_frequency_hz(1000.0, gs.z_sun, gs.z_ring) == pytest.approx(w.mesh_frequency_hz, rel=1e-14)


def test_sliding_speed_forms(case):
    gs = case.gearset
    w = carrier_frame_speeds(500.0, gs.z_sun, gs.z_planet, gs.z_ring)
    for mesh, factor in (("sun_planet", abs(w.sun_c) + abs(w.planet_c)),
                         ("planet_ring", abs(abs(w.planet_c) - abs(w.ring_c)))):
        g = mesh_geometry(gs, mesh)
        v = mesh_contact_speeds(gs, mesh, 500.0, n=51)
        # model.md §1: v_s = (|ω_1| ± |ω_2|)|s − s_C|
        np.testing.assert_allclose(v.sliding, factor * np.abs(v.s_m - g.s_c_m), rtol=1e-10, atol=1e-12)
        # pure rolling at the pitch point
        vc = mesh_contact_speeds(gs, mesh, 500.0, s_m=[g.s_c_m])
        assert vc.sliding[0] == pytest.approx(0.0, abs=1e-10)


def test_hertz_hand_worked_example():
    # Steel on steel, E = 207 GPa, ν = 0.3: 1/E* = 2(1 − 0.09)/207e9 → E* = 113.736 GPa.
    e_star = effective_modulus(207e9, 0.3, 207e9, 0.3)
    assert e_star == pytest.approx(207e9 / 1.82, rel=1e-12)  # 113.7363e9 Pa
    # ρ1 = 5 mm, ρ2 = 10 mm: 1/R = 200 + 100 = 300 1/m → R = 3.3333 mm; w = 100 kN/m
    c = hertz_line_contact(1e5, 0.005, 0.01, e_star)
    # a = √(4·1e5·3.3333e-3/(π·113.7363e9)) = √(1333.33/3.57313e11) = √3.73152e-9 = 61.086 µm
    assert c.half_width_m[()] == pytest.approx(61.086e-6, rel=1e-4)
    # p0 = 2w/(πa) = 2e5/(π·61.086e-6) = 1042.2 MPa; p_m = w/(2a) = 818.5 MPa = (π/4) p0
    assert c.peak_pressure_pa[()] == pytest.approx(1042.2e6, rel=1e-4)
    assert c.mean_pressure_pa[()] == pytest.approx(818.5e6, rel=1e-4)
    assert c.mean_pressure_pa[()] == pytest.approx(math.pi / 4 * c.peak_pressure_pa[()], rel=1e-12)
    # internal contact (concave ring): 1/R = 1/ρ1 − 1/ρ2 = 200 − 100 → R = 10 mm, a ∝ √R
    ci = hertz_line_contact(1e5, 0.005, 0.01, e_star, internal=True)
    assert ci.half_width_m[()] == pytest.approx(61.086e-6 * math.sqrt(3), rel=1e-4)


def test_load_share_iso_shape():
    # ISO/TR 13989-1: 1/3 at A, 2/3 at B⁻, 1 on B–D, 2/3 at D⁺, 1/3 at E
    x = load_share([0.0, 0.999999, 1.0, 1.5, 2.0, 2.000001, 3.0], 0.0, 1.0, 2.0, 3.0)
    np.testing.assert_allclose(x, [1 / 3, 2 / 3, 1, 1, 1, 2 / 3, 1 / 3], atol=1e-6)
    np.testing.assert_allclose(load_share([0.5, 1.5, 2.5], 0, 1, 2, 3, "simple"), [0.5, 1, 0.5])


def test_load_share_does_not_depend_on_the_origin_of_s():
    """Only distances along the line of action matter: the ISO/TR 13989-1 shape with s measured
    from the pitch point (A = −0.9, B = −0.3, D = 0.1, E = 0.7; p_b = 1, ε_α = 1.6) equals the
    shape with s measured from A. By hand at s = −0.6 (mid A–B): 1/3 + 0.5/3 = 1/2; s = 0.4 (mid
    D–E): 2/3 − 0.5/3 = 1/2; s = 0.55: 2/3 − (0.45/0.6)/3 = 5/12."""
    a, b, d, e = -0.9, -0.3, 0.1, 0.7
    s = np.array([-0.6, 0.0, 0.4, 0.55])
    want = [0.5, 1.0, 0.5, 5 / 12]
    np.testing.assert_allclose(load_share(s, a, b, d, e), want, rtol=1e-12, atol=0)
    np.testing.assert_allclose(load_share(s + 5.0, a + 5.0, b + 5.0, d + 5.0, e + 5.0), want, rtol=1e-12, atol=0)


def test_load_share_is_zero_outside_a_to_e():
    # the docstring's "outside A–E the share is 0", on both sides, for the line of action of a
    # real mesh (A at 1.7 mm, E at 12.4 mm; the pair is out of contact 1 µm beyond either end),
    # while A and E themselves carry their share: 1/3 (ISO/TR 13989-1) or 1/2 ("simple")
    a, b, d, e = 1.7e-3, 6.3e-3, 7.8e-3, 12.4e-3
    for method, at_ends in (("iso_tr_13989", 1 / 3), ("simple", 0.5)):
        x = load_share([a - 1e-6, a, e, e + 1e-6, 2 * e], a, b, d, e, method)
        np.testing.assert_allclose(x, [0.0, at_ends, at_ends, 0.0, 0.0], rtol=1e-15, atol=0.0)  # 2/3 − 1/3: 1 ulp


def test_bad_inputs_raise_input_error():
    with pytest.raises(InputError, match="e_1_pa"):
        effective_modulus(-1.0, 0.3, 207e9, 0.3)
    with pytest.raises(InputError, match="load_per_length"):
        hertz_line_contact(-5.0, 0.005, 0.01, 1e11)
    with pytest.raises(InputError, match="method"):
        load_share([0.1], 0, 1, 2, 3, "linear")
    # E(T) = E0[1 − kE(T − T0)]: 207 GPa·(1 − 3e-4·100) = 200.79 GPa at 120 °C above 20 °C
    assert youngs_modulus_at_temperature(207e9, 393.15) == pytest.approx(200.79e9, rel=1e-12)
