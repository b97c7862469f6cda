"""The dynamics stage's wiring: readings, Ω mapping without clamping, equal-heating limit."""
import dataclasses
import math

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.case import rpm_to_rad_per_s
from planetherm.dynamics import PlanetarySweep, steady_response
from planetherm.errors import InputError
from planetherm.validation.dynamics_stage import (READINGS, ThermalSweepFactory, extension_speeds,
                                                  original_parameters, thermal_tables)
from planetherm.validation.chain_result import ChainResult, MeshResult
from planetherm.validation.thermal_sweep import ThermalSweep

GEARS = ("sun", "planet", "ring")


def _analytic_point(case, mats, dt, torque=100.0):
    """The parts of a thermal-chain result the dynamics use, from the analytic models at a uniform
    rise dt (K) of every body, carrier and housing (no FE needed for this limit)."""
    gs, alpha = case.gearset, mats["sun"].thermal_expansion_per_k
    held = dict(ring_boundary="outer_fixed", housing_delta_t_k=dt, housing_expansion_per_k=alpha,
                carrier_delta_t_k=dt, carrier_expansion_per_k=alpha)
    t = {g: case.thermal_state.assembly_temperature_k + dt for g in GEARS}
    meshes = {}
    for mesh in ("sun_planet", "planet_ring"):
        cold = an.mesh_stiffness_cycle(gs, mesh, mats)
        hot = an.mesh_stiffness_cycle(gs, mesh, mats, temperature_k=t)
        cs = an.coupled_mesh_stiffness(gs, mesh, mats, {g: dt for g in GEARS}, torque, bulk_temperature_k=t, **held)
        te = an.thermal_transmission_error(gs, mesh, mats, {g: dt for g in GEARS}, torque, bulk_temperature_k=t,
                                           harmonics=10, **held)
        meshes[mesh] = filled(MeshResult, mesh=mesh, stiffness_cold_n_per_m=cold.mean_n_per_m,
                              stiffness_cold_cos_n_per_m=cold.cosine_n_per_m, stiffness_cold_sin_n_per_m=cold.sine_n_per_m,
                              stiffness_hot_n_per_m=hot.mean_n_per_m, stiffness_hot_cos_n_per_m=hot.cosine_n_per_m,
                              stiffness_hot_sin_n_per_m=hot.sine_n_per_m, half_backlash_cold_m=cs.nominal_half_backlash_m,
                              half_backlash_hot_m=cs.hot_half_backlash_m,
                              stiffness_thermal_n_per_m=float(np.mean(cs.thermal_stiffness_n_per_m)),
                              te_cos_m=te.cosine_m, te_sin_m=te.sine_m)
    return filled(ChainResult, meshes=meshes)


def filled(cls, **given):
    """A result dataclass with ``given`` fields and NaN in every other required one (unused here)."""
    rest = {f.name: np.nan for f in dataclasses.fields(cls) if f.name not in given
            and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING}
    return cls(**rest, **given)


def with_meshes(point, **fields):
    """``point`` with the same ``fields`` replaced in both meshes."""
    return dataclasses.replace(point, meshes={m: dataclasses.replace(r, **fields) for m, r in point.meshes.items()})


@pytest.fixture(scope="module")
def limit():
    # E independent of T (k_E = 0) so that a uniform rise changes nothing but the size of the set
    case = planetherm.load_case()
    case = dataclasses.replace(case, material=dataclasses.replace(case.material, youngs_modulus_temp_coef_per_k=0.0))
    mats = an.case_materials(case)
    dt = 50.0
    pt = _analytic_point(case, mats, dt)
    speeds = (rpm_to_rad_per_s(1000.0), rpm_to_rad_per_s(60000.0))
    sweep = ThermalSweep("speed", np.array(speeds), (pt, pt))
    base = original_parameters(case, pt, 100.0)
    return case, mats, dt, base, sweep


