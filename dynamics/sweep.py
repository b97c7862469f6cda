"""Bifurcation sweeps over any parameter, in parallel, resumable.

A sweep visits parameter values in order (``direction="up"`` or ``"down"``) and carries the final
state of each point forward as the initial state of the next (continuation of the attractor, so
that up and down sweeps reveal hysteresis). The ordered values are split into contiguous chunks
of at most :data:`CHAIN_POINTS` points (a fixed layout, whatever the number of workers), one task
per chunk; each chunk starts from the system's default initial state. Results are therefore
bit-identical for any worker count, and a resume may use another one.

Executors: ``"process"`` (default, :class:`concurrent.futures.ProcessPoolExecutor`), ``"dask"``
(``dask.distributed``; give ``scheduler`` = address string or a ``Client``), ``"serial"``.

Checkpoints (:mod:`.checkpoints`): with ``checkpoint_dir`` every finished point is written
atomically and checksummed; a rerun verifies them, discards bad ones with a warning, and
computes only the rest. A lock file keeps two runs out of one folder. Every value is checked in
the parent (by building its system) before any worker starts; local workers die with the parent.
"""
from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import time
from dataclasses import dataclass, field

import numpy as np

from planetherm.errors import InputError
from planetherm.workers import folder_lock, run_tasks

from .analysis import IMPACT_STATES
from .checkpoints import point_tag, prune_points, read_manifest, read_point, write_manifest, write_point
from .parameters import PlanetaryParameters, with_parameter
from .response import ForcedSystem, planetary_system, steady_response

__all__ = ["PlanetarySweep", "IndexSweep", "SweepSettings", "BifurcationResult", "bifurcation",
           "CHAIN_POINTS"]

CHAIN_POINTS = 30  # longest continuation chain of one task (the chunk layout never depends on workers)


@dataclass(frozen=True)
class PlanetarySweep:
    """Picklable factory value → planetary :class:`ForcedSystem` (see
    :func:`~planetherm.dynamics.parameters.with_parameter` for ``name``)."""

    params: PlanetaryParameters
    name: str = "omega"

    def __call__(self, value) -> ForcedSystem:
        return planetary_system(with_parameter(self.params, self.name, float(value)))


@dataclass(frozen=True)
class IndexSweep:
    """Factory for a generic ODE: sets ``p[index] = value``. ``rhs``/``jac`` must be importable
    module-level numba functions (they are pickled by reference). If ``period_index`` is given
    the forcing period is 2π/p[period_index] (p[index] an angular frequency)."""

    rhs: object
    p: tuple
    index: int
    period: float
    y0: tuple
    jac: object = None
    period_index: int | None = None
    switch_phases: tuple = ()

    def __call__(self, value) -> ForcedSystem:
        p = np.array(self.p, float)
        p[self.index] = float(value)
        T = 2 * np.pi / p[self.period_index] if self.period_index is not None else self.period
        return ForcedSystem(self.rhs, self.jac, p, T, np.asarray(self.switch_phases, float),
                            np.asarray(self.y0, float))


@dataclass(frozen=True)
class SweepSettings:
    n_transient: int = 500
    n_record: int = 200
    n_dense: int = 16
    lyapunov: str | None = "auto"
    rtol: float = 1e-6
    atol: float = 1e-9
    n_max: int = 64
    tol: float = 1e-4
    carry_state: bool = True


def _summarise(resp):
    """Scalars and small arrays of one point (JSON-able + arrays)."""
    scal = {"lle": float(resp.lle), "lle_per_period": float(resp.lle_per_period),
            "motion": resp.motion.label, "period": int(resp.motion.period),
            "kind": resp.motion.kind, "zero_one": float(resp.motion.zero_one),
            "status": int(resp.status), "nfev": int(resp.nfev)}
    impact_code = np.full(2, -1, dtype=int)
    fractions = np.full((2, 3), np.nan)
    for j, name in enumerate(("sun_planet", "planet_ring")):
        states = resp.impacts.get(name)
        if states:
            impact_code[j] = max(s.code for s in states)
            fractions[j] = np.mean([[s.contact, s.separation, s.back_contact] for s in states],
                                   axis=0)
            scal[f"impact_{name}"] = IMPACT_STATES[impact_code[j]]
    arrays = {"strobe": resp.strobe, "y_final": resp.y_final, "impact_code": impact_code,
              "fractions": fractions}
    return scal, arrays


