"""Values of the validation layer's post-processing, by hand on small made-up inputs: the compare
tables and panels, the mesh study's cell size, element counts and two-grid GCI, the trend fits
and tests of the claims, the regime runs and chaotic intervals, and the pure helpers of the
thermal chain (flank samples, radial profile, tooth axis, area mean, facet-mean flux, circle
temperatures). No FE solve and no gmsh: meshes are skfem.MeshTri or plain arrays built here.
Every reference value is worked out in a comment from the definition it checks (SI units).
"""
import math
from types import SimpleNamespace

import numpy as np
import pytest
from skfem import MeshTri

import planetherm
from planetherm.errors import InputError
from planetherm.validation import compare
from planetherm.validation import meshstudy as ms
from planetherm.validation import regimes as rg
from planetherm.validation import thermal_chain as tc
from planetherm.validation import trends as tr
from planetherm.validation.thermal_chain import ChainSettings

from fake_chain_results import make_point

UM = 1e-6


@pytest.fixture(scope="module")
def case():
    return planetherm.load_case()


def _png(outdir, stem):
    """A minimal valid PNG with an SVG beside it (the figures are not what is tested here)."""
    png = outdir / f"{stem}.png"
    png.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 8)
    png.with_suffix(".svg").write_text("<svg/>")
    return png


# ---------------------------------------------------------------------------------------------
# compare.py
# ---------------------------------------------------------------------------------------------

# root → tip samples (µm) of every loaded flank; radii in m, root first. The ring's root is its
# largest radius (its teeth point inward).
FLANKS = {
    ("sun", "drive_flank"): dict(r=[0.030, 0.031, 0.032, 0.033], fe=[1.0, 2.0, 3.0, 4.0],
                                 an=[1.5, 2.5, 3.0, 4.5]),
    # FE steps back by 1 nm (within 1e-3 of max |FE| = 5 µm: still "rises"); analytic equal to FE
    # at one point and below it at one
    ("planet", "drive_flank"): dict(r=[0.040, 0.041, 0.042, 0.043], fe=[2.0, 3.0, 2.999, 5.0],
                                    an=[2.5, 3.0, 3.499, 4.9]),
    # FE steps back by 0.1 µm (> 1e-3 · 3 µm): does not rise
    ("planet", "coast_flank"): dict(r=[0.044, 0.045, 0.046, 0.047], fe=[1.0, 2.0, 1.9, 3.0],
                                    an=[1.0, 2.2, 2.3, 3.6]),
    ("ring", "drive_flank"): dict(r=[0.0885, 0.0880, 0.0875, 0.0870], fe=[-8.0, -6.0, -5.0, -4.0],
                                  an=[-7.0, -6.5, -4.0, -3.0], held=[-8.5, -6.0, -5.5, -4.0]),
}
SHUFFLE = [2, 0, 3, 1]  # the result stores the samples in this order of the root → tip list


def _deformation_result():
    gears = {}
    for (g, name), d in FLANKS.items():
        def mixed(v):
            return np.asarray(v, dtype=float)[SHUFFLE]
        fl = SimpleNamespace(radius_m=mixed(d["r"]), fe_normal_displacement_m=mixed(d["fe"]) * UM,
                             analytic_normal_displacement_m=mixed(d["an"]) * UM,
                             analytic_held_normal_displacement_m=mixed(d["held"]) * UM if "held" in d else None)
        gears.setdefault(g, SimpleNamespace(loaded_flanks={})).loaded_flanks[name] = fl
    return SimpleNamespace(gears=gears)


def test_deformation_rows_every_row_and_column_by_hand():
    rows = compare.deformation_rows(_deformation_result())
    assert [r[0] for r in rows] == ["sun (planet side)", "planet, sun-side flank", "planet, ring-side flank",
                                    "ring (analytic: the study's free ring)", "ring (analytic: held by the housing)"]
    # per row: FE largest, analytic largest (signed, largest |.|), max and mean |an − fe| (µm), the
    # same in % of max |FE|; "both rise" (steps ≥ −1e-3 max|FE|); "analytic ≥ FE" (share of points)
    want = [
        # sun: diff 0.5, 0.5, 0, 0.5 -> max 0.5, mean 0.375; / 4 µm -> 12.5 %, 9.375 %
        [4.0, 4.5, 0.5, 0.375, 12.5, 9.375, "yes", "yes"],
        # planet drive: diff 0.5, 0, 0.5, −0.1 -> max 0.5, mean 0.275; / 5 µm -> 10 %, 5.5 %; 3 of 4 ≥ 0
        [5.0, 4.9, 0.5, 0.275, 10.0, 5.5, "yes", "no (75 % of points)"],
        # planet coast: diff 0, 0.2, 0.4, 0.6 -> max 0.6, mean 0.3; / 3 µm -> 20 %, 10 %
        [3.0, 3.6, 0.6, 0.3, 20.0, 10.0, "no", "yes"],
        # ring free: diff 1, −0.5, 1, 1 -> max 1, mean 0.875; / 8 µm -> 12.5 %, 10.9375 %; 3 of 4 ≥ 0
        [-8.0, -7.0, 1.0, 0.875, 12.5, 10.9375, "yes", "no (75 % of points)"],
        # ring held: diff −0.5, 0, −0.5, 0 -> max 0.5, mean 0.25; / 8 µm -> 6.25 %, 3.125 %; 2 of 4
        [-8.0, -8.5, 0.5, 0.25, 6.25, 3.125, "–", "no (50 % of points)"],
    ]
    for row, w in zip(rows, want):
        assert row[1:7] == pytest.approx(w[:6], rel=1e-9, abs=0), row[0]
        assert row[7:] == w[6:], row[0]


def test_deformation_panels_run_from_the_root_by_hand():
    panels = compare.deformation_panels(_deformation_result())
    assert [p["title"] for p in panels] == ["sun (planet side)", "planet, sun-side flank",
                                            "planet, ring-side flank", "ring (analytic: the study's free ring)"]
    for p, d in zip(panels, FLANKS.values()):
        # x = |r − r_root| along the radius (m): 1 mm steps on sun and planet, 0.5 mm on the ring
        step = 0.5e-3 if d["r"][0] > 0.08 else 1e-3
        np.testing.assert_allclose(p["x"], step * np.arange(4), rtol=0, atol=1e-15)
        np.testing.assert_allclose(p["fe"], np.array(d["fe"]) * UM, rtol=1e-15)
        np.testing.assert_allclose(p["analytic"], np.array(d["an"]) * UM, rtol=1e-15)
        assert p["xlabel"] == "radial distance from the start of the involute (mm)"


