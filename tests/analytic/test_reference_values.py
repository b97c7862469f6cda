"""Hand-worked values for analytic formulas that the sampled mutation campaign (docs/testing.md)
found unchecked: Péclet number, Maxwell mist conductivity, the parallel root correction, the hot
half backlash, the transmission-error mean and the input checks; from the seed-17 sample the
slide-to-roll ratio, Dorfman's disc coefficient for m ≠ 2, the default mist, the load sharing of
many pairs and at an integer contact ratio, the flux span and the stiffness load share. Each
reference is computed here from the published formula, not from the code under test.
"""
import math

import numpy as np
import pytest

from planetherm import analytic as an
from planetherm.analytic import convection
from planetherm.analytic.iso6336 import basic_rack_factor
from planetherm.analytic.tooth_compliance import tooth_compliance, tooth_model
from planetherm.errors import InputError


def test_peclet_number_by_hand():
    # Pe = u a/(2κ), a the Hertzian half-width (Blok 1937; Jaeger 1942, the moving band source's
    # L = V l/(2κ) with l the half-width): 12 m/s, 0.2 mm, steel κ = 1.25e-5 m²/s → 96
    assert float(an.peclet_number(12.0, 2.0e-4, 1.25e-5)) == pytest.approx(12.0 * 2.0e-4 / (2 * 1.25e-5), rel=1e-14)
    assert float(an.peclet_number(12.0, 2.0e-4, 1.25e-5)) == pytest.approx(96.0, rel=1e-14)


def _fluid(k, rho=1.0, mu=1e-5, cp=1000.0):
    return convection.FluidProperties("x", 350.0, rho, mu, cp, k)


def test_dilute_mist_conductivity_is_maxwells():
    # Maxwell (1873) / Maxwell–Eucken for dispersed spheres (oil, k_o) in a continuous phase (air,
    # k_a): k = k_a [k_o + 2k_a + 2φ(k_o − k_a)] / [k_o + 2k_a − φ(k_o − k_a)]. Written in this
    # form (not the code's), its limits are exact: φ = 0 → k_a, φ = 1 → k_o.
    ko, ka = 0.13, 0.03
    oil, air = _fluid(ko, rho=850.0, mu=0.01, cp=2000.0), _fluid(ka, rho=1.0, mu=2e-5, cp=1007.0)
    for phi in (0.0, 0.05, 0.3, 1.0):
        k_ref = ka * (ko + 2 * ka + 2 * phi * (ko - ka)) / (ko + 2 * ka - phi * (ko - ka))
        mist = convection.mist_properties(oil, air, phi, rule="dilute")
        assert mist.conductivity_w_per_m_k == pytest.approx(k_ref, rel=1e-13), phi
        # Einstein (1906) suspension viscosity μ = μ_a (1 + 2.5 φ)
        assert mist.dynamic_viscosity_pa_s == pytest.approx(2e-5 * (1 + 2.5 * phi), rel=1e-13)
    # φ = 0.05 by hand: 0.03 × (0.19 + 0.01)/(0.19 − 0.005) = 0.0324324…
    assert convection.mist_properties(oil, air, 0.05, rule="dilute").conductivity_w_per_m_k == pytest.approx(
        0.03 * 0.2 / 0.185, rel=1e-13)


def test_constant_friction_coefficient_is_a_coefficient():
    # a friction coefficient of lubricated steel gears is 0.02–0.1; above 1 it is a unit mistake
    assert float(an.friction_coefficient("constant", constant=0.06)) == 0.06
    for bad in (1.5, -0.01):
        with pytest.raises(InputError):
            an.friction_coefficient("constant", constant=bad)


@pytest.mark.parametrize("check", [an._common.positive, an._common.nonnegative])
def test_input_error_names_the_offending_entry(check):
    # an engineer must see which value was wrong, not a valid neighbour of it
    with pytest.raises(InputError) as err:
        check("gearset.face_width_m", np.array([0.03, -0.02, 0.04]))
    assert err.value.value == -0.02