def test_equal_uniform_heating_physical_system_is_the_original_scaled(limit):
    # model.md §8: a uniform rise ΔT of everything is a homothety: e_T ≡ 0, b → b(1 + αΔT), same k.
    # The physical system must then move exactly as the original one with its backlash scaled.
    case, mats, dt, base, sweep = limit
    alpha = mats["sun"].thermal_expansion_per_k
    fac = ThermalSweepFactory(base, "omega", tuple(sweep.x), thermal_tables(sweep), "physical")
    scaled = dataclasses.replace(base, sun_planet=dataclasses.replace(
        base.sun_planet, half_backlash_m=base.sun_planet.half_backlash_m * (1 + alpha * dt)),
        planet_ring=dataclasses.replace(base.planet_ring, half_backlash_m=base.planet_ring.half_backlash_m * (1 + alpha * dt)))
    omega = 0.3
    a = steady_response(fac(omega), n_transient=150, n_record=20)
    b = steady_response(PlanetarySweep(scaled, "omega")(omega), n_transient=150, n_record=20)
    # the TE Fourier terms of the thermal system are round-off (~1e-18 m against b_c ~ 5e-5 m)
    assert np.allclose(a.strobe, b.strobe, rtol=1e-7, atol=1e-9)
    assert a.lle_per_period == pytest.approx(b.lle_per_period, abs=1e-6)
    assert a.motion.label == b.motion.label


def test_thermal_factories_never_clamp(limit):
    case, mats, dt, base, sweep = limit
    for reading in READINGS:
        fac = ThermalSweepFactory(base, "omega", tuple(sweep.x), thermal_tables(sweep), reading)
        inside = base.omega_from_sun_speed(rpm_to_rad_per_s(30000.0))
        fac.parameters(inside)
        for outside in (base.omega_from_sun_speed(rpm_to_rad_per_s(900.0)),
                        base.omega_from_sun_speed(rpm_to_rad_per_s(61000.0))):
            with pytest.raises(InputError, match="never held beyond"):
                fac.parameters(outside)


def test_thermal_factory_accepts_its_ends_to_round_off_only(limit):
    """Values at the ends of the thermal data are accepted to a relative 1e-9 (the Ω of an end
    speed recomputed through ω_n differs in the last bits), values a relative 1e-8 beyond are not.
    A torque sweep over 100–360 N·m: 100(1 − 5e-10) and 360(1 + 5e-10) N·m are inside."""
    case, mats, dt, base, sweep = limit
    tsweep = ThermalSweep("torque", np.array([100.0, 360.0]), sweep.points)
    fac = ThermalSweepFactory(base, "torque", tuple(tsweep.x), thermal_tables(tsweep), "backlash")
    assert fac.operating_value(100.0 * (1 - 5e-10)) == 100.0 * (1 - 5e-10)
    assert fac.operating_value(360.0 * (1 + 5e-10)) == 360.0 * (1 + 5e-10)
    for outside in (100.0 * (1 - 1e-8), 360.0 * (1 + 1e-8)):
        with pytest.raises(InputError, match="never held beyond"):
            fac.operating_value(outside)


def test_thermal_factory_sweeps_omega_or_torque_in_one_of_the_readings(limit):
    case, mats, dt, base, sweep = limit
    for parameter, reading, field in (("speed", "study", "parameter"), ("load", "study", "parameter"),
                                      ("omega", "hot", "reading")):
        with pytest.raises(InputError, match=field):
            ThermalSweepFactory(base, parameter, tuple(sweep.x), thermal_tables(sweep), reading)


def test_thermal_factory_cannot_change_after_its_cache_key_is_taken(limit):
    # the dynamics stage keys a sweep's checkpoints by repr(factory) before the sweep runs; a
    # factory that could be changed afterwards would file its points under another system's key
    case, mats, dt, base, sweep = limit
    fac = ThermalSweepFactory(base, "omega", tuple(sweep.x), thermal_tables(sweep), "backlash")
    with pytest.raises(dataclasses.FrozenInstanceError):
        fac.reading = "physical"
    assert fac == ThermalSweepFactory(base, "omega", tuple(sweep.x), thermal_tables(sweep), "backlash")


