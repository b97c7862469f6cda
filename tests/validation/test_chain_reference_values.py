"""Reference values for every stage of the thermal chain, from outside the code under test.

Two operating points: the study's reference point (5000 rpm, 100 N·m, the case as shipped) and a
second one (12 500 rpm, 220 N·m) on a case with an aluminium carrier (α_c = 23e-6 1/K) and a
cast-iron housing (α_h = 10.5e-6 1/K), so that the carrier and housing terms differ from the
gears'. Every chain call has an explicit ``size_factor`` so that a change of the default mesh does
not move these references. The hand calculations live in ``chain_reference.py`` (sources there);
each tolerance is derived next to its assertion.
"""
import dataclasses
import math

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.case import rpm_to_rad_per_s
from planetherm.geometry import gear_radii, involute
from planetherm.validation.thermal_chain import ChainSettings, FacetMeanFlux, thermal_chain
from planetherm.validation.thermal_sweep import build_meshes

import chain_reference as ref

GEARS = ("sun", "planet", "ring")
SIZE_FACTOR = 3.0   # explicit: the references below must not move with the default mesh
SETTINGS = ChainSettings(size_factor=SIZE_FACTOR, conversion=0.95, friction="iso_ts_6336_20")
LOADED = {"sun": {"drive_flank": ("sun", "sun_planet")},
          "planet": {"drive_flank": ("planet", "sun_planet"), "coast_flank": ("planet", "planet_ring")},
          "ring": {"drive_flank": ("ring", "planet_ring")}}


def _second_case(case):
    st = dataclasses.replace(case.thermal_state, carrier_expansion_per_k=23.0e-6, housing_expansion_per_k=10.5e-6)
    op = dataclasses.replace(case.operating_point, sun_speed_rad_per_s=rpm_to_rad_per_s(12500.0), sun_torque_n_m=220.0)
    return dataclasses.replace(case, thermal_state=st, operating_point=op)


@pytest.fixture(scope="module")
def cases():
    case = planetherm.load_case()
    return {"reference": case, "second": _second_case(case)}


@pytest.fixture(scope="module")
def meshes(cases):
    return build_meshes(cases["reference"].gearset, SIZE_FACTOR)


@pytest.fixture(scope="module")
def chains(cases, meshes):
    return {k: thermal_chain(c, c.operating_point, meshes, SETTINGS) for k, c in cases.items()}


def _heat_rate(res, gear, mesh):
    """The chain's analytic heat rate (W) into the flank of ``gear`` that works in ``mesh``."""
    (flank,) = [f for f in res.gears[gear].loaded_flanks.values() if f.mesh == mesh]
    return flank.heat_rate_w


def _radii(gs):
    return {g: gear_radii(gs, g) for g in GEARS}


# ---------------------------------------------------------------------------------------------
# convection
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("point", ["reference", "second"])
@pytest.mark.parametrize("gear", GEARS)
def test_convection_coefficients_from_textbook_properties(cases, point, gear):
    # Reference: the correlations with the mist of Incropera's air (Table A.4) and the data
    # sheet's oil (ASTM D341). Tolerance: first-order propagation of the difference between two
    # textbook air sources (Incropera's table vs White's Sutherland laws) through each
    # correlation's property exponents, ×1.25 (chain_reference.property_tolerance; ≈ 0.2–0.3 %).
    case = cases[point]
    gs, lub = case.gearset, case.lubricant
    w_s = case.operating_point.sun_speed_rad_per_s
    t = lub.inlet_temperature_k
    p_inc, p_white = ref.mist(lub, t, ref.air_incropera), ref.mist(lub, t, ref.air_white)
    rad = gear_radii(gs, gear)
    omega = ref.body_spin(w_s, gs, gear)
    inner = gs.bore_radius_sun_m if gear == "sun" else gs.bore_radius_planet_m if gear == "planet" else rad.tip_m
    outer = gs.ring_outer_radius_m if gear == "ring" else rad.tip_m
    r = np.linspace(inner, outer, 5)
    # end faces: every radius of these bodies lies below the transition radius r_c = √(Re_c ν/ω),
    # Re_c = 2.5e5 (≥ 0.06 m even for the sun at 12 500 rpm), so the laminar branch applies
    # (checked here by hand, not taken from the code)
    nu = p_inc[2] / p_inc[0]
    assert np.all(r < math.sqrt(2.5e5 * nu / omega))
    h_face = ref.disc_h_laminar(p_inc, omega)
    tol = ref.property_tolerance("laminar", p_inc, p_white)
    assert np.allclose(an.case_end_face_htc(case, gear, r, w_s), h_face, rtol=tol, atol=0)
    # flanks: u = ω r, L = the gear's pitch radius (the case's flank_length_scale)
    h_flank = ref.flank_h(p_inc, omega * r, rad.pitch_m)
    tol = ref.property_tolerance("flank", p_inc, p_white)
    assert np.allclose(an.case_flank_htc(case, gear, r, w_s), h_flank, rtol=tol, atol=0)