SECTOR_KEY_NAMES = (
    [f"{g} {f}" for f in ("pitch_temperature_k", "max_temperature_k", "flank_mean_temperature_k")
     for g in ("sun", "planet", "ring")]
    + ["sun bore_temperature_k", "planet bore_temperature_k", "ring outer_temperature_k"]
    + [f"{g} {f}" for f in ("tip_radial_displacement_m", "von_mises_max_pa", "heat_in_w_per_m")
       for g in ("sun", "planet", "ring")]
    + [k for m in ("sun_planet", "planet_ring")
       for k in (f"max |{m} backlash_change_m|", f"{m} stiffness_coupled_n_per_m",
                 f"max |{m} contact_temperature_k|", f"max |{m} thermal_displacement_m|")])


def test_sector_rows_every_row_by_hand():
    """sector_rows: scalars (sector, whole, |a − b|/|b|); per-position arrays (largest signed
    magnitude of each, max|a − b| / max|b|). make_point sets every scalar to 1 and every array to
    1 … 2 (largest 2) in both results; the overridden figures differ as stated."""
    zeros = np.zeros(7)
    sector = make_point(1.0, overrides={("sun", "pitch_temperature_k"): 400.0,
                                        ("ring", "tip_radial_displacement_m"): 1.8e-5,
                                        ("sun_planet", "backlash_change_m"): np.array([1.0, -3.0, 2.0, 0, 0, 0, 0]) * UM,
                                        ("planet_ring", "thermal_displacement_m"): zeros,
                                        ("planet_ring", "stiffness_coupled_n_per_m"): 0.0})
    whole = make_point(1.0, overrides={("sun", "pitch_temperature_k"): 380.0,
                                       ("ring", "tip_radial_displacement_m"): 2.0e-5,
                                       ("sun_planet", "backlash_change_m"): np.array([1.5, -2.0, 2.0, 0, 0, 0, 0]) * UM,
                                       ("planet_ring", "thermal_displacement_m"): zeros,
                                       ("planet_ring", "stiffness_coupled_n_per_m"): 0.0})
    want = {k: [2.0, 2.0, 0.0] if k.startswith("max |") else [1.0, 1.0, 0.0] for k in SECTOR_KEY_NAMES}
    want["sun pitch_temperature_k"] = [400.0, 380.0, 20.0 / 380.0]
    want["ring tip_radial_displacement_m"] = [1.8e-5, 2.0e-5, 0.1]          # 0.2/2
    # largest |.|: −3 µm and −2 µm; max |a − b| = 1 µm (at −3 vs −2) over max |b| = 2 µm
    want["max |sun_planet backlash_change_m|"] = [-3.0 * UM, -2.0 * UM, 0.5]
    want["max |planet_ring thermal_displacement_m|"] = [0.0, 0.0, 0.0]        # 0 / (guard 1e-300)
    want["planet_ring stiffness_coupled_n_per_m"] = [0.0, 0.0, 0.0]
    rows = compare.sector_rows(sector, whole)
    assert [r[0] for r in rows] == SECTOR_KEY_NAMES
    for r in rows:
        assert r[1:] == pytest.approx(want[r[0]], rel=1e-12, abs=0), r[0]


def test_model_rows_without_a_3d_time_and_temperatures_at_the_oil():
    """model_rows: no 3D solve time (a plane result) reads NaN; MODEL_TITLES names the ring
    "ring"; model_temperature_rows: a 3D temperature equal to the oil inlet has no rise to
    divide by, NaN; each gear's rows carry its own temperatures."""
    def result(scale, seconds, temps):
        gears = {}
        for i, (g, name) in enumerate(compare._flanks()):
            fe = scale * np.array([1.0, -(i + 2.0), 0.5]) * UM
            fl = SimpleNamespace(fe_normal_displacement_m=fe, fe_mid_plane_normal_displacement_m=2 * fe)
            gr = gears.setdefault(g, SimpleNamespace(loaded_flanks={}, fe3d_seconds=seconds,
                                                     circle_temperature_k=lambda w, g=g: temps[g][w]))
            gr.loaded_flanks[name] = fl
        return SimpleNamespace(gears=gears)

    t_oil = 343.15
    plane_t = {g: {"flank_mean": 350.0 + k, "pitch": 345.0 + k, "max": 360.0 + k}
               for k, g in enumerate(("sun", "planet", "ring"))}
    solid_t = {g: {"flank_mean": 353.15 + k, "pitch": t_oil, "max": 363.15 + k}
               for k, g in enumerate(("sun", "planet", "ring"))}
    stress, strain, solid = result(1.0, None, plane_t), result(1.5, None, plane_t), result(2.0, None, solid_t)
    rows = compare.model_rows(stress, strain, solid)
    assert [r[0] for r in rows] == ["sun (planet side)", "planet, sun-side flank", "planet, ring-side flank", "ring"]
    for i, r in enumerate(rows):
        big = i + 2.0   # largest |.| of flank i: −(i + 2) µm times the model's scale
        # errors: 100 max|plane − 3D| / max|3D|: stress (2 − 1)/2 = 50 %, strain (2 − 1.5)/2 = 25 %
        assert r[1:7] == pytest.approx([-big, -1.5 * big, -2 * big, -4 * big, 50.0, 25.0], rel=1e-12)
        assert math.isnan(r[7])
    rows = compare.model_temperature_rows(stress, solid, t_oil)
    for k, g in enumerate(("sun", "planet", "ring")):
        flank, pitch, peak = rows[3 * k:3 * k + 3]
        # 100 (T_plane − T_3D)/(T_3D − T_oil): flanks (350 − 353.15)/10 -> −31.5 %, max (360 − 363.15)/20
        assert flank[:2] == [g, "loaded flanks"] and flank[2:] == pytest.approx(
            [76.85 + k, 80.0 + k, -315.0 / (10.0 + k)], rel=1e-9)
        assert peak[:2] == [g, "largest anywhere"] and peak[2:] == pytest.approx(
            [86.85 + k, 90.0 + k, -315.0 / (20.0 + k)], rel=1e-9)
        assert pitch[:2] == [g, "pitch circle"] and pitch[2:4] == pytest.approx([71.85 + k, 70.0], rel=1e-9)
        assert math.isnan(pitch[4])


