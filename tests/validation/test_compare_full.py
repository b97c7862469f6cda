"""validation/compare.py::run_compare(full=True): the whole-gear run is made with sector=False on
whole-gear meshes, and the report's 'Sector model against the whole gears' section states the
largest relative difference. The chain is replaced by constructed results that differ in exactly
one figure by a known amount, so the number the report must print is known by hand."""
import re

import pytest

import planetherm
from planetherm.validation import compare

from fake_chain_results import make_point

DELTA = 0.004  # the whole gear's sun pitch temperature is 1.004 x the sector's


@pytest.fixture()
def stubbed(monkeypatch):
    calls = {"points": [], "meshes": []}

    def thermal_point(case, op, settings, cache, meshes_fn):
        meshes_fn()
        calls["points"].append(settings)
        if settings.sector:
            return make_point(2.0)
        return make_point(2.0, overrides={("sun", "pitch_temperature_k"): 2.0 * (1.0 + DELTA)})

    def build_meshes(gearset, size_factor, sector=False):
        calls["meshes"].append((size_factor, sector))
        return {}

    def deformation_comparison(panels, outdir, stem):
        # the figure is not what is tested here: a minimal valid PNG and SVG beside it
        png = outdir / f"{stem}.png"
        png.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 8)
        png.with_suffix(".svg").write_text("<svg/>")
        calls["panels"] = [p["title"] for p in panels]
        return png

    monkeypatch.setattr(compare, "thermal_point", thermal_point)
    monkeypatch.setattr(compare.figures, "deformation_comparison", deformation_comparison)
    monkeypatch.setattr(compare, "build_meshes", build_meshes)
    return calls


def test_full_compare_reports_the_sector_against_whole_gear_difference(stubbed, tmp_path):
    case = planetherm.load_case()
    html = compare.run_compare(case, tmp_path, size_factor=3.5, full=True, with_3d=False).read_text()
    # first the sector run, then the whole gears on whole-gear meshes of the same size factor
    assert [(s.size_factor, s.sector) for s in stubbed["points"]] == [(3.5, True), (3.5, False)]
    assert stubbed["meshes"] == [(3.5, True), (3.5, False)]
    assert "Sector model against the whole gears" in html
    assert stubbed["panels"] == list(compare.FLANK_TITLES.values())  # the sector result's flanks
    # sector_rows: |a - b| / |b| with a = 2, b = 2 (1 + DELTA) -> DELTA / (1 + DELTA) = 3.98406e-3
    m = re.search(r"Largest relative difference: ([0-9.e+-]+)\.", html)
    assert m and m.group(1) == f"{DELTA / (1 + DELTA):.2e}" == "3.98e-03"
    # the table row of that figure (fmt {:.6g}): sector 2, whole 2.008, difference 0.00398406
    row = re.search(r"<tr><td>sun pitch_temperature_k</td>(.*?)</tr>", html).group(1)
    assert re.findall(r'class="num">([^<]+)<', row) == ["2", "2.008", "0.00398406"]
    # every other figure agrees exactly
    other = re.search(r"<tr><td>planet pitch_temperature_k</td>(.*?)</tr>", html).group(1)
    assert re.findall(r'class="num">([^<]+)<', other)[-1] == "0"


def test_without_full_there_is_no_whole_gear_run(stubbed, tmp_path):
    case = planetherm.load_case()
    html = compare.run_compare(case, tmp_path, size_factor=3.5, full=False, with_3d=False).read_text()
    assert [s.sector for s in stubbed["points"]] == [True]
    assert "Sector model against the whole gears" not in html
