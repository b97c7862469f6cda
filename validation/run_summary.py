"""The main results of a run in a few lines: what ``planetherm run`` prints at the end.

Read from the thermal sweeps and the dynamics stage (SI inside; printed in °C, µm, N/µm, rpm).
"""
from __future__ import annotations

import numpy as np

from planetherm.case import rad_per_s_to_rpm

__all__ = ["summary_lines"]

ZERO_C = 273.15


def summary_lines(case, speed_sweep, torque_sweep, dyn, outdir, model_warnings=(), plane_vs_3d=None) -> list[str]:
    """Lines of plain text: temperatures, backlash change, stiffness, the plane model's error against
    3D (``plane_vs_3d``, a :class:`~planetherm.validation.plane_vs_3d.PlaneVs3D`), dynamics regimes,
    outputs."""
    from planetherm.validation.regimes import regime_intervals

    sw = case.sweeps
    i = int(np.argmin(np.abs(speed_sweep.x - sw.torque_speed_rad_per_s)))
    ref = speed_sweep.points[i]
    n_ref = rad_per_s_to_rpm(speed_sweep.x[i])
    top = speed_sweep.points[-1]
    n_top = rad_per_s_to_rpm(speed_sweep.x[-1])
    lines = [f"reference point {n_ref:.0f} rpm, {sw.speed_torque_n_m:.0f} N·m "
             f"(highest speed {n_top:.0f} rpm in brackets):"]
    lines.append("  max temperature (°C)    " + "   ".join(
        f"{g} {ref.gears[g].max_temperature_k - ZERO_C:6.1f} ({top.gears[g].max_temperature_k - ZERO_C:.1f})"
        for g in ("sun", "planet", "ring")))
    for mesh, name in (("sun_planet", "sun-planet"), ("planet_ring", "planet-ring")):
        dj = float(np.max(np.abs(ref.meshes[mesh].backlash_change_m))) * 1e6
        dj_top = float(np.max(np.abs(top.meshes[mesh].backlash_change_m))) * 1e6
        k0, kc = ref.meshes[mesh].stiffness_cold_n_per_m, ref.meshes[mesh].stiffness_coupled_n_per_m
        lines.append(f"  {name:12s} max |dj| {dj:6.2f} µm ({dj_top:.2f}); k_m cold {k0 * 1e-6:6.1f} N/µm, "
                     f"coupled k_c {kc * 1e-6:6.1f} N/µm ({100 * (kc / k0 - 1):+.1f} %)")
    if plane_vs_3d is not None:
        worst = max(plane_vs_3d.flanks, key=lambda f: f.stress_max_pct)
        lines.append(f"  plane stress against 3D: flank displacement off by at most {worst.stress_max_pct:.2f} % "
                     f"({worst.title}); D1 {plane_vs_3d.d1_plane.verdict} (plane), {plane_vs_3d.d1_3d.verdict} (3D)")
    for label in ("original", "study", "backlash", "physical"):
        res = dyn.results.get(f"omega_{label}")
        if res is None:
            continue
        parts = [f"{lab} {lo:.3g}-{hi:.3g}" for lab, lo, hi in regime_intervals(res.values, res.motion)]
        lines.append(f"  dynamics over Ω, {label:8s}: " + "; ".join(parts[:5]) + (" ..." if len(parts) > 5 else ""))
    lines.append(f"  ω_n = {dyn.natural_frequency_rad_per_s:.0f} rad/s")
    if model_warnings:
        lines.append(f"  {len(model_warnings)} model(s) used outside their domain (see the report's summary)")
    lines.append(f"outputs in {outdir}: report.html, fields/ (ParaView), data/, figures/")
    return lines
