"""Input ranges (both sides of each stated boundary) and closed forms of the analytic models on the
paths the other analytic tests leave out: Walther/Vogel fits, Hertz constants, ISO 6336-1
stiffness, Dorfman disc and flank convection, oil–air mist limits, plane-strain annulus,
flash/contact temperature, friction dispatch, tooth compliance of the ring, geometry lookup."""
import dataclasses
import math
import types

import numpy as np
import pytest

from planetherm import analytic as an
from planetherm.analytic import convection, hertz, lubricant
from planetherm.analytic._common import geometry
from planetherm.errors import InputError

EPS = np.finfo(float).eps


# --------------------------------------------------------------------------- lubricant (ASTM D341, Vogel)
def test_walther_fit_needs_two_temperatures_and_a_falling_viscosity():
    """ASTM D341 §6: two distinct (T, ν) points with ν falling as T rises."""
    with pytest.raises(InputError, match="t_2_k"):
        an.walther_constants(68e-6, 313.15, 8.7e-6, 313.15)
    # rising viscosity, and the boundary: equal viscosities ((n1 − n2)(t2 − t1) = 0) are refused
    with pytest.raises(InputError, match="nu_2_m2_per_s"):
        an.walther_constants(8.7e-6, 313.15, 68e-6, 373.15)
    with pytest.raises(InputError, match="nu_2_m2_per_s"):
        an.walther_constants(68e-6, 313.15, 68e-6, 373.15)
    # points given hot first are the same line: the ISO VG 68 numbers of ASTM D341
    # (B = 3.62440, A = 9.30969, worked in test_lubricant_friction.py by hand)
    c = an.walther_constants(8.7e-6, 373.15, 68e-6, 313.15)
    assert c.b == pytest.approx(3.62440, rel=1e-5)
    assert c.a == pytest.approx(9.30969, rel=1e-6)


def test_vogel_fit_input_checks():
    """Vogel (1921) η = a exp(b/(T − c)): three points, η falling with T, and a curve that can
    pass through them. ln η linear in T at equal spacing (target ratio 1) is not a Vogel curve:
    (1/(t1−c) − 1/(t2−c))/(1/(t2−c) − 1/(t3−c)) = (t3 − c)/(t1 − c) > 1 for every c < t1."""
    with pytest.raises(InputError, match="points"):
        an.vogel_constants([(313.15, 0.059), (373.15, 0.0073)])
    with pytest.raises(InputError, match="points"):
        an.vogel_constants([(313.15, 0.059), (343.15, 0.059), (373.15, 0.0073)])
    with pytest.raises(InputError, match="points"):
        an.vogel_constants([(300.0, math.exp(-1)), (350.0, math.exp(-2)), (400.0, math.exp(-3))])


def test_vogel_viscosity_by_hand_and_the_pole():
    """η = a exp(b/(T − c)); defined for T > c only. a = 1e-4 Pa s, b = 900 K, c = 180 K at
    T = 330 K: b/(T − c) = 6, η = 1e-4 e^6 = 0.040342879 Pa s."""
    v = lubricant.VogelConstants(1e-4, 900.0, 180.0)
    assert float(an.vogel_viscosity(330.0, v)) == pytest.approx(1e-4 * math.exp(6.0), rel=1e-14)
    with pytest.raises(InputError, match="temperature_k"):
        an.vogel_viscosity(180.0, v)
    with pytest.raises(InputError, match="temperature_k"):
        an.vogel_viscosity([330.0, 170.0], v)
    assert float(an.vogel_viscosity(190.0, v)) == pytest.approx(1e-4 * math.exp(90.0), rel=1e-13)  # near the pole


# --------------------------------------------------------------------------- Hertz (Johnson 1985)
def test_effective_modulus_poisson_range_both_sides():
    """1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2 (Johnson eq. 4.22), 0 <= ν < 0.5."""
    with pytest.raises(InputError, match="nu_1"):
        an.effective_modulus(207e9, 0.5, 207e9, 0.3)
    with pytest.raises(InputError, match="nu_2"):
        an.effective_modulus(207e9, 0.3, 207e9, -0.01)
    # ν = 0 accepted: E* = E/2 for two equal ν = 0 bodies
    assert an.effective_modulus(200e9, 0.0, 200e9, 0.0) == pytest.approx(100e9, rel=1e-15)
    # just below 0.5: (1 − 0.4999²) = 0.75009999
    assert an.effective_modulus(1.0, 0.4999, 1.0, 0.0) == pytest.approx(1 / (0.75009999 + 1), rel=1e-13)