def test_disc_correlation_branches_with_given_properties():
    # the laminar/turbulent formulas and the transition radius, fed the same property numbers:
    # Dorfman (1963) as written in chain_reference, exact to round-off
    rho, cp, mu, k = 9.5, 1850.0, 1.9e-4, 0.0305
    fluid = an.FluidProperties("mist", 343.15, rho, mu, cp, k)
    omega, r = 2000.0, np.array([0.02, 0.06, 0.1])
    assert an.disc_htc_laminar(omega, fluid) == pytest.approx(ref.disc_h_laminar((rho, cp, mu, k), omega), rel=1e-12)
    assert np.allclose(an.disc_htc_turbulent(omega, r, fluid), ref.disc_h_turbulent((rho, cp, mu, k), omega, r), rtol=1e-12)
    r_c = math.sqrt(2.5e5 * (mu / rho) / omega)
    assert an.disc_transition_radius_m(omega, fluid) == pytest.approx(r_c, rel=1e-12)
    local = an.end_face_htc(omega, r, fluid, "local")
    expect = np.where(r < r_c, ref.disc_h_laminar((rho, cp, mu, k), omega), ref.disc_h_turbulent((rho, cp, mu, k), omega, r))
    assert np.allclose(local, expect, rtol=1e-12)
    assert an.flank_htc(np.array([5.0]), 0.03, fluid)[0] == pytest.approx(ref.flank_h((rho, cp, mu, k), 5.0, 0.03), rel=1e-12)


# ---------------------------------------------------------------------------------------------
# friction coefficient, friction power, heat input
# ---------------------------------------------------------------------------------------------
def _hand_mu(case, mesh, t_oil):
    gs, lub = case.gearset, case.lubricant
    radii = _radii(gs)
    line = ref.Line(gs, mesh, radii)
    w = ref.carrier_frame_spins(case.operating_point.sun_speed_rad_per_s, gs.z_sun, gs.z_planet, gs.z_ring)
    rho1, rho2 = line.rho1(line.s_c), line.rho2(line.s_c)
    v_sum = abs(w[line.g1]) * rho1 + abs(w[line.g2]) * rho2
    rho_red = rho1 * rho2 / ((rho2 - rho1) if line.internal else (rho1 + rho2))
    f_n = case.operating_point.sun_torque_n_m / (gs.n_planets * radii["sun"].base_m)
    # d_1: the reference diameter of the pinion, the smaller gear of the pair (sun; planet in PR)
    d1 = 2 * radii[line.g1].pitch_m
    return ref.iso_friction(f_n / gs.face_width_m, v_sum, rho_red, ref.oil_viscosity_pa_s(lub, t_oil),
                            case.material.surface_roughness_ra_m, d1)


@pytest.mark.parametrize("point", ["reference", "second"])
@pytest.mark.parametrize("mesh", ["sun_planet", "planet_ring"])
def test_iso_friction_coefficient_by_hand(cases, point, mesh):
    # ISO/TS 6336-20 by hand at the oil inlet temperature; same formula and inputs: round-off only
    case = cases[point]
    st = an.mesh_contact_state(case.gearset, mesh, an.case_materials(case), case.lubricant,
                               case.operating_point.sun_speed_rad_per_s, case.operating_point.sun_torque_n_m,
                               oil_temperature_k=case.lubricant.inlet_temperature_k)
    assert st.friction_coefficient[0] == pytest.approx(_hand_mu(case, mesh, case.lubricant.inlet_temperature_k), rel=1e-9)


