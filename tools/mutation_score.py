"""Sampled mutation score of the physics packages with Cosmic Ray (developer command, not CI).

Cosmic Ray generates and applies the mutants and runs the tests; this script only chains its
commands per package, draws the sample (``tools/cr_sample_filter.py``, a Cosmic Ray filter) and
turns a session into a score with its confidence interval. One package is one session
(``tools/mutation/<package>.toml``: module path, test command of that layer and of the layers that
read it, per-mutant timeout, sample size and seed). Mutants run one at a time, in place (the
``local`` distributor; the tests themselves use the suite's pytest-xdist workers), so use a clean
work tree and run nothing else in it meanwhile.

Commands::

    python tools/mutation_score.py run analytic fem dynamics validation   # init, filter, sample, exec
    python tools/mutation_score.py --sessions mutation-sessions/seed16 run fem --seed 16 --size 30
    python tools/mutation_score.py recheck analytic --command "python -m pytest -x -q -p no:cacheprovider"
    python tools/mutation_score.py report analytic fem dynamics validation

``recheck`` runs the surviving mutants of a session again against another command (the whole
default suite, or the package's command once tests have been added) with Cosmic Ray's own
``mutate_and_test`` and records a kill in the session; a mutant killed by a subset of the suite is
killed by the whole suite, so the subset command only makes the score conservative. ``report``
prints, per package, the sample size n, the killed, the survivors and the survivors judged
equivalent (``tools/mutation/equivalent.toml``, each with its reason), and the score
killed / (n − equivalent) with its 95 % Wilson score interval (Wilson 1927, JASA 22:209; the
interval for a binomial proportion from a simple random sample, which is what the sample filter
draws). Timeouts count as killed (Cosmic Ray's convention) and are shown apart; a timeout of a
mutant that only makes the run slower is listed as equivalent instead.
"""
from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "tools" / "mutation"
PACKAGES = ("analytic", "fem", "dynamics", "validation")


