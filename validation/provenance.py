"""What made a run: software versions, platform, time, command and the case as TOML.

``versions.json`` is written next to the run's data; the case is echoed as TOML text (the file
as given, or the case dataclasses written out) so the run folder alone says what was computed.
Versions are read from the installed distributions' metadata (:mod:`importlib.metadata`), so
nothing heavy (gmsh, numba) is imported to learn its version.
"""
from __future__ import annotations

import dataclasses
import enum
import json
import os
import platform
import subprocess
import sys
from dataclasses import dataclass, field
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path, PurePath
from typing import Any, Mapping

from planetherm.errors import InputError
from planetherm.validation.atomic import write_atomic

__all__ = ["DISTRIBUTIONS", "software_versions", "git_commit", "planetherm_source", "run_timestamp", "to_toml",
           "Provenance", "collect"]

DISTRIBUTIONS = {
    "numpy": "numpy", "scipy": "scipy", "skfem": "scikit-fem", "gmsh": "gmsh",
    "meshio": "meshio", "numba": "numba", "matplotlib": "matplotlib", "pyamg": "pyamg",
    "dask": "dask", "distributed": "distributed", "tqdm": "tqdm",
}
"""Name in versions.json -> distribution name on PyPI."""


def _dist_version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def git_commit(path: str | os.PathLike | None = None) -> str | None:
    """The git commit (``HEAD``, with ``+dirty`` if modified) of planetherm's source tree, if any.

    Only when planetherm's own files are tracked by that repository: an installed copy inside
    some other project's virtual environment (site-packages below that project's work tree) is
    not that project's code, and gets None here (see :func:`planetherm_source`). Read-only
    (``git ls-files``, ``git rev-parse``, ``git status --porcelain``); None without git.
    """
    import planetherm

    where = Path(path) if path is not None else Path(planetherm.__file__).resolve().parent
    # GIT_OPTIONAL_LOCKS=0: `git status` must not take the index lock of a repository that
    # another process may be committing to.
    env = {**os.environ, "GIT_OPTIONAL_LOCKS": "0"}

    def git(*args):
        return subprocess.run(["git", *args], cwd=where, capture_output=True, text=True, timeout=5,
                              check=True, env=env).stdout.strip()

    try:
        git("ls-files", "--error-unmatch", "--", "__init__.py")  # planetherm's file, tracked here
        head = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("+dirty" if dirty else "") if head else None


def planetherm_source() -> dict[str, str | None]:
    """Where the running planetherm comes from: ``planetherm_git`` (commit of its source tree,
    or the commit pip recorded for a VCS install, PEP 610 ``direct_url.json``) and
    ``planetherm_installed_from`` (the URL pip recorded, or None)."""
    commit, url = git_commit(), None
    try:
        raw = metadata.distribution("planetherm").read_text("direct_url.json")
    except metadata.PackageNotFoundError:
        raw = None
    if raw:
        try:
            info = json.loads(raw)
        except ValueError:
            info = {}
        url = info.get("url")
        if commit is None and "vcs_info" in info:
            commit = info["vcs_info"].get("commit_id")
    return {"planetherm_git": commit, "planetherm_installed_from": url}


def software_versions() -> dict[str, str | None]:
    """Versions of Python, the numerical stack, planetherm and the platform (None if absent)."""
    import planetherm

    out: dict[str, str | None] = {
        "python": platform.python_version(),
        "python_implementation": platform.python_implementation(),
        "planetherm": getattr(planetherm, "__version__", None) or _dist_version("planetherm"),
        **planetherm_source(),
    }
    for name, dist in DISTRIBUTIONS.items():
        out[name] = _dist_version(dist)
    out.update({
        "platform": platform.platform(),
        "machine": platform.machine(),
        "cpu_count": str(os.cpu_count()),
    })
    return out


def run_timestamp() -> str:
    """Now, UTC, ISO 8601 to the second (``2026-01-31T12:00:00Z``)."""
    return datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


