"""Write the analytic profiles of both meshes as a CSV file and one PNG figure.

The only I/O of :mod:`planetherm.analytic`; matplotlib is imported lazily, inside the plotting
function. Called by ``planetherm analytic [CASE] --speed RPM --torque NM -o DIR``.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

from .profiles import AnalyticProfiles, analytic_profiles

__all__ = ["write_analytic_profiles", "write_profiles_csv", "plot_profiles", "CSV_COLUMNS"]

CSV_COLUMNS = (
    "mesh", "s_mm", "radius_1_mm", "radius_2_mm", "load_share", "peak_pressure_mpa",
    "mean_pressure_mpa", "sliding_speed_m_per_s", "sum_speed_m_per_s", "friction_coefficient",
    "heat_flux_w_per_m2", "flank_flux_1_w_per_m2", "flank_flux_2_w_per_m2", "flash_temperature_k",
    "pair_stiffness_n_per_m", "cycle_phase", "mesh_stiffness_n_per_m",
)


def write_profiles_csv(profiles: AnalyticProfiles, path) -> Path:
    """One row per LOA sample and mesh (SI except mm and MPa as named); the last two columns are the
    mesh stiffness over one cycle, row-aligned (empty where the cycle has fewer samples)."""
    path = Path(path)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_COLUMNS)
        for m in profiles.meshes:
            for i in range(len(m.s_m)):
                ph = m.cycle.phase[i] if i < len(m.cycle.phase) else ""
                km = m.cycle.stiffness_n_per_m[i] if i < len(m.cycle.phase) else ""
                w.writerow([m.mesh, m.s_m[i] * 1e3, m.radius_1_m[i] * 1e3, m.radius_2_m[i] * 1e3,
                            m.load_share[i], m.peak_pressure_pa[i] * 1e-6, m.mean_pressure_pa[i] * 1e-6,
                            m.sliding_speed_m_per_s[i], m.sum_speed_m_per_s[i], m.friction_coefficient[i],
                            m.heat_flux_w_per_m2[i], m.flank_flux_1_w_per_m2[i], m.flank_flux_2_w_per_m2[i],
                            m.flash_temperature_k[i], m.pair_stiffness_n_per_m[i], ph, km])
    return path


def plot_profiles(profiles: AnalyticProfiles, path, title: str = "") -> Path:
    """Six panels against the roll position (s − s_A)/p_b: p_0, v_s, μ, flank fluxes, flash
    temperature; and k_m over one mesh cycle. Both meshes in each panel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    fig, ax = plt.subplots(2, 3, figsize=(13, 7.5), constrained_layout=True)
    colours = {"sun_planet": "tab:red", "planet_ring": "tab:blue"}
    for m in profiles.meshes:
        c = colours[m.mesh]
        x = (m.s_m - m.s_m[0]) * 1e3
        lab = m.mesh.replace("_", "–")
        ax[0, 0].plot(x, m.peak_pressure_pa * 1e-6, c, label=lab)
        ax[0, 1].plot(x, m.sliding_speed_m_per_s, c, label=lab)
        ax[0, 2].plot(x, m.friction_coefficient, c, label=lab)
        ax[1, 0].plot(x, m.flank_flux_1_w_per_m2 * 1e-3, c, label=f"{m.gear_1} flank")
        ax[1, 0].plot(x, m.flank_flux_2_w_per_m2 * 1e-3, c, ls="--", label=f"{m.gear_2} flank")
        ax[1, 1].plot(x, m.flash_temperature_k, c, label=lab)
        ax[1, 2].plot(m.cycle.phase, m.cycle.stiffness_n_per_m * 1e-8, c, label=f"{lab} (mean {m.cycle.mean_n_per_m * 1e-8:.2f})")
    labels = [("peak Hertz pressure p₀ (MPa)", ax[0, 0]), ("sliding speed v_s (m/s)", ax[0, 1]),
              ("friction coefficient μ (–)", ax[0, 2]), ("time-averaged flank flux q̄ (kW/m²)", ax[1, 0]),
              ("flash temperature Δθ_fl (K)", ax[1, 1])]
    for text, a in labels:
        a.set_xlabel("position along the line of action from A, s − s_A (mm)")
        a.set_ylabel(text)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[1, 2].set_xlabel("mesh cycle phase (–)")
    ax[1, 2].set_ylabel("mesh stiffness k_m (10⁸ N/m)")
    ax[1, 2].grid(alpha=0.3)
    ax[1, 2].legend(fontsize=8)
    rpm = profiles.sun_speed_rad_per_s * 60 / (2 * math.pi)
    fig.suptitle(title or f"Analytic profiles along the line of action — sun {rpm:.0f} rpm, "
                 f"{profiles.sun_torque_n_m:.0f} N·m, oil {profiles.oil_temperature_k - 273.15:.0f} °C")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _require_finite(prof: AnalyticProfiles) -> None:
    """Refuse to write profiles holding NaN or inf, naming the operating point."""
    import dataclasses

    import numpy as np

    from planetherm.errors import InputError

    for m in prof.meshes:
        bad = [f.name for f in dataclasses.fields(m) if isinstance(getattr(m, f.name), np.ndarray)
               and getattr(m, f.name).dtype.kind == "f" and not np.all(np.isfinite(getattr(m, f.name)))]
        if bad:
            rpm = prof.sun_speed_rad_per_s * 60 / (2 * math.pi)
            raise InputError(f"analytic profiles at {rpm:.6g} rpm, {prof.sun_torque_n_m:.6g} N·m",
                             f"non-finite {m.mesh} " + ", ".join(bad[:4]),
                             "a case and operating point whose profiles stay finite", "No file was written.")


def write_analytic_profiles(case, speed_rpm: float | None = None, torque_n_m: float | None = None,
                            outdir=".", **options) -> dict:
    """Compute :func:`~planetherm.analytic.profiles.analytic_profiles` and write
    ``analytic_profiles.csv`` and ``analytic_profiles.png`` to ``outdir`` (created).

    Parameters
    ----------
    case : planetherm.case.Case
    speed_rpm : float, optional
        Sun speed (rev/min); default the case's operating point.
    torque_n_m : float, optional
        Sun torque (N·m); default the case's operating point.
    outdir : path
    options
        Passed to :func:`analytic_profiles`.

    Returns
    -------
    dict
        {"csv": Path, "png": Path, "profiles": AnalyticProfiles}
    """
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    w = None if speed_rpm is None else float(speed_rpm) * 2 * math.pi / 60
    prof = analytic_profiles(case, w, torque_n_m, **options)
    _require_finite(prof)
    return {"csv": write_profiles_csv(prof, out / "analytic_profiles.csv"),
            "png": plot_profiles(prof, out / "analytic_profiles.png"), "profiles": prof}