def _trapezoid_bound(line, f, n_per_segment):
    """Bound on the trapezoid rule's error over the four pieces A–B–C–D–E with n samples each:
    Σ (b − a) h²/12 max|f''| (f'' by differences on a fine grid of the piece)."""
    total = 0.0
    k = line.knots()
    for a, b in zip(k[:-1], k[1:]):
        x = np.linspace(a + 1e-9 * (b - a), b - 1e-9 * (b - a), 2001)
        d2 = np.abs(np.diff(f(x), 2)) / (x[1] - x[0]) ** 2
        h = (b - a) / (n_per_segment - 1)
        total += (b - a) * h ** 2 / 12 * float(np.max(d2))
    return total


@pytest.mark.parametrize("point", ["reference", "second"])
def test_friction_power_and_heat_input_by_gauss_quadrature(cases, chains, point):
    # Heat into each gear = γ N P̄_i, P̄_i the Blok part of the mesh's mean friction power
    # (hand Gauss quadrature over the path, chain_reference.mesh_friction), μ by hand at the
    # chain's converged contact-oil temperature. The code samples each piece of the path at
    # 200 points (trapezoid in the arc length): tolerance = that rule's error bound.
    case, res = cases[point], chains[point]
    gs = case.gearset
    radii = _radii(gs)
    w_s, torque = case.operating_point.sun_speed_rad_per_s, case.operating_point.sun_torque_n_m
    gamma, n = SETTINGS.conversion, gs.n_planets
    # the contact oil is at the mean flank temperature of the three bodies (thermal_chain's
    # docstring); at convergence the last iteration's value differs from the final mean by less
    # than the loop tolerance (0.01 K), and it lies well above the inlet temperature
    mean_flank = float(np.mean([res.gears[g].flank_mean_temperature_k for g in GEARS]))
    assert abs(res.oil_temperature_k - mean_flank) <= SETTINGS.tolerance_k
    assert res.oil_temperature_k > case.lubricant.inlet_temperature_k + 1.0
    total = 0.0
    for mesh in ("sun_planet", "planet_ring"):
        mu = _hand_mu(case, mesh, res.oil_temperature_k)
        p, p1, p2 = ref.mesh_friction(gs, mesh, radii, w_s, torque, mu)
        total += gamma * n * p
        # the package's own mean friction power (exact Gauss as well): round-off
        mats = an.case_materials(case)
        assert an.mean_friction_power_w(gs, mesh, mats, case.lubricant, w_s, torque,
                                        oil_temperature_k=res.oil_temperature_k) == pytest.approx(p, rel=1e-9)
        line = ref.Line(gs, mesh, radii)
        w = ref.carrier_frame_spins(w_s, gs.z_sun, gs.z_planet, gs.z_ring)
        om1, om2 = abs(w[line.g1]), abs(w[line.g2])
        f_n = torque / (n * radii["sun"].base_m)
        integrand = lambda s: mu * line.share(s) * f_n * np.abs(om1 * line.rho1(s) - om2 * line.rho2(s))  # noqa: E731
        bound = gamma * n * _trapezoid_bound(line, integrand, 200) / line.pb
        for gear, part in ((line.g1, p1), (line.g2, p2)):
            got = _heat_rate(res, gear, mesh)
            assert abs(got - gamma * n * part) <= bound + 1e-9 * got, (gear, mesh, got, gamma * n * part, bound)
    # the whole set's heat input (W): e.g. 3 planets × (SP + PR) at the reference point
    got = sum(_heat_rate(res, g, m) for (g, m) in (("sun", "sun_planet"), ("planet", "sun_planet"),
                                                          ("planet", "planet_ring"), ("ring", "planet_ring")))
    assert got == pytest.approx(total, rel=1e-4)
    # heat entering each FE model per metre of face width = its flanks' share / b (W/m)
    for g in GEARS:
        share = sum(_heat_rate(res, gg, m) for gg, m in LOADED[g].values())
        bodies = n if g == "planet" else 1
        assert res.gears[g].heat_in_w_per_m * gs.face_width_m * bodies == pytest.approx(share, rel=1e-9)