def test_extension_speeds_cover_the_omega_range(limit):
    case, mats, dt, base, sweep = limit
    speeds = np.array(case.sweeps.speed_rad_per_s)
    ext = extension_speeds(base, speeds, 0.01, 2.0)
    allw = np.sort(np.concatenate([speeds, ext]))
    # Ω = ω_m/ω_n with ω_m = z_r ω_s/(1 + z_r/z_s) (model.md §1): the grid reaches both Ω limits
    w_n = base.natural_frequency_rad_per_s
    omega = allw * case.gearset.z_ring / (1 + case.gearset.z_ring / case.gearset.z_sun) / w_n
    assert omega[0] == pytest.approx(0.01, rel=1e-12) and omega[-1] == pytest.approx(2.0, rel=1e-12)
    # the added speeds step geometrically by at most 1.3 beyond each end of the case's grid
    for part in (allw[allw >= speeds.max()], allw[allw <= speeds.min()]):
        assert part.size >= 2 and np.all(part[1:] / part[:-1] <= 1.3 * (1 + 1e-12))


def test_no_speed_is_added_above_data_whose_lowest_speed_is_the_top_of_the_omega_range(limit):
    """An Ω range [Ω_a, Ω_b] whose top maps exactly onto the lowest computed speed needs speeds
    below the data only: from ω_lo down to ω(Ω_a) in geometric steps of at most 1.3, none above."""
    case, mats, dt, base, sweep = limit
    lo = base.sun_speed_from_omega(0.5)
    ext = extension_speeds(base, np.array([lo, 2 * lo, 3 * lo]), 0.2, 0.5)
    w_a = base.sun_speed_from_omega(0.2)
    n = math.ceil(math.log(lo / w_a) / math.log(1.3))  # 0.5/0.2 = 2.5: ln 2.5/ln 1.3 = 3.49 → 4 steps
    assert n == 4 and ext == pytest.approx(sorted(lo * (w_a / lo) ** (i / n) for i in range(1, n + 1)), rel=1e-12)


def test_backlash_shift_does_not_relabel_the_planetary_motion():
    # Ω = 0.1 of the reference set with the run's [dynamics] (5 µm TE): period-1, no back contact,
    # the SP mesh's min δ − b = 0.024 b_c (just outside the grazing band of 0.02 b_c). Tripling both
    # backlashes with the scales (k̄, b_c) fixed shifts every δ by the change of b and leaves δ − b,
    # hence the motion, the same (the coordinates absorb a constant, model.md §9): the impact states
    # may not change. (A band of 2 % of the backlash itself would call the tripled SP mesh grazing.)
    from planetherm.dynamics import planetary_system

    case = planetherm.load_case()
    mats = an.case_materials(case)
    base = dataclasses.replace(original_parameters(case, _analytic_point(case, mats, 0.0), 100.0), omega=0.1)
    wide = dataclasses.replace(base, **{m: dataclasses.replace(getattr(base, m), half_backlash_m=3 * getattr(base, m).half_backlash_m)
                                        for m in ("sun_planet", "planet_ring")})
    a = steady_response(planetary_system(base), n_transient=200, n_record=30)
    b = steady_response(planetary_system(wide), n_transient=200, n_record=30)
    bc = base.reference_length
    for mesh in ("sun_planet", "planet_ring"):
        shift = 2 * getattr(base, mesh).half_backlash_m / bc
        sa, sb = a.impacts[mesh], b.impacts[mesh]
        assert [s.state for s in sa] == [s.state for s in sb]
        assert all(s.back_contact == 0 for s in sa + sb)
        assert np.allclose([s.min_deflection + shift for s in sa], [s.min_deflection for s in sb], atol=1e-6)
    assert {s.state for s in a.impacts["sun_planet"]} == {"none"}


