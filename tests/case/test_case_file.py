"""The case-file edge: units by quantity, strict types, every problem at once in the user's terms,
defensive reading. References: the unit definitions (1 °C step = 1 K step; T[K] = t[°C] + 273.15;
1 rpm = 2π/60 rad/s) and the reference case's own values."""
import math
import os
from dataclasses import fields

import pytest

from planetherm.case import load_case
from planetherm.case_file import MAX_CASE_BYTES, SECTIONS, known_keys
from planetherm.errors import InputError


def _load(tmp_path, text, name="c.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return load_case(p)


def _problems(tmp_path, text):
    with pytest.raises(InputError) as err:
        _load(tmp_path, text)
    return {p.field: p for p in err.value.problems}


def test_per_degree_units_take_no_temperature_offset(tmp_path):
    # the silent error: 46 W/(m·°C) loaded as 319.15 W/(m·K). A per-degree unit is a
    # temperature *difference*: 46 W/(m·°C) = 46 W/(m·K) exactly
    c = _load(tmp_path, "[material]\nconductivity_w_per_m_c = 46.0\nspecific_heat_j_per_kg_c = 470\n"
                        "thermal_expansion_per_c = 12e-6\n[lubricant]\nspecific_heat_j_per_kg_c = 2000\n")
    assert c.material.conductivity_w_per_m_k == 46.0
    assert c.material.specific_heat_j_per_kg_k == 470.0
    assert c.material.thermal_expansion_per_k == 12e-6
    assert c.lubricant.specific_heat_j_per_kg_k == 2000.0


def test_temperatures_take_the_offset(tmp_path):
    c = _load(tmp_path, "[material]\nreference_temperature_c = 25\n[lubricant]\ninlet_temperature_c = 80\n")
    assert c.material.reference_temperature_k == 25 + 273.15
    assert c.lubricant.inlet_temperature_k == 80 + 273.15


def test_every_field_has_a_key_and_every_hinted_key_loads(tmp_path):
    for name, sec in SECTIONS.items():
        assert {k.field for k in sec.keys} == {f.name for f in fields(sec.cls)}, name
    ref = load_case()
    for name, sec in SECTIONS.items():  # each hinted key, given the reference value, loads to it
        obj = getattr(ref, name)
        lines = []
        for key in sec.keys:
            unit = key.unit_list()[key.shown]
            v = getattr(obj, key.field)
            if v is None:  # optional, not given in the reference case
                continue
            if key.kind == "str" or isinstance(v, str):
                lines.append(f'{key.shown_key()} = "{v}"')
            elif key.kind == "floats":
                lines.append(f"{key.shown_key()} = [{', '.join(repr(unit.from_si(x)) for x in v)}]")
            else:
                lines.append(f"{key.shown_key()} = {unit.from_si(v)!r}")
        c = _load(tmp_path, f"[{name}]\n" + "\n".join(lines) + "\n")
        got = getattr(c, name)
        for key in sec.keys:
            a, b = getattr(got, key.field), getattr(obj, key.field)
            assert a == pytest.approx(b, rel=1e-12) if isinstance(b, (int, float)) else a == b, key.field
    assert "conductivity_w_per_m_k" in known_keys("material")
    assert "reference_temperature_c" in known_keys("material")


def test_number_or_keyword_temperatures(tmp_path):
    c = _load(tmp_path, "[thermal_state]\nassembly_temperature_c = 25\ncarrier_temperature_c = 40\n"
                        "housing_temperature_c = 'planet_mean'\ncarrier_expansion_per_c = 12e-6\n")
    ts = c.thermal_state
    assert ts.assembly_temperature_k == 25 + 273.15 and ts.carrier_temperature_k == 40 + 273.15
    assert ts.housing_temperature_k == "planet_mean" and ts.carrier_expansion_per_k == 12e-6


def test_rpm_keys(tmp_path):
    c = _load(tmp_path, "[operating_point]\nspeed_rpm = 3000\n[sweeps]\ntorque_speed_rpm = 1500\n")
    assert c.operating_point.sun_speed_rad_per_s == pytest.approx(3000 * 2 * math.pi / 60, rel=1e-15)
    assert c.sweeps.torque_speed_rad_per_s == pytest.approx(1500 * 2 * math.pi / 60, rel=1e-15)


@pytest.mark.parametrize("line, key, words", [
    ("[gearset]\nmodule_mm = '2'", "gearset.module_mm", "a number (mm) (got a string)"),
    ("[gearset]\nz_sun = true", "gearset.z_sun", "an integer (got a boolean)"),
    ("[gearset]\nz_sun = 24.5", "gearset.z_sun", "an integer"),
    ("[gearset]\nn_planets = '3'", "gearset.n_planets", "an integer (got a string)"),
    ("[operating_point]\nspeed_rpm = '5000'", "operating_point.speed_rpm", "a number (rpm)"),
    ("[material]\nname = 5", "material.name", "a string"),
    ("[lubricant]\nmedium = true", "lubricant.medium", "a string"),
    ("[sweeps]\nspeed_rpm = 5000", "sweeps.speed_rpm", "a list of numbers (rpm)"),
    ("[sweeps]\ntorque_n_m = [100, '200']", "sweeps.torque_n_m[1]", "a number (N·m)"),
    ("[dynamics]\ndamping_ratio = {a = 1}", "dynamics.damping_ratio", "a number (got a table)"),
    ("[gearset]\nface_width_mm = 1979-05-27", "gearset.face_width_mm", "a number (mm)"),
    ("title = 5", "title", "a string"),
    ("gearset = 3", "gearset", "a TOML table"),
    ("[gearset]\nmodule_mm = 0", "gearset.module_mm", ">= 0.1 and <= 100 (mm)"),
    ("[gearset]\nface_width_mm = 1e-300", "gearset.face_width_mm", ">= 0.5 and <= 2000 (mm)"),
    ("[gearset]\nbore_radius_sun_mm = 1e300", "gearset.bore_radius_sun_mm", "<= 10000 (mm)"),
    ("[gearset]\nz_ring = 1e300", "gearset.z_ring", "an integer"),
    ("[gearset]\nz_ring = 9223372036854775807", "gearset.z_ring", "at most 1e9"),
    ("[material]\nreference_temperature_c = nan", "material.reference_temperature_c", "(°C)"),
    ("[material]\nyoungs_modulus_gpa = inf", "material.youngs_modulus_gpa", "<= 1200 (GPa)"),
    ("[operating_point]\ntorque_n_m = 1e300", "operating_point.torque_n_m", "<= 1e+06 (N·m)"),
    ("[sweeps]\nspeed_rpm = [" + ", ".join(str(1000 + i) for i in range(201)) + "]", "sweeps.speed_rpm",
     "from 2 to 200 values"),
    ("[dynamics]\nomega_max = 1e300", "dynamics.omega_max", "<= 20"),
    ("[dynamics]\nthermal_omega = 3", "dynamics.thermal_omega", "a string"),
    ("[thermal_state]\ncarrier_temperature_c = 'oill'", "thermal_state.carrier_temperature_c", "Did you mean 'oil'"),
    ("[thermal_state]\nhousing_temperature_c = true", "thermal_state.housing_temperature_c", "'planet_mean'"),
    ("[thermal_state]\ncarrier_temperature_c = 600", "thermal_state.carrier_temperature_c", "<= 426.85 (°C)"),
    ("[thermal_state]\nassembly_temperature_c = '20'", "thermal_state.assembly_temperature_c", "a number (°C)"),
    ("[model]\nconvection_factor = '2'", "model.convection_factor", "a number"),
    ("[model]\nmist_property_rule = 'dilut'", "model.mist_property_rule", "Did you mean 'dilute'"),
])
def test_error_names_the_key_as_written_with_unit_and_value(tmp_path, line, key, words):
    probs = _problems(tmp_path, line + "\n")
    assert key in probs, probs
    assert words in probs[key].allowed + " " + probs[key].hint


def test_every_problem_is_listed_at_once(tmp_path):
    probs = _problems(tmp_path, "title = 1\nbogus = 2\n[gearset]\nmodule_mm = '2'\nmodul_mm = 2\nz_sun = 2.5\n"
                                "[material]\nconductivity_w_per_m_k = -1\n[sweeps]\ntorque_n_m = [300, 200]\n")
    assert set(probs) == {"title", "bogus", "gearset.module_mm", "gearset.modul_mm", "gearset.z_sun",
                          "material.conductivity_w_per_m_k", "sweeps.torque_n_m"}
    assert "Did you mean 'module_mm'" in probs["gearset.modul_mm"].hint


def test_value_is_restated_in_the_users_unit(tmp_path):
    with pytest.raises(InputError) as err:
        _load(tmp_path, "[material]\nreference_temperature_c = 600\n")
    assert str(err.value) == ("material.reference_temperature_c = 600 is invalid: allowed a finite number "
                              ">= -100 and <= 500 (°C).")


@pytest.mark.parametrize("text, key", [
    ("[gearset]\nmodule_mm = 2\nmodule_m = 0.002\n", "gearset.module_m"),
    ("[operating_point]\nspeed_rpm = 5000\nsun_speed_rad_per_s = 600\n", "operating_point.sun_speed_rad_per_s"),
    ("[operating_point]\ntorque_n_m = 100\nsun_torque_n_m = 200\n", "operating_point.sun_torque_n_m"),
    ("[material]\nreference_temperature_c = 20\nreference_temperature_k = 293.15\n",
     "material.reference_temperature_k"),
    ("[material]\nconductivity_w_per_m_k = 46\nconductivity_w_per_m_c = 46\n", "material.conductivity_w_per_m_c"),
    ("[dynamics]\ntransmission_error_um = 5\ntransmission_error_mm = 0.005\n", "dynamics.transmission_error_mm"),
    ("[sweeps]\nspeed_rpm = [1, 2]\nspeed_rad_per_s = [1, 2]\n", "sweeps.speed_rad_per_s"),
])
def test_a_quantity_given_twice_is_refused(tmp_path, text, key):
    probs = _problems(tmp_path, text)
    assert key in probs and "one value for" in probs[key].allowed


def test_default_field_broken_by_another_key_is_named_in_edge_units(tmp_path):
    # m = 0.1 mm makes the default 0.05 mm thickness allowance exceed 0.25 m = 0.025 mm
    probs = _problems(tmp_path, "[gearset]\nmodule_mm = 0.1\n")
    assert "gearset.thickness_allowance_sun_mm" in probs
    p = probs["gearset.thickness_allowance_sun_mm"]
    assert p.value == 0.05 and "<= 0.025 (mm)" in p.allowed and "default" in p.hint


def test_empty_file_is_an_error_but_a_title_only_file_means_the_defaults(tmp_path):
    with pytest.raises(InputError, match="empty"):
        _load(tmp_path, "")
    with pytest.raises(InputError, match="empty"):
        _load(tmp_path, "# only a comment\n")
    c = _load(tmp_path, 'title = "defaults on purpose"\n')
    assert c.title == "defaults on purpose" and c.gearset == load_case().gearset


def test_unreadable_files_are_clean_errors(tmp_path):
    (tmp_path / "latin1.toml").write_bytes('title = "Zahnrad größe"\n'.encode("latin-1"))
    with pytest.raises(InputError, match="UTF-8"):
        load_case(tmp_path / "latin1.toml")
    with pytest.raises(InputError, match="regular file"):
        load_case(tmp_path)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="regular file"):  # never blocks on a pipe
        load_case(fifo)
    with pytest.raises(InputError, match="regular file"):
        load_case("/dev/zero")
    (tmp_path / "big.toml").write_bytes(b"#" * (MAX_CASE_BYTES + 1))
    with pytest.raises(InputError, match="at most"):
        load_case(tmp_path / "big.toml")
    (tmp_path / "deep.toml").write_text("a = " + "[" * 5000 + "]" * 5000 + "\n")
    with pytest.raises(InputError, match="case file"):
        load_case(tmp_path / "deep.toml")
    with pytest.raises(InputError, match="readable"):
        load_case(tmp_path / "missing.toml")


