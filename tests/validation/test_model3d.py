"""The thermal chain in 3D against the plane models (coarse meshes: size factor 3, 2 layers).

References: the conservative flux mapping (the heat entering each gear is the analytic heat
rate on any mesh, plane or extruded, FacetMeanFlux of validation/thermal_chain.py); the global
heat balance (1e-9, issue 3); the end-face Biot estimate of tests/fem/test_3d_limits.py
(2.5D − 3D rise ≤ Bi/3 of the rise, Bi = h_face b / (2 k) at the largest h_face); and the
bracketing of a clamped ring by the plane idealisations (plane stress lets the rim grow axially,
plane strain holds it everywhere; the clamped 3D wall holds it only at the wall).
"""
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
            rate = sum(v for k, v in res.items() if k.startswith(f"heat_rate_{g}_") and k.endswith("_w"))
            assert res[f"heat_in_{g}_w_per_m"] * b * bodies == pytest.approx(rate, rel=1e-9)
            assert abs(res[f"heat_imbalance_{g}"]) < 1e-9
        assert solid[f"fe3d_seconds_{g}"] > 0 and solid[f"fe3d_nodes_{g}"] > 0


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
        rise = solid[f"T_{g}_flank_mean"] - t_oil
        assert abs(stress[f"T_{g}_flank_mean"] - solid[f"T_{g}_flank_mean"]) <= bi / 3 * rise, (g, bi)


def test_ring_clamped_in_3d_lies_between_plane_stress_and_strain(models, case):
    stress, strain, solid = models
    tag = "ring_drive_flank"
    # pointwise along the flank (signed: the housing may pull the ring inward)
    assert np.all(stress[f"fe_dn_{tag}"] < solid[f"fe_dn_{tag}"]) and np.all(solid[f"fe_dn_{tag}"] < strain[f"fe_dn_{tag}"])
    # the mid-plane, farthest from the end faces, is held most like plane strain
    assert np.all(solid[f"fe_dn_{tag}"] < solid[f"fe_dn_mid_{tag}"])
    assert np.all(solid[f"fe_dn_mid_{tag}"] < strain[f"fe_dn_{tag}"])
    err = plane_vs_3d(stress, strain, solid)
    # free sun and planet: 3D differs from plane stress only through the non-uniform part of T,
    # so the error is below (1 + nu) (T spread)/(rise above the stress-free temperature)
    nu = case.material.poisson_ratio
    for g in ("sun", "planet"):
        t_ref = an.case_materials(case)[g].reference_temperature_k
        spread = (solid[f"T_{g}_max"] - np.min(solid[f"dT_profile_{g}"] + t_ref)) / (solid[f"T_{g}_flank_mean"] - t_ref)
        for name in LOADED_FLANKS[g]:
            assert err[f"{g}_{name}"]["stress"] < 100 * (1 + nu) * spread
            assert err[f"{g}_{name}"]["strain"] > err[f"{g}_{name}"]["stress"]


def test_compare_report_shows_the_three_models(models, case, cache_dir, tmp_path):
    html = run_compare(case, tmp_path, size_factor=3.0, cache_dir=cache_dir, layers=2).read_text()
    for text in ("Plane models against 3D", "plane strain", "3D, width mean", "3D, mid-plane",
                 "D1 judged against", "3D FE (width mean)"):
        assert text in html
    assert d1_results(models[2]).verdict in ("holds", "does not hold", "inconclusive")
    args = cli.build_parser().parse_args(["compare", "--layers", "4", "--ring-mounting", "radial",
                                          "--size-factor-3d", "2.5"])
    assert (args.layers, args.ring_mounting, args.size_factor_3d, args.no_3d) == (4, "radial", 2.5, False)
    assert cli.build_parser().parse_args(["run", "--model", "3d"]).model == "3d"
    assert ChainSettings(model="3d", sector=False).model == "3d"
    assert ChainSettings(model="3d").sector          # 3D sectors by default
    with pytest.raises(InputError, match="layers"):
        ChainSettings(model="3d", layers=0)
