"""Operating maps: classes against known motions, checkpoints/resume, figure and CLI."""
import json
import math
from dataclasses import dataclass

import numpy as np
import pytest

from planetherm.cli import main
from planetherm.dynamics.analysis import IMPACT_STATES
from planetherm.dynamics.map_cli import parse_grid
from planetherm.dynamics.map_plots import plot_operating_map
from planetherm.dynamics.operating_map import (MOTION_TYPES, OperatingMap,
                                               PlanetaryOperatingFactory, operating_map)
from planetherm.dynamics.oscillators import duffing_system
from planetherm.dynamics import reference_parameters, steady_response
from planetherm.errors import InputError


@dataclass(frozen=True)
class TwinWellMap:
    """'speed' → forcing frequency ω, 'torque' → forcing amplitude F of
    x'' + 0.3x' − x + x³ = F cos ωt."""

    def __call__(self, speed, torque):
        return duffing_system(zeta=0.15, alpha=-1.0, gamma=1.0, force=torque, omega=speed,
                              y0=(1.0, 0.0))


def test_map_classes_match_the_twin_well_duffing_route_to_chaos(tmp_path):
    """At ω = 1.2: F = 0.2 period-1, F = 0.275 period-2 (between the period doublings at
    F ≈ 0.2656 and 0.2867 found by continuation, test_continuation), F = 0.5 the classic
    chaotic attractor of the twin-well oscillator (Guckenheimer & Holmes 1983, §2.2: a strange
    attractor, positive largest Lyapunov exponent). The cells must come out P1, Pk (period 2)
    and chaos."""
    speeds, torques = [1.2], [0.2, 0.275, 0.5]
    m = operating_map(TwinWellMap(), speeds, torques, executor="serial", n_transient=400,
                      n_record=200, checkpoint_dir=str(tmp_path / "ck"))
    assert m.complete and m.computed == 3
    assert [MOTION_TYPES[c] for c in m.motion[:, 0]] == ["P1", "Pk", "chaos"]
    assert m.period[1, 0] == 2
    assert m.lle_per_period[2, 0] > 0.05 and m.lle_per_period[0, 0] < 0
    # no impact data for a non-gear system
    assert np.all(m.impact_code == -1)
    again = operating_map(TwinWellMap(), speeds, torques, executor="serial", n_transient=400,
                          n_record=200, checkpoint_dir=str(tmp_path / "ck"))
    assert again.computed == 0
    np.testing.assert_array_equal(again.motion, m.motion)
    with pytest.raises(InputError, match="checkpoint_dir"):
        operating_map(TwinWellMap(), speeds, [0.2], executor="serial",
                      checkpoint_dir=str(tmp_path / "ck"))


def test_a_time_boxed_map_marks_its_missing_cells_and_resumes(tmp_path):
    """max_new_points = 1 on a row of two speeds: one cell is computed, the other is marked
    missing (motion code −1, no class of MOTION_TYPES) and the map says it is incomplete; a
    second call computes only the missing cell and equals the map computed in one go."""
    speeds, torques = [1.2, 1.25], [0.2]
    kw = dict(executor="serial", n_transient=300, n_record=32)
    part = operating_map(TwinWellMap(), speeds, torques, checkpoint_dir=str(tmp_path / "ck"),
                         max_new_points=1, **kw)
    assert not part.complete and part.computed == 1
    missing, done = sorted(part.motion[0].tolist())
    assert missing == -1 and done >= 0
    rest = operating_map(TwinWellMap(), speeds, torques, checkpoint_dir=str(tmp_path / "ck"), **kw)
    whole = operating_map(TwinWellMap(), speeds, torques, **kw)
    assert rest.complete and rest.computed == 1
    np.testing.assert_array_equal(rest.motion, whole.motion)


def test_planetary_map_cells_equal_steady_responses_and_figure(tmp_path):
    """Each cell equals the steady response of the same system run alone (first cell of each
    row: same default initial state); Ω on the map follows ω_m/ω_n of the parameters."""
    params = reference_parameters()
    fac = PlanetaryOperatingFactory(params)
    speeds = np.array([3000.0, 12000.0]) * math.pi / 30
    torques = np.array([100.0, 300.0])
    m = operating_map(fac, speeds, torques, executor="process", workers=2, n_transient=200,
                      n_record=60, checkpoint_dir=str(tmp_path / "ck"))
    for iq, q in enumerate(torques):
        r = steady_response(fac(speeds[0], q), n_transient=200, n_record=60, n_dense=16)
        assert m.period[iq, 0] == r.motion.period
        worst = max(s.code for v in r.impacts.values() for s in v)
        assert m.worst_impact[iq, 0] == worst
    np.testing.assert_allclose(m.omega, [params.omega_from_sun_speed(w) for w in speeds])
    m.save(tmp_path)
    back = OperatingMap.load(tmp_path)
    np.testing.assert_array_equal(back.motion, m.motion)
    meta = json.loads((tmp_path / "operating_map.json").read_text())
    assert sum(meta["motion_counts"].values()) == 4
    assert meta["impact_states"] == list(IMPACT_STATES)
    plot_operating_map(m, tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 0


def test_map_command_and_grid_parsing(tmp_path, capsys):
    out = tmp_path / "map"
    assert main(["map", "--speeds", "4000:6000:2", "--torques", "100:100:1", "--transient",
                 "40", "--record", "20", "--workers", "1", "-o", str(out)]) == 0
    assert (out / "operating_map.png").exists() and (out / "operating_map.npz").exists()
    assert "motion:" in capsys.readouterr().out
    np.testing.assert_allclose(parse_grid("1000:20000:20", "--speeds")[[0, 1, -1]],
                               [1000.0, 2000.0, 20000.0])
    for bad in ("1000:20000", "20000:1000:5", "a:b:c", "0:100:3"):
        with pytest.raises(InputError, match="--speeds"):
            parse_grid(bad, "--speeds")
    assert main(["map", "--speeds", "1000:20000", "-o", str(out)]) == 2


def test_map_speeds_in_rpm_by_hand():
    """OperatingMap.speeds_rpm = ω·30/π: 100π/3 rad/s is 1000 rpm, 500π rad/s 15000 rpm."""
    m = OperatingMap(speeds_rad_per_s=np.array([100 * math.pi / 3, 500 * math.pi]), torques_n_m=np.array([100.0]),
                     motion=np.zeros((1, 2), int), period=np.ones((1, 2), int), lle_per_period=np.zeros((1, 2)),
                     impact_code=np.zeros((1, 2, 2), int))
    np.testing.assert_allclose(m.speeds_rpm, [1000.0, 15000.0], rtol=1e-14, atol=0)
