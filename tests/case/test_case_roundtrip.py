"""A run's case.toml loads back to an identical case; run files are 0644; provenance names
planetherm's own commit (issue 11)."""
import dataclasses
import os
import stat
import subprocess

import pytest

from planetherm.case import Case, DynamicsSettings, OperatingPoint, Sweeps, case_to_toml, load_case, rpm_to_rad_per_s
from planetherm.validation.atomic import write_atomic
from planetherm.validation.provenance import collect, git_commit


def _odd_case():
    ref = load_case()
    return dataclasses.replace(
        ref, title='odd "quoted" title — °C',
        operating_point=OperatingPoint(rpm_to_rad_per_s(4321.987654321), 123.456789),
        sweeps=Sweeps(speed_torque_n_m=111.1, speed_rad_per_s=tuple(rpm_to_rad_per_s(n) for n in (1234.5, 6789.01, 9999.99)),
                      torque_speed_rad_per_s=rpm_to_rad_per_s(3333.3), torque_n_m=(50.5, 60.25, 400.0)),
        dynamics=DynamicsSettings(damping_ratio=0.0731, transmission_error_m=3.3e-6, omega_min=0.1, omega_max=1.7),
        gearset=dataclasses.replace(ref.gearset, face_width_m=31.234567e-3, bore_radius_sun_m=10.987654e-3))


@pytest.mark.parametrize("case", [load_case(), Case(), _odd_case()], ids=["reference", "defaults", "odd"])
def test_written_case_loads_back_identical(case, tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(case_to_toml(case), encoding="utf-8")
    assert load_case(path) == case  # every field equal, floats bit for bit


def test_run_case_toml_loads_back(tmp_path):
    """The case.toml a run writes (issue 11: `planetherm geometry planetherm-run/case.toml` failed)."""
    src = tmp_path / "mine.toml"
    src.write_text("# my set\n[sweeps]\nspeed_rpm = [1000.0, 3000.0]\n[gearset]\nmodule_mm = 2.0\n")
    case = load_case(src)
    paths = collect(case=case, case_path=src).write(tmp_path / "run")
    assert load_case(paths["case"]) == case
    assert paths["case_source"].read_text() == src.read_text()  # the file as given, comments kept


def test_run_files_are_world_readable(tmp_path):
    old = os.umask(0o022)
    try:
        p = write_atomic(tmp_path / "report.html", "<html></html>")
    finally:
        os.umask(old)
    assert stat.S_IMODE(p.stat().st_mode) == 0o644


def _git(cwd, *args):
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True, text=True,
                          env={**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t",
                               "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@t"}).stdout.strip()


def test_git_commit_only_for_planetherms_own_tree(tmp_path):
    repo = tmp_path / "other-project"
    (repo / ".venv" / "site-packages" / "planetherm").mkdir(parents=True)
    (repo / "src").mkdir()
    (repo / "src" / "__init__.py").write_text("")
    (repo / ".venv" / "site-packages" / "planetherm" / "__init__.py").write_text("")
    _git(repo, "init", "-q")
    _git(repo, "add", "src/__init__.py")
    _git(repo, "commit", "-q", "-m", "x")
    # an installed copy inside another project's venv: not that project's commit
    assert git_commit(repo / ".venv" / "site-packages" / "planetherm") is None
    # a source tree whose package file is tracked: its HEAD
    assert git_commit(repo / "src") == _git(repo, "rev-parse", "HEAD")
