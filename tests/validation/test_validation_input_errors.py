"""Clear errors of the validation package for bad settings and bad requests, each naming its field,
and both sides of the stated ranges (ChainSettings docstring: size_factor > 0, order 1 or 2,
tolerance_k > 0, model 'plane' | '3d', ring_mounting 'clamped' | 'radial')."""
import re

import numpy as np
import pytest
from skfem import MeshTri

import planetherm
from planetherm.errors import InputError
from planetherm.validation import chain_result as cr
from planetherm.validation.thermal_chain import ChainSettings, FacetMeanFlux, thermal_chain

from fake_chain_results import make_point


@pytest.mark.parametrize("kw, field, allowed", [
    (dict(model="2d"), "settings.model", "'plane' or '3d'"),
    (dict(ring_mounting="free"), "settings.ring_mounting", "'clamped' or 'radial'"),
    (dict(size_factor=0.0), "settings.size_factor", "> 0"),
    (dict(size_factor=-1.0), "settings.size_factor", "> 0"),
    (dict(size_factor=float("nan")), "settings.size_factor", "> 0"),
    (dict(order=3), "settings.order", "1 or 2"),
    (dict(order=0), "settings.order", "1 or 2"),
    (dict(tolerance_k=0.0), "settings.tolerance_k", "> 0"),
    (dict(tolerance_k=-0.01), "settings.tolerance_k", "> 0"),
])
def test_chain_settings_refuse_values_outside_their_range(kw, field, allowed):
    with pytest.raises(InputError, match=re.escape(field)) as exc:
        ChainSettings(**kw)
    assert exc.value.field == field and exc.value.allowed == allowed


@pytest.mark.parametrize("kw", [dict(model="plane"), dict(model="3d"), dict(ring_mounting="clamped"),
                                dict(ring_mounting="radial"), dict(size_factor=1e-12), dict(order=1),
                                dict(order=2), dict(tolerance_k=1e-300)])
def test_chain_settings_accept_the_edges_of_their_range(kw):
    s = ChainSettings(**kw)
    assert all(getattr(s, k) == v for k, v in kw.items())


class _Flux:
    """Minimal analytic flux: base radius, arc-length samples and a constant flux."""
    base_radius_m = 0.5

    def arc_length_m(self):
        return np.array([0.0, 1.0])

    flux_w_per_m2 = np.array([1.0, 1.0])


def test_facet_mean_flux_needs_per_tooth_flank_parts():
    mesh = MeshTri().refined(1)
    whole = mesh.with_boundaries({"drive_flank": lambda x: x[0] == 0.0})  # no "drive_flank_0"
    with pytest.raises(InputError, match=r"boundary = 'drive_flank' .* 'drive_flank_<i>'") as exc:
        FacetMeanFlux(whole, "drive_flank", _Flux())
    assert exc.value.field == "boundary"
    # with a per-tooth part the same flank is accepted
    FacetMeanFlux(mesh.with_boundaries({"drive_flank_0": lambda x: x[0] == 0.0}), "drive_flank", _Flux())


def test_analytic_fe_loop_that_does_not_converge_raises():
    """One pass of the loop starts from the oil inlet temperature for every body, so its change is
    the largest FE flank-bulk rise above the inlet: > 0.01 K at 5000 rpm, 100 N·m (the heat input is
    positive). With max_iterations = 1 the loop cannot converge and must say so."""
    from planetherm.validation.thermal_sweep import build_meshes

    case = planetherm.load_case()
    meshes = build_meshes(case.gearset, 4.0, sector=True)
    with pytest.raises(RuntimeError, match=r"did not converge in 1 iterations \(last change ([0-9.e+-]+) K > 0.01 K\)") \
            as exc:
        thermal_chain(case, case.operating_point, meshes, ChainSettings(size_factor=4.0, max_iterations=1))
    change = float(re.search(r"last change ([0-9.e+-]+) K", str(exc.value)).group(1))
    assert change > 0.01


