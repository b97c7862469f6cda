"""Speed × torque operating maps: motion type and impact state over the operating range.

For every (sun speed, sun torque) cell the steady response is computed (transient, recorded
periods, largest Lyapunov exponent by the variational equations) and classified
(:func:`~planetherm.dynamics.analysis.classify_motion`): P1 (period-1), Pk (period k > 1), QP
(quasi-periodic: not periodic, LLE ≤ 0.01 per period), chaos (LLE > 0.01 per period), plus the
worst impact state of the two meshes (:func:`~planetherm.dynamics.analysis.impact_state`).

Generic over a factory ``(speed_rad_per_s, torque_n_m) → ForcedSystem``
(:class:`PlanetaryOperatingFactory` for the original system; the integrator passes one per
thermal reading). Each torque is one task: its speeds are visited increasing with the state
carried forward (a run-up at constant load), so rows are independent and run in parallel on
local processes or a Dask cluster. Every finished cell is checkpointed atomically (the sweeps'
format, :mod:`planetherm.dynamics.sweep`), so an interrupted map resumes where it stopped.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import time
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from .analysis import IMPACT_STATES
from .parameters import PlanetaryParameters, with_parameter
from .response import ForcedSystem, planetary_system
from planetherm.workers import folder_lock, run_tasks

from .sweep import SweepSettings, _atomic_write_json, _atomic_write_npz, _read_npz_json, _run_chunk

__all__ = ["MOTION_TYPES", "PlanetaryOperatingFactory", "OperatingMap", "operating_map",
           "motion_type"]

#: motion-type codes of :attr:`OperatingMap.motion` (−1: not computed)
MOTION_TYPES = ("P1", "Pk", "QP", "chaos", "failed")


def motion_type(kind, period, status=0) -> int:
    """Code into :data:`MOTION_TYPES` of a classified motion."""
    if status != 0:
        return 4
    if kind == "periodic":
        return 0 if int(period) == 1 else 1
    return 2 if kind == "quasi-periodic" else 3


@dataclass(frozen=True)
class PlanetaryOperatingFactory:
    """Picklable (speed_rad_per_s, torque_n_m) → planetary :class:`ForcedSystem`.

    The dimensionless scales (k̄, b_c) are frozen at those of ``params`` so that Ω = ω_m/ω_n
    means the same at every torque."""

    params: PlanetaryParameters

    def __post_init__(self):
        p = self.params
        object.__setattr__(self, "params", dataclasses.replace(
            p, reference_stiffness_n_per_m=p.reference_stiffness,
            reference_length_m=p.reference_length))

    def omega(self, speed_rad_per_s):
        """Dimensionless mesh frequency Ω at a sun speed (rad/s)."""
        return self.params.omega_from_sun_speed(speed_rad_per_s)

    def __call__(self, speed_rad_per_s, torque_n_m) -> ForcedSystem:
        p = with_parameter(self.params, "sun_torque_n_m", float(torque_n_m))
        return planetary_system(with_parameter(p, "sun_speed_rad_per_s", float(speed_rad_per_s)))


@dataclass(frozen=True)
class _Row:
    """One torque row of a map as a speed → system factory (for the sweep's chunk runner)."""

    factory: object
    torque_n_m: float

    def __call__(self, speed_rad_per_s):
        return self.factory(float(speed_rad_per_s), self.torque_n_m)


@dataclass
class OperatingMap:
    """Map over ``speeds_rad_per_s`` (S,) × ``torques_n_m`` (Q,): arrays of shape (Q, S).

    ``motion`` code into :data:`MOTION_TYPES` (−1: missing), ``period`` (0: not periodic),
    ``lle_per_period``, ``impact_code`` (Q, S, 2) into IMPACT_STATES for (sun–planet,
    planet–ring), worst planet (−1: no impact data); ``omega`` (S,) the dimensionless mesh
    frequency when the factory provides it; ``complete``; ``computed`` cells computed in this
    call; ``wall_time_s``.
    """

    speeds_rad_per_s: np.ndarray
    torques_n_m: np.ndarray
    motion: np.ndarray
    period: np.ndarray
    lle_per_period: np.ndarray
    impact_code: np.ndarray
    omega: np.ndarray | None = None
    complete: bool = True
    computed: int = 0
    wall_time_s: float = 0.0

    @property
    def speeds_rpm(self):
        return self.speeds_rad_per_s * 30.0 / math.pi

    @property
    def worst_impact(self):
        """(Q, S) worst impact code over both meshes."""
        return self.impact_code.max(axis=-1)

    def counts(self):
        """{motion type: number of cells} and {impact state: number of cells}."""
        m = {name: int(np.sum(self.motion == k)) for k, name in enumerate(MOTION_TYPES)}
        w = self.worst_impact
        i = {name: int(np.sum(w == k)) for k, name in enumerate(IMPACT_STATES)}
        return m, i

    def save(self, directory, stem="operating_map"):
        os.makedirs(directory, exist_ok=True)
        arrays = dict(speeds_rad_per_s=self.speeds_rad_per_s, torques_n_m=self.torques_n_m,
                      motion=self.motion, period=self.period,
                      lle_per_period=self.lle_per_period, impact_code=self.impact_code)
        if self.omega is not None:
            arrays["omega"] = self.omega
        _atomic_write_npz(os.path.join(directory, stem + ".npz"), **arrays)
        m, i = self.counts()
        _atomic_write_json(os.path.join(directory, stem + ".json"), {
            "motion_types": list(MOTION_TYPES), "impact_states": list(IMPACT_STATES),
            "meshes": ["sun_planet", "planet_ring"], "complete": self.complete,
            "wall_time_s": self.wall_time_s, "motion_counts": m, "impact_counts": i})

    @classmethod
    def load(cls, directory, stem="operating_map"):
        meta, a = _read_npz_json(directory, stem)
        return cls(a["speeds_rad_per_s"], a["torques_n_m"], a["motion"], a["period"],
                   a["lle_per_period"], a["impact_code"], a.get("omega"), meta["complete"], 0,
                   meta["wall_time_s"])


def _fingerprint(factory, speeds, torques, settings):
    txt = repr((factory, np.asarray(speeds, float).tolist(), np.asarray(torques, float).tolist(),
                dataclasses.asdict(settings)))
    return hashlib.sha256(txt.encode()).hexdigest()


def _row_task(factory, speeds, iq, torque, settings, ckdir, max_new, fingerprint):
    # checkpoints verified against the map's fingerprint (a stale or damaged cell is recomputed)
    pts = _run_chunk(_Row(factory, float(torque)), speeds, list(range(len(speeds))),
                     f"q{iq:04d}", settings, ckdir, max_new, fingerprint)
    out = []
    for scal, arrays in pts:  # keep only what the map needs (Poincaré points stay on disk)
        out.append((int(scal["index"]), motion_type(scal["kind"], scal["period"],
                                                    scal["status"]),
                    int(scal["period"]), float(scal["lle_per_period"]),
                    np.asarray(arrays["impact_code"], int), bool(scal.get("_new", False))))
    return iq, out


def _execute(tasks, executor, workers, scheduler, ckdir, total, progress):
    """Run the torque rows serially, on local processes or on a Dask cluster."""
    def report():
        if progress is not None and ckdir:
            progress(sum(1 for n in os.listdir(ckdir) if n.startswith("q")
                         and n.endswith(".json")), total)

    if not tasks:
        return []
    n = min(workers or os.cpu_count() or 1, len(tasks))
    return run_tasks(_row_task, tasks, executor=executor, workers=n, scheduler=scheduler, report=report)


def operating_map(factory, speeds_rad_per_s, torques_n_m, *, executor="process", workers=None,
                  scheduler=None, checkpoint_dir=None, max_new_points=None, progress=None,
                  settings=None, **setting_overrides) -> OperatingMap:
    """Speed × torque map of motion type and impact state (module docstring).

    Parameters
    ----------
    factory : picklable callable (speed_rad_per_s, torque_n_m) → :class:`ForcedSystem`, e.g.
        :class:`PlanetaryOperatingFactory`; a :class:`PlanetaryParameters` is wrapped in one.
    speeds_rad_per_s, torques_n_m : the grid (sun speed in rad/s, sun torque in N·m).
    executor : "process" | "dask" | "serial"; ``workers`` local processes (default CPU count);
        ``scheduler`` a Dask address or ``Client``.
    checkpoint_dir : resumable per-cell checkpoints (a folder of one map only).
    max_new_points : compute at most this many new cells per torque row (a time box; the map is
        then incomplete and a later call resumes).
    progress : ``progress(cells_done, cells_total)`` about once a second (needs checkpoints).
    settings : :class:`SweepSettings` (transient, recorded periods, LLE, ...), or its fields as
        keywords; defaults for maps: 300 transient and 100 recorded periods.
    """
    from planetherm.errors import InputError

    start = time.perf_counter()
    if isinstance(factory, PlanetaryParameters):
        factory = PlanetaryOperatingFactory(factory)
    base = settings or SweepSettings(n_transient=300, n_record=100)
    settings = dataclasses.replace(base, **setting_overrides)
    speeds = np.sort(np.asarray(speeds_rad_per_s, float).ravel())
    torques = np.sort(np.asarray(torques_n_m, float).ravel())
    for name, v in (("speeds_rad_per_s", speeds), ("torques_n_m", torques)):
        if v.size == 0 or not np.all(np.isfinite(v)) or np.any(v <= 0):
            raise InputError(name, v.tolist()[:5], "a non-empty grid of positive values")
    if executor not in ("process", "dask", "serial"):
        raise InputError("executor", executor, "'process', 'dask' or 'serial'")
    fp = _fingerprint(factory, speeds, torques, settings)
    lock = folder_lock(checkpoint_dir, "checkpoint_dir") if checkpoint_dir else nullcontext()
    with lock:
        if checkpoint_dir:
            man = os.path.join(checkpoint_dir, "map.json")
            if os.path.exists(man):
                with open(man) as fh:
                    if json.load(fh).get("fingerprint") != fp:
                        raise InputError("checkpoint_dir", checkpoint_dir,
                                         "a folder of the same map (or an empty one)",
                                         "it holds checkpoints of a different map")
            else:
                _atomic_write_json(man, {"fingerprint": fp,
                                         "speeds_rad_per_s": speeds.tolist(),
                                         "torques_n_m": torques.tolist()})
        tasks = [(factory, speeds, iq, q, settings, checkpoint_dir, max_new_points, fp)
                 for iq, q in enumerate(torques)]
        results = _execute(tasks, executor, workers, scheduler, checkpoint_dir,
                           speeds.size * torques.size, progress)
    Q, S = torques.size, speeds.size
    motion = np.full((Q, S), -1, int)
    period = np.zeros((Q, S), int)
    lle = np.full((Q, S), np.nan)
    icode = np.full((Q, S, 2), -1, int)
    new = 0
    for iq, cells in results:
        for i, m, k, lpp, ic, is_new in cells:
            motion[iq, i], period[iq, i], lle[iq, i], icode[iq, i] = m, k, lpp, ic
            new += is_new
    omega = (np.array([factory.omega(w) for w in speeds]) if hasattr(factory, "omega")
             else None)
    return OperatingMap(speeds, torques, motion, period, lle, icode, omega,
                        bool(np.all(motion >= 0)), int(new), time.perf_counter() - start)
