"""Convection coefficients of gear end faces and tooth flanks in oil, air or oil–air mist.

Sources: Dorfman, *Hydrodynamic Resistance and Heat Loss of Rotating Solids* (1963) for the free
rotating disc, as used by Handschuh & Kicher (NASA TM-107170, 1996); model.md §4 (laminar
h = 0.308 k (m+2)^0.5 Pr^0.5 (ω/ν)^0.5, turbulent h = 0.0197 (m+2.6)^0.2 k Pr^0.6 (ω/ν)^0.8 r^0.6,
switch at Re_c ≈ 2.5e5; flank h = 0.228 Re^0.731 Pr^(1/3) k/L). Air: ideal gas, Sutherland laws
(White, *Viscous Fluid Flow* (2006) Table 1-2). Mist: volume-weighted mixture [L].
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import InputError, as_array, choice, positive

__all__ = ["MEDIA", "FluidProperties", "air_properties", "oil_properties", "mist_properties",
           "fluid_properties", "medium_properties", "disc_htc_laminar", "disc_htc_turbulent",
           "disc_transition_radius_m", "end_face_htc", "flank_htc", "body_spin_rad_per_s",
           "case_end_face_htc", "case_flank_htc"]

MEDIA = ("oil", "air", "mist")
_R_AIR = 287.05


@dataclass(frozen=True)
class FluidProperties:
    """Thermophysical properties of the cooling medium (SI) at ``temperature_k``."""

    medium: str
    temperature_k: float
    density_kg_per_m3: float
    dynamic_viscosity_pa_s: float
    specific_heat_j_per_kg_k: float
    conductivity_w_per_m_k: float

    @property
    def kinematic_viscosity_m2_per_s(self) -> float:
        return self.dynamic_viscosity_pa_s / self.density_kg_per_m3

    @property
    def prandtl(self) -> float:
        """Pr = μ c_p/k (–)."""
        return self.dynamic_viscosity_pa_s * self.specific_heat_j_per_kg_k / self.conductivity_w_per_m_k


def air_properties(temperature_k: float, pressure_pa: float = 101325.0) -> FluidProperties:
    """Dry air: ρ = p/(R T); Sutherland μ = 1.716e-5 (T/273.15)^1.5 (383.55/(T + 110.4)) Pa·s,
    k = 0.0241 (T/273.15)^1.5 (467.15/(T + 194)) W/(m K); c_p = 1007 J/(kg K) (White 2006)."""
    t = float(positive("temperature_k", temperature_k))
    mu = 1.716e-5 * (t / 273.15) ** 1.5 * (273.15 + 110.4) / (t + 110.4)
    k = 0.0241 * (t / 273.15) ** 1.5 * (273.15 + 194.0) / (t + 194.0)
    return FluidProperties("air", t, float(positive("pressure_pa", pressure_pa)) / (_R_AIR * t), mu, 1007.0, k)


def oil_properties(lubricant, temperature_k: float, viscosity_model: str = "walther") -> FluidProperties:
    """Oil of ``lubricant`` at ``temperature_k``: ν(T) of :mod:`.lubricant`, ρ(T) linear,
    c_p and k constant (the lubricant's values)."""
    from .lubricant import _density_15, dynamic_viscosity, oil_density

    t = float(positive("temperature_k", temperature_k))
    return FluidProperties("oil", t, float(oil_density(t, _density_15(lubricant))),
                           float(dynamic_viscosity(lubricant, t, viscosity_model)),
                           lubricant.specific_heat_j_per_kg_k, lubricant.conductivity_w_per_m_k)


MIST_RULES = ("volume", "dilute")


def mist_properties(oil: FluidProperties, air: FluidProperties, oil_volume_fraction: float,
                    rule: str = "volume") -> FluidProperties:
    """Oil–air mist with oil volume fraction φ [L] (model.md §4).

    ``rule="volume"`` (homogeneous mixture): ρ, μ and k volume-weighted, ρ = φρ_o + (1−φ)ρ_a,
    μ = φμ_o + (1−φ)μ_a, k = φk_o + (1−φ)k_a.
    ``rule="dilute"`` (droplets suspended in air, φ ≪ 1): Einstein (1906) viscosity
    μ = μ_a(1 + 2.5φ) and Maxwell (1873) conductivity
    k = k_a[1 + 3φ(k_o − k_a)/(k_o + 2k_a − φ(k_o − k_a))]; the carrier gas sets the transport
    properties, so Pr stays near that of air.
    Both: ρc_p volume-weighted, c_p = (φρ_o c_o + (1−φ)ρ_a c_a)/ρ (the heat capacity per volume exact).
    """
    phi = float(oil_volume_fraction)
    if not 0.0 <= phi <= 1.0:
        raise InputError("oil_volume_fraction", oil_volume_fraction, "0 <= phi <= 1")
    choice("mist rule", rule, MIST_RULES)
    rho = phi * oil.density_kg_per_m3 + (1 - phi) * air.density_kg_per_m3
    cp = (phi * oil.density_kg_per_m3 * oil.specific_heat_j_per_kg_k
          + (1 - phi) * air.density_kg_per_m3 * air.specific_heat_j_per_kg_k) / rho
    if rule == "volume":
        mu = phi * oil.dynamic_viscosity_pa_s + (1 - phi) * air.dynamic_viscosity_pa_s
        k = phi * oil.conductivity_w_per_m_k + (1 - phi) * air.conductivity_w_per_m_k
    else:
        mu = air.dynamic_viscosity_pa_s * (1 + 2.5 * phi)
        ko, ka = oil.conductivity_w_per_m_k, air.conductivity_w_per_m_k
        k = ka * (1 + 3 * phi * (ko - ka) / (ko + 2 * ka - phi * (ko - ka)))
    return FluidProperties("mist", oil.temperature_k, rho, mu, cp, k)


def fluid_properties(medium: str, temperature_k: float, lubricant=None,
                     oil_volume_fraction: float = 0.05, mist_rule: str = "volume") -> FluidProperties:
    """Properties of ``medium`` in {"oil", "air", "mist"} at ``temperature_k`` (the medium is an
    explicit choice: it decides whether the gears heat up at all, model.md §4)."""
    choice("medium", medium, MEDIA)
    if medium == "air":
        return air_properties(temperature_k)
    if lubricant is None:
        raise InputError("lubricant", None, f"a Lubricant for medium {medium!r}")
    oil = oil_properties(lubricant, temperature_k)
    if medium == "oil":
        return oil
    return mist_properties(oil, air_properties(temperature_k), oil_volume_fraction, mist_rule)


def medium_properties(lubricant, temperature_k: float | None = None, mist_rule: str = "volume") -> FluidProperties:
    """Properties of the lubricant's own ``medium`` and ``oil_volume_fraction`` at
    ``temperature_k`` (default: the oil inlet temperature); ``mist_rule`` of :func:`mist_properties`."""
    t = lubricant.inlet_temperature_k if temperature_k is None else temperature_k
    return fluid_properties(lubricant.medium, t, lubricant, getattr(lubricant, "oil_volume_fraction", 0.05),
                            mist_rule)


class _DefaultOptions:
    mist_property_rule = "volume"
    flank_length_scale = "pitch_radius"
    convection_factor = 1.0


def _model(case):
    """The case's model options (``case.model``; the defaults for objects without them)."""
    return getattr(case, "model", None) or _DefaultOptions


def disc_htc_laminar(omega_rad_per_s: float, fluid: FluidProperties, wall_exponent: float = 2.0) -> float:
    """Laminar free-rotating-disc coefficient h = 0.308 k (m+2)^0.5 Pr^0.5 (ω/ν)^0.5 (W/(m² K))
    (Dorfman 1963; model.md §4); independent of radius. ``wall_exponent`` m: wall temperature
    excess ∝ r^m (default 2)."""
    w = float(positive("omega_rad_per_s", omega_rad_per_s))
    return (0.308 * fluid.conductivity_w_per_m_k * math.sqrt(wall_exponent + 2) * math.sqrt(fluid.prandtl)
            * math.sqrt(w / fluid.kinematic_viscosity_m2_per_s))


def disc_htc_turbulent(omega_rad_per_s: float, radius_m, fluid: FluidProperties,
                       wall_exponent: float = 2.0):
    """Turbulent free-rotating-disc coefficient h = 0.0197 (m+2.6)^0.2 k Pr^0.6 (ω/ν)^0.8 r^0.6
    (W/(m² K)) (Dorfman 1963; model.md §4)."""
    w = float(positive("omega_rad_per_s", omega_rad_per_s))
    r = positive("radius_m", radius_m)
    return (0.0197 * (wall_exponent + 2.6) ** 0.2 * fluid.conductivity_w_per_m_k * fluid.prandtl ** 0.6
            * (w / fluid.kinematic_viscosity_m2_per_s) ** 0.8 * r ** 0.6)


def disc_transition_radius_m(omega_rad_per_s: float, fluid: FluidProperties,
                             critical_reynolds: float = 2.5e5) -> float:
    """Radius where Re_r = ω r²/ν reaches Re_c: r_c = √(Re_c ν/ω) (m) (model.md §4)."""
    w = float(positive("omega_rad_per_s", omega_rad_per_s))
    return math.sqrt(critical_reynolds * fluid.kinematic_viscosity_m2_per_s / w)


def end_face_htc(omega_rad_per_s: float, radius_m, fluid: FluidProperties, regime: str = "local",
                 wall_exponent: float = 2.0, critical_reynolds: float = 2.5e5):
    """End-face convection coefficient h(r) of a rotating gear body (W/(m² K)) (model.md §4).

    ``regime``: "laminar", "turbulent" or "local" (default: laminar for r < r_c, turbulent
    beyond, with r_c from :func:`disc_transition_radius_m`). ω = 0 gives 0 (no forced convection).
    """
    choice("regime", regime, ("laminar", "turbulent", "local"))
    r = positive("radius_m", radius_m)
    if float(omega_rad_per_s) == 0.0:
        return np.zeros_like(r)
    lam = np.full_like(r, disc_htc_laminar(omega_rad_per_s, fluid, wall_exponent))
    if regime == "laminar":
        return lam
    turb = disc_htc_turbulent(omega_rad_per_s, r, fluid, wall_exponent)
    if regime == "turbulent":
        return turb
    return np.where(r < disc_transition_radius_m(omega_rad_per_s, fluid, critical_reynolds), lam, turb)


def flank_htc(speed_m_per_s, length_m: float, fluid: FluidProperties):
    """Tooth-flank convection coefficient h = 0.228 Re^0.731 Pr^(1/3) k/L (W/(m² K)), Re = uL/ν
    (Handschuh & Kicher 1996; model.md §4).

    Parameters
    ----------
    speed_m_per_s : array_like
        Flank speed relative to the medium u (m/s), >= 0.
    length_m : float
        Characteristic length L (m); :func:`case_flank_htc` takes the pitch radius.
    """
    u = as_array(speed_m_per_s)
    if np.any(u < 0):
        raise InputError("speed_m_per_s", speed_m_per_s, ">= 0")
    L = float(positive("length_m", length_m))
    re = u * L / fluid.kinematic_viscosity_m2_per_s
    return 0.228 * re ** 0.731 * fluid.prandtl ** (1 / 3) * fluid.conductivity_w_per_m_k / L


def body_spin_rad_per_s(case_or_gearset, sun_speed_rad_per_s: float, gear: str) -> float:
    """Spin of ``gear`` relative to the medium it runs in (rad/s) [L].

    Sun: its absolute speed ω_s. Planet: its carrier-frame spin |ω_p^c| (the medium inside the
    set is dragged round with the carrier). Ring: |ω_c| (fixed ring, medium moving with the
    carrier). Stated as a modelling choice; pass ω explicitly to :func:`end_face_htc` otherwise.
    """
    from .kinematics import carrier_frame_speeds

    gs = getattr(case_or_gearset, "gearset", case_or_gearset)
    w = carrier_frame_speeds(sun_speed_rad_per_s, gs.z_sun, gs.z_planet, gs.z_ring)
    return {"sun": w.sun, "planet": abs(w.planet_c), "ring": abs(w.carrier)}[choice("gear", gear, ("sun", "planet", "ring"))]


def case_end_face_htc(case, gear: str, radius_m, sun_speed_rad_per_s: float | None = None,
                      temperature_k: float | None = None, regime: str = "local"):
    """End-face h(r) (W/(m² K)) of ``gear`` for ``case``: the case's medium at the oil inlet
    temperature (or ``temperature_k``), spin from :func:`body_spin_rad_per_s`; the case's
    ``model.mist_property_rule`` and ``model.convection_factor`` apply."""
    w_s = case.operating_point.sun_speed_rad_per_s if sun_speed_rad_per_s is None else sun_speed_rad_per_s
    opts = _model(case)
    fluid = medium_properties(case.lubricant, temperature_k, opts.mist_property_rule)
    return opts.convection_factor * end_face_htc(body_spin_rad_per_s(case, w_s, gear), radius_m, fluid, regime)


def case_flank_htc(case, gear: str, radius_m=None, sun_speed_rad_per_s: float | None = None,
                   temperature_k: float | None = None, length_m: float | None = None):
    """Flank h (W/(m² K)) of ``gear`` for ``case``: u = ω r with ω from
    :func:`body_spin_rad_per_s`, r = pitch radius by default; L from the case's
    ``model.flank_length_scale`` (pitch radius, or the tooth depth (h_a* + h_f*) m) unless
    ``length_m`` is given; ``model.mist_property_rule`` and ``model.convection_factor`` apply."""
    from ._common import geometry

    gs = case.gearset
    r_p = geometry.gear_radii(gs, gear).pitch_m
    w_s = case.operating_point.sun_speed_rad_per_s if sun_speed_rad_per_s is None else sun_speed_rad_per_s
    r = as_array(r_p if radius_m is None else radius_m)
    opts = _model(case)
    if length_m is None:
        length_m = r_p if opts.flank_length_scale == "pitch_radius" else \
            (gs.addendum_coef + gs.dedendum_coef) * gs.module_m
    fluid = medium_properties(case.lubricant, temperature_k, opts.mist_property_rule)
    return opts.convection_factor * flank_htc(body_spin_rad_per_s(case, w_s, gear) * r, length_m, fluid)
