"""``planetherm run``: the full pipeline on both operating conditions of the study.

Stages (each expensive one cached by a hash of its inputs, so an interrupted run resumes):

1. thermal chain at every operating point of both conditions (:mod:`.thermal_sweep`):
   analytic flank flux and convection → FE temperature of sun, planet, ring → flash and contact
   temperature → FE and analytic thermal deformation → backlash change → coupled stiffness;
2. nonlinear dynamics, original against thermal, over the dimensionless mesh frequency Ω and
   over torque (:mod:`.dynamics_stage`);
3. figures, data files, the claims of paper-claims.md with verdicts, one HTML report.
"""
from __future__ import annotations

import dataclasses
import json
import logging
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from planetherm.case import rpm_to_rad_per_s
from planetherm.logs import stage
from planetherm.validation import provenance
from planetherm.validation.atomic import write_atomic
from planetherm.validation.cache import Cache
from planetherm.validation.thermal_chain import ChainSettings
from planetherm.validation.thermal_sweep import run_thermal_points, run_thermal_sweep

__all__ = ["RunProfile", "PROFILES", "run_pipeline", "save_sweep"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RunProfile:
    """How much work a run does. ``speeds_rpm``/``torques_n_m`` None → the case's sweeps.

    Dynamics: ``omega_points`` Ω values per bifurcation diagram over the case's Ω range,
    ``torque_points`` torque values, ``n_transient``/``n_record`` mesh periods
    discarded/recorded per point; ``map_speeds`` × ``map_torques`` cells of the operating maps
    over the case's speed and torque ranges (0: no maps), each cell with ``map_transient`` and
    ``map_record`` mesh periods (at most the diagrams' own).
    """

    name: str
    size_factor: float
    speeds_rpm: tuple | None = None
    torques_n_m: tuple | None = None
    omega_points: int = 200
    torque_points: int = 40
    n_transient: int = 400
    n_record: int = 128
    map_speeds: int = 10
    map_torques: int = 4
    map_transient: int = 300
    map_record: int = 100
    model: str = "plane"
    #: (size factor, layers) of the plane-vs-3D statement at the reference point (None: skipped)
    plane_vs_3d: tuple | None = (1.0, 8)

    def chain_settings(self) -> ChainSettings:
        if self.model == "3d":  # 3D sectors, at most the compare's 3D resolution
            return ChainSettings(size_factor=max(self.size_factor, 2.0), model="3d")
        return ChainSettings(size_factor=self.size_factor)


PROFILES = {
    # sector models: the study's mesh resolution (whole-gear-equivalent 0.26 / 0.43 / 1.16 M nodes)
    # at ~4 s per thermal point; every FE figure of the report has GCI < 0.5 % there
    # (benchmarks/mesh_resolution.py: largest 0.02 %; the report recomputes it each run)
    "default": RunProfile("default", size_factor=0.177),
    "quick": RunProfile("quick", size_factor=3.0, speeds_rpm=(1000.0, 5000.0, 20000.0),
                        torques_n_m=(100.0, 230.0, 360.0), omega_points=10, torque_points=6,
                        n_transient=40, n_record=24, map_speeds=3, map_torques=2, plane_vs_3d=(3.0, 2)),
}


def save_sweep(sweep, path: Path, fixed: float, title: str = "") -> Path:
    """Write a thermal sweep as labelled netCDF (:func:`planetherm.validation.sweep_data.sweep_dataset`);
    ``fixed`` is the sun torque (N·m) of a speed sweep or the sun speed (rad/s) of a torque sweep."""
    from planetherm.validation.sweep_data import sweep_dataset, write_netcdf

    return write_netcdf(sweep_dataset(sweep, fixed, title), path)


def run_pipeline(case, outdir: Path, quick: bool = False, scheduler=None, workers=None,
                 case_path=None, profile: RunProfile | None = None, model: str = "plane") -> Path:
    """Run everything and write ``outdir``/report.html; returns its path.

    ``model``: the thermal chain's FE model, "plane" or "3d" (:class:`ChainSettings`).

    Logs one line per stage with its wall time (logger ``planetherm.validation.pipeline``), each
    distinct model-validity warning once, and writes the main results to ``data/run.json``
    (``summary``, printed by ``planetherm run``).
    """
    t_start = time.perf_counter()
    prof = profile or PROFILES["quick" if quick else "default"]
    if model != prof.model:
        from dataclasses import replace
        prof = replace(prof, model=model)
    outdir = Path(outdir)
    if outdir.exists() and not outdir.is_dir():
        from planetherm.errors import InputError

        raise InputError("output folder", str(outdir), "a folder (or a path that does not exist yet)")
    from planetherm.workers import folder_lock

    with folder_lock(outdir, "output folder"):  # two runs never share a folder
        return _run(case, outdir, prof, scheduler, workers, case_path, t_start)


def _run(case, outdir, prof, scheduler, workers, case_path, t_start) -> Path:
    from planetherm.validation.dynamics_stage import run_dynamics_stage
    from planetherm.validation.field_figures import field_figures
    from planetherm.validation.fields import write_run_fields
    from planetherm.validation.pipeline_report import write_report
    from planetherm.validation.run_summary import summary_lines
    from planetherm.validation.validity import ModelWarnings, probe_case

    (outdir / "data").mkdir(parents=True, exist_ok=True)
    (outdir / "figures").mkdir(parents=True, exist_ok=True)
    cache = Cache(outdir / "cache")
    provenance.collect(case=case, case_path=case_path, extra={"profile": asdict(prof)}).write(outdir)

    with ModelWarnings(emit=True) as validity:
        probe_case(case)
        speeds = None if prof.speeds_rpm is None else [rpm_to_rad_per_s(n) for n in prof.speeds_rpm]
        n_points = len(prof.speeds_rpm or case.sweeps.speed_rad_per_s) + len(prof.torques_n_m or case.sweeps.torque_n_m)
        with stage(f"thermal chain, FE ({n_points} points)", log):
            speed_sweep, torque_sweep = run_thermal_sweep(case, prof.chain_settings(), cache, speeds,
                                                          prof.torques_n_m, workers=workers, scheduler=scheduler)
            sw = case.sweeps
            save_sweep(speed_sweep, outdir / "data" / "thermal_speed.nc", sw.speed_torque_n_m,
                       f"thermal chain, condition 1 (sun speed varied), {case.title}")
            save_sweep(torque_sweep, outdir / "data" / "thermal_torque.nc", sw.torque_speed_rad_per_s,
                       f"thermal chain, condition 2 (sun torque varied), {case.title}")
        with stage("FE fields (VTU, XDMF)", log):
            fields = write_run_fields(case, prof.chain_settings(), cache, speed_sweep, torque_sweep, outdir)
            if fields["missing"]:
                log.warning("FE fields missing from the cache for %s", ", ".join(fields["missing"]))

        def thermal_points(ops):
            return run_thermal_points(case, prof.chain_settings(), cache, ops, workers=workers, scheduler=scheduler,
                                      desc="thermal chain (FE), dynamics' extra points")

        with stage("dynamics (bifurcation diagrams)", log):
            dyn = run_dynamics_stage(case, prof, speed_sweep, torque_sweep, outdir, cache, thermal_points,
                                     scheduler=scheduler, workers=workers)
            save_sweep(dyn.speed_sweep, outdir / "data" / "thermal_speed_dynamics.nc", sw.speed_torque_n_m,
                       "thermal data of the dynamics over Omega (condition 1 extended to the Omega range)")
            save_sweep(dyn.rich_torque_sweep, outdir / "data" / "thermal_torque_rich.nc",
                       dyn.base.sun_speed_from_omega(dyn.omega_rich), "thermal data of the torque sweep at the rich Omega")
        maps = {}
        if prof.map_speeds and prof.map_torques:
            from planetherm.case import rad_per_s_to_rpm
            from planetherm.validation.operating_maps import run_operating_maps

            with stage("operating maps", log):
                s_lo, s_hi = (rad_per_s_to_rpm(f(speed_sweep.x)) for f in (np.min, np.max))
                maps = run_operating_maps(case, dyn.base, np.linspace(s_lo, s_hi, prof.map_speeds),
                                          np.linspace(float(np.min(torque_sweep.x)), float(np.max(torque_sweep.x)),
                                                      prof.map_torques), thermal_points, outdir, cache, prof,
                                          scheduler=scheduler, workers=workers)
        from planetherm.validation.reference_point import reference_operating_point
        from planetherm.validation.sensitivity import reference_point_sensitivity

        # differences between variants at one mesh: a coarser mesh than the run's is enough (size factor >= 2)
        sens_settings = dataclasses.replace(prof.chain_settings(), size_factor=max(prof.size_factor, 2.0))
        with stage("sensitivity at the reference point", log):
            sens = reference_point_sensitivity(case, sens_settings, cache, lambda c, ops: run_thermal_points(
                c, sens_settings, cache, ops, workers=workers, scheduler=scheduler, desc="sensitivity (FE)"),
                op=reference_operating_point(case, speed_sweep))
        p3d = None
        if prof.plane_vs_3d and prof.model == "plane":
            from planetherm.validation.plane_vs_3d import plane_vs_3d_statement

            with stage("plane against 3D, reference point", log):
                p3d = plane_vs_3d_statement(case, reference_operating_point(case, speed_sweep), cache,
                                            *prof.plane_vs_3d)
        with stage("figures and report", log):  # inside: the report's models warn once, too
            field_figs = field_figures(case, fields["reference"], outdir / "figures")
            elapsed = time.perf_counter() - t_start
            report = write_report(case, prof, speed_sweep, torque_sweep, dyn, outdir, elapsed, sensitivity=sens,
                                  maps=maps, model_warnings=validity.messages(), field_figures=field_figs,
                                  plane_vs_3d=p3d)
    summary = summary_lines(case, speed_sweep, torque_sweep, dyn, outdir, validity.messages(), p3d)
    write_atomic(outdir / "data" / "run.json", json.dumps(
        {"profile": asdict(prof), "elapsed_s": time.perf_counter() - t_start, "report": report.name,
         "model_warnings": validity.messages(), "summary": summary}, indent=2) + "\n")
    return report
