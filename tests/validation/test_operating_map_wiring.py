"""Operating-map wiring without dynamics: the thermal grid, the map runner and the map's netCDF dataset.

Every reference value is worked out by hand (rpm → rad/s at π/30 rad/s per rpm, median of an even
count = mean of the middle two, force scale k̄ b_c); the chain, the integrator, the plots and the
file writer are replaced by recorders.
"""
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import planetherm
from planetherm.case import Sweeps
from planetherm.dynamics import planetary_parameters
from planetherm.dynamics.operating_map import OperatingMap, PlanetaryOperatingFactory
from planetherm.validation import operating_maps as om
from planetherm.validation.cache import Cache
from planetherm.validation.operating_maps import ThermalMapFactory, run_operating_maps, thermal_grid
from planetherm.validation.pipeline import RunProfile
from planetherm.validation.sweep_data import operating_map_dataset
from planetherm.validation.thermal_sweep import ThermalSweep

# THERMAL_GRID_SPEEDS_RPM = 1000, 3000, 7500, 12500, 20000 rpm at π/30 rad/s per rpm
W1000, W3000, W7500, W12500, W20000 = (100 * math.pi / 3, 100 * math.pi, 250 * math.pi,
                                       1250 * math.pi / 3, 2000 * math.pi / 3)
# = 104.72, 314.16, 785.40, 1309.0, 2094.4 rad/s


def _mesh(speed, torque, sign):
    """Stand-in mesh result whose numbers carry the operating point (sign tells the meshes apart)."""
    return SimpleNamespace(half_backlash_hot_m=sign * speed, stiffness_hot_n_per_m=sign * torque,
                           stiffness_hot_cos_n_per_m=np.array([speed, torque]),
                           stiffness_hot_sin_n_per_m=np.array([sign * 7.0]),
                           stiffness_thermal_n_per_m=sign * (speed + torque),
                           te_cos_m=np.array([sign * 1e-6]), te_sin_m=np.array([sign * 2e-6, sign * 3e-6]))


class ChainRecorder:
    """Fake ``thermal_points``: records every list of operating points, returns stand-in chain results."""

    def __init__(self):
        self.calls = []

    def __call__(self, ops):
        ops = list(ops)
        self.calls.append([(op.sun_speed_rad_per_s, op.sun_torque_n_m) for op in ops])
        return [SimpleNamespace(meshes={"sun_planet": _mesh(op.sun_speed_rad_per_s, op.sun_torque_n_m, 1.0),
                                        "planet_ring": _mesh(op.sun_speed_rad_per_s, op.sun_torque_n_m, -1.0)})
                for op in ops]


# --- thermal_grid ---------------------------------------------------------------------------------

def test_thermal_grid_takes_grid_speeds_inside_the_map_range_plus_its_ends_and_three_torques():
    chain = ChainRecorder()
    # map from 250 to 1500 rad/s (unsorted): 1000 rpm (104.7) and 20000 rpm (2094.4) lie outside
    speeds, torques, rows = thermal_grid(np.array([1500.0, 250.0, 1000.0]),
                                         np.array([260.0, 100.0, 360.0, 140.0]), chain)
    # 250, 3000 rpm, 7500 rpm, 12500 rpm, 1500 (sorted)
    want_w = [250.0, W3000, W7500, W12500, 1500.0]
    np.testing.assert_allclose(speeds, want_w, rtol=1e-12, atol=0)
    # min 100, median of 100, 140, 260, 360 = (140 + 260)/2 = 200 (the mean would be 215), max 360
    np.testing.assert_array_equal(torques, [100.0, 200.0, 360.0])
    assert [t for t, _ in rows] == [100.0, 200.0, 360.0]
    # one chain call per torque, each at every grid speed with that torque
    assert len(chain.calls) == 3
    for call, t in zip(chain.calls, (100.0, 200.0, 360.0)):
        np.testing.assert_allclose([w for w, _ in call], want_w, rtol=1e-12, atol=0)
        assert [q for _, q in call] == [t] * 5
    # each row's tables come from its own torque's points, in speed order (stand-ins carry speed, torque)
    for t, tables in rows:
        tab = dict(tables)
        np.testing.assert_allclose(np.ravel(tab["half_backlash_sp"]), want_w, rtol=1e-12)
        np.testing.assert_allclose(np.ravel(tab["half_backlash_pr"]), [-w for w in want_w], rtol=1e-12)
        assert np.ravel(tab["km_sp"]).tolist() == [t] * 5
        assert np.ravel(tab["km_pr"]).tolist() == [-t] * 5
        np.testing.assert_allclose(np.asarray(tab["cos_sp"]), [[w, t] for w in want_w], rtol=1e-12)
        np.testing.assert_allclose(np.ravel(tab["kt_pr"]), [-(w + t) for w in want_w], rtol=1e-12)
        assert np.asarray(tab["te_sin_sp"]).tolist() == [[2e-6, 3e-6]] * 5


