"""Nonlinear dynamics of the pipeline: the original system against three thermal readings.

The original system: mesh stiffness = the cold potential-energy mesh stiffness wave of each mesh
(Fourier series, :func:`planetherm.analytic.mesh_stiffness_cycle`), half backlash = half the
cold normal backlash of the design allowances, damping, static transmission error and friction
from the case's ``[dynamics]`` section. Three readings of how thermal deformation enters it
(docs/model.md §8), each the same model with, per mesh:

* **study** — the study's coupled stiffness 1/k_c = 1/k_m(E(T)) + 1/k_T (the hot stiffness wave
  in series with the mean thermal "stiffness" k_T = F_n/|δ_T|) and the hot half backlash
  (j + Δj)/2 at the pitch point;
* **backlash** — the hot half backlash and the hot mesh stiffness k_m(E(T)), no k_T;
* **physical** — as *backlash*, plus the thermal transmission error e_T(φ) of each mesh
  (:func:`planetherm.analytic.thermal_transmission_error`: the flanks' thermal displacement along
  the line of action and the hot base-pitch mismatch, with static load sharing) added to the
  static transmission error.

Mapping Ω → operating point (stated in the report): Ω = ω_m/ω_n with ω_m = z_r ω_s/(1 + z_r/z_s)
and ω_n = √(k̄/m_e) of the *original* system (all systems share these scales). At each Ω the
thermal parameters are interpolated linearly in sun speed between computed operating points of
condition 1 (torque fixed). They are never held beyond the computed speeds: with the case's
``dynamics.thermal_omega = "extend"`` the thermal speed grid is extended to the Ω range, with
``"restrict"`` the thermal diagrams cover only the Ω of the computed speeds; a value outside the
thermal data raises. Torque sweeps run at the Ω of condition 2's speed and at a "dynamically
rich" Ω picked from the original diagram (the largest LLE inside the thermal data), each with
thermal data computed at that speed.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from planetherm.case import OperatingPoint
from planetherm.dynamics import (MeshStiffness, PlanetarySweep, bifurcation, planetary_parameters,
                                 planetary_system, steady_response, with_parameter)
from planetherm.errors import InputError
from planetherm.validation.reference_point import reference_index
from planetherm.validation.thermal_sweep import ThermalSweep

__all__ = ["READINGS", "READING_TITLES", "SYSTEM_TITLES", "ThermalSweepFactory", "DynamicsStage",
           "original_parameters", "thermal_tables", "extension_speeds", "rich_omega", "merge_sweeps",
           "run_dynamics_stage", "DYNAMICS_VERSION"]

DYNAMICS_VERSION = 5  # 3: three readings, impact band on b_c, no clamped thermal data; 4: backlash
# switching functions; 5: shared harmonic basis of the Fourier stiffness (round-off changes)
READINGS = ("study", "backlash", "physical")
READING_TITLES = {"study": "study's coupled stiffness",
                  "backlash": "hot backlash + E(T)",
                  "physical": "physical: hot backlash + E(T) + thermal TE"}
SWEEPS = {"omega": "over Ω", "torque": "over torque (condition 2's Ω)", "torque_rich": "over torque (rich Ω)"}
SYSTEM_TITLES = {f"{sweep}_{system}": f"{'original system' if system == 'original' else READING_TITLES[system]} {where}"
                 for sweep, where in SWEEPS.items() for system in ("original",) + READINGS}
EXTENSION_STEP = 1.3  # largest ratio of neighbouring sun speeds of the extended thermal grid


def _fourier(mean, cos, sin) -> MeshStiffness:
    return MeshStiffness.fourier(float(mean), np.asarray(cos, float), np.asarray(sin, float))


def original_parameters(case, point, torque_n_m: float):
    """Original-system parameters from one thermal-chain result (a :class:`ChainResult`: cold
    stiffness, cold backlash), with the scales (k̄, b_c) frozen so that a thermal system built from
    it shares Ω."""
    sp, pr = point.meshes["sun_planet"], point.meshes["planet_ring"]
    d = case.dynamics
    te = ((d.transmission_error_m,), (0.0,))
    p0 = planetary_parameters(
        case.gearset, case.material, sun_torque_n_m=float(torque_n_m), damping_ratio=d.damping_ratio,
        friction_coefficient=d.friction_coefficient, transmission_error_sun_planet=te,
        transmission_error_planet_ring=te,
        half_backlash_m={"sun_planet": float(sp.half_backlash_cold_m), "planet_ring": float(pr.half_backlash_cold_m)},
        sun_planet_stiffness=_fourier(sp.stiffness_cold_n_per_m, sp.stiffness_cold_cos_n_per_m, sp.stiffness_cold_sin_n_per_m),
        planet_ring_stiffness=_fourier(pr.stiffness_cold_n_per_m, pr.stiffness_cold_cos_n_per_m, pr.stiffness_cold_sin_n_per_m))
    return dataclasses.replace(p0, reference_stiffness_n_per_m=p0.reference_stiffness,
                               reference_length_m=p0.reference_length)


def _add_series(a, b, sign=1.0):
    """Fourier coefficients a + sign·b, the shorter padded with zeros."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(a.size, b.size)
    return tuple(np.pad(a, (0, n - a.size)) + sign * np.pad(b, (0, n - b.size)))


