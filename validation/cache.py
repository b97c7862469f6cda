"""Content-addressed cache of expensive pipeline stages (never pickle).

An entry is addressed by the SHA-256 of the canonical JSON of its stage name, stage version and
inputs (:func:`canonical`), and stored as two files in ``<root>/<stage>/``:

* ``<key>.npz`` -- the arrays of the result (``numpy.savez``, loaded with ``allow_pickle=False``);
* ``<key>.json`` -- metadata: stage, key, the scalar results, the name, dtype and shape of every
  array, the SHA-256 and size of the ``.npz`` bytes, and a SHA-256 of all its other fields
  (``checksum``), so that an edited scalar is detected like a damaged array.

Both are written to a temporary file in the same folder and moved into place with
``os.replace`` (atomic on POSIX and Windows), the ``.npz`` first: the ``.json`` is the commit
record, so a run interrupted at any moment leaves either a complete entry or none. On load the
checksum is verified; a missing, truncated or corrupt entry is a miss -- a warning is logged,
the files are removed and the stage is recomputed.
"""
from __future__ import annotations

import contextlib
import dataclasses
import enum
import hashlib
import io
import json
import logging
import math
import os
import re
import tempfile
from pathlib import Path, PurePath
from typing import Any, Callable, Iterator, Mapping

import numpy as np

from planetherm.errors import InputError
from planetherm.validation.atomic import write_atomic

__all__ = ["Cache", "canonical", "canonical_json", "input_key"]

log = logging.getLogger(__name__)

FORMAT_VERSION = 2  # 2: the metadata carries a checksum of its own fields
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
_SCALARS = (bool, int, float, str, type(None))
_RESERVED = {"file", "allow_pickle"}  # keyword names of numpy.savez


def canonical(obj: Any) -> Any:
    """A JSON-able, type-tagged, order-independent image of ``obj`` for hashing.

    Dataclasses become ``{"__dataclass__": qualified name, fields...}``; mappings are sorted by
    key (keys must be str); tuples and lists become lists; floats are tagged with their exact
    ``repr`` (so ``1`` and ``1.0``, ``0.0`` and ``-0.0`` differ, and NaN is allowed); NumPy
    arrays become the SHA-256 of their C-ordered bytes with dtype and shape; NumPy scalars are
    treated as arrays of shape ``()``; paths become strings; enums their class and value.

    Raises
    ------
    InputError
        For any other type (no silent ``str()`` of arbitrary objects), or object arrays.
    """
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, int):
        return obj
    if isinstance(obj, float):
        return {"__float__": repr(obj)}
    if isinstance(obj, (np.ndarray, np.generic)):
        arr = np.asarray(obj)
        if arr.dtype.hasobject:
            raise InputError("inputs", f"array of dtype {arr.dtype}", "numeric or string arrays")
        data = np.ascontiguousarray(arr).tobytes()
        return {"__ndarray__": hashlib.sha256(data).hexdigest(), "dtype": arr.dtype.str,
                "shape": list(arr.shape)}
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        cls = type(obj)
        out = {"__dataclass__": f"{cls.__module__}.{cls.__qualname__}"}
        for f in dataclasses.fields(obj):
            out[f.name] = canonical(getattr(obj, f.name))
        return out
    if isinstance(obj, Mapping):
        out = {}
        for k in obj:
            if not isinstance(k, str):
                raise InputError("inputs", f"mapping key {k!r}", "str keys")
            out[k] = canonical(obj[k])
        return dict(sorted(out.items()))
    if isinstance(obj, (list, tuple)):
        return [canonical(v) for v in obj]
    if isinstance(obj, PurePath):
        return {"__path__": str(obj)}
    if isinstance(obj, enum.Enum):
        return {"__enum__": f"{type(obj).__qualname__}.{obj.name}", "value": canonical(obj.value)}
    if isinstance(obj, complex):
        return {"__complex__": [repr(obj.real), repr(obj.imag)]}
    if isinstance(obj, (bytes, bytearray)):
        return {"__bytes__": hashlib.sha256(bytes(obj)).hexdigest()}
    raise InputError("inputs", f"object of type {type(obj).__name__}",
                     "dataclasses, mappings, sequences, numbers, str, None, numpy arrays")


def canonical_json(obj: Any) -> str:
    """Canonical JSON text of :func:`canonical` (sorted keys, no whitespace, ASCII)."""
    return json.dumps(canonical(obj), sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                      allow_nan=False)