def _atomic_write_npz(path, **arrays):
    tmp = f"{path}.tmp{os.getpid()}.npz"
    np.savez(tmp, **arrays)
    os.replace(tmp, path)


def _atomic_write_json(path, obj):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as fh:
        json.dump(obj, fh)
    os.replace(tmp, path)


def _read_npz_json(directory, stem):
    """(metadata, arrays) of a result saved as ``stem``.json + ``stem``.npz."""
    with open(os.path.join(directory, stem + ".json")) as fh:
        meta = json.load(fh)
    with np.load(os.path.join(directory, stem + ".npz"), allow_pickle=False) as d:
        arrays = {k: d[k] for k in d.files}
    return meta, arrays


def _run_chunk(factory, values, indices, direction, settings, ckdir, max_new, fingerprint=""):
    """Run contiguous sweep points in order, carrying the state; returns list of points."""
    out = []
    y = None
    new = 0
    for value, idx in zip(values, indices):
        tag = point_tag(direction, idx)
        got = None
        if ckdir:
            got = read_point(ckdir, tag, fingerprint=fingerprint, index=int(idx), value=float(value),
                             n_record=settings.n_record)
            got = got if isinstance(got, tuple) else None  # the parent pruned bad ones already
        if got is None:
            if max_new is not None and new >= max_new:
                break
            system = factory(value)
            y0 = y if (settings.carry_state and y is not None) else None
            resp = steady_response(system, n_transient=settings.n_transient,
                                   n_record=settings.n_record, y0=y0,
                                   lyapunov=settings.lyapunov, n_dense=settings.n_dense,
                                   rtol=settings.rtol, atol=settings.atol,
                                   n_max=settings.n_max, tol=settings.tol)
            scal, arrays = _summarise(resp)
            # a stopped integration leaves the unreached strobe points at 0, which would be
            # classified (as period-1) like a real motion
            if resp.status != 0:
                from .integrator import _MESSAGES
                raise InputError(f"{getattr(factory, 'name', 'parameter')} = {float(value)!r}",
                                 f"an integration that stopped (status {resp.status}: {_MESSAGES[resp.status]})",
                                 "a sweep value whose response can be integrated",
                                 "Nothing was written for this point.")
            if not (np.all(np.isfinite(arrays["strobe"])) and np.all(np.isfinite(arrays["y_final"]))):
                raise InputError(f"{getattr(factory, 'name', 'parameter')} = {float(value)!r}",
                                 "a response with NaN/inf states", "a sweep value whose response stays finite",
                                 "The integration diverged; nothing was written for this point.")
            scal.update(value=float(value), index=int(idx), computed_pid=os.getpid(),
                        computed_at=time.time())
            if ckdir:
                write_point(ckdir, tag, scal, arrays, fingerprint)
            got = (scal, arrays)
            new += 1
            got[0]["_new"] = True
        y = got[1]["y_final"]
        out.append(got)
    return out


@dataclass
class BifurcationResult:
    """Sweep result, points in the order of ``values`` (not of the sweep direction).

    ``strobe`` (K, n_record, n) Poincaré points, ``lle`` (K,) per dimensionless time unit,
    ``lle_per_period``, ``motion`` labels, ``period`` (0: not periodic), ``impact_code`` (K, 2)
    index into IMPACT_STATES for (sun–planet, planet–ring) (worst planet), ``fractions``
    (K, 2, 3) time fractions (contact, separation, back contact) averaged over the planets,
    ``computed`` indices computed in this call (the others were loaded from checkpoints).
    """

    parameter: str
    values: np.ndarray
    direction: str
    strobe: np.ndarray
    lle: np.ndarray
    lle_per_period: np.ndarray
    motion: list
    period: np.ndarray
    impact_code: np.ndarray
    fractions: np.ndarray
    labels: tuple = ()
    computed: list = field(default_factory=list)
    complete: bool = True
    wall_time_s: float = 0.0

    def save(self, directory, stem="bifurcation"):
        """Write ``<stem>.npz`` (arrays) and ``<stem>.json`` (metadata) into ``directory``."""
        os.makedirs(directory, exist_ok=True)
        _atomic_write_npz(os.path.join(directory, stem + ".npz"), values=self.values,
                          strobe=self.strobe, lle=self.lle, lle_per_period=self.lle_per_period,
                          period=self.period, impact_code=self.impact_code,
                          fractions=self.fractions)
        _atomic_write_json(os.path.join(directory, stem + ".json"), {
            "parameter": self.parameter, "direction": self.direction, "motion": self.motion,
            "labels": list(self.labels), "impact_states": list(IMPACT_STATES),
            "fractions_order": ["contact", "separation", "back_contact"],
            "meshes": ["sun_planet", "planet_ring"], "complete": self.complete,
            "wall_time_s": self.wall_time_s})

    @classmethod
    def load(cls, directory, stem="bifurcation"):
        meta, arr = _read_npz_json(directory, stem)
        return cls(meta["parameter"], arr["values"], meta["direction"], arr["strobe"],
                   arr["lle"], arr["lle_per_period"], meta["motion"], arr["period"],
                   arr["impact_code"], arr["fractions"], tuple(meta["labels"]), [],
                   meta["complete"], meta["wall_time_s"])