def _three_models():
    mid = {(f"{g}.{name}", "fe_mid_plane_normal_displacement_m"): np.linspace(1.0, 2.0, 6) * UM
           for g, name in compare._flanks()}
    secs = {(g, "fe3d_seconds"): 1.5 for g in ("sun", "planet", "ring")}
    return make_point(1.0), make_point(1.1), make_point(1.05, overrides={**mid, **secs})


def test_run_compare_3d_part_uses_the_documented_defaults(case, tmp_path, monkeypatch):
    """run_compare: the plane-vs-3D part runs on size factor max(size_factor, 2) unless
    size_factor_3d is given, with 6 layers and the ring clamped by default (its docstring), and
    states them in the report; without ``full`` there is one (sector) chain run of size factor 1."""
    calls, points = [], []

    def fake_models(case_, op, sf, layers, mounting, cache, sector=True):
        calls.append((sf, layers, mounting))
        return _three_models()

    def fake_point(case_, op, settings, cache, meshes_fn):
        points.append((settings.size_factor, settings.sector))
        return make_point(1.0)

    monkeypatch.setattr(compare, "model_results", fake_models)
    monkeypatch.setattr(compare, "thermal_point", fake_point)
    monkeypatch.setattr(compare, "build_meshes", lambda *a, **k: {})
    monkeypatch.setattr(compare.figures, "deformation_comparison", lambda panels, outdir, stem: _png(outdir, stem))

    html = compare.run_compare(case, tmp_path / "a").read_text()
    assert points == [(1.0, True)]
    assert calls == [(2.0, 6, "clamped")]
    # face width 30 mm in the reference case file (core/data/reference.toml: face_width_mm = 30)
    assert ("of size factor 2; 3D: the plane sector extruded into 6 layers over the 30 mm face width, "
            "graded toward the end faces; ring outer wall clamped in all three directions (fixed support).") in html
    html = compare.run_compare(case, tmp_path / "b", size_factor=3.5, layers=4, ring_mounting="radial").read_text()
    assert calls[-1] == (3.5, 4, "radial")
    assert "of size factor 3.5; 3D: the plane sector extruded into 4 layers" in html
    assert "ring outer wall held radially only (axial and circumferential motion free)." in html
    compare.run_compare(case, tmp_path / "c", size_factor=3.5, size_factor_3d=2.5)
    assert calls[-1] == (2.5, 6, "clamped")
    compare.run_compare(case, tmp_path / "d", with_3d=False)
    assert len(calls) == 3


def test_model_results_solve_three_models_on_one_set_of_sector_meshes(case, monkeypatch):
    """model_results: plane stress and 3D through thermal_point, plane strain through the cache
    with PlaneStrainFE, all on one set of meshes built once, sectors by default."""
    from planetherm.validation.model3d import PlaneStrainFE

    built, seen, strain = [], [], []
    meshes = {"sun": "m"}

    def fake_build(gearset, sf, sector=False):
        built.append((sf, sector))
        return dict(meshes)

    def fake_point(case_, op, settings, cache, meshes_fn):
        seen.append((settings, meshes_fn()))
        return make_point(1.0)

    def fake_chain(case_, op, m, settings, fe=None):
        strain.append((m, settings, type(fe)))
        return make_point(2.0)

    class FakeCache:
        def get_or_compute(self, name, inputs, fn, version=None):
            strain.append(name)
            return fn()     # the flat form the strain chain's lambda makes

    monkeypatch.setattr(compare, "build_meshes", fake_build)
    monkeypatch.setattr(compare, "thermal_point", fake_point)
    monkeypatch.setattr(compare, "thermal_chain", fake_chain)
    out = compare.model_results(case, case.operating_point, 2.5, 3, "radial", FakeCache())
    assert built == [(2.5, True)]
    assert [s for s, _ in seen] == [ChainSettings(size_factor=2.5, sector=True),
                                    ChainSettings(size_factor=2.5, model="3d", layers=3, ring_mounting="radial",
                                                  sector=True)]
    assert [m for _, m in seen] == [meshes, meshes]
    assert strain == ["thermal_chain_plane_strain", (meshes, ChainSettings(size_factor=2.5, sector=True), PlaneStrainFE)]
    assert out[1].gears["sun"].pitch_temperature_k == 2.0       # the strain model's result, through the cache
    compare.model_results(case, case.operating_point, 4.0, 2, "clamped", FakeCache(), sector=False)
    assert built[-1] == (4.0, False)


# ---------------------------------------------------------------------------------------------
# meshstudy.py (meshes: n × n, 2n × n and 3n × n squares of a 10 mm square, n = round(4/f))
# ---------------------------------------------------------------------------------------------

Z = {"sun": 24, "planet": 36, "ring": 96}     # teeth of the reference case (core/data/reference.toml)
SIDE = 0.01


def _n(f):
    return int(round(4.0 / f))


def _fake_meshes(gearset, f, sector=False):
    n = _n(f)
    y = np.linspace(0.0, SIDE, n + 1)
    return {g: MeshTri.init_tensor(np.linspace(0.0, SIDE, k * n + 1), y)
            for g, k in (("sun", 1), ("planet", 2), ("ring", 3))}


def _h_by_hand(n, copies=True):
    # Celik eq. 1 in 2-D: √(Σ z A / Σ z N); each gear A = 1e-4 m², N = 2 k n² triangles (k = 1, 2, 3)
    w = Z if copies else {g: 1 for g in Z}
    area = SIDE ** 2 * sum(w.values())
    cells = n * n * (2 * w["sun"] + 4 * w["planet"] + 6 * w["ring"])
    return math.sqrt(area / cells), cells


