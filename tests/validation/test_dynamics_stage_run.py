"""run_dynamics_stage as wiring: which system runs over which values at which operating point.

The bifurcation runs are stubbed (a recorder returning LLE = Ω, so the "rich" Ω is the largest
Ω inside the thermal data), and the thermal chain is a recorder of the operating points asked
for. Each thermal point carries its own cold half backlash, so the point a base system was built
from can be read off it. Reference values by hand from docs/model.md §1 and §9:
Ω = ω_m/ω_n with ω_m = z_r ω_s/(1 + z_r/z_s) (24/96 teeth: ω_m = 19.2 ω_s).
"""
import dataclasses
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.dynamics import PlanetarySweep
from planetherm.validation import dynamics_stage as ds
from planetherm.validation import sweep_data
from planetherm.validation.cache import Cache
from planetherm.validation.pipeline import RunProfile
from planetherm.validation.thermal_sweep import ThermalSweep

from test_dynamics_stage import _analytic_point, with_meshes

MESH_RATIO = 96 / (1 + 96 / 24)  # ω_m/ω_s of the 24/96 set = 19.2
SPEEDS = (300.0, 500.0, 900.0)  # rad/s; 500 is nearest to the case's torque-sweep speed 523.6
TORQUES = (100.0, 200.0, 360.0)  # N·m; median 200 ≠ mean 220
PROF = RunProfile("wiring", size_factor=3.0, omega_points=40, torque_points=5, n_transient=7, n_record=3)


def _marked(point, half_backlash_cold_m):
    return with_meshes(point, half_backlash_cold_m=half_backlash_cold_m)


@pytest.fixture(scope="module")
def point():
    case = planetherm.load_case()
    return _analytic_point(case, an.case_materials(case), 0.0)


def _run(point, tmp_path, monkeypatch, thermal_omega, scheduler=None, panels=False, motion=None,
         cache_root="cache"):
    case = planetherm.load_case()
    case = dataclasses.replace(case, dynamics=dataclasses.replace(case.dynamics, thermal_omega=thermal_omega))
    speed_sweep = ThermalSweep("speed", np.array(SPEEDS), tuple(_marked(point, hb) for hb in (40e-6, 41e-6, 42e-6)))
    torque_sweep = ThermalSweep("torque", np.array(TORQUES), tuple(_marked(point, hb) for hb in (50e-6, 51e-6, 52e-6)))
    asked, runs = [], []

    def thermal_points(ops):
        asked.append(list(ops))
        return [_marked(point, 60e-6) for _ in ops]

    def bifurcation(factory, values, **kw):
        values = np.asarray(values, float)
        runs.append(SimpleNamespace(factory=factory, values=values, folder_there=Path(kw["checkpoint_dir"]).is_dir(),
                                    **kw))
        labels = ["P1"] * values.size if motion is None else motion(values.size)
        return SimpleNamespace(values=values, motion=labels, lle_per_period=values.copy())

    monkeypatch.setattr(ds, "bifurcation", bifurcation)
    monkeypatch.setattr(sweep_data, "bifurcation_dataset", lambda *a, **k: None)
    monkeypatch.setattr(sweep_data, "write_netcdf", lambda *a, **k: None)
    cache = Cache(tmp_path / cache_root if cache_root else None)
    stage = ds.run_dynamics_stage(case, PROF, speed_sweep, torque_sweep, tmp_path, cache,
                                  thermal_points, scheduler=scheduler, workers=1, panels=panels)
    return case, stage, asked, runs


def _names():
    return [f"{sweep}_{system}" for sweep in ("omega", "torque", "torque_rich") for system in ("original",) + ds.READINGS]


