"""Wiring of the pipeline stages, with the expensive parts (FE chain, gmsh, dynamics) replaced.

run_thermal_sweep (which operating points, which results back to which sweep), the worker's
mesh store and warning hand-back (_chain_job), the reference-point sensitivity (which variants
run, at which point, with which case), the torque sweeps' base parameters (_torque_base), the
plane-vs-3D reference point and statement call, and the validity probe of both meshes. Every
expected value is written by hand below; speeds in rad/s, torques in N·m, temperatures in K.
"""
import dataclasses
import warnings
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.analytic.tooth_compliance import SainsotRangeWarning
from planetherm.case import OperatingPoint, Sweeps
from planetherm.errors import InputError, ModelValidityWarning
from planetherm.validation import dynamics_stage as dstage
from planetherm.validation import plane_vs_3d as pv
from planetherm.validation import sensitivity as sens
from planetherm.validation import thermal_sweep as ts
from planetherm.validation.cache import Cache
from planetherm.validation.chain_result import ChainResult, MeshResult
from planetherm.validation.thermal_chain import ChainSettings
from planetherm.validation.validity import ModelWarnings, probe_case

from test_dynamics_stage import filled

# a case whose two conditions share no value: the speed sweep's torque (150 N·m) is no torque of
# the torque sweep and the torque sweep's speed (250 rad/s) no speed of the speed sweep, and
# speed ≠ torque everywhere, so a swapped or misplaced value changes an operating point
SWEEPS = Sweeps(speed_torque_n_m=150.0, speed_rad_per_s=(100.0, 200.0, 300.0),
                torque_speed_rad_per_s=250.0, torque_n_m=(50.0, 80.0))


@pytest.fixture(scope="module")
def ref_case():
    return planetherm.load_case()


@pytest.fixture(scope="module")
def case(ref_case):
    return dataclasses.replace(ref_case, sweeps=SWEEPS)


# --- 1. run_thermal_sweep ---------------------------------------------------------------------

class _PointsRecorder:
    """Stands in for run_thermal_points: records the call, returns one distinct tag per point."""

    def __init__(self):
        self.calls = []

    def __call__(self, case, settings, cache, ops, workers=None, scheduler=None):
        self.calls.append(dict(case=case, settings=settings, cache=cache, ops=list(ops), workers=workers,
                               scheduler=scheduler))
        return [("result", i, op) for i, op in enumerate(ops)]


def test_thermal_sweep_runs_both_conditions_of_the_case_and_splits_the_results(case, monkeypatch):
    rec = _PointsRecorder()
    monkeypatch.setattr(ts, "run_thermal_points", rec)
    settings, cache = ChainSettings(size_factor=4.0), Cache(None)
    s_sw, t_sw = ts.run_thermal_sweep(case, settings, cache, workers=3, scheduler="tcp://nowhere:1")
    # SWEEPS: speeds 100, 200, 300 rad/s at 150 N·m, then torques 50, 80 N·m at 250 rad/s
    ops = [OperatingPoint(100.0, 150.0), OperatingPoint(200.0, 150.0), OperatingPoint(300.0, 150.0),
           OperatingPoint(250.0, 50.0), OperatingPoint(250.0, 80.0)]
    assert len(rec.calls) == 1
    call = rec.calls[0]
    assert call["ops"] == ops
    assert call["case"] is case and call["settings"] is settings and call["cache"] is cache
    assert call["workers"] == 3 and call["scheduler"] == "tcp://nowhere:1"
    # each sweep gets its own results in order: the first three are the speed sweep's
    assert s_sw.variable == "speed" and t_sw.variable == "torque"
    assert s_sw.points == tuple(("result", i, ops[i]) for i in range(3))
    assert t_sw.points == (("result", 3, ops[3]), ("result", 4, ops[4]))
    assert s_sw.x.dtype == np.float64 and t_sw.x.dtype == np.float64
    np.testing.assert_array_equal(s_sw.x, [100.0, 200.0, 300.0])
    np.testing.assert_array_equal(t_sw.x, [50.0, 80.0])