def test_internal_reduced_radius_needs_a_larger_concave_radius():
    """Internal mesh 1/R = 1/ρ1 − 1/ρ2 needs ρ2 > ρ1 (model.md §2): ρ1 = 10 mm, ρ2 = 40 mm →
    R = 40/3 mm; ρ2 = ρ1 (flat relative curvature) and ρ2 < ρ1 refused; external R = 8 mm."""
    assert float(hertz.reduced_radius(0.01, 0.04, internal=True)) == pytest.approx(0.04 / 3, rel=1e-14)
    assert float(hertz.reduced_radius(0.01, 0.04)) == pytest.approx(0.008, rel=1e-14)
    for rho2 in (0.01, 0.005):
        with pytest.raises(InputError, match="rho_2_m"):
            hertz.reduced_radius(0.01, rho2, internal=True)


def test_stiffness_load_sharing_needs_a_pair_stiffness():
    with pytest.raises(InputError, match="pair_stiffness"):
        an.load_share([0.3], 0.0, 0.6, 1.0, 1.6, "stiffness")


# --------------------------------------------------------------------------- ISO 6336-1
def test_iso_mesh_stiffness_ranges_and_si_single_stiffness():
    """ISO 6336-1 eqs. 100–104 by hand, z = 24/36, x = 0, b = 30 mm, ε_α = 1.6:
    q' = 0.04723 + 0.15551/24 + 0.25791/36 (Table 9); c' = (1/q') · 0.8 · 1 · C_B,
    C_B = 1 + 0.5(1.2 − 1.25) = 0.975; SI: c' · 1e9 N/m² · b."""
    q = 0.04723 + 0.15551 / 24 + 0.25791 / 36
    c = (1 / q) * 0.8 * 0.975
    s = an.iso_mesh_stiffness(24, 36, 1.6, 0.03)
    assert s.single == pytest.approx(c, rel=1e-13)
    assert s.single_n_per_m == pytest.approx(c * 1e9 * 0.03, rel=1e-13)
    assert s.mesh_n_per_m == pytest.approx(c * (0.75 * 1.6 + 0.25) * 1e9 * 0.03, rel=1e-13)
    # 1 <= ε_α < 3
    an.iso_mesh_stiffness(24, 36, 1.0, 0.03)
    for eps in (0.999, 3.0):
        with pytest.raises(InputError, match="contact_ratio"):
            an.iso_mesh_stiffness(24, 36, eps, 0.03)
    for z2 in (0.0, -36.0, float("nan")):
        with pytest.raises(InputError, match="z_2"):
            an.theoretical_single_stiffness(24, z2)


# --------------------------------------------------------------------------- convection (Dorfman 1963)
OIL = convection.FluidProperties("oil", 350.0, 850.0, 0.017, 2000.0, 0.13)
# ν = 0.017/850 = 2e-5 m²/s; Pr = 0.017·2000/0.13 = 261.538...


def test_end_face_regimes_by_hand():
    """model.md §4: laminar h = 0.308 k √(m+2) √Pr √(ω/ν) (radius independent), turbulent
    h = 0.0197 (m+2.6)^0.2 k Pr^0.6 (ω/ν)^0.8 r^0.6; ω = 0: no forced convection."""
    nu, pr, w = 2e-5, 0.017 * 2000 / 0.13, 100.0
    # r_c = √(Re_c ν/ω) = √(2.5e5 · 2e-5 / 100) = 0.2236 m: two radii inside, one beyond, so that
    # each forced regime differs from the local one somewhere
    r = np.array([0.02, 0.05, 0.3])
    lam = 0.308 * 0.13 * 2.0 * math.sqrt(pr) * math.sqrt(w / nu)
    np.testing.assert_allclose(convection.end_face_htc(w, r, OIL, "laminar"), [lam, lam, lam], rtol=1e-13)
    turb = 0.0197 * 4.6 ** 0.2 * 0.13 * pr ** 0.6 * (w / nu) ** 0.8 * r ** 0.6
    np.testing.assert_allclose(convection.end_face_htc(w, r, OIL, "turbulent"), turb, rtol=1e-13)
    np.testing.assert_allclose(convection.end_face_htc(w, r, OIL, "local"), [lam, lam, turb[2]], rtol=1e-13)
    assert abs(turb[2] / lam - 1) > 0.1 and abs(turb[0] / lam - 1) > 0.1  # the regimes are apart
    z = convection.end_face_htc(0.0, r, OIL)
    assert z.shape == r.shape and np.all(z == 0.0)