def test_representative_size_by_hand():
    unit = MeshTri.init_tensor(np.array([0.0, 1.0]), np.array([0.0, 1.0]))      # 1 m², 2 triangles
    long = MeshTri.init_tensor(np.array([0.0, 2.0]), np.array([0.0, 1.0]))      # 2 m², 2 triangles
    m = {"a": unit, "b": long}
    assert ms.representative_size_m(m) == pytest.approx(math.sqrt(3 / 4), rel=1e-12)           # (1 + 2)/(2 + 2)
    assert ms.representative_size_m(m, {"a": 3}) == pytest.approx(math.sqrt(5 / 8), rel=1e-12)  # (3 + 2)/(6 + 2)
    assert ms.representative_size_m(m, {"b": 5}) == pytest.approx(math.sqrt(11 / 12), rel=1e-12)  # (1 + 10)/(2 + 10)


def test_meshstudy_sizes_element_counts_and_mesh_table_by_hand(case, tmp_path, monkeypatch):
    """run_meshstudy on tiny stand-in meshes: size factors sorted coarse to fine, h by Celik eq. 1
    with a sector standing for z teeth, whole-gear-equivalent element counts Σ z N, and the
    "Meshes" table (size factor, h in mm, elements, the key outputs) as they are."""
    phi = lambda h, k: 100.0 * (k + 1) + 1e4 * h ** 2    # noqa: E731  a smooth output of order 2
    tables, settings = [], []
    monkeypatch.setattr(ms, "build_meshes", _fake_meshes)

    def fake_point(case_, op, st, cache, meshes_fn):
        settings.append(st)
        return {"h": _h_by_hand(_n(st.size_factor), copies=st.sector)[0]}

    monkeypatch.setattr(ms, "thermal_point", fake_point)
    monkeypatch.setattr(ms, "key_outputs", lambda res: {k: phi(res["h"], i) for i, k in enumerate(ms.KEY_OUTPUTS)})
    monkeypatch.setattr(ms.figures, "convergence_plot", lambda h, v, outdir, stem, extrapolated=None: _png(outdir, stem))
    real_table = ms.Report.table
    monkeypatch.setattr(ms.Report, "table", lambda self, headers, rows, *a, **k: (
        tables.append((headers, [list(r) for r in rows])), real_table(self, headers, rows, *a, **k))[1])

    ms.run_meshstudy(case, tmp_path, size_factors=(1.0, 2.0, 1.41))
    factors = [2.0, 1.41, 1.0]                  # n = 2, 3, 4
    hs, cells = zip(*(_h_by_hand(_n(f)) for f in factors))
    assert cells == (3072, 6912, 12288)         # 768 n²: 24·2 + 36·4 + 96·6 = 768
    assert [(s.size_factor, s.sector, s.order) for s in settings] == [(f, True, 1) for f in factors]
    with np.load(tmp_path / "meshstudy.npz") as d:
        np.testing.assert_array_equal(d["size_factor"], factors)
        np.testing.assert_allclose(d["h_m"], hs, rtol=1e-12)
        np.testing.assert_array_equal(d["elements"], cells)
        for i in range(4):
            np.testing.assert_allclose(d[f"phi_{i}"], [phi(h, i) for h in hs], rtol=1e-12)
    headers, rows = tables[0]
    assert headers == ["size factor", ("h", "mm"), "elements (sun + planet + ring)"] + list(ms.KEY_OUTPUTS)
    for row, f, h, n in zip(rows, factors, hs, cells):
        assert row[0] == f and row[2] == n
        assert row[1] == pytest.approx(h * 1e3, rel=1e-12)      # mm
        assert row[3:] == pytest.approx([phi(h, i) for i in range(4)], rel=1e-12)

    # whole gears (sector=False): no copies, 12 n² triangles, h = √(3e-4 / 12 n²)
    del settings[:]
    ms.run_meshstudy(case, tmp_path / "whole", size_factors=(2.0, 1.41, 1.0), sector=False)
    assert [s.sector for s in settings] == [False] * 3
    with np.load(tmp_path / "whole" / "meshstudy.npz") as d:
        np.testing.assert_array_equal(d["elements"], [48, 108, 192])
        np.testing.assert_allclose(d["h_m"], [_h_by_hand(n, copies=False)[0] for n in (2, 3, 4)], rtol=1e-12)


def test_mesh_resolution_two_grid_gci_uses_the_two_finest_meshes_and_counts_whole_gear_nodes(case, monkeypatch):
    """mesh_resolution: a figure that does not converge (coarse 1.0, medium 1.0005, fine 1.0015:
    the differences grow, Celik gives no order) gets Roache's two-grid GCI from the two finest
    meshes, 3 |φ1 − φ2| / |φ1| / (r21 − 1); the node counts are the finest meshes' times z."""
    from planetherm.validation.cache import Cache

    monkeypatch.setattr(ms, "build_meshes", _fake_meshes)
    monkeypatch.setattr(ms, "thermal_point", lambda c, op, st, cache, m: {"f": st.size_factor})
    values = {2.0: 1.0, math.sqrt(2.0): 1.0005, 1.0: 1.0015}   # size factors 2 sf, √2 sf, sf (sf = 1)
    monkeypatch.setattr(ms, "report_figures", lambda res, t_oil: {"growing": values[res["f"]]})
    out = ms.mesh_resolution(case, ChainSettings(size_factor=1.0), Cache(None))
    # n = round(4/f) = 2, 3, 4: h ∝ 1/n, so r21 = h2/h1 = 4/3
    assert out.size_factors == (2.0, math.sqrt(2.0), 1.0)
    assert out.how == {"growing": "two-grid"}
    assert out.gci["growing"] == pytest.approx(3 * 0.001 / 1.0015 / (4 / 3 - 1), rel=1e-9)
    # finest meshes n = 4: (n + 1)² = 25, (2n + 1)(n + 1) = 45 and (3n + 1)(n + 1) = 65 vertices
    assert out.nodes == {"sun": 25 * 24, "planet": 45 * 36, "ring": 65 * 96}
    whole = ms.mesh_resolution(case, ChainSettings(size_factor=1.0, sector=False), Cache(None))
    assert whole.nodes == {"sun": 25, "planet": 45, "ring": 65}


# ---------------------------------------------------------------------------------------------
# trends.py
# ---------------------------------------------------------------------------------------------