def test_gear_circles_and_flanks_refuse_unknown_names():
    ring = make_point().gears["ring"]
    assert ring.circle_temperature_k("root") == 1.0
    with pytest.raises(InputError, match=r"where = 'base'") as exc:
        ring.circle_temperature_k("base")  # the ring has no base circle (GearResult docstring)
    # the allowed list names exactly the ring's circles that are set
    assert exc.value.allowed == "one of the ring's circles pitch, max, flank_mean, root, outer"
    with pytest.raises(InputError, match=r"flank = 'tip' is invalid: allowed 'drive_flank' or 'coast_flank'"):
        ring.flank_temperature("tip")
    r, t = ring.flank_temperature("coast_flank")
    assert r is ring.coast_flank_radius_m and t is ring.coast_flank_temperature_k


def test_stiffness_phase_is_uniform_on_one_mesh_period():
    """n samples of one period, endpoint excluded: k/n, k = 0..n-1 (MeshResult docstring)."""
    mesh = make_point(lengths={"stiffness_phase": 4}).meshes["sun_planet"]
    np.testing.assert_array_equal(mesh.stiffness_phase, [0.0, 0.25, 0.5, 0.75])


def test_field_units_of_the_small_classes():
    # the units declared in chain_result.py for ReferenceState (all K) and ChainResult's scalars
    assert cr.field_units(cr.ReferenceState) == {
        "assembly_temperature_k": "K", "carrier_temperature_k": "K", "housing_temperature_k": "K",
        "planet_mean_temperature_k": "K"}
    assert cr.field_units(cr.ChainResult) == {"iterations": "1", "loop_change_k": "K", "oil_temperature_k": "K"}


def test_from_flat_names_the_first_missing_required_entry():
    """The flat key template of LoadedFlank.heat_rate_w is 'heat_rate_{g}_{mesh}_w'; the sun's
    drive flank (mesh sun_planet) is the first part built, so an empty entry lacks
    'heat_rate_sun_sun_planet_w'."""
    with pytest.raises(cr.FlatFormatError, match=r"^flat chain result lacks 'heat_rate_sun_sun_planet_w'$"):
        cr.from_flat({"chain_result_format": cr.FLAT_FORMAT})
    flat = cr.to_flat(make_point())
    del flat["kc_pr"]  # MeshResult.stiffness_coupled_n_per_m of planet_ring
    with pytest.raises(cr.FlatFormatError, match=r"lacks 'kc_pr'"):
        cr.from_flat(flat)
    flat = cr.to_flat(make_point())
    del flat["T_sun_bore"]  # optional (default None): rebuilt as None, never an error
    assert cr.from_flat(flat).gears["sun"].bore_temperature_k is None


def test_thermal_factory_refuses_an_unknown_reading():
    from planetherm.validation.dynamics_stage import READINGS, ThermalSweepFactory

    with pytest.raises(InputError, match=r"reading = 'hot' is invalid: allowed study \| backlash \| physical"):
        ThermalSweepFactory(None, "omega", (1.0, 2.0), (), reading="hot")
    for rd in READINGS:
        assert ThermalSweepFactory(None, "omega", (1.0, 2.0), (), reading=rd).reading == rd


def test_meshstudy_needs_three_size_factors(tmp_path):
    from planetherm.validation.meshstudy import run_meshstudy

    with pytest.raises(InputError, match=r"size_factors = \(2.0, 1.0\) is invalid: allowed at least three"):
        run_meshstudy(None, tmp_path / "out", size_factors=(2.0, 1.0))
    assert not (tmp_path / "out").exists()  # refused before any work


class _Rep:
    def __init__(self):
        self.calls = []

    def text(self, *a, **k):
        self.calls.append(("text", a))

    def table(self, *a, **k):
        self.calls.append(("table", a))


def test_validity_paragraph_without_warnings_says_every_model_was_in_its_domain():
    from planetherm.validation.validity import add_to_report

    rep = _Rep()
    add_to_report(rep, [])
    assert rep.calls == [("text", ("Model validity: every fitted model and correlation was used inside the domain "
                                   "its source states.",))]
    rep = _Rep()
    add_to_report(rep, ["W: fit outside"])
    assert [c[0] for c in rep.calls] == ["text", "table"] and rep.calls[1][1][1] == [["W: fit outside"]]
