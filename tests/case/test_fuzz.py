"""Property-based fuzzing (Hypothesis) of case files and CLI argument lists.

Property: every generated input either fails with a clean :class:`InputError` that names a key
the user wrote (CLI: exit status 2, one message, no traceback), or gives a valid result (every
stored value of the right type and finite, every edited value where the unit definitions put
it, finite analytic profiles). Seeded (``derandomize``); the default run is short, the ``slow``
variant runs many more examples.
"""
import math
import re

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from planetherm.case import load_case
from planetherm.errors import InputError

from case_mutations import check_accepted, mutated_case

FAST = settings(max_examples=60, derandomize=True, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))
SLOW = settings(max_examples=300, derandomize=True, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))
SECTIONS = ("gearset", "material", "lubricant", "operating_point", "sweeps", "dynamics", "thermal_state", "model")


def _names_users_key(err: InputError, text: bytes) -> bool:
    """Every problem names the file, the title, a top-level key, or section.key as written."""
    for p in err.problems:
        head, _, rest = p.field.partition(".")
        key = re.sub(r"\[\d+\]$", "", rest)
        if p.field in ("case file", "title") or (not rest and head.encode() in text):
            continue
        if head in SECTIONS and key and (key.encode() in text or "default" in p.hint):
            continue
        return False
    return True


def _check_case(tmp_path, data: bytes, done, physics: bool):
    path = tmp_path / "fuzz.toml"
    path.write_bytes(data)
    try:
        case = load_case(path)
    except InputError as err:
        assert _names_users_key(err, data), (str(err), done)
        return "refused"
    assert all(tag != "bad" for tag, _ in done), f"accepted a case that must be refused: {done}"
    assert check_accepted(case, data) == [], done
    if physics:
        import numpy as np

        from planetherm.analytic.profiles import analytic_profiles

        try:
            prof = analytic_profiles(case)
        except InputError:
            return "refused"
        for m in prof.meshes:
            assert np.all(np.isfinite(m.flash_temperature_k)) and np.all(np.isfinite(m.peak_pressure_pa))
    return "accepted"


def _run_cases(tmp_path, r, physics):
    data, done = mutated_case(r)
    _check_case(tmp_path, data, done, physics)


@FAST
@given(st.randoms(use_true_random=False))
def test_fuzz_case_files(tmp_path_factory, r):
    _run_cases(tmp_path_factory.mktemp("f"), r, physics=False)


@pytest.mark.slow
@SLOW
@given(st.randoms(use_true_random=False))
def test_fuzz_case_files_many(tmp_path_factory, r):
    _run_cases(tmp_path_factory.mktemp("f"), r, physics=True)


# ---------- CLI argument lists ----------

NUMS = st.sampled_from(["0", "-1", "1", "2", "0.5", "1e300", "-1e300", "1e-300", "nan", "inf", "abc", "",
                        "3", "100", "5000", "0.002", "1.5", "2,abc"])
OPTIONS = {
    "geometry": {},
    "mesh": {"--gear": st.sampled_from(["sun", "planet", "ring", "moon"]), "--size-factor": NUMS,
             "-o": st.sampled_from(["EXISTING_FILE", "EXISTING_DIR", "out.msh"])},
    "analytic": {"--speed": NUMS, "--torque": NUMS, "-o": st.sampled_from(["EXISTING_FILE", "out"])},
    "dynamics": {"--points": NUMS, "--record": NUMS, "--transient": NUMS, "--from": NUMS, "--to": NUMS,
                 "--workers": NUMS, "--sweep": st.sampled_from(["omega", "bogus", "damping", "torque"]),
                 "-o": st.sampled_from(["EXISTING_FILE", "out"])},
    "run": {"--workers": NUMS, "-o": st.sampled_from(["EXISTING_FILE", "out"])},
    "compare": {"--size-factor": NUMS, "-o": st.sampled_from(["EXISTING_FILE", "out"])},
    "plot-set": {"--size-factor": NUMS, "-o": st.sampled_from(["EXISTING_DIR", "x.png"])},
}
CASES = st.sampled_from([None, "REFERENCE", "BAD_CASE", "MISSING"])