# ---------------------------------------------------------------------------------------------
# bulk temperatures: an FE of the test's own (skfem directly) with hand convection
# ---------------------------------------------------------------------------------------------
def _own_heat_solution(case, gear, mesh, res):
    """-k ΔT + 2h_face(T − T_oil)/b = 0, k ∂T/∂n = q on the loaded flanks, −k ∂T/∂n = h(T − T_oil)
    on flanks, tips and roots; P1 on the chain's mesh; h by hand (Incropera air mist)."""
    from skfem import Basis, BilinearForm, ElementTriP1, FacetBasis, LinearForm, asm, solve
    from skfem.helpers import dot, grad

    gs, lub = case.gearset, case.lubricant
    w_s, torque = case.operating_point.sun_speed_rad_per_s, case.operating_point.sun_torque_n_m
    t_oil = lub.inlet_temperature_k
    props = ref.mist(lub, t_oil, ref.air_incropera)
    omega = ref.body_spin(w_s, gs, gear)
    r_p = gear_radii(gs, gear).pitch_m
    k_steel, b = case.material.conductivity_w_per_m_k, gs.face_width_m
    h_face = ref.disc_h_laminar(props, omega)        # laminar over the whole body (checked above)
    e = ElementTriP1()
    basis = Basis(mesh, e)

    @BilinearForm
    def body(u, v, w):
        return k_steel * dot(grad(u), grad(v)) + 2 * h_face / b * u * v

    @LinearForm
    def body_rhs(v, w):
        return 2 * h_face / b * t_oil * v

    A = asm(body, basis)
    f = asm(body_rhs, basis)
    fb = FacetBasis(mesh, e, facets=np.concatenate([mesh.boundaries[n] for n in ("drive_flank", "coast_flank", "tip", "root")]))

    @BilinearForm
    def conv(u, v, w):
        return ref.flank_h(props, omega * np.hypot(w.x[0], w.x[1]), r_p) * u * v

    @LinearForm
    def conv_rhs(v, w):
        return ref.flank_h(props, omega * np.hypot(w.x[0], w.x[1]), r_p) * t_oil * v

    A = A + asm(conv, fb)
    f = f + asm(conv_rhs, fb)
    # the converged state's flux: μ at the chain's contact-oil temperature (E(T) does not enter q̄)
    fluxes = an.flank_heat_fluxes(gs, an.case_materials(case), lub, w_s, torque, n_per_segment=200,
                                  oil_temperature_k=res.oil_temperature_k)
    for name, key in LOADED[gear].items():
        q = FacetMeanFlux(mesh, name, fluxes[key])
        fq = FacetBasis(mesh, e, facets=mesh.boundaries[name])
        f = f + asm(LinearForm(lambda v, w: q(w.x) * v), fq)
    return basis, solve(A, f)


@pytest.mark.parametrize("point", ["reference", "second"])
def test_bulk_temperatures_against_an_independent_fe(cases, meshes, chains, point):
    # Same mesh and element, so the discretisation is common; the references differ by the
    # convection coefficients (textbook vs the code's property laws, ≤ the convection test's
    # bound ε_h ≈ 0.3 %) and by the chain's loop tolerance (0.01 K). With every h scaled by
    # (1 + ε) the rise scales by no more than 1/(1 + ε) (all heat leaves by convection), so
    # |ΔT| ≤ ε_h·(T − T_oil) + 0.01 K, plus 0.01 K for the contact-oil temperature lag of μ
    # (∂ ln μ/∂T = −0.05 ∂ ln η/∂T ≈ 1e-3 1/K → < 1e-4 of the rise).
    case, res = cases[point], chains[point]
    lub = case.lubricant
    p_inc, p_white = ref.mist(lub, lub.inlet_temperature_k, ref.air_incropera), ref.mist(lub, lub.inlet_temperature_k, ref.air_white)
    eps_h = max(ref.property_tolerance(k, p_inc, p_white) for k in ("flank", "laminar"))
    t_oil = lub.inlet_temperature_k
    for gear in GEARS:
        mesh = meshes[gear]
        basis, T = _own_heat_solution(case, gear, mesh, res)
        mids = []
        for name in LOADED[gear]:
            nodes = mesh.facets[:, mesh.boundaries[name]]
            mids.append(0.5 * (T[nodes[0]] + T[nodes[1]]))   # P1: T at a facet midpoint
        own = float(np.mean(np.concatenate(mids)))
        got = res.gears[gear].flank_mean_temperature_k
        tol = eps_h * (own - t_oil) + 0.02
        assert abs(got - own) <= tol, (gear, got, own, tol)
        assert res.gears[gear].max_temperature_k == pytest.approx(float(T.max()), abs=eps_h * (T.max() - t_oil) + 0.02)
        assert own - t_oil > 1.0  # the comparison is of a real rise, not of the oil temperature


