"""The thermal chain in 3D against the plane models (coarse meshes: size factor 3, 2 layers).

References: the conservative flux mapping (the heat entering each gear is the analytic heat
rate on any mesh, plane or extruded, FacetMeanFlux of validation/thermal_chain.py); the global
heat balance (1e-9, issue 3); the end-face Biot estimate of tests/fem/test_3d_limits.py
(2.5D − 3D rise ≤ Bi/3 of the rise, Bi = h_face b / (2 k) at the largest h_face); and the
bracketing of a clamped ring by the plane idealisations (plane stress lets the rim grow axially,
plane strain holds it everywhere; the clamped 3D wall holds it only at the wall).
"""
import json

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.errors import InputError
from planetherm import cli
from planetherm.validation.cache import Cache
from planetherm.validation.compare import d1_results, model_results, plane_vs_3d, run_compare
from planetherm.validation.thermal_chain import LOADED_FLANKS, ChainSettings
from planetherm.geometry import gear_radii

GEARS = ("sun", "planet", "ring")


@pytest.fixture(scope="module")
def case():
    return planetherm.load_case()


@pytest.fixture(scope="module")
def cache_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("model3d-cache")


@pytest.fixture(scope="module")
def models(case, cache_dir):
    return model_results(case, case.operating_point, 3.0, 2, "clamped", Cache(cache_dir))


def test_3d_chain_heat_input_and_balance(models, case):
    stress, _, solid = models
    b = case.gearset.face_width_m
    for g in GEARS:
        bodies = case.gearset.n_planets if g == "planet" else 1
        for res in (stress, solid):
            # the conservative flank flux: the FE heat input is the analytic heat rate of the
            # gear's loaded flanks (at that model's converged temperatures)
            rate = sum(fl.heat_rate_w for fl in res.gears[g].loaded_flanks.values())
            assert res.gears[g].heat_in_w_per_m * b * bodies == pytest.approx(rate, rel=1e-9)
            assert abs(res.gears[g].heat_imbalance) < 1e-9
        assert solid.gears[g].fe3d_seconds > 0 and solid.gears[g].fe3d_nodes > 0


def test_plane_heat_model_within_the_biot_estimate(models, case):
    stress, _, solid = models
    gs, t_oil = case.gearset, case.lubricant.inlet_temperature_k
    w = case.operating_point.sun_speed_rad_per_s
    k = an.case_materials(case)["sun"].conductivity_w_per_m_k
    for g in GEARS:
        rad = gear_radii(gs, g)
        r = np.linspace(min(rad.root_m, rad.tip_m), max(rad.root_m, rad.tip_m, gs.ring_outer_radius_m
                                                          if g == "ring" else 0.0), 50)
        bi = float(np.max(an.case_end_face_htc(case, g, r, w))) * gs.face_width_m / (2 * k)
        rise = solid.gears[g].flank_mean_temperature_k - t_oil
        assert abs(stress.gears[g].flank_mean_temperature_k - solid.gears[g].flank_mean_temperature_k) <= bi / 3 * rise, (g, bi)


def test_ring_clamped_in_3d_lies_between_plane_stress_and_strain(models, case):
    stress, strain, solid = models
    fe = {m: r.gears["ring"].loaded_flanks["drive_flank"] for m, r in (("stress", stress), ("strain", strain),
                                                                       ("3d", solid))}
    # pointwise along the flank (signed: the housing may pull the ring inward)
    assert np.all(fe["stress"].fe_normal_displacement_m < fe["3d"].fe_normal_displacement_m)
    assert np.all(fe["3d"].fe_normal_displacement_m < fe["strain"].fe_normal_displacement_m)
    # the mid-plane, farthest from the end faces, is held most like plane strain
    assert np.all(fe["3d"].fe_normal_displacement_m < fe["3d"].fe_mid_plane_normal_displacement_m)
    assert np.all(fe["3d"].fe_mid_plane_normal_displacement_m < fe["strain"].fe_normal_displacement_m)
    err = plane_vs_3d(stress, strain, solid)
    # free sun and planet: 3D differs from plane stress only through the non-uniform part of T,
    # so the error is below (1 + nu) (T spread)/(rise above the stress-free temperature)
    nu = case.material.poisson_ratio
    for g in ("sun", "planet"):
        t_ref = an.case_materials(case)[g].reference_temperature_k
        sg = solid.gears[g]
        spread = (sg.max_temperature_k - np.min(sg.profile_delta_t_k + t_ref)) / (sg.flank_mean_temperature_k - t_ref)
        for name in LOADED_FLANKS[g]:
            assert err[f"{g}_{name}"]["stress"] < 100 * (1 + nu) * spread
            assert err[f"{g}_{name}"]["strain"] > err[f"{g}_{name}"]["stress"]


