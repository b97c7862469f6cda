"""Thermal transmission error, the held ring and the reference state (docs/model.md §8)."""
import numpy as np
import pytest

from planetherm import analytic as an
from planetherm.geometry import gear_radii, mesh_geometry

GEARS = ("sun", "planet", "ring")


@pytest.mark.parametrize("mesh", ["sun_planet", "planet_ring"])
def test_equal_uniform_rise_everywhere_gives_no_te_and_j_alpha_dt(case, materials, mesh):
    # every body, the carrier and the housing 40 K above assembly: a homothety of the whole set.
    # Closed forms (model.md §8): Δj = j α ΔT; every pair's approach e_j = ε(ρ1 ± ρ2) ∓ ε a' sin α_w = 0
    dt = 40.0
    alpha = materials["sun"].thermal_expansion_per_k
    held = dict(ring_boundary="outer_fixed", housing_delta_t_k=dt, housing_expansion_per_k=alpha,
                carrier_delta_t_k=dt, carrier_expansion_per_k=alpha)
    uniform = {g: dt for g in GEARS}
    bl = an.backlash_change(case.gearset, mesh, materials, uniform, **held)
    assert np.allclose(bl.exact_m, bl.nominal_m * alpha * dt, rtol=1e-9, atol=0)
    te = an.thermal_transmission_error(case.gearset, mesh, materials, uniform, 100.0, **held)
    # round-off only: below 1e-6 of the base-pitch growth ε p_b (2.7e-9 m; measured ~5e-18 m)
    growth = alpha * dt * mesh_geometry(case.gearset, mesh).base_pitch_m
    assert np.max(np.abs(te.transmission_error_m)) < 1e-6 * growth
    assert not te.separated.any()


@pytest.mark.parametrize("mesh, hot", [("sun_planet", "sun"), ("planet_ring", "planet")])
def test_uniform_gear_1_against_cold_gear_2_te_is_the_pitch_mismatch_sawtooth(case, materials, mesh, hot):
    # Gear 1 homothetic by ε = α ΔT, gear 2 and carrier cold: each pair's approach is e_j = ε s_j
    # (δ_n = ερ, model.md §7), so successive pairs differ by the base-pitch mismatch Δp_b = ε p_b.
    # Equal shares, every pair loaded: with n pairs in contact e_T = ε(s_A + (φ + (n−1)/2) p_b);
    # peak-to-peak Δp_b · max(f, 1 − f), f = frac(ε_α) (derived in analytic/transmission_error.py).
    # Sampling φ on n points misses each extremum by at most one step of the ramp, Δp_b/n:
    # tolerance 2Δp_b/n.
    dt, n = 1.0, 4000
    g = mesh_geometry(case.gearset, mesh)
    dp = materials[hot].thermal_expansion_per_k * dt * g.base_pitch_m
    delta_t = {"sun": 0.0, "planet": 0.0, "ring": 0.0, hot: dt}
    te = an.thermal_transmission_error(case.gearset, mesh, materials, delta_t, 100.0, load_sharing="equal", n_phase=n)
    f = g.contact_ratio % 1.0
    assert te.peak_to_peak_m == pytest.approx(dp * max(f, 1 - f), abs=2 * dp / n)
    assert te.base_pitch_mismatch_m == pytest.approx(dp, rel=1e-9, abs=0)
    # with the potential-energy pair stiffness the load sharing is weighted, the mismatch the same
    te_k = an.thermal_transmission_error(case.gearset, mesh, materials, delta_t, 100.0)
    assert te_k.base_pitch_mismatch_m == pytest.approx(dp, rel=1e-9, abs=0)
    assert 0 < te_k.peak_to_peak_m < dp


def test_base_pitch_mismatch_is_taken_across_the_pitch_point(case, materials):
    """The mismatch felt by successive pairs is e(s_C + p_b/2) − e(s_C − p_b/2), the two positions
    one base pitch apart centred on the pitch point C (as documented). With a rise that varies
    over the sun's radius (60 K at its root circle to 20 K at its tip: a hot tooth root), e(s) is
    not linear in s, so this pair of positions differs from any other: one base pitch from the
    start of contact A gives another value (checked below: the test tells them apart).
    e(s) is the thermal flank approach of analytic.coupling, checked against closed forms in
    tests/analytic/test_coupling.py; here only the positions are under test."""
    mesh = "sun_planet"
    g = mesh_geometry(case.gearset, mesh)
    r = gear_radii(case.gearset, "sun")
    dt_sun = lambda radius: 60.0 - 40.0 * (np.asarray(radius) - r.root_m) / (r.tip_m - r.root_m)  # noqa: E731
    delta_t = {"sun": dt_sun, "planet": 0.0, "ring": 0.0}
    te = an.thermal_transmission_error(case.gearset, mesh, materials, delta_t, 100.0)
    p_b = g.base_pitch_m
    e = an.thermal_displacement(case.gearset, mesh, materials, delta_t,
                                np.array([g.s_c_m - 0.5 * p_b, g.s_c_m + 0.5 * p_b, g.s_a_m, g.s_a_m + p_b]))
    assert te.base_pitch_mismatch_m == pytest.approx(e[1] - e[0], rel=1e-12)
    # from A instead: 2 % off (measured), far beyond the 1e-12 above
    assert abs((e[3] - e[2]) - (e[1] - e[0])) > 1e-3 * abs(e[1] - e[0])


