"""Speed × torque operating maps of the original system and of every thermal reading.

The thermal data of a map come from the thermal chain on a coarse grid of operating points
(:data:`THERMAL_GRID_SPEEDS_RPM` within the map's speed range and its ends × three torques of its
torque range) and are interpolated linearly, first in sun speed, then in torque; a cell outside the grid
raises (no clamping, as in :mod:`.dynamics_stage`). Each cell is then the reading's system of
:class:`.dynamics_stage.ThermalSweepFactory` at that speed and torque. All systems share the
original system's scales (k̄, b_c), so one Ω axis serves every map.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from planetherm.case import OperatingPoint, rpm_to_rad_per_s
from planetherm.dynamics import operating_map
from planetherm.dynamics.operating_map import PlanetaryOperatingFactory
from planetherm.errors import InputError
from planetherm.validation.dynamics_stage import DYNAMICS_VERSION, READINGS, ThermalSweepFactory, thermal_tables
from planetherm.validation.thermal_sweep import ThermalSweep

__all__ = ["ThermalMapFactory", "thermal_grid", "run_operating_maps", "THERMAL_GRID_SPEEDS_RPM"]

THERMAL_GRID_SPEEDS_RPM = (1000.0, 3000.0, 7500.0, 12500.0, 20000.0)


@dataclass(frozen=True)
class ThermalMapFactory:
    """Picklable (speed_rad_per_s, torque_n_m) → thermal :class:`ForcedSystem` of one reading.

    ``speeds`` (S,) sun speeds (rad/s) and ``torques`` (Q,) sun torques (N·m) of the thermal grid;
    ``rows`` ((torque, tables over speed), ...) one :func:`thermal_tables` per torque.
    """

    base: object
    speeds: tuple
    torques: tuple
    rows: tuple
    reading: str

    def omega(self, speed_rad_per_s):
        return self.base.omega_from_sun_speed(speed_rad_per_s)

    def __call__(self, speed_rad_per_s, torque_n_m):
        w = float(speed_rad_per_s)
        lo, hi = min(self.speeds), max(self.speeds)
        if not lo * (1 - 1e-9) <= w <= hi * (1 + 1e-9):
            raise InputError("map speed", f"{w:.6g} rad/s", f"within the thermal grid {lo:.6g}–{hi:.6g} rad/s")
        omega = self.omega(w)
        # tables over torque at this speed: each torque row interpolated in speed
        names = [n for n, _ in self.rows[0][1]]
        cols = {}
        for name in names:
            per_torque = []
            for _, tables in self.rows:
                rows = np.asarray(dict(tables)[name], float)
                per_torque.append([np.interp(w, self.speeds, rows[:, j]) for j in range(rows.shape[1])])
            cols[name] = tuple(map(tuple, per_torque))
        base = dataclasses.replace(self.base, omega=omega)
        fac = ThermalSweepFactory(base, "torque", tuple(self.torques), tuple(cols.items()), self.reading)
        return fac(float(torque_n_m))


def thermal_grid(speeds_rad_per_s, torques_n_m, thermal_points) -> tuple[np.ndarray, np.ndarray, tuple]:
    """Chain results on the thermal grid of a map over ``speeds_rad_per_s`` × ``torques_n_m``:
    (speeds rad/s, torques N·m, rows for :class:`ThermalMapFactory`): the speeds of
    :data:`THERMAL_GRID_SPEEDS_RPM` inside the map's range and its two ends, three torques (ends
    and middle). ``thermal_points(ops)`` runs the chain (cached)."""
    lo, hi = float(np.min(speeds_rad_per_s)), float(np.max(speeds_rad_per_s))
    speeds = np.unique([w for w in map(rpm_to_rad_per_s, THERMAL_GRID_SPEEDS_RPM) if lo <= w <= hi] + [lo, hi])
    torques = np.unique([float(np.min(torques_n_m)), float(np.median(torques_n_m)), float(np.max(torques_n_m))])
    rows = []
    for t in torques:
        pts = thermal_points([OperatingPoint(float(w), float(t)) for w in speeds])
        rows.append((float(t), thermal_tables(ThermalSweep("speed", speeds, tuple(pts)))))
    return speeds, torques, tuple(rows)


def run_operating_maps(case, base, speeds_rpm, torques_n_m, thermal_points, outdir: Path, cache, prof,
                       scheduler=None, workers=None) -> dict:
    """Operating maps {"original", reading...} on ``speeds_rpm`` × ``torques_n_m``, with figures."""
    from planetherm.dynamics.map_plots import plot_operating_map
    from planetherm.validation.progress import progress
    from planetherm.validation.sweep_data import operating_map_dataset, write_netcdf

    speeds = np.asarray([rpm_to_rad_per_s(n) for n in speeds_rpm])
    n_transient, n_record = min(prof.n_transient, prof.map_transient), min(prof.n_record, prof.map_record)
    g_speeds, g_torques, rows = thermal_grid(speeds, torques_n_m, thermal_points)
    factories = {"original": PlanetaryOperatingFactory(base)}
    factories.update({rd: ThermalMapFactory(base, tuple(g_speeds), tuple(g_torques), rows, rd) for rd in READINGS})
    maps = {}
    for name, fac in factories.items():
        key = cache.key("operating_map", {"factory": repr(fac), "speeds": speeds, "torques": torques_n_m,
                                          "n_transient": n_transient, "n_record": n_record},
                        version=DYNAMICS_VERSION)  # a new integrator's maps are not the old ones
        with cache.scratch("maps", key) as ckdir, \
                progress(total=speeds.size * len(torques_n_m), desc=f"operating map, {name}", unit="cell") as bar:
            m = operating_map(fac, speeds, torques_n_m, executor="dask" if scheduler else "process",
                              workers=workers, scheduler=scheduler, checkpoint_dir=str(ckdir),
                              n_transient=n_transient, n_record=n_record,
                              progress=lambda n, total: bar.update(n - bar.n))
        title = "original system" if name == "original" else f"thermal reading: {name}"
        write_netcdf(operating_map_dataset(m, base, name, f"operating map, {title}"),
                     outdir / "data" / f"operating_map_{name}.nc")
        sw = case.sweeps
        for ext in ("png", "svg"):
            plot_operating_map(m, outdir / "figures" / f"operating_map_{name}.{ext}",
                               torque_line_n_m=sw.speed_torque_n_m,
                               speed_line_rpm=sw.torque_speed_rad_per_s * 30.0 / np.pi,
                               title=f"Operating map — {title}")
        maps[name] = m
    return maps
