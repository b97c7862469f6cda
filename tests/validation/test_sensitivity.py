"""The sensitivity options reach the models with their documented closed forms."""
import dataclasses

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.validation.sensitivity import INPUTS, variants


@pytest.fixture(scope="module")
def case():
    return planetherm.load_case()


def test_every_input_has_two_ends_and_applies(case):
    vs = variants(case)
    # both ends of the five numeric inputs; one alternative for the two choices whose other end is
    # the reference case's own (volume-weighted mist, pitch-radius length)
    assert {v.input for v in vs} == set(INPUTS) and len(vs) == 2 * len(INPUTS) - 2
    for v in vs:
        assert getattr(getattr(v.apply(case), v.section), v.key) == v.value


def test_convection_factor_and_flank_length(case):
    w = case.operating_point.sun_speed_rad_per_s
    h0 = an.case_flank_htc(case, "sun", sun_speed_rad_per_s=w)
    twice = dataclasses.replace(case, model=dataclasses.replace(case.model, convection_factor=2.0))
    assert an.case_flank_htc(twice, "sun", sun_speed_rad_per_s=w) == pytest.approx(2 * h0, rel=1e-12)
    assert an.case_end_face_htc(twice, "sun", 0.02, w) == pytest.approx(2 * an.case_end_face_htc(case, "sun", 0.02, w),
                                                                         rel=1e-12)
    # Handschuh h = 0.228 Re^0.731 Pr^(1/3) k/L with Re = uL/ν: h ∝ L^(0.731 − 1) at fixed u
    depth = dataclasses.replace(case, model=dataclasses.replace(case.model, flank_length_scale="tooth_depth"))
    gs = case.gearset
    ratio = (2.25 * gs.module_m) / (0.5 * gs.module_m * gs.z_sun)
    assert an.case_flank_htc(depth, "sun", sun_speed_rad_per_s=w) == pytest.approx(h0 * ratio ** -0.269, rel=1e-12)


def test_dilute_mist_rule_is_einstein_and_maxwell():
    oil = an.FluidProperties("oil", 343.15, 860.0, 0.02, 2000.0, 0.13)
    air = an.air_properties(343.15)
    phi = 0.01
    m = an.mist_properties(oil, air, phi, rule="dilute")
    assert m.dynamic_viscosity_pa_s == pytest.approx(air.dynamic_viscosity_pa_s * 1.025, rel=1e-12)  # Einstein 1906
    ka, ko = air.conductivity_w_per_m_k, 0.13
    maxwell = ka * (ko + 2 * ka + 2 * phi * (ko - ka)) / (ko + 2 * ka - phi * (ko - ka))  # Maxwell 1873
    assert m.conductivity_w_per_m_k == pytest.approx(maxwell, rel=1e-12)
    vol = an.mist_properties(oil, air, phi, rule="volume")
    assert vol.dynamic_viscosity_pa_s == pytest.approx(phi * 0.02 + (1 - phi) * air.dynamic_viscosity_pa_s, rel=1e-12)


def test_friction_factor_scales_the_heat_input(case):
    # q = γ μ p v_s (model.md §3) is linear in μ at fixed temperatures: heat rate × 1.3 exactly
    mats = an.case_materials(case)
    w, t = case.operating_point.sun_speed_rad_per_s, 100.0
    q0 = an.flank_heat_fluxes(case.gearset, mats, case.lubricant, w, t, n_per_segment=50)
    q1 = an.flank_heat_fluxes(case.gearset, mats, case.lubricant, w, t, n_per_segment=50, friction_factor=1.3)
    for key in q0:
        assert q1[key].heat_rate_w() == pytest.approx(1.3 * q0[key].heat_rate_w(), rel=1e-12)


@pytest.mark.slow
def test_verdict_sensitivity_lists_exactly_the_changed_verdicts(case, tmp_path):
    from planetherm.validation.pipeline import PROFILES
    from planetherm.validation.sensitivity import verdict_sensitivity

    out = verdict_sensitivity(case, tmp_path, profile=PROFILES["quick"], inputs=["damping ratio"], workers=2)
    assert [v["end"] for v in out["variants"]] == ["ζ 0.025", "ζ 0.10"]
    for v in out["variants"]:
        assert all(len(v["verdicts"][rd]) == 14 for rd in ("study", "backlash", "physical"))
        # damping enters the dynamics only: the claims on the thermal chain (T, D, B, K) keep their
        # verdicts, and every listed flip is a verdict that differs from the base
        for rd in out["base"]:
            for c in out["base"][rd]:
                if c[0] in "TDBK":
                    assert v["verdicts"][rd][c] == out["base"][rd][c]
        for rd, c, old, new in v["flips"]:
            assert old == out["base"][rd][c] and new == v["verdicts"][rd][c] and old != new
    assert (tmp_path / "sensitivity.json").is_file()


def test_every_reference_output_reads_its_own_quantity_in_its_unit():
    """OUTPUTS on a hand-made result whose every quantity is a distinct number: each label must
    give its own quantity, converted to its unit by hand (K → °C: − 273.15; m → µm: × 1e6;
    N/m → N/µm: × 1e−6), so a swapped mesh or gear or a wrong factor shows."""
    from types import SimpleNamespace

    from planetherm.validation.sensitivity import OUTPUTS

    gears = {g: SimpleNamespace(flank_mean_temperature_k=t) for g, t in
             (("sun", 363.15), ("planet", 350.15), ("ring", 345.15))}
    meshes = {"sun_planet": SimpleNamespace(backlash_change_m=np.array([1e-6, -5.5e-6, 2e-6]),
                                            stiffness_hot_n_per_m=6.0e8, stiffness_coupled_n_per_m=2.9e8),
              "planet_ring": SimpleNamespace(backlash_change_m=np.array([-1e-6, 2.25e-6]),
                                             stiffness_hot_n_per_m=7.5e8, stiffness_coupled_n_per_m=4.9e8)}
    r = SimpleNamespace(gears=gears, meshes=meshes)
    expected = {"sun flank temperature": ("°C", 90.0), "planet flank temperature": ("°C", 77.0),
                "ring flank temperature": ("°C", 72.0), "max |Δj| SP": ("µm", 5.5),
                "max |Δj| PR": ("µm", 2.25), "k_m(E(T)) SP": ("N/µm", 600.0),
                "k_m(E(T)) PR": ("N/µm", 750.0), "coupled k_c SP": ("N/µm", 290.0),
                "coupled k_c PR": ("N/µm", 490.0)}
    assert set(OUTPUTS) == set(expected)
    for label, (unit, value) in expected.items():
        assert OUTPUTS[label][0] == unit
        assert OUTPUTS[label][1](r) == pytest.approx(value, rel=1e-12), label
