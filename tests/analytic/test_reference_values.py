"""Hand-worked values for analytic formulas that the sampled mutation campaign (docs/testing.md)
found unchecked: Péclet number, Maxwell mist conductivity, the parallel root correction, the hot
half backlash, the transmission-error mean and the input checks. Each reference is computed here
from the published formula, not from the code under test.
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