def test_thermal_sweep_of_the_reference_case_uses_its_sweeps(ref_case, monkeypatch):
    rec = _PointsRecorder()
    monkeypatch.setattr(ts, "run_thermal_points", rec)
    s_sw, t_sw = ts.run_thermal_sweep(ref_case, ChainSettings(size_factor=4.0), Cache(None))
    rpm = 2 * np.pi / 60  # rad/s per rpm
    # reference case (core/data, docs): speeds 1000 … 20000 rpm at 100 N·m; 100 … 360 N·m at 5000 rpm
    speeds = [n * rpm for n in (1000., 2000., 3000., 5000., 7500., 10000., 12500., 15000., 17500., 20000.)]
    torques = [100., 140., 180., 220., 260., 300., 360.]
    got = rec.calls[0]["ops"]
    assert len(got) == 10 + 7
    for op, w in zip(got[:10], speeds):
        assert op.sun_speed_rad_per_s == pytest.approx(w, rel=1e-12) and op.sun_torque_n_m == 100.0
    for op, t in zip(got[10:], torques):
        assert op.sun_speed_rad_per_s == pytest.approx(5000 * rpm, rel=1e-12) and op.sun_torque_n_m == t
    assert rec.calls[0]["workers"] is None and rec.calls[0]["scheduler"] is None
    assert len(s_sw.points) == 10 and len(t_sw.points) == 7
    assert [p[1] for p in t_sw.points] == list(range(10, 17))


def test_explicit_speeds_and_torques_override_the_case_sweeps(case, monkeypatch):
    rec = _PointsRecorder()
    monkeypatch.setattr(ts, "run_thermal_points", rec)
    # integers: x must be the given values as floats
    s_sw, t_sw = ts.run_thermal_sweep(case, ChainSettings(size_factor=4.0), Cache(None),
                                      speeds_rad_per_s=[120, 400], torques_n_m=[30, 60, 90])
    # the conditions' fixed values stay the case's: 150 N·m for the speeds, 250 rad/s for the torques
    ops = [OperatingPoint(120.0, 150.0), OperatingPoint(400.0, 150.0),
           OperatingPoint(250.0, 30.0), OperatingPoint(250.0, 60.0), OperatingPoint(250.0, 90.0)]
    assert rec.calls[0]["ops"] == ops
    assert s_sw.x.dtype == np.float64 and t_sw.x.dtype == np.float64
    np.testing.assert_array_equal(s_sw.x, [120.0, 400.0])
    np.testing.assert_array_equal(t_sw.x, [30.0, 60.0, 90.0])
    assert [p[1] for p in s_sw.points] == [0, 1] and [p[1] for p in t_sw.points] == [2, 3, 4]
    # only one overridden: the other comes from the case
    ts.run_thermal_sweep(case, ChainSettings(size_factor=4.0), Cache(None), torques_n_m=[30.0, 60.0])
    assert rec.calls[1]["ops"] == [OperatingPoint(100.0, 150.0), OperatingPoint(200.0, 150.0),
                                   OperatingPoint(300.0, 150.0), OperatingPoint(250.0, 30.0),
                                   OperatingPoint(250.0, 60.0)]
    ts.run_thermal_sweep(case, ChainSettings(size_factor=4.0), Cache(None), speeds_rad_per_s=[120.0])
    assert rec.calls[2]["ops"] == [OperatingPoint(120.0, 150.0), OperatingPoint(250.0, 50.0),
                                   OperatingPoint(250.0, 80.0)]


@pytest.mark.parametrize("field, given", [("speeds_rad_per_s", [400.0, 120.0]), ("torques_n_m", [30.0, 30.0]),
                                          ("speeds_rad_per_s", [])])
def test_explicit_sweeps_that_are_not_increasing_are_refused(case, monkeypatch, field, given):
    """The dynamics interpolate a sweep's tables in x (np.interp needs increasing x): an unsorted,
    repeated or empty list is an InputError naming the argument, before any chain runs."""
    rec = _PointsRecorder()
    monkeypatch.setattr(ts, "run_thermal_points", rec)
    with pytest.raises(InputError, match=f"{field} = .* is invalid: allowed one or more strictly increasing"):
        ts.run_thermal_sweep(case, ChainSettings(size_factor=4.0), Cache(None), **{field: given})
    assert rec.calls == []


# --- 2. _chain_job ----------------------------------------------------------------------------