def test_thermal_grid_map_end_on_a_grid_speed_is_kept_once():
    chain = ChainRecorder()
    # map from 2000 rpm (200π/3) to exactly 7500 rpm (250π = the grid speed): 3000, 7500 rpm inside,
    # the upper end equals the grid speed and must appear once
    speeds, torques, _ = thermal_grid([250 * math.pi, 200 * math.pi / 3], [50.0, 80.0], chain)
    np.testing.assert_allclose(speeds, [200 * math.pi / 3, W3000, W7500], rtol=1e-12, atol=0)
    assert len(speeds) == 3
    # two torques: median (50 + 80)/2 = 65
    np.testing.assert_array_equal(torques, [50.0, 65.0, 80.0])


def test_thermal_grid_without_grid_speeds_inside_uses_only_the_ends():
    chain = ChainRecorder()
    # 400–700 rad/s lies between 3000 rpm (314.2) and 7500 rpm (785.4)
    speeds, torques, rows = thermal_grid([700.0, 400.0, 550.0], [120.0], chain)
    np.testing.assert_array_equal(speeds, [400.0, 700.0])
    # one torque: min = median = max = 120 → a single row
    np.testing.assert_array_equal(torques, [120.0])
    assert len(rows) == 1 and rows[0][0] == 120.0
    assert chain.calls == [[(400.0, 120.0), (700.0, 120.0)]]


def test_thermal_grid_coinciding_median_gives_two_torques():
    chain = ChainRecorder()
    # torques 150, 150, 150, 400: median (150 + 150)/2 = 150 = min → torques 150, 400
    # speeds 100–2100 rad/s cover all five grid speeds, 1000 rpm (104.7) just above the lower end
    speeds, torques, rows = thermal_grid([2100.0, 100.0], [150.0, 400.0, 150.0, 150.0], chain)
    np.testing.assert_allclose(speeds, [100.0, W1000, W3000, W7500, W12500, W20000, 2100.0], rtol=1e-12, atol=0)
    np.testing.assert_array_equal(torques, [150.0, 400.0])
    assert [t for t, _ in rows] == [150.0, 400.0]
    assert [sorted({q for _, q in call}) for call in chain.calls] == [[150.0], [400.0]]