def test_restricted_stage_runs_each_system_over_its_values_at_its_operating_point(point, tmp_path, monkeypatch):
    case, stage, asked, runs = _run(point, tmp_path, monkeypatch, "restrict")
    assert list(stage.results) == _names()
    base = stage.base
    w_n = base.natural_frequency_rad_per_s
    # the original system: the speed-sweep point nearest 523.6 rad/s (500 rad/s, 41 µm), at the
    # speed sweep's torque 100 N·m
    assert base.sun_planet.half_backlash_m == pytest.approx(41e-6, rel=1e-12)
    assert base.sun_torque_n_m == 100.0
    omegas = np.linspace(0.05, 2.0, 40)  # case [dynamics] omega_min, omega_max; 40 points
    lo, hi = MESH_RATIO * 300.0 / w_n, MESH_RATIO * 900.0 / w_n
    assert stage.omega_covered == pytest.approx((lo, hi), rel=1e-12)
    thermal = omegas[(omegas >= lo) & (omegas <= hi)]
    assert thermal.size >= 3  # the test reads something
    by_name = dict(zip(_names(), runs))
    for name, run in by_name.items():
        assert run.n_transient == 7 and run.n_record == 3 and run.executor == "process" and run.workers == 1
        assert run.parameter == ("omega" if name.startswith("omega") else "torque"), name
    np.testing.assert_array_equal(by_name["omega_original"].values, omegas)
    assert isinstance(by_name["omega_original"].factory, PlanetarySweep)
    for rd in ds.READINGS:
        run = by_name[f"omega_{rd}"]
        np.testing.assert_allclose(run.values, thermal, rtol=0, atol=0)
        assert run.factory.reading == rd and run.factory.parameter == "omega"
        assert run.factory.x == SPEEDS  # restricted: no speed added
    # each system keeps its own checkpoints
    assert len({r.checkpoint_dir for r in runs}) == 12
    # torque sweeps: 5 torques from 100 to 360 N·m; condition 2's Ω at 523.6 rad/s; the torque
    # base from the lowest torque's point (50 µm)
    torques = np.linspace(100.0, 360.0, 5)
    omega_t = MESH_RATIO * case.sweeps.torque_speed_rad_per_s / w_n
    assert stage.omega_torque_sweep == pytest.approx(omega_t, rel=1e-12)
    # rich Ω: the largest LLE (= Ω) inside the thermal data is its largest Ω
    assert stage.omega_rich == thermal[-1]
    w_rich = thermal[-1] * w_n / MESH_RATIO
    assert len(asked) == 1 and [op.sun_torque_n_m for op in asked[0]] == list(TORQUES)
    assert [op.sun_speed_rad_per_s for op in asked[0]] == pytest.approx([w_rich] * 3, rel=1e-12)
    for sweep, om, x in (("torque", omega_t, TORQUES), ("torque_rich", thermal[-1], TORQUES)):
        for system in ("original",) + ds.READINGS:
            run = by_name[f"{sweep}_{system}"]
            np.testing.assert_allclose(run.values, torques, rtol=1e-15)
            tb = run.factory.base if system != "original" else run.factory.params
            assert tb.omega == pytest.approx(om, rel=1e-12), (sweep, system)
            assert tb.sun_planet.half_backlash_m == pytest.approx(50e-6 if sweep == "torque" else 60e-6, rel=1e-12)
            # every system shares the original scales (one Ω axis)
            assert tb.reference_stiffness == base.reference_stiffness
            if system != "original":
                assert run.factory.x == x and run.factory.reading == system
    assert stage.extension_rpm == () and stage.thermal_omega == "restrict"


def test_extended_stage_adds_speeds_to_the_omega_limits(point, tmp_path, monkeypatch):
    case, stage, asked, runs = _run(point, tmp_path, monkeypatch, "extend", scheduler="tcp://nowhere:1")
    w_n = stage.base.natural_frequency_rad_per_s
    # the first chain request: the added sun speeds at the speed sweep's torque, reaching Ω = 0.05
    # and Ω = 2.0 (ω_s = Ω ω_n / 19.2) in geometric steps of at most 1.3 beyond each end
    ext = sorted(op.sun_speed_rad_per_s for op in asked[0])
    assert all(op.sun_torque_n_m == 100.0 for op in asked[0])
    assert ext[0] == pytest.approx(0.05 * w_n / MESH_RATIO, rel=1e-12)
    assert ext[-1] == pytest.approx(2.0 * w_n / MESH_RATIO, rel=1e-12)
    allw = np.sort(np.concatenate([SPEEDS, ext]))
    for part in (allw[allw >= 900.0], allw[allw <= 300.0]):
        assert part.size >= 3 and np.all(part[1:] / part[:-1] <= 1.3 * (1 + 1e-12))
    assert stage.extension_rpm == pytest.approx([w * 30 / math.pi for w in ext], rel=1e-12)
    runs = dict(zip(_names(), runs))
    assert all(r.executor == "dask" and r.scheduler == "tcp://nowhere:1" for r in runs.values())
    # with the grid extended every Ω of the diagram is thermal
    np.testing.assert_array_equal(runs["omega_physical"].values, np.linspace(0.05, 2.0, 40))
    assert runs["omega_physical"].factory.x == tuple(allw)
    assert stage.omega_rich == 2.0  # LLE = Ω: the largest Ω of the covered range