# ---------------------------------------------------------------------------------------------
# flank displacements, Δj, stiffness
# ---------------------------------------------------------------------------------------------
def _alpha(case, which):
    """α of the carrier or housing: the case's [thermal_state] value, or the gears' α when not
    given (docs/thermal_state_and_coupling.md: a uniform rise of everything stays a homothety)."""
    v = getattr(case.thermal_state, f"{which}_expansion_per_k")
    return case.material.thermal_expansion_per_k if v is None else v


def _ring_outer_u(case, res):
    return _alpha(case, "housing") * (res.reference.housing_temperature_k - res.reference.assembly_temperature_k) * case.gearset.ring_outer_radius_m


@pytest.mark.parametrize("point", ["reference", "second"])
def test_flank_displacements_from_the_annulus_closed_form(cases, chains, point):
    # Timoshenko's annulus + the tooth strip + the involute-normal projection, written in
    # chain_reference, fed with the FE's radial ΔT profile (the chain's dT_profile_*). The code
    # integrates the piecewise-linear profile by 32-point Gauss over each interval (a kink per
    # profile node): the difference is that quadrature's, measured ≤ 1e-4 of max|δ_n|; 1e-3
    # allows for it. The FE's own flank displacement lies within the existing 5 % (external) /
    # 15 % (held ring) of the FE–analytic comparison.
    case, res = cases[point], chains[point]
    gs, mat = case.gearset, case.material
    for gear in GEARS:
        rad = gear_radii(gs, gear)
        rr, dt = res.gears[gear].profile_radius_m, res.gears[gear].profile_delta_t_k
        for name in LOADED[gear]:
            r = res.gears[gear].loaded_flanks[name].radius_m
            thick = lambda x, g=gear: involute.tooth_thickness(gs, g, x)  # noqa: E731
            if gear == "ring":
                free, *_ = ref.flank_normal_displacement(gs, gear, rad, r, rr, dt, mat.thermal_expansion_per_k,
                                                         mat.poisson_ratio, thick)
                held, *_ = ref.flank_normal_displacement(gs, gear, rad, r, rr, dt, mat.thermal_expansion_per_k,
                                                         mat.poisson_ratio, thick, _ring_outer_u(case, res))
                scale = np.max(np.abs(held))
                assert np.max(np.abs(res.gears[gear].loaded_flanks[name].analytic_normal_displacement_m - free)) <= 1e-3 * np.max(np.abs(free))
                assert np.max(np.abs(res.gears[gear].loaded_flanks[name].analytic_held_normal_displacement_m - held)) <= 1e-3 * scale
                assert np.max(np.abs(res.gears[gear].loaded_flanks[name].fe_normal_displacement_m - held)) <= 0.15 * scale
            else:
                own, *_ = ref.flank_normal_displacement(gs, gear, rad, r, rr, dt, mat.thermal_expansion_per_k,
                                                        mat.poisson_ratio, thick)
                scale = np.max(np.abs(own))
                assert np.max(np.abs(res.gears[gear].loaded_flanks[name].analytic_normal_displacement_m - own)) <= 1e-3 * scale
                assert np.max(np.abs(res.gears[gear].loaded_flanks[name].fe_normal_displacement_m - own)) <= 0.05 * scale