class _Worker:
    """build_meshes and thermal_point of a worker, replaced: a new stand-in mesh set per build;
    the chain asks for its meshes twice and raises model-validity warnings (one of them twice)."""

    def __init__(self, use_meshes=True):
        self.built, self.seen, self.use_meshes = [], [], use_meshes

    def build(self, gearset, size_factor, sector=False):
        self.built.append((gearset, size_factor, sector))
        return {"stand-in meshes": len(self.built)}

    def point(self, case, op, settings, cache, meshes_fn):
        got = (meshes_fn(), meshes_fn()) if self.use_meshes else None
        self.seen.append(dict(op=op, root=cache.root, meshes=got))
        warnings.warn("fit A used outside its domain", SainsotRangeWarning)
        warnings.warn("fit A used outside its domain", SainsotRangeWarning)
        warnings.warn("fit B used outside its domain", ModelValidityWarning)
        return ("chain result", op)


@pytest.fixture
def worker(monkeypatch):
    w = _Worker()
    monkeypatch.setattr(ts, "_MESHES", {})
    monkeypatch.setattr(ts, "build_meshes", w.build)
    monkeypatch.setattr(ts, "thermal_point", w.point)
    return w


def test_worker_builds_meshes_once_per_gearset_size_and_sector(case, worker, tmp_path):
    gs = case.gearset
    s4 = ChainSettings(size_factor=4.0, sector=True)
    op1, op2 = OperatingPoint(100.0, 150.0), OperatingPoint(200.0, 150.0)
    res, _ = ts._chain_job(case, op1, s4, str(tmp_path))
    assert res == ("chain result", op1)
    assert worker.built == [(gs, 4.0, True)]
    assert worker.seen[0]["root"] == Path(tmp_path)      # Cache(cache_root) handed to the chain
    m1 = worker.seen[0]["meshes"][0]
    assert m1 == {"stand-in meshes": 1} and worker.seen[0]["meshes"][1] is m1
    assert ts._MESHES == {(gs, 4.0, True): m1}
    # same key, another point: no new build, the stored meshes are handed over
    ts._chain_job(case, op2, s4, None)
    assert worker.built == [(gs, 4.0, True)]
    assert worker.seen[1]["root"] is None and worker.seen[1]["meshes"][0] is m1
    # a new size factor: rebuilt, and the store holds only the new key
    s2 = ChainSettings(size_factor=2.0, sector=True)
    ts._chain_job(case, op1, s2, None)
    assert worker.built[-1] == (gs, 2.0, True) and len(worker.built) == 2
    assert worker.seen[2]["meshes"][0] == {"stand-in meshes": 2}
    assert list(ts._MESHES) == [(gs, 2.0, True)]
    # sector or whole gears: another key
    ts._chain_job(case, op1, ChainSettings(size_factor=2.0, sector=False), None)
    assert worker.built[-1] == (gs, 2.0, False) and len(worker.built) == 3
    assert list(ts._MESHES) == [(gs, 2.0, False)]
    # another gear set (face width 25 mm instead of 30 mm): another key
    other = dataclasses.replace(case, gearset=dataclasses.replace(gs, face_width_m=0.025))
    ts._chain_job(other, op1, ChainSettings(size_factor=2.0, sector=False), None)
    assert worker.built[-1] == (other.gearset, 2.0, False) and len(worker.built) == 4
    assert worker.seen[4]["meshes"][0] == {"stand-in meshes": 4}
    # back to the first key: the store was cleared, so it is built again
    ts._chain_job(case, op2, s4, None)
    assert worker.built[-1] == (gs, 4.0, True) and len(worker.built) == 5
    assert list(ts._MESHES) == [(gs, 4.0, True)]


def test_worker_builds_no_meshes_when_the_chain_does_not_ask(case, monkeypatch):
    w = _Worker(use_meshes=False)   # a cache hit: thermal_point never calls meshes_fn
    monkeypatch.setattr(ts, "_MESHES", {})
    monkeypatch.setattr(ts, "build_meshes", w.build)
    monkeypatch.setattr(ts, "thermal_point", w.point)
    ts._chain_job(case, OperatingPoint(100.0, 150.0), ChainSettings(size_factor=4.0), None)
    assert w.built == [] and ts._MESHES == {}


