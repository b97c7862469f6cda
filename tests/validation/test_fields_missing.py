"""validation/fields.py: nothing stored for an empty sink or a disabled cache, None for fields not
in the cache, and a run whose cache holds no fields lists every point as missing (docstring of
write_run_fields: 'points whose fields are not in the cache are listed in missing and skipped')."""
import json

import numpy as np

import planetherm
from planetherm.case import OperatingPoint
from planetherm.validation.cache import Cache
from planetherm.validation.fields import (FIELD_UNITS, FIELDS_STAGE, MESH_STAGE, FieldSink, load_fields,
                                          store_fields, write_run_fields)
from planetherm.validation.thermal_chain import ChainSettings
from planetherm.validation.thermal_sweep import ThermalSweep


def test_empty_sink_or_disabled_cache_stores_nothing(tmp_path):
    case = planetherm.load_case()
    settings = ChainSettings(size_factor=4.0)
    cache = Cache(tmp_path / "c")
    store_fields(cache, "k" * 64, case, settings, FieldSink())
    assert not (tmp_path / "c").exists() or not any((tmp_path / "c").rglob("*"))
    sink = FieldSink()
    sink.arrays["sun.temperature_K"] = np.ones(3, np.float32)
    store_fields(Cache(None), "k" * 64, case, settings, sink)  # disabled: returns without writing
    assert not (tmp_path / "c").exists() or not any((tmp_path / "c").rglob("*"))
    # the enabled cache with a non-empty sink does write both stages (the other side of the test)
    sink.meshes["sun"] = {"points_m": np.zeros((3, 2)), "triangles": np.array([[0, 1, 2]])}
    key = cache.key(FIELDS_STAGE, {"x": 1})
    store_fields(cache, key, case, settings, sink)
    assert (tmp_path / "c" / FIELDS_STAGE).is_dir() and (tmp_path / "c" / MESH_STAGE).is_dir()


def test_fields_not_in_the_cache_load_as_none(tmp_path):
    case = planetherm.load_case()
    assert load_fields(Cache(tmp_path), "0" * 64, case, ChainSettings(size_factor=4.0)) is None


def _label(rpm, torque):
    # fields.py module notes: <gear>_<n>rpm_<T>Nm, n and T rounded to whole numbers
    return f"{rpm:.0f}rpm_{torque:.0f}Nm"


def test_a_run_without_cached_fields_lists_every_point_as_missing(tmp_path):
    case = planetherm.load_case()
    sw = case.sweeps
    rpm = np.array([1000.0, 5000.0, 20000.0])
    speeds = rpm * 2 * np.pi / 60
    torques = np.array([100.0, 360.0])
    speed_sweep = ThermalSweep("speed", speeds, ())
    torque_sweep = ThermalSweep("torque", torques, ())
    out = write_run_fields(case, ChainSettings(size_factor=4.0), Cache(tmp_path / "cache"), speed_sweep,
                           torque_sweep, tmp_path)
    assert out["reference"] is None and out["files"] == []
    t_fixed = sw.speed_torque_n_m
    n_fixed = sw.torque_speed_rad_per_s * 60 / (2 * np.pi)
    expected = {_label(n, t_fixed) for n in rpm} | {_label(n_fixed, t) for t in torques}
    # points of interest: the reference (speed sweep point nearest the torque sweep's speed),
    # the highest speed and the highest torque: all already among the sweep points above
    i = int(np.argmin(np.abs(speeds - sw.torque_speed_rad_per_s)))
    expected |= {_label(rpm[i], t_fixed), _label(rpm[-1], t_fixed), _label(n_fixed, torques[-1])}
    assert out["missing"] == sorted(expected)
    index = json.loads((tmp_path / "fields" / "fields.json").read_text())
    assert index["points"] == {} and index["series"] == {}
    assert index["model"] == "plane" and index["units"] == FIELD_UNITS and index["coordinates"] == "m"
    assert not list((tmp_path / "fields").glob("*.vtu")) and not list((tmp_path / "fields").glob("*.xdmf"))


def test_point_label_rounds_speed_and_torque():
    from planetherm.validation.fields import _label as label

    assert label(OperatingPoint(5000.4 * 2 * np.pi / 60, 99.6)) == "5000rpm_100Nm"
