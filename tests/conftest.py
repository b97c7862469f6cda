"""Set-up shared by every test folder: a numba cache that cannot go stale.

numba's on-disk cache (``cache=True`` in ``dynamics/``) checks only the source file of each cached
function. A kernel that links functions of another file keeps its old machine code when only that
other file changes (numba's documented cache limitation): the integrators link
``kinks.cut_fraction``, the periodic-run kernel links both integrators. An edit there — or a
mutant of the mutation score (docs/testing.md) — would then be tested against the old code. So the
tests point ``NUMBA_CACHE_DIR`` at a folder named by a hash of the dynamics sources: any change
compiles afresh, an unchanged tree reuses its cache. A ``NUMBA_CACHE_DIR`` set by the caller wins.
"""
import hashlib
import os
import tempfile
from pathlib import Path


def _dynamics_sources_hash() -> str:
    h = hashlib.sha1()
    for f in sorted((Path(__file__).resolve().parents[1] / "dynamics").glob("*.py")):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


# before anything imports numba, which reads its configuration once
os.environ.setdefault("NUMBA_CACHE_DIR",
                      str(Path(tempfile.gettempdir()) / f"planetherm-numba-{_dynamics_sources_hash()}"))


def pytest_collection_modifyitems(items):
    # modules marked ``starts_first`` run before the rest (a stable sort keeps every other order):
    # pytest-xdist hands out whole files in this order (``--dist loadfile``), so the longest file
    # overlaps the others instead of starting last and running alone
    items.sort(key=lambda item: item.get_closest_marker("starts_first") is None)