def _hand_dj_linearised(case, res, mesh, short):
    """Δj = Δp_b2 − Δs_b1 − Δs_b2 − 2α_w(Δr_b1 + Δr_b2) + 2 sin α_w Δa (external) and
    Δe_b2 − Δs_b1 + 2α_w(Δr_b2 − Δr_b1) − 2 sin α_w Δa (internal): the differential of ISO 21771's
    j_bn = p_b − s_b1 − s_b2 + 2(r_b1 + r_b2) inv α_w with cos α_w = (r_b1 + r_b2)/a (d inv α =
    tan²α dα gives 2 dR inv α − 2 tan α (dR − cos α da) = −2α dR + 2 sin α da). Each gear's hot
    flank is an involute through the displaced point with the pressure angle kept: Δr_b = r_b u_t/r
    and s_b = 2r_b(θ ± inv α_r) → Δs_b = 2Δr_b(θ' ± inv α_r) + 2r_b(θ' − θ); Δp_b2 = 2πΔr_b2/z_2 and
    Δe_b2 = Δp_b2 − Δs_b2 (ring: s_b of its tooth). Δa = α_c ΔT_c a."""
    gs, mat = case.gearset, case.material
    radii = _radii(gs)
    line = ref.Line(gs, mesh, radii)
    s = res.mesh(short).position_m
    out = {}
    for gear, r in ((line.g1, line.r1(s)), (line.g2, line.r2(s))):
        rad = radii[gear]
        thick = lambda x, g=gear: involute.tooth_thickness(gs, g, x)  # noqa: E731
        outer = _ring_outer_u(case, res) if gear == "ring" else None
        _, u_t, s0, s1 = ref.flank_normal_displacement(gs, gear, rad, r, res.gears[gear].profile_radius_m,
                                                       res.gears[gear].profile_delta_t_k, mat.thermal_expansion_per_k,
                                                       mat.poisson_ratio, thick, outer)
        inv_r = involute.inv(np.arccos(rad.base_m / r))
        sign = -1.0 if gear == "ring" else 1.0
        th0, th1 = s0 / (2 * r), s1 / (2 * (r + u_t))
        drb = rad.base_m * u_t / r
        out[gear] = (drb, 2 * drb * (th1 + sign * inv_r) + 2 * rad.base_m * (th1 - th0))
    (drb1, dsb1), (drb2, dsb2) = out[line.g1], out[line.g2]
    da = _alpha(case, "carrier") * (res.reference.carrier_temperature_k - res.reference.assembly_temperature_k) * line.a
    dpb2 = 2 * math.pi * drb2 / line.z2
    aw = line.alpha_w
    if line.internal:
        return (dpb2 - dsb2) - dsb1 + 2 * aw * (drb2 - drb1) - 2 * math.sin(aw) * da, da
    return dpb2 - dsb1 - dsb2 - 2 * aw * (drb1 + drb2) + 2 * math.sin(aw) * da, da


@pytest.mark.parametrize("point", ["reference", "second"])
def test_backlash_change_from_the_linearised_formula(cases, chains, point):
    # Reference: the linearised increment by hand from the test's own deformation. Against the
    # code's linearised Δj: the deformation's quadrature difference (≤ 1e-3 of each term, see
    # above) → 1e-3 of the largest term. Against the exact Δj: the neglected second-order terms,
    # O(ε) relative with ε = α ΔT_max ≤ 1e-3 here → 2·ε_max of the largest term.
    case, res = cases[point], chains[point]
    eps_max = case.material.thermal_expansion_per_k * max(np.max(np.abs(res.gears[g].profile_delta_t_k)) for g in GEARS)
    for mesh, short in (("sun_planet", "sp"), ("planet_ring", "pr")):
        dj, da = _hand_dj_linearised(case, res, mesh, short)
        term = max(np.max(np.abs(dj)), 2 * math.sin(case.gearset.pressure_angle_rad) * abs(da))
        assert np.max(np.abs(res.mesh(short).backlash_change_linearised_m - dj)) <= 1e-3 * term, (mesh, res.mesh(short).backlash_change_linearised_m[:3], dj[:3])
        assert np.max(np.abs(res.mesh(short).backlash_change_m - dj)) <= 1e-3 * term + 2 * eps_max * term


