"""The thermal chain: conservative flux mapping, heat balance, limiting behaviour."""
import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.validation.thermal_chain import ChainSettings, FacetMeanFlux, thermal_chain
from planetherm.validation.thermal_sweep import build_meshes


@pytest.fixture(scope="module")
def case():
    return planetherm.load_case()


@pytest.fixture(scope="module")
def coarse(case):
    return build_meshes(case.gearset, 3.0)


@pytest.fixture(scope="module")
def result(case, coarse):
    return thermal_chain(case, case.operating_point, coarse, ChainSettings(size_factor=3.0))


def test_fe_heat_input_equals_analytic_heat_rate(case, coarse):
    # FacetMeanFlux telescopes: z·∫ q dl over the meshed flanks = heat_rate_w()/b exactly,
    # on any mesh (reference: FlankHeatFlux.heat_rate_w, model.md §3 energy check)
    fl = an.flank_heat_fluxes(case.gearset, an.case_materials(case), case.lubricant,
                              case.operating_point.sun_speed_rad_per_s, 100.0, n_per_segment=200)
    for (gear, mesh), q in fl.items():
        name = "coast_flank" if (gear, mesh) == ("planet", "planet_ring") else "drive_flank"
        f = FacetMeanFlux(coarse[gear], name, q)
        total = np.sum(f.mean * np.linalg.norm(f.b - f.a, axis=0)) * case.gearset.face_width_m
        bodies = case.gearset.n_planets if gear == "planet" else 1
        assert total * bodies == pytest.approx(q.heat_rate_w(), rel=1e-9)


def test_chain_heat_balance_and_ordering(result, case):
    for g in ("sun", "planet", "ring"):
        assert abs(result[f"heat_imbalance_{g}"]) < 1e-9  # issue 3: every balance closes to 1e-9
        assert result[f"T_{g}_max"] > case.lubricant.inlet_temperature_k  # heated above the oil
    assert result["loop_change_k"] < 0.01
    # the sun, meshing N times per carrier revolution with the largest sliding, runs hottest
    assert result["T_sun_pitch"] > result["T_planet_pitch"] > result["T_ring_pitch"]


def test_fe_and_analytic_deformation_agree_on_external_gears(result):
    # model.md §7 analytic tooth model against the FE on the free sun and planet (same ΔT(r)):
    # within 5 % of the FE maximum (measured 0.1–0.5 %)
    for tag in ("sun_drive_flank", "planet_drive_flank", "planet_coast_flank"):
        fe, anl = result[f"fe_dn_{tag}"], result[f"an_dn_{tag}"]
        assert np.max(np.abs(fe - anl)) < 0.05 * np.max(np.abs(fe))
    # ring with the outer wall fixed in both models: within 15 %
    fe, anl = result["fe_dn_ring_drive_flank"], result["an_held_dn_ring_drive_flank"]
    assert np.max(np.abs(fe - anl)) < 0.15 * np.max(np.abs(fe))


def test_uniform_temperature_limit_backlash(case):
    # model.md §8: uniform ΔT of gears and carrier -> Δj = j α ΔT. The chain's default keeps the
    # carrier cold (Δa = 0), which adds ∓2 sin α_w α ΔT a' (external closes, internal opens)
    from planetherm.geometry import mesh_geometry

    mats = an.case_materials(case)
    dT, alpha = 40.0, mats["sun"].thermal_expansion_per_k
    for mesh, sign in (("sun_planet", -1.0), ("planet_ring", 1.0)):
        g = mesh_geometry(case.gearset, mesh)
        uniform = {gear: dT for gear in ("sun", "planet", "ring")}
        hot = an.backlash_change(case.gearset, mesh, mats, uniform, carrier_delta_t_k=dT)
        assert np.allclose(hot.exact_m, hot.nominal_m * alpha * dT, rtol=1e-6)
        cold = an.backlash_change(case.gearset, mesh, mats, uniform)
        expect = hot.nominal_m * alpha * dT + sign * 2 * np.sin(g.operating_pressure_angle_rad) * alpha * dT * g.centre_distance_m
        assert np.allclose(cold.linearised_m, expect, rtol=1e-6)
        assert np.allclose(cold.exact_m, expect, rtol=5e-3)