def test_parallel_root_correction_adds_a_uniform_beam_segment(case):
    """'parallel': between the root and base circles the tooth continues with the base-circle
    thickness 2h_b (Ma, Song, Luo, Zhang & Wen 2015, Eng. Fail. Anal. 48: constant-section
    segment). For a uniform Timoshenko cantilever segment x ∈ [r_f, r_b] the potential-energy
    integrals are polynomial and done here by hand: with u = x_K − x,
    1/k_b = 12/(E (2h_b)³ b) ∫(u cos α₁ − h_K sin α₁)² du, 1/k_s = 1.2 cos²α₁ L/(G 2h_b b),
    1/k_a = sin²α₁ L/(E 2h_b b), L = r_b − r_f; they add to the uncorrected compliances."""
    t = tooth_model(case.gearset, "sun")
    rb, rf = t.base_radius_m, t.root_radius_m
    assert rf < rb   # z = 24, 20°: the root circle is below the base circle
    e, nu, b = 207e9, 0.3, 0.03
    g = e / (2 * (1 + nu))
    r_k = np.array([23.0e-3, 24.0e-3, 25.5e-3])
    none = tooth_compliance(t, r_k, e, nu, b, root_correction="none")
    par = tooth_compliance(t, r_k, e, nu, b, root_correction="parallel")
    th_k = t.half_angle(r_k)
    x_k, h_k = r_k * np.cos(th_k), r_k * np.sin(th_k)
    a1 = none.load_angle_rad
    h_b = rb * math.sin(float(t.half_angle(rb)))
    c, s = np.cos(a1), np.sin(a1)
    u1, u2 = x_k - rb, x_k - rf

    def prim(u):
        return (u * c - h_k * s) ** 3 / (3 * c)

    kb = 12 / (e * (2 * h_b) ** 3 * b) * (prim(u2) - prim(u1))
    ks = 1.2 * c ** 2 * (rb - rf) / (g * 2 * h_b * b)
    ka = s ** 2 * (rb - rf) / (e * 2 * h_b * b)
    # Gauss–Legendre (48 nodes) integrates these polynomials exactly: round-off tolerance
    np.testing.assert_allclose(par.bending - none.bending, kb, rtol=1e-9)
    np.testing.assert_allclose(par.shear - none.shear, ks, rtol=1e-9)
    np.testing.assert_allclose(par.axial - none.axial, ka, rtol=1e-9)
    np.testing.assert_allclose(par.fillet, none.fillet, rtol=1e-15)


@pytest.mark.parametrize("mesh", ["sun_planet", "planet_ring"])
def test_hot_half_backlash_of_a_homothety(case, materials, mesh):
    """Every gear and the carrier ΔT warmer with one α: the set is a homothety, so every length
    grows by (1 + αΔT), the circumferential backlash at the pitch point included:
    j_hot/2 = (j/2)(1 + αΔT). The exact backlash change differs from this linear growth by
    O((αΔT)²) = 2e-7 relative: tolerance 1e-6."""
    dt = 40.0
    alpha = materials["sun"].thermal_expansion_per_k
    assert all(m.thermal_expansion_per_k == alpha for m in materials.values())
    c = an.coupled_mesh_stiffness(case.gearset, mesh, materials, {"sun": dt, "planet": dt, "ring": dt}, 100.0,
                                  n_phase=16, carrier_delta_t_k=dt, carrier_expansion_per_k=alpha)
    assert c.nominal_half_backlash_m > 0
    assert c.hot_half_backlash_m == pytest.approx(c.nominal_half_backlash_m * (1 + alpha * dt), rel=1e-6)


@pytest.mark.parametrize("harmonics", [1, 3, 20])
def test_transmission_error_mean_is_the_cycle_average(case, materials, harmonics):
    """The 0th Fourier coefficient is the plain average of e_T over a mesh period, whatever the
    number of harmonics kept. Reference: the trapezoid rule on the sampled cycle, whose error on
    a piecewise-smooth periodic function is at most (largest jump)·Δφ·(number of jumps)/2 ≤
    2 max|e_T| /n (two pair switches per cycle)."""
    dt = {"sun": 50.0, "planet": 35.0, "ring": 10.0}
    n = 4000
    te = an.thermal_transmission_error(case.gearset, "sun_planet", materials, dt, 100.0, n_phase=n,
                                       harmonics=harmonics)
    e = np.asarray(te.transmission_error_m)
    trapezoid = float(np.mean(e))   # periodic trapezoid = mean of equispaced samples
    bound = 2 * float(np.max(np.abs(e))) / n * 2
    assert abs(te.mean_m - trapezoid) <= bound, (te.mean_m, trapezoid, bound)
    assert abs(te.mean_m) > 10 * bound   # not a vacuous comparison