def input_key(stage: str, inputs: Any, version: str | int = 0) -> str:
    """SHA-256 hex key of a stage's inputs (stage name and version included)."""
    payload = {"format": FORMAT_VERSION, "stage": stage, "version": str(version),
               "inputs": inputs}
    return hashlib.sha256(canonical_json(payload).encode("ascii")).hexdigest()


def _split_result(stage: str, result: Any) -> tuple[dict, dict]:
    if not isinstance(result, Mapping):
        raise InputError(f"{stage} result", type(result).__name__,
                         "a dict of str to numpy arrays or scalars")
    arrays, scalars = {}, {}
    for name, value in result.items():
        if not isinstance(name, str) or not _NAME.match(name) or name in _RESERVED:
            raise InputError(f"{stage} result key", name,
                             "names of letters, digits, _ . - other than 'file', 'allow_pickle'")
        if isinstance(value, np.ndarray):
            if value.dtype.hasobject:
                raise InputError(f"{stage}.{name}", f"dtype {value.dtype}",
                                 "numeric, bool or fixed-width string arrays (no pickle)")
            arrays[name] = value
        elif isinstance(value, np.generic):
            scalars[name] = value.item()
        elif isinstance(value, _SCALARS):
            scalars[name] = value
        else:
            raise InputError(f"{stage}.{name}", type(value).__name__,
                             "numpy arrays or scalars (bool, int, float, str, None)")
    return arrays, scalars


def _json_scalar(v):
    # json cannot carry non-finite floats portably: tag them
    if isinstance(v, float) and not math.isfinite(v):
        return {"__float__": repr(v)}
    return v


def _from_json_scalar(v):
    if isinstance(v, dict) and "__float__" in v:
        return float(v["__float__"])
    return v


def _meta_digest(meta: dict) -> str:
    body = {k: v for k, v in meta.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(",", ":"),
                                     allow_nan=False).encode("utf-8")).hexdigest()