def test_a_new_section_with_number_or_keyword_fields_is_a_few_lines(monkeypatch):
    # how the [thermal_state] section is meant to be added: a self-validating dataclass + a table entry
    from dataclasses import dataclass

    from planetherm import case_file as cf
    from planetherm.errors import Problems

    @dataclass(frozen=True)
    class Toy:
        assembly_temperature_k: object = 293.15
        carrier_temperature_k: object = "oil"

        def __post_init__(self):
            p = Problems()
            for name in ("assembly_temperature_k", "carrier_temperature_k"):
                if not isinstance(getattr(self, name), str):
                    p.range(f"toy.{name}", getattr(self, name), lo=200.0, hi=500.0)
            p.raise_if_any()

    kw = dict(quantity="temperature", kind="number_or_keyword", keywords=("assembly", "oil", "planet_mean"))
    monkeypatch.setitem(cf.SECTIONS, "toy", cf.Section(Toy, (
        cf.Key("assembly_temperature_k", **kw),
        cf.Key("carrier_temperature_k", stem="carrier_temperature",
               units=cf.CELSIUS_BARE + cf.QUANTITIES["temperature"], **kw))))
    p = Problems()
    got = cf._build("toy", {"assembly_temperature_c": 25, "carrier_temperature": "planet_mean"}, p)
    assert not p and got == Toy(25 + 273.15, "planet_mean")
    assert cf._build("toy", {"carrier_temperature": 40}, p) == Toy(293.15, 40 + 273.15) and not p
    cf._build("toy", {"carrier_temperature": "oill", "assembly_temperature_c": 400}, p)
    probs = {x.field: x for x in p.items}
    assert "Did you mean 'oil'" in probs["toy.carrier_temperature"].hint
    assert probs["toy.assembly_temperature_c"].allowed == "a finite number >= -73.15 and <= 226.85 (°C)"