def test_flank_htc_speed_range_and_value():
    """h = 0.228 Re^0.731 Pr^(1/3) k/L, Re = uL/ν (Handschuh & Kicher 1996): u = 5 m/s, L = 0.03 m:
    Re = 7500; u = 0 gives 0; u < 0 refused."""
    pr = 0.017 * 2000 / 0.13
    h = 0.228 * 7500.0 ** 0.731 * pr ** (1 / 3) * 0.13 / 0.03
    np.testing.assert_allclose(convection.flank_htc([0.0, 5.0], 0.03, OIL), [0.0, h], rtol=1e-13)
    with pytest.raises(InputError, match="speed_m_per_s"):
        convection.flank_htc([5.0, -1e-9], 0.03, OIL)


def test_mist_fraction_range_and_its_pure_limits(case):
    """φ ∈ [0, 1] (model.md §4): φ = 0 is air, φ = 1 is oil (volume rule); outside refused."""
    t = 343.15
    oil, air = an.oil_properties(case.lubricant, t), an.air_properties(t)
    for phi in (-1e-6, 1.0 + 1e-6):
        with pytest.raises(InputError, match="oil_volume_fraction"):
            an.mist_properties(oil, air, phi)
    m0, m1 = an.mist_properties(oil, air, 0.0), an.mist_properties(oil, air, 1.0)
    for a, b in ((m0, air), (m1, oil)):
        assert a.density_kg_per_m3 == pytest.approx(b.density_kg_per_m3, rel=1e-15)
        assert a.dynamic_viscosity_pa_s == pytest.approx(b.dynamic_viscosity_pa_s, rel=1e-15)
        assert a.conductivity_w_per_m_k == pytest.approx(b.conductivity_w_per_m_k, rel=1e-15)
        assert a.specific_heat_j_per_kg_k == pytest.approx(b.specific_heat_j_per_kg_k, rel=1e-14)


def test_oil_and_mist_media_need_a_lubricant():
    for medium in ("oil", "mist"):
        with pytest.raises(InputError, match="lubricant"):
            an.fluid_properties(medium, 343.15)


# --------------------------------------------------------------------------- deformation (T&G §150)
def test_sampled_temperature_profile_checks():
    for bad in (([0.01, 0.02], [1.0]), ([0.02, 0.01], [1.0, 2.0]), ([0.01], [1.0]),
                ([0.01, 0.01], [1.0, 2.0])):
        with pytest.raises(InputError, match="delta_t"):
            an.temperature_profile(bad)
    f = an.temperature_profile(([0.01, 0.03], [10.0, 30.0]))  # linear between, constant beyond
    np.testing.assert_allclose(f([0.0, 0.02, 0.05]), [10.0, 20.0, 30.0], rtol=1e-15)


def test_annulus_inner_radius_range():
    """0 <= a < b: a = 0 (solid disc) accepted, a < 0 and a >= b refused."""
    u = an.annulus_radial_displacement(0.05, 10.0, 0.0, 0.05, 1e-5, 0.3)
    assert float(u) == pytest.approx(1e-5 * 10.0 * 0.05, rel=1e-13)  # uniform rise: u = αΔT r
    for a in (-1e-3, 0.05, 0.06):
        with pytest.raises(InputError, match="inner_radius_m"):
            an.annulus_radial_displacement(0.05, 10.0, a, 0.05, 1e-5, 0.3)


