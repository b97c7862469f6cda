"""The run report's plane-vs-3D section: the values it states, read back from the HTML and checked
against references outside validation/plane_vs_3d.py (coarse sectors: size factor 4, 2 layers).

References: an independent 3D solve of the whole gears (the 3D chain on the whole-gear meshes,
whose 3D mesh is the sector's rotated, so the fields must agree to the solver round-off); the
three chain results' raw flank arrays (the errors recomputed here from their definition); the
plane-stress / plane-strain limits (a ring clamped over the whole outer wall is
bracketed by them, tests/validation/test_model3d.py: plane stress lets the rim grow axially,
plane strain holds it everywhere); for free gears the bound (1 + ν)·(T spread)/(rise) on the
plane-stress error (3D differs from plane stress only through the non-uniform part of T); the
end-face Biot estimate Bi/3 of the rise for the bulk temperature (tests/fem/test_3d_limits.py);
and claim D1 recomputed by claims.check_d1 on each model's arrays.
"""
import html
import re

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.geometry import gear_radii
from planetherm.validation import claims
from planetherm.validation.cache import Cache
from planetherm.validation.compare import model_results
from planetherm.validation.plane_vs_3d import add_section, statement_from_results
from planetherm.validation.report_html import Report
from planetherm.validation.thermal_chain import LOADED_FLANKS


SF = 4.0


@pytest.fixture(scope="module")
def case():
    return planetherm.load_case()


