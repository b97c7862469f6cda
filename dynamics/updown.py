"""Up and down sweeps with state continuation, and the hysteresis intervals between them.

Each sweep visits the parameter values in order (increasing, then decreasing) as one chain, the
final state of each point being the initial state of the next (:func:`~planetherm.dynamics.sweep.
bifurcation` with one chunk), so that each sweep stays on its attractor until that attractor
disappears (a fold, a boundary crisis) — the way a test rig run up and down in speed behaves.
Where the two sweeps settle on different attractors the system is multistable: a hysteresis
interval. The two sweeps run in parallel (two local processes, or two Dask tasks) and use the
sweeps' resumable checkpoints.

Two steady motions are "the same" when their stroboscopic point sets are within ``tol`` in the
Hausdorff distance (each component scaled by the sweep-wide range of that component); two
non-periodic motions of the same kind (quasi-periodic or chaotic) whose sampled sets differ only
by sampling are compared by their per-component ranges instead, within ``tol_irregular``.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from .sweep import BifurcationResult, bifurcation

__all__ = ["HysteresisInterval", "UpDownResult", "up_down_sweep", "hysteresis_intervals"]


@dataclass(frozen=True)
class HysteresisInterval:
    """Parameter interval where the up and down sweeps disagree: ``inner`` = (first, last)
    disagreeing grid values; ``outer`` = their neighbours (the jumps of the two sweeps lie in
    (outer[0], inner[0]] and [inner[1], outer[1])); ``up_motion``/``down_motion`` the motions
    found by each sweep at the interval's middle grid value."""

    inner: tuple
    outer: tuple
    up_motion: str
    down_motion: str


@dataclass(frozen=True)
class UpDownResult:
    """``up`` and ``down`` :class:`BifurcationResult` (points in the order of ``values``),
    ``distance`` (K,) scaled distance between their motions, ``disagree`` (K,) bool,
    ``intervals`` the hysteresis intervals."""

    up: BifurcationResult
    down: BifurcationResult
    distance: np.ndarray
    disagree: np.ndarray
    intervals: tuple

    @property
    def values(self):
        return self.up.values

    def save(self, directory, stem="updown"):
        import json

        self.up.save(directory, stem=f"{stem}_up")
        self.down.save(directory, stem=f"{stem}_down")
        with open(os.path.join(directory, f"{stem}_hysteresis.json"), "w") as fh:
            json.dump({"parameter": self.up.parameter,
                       "intervals": [{"inner": list(i.inner), "outer": list(i.outer),
                                      "up_motion": i.up_motion, "down_motion": i.down_motion}
                                     for i in self.intervals],
                       "distance": self.distance.tolist()}, fh, indent=1)

    def table(self):
        """Plain-text table of the hysteresis intervals."""
        rows = [f"{'from':>12} {'to':>12}   {'jumps within':>27}   up / down motion"]
        for i in self.intervals:
            rows.append(f"{i.inner[0]:12.6g} {i.inner[1]:12.6g}   ({i.outer[0]:11.6g}, "
                        f"{i.outer[1]:11.6g})   {i.up_motion} / {i.down_motion}")
        if not self.intervals:
            rows.append("(no hysteresis: both sweeps agree everywhere)")
        return "\n".join(rows)


def _hausdorff(a, b):
    d = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1))
    return max(d.min(axis=1).max(), d.min(axis=0).max())


def _distances(up, down, tol_irregular):
    both = np.concatenate([up.strobe, down.strobe], axis=1)
    scale = np.nanmax(both, axis=(0, 1)) - np.nanmin(both, axis=(0, 1))
    scale = np.where(scale > 0, scale, 1.0)
    out = np.zeros(up.values.size)
    for k in range(up.values.size):
        a, b = up.strobe[k] / scale, down.strobe[k] / scale
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            out[k] = np.inf
            continue
        irregular = up.period[k] == 0 and down.period[k] == 0
        if irregular and up.motion[k] == down.motion[k]:
            rng = max(np.max(np.abs(a.min(0) - b.min(0))), np.max(np.abs(a.max(0) - b.max(0))))
            out[k] = rng * (1.0 / tol_irregular)  # in units where 1.0 is "different"
        else:
            out[k] = _hausdorff(a, b)
    return out


def hysteresis_intervals(up, down, *, tol=1e-3, tol_irregular=0.1):
    """Distances, disagreement flags and :class:`HysteresisInterval` list of two sweeps over
    the same values (module docstring for the comparison)."""
    dist = _distances(up, down, tol_irregular)
    irregular = (up.period == 0) & (down.period == 0) & (
        np.array(up.motion) == np.array(down.motion))
    disagree = np.where(irregular, dist > 1.0, dist > tol)
    v = up.values
    intervals = []
    k = 0
    K = v.size
    while k < K:
        if not disagree[k]:
            k += 1
            continue
        i0 = k
        while k + 1 < K and disagree[k + 1]:
            k += 1
        i1 = k
        mid = (i0 + i1) // 2
        intervals.append(HysteresisInterval((float(v[i0]), float(v[i1])),
                                            (float(v[max(i0 - 1, 0)]), float(v[min(i1 + 1, K - 1)])),
                                            up.motion[mid], down.motion[mid]))
        k += 1
    return dist, disagree, tuple(intervals)


def _one(factory, values, direction, checkpoint_dir, settings):
    return bifurcation(factory, values, direction=direction, executor="serial", chunks=1,
                       checkpoint_dir=checkpoint_dir, **settings)


def up_down_sweep(factory, values, *, tol=1e-3, tol_irregular=0.1, executor="process",
                  scheduler=None, checkpoint_dir=None, **settings) -> UpDownResult:
    """Up and down sweeps over ``values`` with the state carried along each, compared.

    Parameters
    ----------
    factory : value → :class:`ForcedSystem`, picklable (as for :func:`bifurcation`).
    values : the parameter grid (sorted internally; results in the order given).
    tol : Hausdorff distance (scaled) above which two periodic motions differ.
    executor : "process" (the two sweeps in two local processes), "dask" (two tasks on
        ``scheduler``) or "serial".
    checkpoint_dir : resumable checkpoints of both sweeps (sub-folders ``up`` and ``down``).
    settings : :class:`~planetherm.dynamics.sweep.SweepSettings` fields (n_transient, n_record,
        lyapunov, ...).
    """
    values = np.asarray(values, float)
    # one folder per direction: each sweep holds its folder's lock while the other runs
    args = [(factory, values, d, os.path.join(checkpoint_dir, d) if checkpoint_dir else None,
             settings) for d in ("up", "down")]
    if executor == "serial":
        up, down = (_one(*a) for a in args)
    elif executor == "process":
        from planetherm.workers import process_pool

        with process_pool(2) as pool:
            up, down = [f.result() for f in [pool.submit(_one, *a) for a in args]]
    elif executor == "dask":
        from dask.distributed import Client

        client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
        try:
            up, down = client.gather([client.submit(_one, *a, pure=False) for a in args])
        finally:
            if not isinstance(scheduler, Client):
                client.close()
    else:
        from planetherm.errors import InputError
        raise InputError("executor", executor, "'process', 'dask' or 'serial'")
    dist, disagree, intervals = hysteresis_intervals(up, down, tol=tol,
                                                     tol_irregular=tol_irregular)
    return UpDownResult(up, down, dist, disagree, intervals)