def test_worker_returns_each_model_validity_warning_once(case, worker):
    with warnings.catch_warnings(record=True) as outside:
        warnings.simplefilter("always")
        res, found = ts._chain_job(case, OperatingPoint(100.0, 150.0), ChainSettings(size_factor=4.0), None)
    # collected, in order of first appearance, the repeated one once; none escapes the worker
    assert found == [(SainsotRangeWarning, "fit A used outside its domain"),
                     (ModelValidityWarning, "fit B used outside its domain")]
    assert [x for x in outside if issubclass(x.category, ModelValidityWarning)] == []
    assert res == ("chain result", OperatingPoint(100.0, 150.0))


# --- 3. reference_point_sensitivity -----------------------------------------------------------

def _score(case):
    """A number that each thermal input of the case moves by its own amount (weights by hand)."""
    m = case.model
    return (1000 * m.convection_factor + 100 * m.friction_factor + 10 * (m.mist_property_rule == "dilute")
            + 1 * (m.flank_length_scale == "tooth_depth") + 10000 * case.lubricant.oil_volume_fraction)


def _result_of(s):
    """A stand-in chain result whose k-th OUTPUTS value (k = 1 … 9, in their units) is k·s."""
    gears = {g: SimpleNamespace(flank_mean_temperature_k=273.15 + k * s)
             for k, g in ((1, "sun"), (2, "planet"), (3, "ring"))}
    meshes = {m: SimpleNamespace(backlash_change_m=np.array([0.5e-6 * kb * s, -1e-6 * kb * s]),
                                 stiffness_hot_n_per_m=1e6 * kh * s, stiffness_coupled_n_per_m=1e6 * kc * s)
              for m, kb, kh, kc in (("sun_planet", 4, 6, 8), ("planet_ring", 5, 7, 9))}
    return SimpleNamespace(gears=gears, meshes=meshes)


def test_reference_sensitivity_runs_each_thermal_variant_at_the_reference_point(case):
    calls = []

    def run_points(c, ops):
        calls.append((c, list(ops)))
        return [_result_of(_score(c))]

    out = sens.reference_point_sensitivity(case, ChainSettings(size_factor=4.0), Cache(None), run_points)
    # the reference point: condition 2's speed (250 rad/s) at condition 1's torque (150 N·m)
    assert all(ops == [OperatingPoint(250.0, 150.0)] for _, ops in calls)
    # base + the thermal variants of the reference model (volume mist, pitch-radius length,
    # factors 1, oil fraction 1 %): dilute; tooth depth; ×0.5, ×2; 0.7, 1.3; 0.5 %, 5 % = 1 + 8 runs
    # (the two damping-ratio and two static-TE variants are dynamics inputs: not run)
    assert len(calls) == 9 and len(out.variants) == 8
    assert calls[0][0] is case
    model, lub = case.model, case.lubricant
    expected_cases = [
        dataclasses.replace(case, model=dataclasses.replace(model, mist_property_rule="dilute")),
        dataclasses.replace(case, model=dataclasses.replace(model, flank_length_scale="tooth_depth")),
        dataclasses.replace(case, model=dataclasses.replace(model, convection_factor=0.5)),
        dataclasses.replace(case, model=dataclasses.replace(model, convection_factor=2.0)),
        dataclasses.replace(case, model=dataclasses.replace(model, friction_factor=0.7)),
        dataclasses.replace(case, model=dataclasses.replace(model, friction_factor=1.3)),
        dataclasses.replace(case, lubricant=dataclasses.replace(lub, oil_volume_fraction=0.005)),
        dataclasses.replace(case, lubricant=dataclasses.replace(lub, oil_volume_fraction=0.05))]
    assert [c for c, _ in calls[1:]] == expected_cases
    # each row's variant is the one whose case was run (its section.key = value)
    assert [(v.section, v.key, v.value) for v, _ in out.variants] == [
        ("model", "mist_property_rule", "dilute"), ("model", "flank_length_scale", "tooth_depth"),
        ("model", "convection_factor", 0.5), ("model", "convection_factor", 2.0),
        ("model", "friction_factor", 0.7), ("model", "friction_factor", 1.3),
        ("lubricant", "oil_volume_fraction", 0.005), ("lubricant", "oil_volume_fraction", 0.05)]
    # base score 1000·1 + 100·1 + 0 + 0 + 10000·0.01 = 1200 (_score); output k is k·1200
    names = list(sens.OUTPUTS)
    assert list(out.base) == names
    for k, name in enumerate(names, start=1):
        assert out.base[name] == pytest.approx(k * 1200.0, rel=1e-9), name
    # the variant's own outputs: dilute mist scores 1210, so output k is k·1210
    v, vals = out.variants[0]
    assert v.value == "dilute"
    assert [vals[n] for n in names] == pytest.approx([k * 1210.0 for k in range(1, 10)], rel=1e-9)


