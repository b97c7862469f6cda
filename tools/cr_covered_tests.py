"""Test command for Cosmic Ray that runs only the default-suite tests that execute the mutated line.

A test that never executes a line cannot see a change of that line, so running the tests that
cover it (in the default suite's order, stopping at the first failure) kills what the whole suite
kills — at a fraction of the cost (this is the coverage-based test selection of mutmut 3 and
PIT). The map from line to tests comes from one run of the default suite under coverage.py with
per-test contexts (pytest-cov's ``--cov-context=test``). A fixture's set-up is recorded under the
test that triggered it, but a module- or session-scoped fixture serves later tests too (a chain
result built once per module, read by every test of it): a line run in a test's set-up therefore
selects every test that shares one of that test's wider-scoped fixtures (the fixture map, from a
collection pass). Where the map cannot be trusted the whole fallback command runs instead:

* a line executed at import time (context ``""``: module constants, default arguments,
  decorators, class bodies) — its value reaches tests that never execute it;
* a line no test executes under tracing: numba-compiled kernels run as machine code, so their
  lines never appear in the map although the tests run them;
* a mutant whose diff cannot be read.

Commands::

    python tools/cr_covered_tests.py build MAP.json          # the default suite under coverage (~5 min)
    python tools/cr_covered_tests.py run MAP.json -- FALLBACK COMMAND...

``run`` is meant as a session's ``test-command`` (``tools/mutation_score.py run --covered MAP.json``);
it finds the mutated lines with ``git diff -U0`` in the work tree (Cosmic Ray mutates in place) and
exits with the tests' exit code. A mutant it calls killed fails a test of the default suite; a
survivor is rechecked against the whole suite (``mutation_score.py recheck``) before it counts.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("analytic", "fem", "dynamics", "validation", "geometry", "core")
_HUNK = re.compile(r"^@@ -\d+(?:,\d+)? \+(\d+)(?:,(\d+))? @@")
SPLIT_AT = 20  # covering tests from which the default pytest-xdist workers pay off
# test files that take minutes (the end-to-end quick run): their covering tests run only when the
# others pass, so a mutant that a quick test kills does not wait for them (same verdict, sooner)
LONG_FILES = ("tests/validation/test_pipeline.py",)


def build(out: Path) -> None:
    """Run the default suite under coverage with per-test contexts and collect its fixtures; write
    ``{"lines": {file: {line: [tests]}}, "setup": {file: {line: [tests]}}, "fixtures": {test: [ids]}}``
    (``setup``: the tests whose set-up ran the line; ``fixtures``: each test's fixtures wider than
    function scope)."""
    import coverage

    with tempfile.TemporaryDirectory() as tmp:
        data_file = Path(tmp) / ".coverage"
        env = dict(os.environ, COVERAGE_FILE=str(data_file))
        done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--cov=planetherm",
                               "--cov-context=test", "--cov-report="], cwd=ROOT, env=env)
        if done.returncode not in (0, 1):  # 1: some tests failed, their lines are still mapped
            raise SystemExit(f"pytest exited with {done.returncode}: no map written")
        data = coverage.CoverageData(basename=str(data_file))
        data.read()
        lines_map, setup_map = {}, {}
        for path in data.measured_files():
            rel = Path(path).resolve().relative_to(ROOT).as_posix()
            lines, setup = {}, {}
            for line, contexts in data.contexts_by_lineno(path).items():
                # "tests/x.py::test_y[p]|run" (or "|setup", "|teardown") → the node id; "" is import time
                lines[str(line)] = sorted({c.rsplit("|", 1)[0] for c in contexts})
                in_setup = sorted({c.rsplit("|", 1)[0] for c in contexts if c.endswith("|setup")})
                if in_setup:
                    setup[str(line)] = in_setup
            lines_map[rel], setup_map[rel] = lines, setup
    out.write_text(json.dumps({"lines": lines_map, "setup": setup_map, "fixtures": _wide_fixtures()}))


class _FixtureRecorder:
    """pytest plugin: each collected test's fixtures of module, class, package or session scope."""

    def __init__(self):
        self.fixtures: dict[str, list[str]] = {}

    def pytest_collection_finish(self, session):
        for item in session.items:
            info = getattr(item, "_fixtureinfo", None)  # pytest's own record of the fixture closure
            defs = info.name2fixturedefs if info else {}
            self.fixtures[item.nodeid] = sorted(
                f"{d[-1].baseid}::{name}" for name, d in defs.items() if d and d[-1].scope != "function")