@dataclass(frozen=True)
class ThermalSweepFactory:
    """Picklable value → thermal :class:`ForcedSystem` of one reading for a sweep over ``parameter``.

    ``parameter`` "omega": value Ω, tables over sun speed ``x`` (rad/s); "torque": value T_s
    (N·m), tables over torque. Tables (one row per operating point): half backlash per mesh (m),
    hot stiffness Fourier coefficients per mesh (N/m), mean thermal stiffness per mesh (N/m),
    thermal transmission error Fourier coefficients per mesh (m, positive = the mesh closes).
    ``reading`` in :data:`READINGS`. Values outside ``x`` raise :class:`InputError` (no clamping).
    """

    base: object
    parameter: str
    x: tuple
    tables: tuple  # ((name, rows), ...) with rows a tuple of tuples
    reading: str = "study"

    def __post_init__(self):
        if self.parameter not in ("omega", "torque"):
            raise InputError("parameter", self.parameter, "omega | torque")
        if self.reading not in READINGS:
            raise InputError("reading", self.reading, " | ".join(READINGS))

    def _row(self, name, xv):
        rows = np.asarray(dict(self.tables)[name], float)
        xs = np.asarray(self.x, float)
        return np.array([np.interp(xv, xs, rows[:, j]) for j in range(rows.shape[1])])

    def operating_value(self, value) -> float:
        """Sun speed (rad/s) or torque (N·m) of ``value``, checked to lie inside the thermal data."""
        xv = with_parameter(self.base, "omega", float(value)).sun_speed_from_omega() \
            if self.parameter == "omega" else float(value)
        lo, hi = min(self.x), max(self.x)
        if not lo * (1 - 1e-9) <= xv <= hi * (1 + 1e-9):
            unit = "rad/s sun speed" if self.parameter == "omega" else "N·m"
            raise InputError(f"thermal data at {self.parameter} = {value:g}", f"{xv:.6g} {unit}",
                             f"within the computed operating points {lo:.6g}–{hi:.6g} {unit} (thermal data "
                             "are interpolated, never held beyond the computed range)")
        return xv

    def parameters(self, value):
        xv = self.operating_value(value)
        p = with_parameter(self.base, self.parameter, float(value))
        meshes = {}
        for short, name in (("sp", "sun_planet"), ("pr", "planet_ring")):
            mesh = getattr(p, name)
            hb = float(self._row(f"half_backlash_{short}", xv)[0])
            mean = float(self._row(f"km_{short}", xv)[0])
            k = _fourier(mean, self._row(f"cos_{short}", xv), self._row(f"sin_{short}", xv))
            change = {}
            if self.reading == "study":
                kt = float(self._row(f"kt_{short}", xv)[0])
                if np.isfinite(kt):
                    k = k.in_series_with(kt)
            elif self.reading == "physical":
                # the model's TE opens the mesh when positive; e_T closes it when positive
                change = dict(transmission_error_cos_m=_add_series(mesh.transmission_error_cos_m,
                                                                   self._row(f"te_cos_{short}", xv), -1.0),
                              transmission_error_sin_m=_add_series(mesh.transmission_error_sin_m,
                                                                   self._row(f"te_sin_{short}", xv), -1.0))
            meshes[name] = dataclasses.replace(mesh, half_backlash_m=hb, stiffness=k, **change)
        return dataclasses.replace(p, **meshes)

    def __call__(self, value):
        return planetary_system(self.parameters(value))