@pytest.fixture(scope="module")
def stated(case, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("p3d")
    op = case.operating_point
    models = model_results(case, op, SF, 2, "clamped", Cache(tmp / "cache"))
    st = statement_from_results(*models, op, case.lubricant.inlet_temperature_k, SF, 2, "clamped")
    rep = Report("t", "t")
    add_section(rep, st)
    text = rep.write(tmp / "r.html").read_text()
    return models, st, text


def _row(text, title, table="Flank-normal"):
    """The cells of the row that starts with ``title`` in the table whose caption has ``table``."""
    text = text[text.index(table):]
    text = text[:text.index("</table>")]
    m = re.search(r"<tr><td>" + re.escape(html.escape(title)) + r"</td>(.*?)</tr>", text)
    assert m, title
    return [html.unescape(c) for c in re.findall(r"<td[^>]*>(.*?)</td>", m.group(1))]


def _num(cell):
    return float(cell.replace("−", "-"))


def test_stated_flank_errors_are_those_of_the_three_models(stated, case):
    (stress, strain, solid), st, text = stated
    nu = case.material.poisson_ratio
    for f in st.flanks:
        cells = [_num(c) for c in _row(text, f.title)]
        a, p, s = (np.asarray(r.gears[f.gear].loaded_flanks[f.flank].fe_normal_displacement_m)
                   for r in (stress, strain, solid))
        scale = np.max(np.abs(s))
        # the errors, recomputed from their definition (% of the largest 3D magnitude)
        expect = [100 * np.max(np.abs(a - s)) / scale, 100 * np.sqrt(np.mean((a - s) ** 2)) / scale,
                  100 * np.max(np.abs(p - s)) / scale, 100 * np.sqrt(np.mean((p - s) ** 2)) / scale]
        assert cells[4:8] == pytest.approx(expect, rel=1e-3, abs=1e-4)   # 4 significant digits
        assert cells[2] * 1e-6 == pytest.approx(s[np.argmax(np.abs(s))], rel=1e-3)
        # the plane columns: each model's own value of largest magnitude, in µm (4 significant digits)
        assert cells[0] * 1e-6 == pytest.approx(a[np.argmax(np.abs(a))], rel=1e-3)
        assert cells[1] * 1e-6 == pytest.approx(p[np.argmax(np.abs(p))], rel=1e-3)
        if f.gear == "ring":
            # bracketed by the plane limits (signed), so plane stress and strain err on either side
            assert cells[0] < cells[2] < cells[1]
        else:
            t_ref = an.case_materials(case)[f.gear].reference_temperature_k
            gr = solid.gears[f.gear]
            spread = ((gr.max_temperature_k - np.min(gr.profile_delta_t_k + t_ref))
                      / (gr.flank_mean_temperature_k - t_ref))
            assert cells[4] < 100 * (1 + nu) * spread
            assert cells[6] > cells[4]          # plane strain is the wrong limit for a free gear


def test_stated_chain_differences_are_those_of_the_two_chains(stated):
    """The section's Δj and k_c differences, recomputed from their definition: the largest
    |plane stress − 3D| of each mesh's Δj(s), in % of the largest 3D |Δj|, and |Δk_c|/k_c(3D) in %;
    the text states the larger mesh of each to 2 and 3 decimals."""
    (stress, _, solid), st, text = stated
    assert [m.mesh for m in st.chain_differences] == ["sun_planet", "planet_ring"]
    dj_pct, kc_pct = [], []
    for stated_mesh in st.chain_differences:
        a, b = stress.meshes[stated_mesh.mesh], solid.meshes[stated_mesh.mesh]
        dj_a, dj_b = np.asarray(a.backlash_change_m), np.asarray(b.backlash_change_m)
        dj_pct.append(100 * np.max(np.abs(dj_a - dj_b)) / np.max(np.abs(dj_b)))
        kc_pct.append(100 * abs(a.stiffness_coupled_n_per_m / b.stiffness_coupled_n_per_m - 1))
        assert stated_mesh.backlash_change_pct == pytest.approx(dj_pct[-1], rel=1e-9, abs=0)
        assert stated_mesh.coupled_stiffness_pct == pytest.approx(kc_pct[-1], rel=1e-9, abs=0)
    dj, kc = max(dj_pct), max(kc_pct)
    assert f"changes Δj by at most {dj:.2f} % and the coupled stiffness by at most {kc:.3f} %" in html.unescape(text)


def test_stated_bulk_temperatures_and_d1(stated, case):
    (stress, strain, solid), st, text = stated
    gs, t_oil = case.gearset, case.lubricant.inlet_temperature_k
    w = case.operating_point.sun_speed_rad_per_s
    for g in ("sun", "planet", "ring"):
        cells = _row(text, g, "Bulk temperature")
        plane_rise, solid_rise, pct = (_num(c) for c in cells[:3])
        assert solid_rise == pytest.approx(solid.gears[g].flank_mean_temperature_k - t_oil, rel=1e-3)
        assert plane_rise == pytest.approx(stress.gears[g].flank_mean_temperature_k - t_oil, rel=1e-3)
        k = an.case_materials(case)[g].conductivity_w_per_m_k
        rad = gear_radii(gs, g)
        r = np.linspace(min(rad.root_m, rad.tip_m), max(rad.root_m, rad.tip_m), 50)
        bi = float(np.max(an.case_end_face_htc(case, g, r, w))) * gs.face_width_m / (2 * k)
        assert abs(pct) <= 100 * bi / 3
        assert _num(cells[3]) > 0 and int(cells[4]) > 0          # 3D time (s), sector nodes
    for label, res in (("plane-stress FE (the run's model)", stress), ("3D FE (width mean)", solid)):
        ring = res.gears["ring"].loaded_flanks["drive_flank"]
        r = ring.radius_m
        order = np.argsort(-r)
        ref = claims.check_d1(np.abs(r[order] - r[order][0]), ring.analytic_normal_displacement_m[order],
                              ring.fe_normal_displacement_m[order])
        assert _row(text, label, "Claim D1")[0] == ref.verdict
    assert ("does not depend" in text) == (st.d1_plane.verdict == st.d1_3d.verdict)
    assert set(st.nodes_3d) == set(LOADED_FLANKS)


def test_stated_3d_values_are_those_of_the_whole_gear_3d_model(stated, case):
    # the 3D column against the 3D chain on the whole gears (same density, no periodicity)
    from planetherm.validation.thermal_chain import ChainSettings, thermal_chain
    from planetherm.validation.thermal_sweep import build_meshes

    (stress, strain, solid), st, text = stated
    whole = thermal_chain(case, case.operating_point, build_meshes(case.gearset, SF),
                          ChainSettings(size_factor=SF, model="3d", layers=2, sector=False))
    for f in st.flanks:
        lf = whole.gears[f.gear].loaded_flanks[f.flank]
        for w, value in ((lf.fe_normal_displacement_m, f.solid_mean_m),
                         (lf.fe_mid_plane_normal_displacement_m, f.solid_mid_m)):
            w = np.asarray(w)       # every tooth's flank samples
            assert value == pytest.approx(w[np.argmax(np.abs(w))], rel=1e-6)
        assert _num(_row(text, f.title)[2]) * 1e-6 == pytest.approx(f.solid_mean_m, rel=1e-3)
    t_oil = case.lubricant.inlet_temperature_k
    for t in st.temperatures:
        assert t.solid_rise_k == pytest.approx(whole.gears[t.gear].flank_mean_temperature_k - t_oil, rel=1e-6)
    ring = whole.gears["ring"].loaded_flanks["drive_flank"]
    r = ring.radius_m
    order = np.argsort(-r)
    d1 = claims.check_d1(np.abs(r[order] - r[order][0]), ring.analytic_normal_displacement_m[order],
                         ring.fe_normal_displacement_m[order])
    assert d1.verdict == st.d1_3d.verdict


def test_section_states_hand_made_values_in_their_units(tmp_path):
    """The section on a statement made by hand: each displacement column in µm (m × 10⁶), the
    temperatures in K, the times and node counts, and the text's maxima and rpm, all at four
    significant digits. Each displacement sits 1e-10 above a rounding boundary (1.2345000001 µm
    shows as 1.235), so a conversion factor off by 1e-7 or more changes a digit."""
    from types import SimpleNamespace

    from planetherm.validation.plane_vs_3d import FlankError, GearTemperature, MeshDifference, PlaneVs3D

    flank = FlankError("ring", "drive_flank", "ring", 1.2345000001e-6, 2.4565000001e-6, 3.6785000001e-6,
                       4.8905000001e-6, 1.5, 0.5, 2.5, 1.25)
    other = FlankError("sun", "drive_flank", "sun drive", 0.0, 0.0, 0.0, 0.0, 0.25, 0.1, 0.2, 0.1)
    st = PlaneVs3D(157.07963267948966, 200.0, 1.0, 8, "clamped", (flank, other),
                   (GearTemperature("ring", 40.0, 50.0),),
                   SimpleNamespace(verdict="holds", evidence="plane"), SimpleNamespace(verdict="fails", evidence="3d"),
                   {"ring": 2.5}, {"ring": 1234},
                   (MeshDifference("sun_planet", 0.5, 0.0123), MeshDifference("planet_ring", 1.25, 0.002)))
    rep = Report("t", "t")
    add_section(rep, st)
    text = html.unescape(rep.write(tmp_path / "r.html").read_text())
    assert _row(text, "ring") == ["1.235", "2.457", "3.679", "4.891", "1.5", "0.5", "2.5", "1.25"]
    # 40 K against 50 K: (40 − 50)/50 = −20 %
    assert _row(text, "ring", table="Bulk temperature") == ["40", "50", "-20", "2.5", "1234"]
    # 157.0796 rad/s · 60/(2π) = 1500 rpm; the worst plane-stress flank is the ring's (1.5 %)
    assert "At 1500 rpm, 200 N·m" in text and "off by at most 1.50 % (ring)" in text
    assert "changes Δj by at most 1.25 % and the coupled stiffness by at most 0.012 % here" in text
    assert "the verdict depends on plane against 3D." in text