def test_line_and_log_fits_of_scattered_data_by_hand():
    # x = 0, 1, 2, 3; y = 1, 3, 2, 5: x̄ = 1.5, ȳ = 2.75, Sxx = 5, Sxy = 5.5 -> b = 1.1, a = 1.1;
    # residuals −0.1, 0.8, −1.3, 0.6 -> SS_res = 2.7; SS_tot = 8.75 -> R² = 1 − 2.7/8.75
    want = (1.1, 1.1, 1 - 2.7 / 8.75)
    assert tuple(tr.fit_linear([0.0, 1.0, 2.0, 3.0], [1.0, 3.0, 2.0, 5.0])) == pytest.approx(want, rel=1e-12)
    # the same points in ln x: x = 1, e, e², e³
    assert tuple(tr.fit_log(np.exp([0.0, 1.0, 2.0, 3.0]), [1.0, 3.0, 2.0, 5.0])) == pytest.approx(want, rel=1e-12)
    # two points are enough for a line: y = 2 x through (1, 2), (3, 6)
    assert tuple(tr.fit_linear([1.0, 3.0], [2.0, 6.0])) == pytest.approx((0.0, 2.0, 1.0), abs=1e-12)


def test_bad_trend_data_is_told_apart_from_too_little_data():
    # x <= 0 in a log fit is an input error, not "inconclusive" (InsufficientData), also at x = 0
    for x in ([0.0, 1.0, 2.0], [1.0, -2.0, 3.0]):
        with pytest.raises(InputError) as exc:
            tr.fit_log(x, [1.0, 2.0, 3.0])
        assert type(exc.value) is InputError
        assert exc.value.field == "x" and exc.value.allowed == "values > 0 for a logarithmic fit"
    with pytest.raises(tr.InsufficientData) as exc:
        tr.fit_linear([1.0], [2.0])
    assert exc.value.value == "1 point(s)" and exc.value.allowed == "at least 2 points"
    with pytest.raises(tr.InsufficientData) as exc:
        tr.secant_slopes([0.0, 1.0, 2.0, 3.0], [1.0, np.nan, 2.0, np.inf])
    assert exc.value.field == "y" and exc.value.value == "non-finite values at indices [1, 3]"
    with pytest.raises(InputError) as exc:
        tr.fit_linear([1.0, 2.0, 3.0], [1.0, 2.0])
    assert type(exc.value) is InputError and exc.value.value == "2 values"
    with pytest.raises(InputError) as exc:
        tr.fit_linear([[1.0, 2.0]], [[1.0, 2.0]])
    assert type(exc.value) is InputError and exc.value.value == "array of shape (1, 2)"


def test_secant_slopes_after_sorting_by_x():
    # sorted: x 0, 1, 2, 4; y 0, 3, 4, 5 -> slopes 3/1, 1/1, 1/2
    np.testing.assert_allclose(tr.secant_slopes([2.0, 0.0, 1.0, 4.0], [4.0, 0.0, 3.0, 5.0]), [3.0, 1.0, 0.5],
                               rtol=1e-15)


def test_monotone_and_decreasing_slope_at_the_edges_of_their_tolerance():
    assert not tr.is_monotone([1.0, 2.0, 1.5])                       # default: no step back allowed
    assert not tr.is_monotone([0.0, 0.5, 1.0], strict=True, tol=0.5)  # steps of 0.5 are not > 0.5
    assert tr.is_monotone([0.0, 0.5, 1.0], strict=True, tol=0.25)
    assert tr.is_monotone([3.0, 2.0, 2.25, 1.0], increasing=False, tol=0.25)   # a step back of 0.25 = tol
    assert not tr.is_monotone([3.0, 2.0, 2.25, 1.0], increasing=False, tol=0.125)
    # slopes 1, 1.5: the slope rises by 0.5 (exact in binary)
    x, y = [0.0, 1.0, 2.0], [0.0, 1.0, 2.5]
    assert not tr.decreasing_slope(x, y) and not tr.decreasing_slope(x, y, strict=False)
    assert tr.decreasing_slope(x, y, strict=False, tol=0.5)
    assert not tr.decreasing_slope(x, y, strict=False, tol=0.25)
    # slopes 2, 1, 0.5: strictly falling
    assert tr.decreasing_slope([0.0, 1.0, 2.0, 4.0], [0.0, 2.0, 3.0, 4.0])


def test_ordering_margin_and_pointwise_greater_by_hand():
    # margins: 10 − 5 = 5, 5; 5 − 4.5 = 0.5, 5 − 4 = 1 -> the least is 0.5
    assert tr.ordered([10.0, 10.0], [5.0, 5.0], [4.5, 4.0]) == (True, 0.5)
    assert tr.ordered([2.0, 3.0], [1.0, 2.0], tol=1.0) == (False, 1.0)      # margin must exceed tol
    assert tr.ordered([2.0, 3.0], [1.0, 2.0], tol=0.75) == (True, 1.0)
    assert tr.ordered([1.0, 3.0], [2.0, 1.0]) == (False, -1.0)
    assert tr.pointwise_greater([2.0, 3.0], [1.5, 2.0]) == (True, 0.5)
    assert tr.pointwise_greater([2.0, 3.0], [1.5, 2.0], tol=0.5) == (False, 0.5)
    with pytest.raises(InputError) as exc:
        tr.ordered([1.0, 2.0], [1.0, 2.0, 3.0], [1.0, 2.0, 3.0])
    assert exc.value.field == "series[1]" and exc.value.value == "3 values"
    with pytest.raises(InputError) as exc:
        tr.ordered([3.0, 4.0], [2.0, 3.0], [1.0])
    assert exc.value.field == "series[2]" and exc.value.allowed == "2 values"


def test_maximum_position_and_its_fraction_of_the_range():
    # peak at s = 3 on s ∈ [2, 6]: fraction (3 − 2)/(6 − 2)
    assert tr.maximum_position([2.0, 3.0, 4.0, 6.0], [1.0, 5.0, 2.0, 0.0]) == (3.0, 0.25)
    assert tr.maximum_position([6.0, 2.0, 4.0], [0.0, 1.0, 5.0]) == (4.0, 0.5)     # any order of s
    assert tr.maximum_position([2.0], [1.0]) == (2.0, 0.0)                         # no range: 0


# ---------------------------------------------------------------------------------------------
# regimes.py
# ---------------------------------------------------------------------------------------------