def thermal_tables(sweep) -> tuple:
    """The interpolation tables of :class:`ThermalSweepFactory` from a thermal sweep."""
    tabs = []
    for mesh, short in (("sun_planet", "sp"), ("planet_ring", "pr")):
        rows = [p.meshes[mesh] for p in sweep.points]
        tabs.append((f"half_backlash_{short}", np.array([[m.half_backlash_hot_m] for m in rows])))
        tabs.append((f"km_{short}", np.array([[m.stiffness_hot_n_per_m] for m in rows])))
        tabs.append((f"cos_{short}", np.vstack([m.stiffness_hot_cos_n_per_m for m in rows])))
        tabs.append((f"sin_{short}", np.vstack([m.stiffness_hot_sin_n_per_m for m in rows])))
        tabs.append((f"kt_{short}", np.array([[m.stiffness_thermal_n_per_m] for m in rows])))
        tabs.append((f"te_cos_{short}", np.vstack([m.te_cos_m for m in rows])))
        tabs.append((f"te_sin_{short}", np.vstack([m.te_sin_m for m in rows])))
    return tuple((n, tuple(map(tuple, np.asarray(r, float)))) for n, r in tabs)


def extension_speeds(base, speeds_rad_per_s, omega_min: float, omega_max: float,
                     step: float = EXTENSION_STEP) -> list[float]:
    """Sun speeds (rad/s) to add to the computed ones so that [omega_min, omega_max] is covered:
    geometric steps of at most ``step`` beyond each end, the last one at the Ω limit itself."""
    lo, hi = float(np.min(speeds_rad_per_s)), float(np.max(speeds_rad_per_s))
    w_min, w_max = base.sun_speed_from_omega(omega_min), base.sun_speed_from_omega(omega_max)
    out = []
    for start, target in ((hi, w_max), (lo, w_min)):
        ratio = target / start
        if abs(math.log(ratio)) > 1e-12 and (target > hi or target < lo):
            n = int(math.ceil(abs(math.log(ratio)) / math.log(step)))
            out += [start * ratio ** (i / n) for i in range(1, n + 1)]
    return sorted(out)


def merge_sweeps(a: ThermalSweep, points: list, x: list) -> ThermalSweep:
    """``a`` with more chain results (``points`` at ``x``), sorted by x."""
    xs = np.concatenate([a.x, np.asarray(x, float)])
    pts = list(a.points) + list(points)
    order = np.argsort(xs, kind="stable")
    return ThermalSweep(a.variable, xs[order], tuple(pts[i] for i in order))


def rich_omega(result, lo: float, hi: float) -> float:
    """The Ω of the original diagram ``result`` with the largest LLE among lo <= Ω <= hi."""
    v = np.asarray(result.values, float)
    inside = (v >= lo) & (v <= hi)
    if not inside.any():
        raise InputError("rich Ω", f"{lo:g}–{hi:g}", "a range that contains Ω points of the original diagram")
    lle = np.where(inside, np.nan_to_num(np.asarray(result.lle_per_period, float), nan=-np.inf), -np.inf)
    return float(v[int(np.argmax(lle))])