def test_compare_report_shows_the_three_models(models, case, cache_dir, tmp_path):
    html = run_compare(case, tmp_path, size_factor=3.0, cache_dir=cache_dir, layers=2).read_text()
    for text in ("Plane models against 3D", "plane strain", "3D, width mean", "3D, mid-plane",
                 "D1 judged against", "3D FE (width mean)"):
        assert text in html
    # the temperature table: each gear's pitch, max and flank-mean temperature in °C (K − 273.15)
    # of the plane chain on the same meshes (its heat problem is the plane-stress model's)
    import re
    table = html[html.index('<h2 id="temperatures">'):]
    table = table[:table.index("</table>")]
    for g, gr in models[0].gears.items():
        row = re.search(rf"<td>{g}</td>(.*?)</tr>", table, re.S).group(1)
        cells = [float(c) for c in re.findall(r'<td class="num">([^<]*)</td>', row)]
        want = [gr.pitch_temperature_k - 273.15, gr.max_temperature_k - 273.15,
                gr.flank_mean_temperature_k - 273.15]
        assert cells == pytest.approx(want, rel=1e-3), g    # the table's 4 significant digits
    assert d1_results(models[2]).verdict in ("holds", "does not hold", "inconclusive")
    args = cli.build_parser().parse_args(["compare", "--layers", "4", "--ring-mounting", "radial",
                                          "--size-factor-3d", "2.5"])
    assert (args.layers, args.ring_mounting, args.size_factor_3d, args.no_3d) == (4, "radial", 2.5, False)
    assert cli.build_parser().parse_args(["run", "--model", "3d"]).model == "3d"
    assert ChainSettings(model="3d", sector=False).model == "3d"
    assert ChainSettings(model="3d").sector          # 3D sectors by default
    with pytest.raises(InputError, match="layers"):
        ChainSettings(model="3d", layers=0)