def test_plane_strain_solid_disc_with_a_parabolic_rise():
    """Free solid disc (a = 0), ΔT = c r² (Timoshenko & Goodier §150): I(r) = c r⁴/4,
    u = (1+ν)α c r³/4 + (1−ν)α c b² r/4; plane strain by ν' = ν/(1−ν), α' = (1+ν)α (T&G §150).
    ν = 0.3, α = 1.2e-5, c = 1e4 K/m², b = 0.05, r = 0.03. Gauss–Legendre (32 points) integrates
    the quartic exactly: rtol 1e-12."""
    nu, alpha, c, b, r = 0.3, 1.2e-5, 1e4, 0.05, 0.03

    def u(n, a):
        return (1 + n) * a * c * r ** 3 / 4 + (1 - n) * a * c * b ** 2 * r / 4

    dt = lambda x: c * np.asarray(x) ** 2  # noqa: E731
    stress = an.annulus_radial_displacement(r, dt, 0.0, b, alpha, nu, plane="stress")
    strain = an.annulus_radial_displacement(r, dt, 0.0, b, alpha, nu, plane="strain")
    assert float(stress) == pytest.approx(u(nu, alpha), rel=1e-12)
    assert float(strain) == pytest.approx(u(nu / (1 - nu), (1 + nu) * alpha), rel=1e-12)


# --------------------------------------------------------------------------- flash, heat, friction
def test_contact_temperature_is_bulk_plus_flash():
    """θ_c = θ_bulk + Δθ_fl (Blok 1937); bulk > 0 K, flash >= 0."""
    fl = an.FlashTemperature(np.array([0.0, 1.0]), np.array([0.0, 12.5]), np.zeros(2), np.zeros(2))
    np.testing.assert_allclose(fl.contact_temperature_k(350.0), [350.0, 362.5], rtol=1e-15)
    np.testing.assert_allclose(fl.contact_temperature_k(np.array([340.0, 360.0])), [340.0, 372.5], rtol=1e-15)
    with pytest.raises(InputError, match="bulk_temperature_k"):
        fl.contact_temperature_k(0.0)
    with pytest.raises(InputError, match="flash_temperature_k"):
        an.contact_temperature(350.0, -0.1)


def test_thermal_effusivity_by_hand():
    """B = √(λρc) (Blok 1937): steel 46 · 7850 · 470 = 169 717 000 → B = 13 027.55 W s^0.5/(m² K)."""
    assert an.thermal_effusivity(46.0, 7850.0, 470.0) == pytest.approx(math.sqrt(169_717_000.0), rel=1e-15)
    assert an.thermal_effusivity(46.0, 7850.0, 470.0) == pytest.approx(13027.55, rel=1e-6)
    with pytest.raises(InputError, match="density_kg_per_m3"):
        an.thermal_effusivity(46.0, 0.0, 470.0)


def test_friction_coefficient_dispatches_to_the_named_model():
    """Benedict & Kelley (1961): μ = 0.0127 log10(0.02966 w/(η v_s v_Σ²)) with w = 1e5 N/m,
    η = 0.02 Pa s, v_s = 2, v_Σ = 10: argument 0.02966e5/4 = 741.5, μ = 0.0127 · 2.870111 = 0.036450;
    ISO/TS 6336-20 hand value 0.04833 (test_lubricant_friction.py)."""
    bk = an.friction_coefficient("benedict_kelley", load_per_length_n_per_m=1e5, sliding_speed_m_per_s=2.0,
                                 sum_speed_m_per_s=10.0, dynamic_viscosity_pa_s=0.02)
    assert float(bk) == pytest.approx(0.0127 * math.log10(741.5), rel=1e-13)
    iso = an.friction_coefficient("iso_ts_6336_20", load_per_length_n_per_m=49.3e3, sum_speed_pitch_m_per_s=6.88,
                                  reduced_radius_pitch_m=4.925e-3, dynamic_viscosity_pa_s=0.017,
                                  roughness_ra_m=0.4e-6, pitch_diameter_1_m=0.048)
    assert float(iso) == pytest.approx(0.04833, rel=1e-3)


def test_a_constant_friction_coefficient_is_accepted_from_0_to_1_inclusive():
    """The documented range 0 <= μ <= 1 with both ends in it (μ = 1: dry steel on steel at its
    worst); a hair outside either end is refused, naming the field."""
    for mu in (0.0, 1.0):
        assert float(an.friction_coefficient("constant", constant=mu)) == mu
    for mu in (-1e-12, 1.0 + 1e-12):
        with pytest.raises(InputError, match="constant"):
            an.friction_coefficient("constant", constant=mu)


# --------------------------------------------------------------------------- backlash, stiffness cycle
def test_hot_backlash_is_nominal_plus_change():
    bc = an.BacklashChange("sun_planet", np.array([0.0, 1.0]), 60e-6, np.array([1e-6, -2e-6]),
                           np.zeros(2), 0.0)
    np.testing.assert_allclose(bc.hot_backlash_m, [61e-6, 58e-6], rtol=1e-15)