def test_fourier_series_evaluation_by_hand():
    # e(φ) = a0 + Σ_h a_h cos 2πhφ + b_h sin 2πhφ with a = (0.5, 2), b = (3, −1) at φ = 1/8:
    # 1 + 0.5·√2/2 + 3·√2/2 + 2·0 − 1·1 = 3.5·√2/2 (cos π/2 = 0, sin π/2 = 1)
    te = an.ThermalTransmissionError("sun_planet", np.zeros(1), np.zeros(1), np.zeros((1, 1)), np.zeros((1, 1), bool),
                                     1.0, np.array([0.5, 2.0]), np.array([3.0, -1.0]), 0.0, 1.0)
    assert float(te.evaluate(0.125)) == pytest.approx(3.5 * math.sqrt(2) / 2, rel=1e-14)
    assert float(te.evaluate(0.125, harmonics=1)) == pytest.approx(1 + 3.5 * math.sqrt(2) / 2, rel=1e-14)
    km = an.MeshStiffnessCycle("sun_planet", np.zeros(1), np.zeros(1), 1.0, np.array([0.5, 2.0]),
                               np.array([3.0, -1.0]), 1.0, 1.0, 0.5, 1.5)
    assert float(km.evaluate(0.125)) == pytest.approx(3.5 * math.sqrt(2) / 2, rel=1e-14)


def test_basic_rack_factor_default_is_the_iso_standard_rack():
    """ISO 6336-1 eq. 104, C_B = [1 + 0.5(1.2 − h_fP/m_n)][1 − 0.02(20° − α_Pn)]; the default is
    the ISO 53 standard basic rack h_fP/m_n = 1.25, α_Pn = 20°: by hand 1 + 0.5(−0.05) = 0.975."""
    assert basic_rack_factor() == pytest.approx(0.975, rel=1e-15)
    # h_fP/m_n = 1.4, α_Pn = 25°: (1 − 0.1)(1 + 0.1) = 0.99
    assert basic_rack_factor(1.4, math.radians(25.0)) == pytest.approx(0.99, rel=1e-14)


def test_iso_single_stiffness_just_below_100_n_per_mm_is_reduced():
    """ISO 6336-1 eq. 100: for F_t K_A/b < 100 N/mm, c' = c'_th C_M C_R C_B (F_t K_A/b / 100)^0.25.
    By hand for z = 24/36, x = 0: q' = 0.04723 + 0.15551/24 + 0.25791/36 (Table 9), C_M = 0.8,
    C_R = 1, C_B = 0.975; at 99.5 N/mm the factor is 0.995^0.25; at 100 N/mm it is 1."""
    c_full = 0.8 * 0.975 / (0.04723 + 0.15551 / 24 + 0.25791 / 36)
    below = an.iso_mesh_stiffness(24, 36, 1.65, 0.03, line_load_n_per_mm=99.5)
    assert below.single == pytest.approx(c_full * 0.995 ** 0.25, rel=1e-12)
    assert below.mesh == pytest.approx(c_full * 0.995 ** 0.25 * (0.75 * 1.65 + 0.25), rel=1e-12)
    at = an.iso_mesh_stiffness(24, 36, 1.65, 0.03, line_load_n_per_mm=100.0)
    assert at.single == pytest.approx(c_full, rel=1e-12)


def test_positive_refuses_zero():
    """positive(): every entry must be > 0; zero is refused with the field named (a zero number
    of teeth would otherwise divide by zero in ISO 6336-1 Table 9 instead of an InputError)."""
    for zero in (0.0, np.array([0.03, 0.0])):
        with pytest.raises(InputError) as err:
            an._common.positive("gearset.face_width_m", zero)
        assert err.value.value == 0.0
    with pytest.raises(InputError, match="z_1"):
        an.theoretical_single_stiffness(0, 36)
    # nonnegative() accepts the same zero
    assert float(an._common.nonnegative("x", 0.0)) == 0.0


def test_slide_to_roll_ratio_by_hand():
    """SRR = 2 v_s/v_Σ (model.md §1). u_1 = 10 rad/s · 10 mm = 0.1 m/s, u_2 = 5 rad/s · 30 mm =
    0.15 m/s: v_s = 0.05, v_Σ = 0.25, SRR = 0.4; with no rolling at all (ρ = 0) it is 0."""
    v = an.contact_speeds([0.0, 1.0], 10.0, -5.0, [0.01, 0.0], [0.03, 0.0])
    np.testing.assert_allclose(v.sum, [0.25, 0.0], rtol=1e-14, atol=0)
    np.testing.assert_allclose(v.slide_to_roll, [0.4, 0.0], rtol=1e-14, atol=0)


