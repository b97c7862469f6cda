"""SIGKILL of ``planetherm run`` (the pipeline) five times at random moments: no process left
after 5 s, and the resumed run's data bit-identical to uninterrupted runs with 1 and 2 workers.

The report's figures are stubbed out in the child (they are drawn from the data compared here
and take most of a run's time), and so is the reference-point sensitivity stage (more chain runs
through the same cached, pooled path as the thermal sweep); the thermal sweep and every
bifurcation sweep run for real, over an Ω range that the two computed speeds cover.
"""
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "dynamics"))

from test_kill import run_killed  # noqa: E402

SCRIPT = """
import sys
from pathlib import Path
import planetherm.dynamics.plots as plots
import planetherm.validation.pipeline_report as report

from matplotlib.figure import Figure

class _Fig(Figure):
    def savefig(self, *a, **k):
        pass

plots.plot_response_panel = lambda *a, **k: _Fig()
report.write_report = lambda case, prof, s, t, dyn, outdir, elapsed, **kw: Path(outdir) / "report.html"
import planetherm.validation.sensitivity as sensitivity
sensitivity.reference_point_sensitivity = lambda *a, **k: None
import dataclasses
from planetherm.case import load_case
from planetherm.validation.pipeline import RunProfile, run_pipeline
prof = RunProfile("tiny", size_factor=6.0, speeds_rpm=(5000.0, 10000.0), torques_n_m=(100.0, 300.0),
                  omega_points=4, torque_points=3, n_transient=100, n_record=16, map_speeds=0)
case = load_case()
# an Ω range inside the one of the computed speeds (5000-10000 rpm: Ω 0.16-0.32), so no extra FE points
case = dataclasses.replace(case, dynamics=dataclasses.replace(case.dynamics, thermal_omega="restrict",
                                                              omega_min=0.17, omega_max=0.32))
run_pipeline(case, Path(sys.argv[2]), profile=prof, workers=int(sys.argv[1]))
"""


def _data(folder):
    """Every variable and coordinate of the run's labelled data files (data/*.nc)."""
    import xarray as xr

    out = {}
    for name in sorted(os.listdir(folder / "data")):
        if name.endswith(".nc"):
            with xr.open_dataset(folder / "data" / name, engine="h5netcdf") as d:
                out.update({f"{name}:{k}": d[k].values for k in list(d.data_vars) + list(d.coords)})
    return out


def _same(a, b):
    return np.array_equal(a, b, equal_nan=a.dtype.kind in "fc")


@pytest.mark.slow
def test_run_killed_five_times_resumes_bit_identical(tmp_path):
    from test_kill import files_done

    run_killed(SCRIPT, ["1", str(tmp_path / "one")], kills=0, window_s=(0, 0), seed=0)
    run_killed(SCRIPT, ["2", str(tmp_path / "two")], kills=0, window_s=(0, 0), seed=0)
    # each kill lands within 0.3 s after one or two more cached chain results or sweep points
    # (the run has 6 chain points and 12 × 3-4 sweep points), whatever the machine's speed
    assert run_killed(SCRIPT, ["2", str(tmp_path / "killed")], kills=5, window_s=(0.0, 0.3), seed=13,
                      done=files_done(tmp_path / "killed" / "cache")) == 5
    ref1, ref2, got = (_data(tmp_path / n) for n in ("one", "two", "killed"))
    assert set(got) == set(ref1) == set(ref2) and len(got) > 20
    for k in got:
        assert _same(got[k], ref1[k]), k
        assert _same(got[k], ref2[k]), k


def test_two_runs_cannot_share_an_output_folder(tmp_path):
    from planetherm.case import load_case
    from planetherm.errors import InputError
    from planetherm.validation.pipeline import run_pipeline
    from planetherm.workers import folder_lock

    with folder_lock(tmp_path / "run", "output folder"):  # another run holds it
        with pytest.raises(InputError, match="no other run is using"):
            run_pipeline(load_case(), tmp_path / "run", quick=True)
    assert not (tmp_path / "run" / "data").exists()  # refused before any work
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match="a folder"):
        run_pipeline(load_case(), tmp_path / "file", quick=True)