def test_thermal_grid_hands_thermal_tables_a_speed_sweep_of_the_points_in_order(monkeypatch):
    seen = []

    def tables(sweep):
        seen.append(sweep)
        return ("tables", len(seen))

    monkeypatch.setattr(om, "thermal_tables", tables)
    returned = []

    def points(ops):
        out = [("point", op.sun_speed_rad_per_s, op.sun_torque_n_m) for op in ops]
        returned.append(out)
        return out

    speeds, torques, rows = thermal_grid([330.0, 900.0], [10.0, 30.0], points)
    # 7500 rpm = 785.4 rad/s is the only grid speed in 330–900 (3000 rpm = 314.2 lies below);
    # torques 10, (10 + 30)/2 = 20, 30
    assert rows == ((10.0, ("tables", 1)), (20.0, ("tables", 2)), (30.0, ("tables", 3)))
    assert len(seen) == 3
    for sweep, pts in zip(seen, returned):
        assert isinstance(sweep, ThermalSweep) and sweep.variable == "speed"
        np.testing.assert_allclose(sweep.x, [330.0, W7500, 900.0], rtol=1e-12, atol=0)
        assert sweep.points == tuple(pts)
    assert [p[2] for p in seen[1].points] == [20.0, 20.0, 20.0]


# --- run_operating_maps ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def base():
    case = planetherm.load_case()
    return planetary_parameters(case.gearset, case.material, sun_torque_n_m=100.0, half_backlash_m=47e-6)


class _Bar:
    def __init__(self, log, **kw):
        self.log, self.kw, self.n, self.updates = log, kw, 0, []

    def __enter__(self):
        self.log.append(self)
        return self

    def __exit__(self, *exc):
        return False

    def update(self, k):
        self.updates.append(k)
        self.n += k


def _run(monkeypatch, tmp_path, base, prof, scheduler=None, workers=None, cache_root="cache"):
    rec = SimpleNamespace(maps=[], datasets=[], writes=[], plots=[], bars=[])

    def fake_map(fac, speeds, torques, **kw):
        m = SimpleNamespace(tag=len(rec.maps))
        rec.maps.append(dict(factory=fac, speeds=np.array(speeds), torques=np.array(torques), kw=kw, map=m,
                             folder_there=Path(kw["checkpoint_dir"]).is_dir()))
        kw["progress"](2, 6)  # two cells done, then five: the bar advances by 2, then 3
        kw["progress"](5, 6)
        return m

    def fake_dataset(m, b, name, title=""):
        ds = ("dataset", m.tag)
        rec.datasets.append(dict(map=m, base=b, name=name, title=title))
        return ds

    monkeypatch.setattr(om, "operating_map", fake_map)
    monkeypatch.setattr("planetherm.validation.sweep_data.operating_map_dataset", fake_dataset)
    monkeypatch.setattr("planetherm.validation.sweep_data.write_netcdf",
                        lambda ds, path: rec.writes.append((ds, Path(path))))
    monkeypatch.setattr("planetherm.dynamics.map_plots.plot_operating_map",
                        lambda m, path, **kw: rec.plots.append(dict(map=m, path=Path(path), kw=kw)))
    monkeypatch.setattr("planetherm.validation.progress.progress",
                        lambda total=None, desc=None, unit="it", **kw: _Bar(rec.bars, total=total, desc=desc, unit=unit))
    # speed sweep at 120 N·m; torque sweep at 200π rad/s = 6000 rpm
    case = SimpleNamespace(sweeps=Sweeps(speed_torque_n_m=120.0, torque_speed_rad_per_s=200 * math.pi))
    chain = ChainRecorder()
    out = run_operating_maps(case, base, [2000.0, 9000.0, 15000.0], [100.0, 400.0], chain, tmp_path / "out",
                             Cache(tmp_path / cache_root if cache_root else None), prof, scheduler=scheduler,
                             workers=workers)
    return out, rec, chain


NAMES = ("original", "study", "backlash", "physical")