def test_reference_sensitivity_rows_are_the_hand_differences(case):
    def run_points(c, ops):
        return [_result_of(_score(c))]

    rows = sens.reference_point_sensitivity(case, ChainSettings(size_factor=4.0), Cache(None), run_points).rows()
    # input, end, then k·(score − 1200) for outputs k = 1 … 9 (_score's weights)
    deltas = [("mist property rule", "dilute suspension", 10.0), ("flank length scale", "tooth depth", 1.0),
              ("convection coefficients", "× 0.5", -500.0), ("convection coefficients", "× 2", 1000.0),
              ("friction", "− 30 %", -30.0), ("friction", "+ 30 %", 30.0),
              ("oil fraction", "0.5 %", -50.0), ("oil fraction", "5 %", 400.0)]
    assert len(rows) == len(deltas)
    for row, (inp, end, d) in zip(rows, deltas):
        assert row[:2] == [inp, end]
        assert len(row) == 2 + 9
        assert row[2:] == pytest.approx([k * d for k in range(1, 10)], rel=1e-9, abs=1e-9), (inp, end)


# --- 4. _torque_base --------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class _Params:
    """Stands in for PlanetaryParameters: the three fields _torque_base replaces, and a tag."""

    tag: str
    omega: float = 1.0
    reference_stiffness_n_per_m: float | None = None
    reference_length_m: float | None = None


def test_torque_base_is_the_lowest_torque_point_at_the_given_omega_with_the_base_scales(case, monkeypatch):
    calls = []

    def original(c, point, torque_n_m):
        calls.append((c, point, torque_n_m))
        # scales of its own, which must not survive: the torque systems share the base's Ω scale
        return _Params(f"from {point}", omega=9.0, reference_stiffness_n_per_m=9.9e8, reference_length_m=9.9e-5)

    monkeypatch.setattr(dstage, "original_parameters", original)
    # unsorted, so that the lowest torque (100 N·m) is neither the first nor the last point
    sweep = ts.ThermalSweep("torque", np.array([300.0, 100.0, 200.0]), ("at 300", "at 100", "at 200"))
    base = SimpleNamespace(reference_stiffness=4.2e8, reference_length=3.5e-5)
    tb = dstage._torque_base(case, base, sweep, 0.7)
    assert calls == [(case, "at 100", 100.0)] and type(calls[0][2]) is float
    assert tb == _Params("from at 100", omega=0.7, reference_stiffness_n_per_m=4.2e8, reference_length_m=3.5e-5)


def _cold_point(k_sp, k_pr, b_sp, b_pr):
    """A chain result with only the cold quantities original_parameters reads (one harmonic each)."""
    meshes = {m: filled(MeshResult, mesh=m, stiffness_cold_n_per_m=k, stiffness_cold_cos_n_per_m=np.array([0.1 * k]),
                             stiffness_cold_sin_n_per_m=np.array([0.0]), half_backlash_cold_m=b)
              for m, k, b in (("sun_planet", k_sp, b_sp), ("planet_ring", k_pr, b_pr))}
    return filled(ChainResult, meshes=meshes)