def _two_point_sweep(base_point):
    """Two operating points with distinct, hand-chosen thermal data (SI)."""
    pts = []
    for hb, km, kc1, kt, te1 in ((40e-6, 5.0e8, 1.0e7, 1.0e9, 1.0e-7), (50e-6, 6.0e8, 2.0e7, 2.0e9, 3.0e-7)):
        pts.append(with_meshes(base_point, half_backlash_hot_m=hb, stiffness_hot_n_per_m=km,
                               stiffness_hot_cos_n_per_m=np.array([kc1]), stiffness_hot_sin_n_per_m=np.array([0.0]),
                               stiffness_thermal_n_per_m=kt, te_cos_m=np.array([te1]), te_sin_m=np.array([0.0])))
    return pts


def test_each_reading_receives_its_quantities_at_its_operating_point(limit):
    # Ω → sun speed ω_s = Ω ω_n (1 + z_r/z_s)/z_r (model.md §9); choose Ω at a quarter of the way
    # between the two computed speeds, so every table value is 0.75·first + 0.25·second
    case, mats, dt, base, _ = limit
    w1, w2 = rpm_to_rad_per_s(4000.0), rpm_to_rad_per_s(8000.0)
    pts = _two_point_sweep(_analytic_point(case, mats, 0.0))
    sweep = ThermalSweep("speed", np.array([w1, w2]), tuple(pts))
    gs = case.gearset
    w = 0.75 * w1 + 0.25 * w2
    omega = w * gs.z_ring / (1 + gs.z_ring / gs.z_sun) / base.natural_frequency_rad_per_s
    hb, km, kc1, kt, te1 = 42.5e-6, 5.25e8, 1.25e7, 1.25e9, 1.5e-7
    phases = np.linspace(0, 1, 9, endpoint=False)
    k_hot = km + kc1 * np.cos(2 * np.pi * phases)
    static = case.dynamics.transmission_error_m
    for reading, k_expect, te_expect in (("study", 1 / (1 / k_hot + 1 / kt), static),
                                         ("backlash", k_hot, static),
                                         ("physical", k_hot, static - te1)):
        p = ThermalSweepFactory(base, "omega", tuple(sweep.x), thermal_tables(sweep), reading).parameters(omega)
        for mesh in (p.sun_planet, p.planet_ring):
            assert mesh.half_backlash_m == pytest.approx(hb, rel=1e-12)
            # the series form is sampled at 257 phases and interpolated linearly: error ≤ (2π/256)²/8
            # of the cosine term's amplitude (≈ 2e-6 of k here); the Fourier forms are exact
            rtol = 1e-5 if reading == "study" else 1e-12
            assert np.allclose(mesh.stiffness(phases), k_expect, rtol=rtol)
            assert mesh.transmission_error_cos_m[0] == pytest.approx(te_expect, rel=1e-12)
        assert p.omega == pytest.approx(omega, rel=1e-12)


def test_planet_mean_carrier_and_sweep_helpers():
    from planetherm.case import ThermalState
    from planetherm.validation.dynamics_stage import merge_sweeps, rich_omega

    st = ThermalState(carrier_temperature_k="planet_mean", housing_temperature_k=330.0)
    assert st.resolve("carrier", 343.15, 351.0) == 351.0 and st.resolve("housing", 343.15, 351.0) == 330.0
    with pytest.raises(InputError, match="planet temperature"):
        st.resolve("carrier", 343.15)
    a = ThermalSweep("speed", np.array([1.0, 3.0]), ({"k": 1}, {"k": 3}))
    m = merge_sweeps(a, [{"k": 2}, {"k": 0}], [2.0, 0.5])
    assert list(m.x) == [0.5, 1.0, 2.0, 3.0] and [p["k"] for p in m.points] == [0, 1, 2, 3]

    class Res:  # the largest LLE inside [lo, hi], not outside
        values = np.array([0.1, 0.5, 0.9, 1.5])
        lle_per_period = np.array([0.3, 0.05, 0.2, 0.9])
    assert rich_omega(Res, 0.2, 1.0) == 0.9
    with pytest.raises(InputError):
        rich_omega(Res, 2.0, 3.0)