# ---- TOML: one writer (tomli-w) for everything a run writes ----------------------------------
def _plain(v: Any, where: str) -> Any:
    """``v`` as TOML-able plain data: dataclasses and mappings → dicts (None entries dropped),
    tuples → lists, NumPy → Python, paths → str, enums → their value."""
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    if isinstance(v, PurePath):
        return str(v)
    if isinstance(v, enum.Enum):
        return _plain(v.value, where)
    if hasattr(v, "tolist") and not isinstance(v, (list, tuple)):  # numpy scalar / array
        return _plain(v.tolist(), where)
    if isinstance(v, (list, tuple)):
        return [_plain(x, f"{where}[{i}]") for i, x in enumerate(v)]
    if (dataclasses.is_dataclass(v) and not isinstance(v, type)) or isinstance(v, Mapping):
        return {str(k): _plain(x, f"{where}.{k}" if where else str(k))
                for k, x in _as_mapping(v).items() if x is not None}
    raise InputError(where or "value", f"value of type {type(v).__name__}",
                     "TOML values: bool, int, float, str, lists, tables")


def _as_mapping(obj: Any) -> Mapping:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}
    if isinstance(obj, Mapping):
        return obj
    raise InputError("case", type(obj).__name__, "a dataclass or a mapping")


def to_toml(obj: Any) -> str:
    """TOML text (:mod:`tomli_w`) of a mapping or (nested) dataclass; None values are omitted
    (TOML has no null). Floats are written exactly (``repr``), so the text loads back equal."""
    import tomli_w

    return tomli_w.dumps(_plain(_as_mapping(obj), ""))


@dataclass(frozen=True)
class Provenance:
    """Provenance of one run.

    Attributes
    ----------
    timestamp_utc : str
        Run start, ISO 8601 UTC.
    versions : dict
        :func:`software_versions`.
    case_toml : str
        The case as used, written by :func:`planetherm.case.case_to_toml` (loads back equal).
    case_source : str or None
        Path of the case file, or None for the shipped reference case / an in-memory case.
    command : tuple of str
        ``sys.argv`` of the run.
    extra : dict
        Anything else worth recording (profile, scheduler address, tolerances).
    """

    timestamp_utc: str
    versions: dict
    case_toml: str
    case_source: str | None = None
    command: tuple = ()
    extra: dict = field(default_factory=dict)
    case_source_text: str | None = None

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["command"] = list(self.command)
        return d

    def write(self, directory: str | os.PathLike) -> dict[str, Path]:
        """Write ``versions.json``, ``case.toml`` and (for a case file) ``case_source.toml``, the
        file as given, atomically into ``directory`` (mode 0644 under the usual umask)."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        meta = self.to_dict()
        meta.pop("case_toml")
        source_text = meta.pop("case_source_text")
        paths = {"versions": directory / "versions.json", "case": directory / "case.toml"}
        write_atomic(paths["versions"], json.dumps(meta, indent=2, sort_keys=False,
                                                  allow_nan=False) + "\n")
        write_atomic(paths["case"], self.case_toml)
        if source_text is not None:
            paths["case_source"] = write_atomic(directory / "case_source.toml", source_text)
        return paths


def collect(case: Any = None, case_path: str | os.PathLike | None = None,
            extra: Mapping[str, Any] | None = None) -> Provenance:
    """Provenance of the current run.

    Parameters
    ----------
    case : Case, dataclass or mapping, optional
        The case as used; loaded from ``case_path`` when not given.
    case_path : path, optional
        The case file; its text is also kept verbatim (``case_source.toml``, comments kept).
    extra : mapping, optional
        Extra JSON-able items for ``versions.json``.

    Notes
    -----
    ``case.toml`` is always written by one TOML writer: :func:`planetherm.case.case_to_toml` for
    a :class:`planetherm.case.Case` (it loads back to an equal case), :func:`to_toml` for any
    other dataclass or mapping; empty without a case.
    """
    from planetherm.case import Case, case_to_toml, load_case

    source, source_text = None, None
    if case_path is not None:
        p = Path(case_path)
        if not p.is_file():
            raise InputError("case_path", str(p), "an existing TOML file")
        source_text = p.read_text(encoding="utf-8")
        source = str(p.resolve())
        if case is None:
            case = load_case(p)
    if isinstance(case, Case):
        text = case_to_toml(case, header="case as used" + (f" (loaded from {source})" if source else ""))
    elif case is not None:
        text = "# case as used (written by planetherm)\n" + to_toml(case)
    else:
        text = ""
    extra = dict(extra or {})
    json.dumps(extra, allow_nan=False)  # fail now, not when writing
    return Provenance(run_timestamp(), software_versions(), text, source, tuple(sys.argv), extra,
                      source_text)