@pytest.mark.parametrize("point", ["reference", "second"])
def test_mesh_stiffness_against_iso_6336_and_its_temperature_scaling(cases, chains, point):
    # ISO 6336-1 method B by hand: c_γα·b. The potential-energy model is a theoretical elastic
    # model, so its mean lies between ISO with C_M = 0.8 (measured) and C_M = 1 (theoretical),
    # widened for the ring by ISO's z_n2 = ∞ approximation taken as z_n2 = ±z_ring (the band's
    # derivation: tests/analytic/test_stiffness.py::iso_band_for_a_theoretical_model).
    # Every compliance of the potential-energy model (bending, shear, axial, fillet, Hertz) is
    # ∝ 1/E, so the hot mean lies between the cold mean scaled by the smallest and the largest
    # E(T_i)/E_0 = 1 − k_E (T_i − T_ref) of the two gears (exact bound).
    case, res = cases[point], chains[point]
    gs, mat = case.gearset, case.material
    for mesh, short in (("sun_planet", "sp"), ("planet_ring", "pr")):
        line = ref.Line(gs, mesh, _radii(gs))
        eps = (line.s_e - line.s_a) / line.pb
        iso = ref.iso_6336_mesh_stiffness_n_per_m(line.z1, math.inf if line.internal else line.z2, eps,
                                                  gs.face_width_m, gs.dedendum_coef)
        lo, hi = iso, iso / 0.8
        if line.internal:
            q = 0.04723 + 0.15551 / line.z1   # ISO 6336-1 Table 9, x = 0, z_n2 = ∞
            lo, hi = lo * q / (q + 0.25791 / line.z2), hi * q / (q - 0.25791 / line.z2)
        k_cold = res.mesh(short).stiffness_cold_n_per_m
        assert lo <= k_cold <= hi, (mesh, lo, k_cold, hi)
        ratios = [1 - mat.youngs_modulus_temp_coef_per_k * (res.gears[g].flank_mean_temperature_k - mat.reference_temperature_k)
                  for g in (line.g1, line.g2)]
        k_ratio = res.mesh(short).stiffness_hot_n_per_m / res.mesh(short).stiffness_cold_n_per_m
        assert min(ratios) * (1 - 1e-9) <= k_ratio <= max(ratios) * (1 + 1e-9)
        assert k_ratio < 1 - 1e-3   # the gears are hot: E and k fall
        # thermal "stiffness" of the study, k_T = F_n/|δ_T| with F_n = T_s/(N r_bs) by hand
        f_n = case.operating_point.sun_torque_n_m / (gs.n_planets * gear_radii(gs, "sun").base_m)
        assert res.mesh(short).stiffness_thermal_n_per_m == pytest.approx(float(np.mean(f_n / np.abs(res.mesh(short).thermal_displacement_m))), rel=1e-12)


@pytest.mark.parametrize("point", ["reference", "second"])
def test_thermal_displacement_in_single_contact_includes_the_carrier(cases, chains, point):
    # model.md §8: δ_T = δ_n1 + δ_n2 ∓ Δa sin α_w (the carrier's growth Δa = α_c ΔT_c a separates
    # external gears, closes the internal mesh). Where a single pair carries the load
    # (φ > ε − 1 on the chain's phase grid, equally spaced from 0), the load-weighted δ_T is that
    # pair's, at s = s_A + φ p_b. Reference: the test's own flank displacements (tolerance
    # 1e-3 of the largest term, as above) and α_c of the case's [thermal_state] (23e-6 1/K
    # for the aluminium carrier of the second point, not the gears' α).
    case, res = cases[point], chains[point]
    gs, mat = case.gearset, case.material
    radii = _radii(gs)
    for mesh, short in (("sun_planet", "sp"), ("planet_ring", "pr")):
        line = ref.Line(gs, mesh, radii)
        phase = np.linspace(0.0, 1.0, len(res.mesh(short).thermal_displacement_m), endpoint=False)
        eps = (line.s_e - line.s_a) / line.pb
        single = phase > eps - 1 + 1e-6
        s = line.s_a + phase[single] * line.pb
        total = np.zeros_like(s)
        for gear, r in ((line.g1, line.r1(s)), (line.g2, line.r2(s))):
            thick = lambda x, g=gear: involute.tooth_thickness(gs, g, x)  # noqa: E731
            outer = _ring_outer_u(case, res) if gear == "ring" else None
            dn, *_ = ref.flank_normal_displacement(gs, gear, radii[gear], r, res.gears[gear].profile_radius_m,
                                                   res.gears[gear].profile_delta_t_k, mat.thermal_expansion_per_k,
                                                   mat.poisson_ratio, thick, outer)
            total += dn
        da = _alpha(case, "carrier") * (res.reference.carrier_temperature_k - res.reference.assembly_temperature_k) * line.a
        carrier = (1.0 if line.internal else -1.0) * da * math.sin(line.alpha_w)
        expect = total + carrier
        term = max(np.max(np.abs(total)), abs(carrier))
        assert single.sum() >= 10
        assert np.max(np.abs(res.mesh(short).thermal_displacement_m[single] - expect)) <= 1e-3 * term, (mesh, expect[:3], res.mesh(short).thermal_displacement_m[single][:3])


