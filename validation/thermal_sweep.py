"""The thermal chain over the study's two operating conditions, cached per operating point.

Condition 1: torque fixed, sun speed varied; condition 2: speed fixed, torque varied
(:class:`planetherm.case.Sweeps`). Each point is one :func:`thermal_chain` run, cached by a hash
of (case, operating point, settings) so that an interrupted run resumes where it stopped.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planetherm.case import OperatingPoint
from planetherm.errors import InputError
from planetherm.validation.cache import Cache
from planetherm.validation.chain_result import ChainResult, FlatFormatError, from_flat, leaves, to_flat
from planetherm.validation.fields import FIELDS_STAGE, FieldSink, store_fields
from planetherm.validation.progress import progress
from planetherm.validation.validity import ModelWarnings, reissue
from planetherm.validation.thermal_chain import ChainSettings, thermal_chain

__all__ = ["build_meshes", "ThermalSweep", "run_thermal_sweep", "run_thermal_points", "thermal_point",
           "field_key", "CHAIN_VERSION"]

CHAIN_VERSION = 3  # raise when thermal_chain's results change meaning (2: reference state, held ring, TE;
#                   3: typed results, cached as chain_result.to_flat gives)


def build_meshes(gearset, size_factor: float, sector: bool = False) -> dict:
    """gmsh meshes of sun, planet and ring (``sector``: one tooth pitch each, periodic cuts).

    gmsh must run on a main thread; off it (a Dask worker runs tasks in threads) the meshes are
    built in a fresh child process and sent back (skfem meshes are plain arrays).
    """
    import threading

    if threading.current_thread() is not threading.main_thread():
        return _build_meshes_in_subprocess(gearset, size_factor, sector)
    from planetherm.geometry.mesh import gear_mesh

    return {g: gear_mesh(gearset, g, size_factor=size_factor, sector=sector)
            for g in ("sun", "planet", "ring")}


def _build_meshes_in_subprocess(gearset, size_factor: float, sector: bool = False) -> dict:
    """Run gmsh in a child interpreter (works inside daemonic Dask workers) and take the meshes
    back bit for bit (vertices, triangles and boundary facet indices in an npz, no pickle)."""
    import dataclasses
    import json
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    from skfem import MeshTri

    code = ("import json, sys, numpy as np; from planetherm.geometry import GearSet; "
            "from planetherm.geometry.mesh import gear_mesh; a = json.loads(sys.argv[1]); "
            "gs = GearSet(**a['gearset']); ms = {g: gear_mesh(gs, g, size_factor=a['size_factor'], sector=a['sector']) "
            "for g in ('sun', 'planet', 'ring')}; "
            "[np.savez(a['dir'] + f'/{g}.npz', p=m.p, t=m.t, **{'b:' + k: v for k, v in m.boundaries.items()}) "
            "for g, m in ms.items()]")
    out = {}
    with tempfile.TemporaryDirectory(prefix="planetherm-mesh-") as tmp:
        spec = json.dumps({"gearset": dataclasses.asdict(gearset), "size_factor": size_factor,
                           "sector": bool(sector), "dir": tmp})
        subprocess.run([sys.executable, "-c", code, spec], check=True, capture_output=True)
        for g in ("sun", "planet", "ring"):
            with np.load(Path(tmp) / f"{g}.npz", allow_pickle=False) as d:
                mesh = MeshTri(d["p"], d["t"])
                out[g] = mesh.with_boundaries({k[2:]: d[k] for k in d.files if k.startswith("b:")})
    return out


def thermal_point(case, op: OperatingPoint, settings: ChainSettings, cache: Cache, meshes_fn) -> ChainResult:
    """One cached chain run; ``meshes_fn()`` builds the meshes only on a cache miss.

    A result with a NaN or infinite value is neither cached nor returned: :class:`InputError`
    names the operating point and the first non-finite results. The FE fields of the run (plane
    or 3D) go to the cache beside the result (:mod:`.fields`). A cached entry in another flat format is
    recomputed (:func:`~planetherm.validation.chain_result.from_flat`).
    """
    def compute():
        sink = FieldSink(copies={g: case.gearset.teeth(g) for g in ("sun", "planet", "ring")}
                         if getattr(settings, "sector", False) else None)
        res = finite_result(thermal_chain(case, op, meshes_fn(), settings, fields=sink), "thermal chain", op)
        store_fields(cache, field_key(case, op, settings, cache), case, settings, sink)
        return to_flat(res)

    key = cache.key("thermal_chain", _inputs(case, op, settings), version=CHAIN_VERSION)
    if cache.enabled and not cache.paths(FIELDS_STAGE, field_key(case, op, settings, cache))[1].exists():
        # a result cached before its FE fields were kept: compute both again
        cache.remove("thermal_chain", key)
    flat = cache.get_or_compute("thermal_chain", _inputs(case, op, settings), compute, version=CHAIN_VERSION)
    try:
        return from_flat(flat)
    except FlatFormatError:  # an entry of another layout under this key: never misread it
        cache.remove("thermal_chain", key)
        return from_flat(cache.get_or_compute("thermal_chain", _inputs(case, op, settings), compute,
                                              version=CHAIN_VERSION))


def field_key(case, op: OperatingPoint, settings: ChainSettings, cache: Cache) -> str:
    """Cache key of the FE fields of one chain run (same inputs as the chain result)."""
    return cache.key(FIELDS_STAGE, _inputs(case, op, settings), version=CHAIN_VERSION)


def finite_result(result: ChainResult, stage: str, op: OperatingPoint) -> ChainResult:
    """``result`` unchanged if every float in it is finite; else :class:`InputError`."""
    bad = [path for path, v in leaves(result)
           if (isinstance(v, float) or (isinstance(v, np.ndarray) and v.dtype.kind in "fc"))
           and not np.all(np.isfinite(v))]
    if bad:
        raise InputError(f"{stage} at {op.speed_rpm:.6g} rpm, {op.sun_torque_n_m:.6g} N·m", "non-finite "
                         + ", ".join(bad[:5]), "an operating point and case whose results stay finite",
                         "No result file was written; check the case's magnitudes.")
    return result


def _inputs(case, op, settings) -> dict:
    return {"gearset": case.gearset, "material": case.material, "lubricant": case.lubricant,
            "thermal_state": case.thermal_state, "model": case.model, "operating_point": op, "settings": settings}


@dataclass(frozen=True)
class ThermalSweep:
    """Chain results stacked along one operating condition.

    ``variable`` is "speed" (``x`` = sun speed, rad/s) or "torque" (``x`` = sun torque, N·m);
    ``points[i]`` is the :class:`~planetherm.validation.chain_result.ChainResult` at ``x[i]``.
    """

    variable: str
    x: np.ndarray
    points: tuple

    def scalar(self, get) -> np.ndarray:
        """``get(point)`` (a float) at every point, e.g. ``sweep.scalar(lambda r: r.gears["sun"].max_temperature_k)``."""
        return np.array([float(get(p)) for p in self.points])

    def stack(self, get) -> np.ndarray:
        """``get(point)`` (a 1-D array) at every point, one row each."""
        return np.vstack([np.asarray(get(p)) for p in self.points])


_MESHES: dict = {}  # per-process mesh store of the workers: (gearset, size_factor, sector) -> meshes


def _chain_job(case, op, settings, cache_root):
    """Worker: one cached chain run; meshes built once per process (gmsh on its main thread).

    Returns (result, model-validity warnings): the parent reports each distinct one once.
    """
    key = (case.gearset, settings.size_factor, settings.sector)

    def meshes_fn():
        if key not in _MESHES:
            _MESHES.clear()
            _MESHES[key] = build_meshes(case.gearset, settings.size_factor, settings.sector)
        return _MESHES[key]

    with ModelWarnings() as found:
        res = thermal_point(case, op, settings, Cache(cache_root), meshes_fn)
    return res, found.found


def _take(job_output):
    res, found = job_output
    reissue(found)
    return res


def run_thermal_points(case, settings: ChainSettings, cache: Cache, ops, workers: int | None = None,
                       scheduler=None, desc: str = "thermal chain (FE)") -> list:
    """Chain results at the operating points ``ops`` (a list of :class:`OperatingPoint`), in order.

    Points not yet in ``cache`` run on ``workers`` local processes (default: one per CPU, at most
    the number of points), or on the Dask cluster at ``scheduler``; with ``workers=1`` in this
    process. Every finished point is in the cache at once, so an interrupted sweep loses nothing.
    """
    import os

    unique = list(dict.fromkeys(ops))
    done = {op: r for op in unique if (r := _cached(case, op, settings, cache)) is not None}
    todo = [op for op in unique if op not in done]
    n_workers = min(len(todo), workers or os.cpu_count() or 1) if todo else 0
    root = str(cache.root) if cache.root is not None else None
    bar = progress(total=len(unique), initial=len(done), desc=desc, unit="point")
    if scheduler is not None and todo:
        from dask.distributed import Client, as_completed

        client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
        try:
            futures = {client.submit(_chain_job, case, op, settings, root, pure=False): op for op in todo}
            for fut in as_completed(futures):
                done[futures[fut]] = _take(fut.result())
                bar.update(1)
        finally:
            if client is not scheduler:  # a client made here is closed here
                client.close()
    elif n_workers > 1 and root is not None:
        from concurrent.futures import as_completed

        from planetherm.workers import process_pool

        with process_pool(n_workers) as pool:  # workers die with this process
            futures = {pool.submit(_chain_job, case, op, settings, root): op for op in todo}
            for fut in as_completed(futures):
                done[futures[fut]] = _take(fut.result())
                bar.update(1)
    else:
        for op in todo:
            done[op] = _take(_chain_job(case, op, settings, root))
            bar.update(1)
    bar.close()
    return [done[op] for op in ops]


def run_thermal_sweep(case, settings: ChainSettings, cache: Cache, speeds_rad_per_s=None, torques_n_m=None,
                      workers: int | None = None, scheduler=None):
    """Both operating conditions; returns (speed sweep, torque sweep) (see :func:`run_thermal_points`).

    Explicit ``speeds_rad_per_s`` / ``torques_n_m`` must be strictly increasing, as the case's sweeps
    are: the dynamics interpolate the sweeps' tables in x, which needs sorted x.
    """
    sw = case.sweeps
    speeds = sw.speed_rad_per_s if speeds_rad_per_s is None else tuple(map(float, speeds_rad_per_s))
    torques = sw.torque_n_m if torques_n_m is None else tuple(map(float, torques_n_m))
    for name, vals in (("speeds_rad_per_s", speeds), ("torques_n_m", torques)):
        if not vals or any(b <= a for a, b in zip(vals, vals[1:])):
            raise InputError(name, list(vals), "one or more strictly increasing values")
    ops = [OperatingPoint(w, sw.speed_torque_n_m) for w in speeds]
    ops += [OperatingPoint(sw.torque_speed_rad_per_s, t) for t in torques]
    res = run_thermal_points(case, settings, cache, ops, workers=workers, scheduler=scheduler)
    return (ThermalSweep("speed", np.asarray(speeds, float), tuple(res[:len(speeds)])),
            ThermalSweep("torque", np.asarray(torques, float), tuple(res[len(speeds):])))


def _cached(case, op, settings, cache):
    """The cached chain result of ``op`` or None (a miss computes nothing)."""
    if cache.root is None:
        return None
    key = cache.key("thermal_chain", _inputs(case, op, settings), version=CHAIN_VERSION)
    if not cache.paths(FIELDS_STAGE, field_key(case, op, settings, cache))[1].exists():
        return None  # a result cached without its FE fields is computed again
    flat = cache.load("thermal_chain", key)
    try:
        return None if flat is None else from_flat(flat)
    except FlatFormatError:  # another layout under this key: computed again
        return None
