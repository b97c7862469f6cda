"""Sweep reliability: damaged checkpoints healed, locks, errors through pools, worker-count independence.

References are the same sweep computed uninterrupted in one process (bit for bit, no tolerance):
a checkpoint that is served must be that exact point, a recomputed one must equal it.
"""
import json
import os
import pickle
import warnings

import numpy as np
import pytest

from planetherm.dynamics import PlanetarySweep, bifurcation
from planetherm.dynamics.checkpoints import CheckpointWarning
from planetherm.errors import InputError
from planetherm.workers import folder_lock

from dynamics_helpers import rattling_parameters

FAST = dict(n_transient=40, n_record=12, n_dense=8)
VALUES = np.linspace(0.8, 1.6, 4)


@pytest.fixture(scope="module")
def factory():
    return PlanetarySweep(rattling_parameters(), "omega")


@pytest.fixture(scope="module")
def reference(factory):
    return bifurcation(factory, VALUES, executor="serial", chunks=2, **FAST)


def _same(a, b):
    assert np.array_equal(a.strobe, b.strobe) and np.array_equal(a.lle, b.lle, equal_nan=True)
    assert a.motion == b.motion and np.array_equal(a.impact_code, b.impact_code)


def _fresh(tmp_path, factory, name="ck"):
    ck = tmp_path / name
    bifurcation(factory, VALUES, executor="serial", chunks=2, checkpoint_dir=str(ck), **FAST)
    return ck


def _flip_byte(path, at=-40):
    raw = bytearray(path.read_bytes())
    raw[at] ^= 0x01
    path.write_bytes(bytes(raw))


DAMAGE = {
    "npz truncated": lambda ck: (ck / "up_00001.npz").write_bytes((ck / "up_00001.npz").read_bytes()[:100]),
    "npz zero bytes": lambda ck: (ck / "up_00001.npz").write_bytes(b""),
    "npz one byte flipped": lambda ck: _flip_byte(ck / "up_00001.npz"),
    "npz swapped with another point": lambda ck: (ck / "up_00001.npz").write_bytes(
        (ck / "up_00002.npz").read_bytes()),
    "json {}": lambda ck: (ck / "up_00001.json").write_text("{}"),
    "json garbage": lambda ck: (ck / "up_00001.json").write_bytes(b"\xff\x00garbage"),
    "json edited lle": lambda ck: (ck / "up_00001.json").write_text(
        json.dumps(dict(json.loads((ck / "up_00001.json").read_text()), lle=123.0))),
    "json of another point": lambda ck: (ck / "up_00001.json").write_text((ck / "up_00002.json").read_text()),
    "npz missing": lambda ck: (ck / "up_00001.npz").unlink(),
}


@pytest.mark.parametrize("kind", list(DAMAGE))
def test_damaged_point_is_discarded_with_a_warning_and_recomputed(tmp_path, factory, reference, kind):
    ck = _fresh(tmp_path, factory)
    DAMAGE[kind](ck)
    with pytest.warns(CheckpointWarning, match="up_00001"):
        again = bifurcation(factory, VALUES, executor="serial", chunks=2, checkpoint_dir=str(ck), **FAST)
    assert again.computed == [1]  # only the damaged point, never served
    _same(again, reference)
    with warnings.catch_warnings():  # healed: the next run serves everything silently
        warnings.simplefilter("error", CheckpointWarning)
        third = bifurcation(factory, VALUES, executor="serial", chunks=2, checkpoint_dir=str(ck), **FAST)
    assert third.computed == []
    _same(third, reference)


@pytest.mark.parametrize("text", [b"", b"garbage", b"[]", b"null", b'{"fingerprint": "x"}'])
def test_garbage_manifest_discards_the_folder_and_recomputes(tmp_path, factory, reference, text):
    ck = _fresh(tmp_path, factory)
    (ck / "sweep_up.json").write_bytes(text)
    with pytest.warns(CheckpointWarning, match="manifest"):
        again = bifurcation(factory, VALUES, executor="serial", chunks=2, checkpoint_dir=str(ck), **FAST)
    assert again.computed == [0, 1, 2, 3]
    _same(again, reference)