@st.composite
def argv(draw):
    cmd = draw(st.sampled_from(sorted(OPTIONS)))
    args = [cmd]
    case = draw(CASES)
    if case:
        args.append(case)
    for opt, values in OPTIONS[cmd].items():
        if draw(st.booleans()):
            args += [opt, draw(values)]
    if cmd == "mesh" and "--gear" not in args and draw(st.booleans()):
        args += ["--gear", "sun"]
    if cmd == "mesh" and "-o" not in args and draw(st.booleans()):
        args += ["-o", "out.msh"]
    return args


def _finite_args(ns):
    for k, v in vars(ns).items():
        if isinstance(v, float) and not math.isfinite(v):
            return f"{k} = {v}"
        if isinstance(v, int) and not isinstance(v, bool) and k in ("points", "record", "workers") and v < 1:
            return f"{k} = {v}"
    return ""


def _cli_property(tmp_path, monkeypatch, capsys, args):
    from planetherm import cli

    (tmp_path / "EXISTING_FILE").write_text("x")
    (tmp_path / "EXISTING_DIR").mkdir(exist_ok=True)
    (tmp_path / "BAD_CASE").write_text("[gearset]\nmodule_mm = '2'\n")
    (tmp_path / "REFERENCE").write_text('title = "ref"\n')
    monkeypatch.chdir(tmp_path)
    seen = {}

    def work(ns):  # the heavy commands: check what reached them, then stop (no FE, no sweep)
        seen["ns"] = ns
        if getattr(ns, "case", None):
            load_case(ns.case)
        if ns.command == "dynamics":
            from planetherm.dynamics.cli_support import parameters_for_case
            from planetherm.dynamics import PlanetarySweep
            import numpy as np

            f = PlanetarySweep(parameters_for_case(ns.case), ns.sweep)
            for v in np.linspace(ns.start, ns.stop, ns.points)[:50]:
                f(v)
        if ns.command in ("mesh", "compare", "plot-set"):
            from planetherm.geometry.mesh import mesh_sizes

            for g in ("sun", "planet", "ring"):
                mesh_sizes(load_case(ns.case).gearset, g, ns.size_factor)
        return 0

    for name in ("cmd_run", "cmd_dynamics", "cmd_compare", "cmd_mesh", "cmd_plot_set", "cmd_analytic"):
        monkeypatch.setattr(cli, name, work)
    try:
        code = cli.main(args)
    except SystemExit as exc:  # argparse refusing an argument
        code = exc.code
    out = capsys.readouterr()
    assert "Traceback" not in out.err and "Traceback" not in out.out
    assert code in (0, 2), (args, code, out.err)
    if code == 2:
        assert "error:" in out.err and len(out.err.strip().splitlines()) <= 40, out.err
    else:
        ns = seen.get("ns")
        if ns is not None:
            assert _finite_args(ns) == "", args
            out_dir = getattr(ns, "output", None)
            if ns.command in ("run", "analytic", "dynamics", "compare"):
                assert not (tmp_path / out_dir).is_file()


@FAST
@given(argv())
def test_fuzz_cli_arguments(tmp_path_factory, monkeypatch_session, capsys, args):
    _cli_property(tmp_path_factory.mktemp("cli"), monkeypatch_session, capsys, args)


@pytest.mark.slow
@SLOW
@given(argv())
def test_fuzz_cli_arguments_many(tmp_path_factory, monkeypatch_session, capsys, args):
    _cli_property(tmp_path_factory.mktemp("cli"), monkeypatch_session, capsys, args)


@pytest.fixture
def monkeypatch_session():
    # a function-scoped monkeypatch is reset only once per test, not per example: undo explicitly
    mp = pytest.MonkeyPatch()
    yield _Undoing(mp)
    mp.undo()


class _Undoing:
    def __init__(self, mp):
        self.mp = mp

    def setattr(self, *a):
        self.mp.setattr(*a)

    def chdir(self, p):
        self.mp.chdir(p)