def _points_done(ckdir, direction) -> int:
    """Finished points of a sweep in its checkpoint folder (their .json marks them done)."""
    prefix = f"{direction}_"
    return sum(1 for n in os.listdir(ckdir) if n.startswith(prefix) and n.endswith(".json"))


def _chunks(order, n_chunks):
    n_chunks = max(1, min(n_chunks, len(order)))
    return [list(c) for c in np.array_split(np.asarray(order), n_chunks) if len(c)]


def _fingerprint(factory, values, direction, settings, parts):
    # the chunk layout fixes the continuation chains, so it is part of what a resume must match;
    # the worker count is not
    txt = repr((factory, np.asarray(values, float).tolist(), direction,
                dataclasses.asdict(settings), [[int(i) for i in c] for c in parts]))
    return hashlib.sha256(txt.encode()).hexdigest()


def _validate(factory, values, settings, parameter):
    """Check every sweep argument here, in the parent, before any worker starts."""
    if values.ndim != 1:  # an empty sweep is allowed (an empty result, e.g. a range cut to nothing)
        raise InputError("values", values.tolist(), "a 1-D sequence of numbers")
    if not np.all(np.isfinite(values)):
        raise InputError(parameter, values.tolist(), "finite values")
    for name, lo in (("n_transient", 0), ("n_record", 1), ("n_dense", 1), ("n_max", 1)):
        v = getattr(settings, name)
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= 10**7:
            raise InputError(name, v, f"an integer from {lo} to 1e7")
    for name in ("rtol", "atol", "tol"):
        v = getattr(settings, name)
        if not (isinstance(v, (int, float)) and np.isfinite(v) and 0 < v < 1):
            raise InputError(name, v, "a number > 0 and < 1")
    for v in values:  # building each system validates the parameter name and every value
        factory(v)


