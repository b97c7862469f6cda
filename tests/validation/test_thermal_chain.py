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
        assert abs(result.gears[g].heat_imbalance) < 1e-9  # issue 3: every balance closes to 1e-9
        assert result.gears[g].max_temperature_k > case.lubricant.inlet_temperature_k  # heated above the oil
    assert result.loop_change_k < 0.01
    # the sun, meshing N times per carrier revolution with the largest sliding, runs hottest
    pitch = {g: result.gears[g].pitch_temperature_k for g in ("sun", "planet", "ring")}
    assert pitch["sun"] > pitch["planet"] > pitch["ring"]


def test_fe_and_analytic_deformation_agree_on_external_gears(result):
    # model.md §7 analytic tooth model against the FE on the free sun and planet (same ΔT(r)):
    # within 5 % of the FE maximum (measured 0.1–0.5 %)
    for g, name in (("sun", "drive_flank"), ("planet", "drive_flank"), ("planet", "coast_flank")):
        fl = result.gears[g].loaded_flanks[name]
        fe, anl = fl.fe_normal_displacement_m, fl.analytic_normal_displacement_m
        assert np.max(np.abs(fe - anl)) < 0.05 * np.max(np.abs(fe))
    # ring held by the housing (at the oil temperature) in both models: the same 5 % bound as the
    # free external gears, whose bodies the analytic model idealises the same way (measured 0.1 %)
    ring = result.gears["ring"].loaded_flanks["drive_flank"]
    fe, anl = ring.fe_normal_displacement_m, ring.analytic_held_normal_displacement_m
    assert np.max(np.abs(fe - anl)) < 0.05 * np.max(np.abs(fe))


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
        assert np.allclose(hot.exact_m, hot.nominal_m * alpha * dT, rtol=1e-6, atol=0)
        cold = an.backlash_change(case.gearset, mesh, mats, uniform)
        expect = hot.nominal_m * alpha * dT + sign * 2 * np.sin(g.operating_pressure_angle_rad) * alpha * dT * g.centre_distance_m
        assert np.allclose(cold.linearised_m, expect, rtol=1e-6, atol=0)
        assert np.allclose(cold.exact_m, expect, rtol=5e-3, atol=0)


def test_reference_state_defaults_and_preheat_split(result, case):
    # defaults: carrier and housing at the oil temperature; strains from the 20 °C assembly state.
    # Preheat = every body, carrier and housing uniformly at the oil temperature: Δj = j α ΔT
    # (model.md §8) with ΔT = 70 − 20 K; the operating part is the rest.
    t_oil, t_asm = case.lubricant.inlet_temperature_k, case.thermal_state.assembly_temperature_k
    st = result.reference
    assert st.carrier_temperature_k == t_oil and st.housing_temperature_k == t_oil and st.assembly_temperature_k == t_asm
    alpha = case.material.thermal_expansion_per_k
    for m in result.meshes.values():
        j = m.backlash_nominal_m
        assert np.allclose(m.backlash_change_preheat_m, j * alpha * (t_oil - t_asm), rtol=1e-6, atol=0)


def test_held_ring_at_the_housing_temperature_is_stress_free(case, coarse):
    # ring and housing 50 K above assembly, same α: the wall moves with the free growth, so the
    # ring expands freely, u = α ΔT x and zero stress (model.md §6 patch); a cold housing instead
    # clamps it at about E α ΔT (≈ 119 MPa here)
    from planetherm import fem
    from planetherm.validation.thermal_chain import _housing_wall

    mat = case.material
    t_asm, dt = case.thermal_state.assembly_temperature_k, 50.0
    scale = mat.youngs_modulus_pa * mat.thermal_expansion_per_k * dt
    warm = fem.solve_thermoelastic(coarse["ring"], t_asm + dt, mat, fixed=(_housing_wall(mat.thermal_expansion_per_k * dt),),
                                   t_ref=t_asm, solver="direct")
    assert np.max(warm.nodal_stress()["von_mises"]) < 1e-6 * scale
    cold = fem.solve_thermoelastic(coarse["ring"], t_asm + dt, mat, fixed=("outer",), t_ref=t_asm, solver="direct")
    assert np.max(cold.nodal_stress()["von_mises"]) > 0.3 * scale


def test_stiffness_claims_read_the_stiffness_of_their_reading(result, case):
    # K1 (k_SP < k_PR at every point) through the real claim evaluation: a sweep built so that the
    # study's coupled k_c has SP below PR while the hot mesh stiffness k_m(E(T)) has SP above PR.
    # The study's reading must find K1 holding, the other two must not.
    from planetherm.validation.pipeline_report import evaluate_claims
    from planetherm.validation.thermal_sweep import ThermalSweep

    import dataclasses

    pts = []
    for i in range(3):
        sp = dataclasses.replace(result.meshes["sun_planet"], stiffness_coupled_n_per_m=1.0e8 + i,
                                 stiffness_hot_n_per_m=6.0e8 - i)
        pr = dataclasses.replace(result.meshes["planet_ring"], stiffness_coupled_n_per_m=2.0e8 + i,
                                 stiffness_hot_n_per_m=5.0e8 - i)
        pts.append(dataclasses.replace(result, meshes={"sun_planet": sp, "planet_ring": pr}))
    sweep = ThermalSweep("speed", np.array([100.0, 200.0, 300.0]), tuple(pts))
    k1 = {rd: {r.id: r for r in evaluate_claims(case, sweep, sweep, None, rd)}["K1"].verdict
          for rd in ("study", "backlash", "physical")}
    assert k1 == {"study": "holds", "backlash": "does not hold", "physical": "does not hold"}


