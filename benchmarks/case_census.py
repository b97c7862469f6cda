"""Census of malformed case files and CLI argument lists (issue "Reliability", must-show).

    python benchmarks/case_census.py [N_CASES] [SEED]

Generates N mutated reference cases (tests/case/case_mutations.py) plus special files (FIFO,
/dev/zero, a folder, an oversize file, deep nesting), loads each with a 10 s alarm, and for the
first 100 also runs ``planetherm analytic CASE`` in-process. Counts: clean errors naming the
user's key, other errors, tracebacks, hangs, accepted-and-legitimate, and silent nonsense (a
case accepted although a mutation must be refused, a stored value of the wrong type or
non-finite, an edited value not where the unit definitions put it, or non-finite profiles).
Then 200 random CLI argument lists (heavy commands stopped after argument handling).
"""
from __future__ import annotations

import collections
import contextlib
import io
import os
import random
import signal
import sys
import tempfile
import traceback
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "case"))

from case_mutations import check_accepted, mutated_case  # noqa: E402

from planetherm.case import load_case  # noqa: E402
from planetherm.errors import InputError  # noqa: E402


class Hang(Exception):
    pass


def _alarm(*_):
    raise Hang()


def classify(path: Path, data: bytes | None, done, physics: bool, tmp: Path) -> tuple[str, str]:
    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(10)
    try:
        try:
            case = load_case(path)
        except InputError as err:
            named = all(p.field in ("case file", "title") or p.field.split(".")[0].encode() in (data or b"")
                        or "default" in p.hint for p in err.problems)
            return ("clean error" if named else "error not naming a key"), str(err).splitlines()[0][:120]
        except Hang:
            return "hang", ""
        except BaseException as exc:  # noqa: BLE001 - counting tracebacks is the point
            return "traceback", f"{type(exc).__name__}: {exc}"[:160]
        if any(tag == "bad" for tag, _ in done):
            return "silent nonsense", f"accepted: {done}"
        bad = check_accepted(case, data)
        if bad:
            return "silent nonsense", "; ".join(bad)[:200]
        if physics:
            from planetherm import cli

            err = io.StringIO()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                try:
                    code = cli.main(["analytic", str(path), "-o", str(tmp / "an")])
                except BaseException as exc:  # noqa: BLE001
                    return "traceback", f"analytic: {type(exc).__name__}: {exc}"[:160]
            if code not in (0, 2):
                return "traceback", f"analytic exit {code}"
            if code == 0:
                import numpy as np

                arr = np.genfromtxt(tmp / "an" / "analytic_profiles.csv", delimiter=",", skip_header=1)[:, 1:15]
                if not np.all(np.isfinite(arr)):
                    return "silent nonsense", "non-finite analytic profiles"
        return "accepted (legitimate)", "; ".join(d for _, d in done)[:120]
    finally:
        signal.alarm(0)


def special_files(tmp: Path):
    fifo = tmp / "fifo.toml"
    os.mkfifo(fifo)
    big = tmp / "big.toml"
    big.write_bytes(b"# x\n" * 400_000)
    deep = tmp / "deep.toml"
    deep.write_bytes(b"a = " + b"[" * 100_000 + b"]" * 100_000)
    link = tmp / "zero.toml"
    link.symlink_to("/dev/zero")
    return [(fifo, "FIFO"), (Path("/dev/zero"), "/dev/zero"), (tmp, "a folder"), (big, "1.6 MB file"),
            (deep, "nesting depth 1e5"), (link, "symlink to /dev/zero"), (tmp / "missing.toml", "missing")]


def cli_census(n: int, r: random.Random, tmp: Path) -> collections.Counter:
    from planetherm import cli

    nums = ["0", "-1", "1", "2", "0.5", "1e300", "1e-300", "nan", "inf", "abc", "", "5000", "0.002"]
    opts = {"mesh": ["--gear", "--size-factor", "-o"], "analytic": ["--speed", "--torque", "-o"],
            "dynamics": ["--points", "--record", "--transient", "--from", "--to", "--workers", "--sweep", "-o"],
            "run": ["--workers", "-o"], "compare": ["--size-factor", "-o"], "plot-set": ["--size-factor", "-o"],
            "geometry": []}
    (tmp / "file").write_text("x")
    counts = collections.Counter()
    stop = lambda ns: 0  # noqa: E731 - heavy commands stop after argument handling
    saved = {k: getattr(cli, k) for k in ("cmd_run", "cmd_dynamics", "cmd_compare", "cmd_mesh", "cmd_plot_set")}
    cwd = os.getcwd()
    os.chdir(tmp)  # default output folders land in the temporary folder
    try:
        for k in saved:
            setattr(cli, k, stop)
        for _ in range(n):
            cmd = r.choice(sorted(opts))
            args = [cmd]
            for o in opts[cmd]:
                if r.random() < 0.6:
                    v = {"-o": r.choice([str(tmp / "file"), str(tmp / "out")]), "--gear": r.choice(["sun", "x"]),
                         "--sweep": r.choice(["omega", "bogus"])}.get(o, r.choice(nums))
                    args += [o, v]
            err = io.StringIO()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                try:
                    code = cli.main(args)
                except SystemExit as exc:
                    code = exc.code
                except BaseException:  # noqa: BLE001
                    code = "traceback"
                    traceback.print_exc(file=err)
            counts["traceback" if code == "traceback" else f"exit {code}"] += 1
    finally:
        os.chdir(cwd)
        for k, v in saved.items():
            setattr(cli, k, v)
    return counts


def main(n=520, seed=13):
    r = random.Random(seed)
    counts, examples = collections.Counter(), collections.defaultdict(list)
    with tempfile.TemporaryDirectory() as td:
        tmp = Path(td)
        for i in range(n):
            data, done = mutated_case(r)
            p = tmp / f"case{i}.toml"
            p.write_bytes(data)
            kind, detail = classify(p, data, done, physics=i < 100, tmp=tmp)
            counts[kind] += 1
            if len(examples[kind]) < (40 if kind == "silent nonsense" else 4):
                examples[kind].append(detail)
        for path, what in special_files(tmp / "special" if (tmp / "special").mkdir() is None else tmp):
            kind, detail = classify(path, None, [("bad", what)], physics=False, tmp=tmp)
            counts[kind] += 1
            examples[kind].append(f"{what}: {detail}")
        cli_counts = cli_census(200, r, tmp)
    total = sum(counts.values())
    print(f"case files: {total}")
    for k in ("clean error", "error not naming a key", "traceback", "hang", "silent nonsense",
              "accepted (legitimate)"):
        print(f"  {k:24s} {counts[k]:5d}")
        for e in examples[k][:40 if k == "silent nonsense" else 4]:
            print(f"      e.g. {e}")
    print(f"CLI argument lists: {sum(cli_counts.values())}: " + ", ".join(f"{k} {v}" for k, v in sorted(cli_counts.items())))


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