class Cache:
    """Content-addressed stage cache in a folder.

    Parameters
    ----------
    root : str or Path or None
        Cache folder (created on first write). ``None`` disables caching: every call computes.

    Examples
    --------
    >>> cache = Cache("planetherm-cache")                                    # doctest: +SKIP
    >>> out = cache.get_or_compute("fe_temperature", {"case": case, "op": op},
    ...                            lambda: {"T_nodes": T, "max_flank_k": float(T.max())},
    ...                            version=2)                                 # doctest: +SKIP
    """

    def __init__(self, root: str | os.PathLike | None):
        self.root = Path(root) if root is not None else None
        self.hits = 0
        self.misses = 0
        self.corrupt = 0

    @property
    def enabled(self) -> bool:
        return self.root is not None

    def key(self, stage: str, inputs: Any, version: str | int = 0) -> str:
        """The entry key of ``inputs`` for ``stage`` (see :func:`input_key`)."""
        self._check_stage(stage)
        return input_key(stage, inputs, version)

    def paths(self, stage: str, key: str) -> tuple[Path, Path]:
        """``(npz, json)`` paths of an entry."""
        if self.root is None:
            raise InputError("cache.root", None, "a folder", "This cache is disabled.")
        folder = self.root / stage
        return folder / f"{key}.npz", folder / f"{key}.json"

    @staticmethod
    def _check_stage(stage: str) -> None:
        if not isinstance(stage, str) or not _NAME.match(stage):
            raise InputError("stage", stage, "a name of letters, digits, _ . - (a folder name)")

    def load(self, stage: str, key: str) -> dict | None:
        """The stored result of an entry, or None if absent or corrupt (then it is removed)."""
        if self.root is None:
            return None
        npz_path, meta_path = self.paths(stage, key)
        if not meta_path.exists():
            return None
        try:
            meta = json.loads(meta_path.read_text(encoding="utf-8"))
            if not isinstance(meta, dict):
                raise ValueError(f"metadata is a JSON {type(meta).__name__}, not an object")
            if meta.get("checksum") != _meta_digest(meta):
                raise ValueError("metadata fails its checksum (edited or damaged)")
            if meta.get("format") != FORMAT_VERSION or meta.get("key") != key:
                raise ValueError("metadata does not match the entry")
            data = npz_path.read_bytes()
            if len(data) != meta["npz_size"] or hashlib.sha256(data).hexdigest() != meta["npz_sha256"]:
                raise ValueError("checksum of the .npz does not match its metadata")
            out = {}
            with np.load(io.BytesIO(data), allow_pickle=False) as npz:
                if sorted(npz.files) != sorted(meta["arrays"]):
                    raise ValueError("array names differ from the metadata")
                for name, spec in meta["arrays"].items():
                    arr = npz[name]
                    if arr.dtype.str != spec["dtype"] or list(arr.shape) != spec["shape"]:
                        raise ValueError(f"array {name!r} dtype/shape differ from the metadata")
                    out[name] = arr
            for name, value in meta["scalars"].items():
                out[name] = _from_json_scalar(value)
            return out
        except (OSError, ValueError, KeyError, TypeError, EOFError, AttributeError,
                UnicodeDecodeError) as exc:
            # a truncated/corrupt entry is a miss, never an error: drop it and recompute
            self.corrupt += 1
            log.warning("cache entry %s/%s is corrupt (%s); removing it and recomputing",
                        stage, key[:12], exc)
            self.remove(stage, key)
            return None

    def store(self, stage: str, key: str, result: Mapping[str, Any],
              inputs_summary: Any = None) -> dict:
        """Write an entry atomically; returns the normalised result (as a later load gives)."""
        arrays, scalars = _split_result(stage, result)
        if self.root is None:
            return {**arrays, **scalars}
        npz_path, meta_path = self.paths(stage, key)
        npz_path.parent.mkdir(parents=True, exist_ok=True)
        buf = io.BytesIO()
        np.savez(buf, allow_pickle=False, **arrays)
        data = buf.getvalue()
        meta = {
            "format": FORMAT_VERSION, "stage": stage, "key": key,
            "npz_sha256": hashlib.sha256(data).hexdigest(), "npz_size": len(data),
            "arrays": {n: {"dtype": a.dtype.str, "shape": list(a.shape)} for n, a in arrays.items()},
            "scalars": {n: _json_scalar(v) for n, v in scalars.items()},
        }
        if inputs_summary is not None:
            meta["inputs"] = canonical(inputs_summary)
        meta["checksum"] = _meta_digest(meta)
        text = json.dumps(meta, sort_keys=True, indent=1, allow_nan=False)
        write_atomic(npz_path, data)            # data first ...
        write_atomic(meta_path, text.encode("utf-8"))  # ... then the commit record
        return {**arrays, **scalars}

    def remove(self, stage: str, key: str) -> None:
        """Delete an entry (both files), if present."""
        if self.root is None:
            return
        for p in self.paths(stage, key)[::-1]:  # commit record first
            try:
                p.unlink()
            except FileNotFoundError:
                pass

    def get_or_compute(self, stage: str, inputs: Any,
                       compute: Callable[[], Mapping[str, Any]], *,
                       version: str | int = 0, record_inputs: bool = True) -> dict:
        """The cached result of ``compute()`` for these inputs, computing and storing it on a miss.

        Parameters
        ----------
        stage : str
            Stage name, also the sub-folder (letters, digits, ``_ . -``).
        inputs : object
            Everything the result depends on (dataclasses, mappings, sequences, scalars, arrays).
        compute : callable
            ``compute() -> dict[str, numpy.ndarray | bool | int | float | str | None]``.
            Nothing is written if it raises.
        version : str or int
            Bump when the stage's code changes so old entries stop matching.
        record_inputs : bool
            Store the canonical inputs in the metadata (for inspection; arrays as hashes).

        Returns
        -------
        dict
            Arrays and scalars; NumPy scalars come back as Python scalars on hit and miss alike.
        """
        key = self.key(stage, inputs, version)
        if self.root is not None:
            hit = self.load(stage, key)
            if hit is not None:
                self.hits += 1
                log.debug("cache hit %s/%s", stage, key[:12])
                return hit
        self.misses += 1
        result = compute()
        return self.store(stage, key, result, inputs if record_inputs else None)

    @contextlib.contextmanager
    def scratch(self, folder: str, key: str) -> Iterator[Path]:
        """A folder for a stage's resumable work (checkpoints) under ``key``.

        ``<root>/<folder>/<key[:24]>``, kept so that an interrupted run resumes; with the cache
        disabled, a temporary folder removed on exit (nothing to resume from, but the work still
        has somewhere to count its finished points)."""
        self._check_stage(folder)
        if self.root is not None:
            yield self.root / folder / key[:24]
            return
        with tempfile.TemporaryDirectory(prefix=f"planetherm-{folder}-") as tmp:
            yield Path(tmp)

    def clear(self, stage: str | None = None) -> int:
        """Remove all entries (of one stage, or all); returns the number of files removed."""
        if self.root is None or not self.root.exists():
            return 0
        folders = [self.root / stage] if stage else [p for p in self.root.iterdir() if p.is_dir()]
        n = 0
        for folder in folders:
            if not folder.is_dir():
                continue
            for p in folder.iterdir():
                if p.suffix in (".npz", ".json", ".tmp"):
                    p.unlink()
                    n += 1
        return n