def bifurcation(factory, values, *, parameter=None, direction="up", settings=None,
                executor="process", workers=None, scheduler=None, chunks=None,
                checkpoint_dir=None, max_new_points=None, progress=None, **setting_overrides):
    """Bifurcation diagram with LLE, motion class and impact states along a parameter sweep.

    Parameters
    ----------
    factory : callable value → :class:`ForcedSystem`, picklable (:class:`PlanetarySweep`,
        :class:`IndexSweep`), or a :class:`PlanetaryParameters` (sweeps ``parameter``,
        default "omega").
    values : parameter values (any order; they are visited sorted up or down).
    direction : "up" (increasing) or "down".
    settings : :class:`SweepSettings` (or give its fields as keywords).
    executor : "process" | "dask" | "serial"; ``workers`` processes (default os.cpu_count());
        ``scheduler`` a dask address (e.g. "tcp://10.0.0.1:8786") or ``Client``.
    chunks : number of contiguous chunks (default: ⌈K / CHAIN_POINTS⌉; never the worker count).
    checkpoint_dir : directory for resumable per-point checkpoints.
    max_new_points : stop each chunk after computing this many new points (a time box; the
        result is then marked incomplete and a later call resumes).
    progress : callable ``progress(points_done, points_total)``, called about once a second
        while the sweep runs (needs ``checkpoint_dir``: the finished points are counted there).
    """
    start = time.perf_counter()
    if isinstance(factory, PlanetaryParameters):
        factory = PlanetarySweep(factory, parameter or "omega")
    parameter = parameter or getattr(factory, "name", None) or "parameter"
    settings = dataclasses.replace(settings or SweepSettings(), **setting_overrides)
    try:
        values = np.asarray(values, float)
    except (TypeError, ValueError):
        raise InputError("values", values, "a sequence of numbers") from None
    if direction not in ("up", "down"):
        raise InputError("direction", direction, "'up' or 'down'")
    if executor not in ("process", "dask", "serial"):
        raise InputError("executor", executor, "'process', 'dask' or 'serial'")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError("workers", workers, "an integer >= 1")
    _validate(factory, values, settings, parameter)
    order = np.argsort(values, kind="stable")
    if direction == "down":
        order = order[::-1]
    n_chunks = chunks or -(-len(order) // CHAIN_POINTS)
    parts = _chunks(order, n_chunks)
    fp = _fingerprint(factory, values, direction, settings, parts)
    workers = 1 if executor == "serial" else (workers or os.cpu_count() or 1)
    lock = folder_lock(checkpoint_dir, "checkpoint_dir") if checkpoint_dir else contextlib.nullcontext()
    with lock:
        if checkpoint_dir:
            _open_checkpoints(checkpoint_dir, fp, parameter, values, direction, settings)
        tasks = [(factory, values[c], c, direction, settings, checkpoint_dir, max_new_points, fp)
                 for c in parts]
        results = _execute(tasks, executor, workers, scheduler, checkpoint_dir, direction, len(values),
                           progress)
    return _assemble(parameter, values, direction, results, settings, factory,
                     time.perf_counter() - start)


def _open_checkpoints(ckdir, fp, parameter, values, direction, settings):
    """Check the folder's manifest (refuse another sweep's folder), heal damaged files."""
    man_path = os.path.join(ckdir, f"sweep_{direction}.json")
    man = read_manifest(man_path)
    if isinstance(man, str):
        import warnings

        from .checkpoints import CheckpointWarning

        warnings.warn(f"checkpoint manifest {man_path} discarded ({man}); its points are recomputed",
                      CheckpointWarning, stacklevel=3)
        for n in os.listdir(ckdir):
            if n.startswith(f"{direction}_"):
                os.unlink(os.path.join(ckdir, n))
        man = None
    if man is not None and man["fingerprint"] != fp:
        raise InputError("checkpoint_dir", ckdir, "a directory of the same sweep (or an empty one)",
                         "it holds checkpoints of a different sweep")
    if man is None:
        write_manifest(man_path, {"fingerprint": fp, "parameter": parameter, "values": values.tolist(),
                                  "direction": direction})
    prune_points(ckdir, direction, values, fingerprint=fp, n_record=settings.n_record)


def _execute(tasks, executor, workers, scheduler, ckdir, direction, total, progress):
    def report():
        if progress is not None and ckdir:
            progress(_points_done(ckdir, direction), total)

    if not tasks:
        return []
    if executor == "process" and (len(tasks) == 1 or workers == 1):
        executor = "serial"
    return run_tasks(_run_chunk, tasks, executor=executor, workers=workers, scheduler=scheduler,
                     report=report)


def _assemble(parameter, values, direction, results, settings, factory, wall):
    K = values.size
    pts = {}
    for chunk in results:
        for scal, arrays in chunk:
            pts[int(scal["index"])] = (scal, arrays)
    n = None
    for scal, arrays in pts.values():
        n = arrays["strobe"].shape[1]
        break
    n = n or 0
    strobe = np.full((K, settings.n_record, n), np.nan)
    lle = np.full(K, np.nan)
    lpp = np.full(K, np.nan)
    motion = ["missing"] * K
    period = np.zeros(K, dtype=int)
    icode = np.full((K, 2), -1, dtype=int)
    frac = np.full((K, 2, 3), np.nan)
    computed = []
    for k, (scal, arrays) in pts.items():
        strobe[k] = arrays["strobe"]
        lle[k], lpp[k] = scal["lle"], scal["lle_per_period"]
        motion[k], period[k] = scal["motion"], scal["period"]
        icode[k], frac[k] = arrays["impact_code"], arrays["fractions"]
        if scal.get("_new"):
            computed.append(k)
    labels = ()
    try:
        labels = factory(values[0]).labels
    except Exception:  # labels are cosmetic
        pass
    return BifurcationResult(parameter, values, direction, strobe, lle, lpp, motion, period,
                             icode, frac, labels, sorted(computed), len(pts) == K, wall)