def test_laminar_disc_htc_with_an_isothermal_wall_is_dorfmans():
    """Dorfman (1963), free rotating disc, wall excess ∝ r^m: h = 0.308 k (m + 2)^0.5 Pr^0.5 (ω/ν)^0.5.
    For an isothermal wall (m = 0) by hand: k = 0.03, Pr = 2e-5·1000/0.03 = 2/3, ν = 2e-5 m²/s,
    ω = 100 rad/s: h = 0.308 · 0.03 · √2 · √(2/3) · √(5e6). The default m = 2 gives √4."""
    f = _fluid(0.03, rho=1.0, mu=2e-5, cp=1000.0)
    h0 = 0.308 * 0.03 * math.sqrt(2.0) * math.sqrt(2.0 / 3.0) * math.sqrt(100.0 / 2e-5)
    assert an.disc_htc_laminar(100.0, f, wall_exponent=0.0) == pytest.approx(h0, rel=1e-13)
    assert an.disc_htc_laminar(100.0, f, wall_exponent=1.0) == pytest.approx(h0 * math.sqrt(1.5), rel=1e-13)
    assert an.disc_htc_laminar(100.0, f) == pytest.approx(h0 * math.sqrt(2.0), rel=1e-13)


def test_default_mist_is_an_oil_air_mixture(case):
    """fluid_properties('mist') without a fraction is a mist by the volume rule (model.md §4):
    ρ = φρ_o + (1−φ)ρ_a, μ and k volume-weighted, ρc_p volume-weighted, for one φ with 0 < φ < 1
    (read back from ρ)."""
    t = 350.0
    oil, air = an.oil_properties(case.lubricant, t), an.air_properties(t)
    mist = an.fluid_properties("mist", t, case.lubricant)
    phi = (mist.density_kg_per_m3 - air.density_kg_per_m3) / (oil.density_kg_per_m3 - air.density_kg_per_m3)
    assert 0.0 < phi < 1.0
    assert mist.dynamic_viscosity_pa_s == pytest.approx(
        phi * oil.dynamic_viscosity_pa_s + (1 - phi) * air.dynamic_viscosity_pa_s, rel=1e-12)
    assert mist.conductivity_w_per_m_k == pytest.approx(
        phi * oil.conductivity_w_per_m_k + (1 - phi) * air.conductivity_w_per_m_k, rel=1e-12)
    assert mist.density_kg_per_m3 * mist.specific_heat_j_per_kg_k == pytest.approx(
        phi * oil.density_kg_per_m3 * oil.specific_heat_j_per_kg_k
        + (1 - phi) * air.density_kg_per_m3 * air.specific_heat_j_per_kg_k, rel=1e-12)


def test_static_load_sharing_of_many_pairs_by_hand():
    """Σ_j k_j max(x + e_j, 0) = F for any number of pairs: 300 unit springs (more than the 256
    small integers CPython keeps as single objects), e_j = −j d, all loaded:
    x = (F + d n(n − 1)/2)/n; F = n · 1 µm, d = 1 nm: x = 1 µm + 149.5 nm, and x + e_299 > 0."""
    n, d = 300, 1e-9
    k = np.ones((n, 1))
    e = -d * np.arange(n, dtype=float)[:, None]
    x = an.static_load_sharing(k, e, n * 1e-6)
    assert float(x[0]) == pytest.approx(1e-6 + 149.5e-9, rel=1e-12)


def test_te_at_an_integer_contact_ratio_counts_the_pair_leaving_at_e(case, materials, monkeypatch):
    """ε_α = 1 exactly (a stand-in geometry with s_E = s_A + p_b): at φ = 0 one pair enters at A
    while the other leaves at E, so two pairs are in contact; for φ > 0 only one. Sun 1 K hotter,
    planet and carrier cold, equal shares: e_j = ε s_j and with n pairs in contact
    e_T = ε(s_A + (φ + (n − 1)/2) p_b) (analytic/transmission_error.py): ε(s_A + p_b/2) at φ = 0
    and at φ = 1/2, ε(s_A + p_b/4) at φ = 1/4. As in the sawtooth tests, e_j = ε s_j holds to
    O(ε) relative (measured ≤ 1e-11 Δp_b): tolerance 1e-9 Δp_b, Δp_b = ε p_b (a missed pair
    would be off by Δp_b/2)."""
    import dataclasses
    import types

    from planetherm.analytic import transmission_error as te_mod
    from planetherm.geometry import mesh_geometry

    g = mesh_geometry(case.gearset, "sun_planet")
    pb = g.base_pitch_m
    g1 = dataclasses.replace(g, s_b_m=g.s_a_m, s_d_m=g.s_a_m + pb, s_e_m=g.s_a_m + pb, contact_ratio=1.0)
    monkeypatch.setattr(te_mod, "geometry", types.SimpleNamespace(mesh_geometry=lambda gs, mesh: g1))
    eps = materials["sun"].thermal_expansion_per_k * 1.0
    te = an.thermal_transmission_error(case.gearset, "sun_planet", materials, {"sun": 1.0, "planet": 0.0, "ring": 0.0},
                                       100.0, load_sharing="equal", n_phase=4, harmonics=1)
    expect = eps * (g.s_a_m + np.array([0.5, 0.25, 0.5, 0.75]) * pb)
    np.testing.assert_allclose(te.transmission_error_m, expect, rtol=0, atol=1e-9 * eps * pb)
    assert np.isfinite(te.pair_approach_m[1, 0]) and np.isnan(te.pair_approach_m[1, 1:]).all()


