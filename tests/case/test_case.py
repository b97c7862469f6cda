"""Case files: the shipped reference case, unit conversion at the edge, clear errors."""
import math

import pytest

import planetherm
from planetherm.case import Case, Lubricant, Material, case_to_toml, load_case
from planetherm.errors import InputError


def test_reference_case_is_model_md_section_0():
    c = planetherm.load_case()
    gs = c.gearset
    assert (gs.z_sun, gs.z_planet, gs.z_ring, gs.n_planets) == (24, 36, 96, 3)
    assert gs.module_m == pytest.approx(2e-3)
    assert gs.pressure_angle_rad == pytest.approx(math.radians(20))
    assert gs.face_width_m == pytest.approx(30e-3)
    assert gs.ring_outer_radius_m == pytest.approx(0.110)
    assert c.material.youngs_modulus_pa == pytest.approx(207e9)
    assert c.lubricant.inlet_temperature_k == pytest.approx(343.15)
    assert c.operating_point.sun_speed_rad_per_s == pytest.approx(5000 * 2 * math.pi / 60)
    assert c.sweeps.speed_rad_per_s[0] == pytest.approx(1000 * 2 * math.pi / 60)
    assert c.sweeps.speed_rad_per_s[-1] == pytest.approx(20000 * 2 * math.pi / 60)
    assert c.sweeps.torque_n_m[0] == 100 and c.sweeps.torque_n_m[-1] == 360


def test_round_trip_through_si_toml(tmp_path):
    c = load_case()
    p = tmp_path / "c.toml"
    p.write_text(case_to_toml(c))
    assert load_case(p) == c


def test_si_and_edge_keys_agree(tmp_path):
    a = tmp_path / "a.toml"
    a.write_text("[gearset]\nmodule_mm = 2.5\nz_sun = 24\nz_planet = 36\nz_ring = 96\n"
                 "bore_radius_sun_mm = 12\nbore_radius_planet_mm = 16\nring_outer_radius_mm = 135\n")
    b = tmp_path / "b.toml"
    b.write_text("[gearset]\nmodule_m = 0.0025\nbore_radius_sun_m = 0.012\nbore_radius_planet_m = 0.016\n"
                 "ring_outer_radius_m = 0.135\n")
    assert load_case(a).gearset == load_case(b).gearset


@pytest.mark.parametrize("text, field, hint", [
    ("[gearset]\nmodul_mm = 2\n", "gearset.modul_mm", "Did you mean 'module_mm'?"),
    ("[lubricant]\nmedium = 'mst'\n", "lubricant.medium", "Did you mean 'mist'?"),
    ("[lubricant]\nkinematic_viscosity_40_cst = -3\n", "lubricant.kinematic_viscosity_40_cst", ">= 1 and <= 10000 (mm²/s)"),
    ("[gearsett]\n", "gearsett", "Did you mean 'gearset'?"),
    ("[material]\npoisson_ratio = 0.7\n", "material.poisson_ratio", ""),
    ("[operating_point]\nspeed_rpm = -5\n", "operating_point.speed_rpm", ">= 1 and <= 100000 (rpm)"),
    ("[sweeps]\ntorque_n_m = [100, 90]\n", "sweeps.torque_n_m", ""),
    ("[gearset\n", "case file", "Parse error"),
])
def test_bad_case_files(tmp_path, text, field, hint):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(InputError) as err:
        load_case(p)
    assert err.value.field == field
    assert hint in str(err.value)


def test_negative_viscosity_names_field_and_range():
    with pytest.raises(InputError, match=r"lubricant.kinematic_viscosity_40_m2_per_s = -1e-05 is invalid: allowed a finite number >= 1e-06"):
        Lubricant(kinematic_viscosity_40_m2_per_s=-1e-5)


def test_youngs_modulus_law():
    m = Material()
    assert m.youngs_modulus_at(m.reference_temperature_k) == m.youngs_modulus_pa
    # model.md §3: E(T) = E0 [1 − kE (T − T0)], kE = 3e-4 1/K -> −3 % at +100 K
    assert m.youngs_modulus_at(m.reference_temperature_k + 100) == pytest.approx(0.97 * m.youngs_modulus_pa)


def test_case_is_frozen():
    with pytest.raises(Exception):
        Case().title = "x"