def _wide_fixtures() -> dict[str, list[str]]:
    import pytest

    rec = _FixtureRecorder()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        code = pytest.main(["--collect-only", "-q", "-p", "no:cacheprovider", "-n", "0"], plugins=[rec])
    finally:
        os.chdir(cwd)
    if code != 0:
        raise SystemExit(f"test collection exited with {code}: no map written")
    return rec.fixtures


def mutated_lines() -> dict[str, list[int]]:
    """Changed lines of the work tree against HEAD, per package file (the applied mutant)."""
    diff = subprocess.run(["git", "diff", "-U0", "--no-color", "--", *PACKAGES], cwd=ROOT,
                          capture_output=True, text=True, check=True).stdout
    changed, current = {}, None
    for line in diff.splitlines():
        if line.startswith("+++ "):
            current = line[6:] if line.startswith("+++ b/") else None
        elif current and (m := _HUNK.match(line)):
            start, count = int(m.group(1)), int(m.group(2) or 1)
            # a pure deletion (count 0) changes the line before it
            changed.setdefault(current, []).extend(range(start, start + max(count, 1)))
    return changed


def select(table: dict, changed: dict[str, list[int]]) -> list[str] | None:
    """Node ids of the tests that execute a changed line, or None when the map cannot decide.

    ``table`` is the map of :func:`build` (a map of the older form ``{file: {line: [tests]}}``
    has no set-up record and selects only the executing tests)."""
    if not changed:
        return None
    lines_map = table.get("lines", table)
    setup_map = table.get("setup", {})
    sharing = _sharing(table.get("fixtures", {}))
    tests: set[str] = set()
    for path, lines in changed.items():
        per_line = lines_map.get(path, {})
        for line in lines:
            contexts = per_line.get(str(line))
            if not contexts or "" in contexts:
                return None
            tests.update(contexts)
            for test in setup_map.get(path, {}).get(str(line), ()):
                tests.update(sharing(test))
    return sorted(tests)


def _sharing(fixtures: dict[str, list[str]]):
    """test → the tests that share one of its wider-scoped fixtures (itself included)."""
    users: dict[str, set[str]] = {}
    for test, ids in fixtures.items():
        for f in ids:
            users.setdefault(f, set()).add(test)

    def sharing(test: str) -> set[str]:
        out = {test}
        for f in fixtures.get(test, ()):
            out |= users[f]
        return out

    return sharing


def run(map_path: Path, fallback: list[str]) -> int:
    table = json.loads(map_path.read_text())
    try:
        tests = select(table, mutated_lines())
    except subprocess.CalledProcessError:
        tests = None
    if tests is None:
        return subprocess.run(fallback, cwd=ROOT).returncode
    print(f"cr_covered_tests: {len(tests)} covering tests", flush=True)
    quick = [t for t in tests if not t.startswith(LONG_FILES)]
    rc = 0
    for stage in (quick, [t for t in tests if t.startswith(LONG_FILES)]):
        if stage and rc == 0:
            rc = _pytest(stage)
    # 4: a node id of the map no longer exists (usage error), 5: nothing collected — a stale
    # map, not a failing test: the fallback decides
    return subprocess.run(fallback, cwd=ROOT).returncode if rc in (4, 5) else rc


def _pytest(tests: list[str]) -> int:
    """Exit code of the default suite's pytest on ``tests``, stopping at the first failure."""
    # a few tests run faster in one process than in pytest-xdist workers that each import the package
    workers = ["-n", "0"] if len(tests) < SPLIT_AT else []
    return subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *workers, *tests],
                          cwd=ROOT).returncode


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("build")
    p.add_argument("map", type=Path)
    p = sub.add_parser("run")
    p.add_argument("map", type=Path)
    p.add_argument("fallback", nargs=argparse.REMAINDER, help="-- then the command for undecided mutants")
    a = ap.parse_args(argv)
    if a.cmd == "build":
        build(a.map)
        return 0
    fallback = a.fallback[1:] if a.fallback[:1] == ["--"] else a.fallback
    if not fallback:
        ap.error("run needs a fallback command after --")
    return run(a.map, fallback)


if __name__ == "__main__":
    sys.exit(main())
