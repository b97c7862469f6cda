"""Per-point checkpoints of a bifurcation sweep: atomic, checksummed, verified, self-healing.

A point is two files, ``<direction>_<index>.npz`` (arrays) and ``<direction>_<index>.json``
(scalars; its presence marks the point done), each written to a temporary file and moved into
place with :func:`os.replace`. The ``.json`` records the SHA-256 and size of the ``.npz`` bytes,
the sweep's fingerprint, the point's index and value, and a SHA-256 of all its own fields: an
edited scalar, a swapped or truncated ``.npz``, a point of another sweep all fail verification.
A manifest ``sweep_<direction>.json`` (also checksummed) names the sweep. Anything that fails is
removed with a :class:`CheckpointWarning` and recomputed — never served, never stuck. No pickle.
"""
from __future__ import annotations

import hashlib
import io
import json
import os
import warnings

import numpy as np

__all__ = ["CheckpointWarning", "point_tag", "write_point", "read_point", "prune_points",
           "read_manifest", "write_manifest", "POINT_ARRAYS"]

POINT_ARRAYS = ("strobe", "y_final", "impact_code", "fractions")


class CheckpointWarning(UserWarning):
    """A checkpoint file was unreadable or did not verify; it was removed and is recomputed."""


def point_tag(direction: str, index: int) -> str:
    return f"{direction}_{int(index):05d}"


def _digest(obj: dict) -> str:
    body = {k: v for k, v in obj.items() if k != "checksum"}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _atomic(path: str, data: bytes) -> None:
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as fh:
        fh.write(data)
    os.replace(tmp, path)


def write_point(ckdir: str, tag: str, scalars: dict, arrays: dict, fingerprint: str) -> None:
    """Write one point: the ``.npz`` first, then the ``.json`` that commits it."""
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    data = buf.getvalue()
    rec = dict(scalars, sweep=fingerprint, npz_sha256=hashlib.sha256(data).hexdigest(), npz_size=len(data))
    rec["checksum"] = _digest(rec)
    _atomic(os.path.join(ckdir, tag + ".npz"), data)
    _atomic(os.path.join(ckdir, tag + ".json"), json.dumps(rec).encode("utf-8"))


def read_point(ckdir: str, tag: str, *, fingerprint: str, index: int, value: float, n_record: int):
    """``(scalars, arrays)`` of a verified point, ``None`` if absent, or the reason it is bad (str)."""
    js, nz = os.path.join(ckdir, tag + ".json"), os.path.join(ckdir, tag + ".npz")
    if not os.path.exists(js):
        return None
    try:
        with open(js, "rb") as fh:
            rec = json.loads(fh.read().decode("utf-8"))
        if not isinstance(rec, dict) or rec.get("checksum") != _digest(rec):
            return "its record fails its checksum (edited or damaged)"
        if rec.get("sweep") != fingerprint:
            return "it belongs to another sweep"
        if rec.get("index") != index or rec.get("value") != value:
            return f"it holds point {rec.get('index')} = {rec.get('value')}, not {index} = {value}"
        with open(nz, "rb") as fh:
            data = fh.read()
        if len(data) != rec["npz_size"] or hashlib.sha256(data).hexdigest() != rec["npz_sha256"]:
            return "its arrays fail their checksum (truncated, edited or swapped)"
        with np.load(io.BytesIO(data), allow_pickle=False) as d:
            arrays = {k: d[k] for k in d.files}
        if sorted(arrays) != sorted(POINT_ARRAYS) or arrays["strobe"].ndim != 2 \
                or arrays["strobe"].shape[0] != n_record:
            return "its arrays have the wrong names or shapes"
    except (OSError, ValueError, KeyError, TypeError, EOFError, UnicodeDecodeError) as exc:
        return f"it cannot be read ({type(exc).__name__}: {exc})"
    scal = {k: v for k, v in rec.items() if k not in ("checksum", "sweep", "npz_sha256", "npz_size")}
    return scal, arrays


def _remove(ckdir, tag):
    for ext in (".json", ".npz"):  # the commit record first
        try:
            os.unlink(os.path.join(ckdir, tag + ext))
        except FileNotFoundError:
            pass


def prune_points(ckdir: str, direction: str, values, *, fingerprint: str, n_record: int) -> int:
    """Verify every stored point of ``direction``; remove bad ones (with a warning), stray
    temporary files and arrays without a record. Returns the number of good points."""
    good = 0
    prefix = f"{direction}_"
    names = os.listdir(ckdir)
    for n in names:
        if n.startswith(prefix) and ".tmp" in n:  # left by a killed writer
            os.unlink(os.path.join(ckdir, n))
    tags = {n.rsplit(".", 1)[0] for n in names if n.startswith(prefix) and n.endswith((".json", ".npz"))
            and ".tmp" not in n}
    for tag in sorted(tags):
        try:
            idx = int(tag[len(prefix):])
        except ValueError:
            idx = -1
        if not 0 <= idx < len(values) or tag != point_tag(direction, idx):
            warnings.warn(f"checkpoint {tag} in {ckdir} is not a point of this sweep; removed",
                          CheckpointWarning, stacklevel=3)
            _remove(ckdir, tag)
            continue
        if not os.path.exists(os.path.join(ckdir, tag + ".json")):
            _remove(ckdir, tag)  # arrays written, record not: an interrupted write, silently redone
            continue
        got = read_point(ckdir, tag, fingerprint=fingerprint, index=idx, value=float(values[idx]),
                         n_record=n_record)
        if isinstance(got, str):
            warnings.warn(f"checkpoint {tag} in {ckdir} discarded and recomputed: {got}",
                          CheckpointWarning, stacklevel=3)
            _remove(ckdir, tag)
        elif got is not None:
            good += 1
    return good


def read_manifest(path: str):
    """The manifest dict, ``None`` if absent, or the reason it is unreadable (str)."""
    if not os.path.exists(path):
        return None
    try:
        with open(path, "rb") as fh:
            man = json.loads(fh.read().decode("utf-8"))
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        return f"it cannot be read ({type(exc).__name__})"
    if not isinstance(man, dict) or man.get("checksum") != _digest(man) or "fingerprint" not in man:
        return "it fails its checksum (edited, damaged or of an older format)"
    return man


def write_manifest(path: str, manifest: dict) -> None:
    rec = dict(manifest)
    rec["checksum"] = _digest(rec)
    _atomic(path, json.dumps(rec).encode("utf-8"))