def test_3d_chain_writes_3d_fields_that_open_in_meshio(models, case, cache_dir, tmp_path):
    """--model 3d leaves VTU and XDMF fields like the plane chain (issue 11): tetrahedra, the
    names of FIELD_UNITS_3D, the chain's own maximum temperature, T − T_ref, a von Mises that is
    the one of its six stress components (labels not swapped) and an axial displacement."""
    import meshio

    from planetherm.validation.fields import FIELD_UNITS_3D, write_run_fields
    from planetherm.validation.thermal_sweep import ThermalSweep

    solid = models[2]
    settings = ChainSettings(size_factor=3.0, model="3d", layers=2, ring_mounting="clamped")
    op = case.operating_point  # 5000 rpm, 100 N·m: condition 1's torque and condition 2's speed
    assert (op.sun_speed_rad_per_s, op.sun_torque_n_m) == (case.sweeps.torque_speed_rad_per_s,
                                                           case.sweeps.speed_torque_n_m)
    speed = ThermalSweep("speed", np.array([op.sun_speed_rad_per_s]), (solid,))
    torque = ThermalSweep("torque", np.array([op.sun_torque_n_m]), (solid,))
    out = write_run_fields(case, settings, Cache(cache_dir), speed, torque, tmp_path)
    assert out["missing"] == []
    index = json.loads((tmp_path / "fields" / "fields.json").read_text())
    assert index["model"] == "3d" and set(index["units"]) == set(FIELD_UNITS_3D)
    for g in GEARS:
        m = meshio.read(tmp_path / "fields" / f"{g}_5000rpm_100Nm.vtu")
        assert [c.type for c in m.cells] == ["tetra"] and m.points.shape[1] == 3
        assert set(m.point_data) == set(FIELD_UNITS_3D)
        # the 3D sector turned round to the whole gear: z copies of its nodes
        assert len(m.points) == case.gearset.teeth(g) * solid.gears[g].fe3d_nodes
        t = m.point_data["temperature_K"].astype(float)
        t_max = solid.gears[g].max_temperature_k
        assert abs(t.max() - t_max) < 1e-3 * t_max                      # K, float32 storage
        assert np.allclose(m.point_data["temperature_rise_K"], t - 293.15, atol=1e-3)  # T_ref 20 °C
        u = m.point_data["displacement_m"].astype(float)
        assert u.shape == (len(m.points), 3) and np.max(np.abs(u[:, 2])) > 1e-3 * np.max(np.abs(u))  # u_z ≠ 0
        s = {k: m.point_data[f"stress_{k}_Pa"].astype(float) for k in ("xx", "yy", "zz", "xy", "yz", "xz")}
        vm = np.sqrt(0.5 * ((s["xx"] - s["yy"]) ** 2 + (s["yy"] - s["zz"]) ** 2 + (s["zz"] - s["xx"]) ** 2)
                     + 3 * (s["xy"] ** 2 + s["yz"] ** 2 + s["xz"] ** 2))
        assert np.allclose(m.point_data["von_mises_stress_Pa"], vm, rtol=1e-4, atol=1e-3 * vm.max())
        with meshio.xdmf.TimeSeriesReader(tmp_path / "fields" / f"{g}_speed_sweep.xdmf") as reader:
            points, cells = reader.read_points_cells()
            assert len(points) == len(m.points) and cells[0].type == "tetra"
            t_series, pd, _ = reader.read_data(0)
            assert t_series == pytest.approx(5000.0) and set(pd) == set(FIELD_UNITS_3D)


def test_3d_reference_fields_are_drawn_at_mid_face_width(models, case, cache_dir, tmp_path):
    # the report's field maps of a 3D run: the node layer at z = b/2 (2 layers, cosine grading:
    # z = 0, b/2, b) is a copy of the plane mesh: the 3D sector's layer turned round to the whole
    # gear has the plane whole-gear mesh's triangles and, once the cut nodes written twice are
    # merged, its nodes (reference: build_meshes, independent of the 3D model)
    from planetherm.validation.field_figures import field_figures
    from planetherm.validation.fields import load_fields, mid_plane
    from planetherm.validation.thermal_sweep import build_meshes, field_key

    settings = ChainSettings(size_factor=3.0, model="3d", layers=2, ring_mounting="clamped")
    cache = Cache(cache_dir)
    fields = load_fields(cache, field_key(case, case.operating_point, settings, cache), case, settings)
    plane = build_meshes(case.gearset, 3.0)
    mid = mid_plane(fields)
    for g in GEARS:
        p, tri, data = mid[g]
        assert np.allclose(p[:, 2], case.gearset.face_width_m / 2, rtol=0, atol=1e-12)
        merged = np.unique(np.round(p[:, :2], 10), axis=0)        # 0.1 nm: far below an element
        assert len(merged) == plane[g].nvertices and len(tri) == plane[g].t.shape[1]
        assert np.allclose(np.sort(merged[:, 0]), np.sort(plane[g].p[0]), rtol=0, atol=1e-9)
        # the slice's values are the 3D field's at those nodes: within the volume's range
        t_all = fields[g][2]["temperature_K"]
        assert t_all.min() <= data["temperature_K"].min() and data["temperature_K"].max() <= t_all.max()
    figs = field_figures(case, fields, tmp_path)
    assert figs["model"] == "3D FE model at mid face width"
    assert all(figs[k].stat().st_size > 10_000 for k in ("temperature", "deformed", "set"))