def test_flank_heat_flux_spans_the_active_profile_to_the_tip(case, materials):
    """The FE datum q̄(r) runs from the start of active profile to the tip (contact.py): for the
    sun and the planet on the sun–planet mesh radius_max_m is the tip radius r_a = m(z/2 + h_a*)
    (ISO 21771, x = 0): 26 mm and 38 mm. The samples stop 1e-9 p_b inside E (resp. A) and
    dr/ds = s/r < 1: tolerance 1e-9 p_b."""
    pb = math.pi * 2e-3 * math.cos(math.radians(20.0))
    q = an.flank_heat_fluxes(case.gearset, materials, case.lubricant, 300.0, 100.0, n_per_segment=4)
    assert q[("sun", "sun_planet")].radius_max_m == pytest.approx(2e-3 * (24 / 2 + 1.0), abs=1e-9 * pb)
    assert q[("planet", "sun_planet")].radius_max_m == pytest.approx(2e-3 * (36 / 2 + 1.0), abs=1e-9 * pb)


def test_stiffness_load_share_on_d_e_by_hand():
    """'stiffness' share X(s) = k(s)/(k(s) + k(s ∓ p_b)) (model.md §2). A = 0, B = 0.6, D = 1, E = 1.6
    (p_b = 1), k(s) = 2 + s: at s = 1.3 (D–E) the companion is at 0.3, X = 3.3/5.6; at s = 0.3
    (A–B) X = 2.3/5.6; the two shares of the same instant add to 1."""
    x = an.load_share([0.3, 0.8, 1.3], 0.0, 0.6, 1.0, 1.6, "stiffness", pair_stiffness=lambda s: 2.0 + np.asarray(s))
    np.testing.assert_allclose(x, [2.3 / 5.6, 1.0, 3.3 / 5.6], rtol=1e-14)
    assert x[0] + x[2] == pytest.approx(1.0, rel=1e-14)


def test_iso_single_stiffness_with_profile_shifts_by_hand():
    """ISO 6336-1:2006 Table 9 with both profile shifts non-zero (every term of q' counts):
    z1 = 24, z2 = 36, x1 = 0.3, x2 = −0.2; the coefficients typed in from the table."""
    c = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)
    z1, z2, x1, x2 = 24.0, 36.0, 0.3, -0.2
    q = (c[0] + c[1] / z1 + c[2] / z2 + c[3] * x1 + c[4] * x1 / z1 + c[5] * x2 + c[6] * x2 / z2
         + c[7] * x1 ** 2 + c[8] * x2 ** 2)
    assert an.theoretical_single_stiffness(z1, z2, x1, x2) == pytest.approx(1.0 / q, rel=1e-13)
    # the internal gear (z2 = ∞) drops the two 1/z2 terms
    q_int = c[0] + c[1] / z1 + c[3] * x1 + c[4] * x1 / z1 + c[5] * x2 + c[7] * x1 ** 2 + c[8] * x2 ** 2
    assert an.theoretical_single_stiffness(z1, math.inf, x1, x2) == pytest.approx(1.0 / q_int, rel=1e-13)


def test_local_heat_flux_is_gamma_mu_p_vs_by_hand():
    """Frictional heat flux in the contact q = γ μ p v_s (Blok 1937; model.md §3): μ = 0.05,
    p = 1.2 GPa, v_s = 2.5 m/s and the default γ = 0.95 give 0.95·0.05·1.2e9·2.5 = 1.425e8 W/m²;
    it is linear in each factor (array input: the product per point)."""
    assert an.local_heat_flux(0.05, 1.2e9, 2.5) == pytest.approx(1.425e8, rel=1e-15)
    assert an.local_heat_flux(0.05, 1.2e9, 2.5, conversion=1.0) == pytest.approx(1.5e8, rel=1e-15)
    q = an.local_heat_flux(np.array([0.04, 0.06]), np.array([8e8, 1.5e9]), np.array([1.0, 0.0]))
    np.testing.assert_allclose(q, [0.95 * 0.04 * 8e8 * 1.0, 0.0], rtol=1e-15)