@dataclass
class DynamicsStage:
    """Results of the dynamics stage.

    ``results``: bifurcation results by name ``<sweep>_<system>``, sweep in "omega", "torque",
    "torque_rich", system "original" or a reading of :data:`READINGS`; ``panels``: response
    panels (PNG path, caption); ``omega_torque_sweep``, ``omega_rich``: the Ω of the torque sweeps;
    ``natural_frequency_rad_per_s`` ω_n; ``omega_covered``: the Ω range of the thermal data;
    ``thermal_omega``: "extend" or "restrict"; ``extension_rpm``: sun speeds added to the thermal
    grid (rpm); ``speed_sweep``: the thermal data of the Ω diagrams; ``rich_torque_sweep``: the
    thermal data of the torque sweep at ``omega_rich``; ``base``: the original parameters.
    """

    results: dict
    panels: list = field(default_factory=list)
    omega_torque_sweep: float = 0.0
    omega_rich: float = 0.0
    natural_frequency_rad_per_s: float = 0.0
    omega_covered: tuple = (0.0, 0.0)
    thermal_omega: str = "extend"
    extension_rpm: tuple = ()
    speed_sweep: object = None
    rich_torque_sweep: object = None
    base: object = None


def _nearest(sweep, x):
    return sweep.points[int(np.argmin(np.abs(sweep.x - x)))]


