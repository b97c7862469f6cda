"""CLI conventions (issue 11): --version, python -m planetherm, help and defaults on every option,
bad arguments stop with exit 2 naming the argument before any work, a refused scheduler fast."""
import argparse
import socket
import subprocess
import sys
import time

import pytest

import planetherm
from planetherm import cli


def _no_work(monkeypatch):
    """Make every command body fail loudly: a bad argument must stop before any of it runs."""
    def boom(*a, **k):
        raise AssertionError("work started before the argument was checked")

    import planetherm.geometry.mesh as gm
    import planetherm.validation.meshstudy as ms
    import planetherm.validation.pipeline as pl
    import planetherm.dynamics.cli_support as dc

    monkeypatch.setattr(gm, "gear_mesh", boom)
    monkeypatch.setattr(ms, "run_meshstudy", boom)
    monkeypatch.setattr(pl, "run_pipeline", boom)
    monkeypatch.setattr(dc, "run_dynamics", boom)


BAD = [
    (["meshstudy", "--size-factors", "2,abc"], "--size-factors", "'abc'"),
    (["meshstudy", "--size-factors", "2"], "--size-factors", "at least two"),
    (["mesh", "--gear", "sun", "-o", "x.stl"], "-o/--output", ".msh or .vtu"),
    (["plot-set", "-o", "set.jpg"], "-o/--output", ".png"),
    (["analytic", "--speed", "fast"], "--speed", "'fast'"),
    (["compare", "--size-factor", "-1"], "--size-factor", "> 0"),
    (["dynamics", "--points", "0"], "--points", "from 1"),
    (["run", "--workers", "two"], "--workers", "'two'"),
]


@pytest.mark.parametrize("argv,name,words", BAD, ids=[" ".join(b[0]) for b in BAD])
def test_bad_argument_exits_2_naming_it_before_work(argv, name, words, monkeypatch, capsys):
    _no_work(monkeypatch)
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {name}" in err and words in err


def _refused_port():
    with socket.socket() as s:  # bind a free port, then close it: nothing listens there
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("command", ["run", "dynamics"])
def test_refused_scheduler_reported_fast_without_traceback_or_folder(command, tmp_path, monkeypatch, capsys):
    _no_work(monkeypatch)
    out = tmp_path / "out"
    t0 = time.perf_counter()
    with pytest.raises(SystemExit) as exc:
        cli.main([command, "--scheduler", f"tcp://127.0.0.1:{_refused_port()}", "-o", str(out)])
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "argument --scheduler" in err and "Traceback" not in err
    assert elapsed < 5.0  # the requirement for a refused or unreachable scheduler
    assert not out.exists()


def test_unknown_sweep_parameter_stops_before_work(monkeypatch, capsys):
    _no_work(monkeypatch)
    assert cli.main(["dynamics", "--sweep", "omgea", "-o", "x"]) == 2
    assert "omgea" in capsys.readouterr().err


def test_version_and_python_m():
    out = subprocess.run([sys.executable, "-m", "planetherm", "--version"], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == f"planetherm {planetherm.__version__}"
    from importlib import metadata

    assert planetherm.__version__ == metadata.version("planetherm")  # one version source


def _subparsers(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices
    return {}


def test_every_option_has_help_and_shows_its_default():
    parser = cli.build_parser()
    subs = _subparsers(parser)
    assert {"run", "geometry", "mesh", "plot-set", "analytic", "dynamics", "compare", "meshstudy",
            "init"} <= set(subs)
    for name, sp in subs.items():
        text = " ".join(sp.format_help().split())  # undo the line wrapping
        for action in sp._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            assert action.help, f"{name} {action.dest} has no help text"
            if action.option_strings and action.default not in (None, False, argparse.SUPPRESS):
                assert f"(default: {action.default}" in text or \
                    "default" in action.help, f"{name} {action.dest}: default not shown"


def test_init_writes_every_key_and_loads_to_the_reference(tmp_path, capsys):
    import dataclasses

    from planetherm.case import Case, load_case
    from planetherm.case_file import SECTIONS

    path = tmp_path / "new.toml"
    assert cli.main(["init", str(path)]) == 0
    assert load_case(path) == load_case()
    import tomllib

    import re

    text = path.read_text()
    data = tomllib.loads(text)
    for f in dataclasses.fields(Case):
        obj = getattr(Case(), f.name)
        if not dataclasses.is_dataclass(obj) or f.name in ("operating_point", "sweeps"):
            continue
        keys = {k: (key.field,) for k, (key, _) in SECTIONS[f.name].lookup().items()}
        # a key is set, or (optional, unset in the reference case) shown as a comment "# key = ..."
        commented = set(re.findall(r"^#\s*([a-z_0-9]+)\s*=", text, re.M))
        given = {keys[k][0] for k in list(data[f.name]) + sorted(commented) if k in keys}
        assert given == {g.name for g in dataclasses.fields(obj)}, f.name
    assert "# mm" in path.read_text() and "# °C" in path.read_text()
    with pytest.raises(SystemExit) as exc:  # never overwrites without --force
        cli.main(["init", str(path)])
    assert exc.value.code == 2 and "--force" in capsys.readouterr().err


def test_dynamics_honours_the_case_dynamics_section(tmp_path):
    from planetherm.dynamics.cli_support import parameters_for_case

    case = tmp_path / "c.toml"
    case.write_text("[dynamics]\ndamping_ratio = 0.11\ntransmission_error_um = 7.0\nfriction_coefficient = 0.02\n")
    p = parameters_for_case(str(case))
    for mesh in (p.sun_planet, p.planet_ring):
        assert mesh.damping_ratio == 0.11                      # the case file's value
        assert mesh.transmission_error_cos_m[0] == pytest.approx(7e-6, rel=1e-12)
    assert p.friction_coefficient == 0.02
    ref = parameters_for_case(None)
    assert ref.sun_planet.damping_ratio == 0.05  # reference.toml [dynamics] damping_ratio
    assert ref.sun_planet.transmission_error_cos_m[0] == pytest.approx(5e-6, rel=1e-12)