def test_regime_complexity_values():
    # period n -> n (1 when unstated), QP -> 1e3, chaos -> 1e6 (regime_complexity docstring)
    got = [rg.regime_complexity(v) for v in ("P3", "2T", "periodic", "period", "QP", "quasi periodic", "C", "chaos")]
    assert got == [3.0, 2.0, 1.0, 1.0, 1000.0, 1000.0, 1e6, 1e6]


def test_regime_runs_keep_unknown_labels_and_name_an_unstated_period_p():
    iv = rg.regime_intervals([0.5, 0.1, 0.3, 0.2, 0.4, 0.6], ["C", "periodic", "P1", "P", "transient", "chaotic"])
    assert iv == [("P", 0.1, 0.2), ("P1", 0.3, 0.3), ("transient", 0.4, 0.4), ("C", 0.5, 0.6)]
    assert rg.regime_intervals([2.0], ["3t"]) == [("P3", 2.0, 2.0)]
    assert [rg.regime_period(v) for v in ("P", "periodic", "p12", "12T", "QP")] == [None, None, 12, 12, None]


def test_chaotic_interval_on_an_uneven_grid_by_hand():
    # sorted x = 0, 1, 3, 6, 10: cell edges 0, 0.5, 2, 4.5, 8, 10 -> widths 0.5, 1.5, 2.5, 3.5, 2
    x = [6.0, 0.0, 10.0, 3.0, 1.0]
    lle = [0.2, 0.1, 0.3, -0.1, 0.0]          # sorted: 0.1, 0.0, −0.1, 0.2, 0.3
    # default threshold 0 (LLE = 0 at x = 1 is not chaos): x = 0, 6, 10 -> 0.5 + 3.5 + 2
    assert rg.chaotic_interval(x, lle) == (6.0, 0.0, 10.0, 3)
    assert rg.chaotic_interval(x, lle, threshold=0.15) == (5.5, 6.0, 10.0, 2)    # 3.5 + 2
    assert rg.chaotic_interval(x, lle, threshold=-0.05) == (7.5, 0.0, 10.0, 4)   # 0.5 + 1.5 + 3.5 + 2


def test_impact_states_of_every_spelling():
    got = [rg.impact_state(v) for v in (" Grazing", 2, "one-sided", "none", "Double Sided", 1, "NI")]
    assert got == ["tangential", "double-sided", "single-sided", "no impact", "double-sided", "single-sided",
                   "no impact"]


# ---------------------------------------------------------------------------------------------
# thermal_chain.py helpers
# ---------------------------------------------------------------------------------------------

def test_flank_samples_midpoints_outward_normals_and_radius_order():
    """flank_samples on the square [1, 2] × [0, 1] m (2 × 2 cells): a boundary of two left, two top
    and one bottom facet, listed out of radius order. Midpoints and outward unit normals by
    hand, sorted by the midpoint radius (r² = 1.0625, 1.5625, 2.5625, 3.0625, 4.0625)."""
    m = MeshTri.init_tensor(np.linspace(1.0, 2.0, 3), np.linspace(0.0, 1.0, 3))
    left = m.with_boundaries({"b": lambda x: np.isclose(x[0], 1.0)}).boundaries["b"]
    top = m.with_boundaries({"b": lambda x: np.isclose(x[1], 1.0)}).boundaries["b"]
    bottom = m.with_boundaries({"b": lambda x: np.isclose(x[1], 0.0)}).boundaries["b"]
    facets = np.array([top[1], bottom[1], left[0], top[0], left[1]])   # radius ranks 5, 4, 1, 3, 2
    mesh = SimpleNamespace(p=m.p, t=m.t, facets=m.facets, f2t=m.f2t, boundaries={"flank": facets})
    mid, n, r = tc.flank_samples(mesh, "flank")
    np.testing.assert_allclose(mid, [[1.0, 1.0, 1.25, 1.75, 1.75], [0.25, 0.75, 1.0, 0.0, 1.0]], rtol=1e-15)
    np.testing.assert_allclose(n, [[-1.0, -1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0, 1.0]], atol=1e-15)
    np.testing.assert_allclose(r, np.sqrt([1.0625, 1.5625, 2.5625, 3.0625, 4.0625]), rtol=1e-15)


