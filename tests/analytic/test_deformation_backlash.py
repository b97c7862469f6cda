"""Thermal deformation (model.md §6–7) and backlash change (§8)."""
import sys

import numpy as np
import pytest

from planetherm.analytic import (annulus_radial_displacement, backlash_change, flank_normal_displacement,
                                 tooth_thermal_deformation)
from planetherm.geometry.involute import gear_radii

ALPHA, NU, DT = 11.5e-6, 0.3, 50.0


@pytest.mark.parametrize("gear", ["sun", "planet", "ring"])
def test_uniform_rise_is_a_homothety(case, gear):
    """Uniform ΔT: r → r(1 + αΔT), angles unchanged, flank points move ±αΔT ρ along the normal."""
    rad = gear_radii(case.gearset, gear)
    lo, hi = (rad.tip_m, rad.root_m) if gear == "ring" else (rad.base_m * 1.0001, rad.tip_m)
    r = np.linspace(lo, hi, 9)
    d = tooth_thermal_deformation(case.gearset, gear, r, DT, ALPHA, NU)
    np.testing.assert_allclose(d.new_radius_m, r * (1 + ALPHA * DT), rtol=1e-13)
    np.testing.assert_allclose(d.new_half_angle_rad, d.half_angle_rad, rtol=1e-12)
    rho = np.sqrt(r ** 2 - rad.base_m ** 2)
    dn = flank_normal_displacement(d, rad.base_m, gear == "ring")
    np.testing.assert_allclose(dn, (-1 if gear == "ring" else 1) * ALPHA * DT * rho, rtol=1e-9, atol=1e-15)


def test_annulus_closed_forms():
    a, b = 0.01, 0.03
    # free annulus, uniform ΔT: u = αΔT r
    r = np.linspace(a, b, 5)
    np.testing.assert_allclose(annulus_radial_displacement(r, DT, a, b, ALPHA, NU), ALPHA * DT * r, rtol=1e-12)
    # free annulus, linear ΔT(r): u(a) = α a ΔT̄ and u(b) = α b ΔT̄ with ΔT̄ the area mean (model.md §6)
    prof = (np.array([a, b]), np.array([10.0, 70.0]))
    mean = 2 * np.trapezoid(np.interp(np.linspace(a, b, 20001), *prof) * np.linspace(a, b, 20001),
                            np.linspace(a, b, 20001)) / (b ** 2 - a ** 2)
    u = annulus_radial_displacement(np.array([a, b]), prof, a, b, ALPHA, NU)
    np.testing.assert_allclose(u, ALPHA * mean * np.array([a, b]), rtol=1e-8)
    # outer wall fixed, uniform heating: the inner (toothed) radius shrinks and u(b) = 0
    uf = annulus_radial_displacement(np.array([a, b]), DT, a, b, ALPHA, NU, boundary="outer_fixed")
    assert uf[0] < 0 and uf[1] == pytest.approx(0.0, abs=1e-15)


def test_annulus_choices_read_from_a_case_file_compare_by_value():
    """A boundary or plane read from a case file is a new string object, not the interned literal:
    the choice must be compared by value. Uniform ΔT on a = 10, b = 30 mm: free, plane stress
    u = αΔT r; free, plane strain u = (1+ν)αΔT r (ε_z = 0); outer wall held, u(b) = 0 and, from
    the docstring's solution at r = a, u(a) = −(1+ν)αΔT (b² − a²) a / ((1−ν)b² + (1+ν)a²)."""
    a, b = 0.01, 0.03
    r = np.array([a, 0.02, b])
    free, held = "".join(("fr", "ee")), "".join(("outer_", "fixed"))
    stress, strain = "".join(("str", "ess")), "".join(("str", "ain"))
    assert free is not sys.intern("free") and strain is not sys.intern("strain")  # new objects
    np.testing.assert_allclose(annulus_radial_displacement(r, DT, a, b, ALPHA, NU, boundary=free, plane=stress),
                               ALPHA * DT * r, rtol=1e-12)
    np.testing.assert_allclose(annulus_radial_displacement(r, DT, a, b, ALPHA, NU, boundary=free, plane=strain),
                               (1 + NU) * ALPHA * DT * r, rtol=1e-12)
    u = annulus_radial_displacement(r, DT, a, b, ALPHA, NU, boundary=held)
    u_a = -(1 + NU) * ALPHA * DT * (b ** 2 - a ** 2) * a / ((1 - NU) * b ** 2 + (1 + NU) * a ** 2)
    assert u[0] == pytest.approx(u_a, rel=1e-12) and u[2] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("mesh", ["sun_planet", "planet_ring"])
def test_uniform_backlash_change_is_j_alpha_dt(case, materials, mesh):
    """Uniform ΔT on gears and carrier: Δj = j α ΔT, exact and linearised (model.md §8)."""
    dt = {g: DT for g in ("sun", "planet", "ring")}
    b = backlash_change(case.gearset, mesh, materials, dt, n=7, carrier_delta_t_k=DT)
    j = b.nominal_m
    assert j == pytest.approx(0.094e-3, rel=0.01)  # the GearSet's design backlash (0.05 mm allowances)
    np.testing.assert_allclose(b.exact_m, j * ALPHA * DT, rtol=1e-6)
    np.testing.assert_allclose(b.linearised_m, j * ALPHA * DT, rtol=1e-6)


@pytest.mark.parametrize("mesh", ["sun_planet", "planet_ring"])
def test_linearised_backlash_matches_exact_for_radial_profile(case, materials, mesh):
    prof = {"sun": (np.array([0.01, 0.026]), np.array([60.0, 75.0])),
            "planet": (np.array([0.014, 0.038]), np.array([40.0, 52.0])),
            "ring": (np.array([0.094, 0.11]), np.array([25.0, 20.0]))}
    b = backlash_change(case.gearset, mesh, materials, prof, n=21)
    # second-order terms: |Δj| is ~27 % of j here, so the linearisation is good to a few 1e-3
    np.testing.assert_allclose(b.linearised_m, b.exact_m, rtol=5e-3, atol=1e-9)
    # hotter sun/planet than ring: the SP backlash closes; it varies along the LOA for a radial profile
    if mesh == "sun_planet":
        assert np.all(b.exact_m < 0) and np.ptp(b.exact_m) > 0