def test_stiffness_cycle_peak_to_peak_is_max_minus_min():
    from planetherm.analytic.stiffness import MeshStiffnessCycle

    cyc = MeshStiffnessCycle("sun_planet", np.array([0.0, 0.25, 0.5, 0.75]),
                             np.array([5e8, 8e8, 3e8, 4e8]), 5e8, np.zeros(1), np.zeros(1), 3e8, 8e8, 0.6, 1.6)
    assert cyc.peak_to_peak_n_per_m == pytest.approx(5e8, rel=1e-15)


# --------------------------------------------------------------------------- tooth compliance
def test_tooth_compliance_radius_range_and_rigid_ring_rim(case):
    """Radii below the base circle are refused; ring_foundation="none" is a rigid rim: zero
    fillet-foundation compliance and the other three terms unchanged."""
    from planetherm.analytic.tooth_compliance import tooth_compliance, tooth_model

    sun = tooth_model(case.gearset, "sun")
    with pytest.raises(InputError, match="radius_m"):
        tooth_compliance(sun, [sun.base_radius_m * (1 - 1e-6)], 207e9, 0.3, 0.03)
    tooth_compliance(sun, [sun.base_radius_m], 207e9, 0.3, 0.03)  # on the base circle: accepted
    # a large wheel too (base radius 1.5 m: a check relative to r_b, not to 1 m)
    big = dataclasses.replace(sun, base_radius_m=1.5, root_radius_m=1.45, tip_radius_m=1.6)
    with pytest.raises(InputError, match="radius_m"):
        tooth_compliance(big, [1.5 * (1 - 1e-6)], 207e9, 0.3, 0.03)
    ring = tooth_model(case.gearset, "ring")
    r = np.array([0.095])  # between the ring's tip (94 mm) and root (98.5 mm) circles
    rigid = tooth_compliance(ring, r, 207e9, 0.3, 0.03, ring_foundation="none")
    soft = tooth_compliance(ring, r, 207e9, 0.3, 0.03, ring_foundation="sainsot")
    assert rigid.fillet.shape == r.shape and np.all(rigid.fillet == 0.0)
    assert np.all(soft.fillet > 0.0)
    np.testing.assert_array_equal(rigid.bending, soft.bending)


@pytest.mark.parametrize("gear", ["sun", "ring"])
def test_plane_strain_tooth_is_stiffer_by_one_minus_nu_squared(case, gear):
    """Plane strain replaces E by E/(1 − ν²) in the bending, axial and fillet terms (the
    docstring; the standard plane-strain substitution), while the shear term keeps G = E/2(1 + ν):
    those three compliances scale by exactly 1 − ν² = 0.91, the shear one not at all."""
    from planetherm.analytic.tooth_compliance import tooth_compliance, tooth_model

    t = tooth_model(case.gearset, gear)
    r = np.array([0.024, 0.026]) if gear == "sun" else np.array([0.095, 0.0965])
    stress = tooth_compliance(t, r, 207e9, 0.3, 0.03, plane="stress")
    strain = tooth_compliance(t, r, 207e9, 0.3, 0.03, plane="strain")
    for part in ("bending", "axial", "fillet"):
        assert getattr(strain, part) == pytest.approx(0.91 * getattr(stress, part), rel=1e-12, abs=0), part
    np.testing.assert_array_equal(strain.shear, stress.shear)


def test_ring_fillet_foundation_is_sainsots_mirrored_to_the_rim(case):
    """Ring: Sainsot's fillet term with h_f = r_outer/r_f and u_f measured outward from the root
    circle, u_f = r_f − (x_k + h_k tan α₁), where (x_k, h_k) = r_k (cos θ_k, sin θ_k) is the contact
    point in the tooth's axes (the docstring's mirror of the external gear's x_k − h_k tan α₁ − r_f)."""
    from planetherm.analytic.tooth_compliance import fillet_foundation_compliance, tooth_compliance, tooth_model

    ring = tooth_model(case.gearset, "ring")
    r = np.array([0.0945, 0.095, 0.096, 0.097])     # tip 94 mm to root 98.5 mm
    c = tooth_compliance(ring, r, 207e9, 0.3, 0.03)
    a1, th = ring.load_angle(r), ring.half_angle(r)
    u_f = ring.root_radius_m - (r * np.cos(th) + r * np.sin(th) * np.tan(a1))
    assert np.all(u_f > 0)                          # outward of the contact point: into the rim
    expect = fillet_foundation_compliance(a1, u_f, 2 * ring.root_radius_m * ring.theta_root,
                                          ring.body_radius_m / ring.root_radius_m, ring.theta_root, 207e9, 0.03)
    assert c.fillet == pytest.approx(expect, rel=1e-12, abs=0)