def test_run_operating_maps_runs_one_map_per_system_on_the_rpm_grid(monkeypatch, tmp_path, base):
    # diagrams: 50 transient, 30 recorded; maps: 80, 20 → a map cell runs min(50, 80) = 50, min(30, 20) = 20
    prof = RunProfile("t", size_factor=1.0, n_transient=50, n_record=30, map_transient=80, map_record=20)
    out, rec, chain = _run(monkeypatch, tmp_path, base, prof, workers=3)
    assert list(out) == list(NAMES)
    assert [out[n] for n in NAMES] == [r["map"] for r in rec.maps]
    # 2000, 9000, 15000 rpm · π/30
    want_w = [200 * math.pi / 3, 300 * math.pi, 500 * math.pi]
    for r in rec.maps:
        np.testing.assert_allclose(r["speeds"], want_w, rtol=1e-12, atol=0)
        assert r["torques"].tolist() == [100.0, 400.0]
        kw = r["kw"]
        assert kw["executor"] == "process" and kw["scheduler"] is None and kw["workers"] == 3
        assert kw["n_transient"] == 50 and kw["n_record"] == 20
        assert Path(kw["checkpoint_dir"]).parent == tmp_path / "cache" / "maps"
        assert len(Path(kw["checkpoint_dir"]).name) == 24
    # every system checkpoints into its own folder
    assert len({r["kw"]["checkpoint_dir"] for r in rec.maps}) == 4
    # the original system's factory wraps the base parameters, with k̄ and b_c frozen
    fac0 = rec.maps[0]["factory"]
    assert isinstance(fac0, PlanetaryOperatingFactory)
    assert fac0.params.sun_torque_n_m == base.sun_torque_n_m
    assert fac0.params.reference_length_m == 47e-6  # b_c = the given half backlash
    # thermal grid of 2000–15000 rpm: 2000, 3000, 7500, 12500, 15000 rpm; torques 100, 250, 400
    grid_w = [200 * math.pi / 3, W3000, W7500, W12500, 500 * math.pi]
    for r, reading in zip(rec.maps[1:], NAMES[1:]):
        fac = r["factory"]
        assert isinstance(fac, ThermalMapFactory) and fac.reading == reading and fac.base is base
        np.testing.assert_allclose(fac.speeds, grid_w, rtol=1e-12, atol=0)
        assert tuple(fac.torques) == (100.0, 250.0, 400.0)
        assert [t for t, _ in fac.rows] == [100.0, 250.0, 400.0]
    # the chain ran once for the grid (3 torque rows), not once per reading
    assert len(chain.calls) == 3
    # a progress bar per map over 3 × 2 cells, advanced by the cells done
    assert [b.kw["total"] for b in rec.bars] == [6] * 4
    assert [b.kw["desc"] for b in rec.bars] == [f"operating map, {n}" for n in NAMES]
    assert all(b.updates == [2, 3] for b in rec.bars)


def test_run_operating_maps_uses_dask_with_a_scheduler(monkeypatch, tmp_path, base):
    # map periods larger than the diagrams' here: min(50, 300) = 50 transient, min(30, 100) = 30 recorded
    prof = RunProfile("t", size_factor=1.0, n_transient=50, n_record=30, map_transient=300, map_record=100)
    _, rec, _ = _run(monkeypatch, tmp_path, base, prof, scheduler="tcp://127.0.0.1:8786")
    for r in rec.maps:
        assert r["kw"]["executor"] == "dask" and r["kw"]["scheduler"] == "tcp://127.0.0.1:8786"
        assert r["kw"]["n_transient"] == 50 and r["kw"]["n_record"] == 30


