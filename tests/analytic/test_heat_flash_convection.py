"""Frictional heat (energy check), Blok partition, flash temperature and convection (model.md §3–5)."""
import math

import numpy as np
import pytest

from planetherm.analytic import (air_properties, blok_partition, end_face_htc, disc_htc_laminar,
                                 disc_transition_radius_m, flank_heat_fluxes, flank_htc, flash_temperature,
                                 fluid_properties, mean_friction_power_w, case_end_face_htc)


@pytest.mark.parametrize("friction", ["iso_ts_6336_20", "benedict_kelley", "constant"])
def test_flank_flux_energy_check(case, materials, friction):
    """∫ q̄ over all working flanks = γ N (P̄_sp + P̄_pr) to 1e-6 relative (model.md §3)."""
    op = case.operating_point
    args = (case.gearset, materials, case.lubricant, op.sun_speed_rad_per_s, op.sun_torque_n_m)
    # Benedict–Kelley's μ has kinks (sliding-speed floor) off the quadrature breakpoints: finer samples
    fluxes = flank_heat_fluxes(*args, friction=friction, n_per_segment=4000 if friction == "benedict_kelley" else 1000)
    heat_in = sum(f.heat_rate_w() for f in fluxes.values())
    ng = 200 if friction == "benedict_kelley" else 16
    p_sp = mean_friction_power_w(case.gearset, "sun_planet", *args[1:], n_gauss=ng, friction=friction)
    p_pr = mean_friction_power_w(case.gearset, "planet_ring", *args[1:], n_gauss=ng, friction=friction)
    expected = 0.95 * case.gearset.n_planets * (p_sp + p_pr)
    assert heat_in == pytest.approx(expected, rel=1e-6)
    # the sun flank takes the largest flux; the flux is zero below the start of active profile
    q_sun = fluxes[("sun", "sun_planet")]
    assert q_sun(q_sun.radius_min_m * 0.99) == 0.0 and q_sun.flux_w_per_m2.max() > 0


def test_mean_friction_power_when_point_d_rounds_below_one_pitch(case, materials):
    """The energy check on a set whose pitch point D lies, in floating point, just short of one
    base pitch after A: at m = 1.75 mm (else the reference set) (s_D − s_A)/p_b of the sun–planet
    mesh is 1 − 2⁻⁵² and so phase 0.9999999999999998, not 0; the mean power must still integrate the
    whole cycle from phase 0."""
    from dataclasses import replace

    from planetherm.geometry import mesh_geometry

    gs = replace(case.gearset, module_m=1.75e-3)
    g = mesh_geometry(gs, "sun_planet")
    assert ((g.s_d_m - g.s_a_m) / g.base_pitch_m) % 1.0 == 1 - 2 ** -52
    op = case.operating_point
    args = (gs, materials, case.lubricant, op.sun_speed_rad_per_s, op.sun_torque_n_m)
    heat_in = sum(f.heat_rate_w() for f in flank_heat_fluxes(*args, n_per_segment=1000).values())
    p = sum(mean_friction_power_w(gs, mesh, *args[1:]) for mesh in ("sun_planet", "planet_ring"))
    assert heat_in == pytest.approx(0.95 * gs.n_planets * p, rel=1e-6, abs=0)


def test_blok_partition():
    # equal effusivities and speeds share half-half; β1 = B1√u1/(B1√u1 + B2√u2)
    assert blok_partition(3.0, 3.0, 1e4, 1e4)[()] == pytest.approx(0.5)
    assert blok_partition(4.0, 1.0, 1e4, 1e4)[()] == pytest.approx(2 / 3)


def test_flash_temperature_hand_value():
    # Δθ = 0.80·μ w |u1 − u2|/((B1√u1 + B2√u2)√a): μ = 0.05, w = 1e5 N/m, u1 = 9, u2 = 4 m/s,
    # B = √(46·7850·470) = √1.69717e8 = 13027.6, a = 1e-4 m: 0.8·0.05·1e5·5/((13027.6·(3 + 2))·0.01)
    # = 20000/651.38 = 30.70 K
    b = math.sqrt(46 * 7850 * 470)
    assert flash_temperature(0.05, 1e5, 9.0, 4.0, 1e-4, b, b)[()] == pytest.approx(
        0.8 * 0.05 * 1e5 * 5 / (b * 5 * 0.01), rel=1e-12)
    assert flash_temperature(0.05, 1e5, 9.0, 4.0, 1e-4, b, b)[()] == pytest.approx(30.70, rel=1e-3)


def test_convection_media_and_disc_switch(case):
    t = case.lubricant.inlet_temperature_k
    oil = fluid_properties("oil", t, case.lubricant)
    air = fluid_properties("air", t)
    mist = fluid_properties("mist", t, case.lubricant, 0.05)
    # air at 343 K: ρ = 101325/(287.05·343.15) = 1.0287 kg/m³, μ ≈ 2.04e-5 Pa s (Sutherland)
    assert air.density_kg_per_m3 == pytest.approx(1.0287, rel=1e-3)
    assert air.dynamic_viscosity_pa_s == pytest.approx(2.04e-5, rel=0.02)
    assert air_properties(300.0).prandtl == pytest.approx(0.71, rel=0.03)
    w = 523.6  # 5000 rpm
    h = [disc_htc_laminar(w, f) for f in (air, mist, oil)]
    assert h[0] < h[1] < h[2]  # the medium decides: air ≪ mist ≪ oil (model.md §4)
    # the local switch: laminar inside r_c, turbulent outside; turbulent grows like r^0.6
    rc = disc_transition_radius_m(w, air)
    r = np.array([0.5 * rc, 2 * rc, 4 * rc])
    hh = end_face_htc(w, r, air)
    assert hh[0] == pytest.approx(disc_htc_laminar(w, air))
    assert hh[2] / hh[1] == pytest.approx(2 ** 0.6, rel=1e-12)
    # Handschuh flank form h = 0.228 Re^0.731 Pr^(1/3) k/L
    re = 10 * 0.024 / mist.kinematic_viscosity_m2_per_s
    assert flank_htc(10.0, 0.024, mist)[()] == pytest.approx(
        0.228 * re ** 0.731 * mist.prandtl ** (1 / 3) * mist.conductivity_w_per_m_k / 0.024, rel=1e-12)
    # the case's own medium (mist, 5 %) on the sun end face: order 10² – 10³ W/(m² K), not 10⁴
    h_sun = case_end_face_htc(case, "sun", np.array([0.015, 0.022]))
    assert np.all((h_sun > 100) & (h_sun < 5000))
