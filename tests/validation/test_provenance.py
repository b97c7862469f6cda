"""validation/provenance.py: versions.json, the case echo as TOML, a TOML writer that round-trips."""
import json
import subprocess
import sys
import tomllib
from dataclasses import dataclass, field

import pytest

from planetherm.errors import InputError
from planetherm.validation.provenance import collect, software_versions, to_toml


@dataclass(frozen=True)
class Mat:
    name: str
    youngs_modulus_pa: float
    poisson_ratio: float


@dataclass(frozen=True)
class Case:
    gearset: dict
    sun_material: Mat
    speed_sweep_rad_per_s: tuple
    n_planets: int = 3
    quick: bool = False
    note: str | None = None
    materials: tuple = field(default=())


def make_case():
    return Case(gearset={"module_m": 0.002, "z_sun": 20, "name": 'ref "A"'},
                sun_material=Mat("20CrMnTi", 2.06e11, 0.3),
                speed_sweep_rad_per_s=(104.71975511965977, 1e-06, 2094.3951023931954),
                materials=(Mat("a", 1.0, 0.25),))


def test_versions_cover_the_stack():
    v = software_versions()
    for k in ("python", "numpy", "scipy", "skfem", "gmsh", "meshio", "numba", "planetherm",
              "platform"):
        assert k in v
    assert v["python"] == ".".join(map(str, sys.version_info[:3]))
    assert v["numpy"] and v["skfem"] and v["planetherm"] == "0.1.0"


def test_versions_do_not_import_heavy_packages():
    code = ("import sys; from planetherm.validation.provenance import software_versions; "
            "software_versions(); print(any(m in sys.modules for m in ('gmsh', 'numba', 'matplotlib')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_to_toml_round_trips_exactly():
    c = make_case()
    text = to_toml(c)
    back = tomllib.loads(text)
    assert back["gearset"] == {"module_m": 0.002, "z_sun": 20, "name": 'ref "A"'}
    assert back["sun_material"] == {"name": "20CrMnTi", "youngs_modulus_pa": 2.06e11,
                                    "poisson_ratio": 0.3}
    assert tuple(back["speed_sweep_rad_per_s"]) == c.speed_sweep_rad_per_s  # floats exact
    assert back["n_planets"] == 3 and back["quick"] is False and "note" not in back
    assert back["materials"] == [{"name": "a", "youngs_modulus_pa": 1.0, "poisson_ratio": 0.25}]
    with pytest.raises(InputError):
        to_toml({"f": object()})


def test_collect_and_write(tmp_path):
    case_file = tmp_path / "my_case.toml"
    case_file.write_text("# my case\n[gearset]\nmodule_m = 0.002\n")
    prov = collect(case_path=case_file, extra={"profile": "quick"})
    paths = prov.write(tmp_path / "run")
    meta = json.loads(paths["versions"].read_text())
    assert meta["versions"]["numpy"] and meta["extra"] == {"profile": "quick"}
    assert meta["timestamp_utc"].endswith("Z") and meta["case_source"] == str(case_file.resolve())
    assert paths["case_source"].read_text() == case_file.read_text()  # verbatim, comments kept
    from planetherm.case import load_case

    assert load_case(paths["case"]) == load_case(case_file)  # the case as used, by the one writer
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["case.toml", "case_source.toml",
                                                                     "versions.json"]
    prov2 = collect(case=make_case())
    assert tomllib.loads(prov2.case_toml)["n_planets"] == 3
    with pytest.raises(InputError):
        collect(case_path=tmp_path / "missing.toml")
    with pytest.raises(ValueError):
        collect(extra={"x": float("nan")})


class _Dist:
    def __init__(self, direct_url):
        self.direct_url = direct_url

    def read_text(self, name):
        return self.direct_url if name == "direct_url.json" else None


@pytest.mark.parametrize("direct_url, git, expect", [
    # PEP 610 VCS install, no source tree: the commit pip recorded
    ('{"url": "https://example.org/planetherm.git", "vcs_info": {"vcs": "git", "commit_id": "0123abc"}}',
     None, ("0123abc", "https://example.org/planetherm.git")),
    # a source tree wins over what pip recorded
    ('{"url": "https://example.org/planetherm.git", "vcs_info": {"vcs": "git", "commit_id": "0123abc"}}',
     "fedcba9+dirty", ("fedcba9+dirty", "https://example.org/planetherm.git")),
    # a local (editable) install: a URL, no commit
    ('{"url": "file:///src/planetherm", "dir_info": {"editable": true}}', None,
     (None, "file:///src/planetherm")),
    ("not json", None, (None, None)),       # a damaged record is ignored, not an error
    (None, "fedcba9", ("fedcba9", None)),   # no record at all
])
def test_planetherm_source_reads_pips_direct_url_record(monkeypatch, direct_url, git, expect):
    from planetherm.validation import provenance

    monkeypatch.setattr(provenance, "git_commit", lambda: git)
    monkeypatch.setattr(provenance.metadata, "distribution", lambda name: _Dist(direct_url))
    src = provenance.planetherm_source()
    assert (src["planetherm_git"], src["planetherm_installed_from"]) == expect


def test_to_toml_writes_paths_enums_and_numpy_as_plain_values():
    import enum
    from pathlib import PurePosixPath

    import numpy as np

    class Mount(enum.Enum):
        CLAMPED = "clamped"

    back = tomllib.loads(to_toml({"case": PurePosixPath("cases/a.toml"), "mount": Mount.CLAMPED,
                                  "n": np.int64(3), "x_m": np.array([0.5, 0.25])}))
    assert back == {"case": "cases/a.toml", "mount": "clamped", "n": 3, "x_m": [0.5, 0.25]}
    with pytest.raises(InputError, match="case"):
        to_toml(3.0)      # not a table
