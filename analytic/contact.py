"""Contact state along the line of action of one mesh, and the FE flank heat fluxes.

Joins the pure models of this package on a :class:`~planetherm.geometry.GearSet`: kinematics
(model.md §1), Hertz and load sharing (§2), viscosity, friction and heat (§3). SI units.
Mesh normal force: F_n = T_s/(N r_bs) on both meshes (the planet's torque balance makes the
ring-mesh force equal to the sun-mesh force; friction moments neglected).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._common import as_array, choice, geometry, positive
from .friction import FRICTION_MODELS, benedict_kelley_friction, iso_ts_6336_20_friction
from .heat_flux import FlankHeatFlux, blok_partition, local_heat_flux, time_averaged_flank_flux
from .hertz import LOAD_SHARING, effective_modulus, hertz_line_contact, load_share
from .kinematics import carrier_frame_speeds
from .lubricant import dynamic_viscosity

__all__ = ["MeshContactState", "mesh_contact_state", "mesh_normal_force_n", "flank_heat_fluxes",
           "meshes_per_revolution", "case_materials", "mean_friction_power_w"]


def case_materials(case) -> dict:
    """{"sun", "planet", "ring"} → Material of ``case`` (one ``material`` or one per gear)."""
    if hasattr(case, "material"):
        return {g: case.material for g in ("sun", "planet", "ring")}
    return {g: getattr(case, f"{g}_material") for g in ("sun", "planet", "ring")}


def mesh_normal_force_n(gearset, sun_torque_n_m: float) -> float:
    """Normal force of each sun–planet (and planet–ring) mesh, F_n = T_s/(N r_bs) (N)."""
    r_bs = geometry.gear_radii(gearset, "sun").base_m
    return float(positive("sun_torque_n_m", sun_torque_n_m)) / (gearset.n_planets * r_bs)


def meshes_per_revolution(gearset, gear: str) -> int:
    """n_i of model.md §3: meshes a tooth of ``gear`` makes per carrier-frame revolution."""
    return 1 if gear == "planet" else gearset.n_planets


@dataclass(frozen=True)
class MeshContactState:
    """Everything along the line of action of one mesh at one operating point (arrays over s).

    Lengths m, speeds m/s, forces N, pressures Pa, flux W/m², power W. Index 1 = driving gear
    (sun in ``sun_planet``, planet in ``planet_ring``), 2 = driven.
    """

    mesh: str
    gear_1: str
    gear_2: str
    s_m: np.ndarray
    rho_1_m: np.ndarray
    rho_2_m: np.ndarray
    radius_1_m: np.ndarray
    radius_2_m: np.ndarray
    pressure_angle_1_rad: np.ndarray
    pressure_angle_2_rad: np.ndarray
    u_1_m_per_s: np.ndarray
    u_2_m_per_s: np.ndarray
    sliding_speed_m_per_s: np.ndarray
    sum_speed_m_per_s: np.ndarray
    load_share: np.ndarray
    normal_force_n: float
    load_per_length_n_per_m: np.ndarray
    half_width_m: np.ndarray
    peak_pressure_pa: np.ndarray
    mean_pressure_pa: np.ndarray
    friction_coefficient: np.ndarray
    heat_flux_w_per_m2: np.ndarray
    partition_1: np.ndarray
    friction_power_w: np.ndarray
    oil_temperature_k: float
    dynamic_viscosity_pa_s: float
    conversion: float
    face_width_m: float
    base_pitch_m: float


def mesh_contact_state(gearset, mesh: str, materials: dict, lubricant, sun_speed_rad_per_s: float,
                       sun_torque_n_m: float, s_m=None, n: int = 201, *,
                       friction: str = "iso_ts_6336_20", constant_friction: float = 0.05,
                       load_sharing: str = "iso_tr_13989", conversion: float = 0.95,
                       oil_temperature_k: float | None = None,
                       body_temperature_k: dict | None = None,
                       viscosity_model: str = "walther", friction_factor: float = 1.0) -> MeshContactState:
    """Contact state along the LOA of ``mesh`` (model.md §1–3).

    Parameters
    ----------
    gearset : GearSet
    mesh : {"sun_planet", "planet_ring"}
    materials : dict
        Material per gear name (see :func:`case_materials`).
    lubricant : Lubricant
    sun_speed_rad_per_s, sun_torque_n_m : float
        Sun input speed (rad/s) and torque (N·m).
    s_m : array_like, optional
        Positions from N_1 (m); default ``n`` points from A to E.
    friction : {"iso_ts_6336_20", "benedict_kelley", "constant"}
        Default ISO/TS 6336-20 (one mean value over the path of contact).
    load_sharing : {"iso_tr_13989", "simple", "stiffness"}
        Default ISO/TR 13989-1 shape.
    conversion : float
        γ of q = γ μ p v_s (default 0.95).
    oil_temperature_k : float, optional
        Temperature for the viscosity (default: the lubricant's inlet temperature).
    body_temperature_k : dict, optional
        Bulk temperature per gear for E(T) in Hertz (default: each material's reference
        temperature, i.e. E_0).
    friction_factor : float
        Multiplies the friction coefficient of the model (sensitivity studies; default 1).
    """
    choice("friction", friction, FRICTION_MODELS)
    friction_factor = float(positive("friction_factor", friction_factor))
    choice("load_sharing", load_sharing, LOAD_SHARING)
    g = geometry.mesh_geometry(gearset, mesh)
    s = g.positions(n) if s_m is None else as_array(s_m)
    w_c = carrier_frame_speeds(sun_speed_rad_per_s, gearset.z_sun, gearset.z_planet, gearset.z_ring)
    om1, om2 = abs(w_c.of(g.gear_1)), abs(w_c.of(g.gear_2))
    m1, m2 = materials[g.gear_1], materials[g.gear_2]
    t_body = body_temperature_k or {}
    e1 = m1.youngs_modulus_at(t_body.get(g.gear_1, m1.reference_temperature_k))
    e2 = m2.youngs_modulus_at(t_body.get(g.gear_2, m2.reference_temperature_k))
    e_star = effective_modulus(e1, m1.poisson_ratio, e2, m2.poisson_ratio)
    rho1, rho2 = g.rho_1(s), g.rho_2(s)
    u1, u2 = om1 * rho1, om2 * rho2
    vs, vsum = np.abs(u1 - u2), u1 + u2
    f_n = mesh_normal_force_n(gearset, sun_torque_n_m)
    b = gearset.face_width_m
    if load_sharing == "stiffness":
        from .stiffness import pair_stiffness_function

        k_pair = pair_stiffness_function(gearset, mesh, materials, body_temperature_k)
        x = load_share(s, g.s_a_m, g.s_b_m, g.s_d_m, g.s_e_m, "stiffness", k_pair)
    else:
        x = load_share(s, g.s_a_m, g.s_b_m, g.s_d_m, g.s_e_m, load_sharing)
    w = x * f_n / b
    inside = w > 0
    hz = hertz_line_contact(w, np.where(inside, rho1, 1.0), np.where(inside, rho2, 2.0), e_star,
                            internal=g.internal)
    t_oil = lubricant.inlet_temperature_k if oil_temperature_k is None else oil_temperature_k
    eta = float(dynamic_viscosity(lubricant, t_oil, viscosity_model))
    if friction == "constant":
        mu = np.full_like(s, float(constant_friction))
    elif friction == "iso_ts_6336_20":
        sc = g.s_c_m
        r_c = 1 / (1 / g.rho_1(sc) + (-1 if g.internal else 1) / g.rho_2(sc))
        ra = 0.5 * (m1.surface_roughness_ra_m + m2.surface_roughness_ra_m)
        d1 = gearset.module_m * g.z_1
        mu = np.full_like(s, float(iso_ts_6336_20_friction(
            f_n / b, om1 * g.rho_1(sc) + om2 * g.rho_2(sc), float(r_c), eta, ra, d1)))
    else:
        mu = np.where(inside, benedict_kelley_friction(w, vs, np.maximum(vsum, 1e-12), eta), 0.0)
    mu = friction_factor * mu
    q = local_heat_flux(mu, hz.mean_pressure_pa, vs, conversion)
    beta1 = blok_partition(u1, u2, m1.thermal_effusivity, m2.thermal_effusivity)
    return MeshContactState(
        mesh=mesh, gear_1=g.gear_1, gear_2=g.gear_2, s_m=s, rho_1_m=rho1, rho_2_m=rho2,
        radius_1_m=g.radius_1(s), radius_2_m=g.radius_2(s),
        pressure_angle_1_rad=g.pressure_angle_1(s), pressure_angle_2_rad=g.pressure_angle_2(s),
        u_1_m_per_s=u1, u_2_m_per_s=u2, sliding_speed_m_per_s=vs, sum_speed_m_per_s=vsum,
        load_share=x, normal_force_n=f_n, load_per_length_n_per_m=w, half_width_m=hz.half_width_m,
        peak_pressure_pa=hz.peak_pressure_pa, mean_pressure_pa=hz.mean_pressure_pa,
        friction_coefficient=mu, heat_flux_w_per_m2=q, partition_1=beta1,
        friction_power_w=mu * x * f_n * vs, oil_temperature_k=float(t_oil),
        dynamic_viscosity_pa_s=eta, conversion=conversion, face_width_m=b, base_pitch_m=g.base_pitch_m)


def _segment_positions(g, n_per_segment: int) -> np.ndarray:
    """Positions on A–B, B–C, C–D, D–E (sorted breakpoints), each segment nudged 1e-9 p_b inside
    its ends so that the load share takes its one-sided limits at B and D."""
    knots = np.unique(np.clip([g.s_a_m, g.s_b_m, g.s_c_m, g.s_d_m, g.s_e_m], g.s_a_m, g.s_e_m))
    eps = 1e-9 * g.base_pitch_m
    parts = [np.linspace(a + eps, b - eps, n_per_segment) for a, b in zip(knots[:-1], knots[1:])
             if b - a > 4 * eps]
    return np.concatenate(parts)


def flank_heat_fluxes(gearset, materials: dict, lubricant, sun_speed_rad_per_s: float,
                      sun_torque_n_m: float, n_per_segment: int = 1000, **options) -> dict:
    """Time-averaged frictional heat flux on every working flank (model.md §3) — the FE datum.

    Returns ``{(gear, mesh): FlankHeatFlux}`` for ("sun", "sun_planet"), ("planet", "sun_planet"),
    ("planet", "planet_ring") and ("ring", "planet_ring"). Each gives q̄(r) in W/m² on the loaded
    flank of every tooth, from the start of active profile to the tip, zero elsewhere:
    q̄_i = n_i β_i γ μ w v_s/(2π ρ_i). ``options`` go to :func:`mesh_contact_state`.

    Energy check (tested): Σ heat_rate_w() = γ N (P̄_sp + P̄_pr), P̄ = mean friction power of one
    mesh (:func:`mean_friction_power_w`).
    """
    out = {}
    for mesh in ("sun_planet", "planet_ring"):
        g = geometry.mesh_geometry(gearset, mesh)
        s = _segment_positions(g, n_per_segment)
        st = mesh_contact_state(gearset, mesh, materials, lubricant, sun_speed_rad_per_s,
                                sun_torque_n_m, s_m=s, **options)
        for gear, rho, beta, rb in ((g.gear_1, st.rho_1_m, st.partition_1, g.base_radius_1_m),
                                    (g.gear_2, st.rho_2_m, 1 - st.partition_1, g.base_radius_2_m)):
            q = time_averaged_flank_flux(meshes_per_revolution(gearset, gear), beta,
                                         st.friction_coefficient, st.load_per_length_n_per_m,
                                         st.sliding_speed_m_per_s, rho, st.conversion)
            order = np.argsort(rho, kind="stable")
            out[(gear, mesh)] = FlankHeatFlux(
                gear=gear, mesh=mesh, teeth=gearset.teeth(gear),
                bodies=gearset.n_planets if gear == "planet" else 1,
                meshes_per_revolution=meshes_per_revolution(gearset, gear), base_radius_m=rb,
                face_width_m=gearset.face_width_m, radius_m=np.hypot(rb, rho[order]),
                roll_m=rho[order], flux_w_per_m2=q[order])
    return out


def mean_friction_power_w(gearset, mesh: str, materials: dict, lubricant, sun_speed_rad_per_s: float,
                          sun_torque_n_m: float, n_gauss: int = 16, **options) -> float:
    """Friction power of one mesh averaged over a mesh cycle, P̄ = ⟨Σ_pairs μ X F_n v_s⟩ (W).

    Time average over one mesh period of the sum over the tooth pairs in contact
    (s_j = s_A + (φ + j) p_b, φ ∈ [0, 1)); the phase interval is split where any pair passes
    B, C, D or E and each piece is integrated by ``n_gauss``-point Gauss–Legendre, so the result is
    exact to round-off for piecewise-polynomial integrands.
    """
    g = geometry.mesh_geometry(gearset, mesh)
    p_b = g.base_pitch_m
    cuts = {0.0, 1.0}
    for sx in (g.s_b_m, g.s_c_m, g.s_d_m, g.s_e_m):
        f = ((sx - g.s_a_m) / p_b) % 1.0
        cuts.add(float(f))
    cuts = np.array(sorted(c for c in cuts if 0.0 <= c <= 1.0))
    xg, wg = np.polynomial.legendre.leggauss(n_gauss)
    phase, weight = [], []
    for a, b in zip(cuts[:-1], cuts[1:]):
        if b - a > 1e-14:
            phase.append(0.5 * (a + b) + 0.5 * (b - a) * xg)
            weight.append(0.5 * (b - a) * wg)
    phase, weight = np.concatenate(phase), np.concatenate(weight)
    total = np.zeros_like(phase)
    for j in range(int(np.ceil(g.contact_ratio)) + 1):
        s = g.s_a_m + (phase + j) * p_b
        ok = s <= g.s_e_m
        if not np.any(ok):
            continue
        st = mesh_contact_state(gearset, mesh, materials, lubricant, sun_speed_rad_per_s,
                                sun_torque_n_m, s_m=s[ok], **options)
        total[ok] += st.friction_power_w
    return float(np.sum(weight * total))