def wilson_interval(killed: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """95 % Wilson score interval of a binomial proportion (Wilson 1927, JASA 22:209, eq. for p̂)."""
    if n == 0:
        return (0.0, 1.0)
    p = killed / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (max(0.0, centre - half), min(1.0, centre + half))


def _session(sessions: Path, package: str) -> Path:
    return sessions / f"{package}.sqlite"


def _key(mutation) -> str:
    return f"{mutation.module_path}:{mutation.operator_name}:{mutation.occurrence}"


def _sample_config(package: str, sessions: Path, seed: int | None, size: int | None,
                   covered: Path | None = None) -> Path:
    """The package's config, or a copy in ``sessions`` with another sample seed or size (a fresh
    sample of the same frame, e.g. to score tests written for an earlier sample's survivors), or
    with the covering-tests command (``tools/cr_covered_tests.py``; the package's command is its
    fallback)."""
    cfg = CONFIGS / f"{package}.toml"
    if seed is None and size is None and covered is None:
        return cfg
    import tomli_w

    data = tomllib.loads(cfg.read_text())
    sample = data["cosmic-ray"]["filters"]["sample"]
    sample.update({k: v for k, v in (("seed", seed), ("size", size)) if v is not None})
    if covered is not None:
        cr = data["cosmic-ray"]
        cr["test-command"] = (f"python {ROOT / 'tools' / 'cr_covered_tests.py'} run {covered.resolve()} -- "
                              + cr["test-command"])
    out = sessions / f"{package}.toml"
    out.write_text(tomli_w.dumps(data))
    return out


def run(packages, sessions: Path, seed: int | None = None, size: int | None = None,
        covered: Path | None = None) -> None:
    """Initialise, filter, sample and execute one Cosmic Ray session per package (``seed``,
    ``size``: override the config's sample; ``covered``: a line-to-tests map of
    ``tools/cr_covered_tests.py``, to run only the tests that execute each mutant)."""
    sessions.mkdir(parents=True, exist_ok=True)
    for package in packages:
        cfg, db = _sample_config(package, sessions, seed, size, covered), _session(sessions, package)
        for cmd in (["cosmic-ray", "init", "--force", str(cfg), str(db)],
                    ["cr-filter-operators", str(db), str(cfg)],
                    [sys.executable, str(ROOT / "tools" / "cr_sample_filter.py"), str(db), str(cfg)],
                    ["cosmic-ray", "exec", str(cfg), str(db)]):
            subprocess.run(cmd, cwd=ROOT, check=True)


def recheck(package: str, sessions: Path, command: str, timeout: float, equivalent_too: bool = False,
            timeouts: bool = False) -> None:
    """Run a session's survivors again against ``command``; record the kills in the session.

    Survivors listed in ``equivalent.toml`` are left out unless ``equivalent_too``. With
    ``timeouts``, rerun instead the mutants Cosmic Ray counted killed because the command ran past
    its timeout (on a loaded machine a slow but passing run looks the same) and record whatever
    the longer ``timeout`` gives: a failure, a survivor, or a timeout again."""
    from cosmic_ray.mutating import mutate_and_test
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import TestOutcome, WorkResult

    with use_db(str(_session(sessions, package))) as db:
        equivalent = {} if equivalent_too else _equivalents()
        if timeouts:
            todo = [(item, result) for item, result in db.completed_work_items
                    if result.test_outcome == TestOutcome.KILLED and result.output == "timeout"]
        else:
            todo = [(item, result) for item, result in db.completed_work_items
                    if result.test_outcome == TestOutcome.SURVIVED and _key(item.mutations[0]) not in equivalent]
        for item, result in todo:
            new = mutate_and_test(item.mutations, command, timeout)
            verdict = new.test_outcome.value if new.test_outcome else new.worker_outcome.value
            print(f"{package} {_key(item.mutations[0])}: {verdict}", flush=True)
            # a survivor's recheck records a kill; a timeout recheck records whatever came out
            if new.test_outcome == TestOutcome.KILLED or (timeouts and new.test_outcome is not None):
                # a timeout stays recorded as one ("timeout": report shows it apart)
                output = new.output if new.output == "timeout" else f"[recheck: {command}]\n{new.output}"
                db.set_result(item.job_id, WorkResult(output=output, test_outcome=new.test_outcome,
                                                      worker_outcome=new.worker_outcome, diff=new.diff))


def _equivalents() -> dict:
    path = CONFIGS / "equivalent.toml"
    if not path.exists():
        return {}
    return {e["key"]: e["reason"] for e in tomllib.loads(path.read_text()).get("mutant", [])}


def report(packages, sessions: Path, as_json: Path | None) -> None:
    """Score per package with its Wilson interval, and every survivor with its diff."""
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    equivalent = _equivalents()
    rows, survivors = [], []
    for package in packages:
        with use_db(str(_session(sessions, package))) as db:
            done = [(i, r) for i, r in db.completed_work_items if r.worker_outcome != WorkerOutcome.SKIPPED]
            pending = sum(1 for _ in db.pending_work_items)
        # an equivalent mutant counts neither way, also one "killed" by the timeout only
        # (same results, only slower)
        eq = [(i, r) for i, r in done if _key(i.mutations[0]) in equivalent]
        eq_keys = {_key(i.mutations[0]) for i, _ in eq}
        killed = [(i, r) for i, r in done if r.test_outcome == TestOutcome.KILLED
                  and _key(i.mutations[0]) not in eq_keys]
        timeouts = sum(1 for _, r in killed if r.output == "timeout")
        alive = [(i, r) for i, r in done if r.test_outcome == TestOutcome.SURVIVED]
        other = len(done) - len(killed) - len(alive) - sum(1 for i, r in eq if r.test_outcome != TestOutcome.SURVIVED)
        n_eff = len(killed) + len(alive) - sum(1 for i, r in alive if _key(i.mutations[0]) in eq_keys)
        lo, hi = wilson_interval(len(killed), n_eff)
        rows.append(dict(package=package, sampled=len(done), pending=pending, killed=len(killed),
                         timeouts=timeouts, survived=len(alive), equivalent=len(eq), other=other, n_eff=n_eff,
                         score=len(killed) / n_eff if n_eff else float("nan"), ci95=(lo, hi)))
        for i, r in alive:
            k = _key(i.mutations[0])
            m = i.mutations[0]
            survivors.append(dict(package=package, key=k, line=m.start_pos[0], equivalent=equivalent.get(k),
                                  diff="\n".join(l for l in (r.diff or "").splitlines()
                                                 if l[:1] in "+-" and l[:3] not in ("+++", "---"))))
    print(f"{'package':11s} {'n':>4s} {'killed':>6s} {'(t/o)':>5s} {'surv':>5s} {'equiv':>5s} {'other':>5s}"
          f"  score  95 % CI (Wilson)")
    for r in rows:
        print(f"{r['package']:11s} {r['sampled']:4d} {r['killed']:6d} {r['timeouts']:5d} {r['survived']:5d}"
              f" {r['equivalent']:5d} {r['other']:5d}  {100 * r['score']:4.0f} %  "
              f"[{100 * r['ci95'][0]:.0f}, {100 * r['ci95'][1]:.0f}] %"
              + (f"  ({r['pending']} pending)" if r["pending"] else ""))
    k = sum(r["killed"] for r in rows)
    n = sum(r["n_eff"] for r in rows)
    lo, hi = wilson_interval(k, n)
    print(f"{'all':11s} {'':4s} {k:6d} {'':5s} {'':5s} {'':5s} {'':5s}  {100 * k / max(n, 1):4.0f} %  "
          f"[{100 * lo:.0f}, {100 * hi:.0f}] %  (pooled, n = {n} non-equivalent)")
    for s in survivors:
        tag = "equivalent: " + s["equivalent"] if s["equivalent"] else "NOT EQUIVALENT"
        print(f"\n{s['key']} (line {s['line']}) — {tag}\n{s['diff']}")
    if as_json:
        as_json.write_text(json.dumps(dict(packages=rows, survivors=survivors), indent=1))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sessions", type=Path, default=ROOT / "mutation-sessions",
                    help="folder of the session databases (default ./mutation-sessions, git-ignored)")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("run")
    p.add_argument("packages", nargs="*", default=list(PACKAGES))
    p.add_argument("--seed", type=int, help="sample seed (default: the config's)")
    p.add_argument("--size", type=int, help="sample size per package (default: the config's)")
    p.add_argument("--covered", type=Path, help="line-to-tests map (tools/cr_covered_tests.py build): run only "
                   "the default-suite tests that execute the mutated line, the package's command otherwise")
    p = sub.add_parser("recheck")
    p.add_argument("package")
    p.add_argument("--command", help="test command (default: the package's own, from its config)")
    p.add_argument("--timeout", type=float, help="seconds per mutant (default: the config's)")
    p.add_argument("--equivalent-too", action="store_true", help="recheck the survivors judged equivalent as well")
    p.add_argument("--timeouts", action="store_true",
                   help="rerun the mutants counted killed by a timeout instead, with --timeout seconds")
    p = sub.add_parser("report")
    p.add_argument("packages", nargs="*", default=list(PACKAGES))
    p.add_argument("--json", type=Path)
    p = sub.add_parser("copy", help="copy the sessions to another folder (keep 'before' while rechecking 'after')")
    p.add_argument("target", type=Path)
    a = ap.parse_args(argv)
    if a.cmd == "run":
        run(a.packages, a.sessions, a.seed, a.size, a.covered)
    elif a.cmd == "recheck":
        cfg = tomllib.loads((CONFIGS / f"{a.package}.toml").read_text())["cosmic-ray"]
        recheck(a.package, a.sessions, a.command or cfg["test-command"], a.timeout or float(cfg["timeout"]),
                a.equivalent_too, a.timeouts)
    elif a.cmd == "report":
        report(a.packages, a.sessions, a.json)
    else:
        shutil.copytree(a.sessions, a.target, dirs_exist_ok=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