def test_restricted_thermal_diagram_gives_inconclusive_not_holds():
    # thermal_omega = "restrict": the thermal diagram covers Ω ≤ 0.6 of an original diagram over
    # 0.1–2.0 that is chaotic at Ω = 1.5. N1, N3 and N4 need the uncovered range: inconclusive.
    from types import SimpleNamespace

    from planetherm.validation.pipeline_report import dynamics_claims

    def res(values, motion, lle, impact=0):
        n = len(values)
        return SimpleNamespace(values=np.asarray(values, float), motion=list(motion), lle_per_period=np.asarray(lle, float),
                               impact_code=np.full((n, 2), impact))
    om = np.linspace(0.1, 2.0, 20)
    orig = res(om, ["P1"] * 10 + ["QP"] * 4 + ["C"] * 6, [0.0] * 14 + [0.2] * 6)
    therm = res(om[om <= 0.6], ["P1"] * int(np.sum(om <= 0.6)), [0.0] * int(np.sum(om <= 0.6)))
    tq = res([100.0, 200.0, 300.0], ["P1", "QP", "P1"], [0, 0, 0])
    results = {"omega_original": orig, "torque_original": tq, "torque_rich_original": tq}
    for rd in READINGS:
        results.update({f"omega_{rd}": therm, f"torque_{rd}": tq, f"torque_rich_{rd}": tq})
    dyn = SimpleNamespace(results=results, omega_rich=0.5)
    by_id = {r.id: r for r in dynamics_claims(dyn, "physical")}
    for cid in ("N1", "N2", "N3", "N4"):
        assert by_id[cid].verdict == "inconclusive", cid


def test_thermal_map_cells_are_the_readings_systems_at_their_operating_point(limit):
    # a map cell (speed, torque) of a reading = the reading's torque-sweep system at that speed's Ω,
    # with every table interpolated in speed first (hand-built two-speed grid, one torque row per
    # torque); outside the grid's speeds the cell raises (no clamping)
    from planetherm.validation.operating_maps import ThermalMapFactory

    case, mats, dt, base, _ = limit
    w1, w2 = rpm_to_rad_per_s(4000.0), rpm_to_rad_per_s(8000.0)
    pts = _two_point_sweep(_analytic_point(case, mats, 0.0))
    tables = thermal_tables(ThermalSweep("speed", np.array([w1, w2]), tuple(pts)))
    fac = ThermalMapFactory(base, (w1, w2), (100.0, 300.0), ((100.0, tables), (300.0, tables)), "physical")
    w = 0.75 * w1 + 0.25 * w2
    p = fac(w, 200.0).params
    assert p.omega == pytest.approx(base.omega_from_sun_speed(w), rel=1e-12)
    assert p.sun_torque_n_m == 200.0
    assert p.sun_planet.half_backlash_m == pytest.approx(42.5e-6, rel=1e-12)
    assert p.sun_planet.transmission_error_cos_m[0] == pytest.approx(case.dynamics.transmission_error_m - 1.5e-7, rel=1e-12)
    with pytest.raises(InputError):
        fac(rpm_to_rad_per_s(9000.0), 200.0)
    # the grid's own end speeds are inside (to a relative 1e-9, round-off of rpm → rad/s), a
    # relative 1e-6 beyond either end is not
    for end, step in ((w1, -1e-6), (w2, 1e-6)):
        assert fac(end, 200.0).params.omega == pytest.approx(base.omega_from_sun_speed(end), rel=1e-12)
        with pytest.raises(InputError, match="map speed"):
            fac(end * (1 + step), 200.0)