@pytest.mark.parametrize("gear", ["sun", "ring"])
def test_tooth_compliance_keeps_the_shape_of_its_radii(case, gear):
    """The radii may come as a scalar or an array of any shape (the docstring's "array_like"):
    each compliance has the radii's shape, and a radius gives the same four compliances alone,
    in a flat list or in a 2 × 2 grid (the Gauss sums run over the quadrature axis only)."""
    from planetherm.analytic.tooth_compliance import tooth_compliance, tooth_model

    t = tooth_model(case.gearset, gear)
    if t.internal:
        lo, hi = t.tip_radius_m, t.root_radius_m
    else:
        lo, hi = max(t.base_radius_m, t.root_radius_m), t.tip_radius_m
    r = np.linspace(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo), 4)
    flat = tooth_compliance(t, r, 207e9, 0.3, 0.03)
    grid = tooth_compliance(t, r.reshape(2, 2), 207e9, 0.3, 0.03)
    one = tooth_compliance(t, float(r[2]), 207e9, 0.3, 0.03)
    for name in ("bending", "shear", "axial", "fillet"):
        f = getattr(flat, name)
        assert getattr(grid, name).shape == (2, 2) and np.shape(getattr(one, name)) == ()
        np.testing.assert_allclose(getattr(grid, name).ravel(), f, rtol=1e-14, atol=0.0)
        assert float(getattr(one, name)) == pytest.approx(f[2], rel=1e-14, abs=0), name


# --------------------------------------------------------------------------- contact, geometry lookup
def test_case_materials_of_a_case_with_one_material_per_gear():
    a, b, c = object(), object(), object()
    case = types.SimpleNamespace(sun_material=a, planet_material=b, ring_material=c)
    m = an.case_materials(case)
    assert m == {"sun": a, "planet": b, "ring": c}


def test_stiffness_load_sharing_in_the_contact_state(case, materials):
    """load_sharing="stiffness": X = k(s)/(k(s) + k(s ± p_b)), so the two pairs of one instant
    (s on A–B and s + p_b on D–E) carry X(s) + X(s + p_b) = 1 exactly, and X = 1 on B–D; the
    line load is w = X F_n/b with F_n = T_s/(N r_bs) (model.md §2)."""
    from planetherm.geometry import mesh_geometry

    g = mesh_geometry(case.gearset, "sun_planet")
    s_ab = g.s_a_m + np.array([0.1, 0.5, 0.9]) * (g.s_b_m - g.s_a_m)
    s = np.concatenate([s_ab, [g.s_c_m], s_ab + g.base_pitch_m])
    st = an.mesh_contact_state(case.gearset, "sun_planet", materials, case.lubricant, 300.0, 100.0, s_m=s,
                               load_sharing="stiffness")
    x = st.load_share
    np.testing.assert_allclose(x[:3] + x[4:], 1.0, rtol=1e-14)
    assert x[3] == 1.0
    assert np.all((x[:3] > 0.2) & (x[:3] < 0.8))
    f_n = 100.0 / (3 * g.base_radius_1_m)
    np.testing.assert_allclose(st.load_per_length_n_per_m, x * f_n / 0.03, rtol=1e-13)


def test_geometry_lookup_falls_back_to_module_files(monkeypatch):
    """_common.geometry: public names first, module files as fallback; a package that cannot be
    imported is skipped; an unknown name is an AttributeError naming it."""
    import importlib

    from planetherm.geometry import involute

    real = importlib.import_module

    def blocked(name, *a, **k):
        if name == "planetherm.geometry":
            raise ImportError("blocked for the test")
        return real(name, *a, **k)

    monkeypatch.setattr(importlib, "import_module", blocked)
    assert geometry.gear_radii is involute.gear_radii
    with pytest.raises(AttributeError, match="no_such_function"):
        geometry.no_such_function