def test_flank_samples_oblique_facet_of_a_non_convex_body():
    """A body of two separate triangles, (1, 0) (2, 0) (1, 1) and (3, 1) (4, 1) (3, 2) m, the second
    beyond the first one's hypotenuse (as a neighbouring tooth lies beyond a flank): the normal of
    the hypotenuse (2, 0)–(1, 1) is (1, 1)/√2, outward from its own triangle; the left and bottom
    edges give (−1, 0) and (0, −1). Radii² of the midpoints: 1.25, 2.25, 2.5."""
    m = MeshTri(np.array([[1.0, 2.0, 1.0, 3.0, 4.0, 3.0], [0.0, 0.0, 1.0, 1.0, 1.0, 2.0]]),
                np.array([[0, 3], [1, 4], [2, 5]]))
    pairs = {tuple(sorted(f)): i for i, f in enumerate(m.facets.T.tolist())}
    facets = np.array([pairs[(1, 2)], pairs[(0, 1)], pairs[(0, 2)]])
    mesh = SimpleNamespace(p=m.p, t=m.t, facets=m.facets, f2t=m.f2t, boundaries={"flank": facets})
    mid, n, r = tc.flank_samples(mesh, "flank")
    np.testing.assert_allclose(mid, [[1.0, 1.5, 1.5], [0.5, 0.0, 0.5]], rtol=1e-15)
    s = math.sqrt(0.5)
    np.testing.assert_allclose(n, [[-1.0, 0.0, s], [0.0, -1.0, s]], rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(r, np.sqrt([1.25, 2.25, 2.5]), rtol=1e-15)


def test_radial_profile_bins_by_hand_with_an_empty_bin_and_a_sector_cut():
    """radial_profile with 5 bins on r = 1 … 6 m (edges 1, 2, 3, 4, 5, 6): bin means of radius
    and value; the empty bin left out; a one-node bin kept; the nodes of the ``cut_end`` facet
    (copies of ``cut_start``'s) left out; a node on an edge in the bin above it, r_max in the
    last bin; r = 2 − 1e-13 (round-off of a rotated copy) counted at r = 2 (radii to 1 pm)."""
    nodes = [((1.0, 0.0), 10.0), ((0.0, 1.6), 20.0),                  # bin 1..2
             ((2.0 - 1e-13, 0.0), 30.0), ((0.0, 2.0), 34.0),          # bin 2..3
             ((3.5, 0.0), 1000.0), ((0.0, 3.2), 2000.0),              # cut_end nodes (would be bin 3..4)
             ((4.5, 0.0), 45.0),                                      # bin 4..5, alone
             ((0.0, 5.0), 40.0), ((6.0, 0.0), 60.0)]                  # bin 5..6 (5 on the edge, 6 the max)
    p = np.array([xy for xy, _ in nodes]).T
    vals = np.array([v for _, v in nodes])
    mesh = SimpleNamespace(p=p, facets=np.array([[4], [5]]), boundaries={"cut_end": np.array([0])})
    rad, val = tc.radial_profile(mesh, vals, n_bins=5)
    np.testing.assert_allclose(rad, [1.3, 2.0, 4.5, 5.5], rtol=1e-14)
    np.testing.assert_allclose(val, [15.0, 32.0, 45.0, 50.0], rtol=1e-14)
    # a whole gear (no cut): every node counts, the cut nodes fill the bin 3..4
    whole = SimpleNamespace(p=p, facets=np.array([[4], [5]]), boundaries={})
    rad, val = tc.radial_profile(whole, vals, n_bins=5)
    np.testing.assert_allclose(rad, [1.3, 2.0, 3.35, 4.5, 5.5], rtol=1e-14)
    np.testing.assert_allclose(val, [15.0, 32.0, 1500.0, 45.0, 50.0], rtol=1e-14)


def test_tooth_axis_is_the_circular_mean_of_the_tip_nodes():
    # tip nodes at 165°, 175°, −175° (185°): circular mean 175°; an arithmetic mean of the atan2
    # angles would give 55°. The node at 0° is not on the tip.
    deg = np.radians([165.0, 175.0, -175.0, 0.0])
    mesh = SimpleNamespace(p=0.05 * np.vstack([np.cos(deg), np.sin(deg)]),
                           facets=np.array([[0, 1, 2], [1, 2, 3]]), boundaries={"tip_0": np.array([0, 1])})
    assert tc._tooth_axis_angle(mesh) == pytest.approx(np.radians(175.0), rel=1e-12)


def test_area_mean_weights_each_triangle_by_its_area():
    # triangles (1,0)(0,1)(0,0): area 0.5, centroid (1/3, 1/3); (0,1)(1,0)(3,0): area 1, centroid
    # (4/3, 1/3). T = 300 + 30 x + 60 y K -> 330 K and 360 K; mean (0.5·330 + 1·360)/1.5 = 350 K
    mesh = SimpleNamespace(p=np.array([[0.0, 1.0, 0.0, 3.0], [0.0, 0.0, 1.0, 0.0]]),
                           t=np.array([[1, 2], [2, 1], [0, 3]]))
    heat = SimpleNamespace(temperature=lambda x: 300.0 + 30.0 * x[0] + 60.0 * x[1])
    assert tc._area_mean(mesh, heat) == pytest.approx(350.0, rel=1e-14)


class _Flux:
    """Analytic flux samples: q = 100, 100, 200 W/m² at involute arc lengths 0.1, 0.3, 0.6 m on a
    base circle of 1 m. Cumulative heat Q(ℓ) (trapezoidal): 0, 20, 20 + 0.5·300·0.3 = 65 W/m,
    linear between the samples, 0 below ℓ = 0.1 and 65 above ℓ = 0.6."""
    base_radius_m = 1.0
    flux_w_per_m2 = np.array([100.0, 100.0, 200.0])

    def arc_length_m(self):
        return np.array([0.1, 0.3, 0.6])


def _flux_mesh():
    # tooth 0 on the x axis: radii 0.9 (below the base circle), 1.0, 1.2, 1.4, 1.6; the facet
    # 1.2–1.4 runs outward-in. Tooth 1 on the y axis: one facet 1.2–1.4.
    p = np.array([[0.9, 1.0, 1.2, 1.4, 1.6, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.2, 1.4]])
    facets = np.array([[0, 1, 3, 3, 5], [1, 2, 2, 4, 6]])
    return SimpleNamespace(p=p, facets=facets, boundaries={"drive_flank_0": np.array([0, 1, 2, 3]),
                                                           "drive_flank_1": np.array([4])})


def test_facet_mean_flux_by_hand():
    """ℓ(r) = (max(r, r_b)² − r_b²)/(2 r_b): ℓ(1.2) = 0.22 -> Q = 12, ℓ(1.4) = 0.48 -> Q = 20 + 45·0.6
    = 47, ℓ(1.6) = 0.78 -> Q = 65, ℓ(0.9) = ℓ(1.0) = 0 -> Q = 0. Facet means |ΔQ|/L: 0/0.1,
    12/0.2, 35/0.2, 18/0.2; tooth 1: (35 + Q(1.2) = 12 put below its lowest node)/0.2."""
    f = tc.FacetMeanFlux(_flux_mesh(), "drive_flank", _Flux())
    np.testing.assert_allclose(f.mean, [0.0, 60.0, 175.0, 90.0, 235.0], rtol=1e-12, atol=1e-12)
    # every facet's value at points a quarter and three quarters along it, 1 mm off the line
    a, b = f.a, f.b
    off = 1e-3 * np.array([[0.0, 0.0, 0.0, 0.0, 1.0], [1.0, 1.0, 1.0, 1.0, 0.0]])
    x = np.stack([a + 0.25 * (b - a) + off, a + 0.75 * (b - a) - off], axis=2)   # (2, 5 facets, 2)
    np.testing.assert_allclose(f(x), np.repeat([[0.0], [60.0], [175.0], [90.0], [235.0]], 2, axis=1),
                               rtol=1e-12, atol=1e-12)


def test_facet_mean_flux_looks_up_the_nearest_segment_not_its_line():
    """A bent flank: A from (1, 0) to (1.2, 0), B from (1.2, 0) to (1.3, 0.1) m, constant q =
    1000 W/m² from ℓ = 0: Q = 1000 ℓ. A: ΔQ = 1000·0.22 over 0.2 m -> 1100 W/m²; B: r² = 1.7, ℓ =
    0.35, ΔQ = 130 over √0.02 m. The point (1.3, 0) lies on A's line beyond its end (0.1 m from
    A) and 0.0707 m from B: B's flux; (1.1, −0.1) lies on B's line behind its start (0.141 m from
    B) and 0.1 m from A: A's flux."""
    flux = SimpleNamespace(base_radius_m=1.0, flux_w_per_m2=np.array([1000.0, 1000.0]),
                           arc_length_m=lambda: np.array([0.0, 10.0]))
    mesh = SimpleNamespace(p=np.array([[1.0, 1.2, 1.3], [0.0, 0.0, 0.1]]), facets=np.array([[0, 1], [1, 2]]),
                           boundaries={"drive_flank_0": np.array([0, 1])})
    f = tc.FacetMeanFlux(mesh, "drive_flank", flux)
    b_flux = 130.0 / math.sqrt(0.02)
    np.testing.assert_allclose(f.mean, [1100.0, b_flux], rtol=1e-12)
    np.testing.assert_allclose(f(np.array([[1.3, 1.1, 1.25, 1.1], [0.0, 0.0, 0.05, -0.1]])),
                               [b_flux, 1100.0, b_flux, 1100.0], rtol=1e-12)


def test_facet_mean_flux_on_a_graded_flank_finds_the_long_facet():
    """A long facet 1.0–1.4 m followed by three of 0.02 m on the x axis, q = 1000 W/m² from ℓ = 0
    on r_b = 1 m: the mean over a radial facet is q (r_a + r_b)/2 -> 1200, 1410, 1430, 1450 W/m².
    At r = 1.35 m, on the long facet, the three short facets' midpoints (0.06, 0.08, 0.10 m away)
    are nearer than the long one's (0.15 m): the value is still the long facet's."""
    flux = SimpleNamespace(base_radius_m=1.0, flux_w_per_m2=np.array([1000.0, 1000.0]),
                           arc_length_m=lambda: np.array([0.0, 10.0]))
    r = np.array([1.0, 1.4, 1.42, 1.44, 1.46])
    mesh = SimpleNamespace(p=np.vstack([r, np.zeros(5)]), facets=np.array([[0, 1, 2, 3], [1, 2, 3, 4]]),
                           boundaries={"drive_flank_0": np.arange(4)})
    f = tc.FacetMeanFlux(mesh, "drive_flank", flux)
    np.testing.assert_allclose(f.mean, [1200.0, 1410.0, 1430.0, 1450.0], rtol=1e-12)
    np.testing.assert_allclose(f(np.array([[1.35, 1.41, 1.45], [0.0, 0.0, 0.0]])), [1200.0, 1410.0, 1450.0],
                               rtol=1e-12)


def test_circle_temperatures_on_the_tooth_axis_and_the_wall_mean(monkeypatch):
    """_circle_temperatures with T = 300 + 100 x + 10 y K (x, y in m), the tooth axis at 30°:
    T(r cos 30°, r sin 30°) at the pitch and base radii (ring: pitch and root), and the mean of
    T over the bore (ring: outer wall) nodes a sector owns (its cut_end node left out)."""
    monkeypatch.setattr(tc, "gear_radii", lambda gs, g: SimpleNamespace(pitch_m=0.05, base_m=0.047, root_m=0.045))
    heat = SimpleNamespace(temperature=lambda x: 300.0 + 100.0 * x[0] + 10.0 * x[1])
    p = np.array([[0.01, 0.0, -0.01, 0.0, 0.02], [0.0, 0.01, 0.0, -0.01, 0.0]])
    facets = np.array([[0, 1, 2, 3], [1, 2, 3, 4]])
    axis = math.pi / 6

    def t_axis(r):
        return 300.0 + 100.0 * r * math.cos(axis) + 10.0 * r * math.sin(axis)

    # own wall nodes (0.01, 0), (0, 0.01), (−0.01, 0): 300 + 100·0/3 + 10·0.01/3 K
    wall = 300.0 + 0.1 / 3
    sun = tc._circle_temperatures("sun", None, heat, SimpleNamespace(
        p=p, facets=facets, boundaries={"bore": np.array([0, 1, 2]), "cut_end": np.array([3])}), axis)
    assert sun == pytest.approx({"pitch_temperature_k": t_axis(0.05), "base_temperature_k": t_axis(0.047),
                                 "bore_temperature_k": wall}, rel=1e-14)
    ring = tc._circle_temperatures("ring", None, heat, SimpleNamespace(
        p=p, facets=facets, boundaries={"outer": np.array([0, 1, 2]), "cut_end": np.array([3])}), axis)
    assert ring == pytest.approx({"pitch_temperature_k": t_axis(0.05), "root_temperature_k": t_axis(0.045),
                                  "outer_temperature_k": wall}, rel=1e-14)


def test_sector_periodicity_and_the_housing_wall():
    gs = SimpleNamespace(teeth=lambda g: {"sun": 24, "ring": 96}[g])
    per = tc._periodicity(gs, "ring", SimpleNamespace(boundaries={"cut_start": 0, "cut_end": 1}))
    assert (per.angle_rad, per.source, per.image, per.center_m) == (pytest.approx(2 * math.pi / 96, rel=1e-15),
                                                                  "cut_start", "cut_end", (0.0, 0.0))
    assert tc._periodicity(gs, "sun", SimpleNamespace(boundaries={"outer": 0})) is None   # a whole gear
    # the wall moves with the housing's free growth: u = ε x, ε = α_h ΔT_h = 2e-4
    wall = tc._housing_wall(2e-4)
    x = np.array([[0.1, -0.2], [0.3, 0.05]])
    assert wall.boundary == "outer" and wall.uz == 0.0
    np.testing.assert_allclose(wall.ux(x), [2e-5, -4e-5], rtol=1e-15)
    np.testing.assert_allclose(wall.uy(x), [6e-5, 1e-5], rtol=1e-15)


def test_chain_settings_layers_range_is_an_integer_from_1_to_1000():
    for n in (1, 1000):
        assert ChainSettings(model="3d", layers=n).layers == n
    for bad in (0, 1001, 2.0):
        with pytest.raises(InputError) as exc:
            ChainSettings(model="3d", layers=bad)
        assert exc.value.field == "settings.layers" and exc.value.allowed == "an integer from 1 to 1000"