def _representatives(values, labels, k=3):
    """One Ω per distinct motion label (the middle of its longest run), at most ``k``."""
    runs, start = [], 0
    for i in range(1, len(labels) + 1):
        if i == len(labels) or labels[i] != labels[start]:
            runs.append((i - start, labels[start], values[(start + i - 1) // 2]))
            start = i
    best = {}
    for length, lab, v in runs:
        if lab not in best or length > best[lab][0]:
            best[lab] = (length, v)
    chosen = sorted(best.items(), key=lambda kv: -kv[1][0])[:k]
    return sorted((v, lab) for lab, (_, v) in chosen)


def _within(omegas, lo, hi):
    """The Ω of ``omegas`` in [lo, hi], ends included up to round-off (1e-9 relative): the Ω of
    the first and last thermal points, recomputed from their speeds, may differ in the last bits."""
    return omegas[(omegas >= lo * (1 - 1e-9)) & (omegas <= hi * (1 + 1e-9))]


def _torque_base(case, base, sweep, omega):
    t0 = float(np.min(sweep.x))
    tb = original_parameters(case, _nearest(sweep, t0), t0)
    return dataclasses.replace(tb, omega=omega, reference_stiffness_n_per_m=base.reference_stiffness,
                               reference_length_m=base.reference_length)


def run_dynamics_stage(case, prof, speed_sweep, torque_sweep, outdir: Path, cache, thermal_points,
                       scheduler=None, workers=None, panels: bool = True) -> DynamicsStage:
    """Bifurcation diagrams with LLE over Ω and over torque (at two Ω), original and every reading,
    and Poincaré/phase/spectrum panels at the main regimes of each Ω diagram.

    ``thermal_points(ops)`` runs the thermal chain at a list of :class:`OperatingPoint` and
    returns the results in order (cached): it extends the thermal data where the Ω mapping needs it.
    ``panels=False`` skips the response panels.
    """
    from planetherm.case import rad_per_s_to_rpm
    from planetherm.dynamics.plots import plot_response_panel
    from planetherm.validation.progress import progress
    from planetherm.validation.sweep_data import bifurcation_dataset, write_netcdf

    sw, dyn = case.sweeps, case.dynamics
    base = original_parameters(case, speed_sweep.points[reference_index(case, speed_sweep)], sw.speed_torque_n_m)
    omegas = np.linspace(dyn.omega_min, dyn.omega_max, prof.omega_points)
    ext = []
    if dyn.thermal_omega == "extend":
        ext = extension_speeds(base, speed_sweep.x, dyn.omega_min, dyn.omega_max)
        if ext:
            pts = thermal_points([OperatingPoint(w, sw.speed_torque_n_m) for w in ext])
            speed_sweep = merge_sweeps(speed_sweep, pts, ext)
    covered = (base.omega_from_sun_speed(float(np.min(speed_sweep.x))),
               base.omega_from_sun_speed(float(np.max(speed_sweep.x))))
    thermal_omegas = _within(omegas, *covered)
    executor = "dask" if scheduler else "process"
    results = {}
    factories = {}

    def run(name, factory, values, parameter):
        factories[name] = factory
        key = cache.key("dynamics", {"factory": repr(factory), "values": values,
                                     "n_transient": prof.n_transient, "n_record": prof.n_record},
                        version=DYNAMICS_VERSION)
        with cache.scratch("dynamics", key) as ckdir, \
                progress(total=len(values), desc=f"bifurcation, {name.replace('_', ' ')}", unit="point") as bar:
            res = bifurcation(factory, values, parameter=parameter, executor=executor, workers=workers,
                              scheduler=scheduler, checkpoint_dir=str(ckdir), n_transient=prof.n_transient,
                              n_record=prof.n_record, progress=lambda n, total: bar.update(n - bar.n))
        write_netcdf(bifurcation_dataset(res, factory, name, SYSTEM_TITLES[name]),
                     outdir / "data" / f"bifurcation_{name}.nc")
        results[name] = res

    speed_tables = thermal_tables(speed_sweep)
    run("omega_original", PlanetarySweep(base, "omega"), omegas, "omega")
    for reading in READINGS:
        run(f"omega_{reading}", ThermalSweepFactory(base, "omega", tuple(speed_sweep.x), speed_tables, reading),
            thermal_omegas, "omega")

    omega_t = base.omega_from_sun_speed(sw.torque_speed_rad_per_s)
    omega_r = rich_omega(results["omega_original"], *covered)
    w_rich = base.sun_speed_from_omega(omega_r)
    # thermal data at the rich Ω's speed at three torques of the run's torque range (the chain's
    # results are close to linear in torque, claim T3: R² ≥ 0.998 on the reference case)
    t_rich = np.unique([float(np.min(torque_sweep.x)), float(np.median(torque_sweep.x)), float(np.max(torque_sweep.x))])
    rich_pts = thermal_points([OperatingPoint(w_rich, float(t)) for t in t_rich])
    rich_sweep = ThermalSweep("torque", t_rich, tuple(rich_pts))
    torques = np.linspace(float(np.min(torque_sweep.x)), float(np.max(torque_sweep.x)), prof.torque_points)
    for sweep_name, tsweep, om in (("torque", torque_sweep, omega_t), ("torque_rich", rich_sweep, omega_r)):
        tb = _torque_base(case, base, tsweep, om)
        tables = thermal_tables(tsweep)
        run(f"{sweep_name}_original", PlanetarySweep(tb, "torque"), torques, "torque")
        for reading in READINGS:
            run(f"{sweep_name}_{reading}", ThermalSweepFactory(tb, "torque", tuple(tsweep.x), tables, reading),
                torques, "torque")

    made = []
    figdir = outdir / "figures"
    chosen = [(name, value) for name in ("omega_original",) + tuple(f"omega_{r}" for r in READINGS)
              for value, _ in _representatives(list(results[name].values), list(results[name].motion))] if panels else []
    import matplotlib.pyplot as plt

    for name, value in progress(chosen, desc="response panels", unit="panel"):
        system = factories[name](value)
        resp = steady_response(system, n_transient=prof.n_transient, n_record=prof.n_record, n_dense=64)
        png = figdir / f"panel_{name}_{value:.4f}.png"
        title = f"{SYSTEM_TITLES[name]}, Ω = {value:.3f}: {resp.motion.label}"
        fig = plot_response_panel(resp, component=0, labels=list(system.labels), title=title)
        fig.savefig(png, dpi=110)
        fig.savefig(png.with_suffix(".svg"))
        plt.close(fig)
        made.append((png, title))
    return DynamicsStage(results, made, omega_t, omega_r, base.natural_frequency_rad_per_s, covered,
                         dyn.thermal_omega, tuple(rad_per_s_to_rpm(w) for w in ext), speed_sweep, rich_sweep, base)