def test_sector_chain_equals_the_whole_gear_chain(case, result):
    # Reference: the same chain on the whole gears (fixture ``result``, meshes built from the
    # same rotated sectors). The flank loads are the same on every tooth, so the one-pitch
    # models with rotational periodicity must give every figure the report takes from the FE
    # (temperatures, deformation, stress, heat input, backlash change, coupled stiffness) to
    # round-off; 1e-6 relative is issue 10's bound.
    from planetherm.validation.compare import sector_rows

    sectors = build_meshes(case.gearset, 3.0, sector=True)
    res = thermal_chain(case, case.operating_point, sectors, ChainSettings(size_factor=3.0))
    rows = sector_rows(res, result)
    assert len(rows) > 20
    worst = max(rows, key=lambda r: r[3])
    assert worst[3] <= 1e-6, worst
    assert res.iterations == result.iterations


def test_deformation_table_quotes_the_signed_value_of_largest_magnitude(result):
    # The ring's flank moves away from its mate (negative along the whole flank): the table's
    # "FE largest" must be the most negative value (a signed max would quote the smallest
    # magnitude); sun and planet are positive, where it is the maximum. Reference: min/max of the
    # result's own arrays, taken here directly.
    from planetherm.validation.compare import FLANK_TITLES, deformation_rows

    rows = {r[0]: r for r in deformation_rows(result)}
    ring = result.gears["ring"].loaded_flanks["drive_flank"]
    assert np.all(ring.fe_normal_displacement_m < 0)
    assert rows[FLANK_TITLES[("ring", "drive_flank")]][1] == pytest.approx(ring.fe_normal_displacement_m.min() * 1e6)
    assert rows["ring (analytic: held by the housing)"][2] == pytest.approx(
        ring.analytic_held_normal_displacement_m.min() * 1e6)
    sun = result.gears["sun"].loaded_flanks["drive_flank"]
    assert rows[FLANK_TITLES[("sun", "drive_flank")]][1] == pytest.approx(sun.fe_normal_displacement_m.max() * 1e6)


def test_radial_profile_bins_and_area_mean_by_hand():
    """radial_profile on an annulus a = 20 mm … b = 50 mm meshed in 160 rings: 20 equal bins of
    width (b − a)/20, each bin's radius the mean of its nodes' radii (inside the bin), the value of
    f = r the same; _area_mean (the planet's mean temperature of the reference state) of the
    linear T = 300 + 1000 x + 2000 y K on the annulus is 300 K exactly (one-point rule exact for
    a linear field, centroid of the annulus at the origin)."""
    from types import SimpleNamespace

    from planetherm.fem.simple_meshes import annulus_mesh
    from planetherm.validation.thermal_chain import _area_mean, radial_profile

    a, b, n = 0.02, 0.05, 20
    mesh = annulus_mesh(a, b, 160)
    r = np.hypot(*mesh.p)
    rad, val = radial_profile(mesh, r, n_bins=n)
    assert rad.size == n
    width = (b - a) / n
    k = np.arange(n)
    assert np.all(rad >= a + k * width - 1e-12) and np.all(rad <= a + (k + 1) * width + 1e-12)
    np.testing.assert_allclose(val, rad, rtol=1e-12)
    heat = SimpleNamespace(temperature=lambda x: 300.0 + 1000.0 * x[0] + 2000.0 * x[1])
    # the polygonal annulus (n_theta nodes on each circle) has its centroid at the origin
    assert _area_mean(mesh, heat) == pytest.approx(300.0, abs=1e-9)


def test_a_cached_chain_of_another_layout_is_computed_again(case, tmp_path):
    """A cache entry under the chain's key whose flat form is of another layout (an old
    chain_result_format) is not an error and not a result: the sweep treats it as a miss."""
    from planetherm.case import OperatingPoint
    from planetherm.validation.cache import Cache
    from planetherm.validation.fields import FIELDS_STAGE
    from planetherm.validation.thermal_sweep import CHAIN_VERSION, _cached, _inputs, field_key

    cache = Cache(tmp_path)
    op = OperatingPoint(case.sweeps.torque_speed_rad_per_s, case.sweeps.speed_torque_n_m)
    settings = ChainSettings(size_factor=3.0)
    key = cache.key("thermal_chain", _inputs(case, op, settings), version=CHAIN_VERSION)
    cache.store("thermal_chain", key, {"chain_result_format": -1.0, "iterations": 3.0})
    fields = cache.paths(FIELDS_STAGE, field_key(case, op, settings, cache))[1]
    fields.parent.mkdir(parents=True, exist_ok=True)
    fields.write_text("{}")            # the fields are there: only the layout is wrong
    assert cache.load("thermal_chain", key) is not None
    assert _cached(case, op, settings, cache) is None