def test_a_disabled_cache_checkpoints_each_diagram_in_a_temporary_folder(point, tmp_path, monkeypatch):
    """Cache(None): each of the 12 diagrams counts its finished points in a folder of its own
    that exists while it runs and is gone afterwards; nothing is written under the run folder."""
    _, stage, _, runs = _run(point, tmp_path, monkeypatch, "restrict", cache_root=None)
    folders = [Path(r.checkpoint_dir) for r in runs]
    assert len(runs) == 12 and len(set(folders)) == 12 and all(r.folder_there for r in runs)
    assert not any(f.exists() for f in folders) and not (tmp_path / "cache").exists()


def test_response_panels_show_the_sun_coordinate_at_the_middle_of_each_main_regime(point, tmp_path, monkeypatch):
    """The panels of each Ω diagram (original and every reading): one per motion label, at the
    middle Ω of its longest run, each drawn from a steady response of that diagram's own system
    at that Ω, showing state component 0, z = x_s − 2 x_c (docs/model.md §9; labels z, w1..w3,
    their rates). With the thermal data extended, every Ω diagram has the case's 40 Ω; labels
    over them: 10 × P1, 5 × P2, 20 × chaos, 5 × P1, so the panels are at Ω index 4 (P1: its run
    of 10 beats that of 5), 12 (P2) and 24 (chaos)."""
    import matplotlib.figure

    import planetherm.dynamics.plots as dplots

    responses, drawn = [], []

    def steady_response(system, **kw):
        responses.append((system, kw))
        return SimpleNamespace(motion=SimpleNamespace(label="P1"))

    class Figure(matplotlib.figure.Figure):  # records the files instead of drawing them
        def savefig(self, path, **kw):
            drawn[-1]["files"].append(Path(path))

    def plot_response_panel(resp, **kw):
        drawn.append(dict(kw, files=[]))
        return Figure()

    monkeypatch.setattr(ds, "steady_response", steady_response)
    monkeypatch.setattr(dplots, "plot_response_panel", plot_response_panel)
    def motion(n):  # the Ω diagrams' 40 points; the torque diagrams' 5 are all P1
        return ["P1"] * 10 + ["P2"] * 5 + ["chaos"] * 20 + ["P1"] * 5 if n == 40 else ["P1"] * n

    case, stage, _, runs = _run(point, tmp_path, monkeypatch, "extend", panels=True, motion=motion)
    factory = {name: run.factory for name, run in zip(_names(), runs)}
    omegas = np.linspace(0.05, 2.0, 40)  # case [dynamics] omega_min, omega_max; 40 points
    expected = [(name, omegas[i]) for name in ("omega_original",) + tuple(f"omega_{r}" for r in ds.READINGS)
                for i in (4, 12, 24)]
    assert len(responses) == len(drawn) == len(stage.panels) == 12
    for (name, om), (system, kw), panel, (png, title) in zip(expected, responses, drawn, stage.panels):
        assert 2 * math.pi / system.period == pytest.approx(om, rel=1e-12)  # that diagram's system at Ω
        assert np.array_equal(system.p, factory[name](om).p)
        assert kw == {"n_transient": 7, "n_record": 3, "n_dense": 64}
        assert panel["component"] == 0
        assert panel["labels"] == ["z", "w1", "w2", "w3", "z'", "w1'", "w2'", "w3'"]
        assert png == tmp_path / "figures" / f"panel_{name}_{om:.4f}.png"
        assert panel["files"] == [png, png.with_suffix(".svg")]
        assert title == f"{ds.SYSTEM_TITLES[name]}, Ω = {om:.3f}: P1" == panel["title"]