def test_torque_base_with_the_real_parameters_takes_the_lowest_torque_cold_point(case):
    pts = (_cold_point(5.0e8, 7.0e8, 40e-6, 30e-6), _cold_point(5.5e8, 7.5e8, 45e-6, 35e-6))
    sweep = ts.ThermalSweep("torque", np.array([200.0, 120.0]), pts)   # 120 N·m is the second point
    base = SimpleNamespace(reference_stiffness=4.2e8, reference_length=3.5e-5)
    tb = dstage._torque_base(case, base, sweep, 0.45)
    assert tb.sun_torque_n_m == 120.0 and tb.omega == 0.45
    # the 120 N·m point's cold stiffness and half backlash, per mesh
    assert tb.sun_planet.stiffness.mean_n_per_m == 5.5e8 and tb.planet_ring.stiffness.mean_n_per_m == 7.5e8
    assert tb.sun_planet.stiffness.cos_n_per_m == pytest.approx((5.5e7,), rel=1e-12)
    assert tb.sun_planet.half_backlash_m == 45e-6 and tb.planet_ring.half_backlash_m == 35e-6
    # Ω and length scales of the base (not 5.5e8 N/m and 45 µm of the point itself)
    assert tb.reference_stiffness == 4.2e8 and tb.reference_length == 3.5e-5


# --- 5. plane vs 3D: reference point and statement call ---------------------------------------

def test_reference_operating_point_is_the_speed_sweep_point_nearest_condition_2s_speed(case):
    # condition 2 at 250 rad/s: |240 − 250| = 10 < |270 − 250| = 20, neither first nor last point
    sweep = ts.ThermalSweep("speed", np.array([100.0, 240.0, 270.0, 400.0]), ("a", "b", "c", "d"))
    op = pv.reference_operating_point(case, sweep)
    assert op == OperatingPoint(240.0, 150.0)   # at condition 1's torque, 150 N·m
    assert type(op.sun_speed_rad_per_s) is float


def test_statement_runs_the_three_models_and_passes_the_inlet_temperature(case, monkeypatch):
    hot = dataclasses.replace(case, lubricant=dataclasses.replace(case.lubricant, inlet_temperature_k=330.0))
    got = {}

    def model_results(c, op, size_factor, layers, ring_mounting, cache):
        got["models"] = (c, op, size_factor, layers, ring_mounting, cache)
        return "stress", "strain", "solid"

    def statement(*args):
        got["statement"] = args
        return "the statement"

    monkeypatch.setattr(pv, "model_results", model_results)
    monkeypatch.setattr(pv, "statement_from_results", statement)
    op, cache = OperatingPoint(240.0, 150.0), Cache(None)
    assert pv.plane_vs_3d_statement(hot, op, cache, size_factor=0.75, layers=3, ring_mounting="radial") \
        == "the statement"
    assert got["models"] == (hot, op, 0.75, 3, "radial", cache)
    assert got["statement"] == ("stress", "strain", "solid", op, 330.0, 0.75, 3, "radial")
    # defaults (module notes): size factor 1, 8 layers, the ring clamped
    pv.plane_vs_3d_statement(hot, op, cache)
    assert got["models"] == (hot, op, 1.0, 8, "clamped", cache)
    assert got["statement"] == ("stress", "strain", "solid", op, 330.0, 1.0, 8, "clamped")


# --- 6. validity probe ------------------------------------------------------------------------

def test_probe_evaluates_the_cold_stiffness_of_both_meshes(ref_case, monkeypatch):
    calls = []

    def cycle(gearset, mesh, mats, **kw):
        calls.append((gearset, mesh, mats, kw))
        warnings.warn(f"fit used outside its domain on {mesh}", SainsotRangeWarning)

    monkeypatch.setattr(an, "mesh_stiffness_cycle", cycle)
    with ModelWarnings() as w:
        probe_case(ref_case)
    # one material for the three gears; cold (no temperature given); both meshes, each warning kept
    mats = {"sun": ref_case.material, "planet": ref_case.material, "ring": ref_case.material}
    assert calls == [(ref_case.gearset, "sun_planet", mats, {}), (ref_case.gearset, "planet_ring", mats, {})]
    assert w.found == [(SainsotRangeWarning, "fit used outside its domain on sun_planet"),
                       (SainsotRangeWarning, "fit used outside its domain on planet_ring")]


def test_probe_reports_the_sainsot_fit_of_the_reference_case_on_both_meshes(ref_case):
    # pyproject's filterwarnings note: the reference case uses the Sainsot fit slightly outside its
    # domain; the fillet geometry differs between the external and the internal mesh, so the two
    # meshes give two distinct messages
    with ModelWarnings() as w:
        probe_case(ref_case)
    assert len(w.found) == 2 and all(c is SainsotRangeWarning for c, _ in w.found)
    assert all("h_f" in m for _, m in w.found)