@pytest.mark.parametrize("mesh, hot", [("sun_planet", "sun"), ("planet_ring", "planet")])
def test_pitch_mismatch_sawtooth_fourier_coefficients(case, materials, mesh, hot):
    """Fourier coefficients of the sawtooth above, by hand. With f = frac(ε_α) (1 < ε_α < 2), equal
    shares: e_T(φ) = ε s_A + Δp_b φ + (Δp_b/2)·[φ ≤ f]. Integrating over one cycle,
    b_h = 2∫e_T sin 2πhφ dφ = −Δp_b (1 + cos 2πhf)/(2πh), a_h = 2∫e_T cos 2πhφ dφ = Δp_b sin 2πhf/(2πh).
    The piecewise-linear wave is integrated exactly by the Gauss–Legendre pieces split at f, so
    the only deviation is e_j = ε s_j to O(ε) relative (ε = α·1 K ≈ 1e-5; measured ≤ 2e-10 of each coefficient):
    tolerance 1e-9 Δp_b, as for the mismatch above."""
    g = mesh_geometry(case.gearset, mesh)
    assert 1.0 < g.contact_ratio < 2.0
    dp = materials[hot].thermal_expansion_per_k * 1.0 * g.base_pitch_m
    delta_t = {"sun": 0.0, "planet": 0.0, "ring": 0.0, hot: 1.0}
    te = an.thermal_transmission_error(case.gearset, mesh, materials, delta_t, 100.0, load_sharing="equal",
                                       n_phase=8, harmonics=5)
    f, h = g.contact_ratio % 1.0, np.arange(1, 6)
    np.testing.assert_allclose(te.sine_m, -dp * (1 + np.cos(2 * np.pi * h * f)) / (2 * np.pi * h), rtol=0, atol=1e-9 * dp)
    np.testing.assert_allclose(te.cosine_m, dp * np.sin(2 * np.pi * h * f) / (2 * np.pi * h), rtol=0, atol=1e-9 * dp)

def test_backlash_uses_the_driven_gears_own_base_pitch(case, materials):
    # Sun ΔT = 50 K hotter than a cold planet, no carrier growth. With the planet's own (cold)
    # base pitch the linearised increment of model.md §8 reduces to Δj = −Δs_b1 − 2 α_w Δr_b1
    # = −ε (s_b1 + 2 α_w r_b1), s_b1 = r_b1 (s/r + 2 inv α) at any radius r (ISO 21771); an averaged
    # pitch would add Δp_b/2 = ε p_b/2 (≈ +1.7 µm here).
    from planetherm.geometry import gear_radii, tooth_thickness

    gs, dt = case.gearset, 50.0
    eps = materials["sun"].thermal_expansion_per_k * dt
    g = mesh_geometry(gs, "sun_planet")
    rad = gear_radii(gs, "sun")
    r, rb = rad.pitch_m, rad.base_m
    alpha_r = np.arccos(rb / r)
    s_b1 = rb * (float(tooth_thickness(gs, "sun", r)) / r + 2 * (np.tan(alpha_r) - alpha_r))
    expect = -eps * (s_b1 + 2 * g.operating_pressure_angle_rad * rb)
    bl = an.backlash_change(gs, "sun_planet", materials, {"sun": dt, "planet": 0.0, "ring": 0.0}, n=5)
    assert np.allclose(bl.linearised_m, expect, rtol=1e-6, atol=0)
    assert np.allclose(bl.exact_m, expect, rtol=5 * eps, atol=0)  # exact vs linearised: O(ε) relative


def test_static_load_sharing_separates_a_pair_whose_mismatch_exceeds_its_share():
    # two pairs k = 1, approaches 0 and -3 (a 3-unit gap on pair 2), F = 2: pair 2 stays open
    # (x = 2 from pair 1 alone, x + e_2 = -1 < 0); with F = 5 both carry load: x = (5 + 3)/2 = 4
    k = np.array([[1.0, 1.0], [1.0, 1.0]])
    e = np.array([[0.0, 0.0], [-3.0, -3.0]])
    assert np.allclose(an.static_load_sharing(k, e, np.array([2.0, 5.0])), [2.0, 4.0])


def test_annulus_with_outer_wall_moved_by_the_housing():
    # uniform ΔT of rim and housing (same α): u = α ΔT r, i.e. no stress (model.md §6 limiting case)
    r = np.linspace(0.09, 0.11, 7)
    u = an.annulus_radial_displacement(r, 30.0, 0.09, 0.11, 1.15e-5, 0.3, "outer_fixed",
                                       outer_displacement_m=1.15e-5 * 30.0 * 0.11)
    assert np.allclose(u, 1.15e-5 * 30.0 * r, rtol=1e-12, atol=0)
    # cold housing (u(b) = 0): the toothed inner radius shrinks (model.md §6)
    u0 = an.annulus_radial_displacement(r, 30.0, 0.09, 0.11, 1.15e-5, 0.3, "outer_fixed")
    assert u0[0] < 0 and u0[-1] == pytest.approx(0.0, abs=1e-15)


def test_planet_ring_backlash_sign_follows_the_ring_boundary(case, materials):
    # ring 20 K above a housing at the assembly temperature: the held ring's teeth move inward
    # (closing the planet–ring backlash), the free ring's outward (opening it): the free-ring model
    # gives the opposite sign of Δj_PR
    dt = {"sun": 0.0, "planet": 0.0, "ring": 20.0}
    held = an.backlash_change(case.gearset, "planet_ring", materials, dt, ring_boundary="outer_fixed")
    free = an.backlash_change(case.gearset, "planet_ring", materials, dt, ring_boundary="free")
    assert np.all(held.exact_m < 0) and np.all(free.exact_m > 0)