def test_run_operating_maps_writes_titled_data_and_figures_with_the_sweep_lines(monkeypatch, tmp_path, base):
    prof = RunProfile("t", size_factor=1.0)
    out, rec, _ = _run(monkeypatch, tmp_path, base, prof)
    titles = {"original": "original system", "study": "thermal reading: study",
              "backlash": "thermal reading: backlash", "physical": "thermal reading: physical"}
    assert [(d["name"], d["title"]) for d in rec.datasets] == [(n, f"operating map, {titles[n]}") for n in NAMES]
    assert all(d["base"] is base for d in rec.datasets)
    assert [d["map"] for d in rec.datasets] == [out[n] for n in NAMES]
    data = tmp_path / "out" / "data"
    assert rec.writes == [(("dataset", i), data / f"operating_map_{n}.nc") for i, n in enumerate(NAMES)]
    figs = tmp_path / "out" / "figures"
    assert [p["path"] for p in rec.plots] == [figs / f"operating_map_{n}.{ext}" for n in NAMES for ext in ("png", "svg")]
    assert [p["map"] for p in rec.plots] == [out[n] for n in NAMES for _ in (0, 1)]
    for p in rec.plots:
        assert p["kw"]["torque_line_n_m"] == 120.0
        # 200π rad/s · 30/π = 6000 rpm
        assert p["kw"]["speed_line_rpm"] == pytest.approx(6000.0, rel=1e-12)
    assert [p["kw"]["title"] for p in rec.plots] == [f"Operating map — {titles[n]}" for n in NAMES for _ in (0, 1)]


# --- operating_map_dataset ------------------------------------------------------------------------

def _small_map(complete=False):
    # 2 torques × 3 speeds; motion codes into (P1, Pk, QP, chaos, failed), -1 missing
    return OperatingMap(
        speeds_rad_per_s=np.array([100.0, 200.0, 300.0]), torques_n_m=np.array([50.0, 150.0]),
        motion=np.array([[0, 1, -1], [2, 3, 4]]), period=np.array([[1, 3, 0], [0, 0, 0]]),
        lle_per_period=np.array([[-0.2, -0.1, np.nan], [0.0, 0.3, -0.05]]),
        # (torque, speed, mesh) codes into (none, tangential, single-sided, double-sided), -1 no data
        impact_code=np.array([[[0, 1], [2, 3], [-1, -1]], [[3, 2], [1, 0], [0, 3]]]),
        complete=complete)


# stand-in scales: Ω = ω_s/400, b_c = 40 µm, k̄ = 2.5e8 N/m, ω_n = 12000 rad/s, m_e = 1.7 kg
BASE = SimpleNamespace(omega_from_sun_speed=lambda w: w / 400.0, reference_length=4e-5,
                       reference_stiffness=2.5e8, natural_frequency_rad_per_s=12000.0, equivalent_mass_kg=1.7)


def test_operating_map_dataset_labels_motion_and_impact_codes():
    ds = operating_map_dataset(_small_map(), BASE, "study", "operating map, thermal reading: study")
    for v in ("motion_code", "motion", "period", "lle_per_period"):
        assert ds[v].dims == ("torque", "speed"), v
    assert ds["impact_code"].dims == ("torque", "speed", "mesh")
    assert ds["motion_code"].values.tolist() == [[0, 1, -1], [2, 3, 4]]
    assert ds["motion_code"].dtype == np.int64 and ds["period"].dtype == np.int64
    assert ds["impact_code"].dtype == np.int64
    # code → MOTION_TYPES[code], -1 → "missing"
    assert ds["motion"].values.tolist() == [["P1", "Pk", "missing"], ["QP", "chaos", "failed"]]
    a = ds["motion_code"].attrs
    assert a["flag_values"].tolist() == [0, 1, 2, 3, 4]
    assert a["flag_meanings"] == "P1 Pk QP chaos failed"
    assert ds["period"].values.tolist() == [[1, 3, 0], [0, 0, 0]]
    np.testing.assert_array_equal(ds["lle_per_period"].values, [[-0.2, -0.1, np.nan], [0.0, 0.3, -0.05]])
    assert ds["impact_code"].values.tolist() == [[[0, 1], [2, 3], [-1, -1]], [[3, 2], [1, 0], [0, 3]]]
    # planet-ring mesh (index 1) at torque 150 N·m (index 1), speed 100 rad/s (index 0): code 2
    assert int(ds["impact_code"].sel(torque=150.0, speed=100.0, mesh="planet_ring")) == 2
    ia = ds["impact_code"].attrs
    assert ia["flag_values"].tolist() == [0, 1, 2, 3]
    # IMPACT_STATES with '-' → '_' (CF flag meanings are single words)
    assert ia["flag_meanings"] == "none tangential single_sided double_sided"


