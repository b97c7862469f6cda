"""Mesh stiffness: ISO 6336-1, potential-energy method, Sainsot fillet term, mesh-cycle wave."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from planetherm.analytic import (coupled_mesh_stiffness, iso_gearset_stiffness, iso_mesh_stiffness,
                                 mesh_stiffness_cycle, sainsot_polynomials, theoretical_single_stiffness,
                                 tooth_compliance, tooth_model)


def test_iso_6336_1_reference_pairs(case):
    # ISO 6336-1 Table 9, x = 0: q' = 0.04723 + 0.15551/24 + 0.25791/36 = 0.060874 → c'_th = 16.427
    assert theoretical_single_stiffness(24, 36) == pytest.approx(1 / (0.04723 + 0.15551 / 24 + 0.25791 / 36), rel=1e-12)
    sp = iso_gearset_stiffness(case.gearset, "sun_planet")
    # c' = c'_th·C_M·C_B = 16.427·0.8·0.975 = 12.81; c_γα = c'(0.75 ε_α + 0.25), ε_α = 1.647 → 19.03
    assert sp.theoretical_single == pytest.approx(16.427, rel=1e-4)
    assert sp.single == pytest.approx(12.813, rel=1e-4)
    assert sp.mesh == pytest.approx(19.033, rel=1e-3)
    # planet–ring, z_n2 = ∞: q' = 0.04723 + 0.15551/36 = 0.051550 → c'_th = 19.399, c' = 15.13, c_γα = 25.71
    pr = iso_gearset_stiffness(case.gearset, "planet_ring")
    assert pr.theoretical_single == pytest.approx(19.399, rel=1e-4)
    assert pr.mesh == pytest.approx(25.71, rel=1e-3)
    # model.md §8: steel spur gears give c' ≈ 14, c_γ ≈ 20 N/(mm µm)
    assert 10 < sp.single < 16 and 15 < sp.mesh < 25
    # low line load reduces c' by (F_t/b/100)^0.25
    assert iso_mesh_stiffness(24, 36, 1.65, 0.03, line_load_n_per_mm=50).single == pytest.approx(
        iso_mesh_stiffness(24, 36, 1.65, 0.03).single * 0.5 ** 0.25)


def iso_band_for_a_theoretical_model(z_1, z_2, internal, contact_ratio, face_width_m, dedendum_coef):
    """(lower, upper) N/m within which a theoretical elastic model's mean mesh stiffness must lie.

    Derived from ISO 6336-1:2006 §9.3 (method B), not chosen: c_γα b = c'_th C_M C_R C_B
    (0.75 ε_α + 0.25) b, where C_M = 0.8 is the standard's correction from the theoretical values
    (Weber/Banaschek elastic theory of solid disc gears, which c'_th = 1/q' fits) to measured ones.
    The potential-energy model is such a theory (beam + fillet foundation + Hertz, no measured
    softening), so its mean lies between ISO with C_M = 0.8 (measured) and C_M = 1 (theoretical):
    a band [1, 1/0.8] = [1, 1.25] × c_γα b, one-sided. For an internal gear ISO sets z_n2 = ∞
    in q' (its own approximation, §9.3.2.1); taking the ring's C3/z_n2 term with z_n2 = ±|z_2|
    instead widens the band by the factors q'(∞)/q'(±|z_2|), computed here from Table 9."""
    c1, c2, c3 = 0.04723, 0.15551, 0.25791   # ISO 6336-1 Table 9, x = 0
    q = c1 + c2 / z_1 + (0.0 if internal else c3 / z_2)
    c_b = 1 + 0.5 * (1.2 - dedendum_coef)    # ISO 6336-1 eq. 104, α_n = 20°
    measured = (1 / q) * 0.8 * c_b * (0.75 * contact_ratio + 0.25) * 1e9 * face_width_m
    lo, hi = measured, measured / 0.8
    if internal:
        lo *= q / (q + c3 / z_2)
        hi *= q / (q - c3 / z_2)
    return lo, hi


@pytest.mark.parametrize("mesh", ["sun_planet", "planet_ring"])
def test_pe_mean_stiffness_between_iso_measured_and_theoretical(case, materials, mesh):
    """PE mean mesh stiffness within the derived ISO 6336-1 band (iso_band_for_a_theoretical_model).
    Measured (reference case): SP 6.09e8 N/m against [5.71e8, 7.14e8]; PR 7.53e8 N/m against
    [7.33e8, 10.2e8] (ISO's z_n2 = ∞ approximation for the ring gives the lower edge)."""
    from planetherm.geometry import mesh_geometry

    cyc = mesh_stiffness_cycle(case.gearset, mesh, materials)
    g = mesh_geometry(case.gearset, mesh)
    lo, hi = iso_band_for_a_theoretical_model(g.z_1, g.z_2, g.internal, g.contact_ratio,
                                              case.gearset.face_width_m, case.gearset.dedendum_coef)
    print(f"{mesh}: PE mean {cyc.mean_n_per_m:.4e} N/m, derived ISO band [{lo:.4e}, {hi:.4e}] N/m")
    assert lo <= cyc.mean_n_per_m <= hi
    # the band's lower edge is ISO's own c_γα·b (hand values of test_iso_6336_1_reference_pairs)
    iso = iso_gearset_stiffness(case.gearset, mesh)
    assert (lo if mesh == "sun_planet" else lo * (1 + 0.25791 / g.z_2 / 0.051550)) == pytest.approx(
        iso.mesh_n_per_m, rel=2e-4)


def _tian_closed_form(alpha_1, alpha_2, e, nu, b):
    """Tian (2004) / Chaari et al. (2009) eqs.: tooth on the base circle, angle variable α."""
    def den(a):
        return math.sin(a) + (alpha_2 - a) * math.cos(a)

    kb = quad(lambda a: 3 * (1 + math.cos(alpha_1) * ((alpha_2 - a) * math.sin(a) - math.cos(a))) ** 2
              * (alpha_2 - a) * math.cos(a) / (2 * e * b * den(a) ** 3), -alpha_1, alpha_2)[0]
    ks = quad(lambda a: 1.2 * (1 + nu) * (alpha_2 - a) * math.cos(a) * math.cos(alpha_1) ** 2
              / (e * b * den(a)), -alpha_1, alpha_2)[0]
    ka = quad(lambda a: (alpha_2 - a) * math.cos(a) * math.sin(alpha_1) ** 2 / (2 * e * b * den(a)),
              -alpha_1, alpha_2)[0]
    return kb, ks, ka


def test_beam_integrals_reproduce_tian_closed_forms(case):
    """Our numerical beam integrals equal the published closed forms of Tian (2004), reprinted as
    eqs. (5)–(7) of Chaari, Fakhfakh & Haddar, Eur. J. Mech. A/Solids 28 (2009), when the tooth is
    built on the base circle (root_correction='none')."""
    t = tooth_model(case.gearset, "planet")
    alpha_2 = t.half_angle(t.base_radius_m)[()]
    r = np.array([36.0e-3, 37.0e-3, 37.9e-3])
    c = tooth_compliance(t, r, 207e9, 0.3, 0.03, root_correction="none")
    for i, rk in enumerate(r):
        alpha_1 = math.tan(math.acos(t.base_radius_m / rk)) - alpha_2  # Tian: α1 + α2 = tan α_K
        assert c.load_angle_rad[i] == pytest.approx(alpha_1, rel=1e-12)
        kb, ks, ka = _tian_closed_form(alpha_1, alpha_2, 207e9, 0.3, 0.03)
        assert c.bending[i] == pytest.approx(kb, rel=1e-6, abs=0)
        assert c.shear[i] == pytest.approx(ks, rel=1e-6, abs=0)
        assert c.axial[i] == pytest.approx(ka, rel=1e-6, abs=0)


def test_sainsot_fillet_term(case):
    """Sainsot, Velex & Duverger (2004) eq. 7 with their Table 1 coefficients (transcription checked
    against the independent one in petrobras/ross, gear_mesh_TVMS.py). Reference sun: h_f = 21.5/10,
    θ_f = 0.12554 rad → L* = 6.8840, M* = 1.2038, P* = 2.7958, Q* = 0.46735 (regression values)."""
    t = tooth_model(case.gearset, "sun")
    p = sainsot_polynomials(t.root_radius_m / t.body_radius_m, t.theta_root)
    for k, v in {"L": 6.8840, "M": 1.2038, "P": 2.7958, "Q": 0.46735}.items():
        assert p[k] == pytest.approx(v, rel=1e-4)
    # the fillet-foundation term is a large part of the tooth compliance (Sainsot et al. 2004 show
    # it comparable to the bending term): between 30 % and 70 % of the sun tooth's total at the pitch point
    c = tooth_compliance(t, np.array([0.024]), 207e9, 0.3, 0.03)
    assert 0.3 < c.fillet[0] / c.total[0] < 0.7
    # the body is clamped at the bore (rigid shaft): a deeper elastic body (smaller bore, larger
    # h_f = r_f/r_int) deflects more — P* grows with h_f in Table 1
    c_small_bore = fillet_compliance_at(t, 0.005)
    assert c_small_bore > c.fillet[0]


def fillet_compliance_at(t, bore):
    from dataclasses import replace
    return tooth_compliance(replace(t, body_radius_m=bore), np.array([0.024]), 207e9, 0.3, 0.03).fillet[0]


def test_mesh_cycle_wave_follows_contact_ratio(case, materials):
    """Single/double contact wave: double contact for a fraction ε_α − 1 of the cycle; the jump at
    phase ε_α − 1; Fourier series reproduces the mean; k_double/k_single ≈ 1.7 (SP)."""
    cyc = mesh_stiffness_cycle(case.gearset, "sun_planet", materials, n_phase=1000)
    eps = cyc.contact_ratio
    assert cyc.double_fraction == pytest.approx(eps - 1)
    frac_high = np.mean(cyc.stiffness_n_per_m > 0.5 * (cyc.single_n_per_m + cyc.double_n_per_m))
    assert frac_high == pytest.approx(eps - 1, abs=2e-3)
    assert 1.4 < cyc.double_n_per_m / cyc.single_n_per_m < 2.0
    # mean = (ε−1) k_double + (2−ε) k_single
    assert cyc.mean_n_per_m == pytest.approx((eps - 1) * cyc.double_n_per_m + (2 - eps) * cyc.single_n_per_m, rel=1e-9)
    assert np.mean(cyc.stiffness_n_per_m) == pytest.approx(cyc.mean_n_per_m, rel=2e-3)
    # ISO's c_γα/c' = 0.75 ε + 0.25 is the same contact-ratio weighting with k_double = 2 k_single·(7/8)…
    # here we only check that the PE ratio of mean to single-pair stiffness lies near it (±15 %)
    assert cyc.mean_n_per_m / cyc.single_n_per_m == pytest.approx(0.75 * eps + 0.25, rel=0.15)


def test_mesh_cycle_fourier_coefficients_match_a_discrete_transform_of_the_wave(case, materials):
    """The cycle's Fourier coefficients (Gauss–Legendre on the smooth pieces) against a plain
    discrete transform of the same wave sampled at 20 000 phases: a_h = (2/N) Σ k_n cos 2πhφ_n,
    b_h likewise with sin. For a wave with jumps the left-point sum errs by about the jump / N
    per coefficient (the jump is k_double − k_single ≈ 0.7 k_single here): tolerance 2 (k_double −
    k_single)/N, about 2e-4 of the largest coefficient."""
    n = 20000
    cyc = mesh_stiffness_cycle(case.gearset, "sun_planet", materials, n_phase=n, harmonics=6)
    phi, k = cyc.phase, cyc.stiffness_n_per_m
    h = np.arange(1, 7)[:, None]
    a = 2.0 / n * np.sum(k * np.cos(2 * np.pi * h * phi), axis=1)
    b = 2.0 / n * np.sum(k * np.sin(2 * np.pi * h * phi), axis=1)
    tol = 2 * (cyc.double_n_per_m - cyc.single_n_per_m) / n
    np.testing.assert_allclose(cyc.cosine_n_per_m, a, rtol=0, atol=tol)
    np.testing.assert_allclose(cyc.sine_n_per_m, b, rtol=0, atol=tol)
    assert np.max(np.abs(a)) > 1e3 * tol  # the coefficients are far above the tolerance


def test_hot_modulus_softens_and_coupling_lowers_stiffness(case, materials):
    cold = mesh_stiffness_cycle(case.gearset, "sun_planet", materials)
    hot = mesh_stiffness_cycle(case.gearset, "sun_planet", materials,
                               temperature_k={"sun": 393.15, "planet": 393.15})
    # E(T) = E0(1 − 3e-4·100) → k scales by 0.97 exactly (all terms ∝ E)
    assert hot.mean_n_per_m == pytest.approx(0.97 * cold.mean_n_per_m, rel=1e-9)
    dt = {"sun": 60.0, "planet": 40.0, "ring": 20.0}
    cm = coupled_mesh_stiffness(case.gearset, "sun_planet", materials, dt, 100.0)
    assert cm.coupled_mean_n_per_m < cm.mesh_mean_n_per_m
    assert np.all(cm.coupled_n_per_m <= cm.mesh_stiffness_n_per_m)
    # hotter sun and planet than ring: SP flanks grow toward each other, the backlash closes
    assert np.all(cm.thermal_displacement_m > 0)
    assert cm.hot_half_backlash_m < cm.nominal_half_backlash_m


def test_sainsot_domain_is_checked():
    import warnings

    from planetherm.analytic.tooth_compliance import (SainsotRangeWarning, fillet_foundation_compliance,
                                                      sainsot_in_range)

    # Sainsot, Velex & Duverger (2004): fit over 1.4 <= h_f <= 7, 0.01 <= θ_f <= 0.12 rad
    assert sainsot_in_range(2.39, 0.084) and not sainsot_in_range(2.15, 0.1255)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        fillet_foundation_compliance(0.3, 2e-3, 4e-3, 2.15, 0.1255, 2e11, 0.03)
    assert any(issubclass(x.category, SainsotRangeWarning) for x in w)