def test_stray_temporary_files_are_removed(tmp_path, factory):
    ck = _fresh(tmp_path, factory)
    (ck / "up_00003.npz.tmp999.npz").write_bytes(b"partial")
    bifurcation(factory, VALUES, executor="serial", chunks=2, checkpoint_dir=str(ck), **FAST)
    assert not [n for n in os.listdir(ck) if ".tmp" in n]


def test_a_locked_folder_is_refused(tmp_path, factory):
    ck = tmp_path / "ck"
    with folder_lock(ck, "checkpoint_dir"):
        with pytest.raises(InputError, match="no other run is using") as err:
            bifurcation(factory, VALUES, executor="serial", checkpoint_dir=str(ck), **FAST)
    assert str(os.getpid()) in err.value.hint  # names the holder
    bifurcation(factory, VALUES[:2], executor="serial", checkpoint_dir=str(ck), **FAST)  # released


def test_results_do_not_depend_on_the_worker_count(tmp_path, factory):
    values = np.linspace(0.8, 1.6, 8)
    one = bifurcation(factory, values, executor="process", workers=1, chunks=4, **FAST)
    two = bifurcation(factory, values, executor="process", workers=2, chunks=4, **FAST)
    _same(one, two)
    # a resume with another worker count serves what the first run finished and joins the chains
    ck = tmp_path / "ck"
    part = bifurcation(factory, values, executor="process", workers=2, chunks=4, checkpoint_dir=str(ck),
                       max_new_points=1, **FAST)
    assert len(part.computed) == 4
    rest = bifurcation(factory, values, executor="process", workers=1, chunks=4, checkpoint_dir=str(ck), **FAST)
    assert sorted(rest.computed) == sorted(set(range(8)) - set(part.computed))
    _same(rest, one)


def test_an_empty_sweep_is_an_empty_result(factory):
    res = bifurcation(factory, [], executor="process", workers=2, **FAST)
    assert res.values.size == 0 and res.strobe.shape[0] == 0 and res.complete


def test_default_chunking_is_fixed():
    from planetherm.dynamics.sweep import CHAIN_POINTS, _chunks

    order = np.arange(2 * CHAIN_POINTS + 1)
    parts = _chunks(order, -(-len(order) // CHAIN_POINTS))
    assert [len(p) for p in parts] == [CHAIN_POINTS - 9, CHAIN_POINTS - 10, CHAIN_POINTS - 10]


def test_input_error_pickles_with_every_problem():
    from planetherm.errors import Problem

    err = InputError.from_problems([Problem("gearset.module_mm", "2", "a number (mm)"),
                                    Problem("sweeps.speed_rpm", [1], "from 2 to 200 values", lo=2.0)])
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is InputError and back.problems == err.problems and str(back) == str(err)


class FailsInWorker:
    """Passes the parent's checks, raises InputError in a worker (as a damaged input would)."""

    def __init__(self, factory):
        self.factory, self.parent = factory, os.getpid()

    def __call__(self, value):
        if os.getpid() != self.parent:
            raise InputError("omega", float(value), "a value the worker accepts")
        return self.factory(value)


def test_input_error_survives_the_process_pool(factory):
    with pytest.raises(InputError, match="a value the worker accepts") as err:
        bifurcation(FailsInWorker(factory), VALUES, executor="process", workers=2, chunks=2, **FAST)
    assert err.value.field == "omega"


def test_input_error_survives_dask(factory):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        with pytest.raises(InputError, match="a value the worker accepts"):
            bifurcation(FailsInWorker(factory), VALUES, executor="dask", scheduler=cluster.scheduler_address,
                        chunks=2, **FAST)


@pytest.mark.parametrize("kw, field", [
    (dict(values=[0.8, float("nan")]), "omega"),
    (dict(values=[[0.8, 0.9]]), "values"),
    (dict(parameter_name="bogus"), "parameter"),
    (dict(n_record=0), "n_record"),
    (dict(workers=0), "workers"),
])
def test_sweep_arguments_are_checked_in_the_parent(kw, field):
    vals = kw.pop("values", VALUES)
    name = kw.pop("parameter_name", "omega")
    with pytest.raises(InputError) as err:
        bifurcation(PlanetarySweep(rattling_parameters(), name), vals, executor="process", **{**FAST, **kw})
    assert err.value.field == field
