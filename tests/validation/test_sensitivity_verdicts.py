"""validation/sensitivity.py::verdict_sensitivity with the chain, the dynamics and the claims
replaced by stand-ins whose verdicts depend on the varied input in a known way: the flips it lists
must be exactly the verdicts that differ from the base (its docstring), per reading and claim."""
import json

import numpy as np
import pytest

import planetherm
from planetherm.validation import claims as cl
from planetherm.validation import dynamics_stage, pipeline_report, thermal_sweep
from planetherm.validation.pipeline import RunProfile
from planetherm.validation.sensitivity import SENSITIVITY_PROFILE, verdict_sensitivity
from planetherm.validation.thermal_sweep import ThermalSweep

READINGS = ("study", "backlash", "physical")


@pytest.fixture()
def stubs(monkeypatch):
    """Thermal sweep and dynamics stage recorded, claims built from the case's damping ratio:
    N1 holds for zeta <= 0.05 and fails above (every reading); N4 fails on the 'physical' reading
    for zeta < 0.05 only; every other claim holds whatever the case."""
    seen = {"sweeps": [], "dyn": []}

    def run_thermal_sweep(c, settings, cache, speeds, torques, workers=None, scheduler=None):
        seen["sweeps"].append((c.dynamics.damping_ratio, settings, tuple(speeds), tuple(torques), workers))
        return ThermalSweep("speed", np.asarray(speeds), ()), ThermalSweep("torque", np.asarray(torques), ())

    def run_dynamics_stage(c, prof, s_sw, t_sw, d, cache, run_points, scheduler=None, workers=None, panels=True):
        seen["dyn"].append((d, panels, (d / "data").is_dir(), (d / "figures").is_dir()))
        return {"zeta": c.dynamics.damping_ratio}

    def claims_by_reading(c, s_sw, t_sw, dyn):
        z = dyn["zeta"]
        out = {}
        for rd in READINGS:
            res = []
            for claim in cl.CLAIMS:
                v = cl.HOLDS
                if claim.id == "N1" and z > 0.05:
                    v = cl.DOES_NOT_HOLD
                if claim.id == "N4" and rd == "physical" and z < 0.05:
                    v = cl.DOES_NOT_HOLD
                res.append(cl.ClaimResult(claim.id, claim.claim, v, "stub"))
            out[rd] = res
        return out

    monkeypatch.setattr(thermal_sweep, "run_thermal_sweep", run_thermal_sweep)
    monkeypatch.setattr(dynamics_stage, "run_dynamics_stage", run_dynamics_stage)
    monkeypatch.setattr(pipeline_report, "claims_by_reading", claims_by_reading)
    return seen


def test_flips_are_exactly_the_changed_verdicts(stubs, tmp_path):
    case = planetherm.load_case()
    zeta0 = case.dynamics.damping_ratio
    assert zeta0 == 0.05  # the construction below assumes the reference case's zeta = 0.05
    out = verdict_sensitivity(case, tmp_path, inputs=["damping ratio"], workers=1)
    # the two ends of INPUTS["damping ratio"], in order: zeta 0.025, then 0.10
    assert [(v["input"], v["end"]) for v in out["variants"]] == [("damping ratio", "ζ 0.025"),
                                                                  ("damping ratio", "ζ 0.10")]
    assert all(out["base"][rd][c.id] == cl.HOLDS for rd in READINGS for c in cl.CLAIMS)
    low, high = out["variants"]
    # zeta 0.025: only N4 on the physical reading changes; zeta 0.10: N1 on every reading
    assert low["flips"] == [["physical", "N4", cl.HOLDS, cl.DOES_NOT_HOLD]]
    assert high["flips"] == [[rd, "N1", cl.HOLDS, cl.DOES_NOT_HOLD] for rd in READINGS]
    assert high["verdicts"]["backlash"]["N1"] == cl.DOES_NOT_HOLD
    assert low["verdicts"]["study"]["N4"] == cl.HOLDS
    # the default profile is SENSITIVITY_PROFILE, recorded in the output
    assert out["profile"] == {**RunProfile(**SENSITIVITY_PROFILE).__dict__,
                              "speeds_rpm": SENSITIVITY_PROFILE["speeds_rpm"],
                              "torques_n_m": SENSITIVITY_PROFILE["torques_n_m"]}
    # every run on the profile's speeds (rpm -> rad/s: n 2 pi / 60) and torques, case varied per run
    zs = [s[0] for s in stubs["sweeps"]]
    assert zs == [zeta0, 0.025, 0.10]
    for _, settings, speeds, torques, workers in stubs["sweeps"]:
        assert settings.size_factor == SENSITIVITY_PROFILE["size_factor"]
        np.testing.assert_allclose(speeds, [n * 2 * np.pi / 60 for n in SENSITIVITY_PROFILE["speeds_rpm"]],
                                   rtol=1e-15)
        assert torques == SENSITIVITY_PROFILE["torques_n_m"] and workers == 1
    # one folder per run (base, 00, 01) with data/ and figures/, dynamics without panels
    assert [(d.name, panels, data, figs) for d, panels, data, figs in stubs["dyn"]] == [
        ("base", False, True, True), ("00", False, True, True), ("01", False, True, True)]
    saved = json.loads((tmp_path / "sensitivity.json").read_text())
    assert saved["variants"][1]["flips"] == high["flips"] and saved["base"] == out["base"]


def test_input_filter_and_explicit_profile(stubs, tmp_path):
    case = planetherm.load_case()
    prof = RunProfile("tiny", size_factor=5.0, speeds_rpm=(1000.0, 2000.0), torques_n_m=(100.0,))
    out = verdict_sensitivity(case, tmp_path, profile=prof, inputs=["static TE"])
    # static TE does not enter the stub claims: no flips; both ends listed
    assert [v["end"] for v in out["variants"]] == ["2.5 µm", "10 µm"]
    assert all(v["flips"] == [] for v in out["variants"])
    assert out["profile"]["name"] == "tiny" and stubs["sweeps"][0][1].size_factor == 5.0
    out = verdict_sensitivity(case, tmp_path / "none", profile=prof, inputs=[])
    assert out["variants"] == [] and (tmp_path / "none" / "sensitivity.json").is_file()
