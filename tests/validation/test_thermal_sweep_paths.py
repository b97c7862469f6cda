"""validation/thermal_sweep.py: meshes built off the main thread, the non-finite guard, a disabled
cache, and the Dask scheduler path of run_thermal_points (with the chain job replaced)."""
import threading
import warnings

import numpy as np
import pytest

import planetherm
from planetherm.case import OperatingPoint
from planetherm.errors import InputError
from planetherm.validation import thermal_sweep as ts
from planetherm.validation.cache import Cache
from planetherm.validation.thermal_chain import ChainSettings

from fake_chain_results import make_point


@pytest.fixture(scope="module")
def case():
    return planetherm.load_case()


def test_meshes_built_off_the_main_thread_equal_the_main_thread_ones(case):
    """build_meshes docstring: off the main thread the meshes come from a child process 'bit for bit'.
    Reference: the same gmsh meshes built on the main thread (gmsh is deterministic for one input)."""
    ref = ts.build_meshes(case.gearset, 6.0, sector=True)
    got = {}
    t = threading.Thread(target=lambda: got.update(ts.build_meshes(case.gearset, 6.0, sector=True)))
    t.start()
    t.join()
    assert set(got) == {"sun", "planet", "ring"}
    for g, m in ref.items():
        np.testing.assert_array_equal(got[g].p, m.p)
        np.testing.assert_array_equal(got[g].t, m.t)
        assert set(got[g].boundaries) == set(m.boundaries)
        for k, facets in m.boundaries.items():
            np.testing.assert_array_equal(got[g].boundaries[k], facets)


def test_non_finite_result_names_the_point_and_the_quantity():
    op = OperatingPoint(2 * np.pi * 5000 / 60, 100.0)
    good = make_point()
    assert ts.finite_result(good, "thermal chain", op) is good
    bad = make_point(overrides={("sun_planet", "backlash_nominal_m"): float("nan")})
    with pytest.raises(InputError, match=r"thermal chain at 5000 rpm, 100 N·m = .non-finite "
                                         r"meshes\['sun_planet'\]\.backlash_nominal_m. is invalid") as exc:
        ts.finite_result(bad, "thermal chain", op)
    assert exc.value.field == "thermal chain at 5000 rpm, 100 N·m"
    assert exc.value.value == "non-finite meshes['sun_planet'].backlash_nominal_m"
    arr = make_point().meshes["planet_ring"].te_m.copy()
    arr[2] = np.inf
    with pytest.raises(InputError, match=r"meshes\['planet_ring'\]\.te_m"):
        ts.finite_result(make_point(overrides={("planet_ring", "te_m"): arr}), "thermal chain", op)


def test_disabled_cache_has_no_cached_points(case):
    op = case.operating_point
    assert ts._cached(case, op, ChainSettings(size_factor=4.0), Cache(None)) is None


class _Recorder:
    """Stands in for the chain job: returns a result tagged with its operating point."""

    def __init__(self):
        self.calls = []

    def __call__(self, case, op, settings, root):
        self.calls.append((op, root))
        tag = op.sun_speed_rad_per_s + 1e-3 * op.sun_torque_n_m
        return make_point(overrides={("top", "oil_temperature_k"): tag}), []


def test_disabled_cache_runs_every_point_in_this_process(case, monkeypatch):
    rec = _Recorder()
    monkeypatch.setattr(ts, "_chain_job", rec)
    ops = [OperatingPoint(100.0, 50.0), OperatingPoint(200.0, 50.0), OperatingPoint(100.0, 50.0)]
    out = ts.run_thermal_points(case, ChainSettings(size_factor=4.0), Cache(None), ops, workers=4)
    # duplicates run once, results come back in the order asked, root None for a disabled cache
    assert [c[0] for c in rec.calls] == ops[:2] and all(c[1] is None for c in rec.calls)
    assert [r.oil_temperature_k for r in out] == [100.05, 200.05, 100.05]


def test_dask_scheduler_path_keeps_the_order_of_the_points(case, monkeypatch, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    rec = _Recorder()
    monkeypatch.setattr(ts, "_chain_job", rec)  # submitted by name at call time (a serialised copy runs)
    ops = [OperatingPoint(300.0, 80.0), OperatingPoint(100.0, 80.0), OperatingPoint(200.0, 120.0)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        client = distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None)
    try:
        out = ts.run_thermal_points(case, ChainSettings(size_factor=4.0), Cache(tmp_path), ops, scheduler=client)
        # tag = speed + 1e-3 torque, by construction of the recorder
        assert [r.oil_temperature_k for r in out] == [300.08, 100.08, 200.12]
        assert client.status == "running"  # a client handed in is not closed by the call
        # an address: the call makes its own client and closes it, the cluster stays up
        out = ts.run_thermal_points(case, ChainSettings(size_factor=4.0), Cache(tmp_path), ops[:1],
                                    scheduler=client.scheduler.address)
        assert [r.oil_temperature_k for r in out] == [300.08]
        assert client.status == "running"
    finally:
        client.close()
