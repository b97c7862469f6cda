"""Figures and the argparse-free command core."""
import argparse
import os

from planetherm.dynamics.cli_support import add_dynamics_arguments, run_dynamics

from dynamics_helpers import rattling_parameters


def test_run_dynamics_writes_data_and_figures(tmp_path):
    out = tmp_path / "dyn"
    res = run_dynamics(str(out), params=rattling_parameters(), start=0.9, stop=1.3, points=3,
                       n_transient=40, n_record=16, workers=1, both=True)
    assert len(res) == 2
    for f in ("bifurcation_up.npz", "bifurcation_up.json", "bifurcation_down.npz",
              "bifurcation.png", "response.png", "summary.json", "updown.png",
              "updown_hysteresis.json"):
        assert os.path.getsize(out / f) > 0, f


def test_argument_parser():
    ns = add_dynamics_arguments(argparse.ArgumentParser()).parse_args(
        ["--sweep", "omega", "--from", "0.5", "--to", "2", "--points", "11", "-o", "x"])
    assert (ns.sweep, ns.start, ns.stop, ns.points, ns.output) == ("omega", 0.5, 2.0, 11, "x")