def test_backlash_default_carrier_expansion_is_the_planets():
    # backlash_change's docstring: α_c defaults to the planet material's α. With sun, planet and
    # ring of different α, uniform ΔT of everything except the carrier default, Δa = α_p ΔT a'
    case = planetherm.load_case()
    m = case.material
    mats = {"sun": dataclasses.replace(m, thermal_expansion_per_k=10e-6),
            "planet": dataclasses.replace(m, thermal_expansion_per_k=13e-6),
            "ring": dataclasses.replace(m, thermal_expansion_per_k=16e-6)}
    for mesh in ("sun_planet", "planet_ring"):
        bl = an.backlash_change(case.gearset, mesh, mats, {g: 0.0 for g in GEARS}, carrier_delta_t_k=40.0)
        a = ref.Line(case.gearset, mesh, _radii(case.gearset)).a
        assert bl.centre_distance_change_m == pytest.approx(13e-6 * 40.0 * a, rel=1e-12)
        # gears at the assembly temperature, carrier grown: Δj = ±2 sin α_w Δa to first order. The
        # exact change differs by the second-order term: with dα_w/da = cot α_w/a,
        # Δj₂/Δj₁ = ½ cot²α_w Δa/a (≈ 2e-3 here); tolerance twice that
        aw = case.gearset.pressure_angle_rad
        sign = -1.0 if mesh == "planet_ring" else 1.0
        da = 13e-6 * 40.0 * a
        expect = sign * 2 * math.sin(aw) * da
        assert np.allclose(bl.linearised_m, expect, rtol=1e-9, atol=0)
        assert np.allclose(bl.exact_m, expect, rtol=da / a / math.tan(aw) ** 2, atol=0)


@pytest.mark.parametrize("point", ["reference", "second"])
def test_contact_bulk_temperature_is_the_mean_of_the_two_flanks(cases, chains, point):
    # Blok (1937): the contact's bulk temperature is the mean of the two surfaces' temperatures at
    # the contact point and the contact temperature is bulk + flash. The flank profiles are
    # interpolated here by hand at r1(s), r2(s) of the line of action (chain_reference.Line).
    case, res = cases[point], chains[point]
    gs = case.gearset
    flanks = {"sun_planet": (("sun", "drive_flank"), ("planet", "drive_flank")),
              "planet_ring": (("planet", "coast_flank"), ("ring", "drive_flank"))}
    for mesh, short in (("sun_planet", "sp"), ("planet_ring", "pr")):
        line = ref.Line(gs, mesh, _radii(gs))
        m = res.mesh(short)
        s = np.asarray(m.position_m)
        t = []
        for (g, f), r in zip(flanks[mesh], (line.r1(s), line.r2(s))):
            rr, tt = (np.asarray(a) for a in res.gears[g].flank_temperature(f))
            o = np.argsort(rr)
            t.append(np.interp(r, rr[o], tt[o]))
        np.testing.assert_allclose(m.bulk_temperature_k, 0.5 * (t[0] + t[1]), rtol=1e-9)
        np.testing.assert_allclose(m.contact_temperature_k, m.bulk_temperature_k + m.flash_temperature_k, rtol=1e-12)
