"""The typed chain result: units declared on every field, the one flat cache form, its version,
and the run-folder reference (docs/outputs.md) naming every field."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

import planetherm
from planetherm.validation import chain_result as cr
from planetherm.validation.cache import Cache
from planetherm.validation.thermal_chain import ChainSettings
from planetherm.validation.thermal_sweep import CHAIN_VERSION, _inputs, build_meshes, thermal_point

CLASSES = (cr.ChainResult, cr.ReferenceState, cr.GearResult, cr.LoadedFlank, cr.MeshResult)


def test_every_quantity_declares_a_unit_and_its_name_carries_it():
    # a field whose name ends in a unit suffix must declare that unit (no silent mismatch)
    suffix = {"_k": "K", "_m": "m", "_pa": "Pa", "_w": "W", "_w_per_m": "W/m", "_n_per_m": "N/m", "_seconds": "s"}
    for cls in CLASSES:
        for f in dataclasses.fields(cls):
            if f.name in ("gear", "flank", "mesh", "reference", "gears", "meshes", "loaded_flanks"):
                continue
            assert "units" in f.metadata, (cls.__name__, f.name)
            ends = [s for s in suffix if f.name.endswith(s)]
            if ends:
                assert f.metadata["units"] == suffix[max(ends, key=len)], (cls.__name__, f.name)


def test_docs_outputs_lists_every_field():
    text = (Path(__file__).parents[2] / "docs" / "outputs.md").read_text()
    for cls in CLASSES:
        for f in dataclasses.fields(cls):
            if "units" in f.metadata:
                assert f.name in text, (cls.__name__, f.name)


@pytest.fixture(scope="module")
def point(tmp_path_factory):
    case = planetherm.load_case()
    settings = ChainSettings(size_factor=4.0)
    cache = Cache(tmp_path_factory.mktemp("cache"))
    res = thermal_point(case, case.operating_point, settings, cache,
                        lambda: build_meshes(case.gearset, 4.0, sector=True))
    return case, settings, cache, res


def test_flat_form_round_trips_and_a_cache_hit_equals_the_computed_result(point):
    case, settings, cache, res = point
    flat = cr.to_flat(res)
    again = cr.to_flat(cr.from_flat(flat))
    assert again.keys() == flat.keys() and all(np.array_equal(again[k], flat[k]) for k in flat)
    hit = thermal_point(case, case.operating_point, settings, cache, lambda: pytest.fail("recomputed a cached point"))
    assert cache.hits >= 1
    assert all(np.array_equal(v, flat[k]) for k, v in cr.to_flat(hit).items())


def test_an_entry_of_another_flat_format_is_recomputed_not_misread(point):
    case, settings, cache, res = point
    key = cache.key("thermal_chain", _inputs(case, case.operating_point, settings), version=CHAIN_VERSION)
    old = dict(cr.to_flat(res), chain_result_format=cr.FLAT_FORMAT - 1)
    cache.store("thermal_chain", key, old)
    with pytest.raises(cr.FlatFormatError):
        cr.from_flat(old)
    calls = []

    def meshes():
        calls.append(1)
        return build_meshes(case.gearset, 4.0, sector=True)

    again = thermal_point(case, case.operating_point, settings, cache, meshes)
    assert calls == [1]  # computed again
    assert again.gears["sun"].max_temperature_k == res.gears["sun"].max_temperature_k
    assert cache.load("thermal_chain", key)["chain_result_format"] == cr.FLAT_FORMAT