def test_operating_map_dataset_coordinates_scales_and_attrs():
    ds = operating_map_dataset(_small_map(complete=False), BASE, "study", "operating map, thermal reading: study")
    assert ds["torque"].values.tolist() == [50.0, 150.0]
    assert ds["speed"].values.tolist() == [100.0, 200.0, 300.0]
    assert ds["speed_rpm"].dims == ("speed",) and ds["omega"].dims == ("speed",)
    # rpm = rad/s · 30/π: 3000/π, 6000/π, 9000/π = 954.93, 1909.86, 2864.79 rpm
    np.testing.assert_allclose(ds["speed_rpm"].values, [3000 / math.pi, 6000 / math.pi, 9000 / math.pi],
                               rtol=1e-12, atol=0)
    # Ω from the base: 100/400, 200/400, 300/400
    np.testing.assert_allclose(ds["omega"].values, [0.25, 0.5, 0.75], rtol=1e-12, atol=0)
    assert ds["mesh"].values.tolist() == ["sun_planet", "planet_ring"]
    # scales (docs/model.md §9): b_c, ω_n, k̄, m_e and the force scale k̄ b_c = 2.5e8 · 4e-5 = 1e4 N
    assert float(ds["characteristic_length_m"]) == 4e-5
    assert float(ds["natural_frequency_rad_per_s"]) == 12000.0
    assert float(ds["reference_stiffness_n_per_m"]) == 2.5e8
    assert float(ds["equivalent_mass_kg"]) == 1.7
    assert float(ds["force_scale_n"]) == pytest.approx(1e4, rel=1e-12)
    units = {"torque": "N m", "speed": "rad/s", "speed_rpm": "rpm", "omega": "1", "mesh": "1",
             "motion_code": "1", "motion": "1", "period": "1", "lle_per_period": "1", "impact_code": "1",
             "characteristic_length_m": "m", "natural_frequency_rad_per_s": "rad/s",
             "reference_stiffness_n_per_m": "N/m", "equivalent_mass_kg": "kg", "force_scale_n": "N"}
    assert sorted(units) == sorted(list(ds.data_vars) + list(ds.coords))
    for k, u in units.items():
        assert ds[k].attrs["units"] == u, k
        assert ds[k].attrs["long_name"], k
    assert ds.attrs["title"] == "operating map, thermal reading: study"
    assert ds.attrs["system"] == "study"
    assert ds.attrs["complete"] == 0 and type(ds.attrs["complete"]) is int
    assert ds.attrs["conventions"] == "units: UDUNITS; docs/model.md section 9"


def test_operating_map_dataset_title_falls_back_to_the_name_and_complete_is_one():
    ds = operating_map_dataset(_small_map(complete=True), BASE, "original")
    assert ds.attrs["title"] == "original" and ds.attrs["system"] == "original"
    assert ds.attrs["complete"] == 1 and type(ds.attrs["complete"]) is int


def test_a_disabled_cache_checkpoints_each_map_in_a_temporary_folder(monkeypatch, tmp_path, base):
    """Cache(None): nothing to resume, but each map still counts its finished cells in a folder
    of its own that exists while it runs (the progress bar reads it) and is gone afterwards."""
    prof = RunProfile("t", size_factor=1.0, n_transient=50, n_record=30, map_transient=80, map_record=20)
    out, rec, _ = _run(monkeypatch, tmp_path, base, prof, cache_root=None)
    folders = [Path(r["kw"]["checkpoint_dir"]) for r in rec.maps]
    assert len(set(folders)) == 4 and all(r["folder_there"] for r in rec.maps)
    assert not any(f.exists() for f in folders)
    assert not (tmp_path / "cache").exists()
