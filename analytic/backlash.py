"""Backlash of the sun–planet and planet–ring meshes and its thermal change along the line of action.

Sources: base-circle backlash (ISO 21771:2007 §5; Colbourne 1987 ch. 4 for internal gears):
external j_bn = p_b − s_b1 − s_b2 + 2(r_b1 + r_b2) inv α_w; internal j_bn = e_b2 − s_b1
− 2(r_b2 − r_b1) inv α_w; linearised increments of model.md §8. Normal backlash (along the line of
action), m. The dead-zone half backlash of the dynamics is j/2.

Thermal change at a contact position s: each gear's deformed flank near its contact radius r is
the involute of base radius r_b' = r_b r'/r through the displaced point (the pressure angle at the
point is kept, exact for a homothety) with half angle θ' of
:func:`~planetherm.analytic.deformation.tooth_thermal_deformation`; its base thickness is
s_b' = 2r_b'(θ' + inv α_r) (ring: the tooth's 2r_b'(θ' − inv α_r)). The backlash is that of the
driving gear's tooth (gear 1) in the space of gear 2, e_b2' = p_b2' − s_b2' with gear 2's **own**
hot base pitch p_b2' = 2πr_b2'/z_2: the two gears' base pitches are not averaged, since a hot
base-pitch mismatch p_b1' − p_b2' is a pitch error (the neighbouring pair's gap differs by it;
the dynamics sees it as transmission error, :mod:`.transmission_error`). Uniform ΔT with the
carrier (and, for the ring held in its housing, the housing) at the same ΔT gives Δj = j α ΔT
exactly (docs/model.md §8).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import as_array, geometry
from .deformation import tooth_thermal_deformation

__all__ = ["external_backlash", "internal_backlash", "BacklashChange", "backlash_change",
           "linearised_backlash_change"]


def _inv(a):
    return np.tan(a) - a


def external_backlash(base_pitch_m, base_thickness_1_m, base_thickness_2_m, base_radius_1_m,
                      base_radius_2_m, centre_distance_m):
    """Normal backlash of an external pair, j_bn = p_b − s_b1 − s_b2 + 2(r_b1 + r_b2) inv α_w (m),
    cos α_w = (r_b1 + r_b2)/a (ISO 21771; model.md §8)."""
    r = as_array(base_radius_1_m) + as_array(base_radius_2_m)
    aw = np.arccos(r / as_array(centre_distance_m))
    return as_array(base_pitch_m) - as_array(base_thickness_1_m) - as_array(base_thickness_2_m) + 2 * r * _inv(aw)


def internal_backlash(base_space_2_m, base_thickness_1_m, base_radius_1_m, base_radius_2_m,
                      centre_distance_m):
    """Normal backlash of an internal pair, j_bn = e_b2 − s_b1 − 2(r_b2 − r_b1) inv α_w (m),
    cos α_w = (r_b2 − r_b1)/a (Colbourne 1987; model.md §8)."""
    r = as_array(base_radius_2_m) - as_array(base_radius_1_m)
    aw = np.arccos(r / as_array(centre_distance_m))
    return as_array(base_space_2_m) - as_array(base_thickness_1_m) - 2 * r * _inv(aw)


def linearised_backlash_change(internal: bool, operating_pressure_angle_rad: float, d_base_radius_1_m,
                               d_base_radius_2_m, d_base_thickness_1_m, d_second_m, d_centre_distance_m=0.0):
    """Linearised backlash increment (m) (model.md §8).

    External: Δj = Δp_b − Δs_b1 − Δs_b2 − 2α_w(Δr_b1 + Δr_b2) + 2 sin α_w Δa, with
    ``d_second_m`` = Δp_b − Δs_b2.
    Internal: Δj = Δe_b2 − Δs_b1 + 2α_w(Δr_b2 − Δr_b1) − 2 sin α_w Δa, with ``d_second_m`` = Δe_b2.
    """
    aw = float(operating_pressure_angle_rad)
    dr1, dr2 = as_array(d_base_radius_1_m), as_array(d_base_radius_2_m)
    da = as_array(d_centre_distance_m)
    if internal:
        return as_array(d_second_m) - as_array(d_base_thickness_1_m) + 2 * aw * (dr2 - dr1) - 2 * math.sin(aw) * da
    return as_array(d_second_m) - as_array(d_base_thickness_1_m) - 2 * aw * (dr1 + dr2) + 2 * math.sin(aw) * da


@dataclass(frozen=True)
class BacklashChange:
    """Normal backlash along the line of action of one mesh (m), cold and hot.

    ``nominal_m`` j (cold), ``exact_m`` j' − j from the deformed base-circle quantities,
    ``linearised_m`` the linearised increment; ``centre_distance_change_m`` Δa (carrier option).
    """

    mesh: str
    s_m: np.ndarray
    nominal_m: float
    exact_m: np.ndarray
    linearised_m: np.ndarray
    centre_distance_change_m: float

    @property
    def hot_backlash_m(self) -> np.ndarray:
        return self.nominal_m + self.exact_m


def _base_quantities(gearset, gear, radius, delta_t, alpha, nu, **kw):
    """(r_b, s_b or ring tooth base thickness, r_b', s_b') at contact radii ``radius``."""
    rb = geometry.gear_radii(gearset, gear).base_m
    d = tooth_thermal_deformation(gearset, gear, radius, delta_t, alpha, nu, **kw)
    inv_r = _inv(np.arccos(np.clip(rb / d.radius_m, -1, 1)))
    sign = -1.0 if gear == "ring" else 1.0
    sb = 2 * rb * (d.half_angle_rad + sign * inv_r)
    rb_new = rb * d.new_radius_m / d.radius_m
    sb_new = 2 * rb_new * (d.new_half_angle_rad + sign * inv_r)
    return rb, sb, rb_new, sb_new


def backlash_change(gearset, mesh: str, materials: dict, delta_t: dict, s_m=None, n: int = 201,
                    carrier_delta_t_k: float | None = None, carrier_expansion_per_k: float | None = None,
                    **deformation_options) -> BacklashChange:
    """Thermal backlash change along the line of action of ``mesh`` (model.md §8).

    Parameters
    ----------
    gearset : GearSet
    mesh : {"sun_planet", "planet_ring"}
    materials : dict
        Material per gear (α, ν).
    delta_t : dict
        Temperature rise per gear name: number, callable ΔT(r) or (radii, values) (K).
    s_m : array_like, optional
        Contact positions (m); default ``n`` points A → E.
    carrier_delta_t_k : float, optional
        Carrier temperature rise; if given, Δa = α_c ΔT_c a' (default: no carrier growth).
    carrier_expansion_per_k : float, optional
        α_c (default: the planet material's α).
    deformation_options
        ``ring_boundary``, ``housing_delta_t_k``, ``housing_expansion_per_k``, ``plane`` of
        :func:`~planetherm.analytic.deformation.tooth_thermal_deformation`.
    """
    g = geometry.mesh_geometry(gearset, mesh)
    s = g.positions(n) if s_m is None else as_array(s_m)
    m1, m2 = materials[g.gear_1], materials[g.gear_2]
    rb1, sb1, rb1n, sb1n = _base_quantities(gearset, g.gear_1, g.radius_1(s), delta_t[g.gear_1],
                                            m1.thermal_expansion_per_k, m1.poisson_ratio, **deformation_options)
    rb2, sb2, rb2n, sb2n = _base_quantities(gearset, g.gear_2, g.radius_2(s), delta_t[g.gear_2],
                                            m2.thermal_expansion_per_k, m2.poisson_ratio, **deformation_options)
    a = g.centre_distance_m
    da = 0.0
    if carrier_delta_t_k is not None:
        alpha_c = materials["planet"].thermal_expansion_per_k if carrier_expansion_per_k is None \
            else carrier_expansion_per_k
        da = alpha_c * float(carrier_delta_t_k) * a
    z1, z2 = g.z_1, g.z_2
    if g.internal:
        eb2, eb2n = 2 * np.pi * rb2 / z2 - sb2, 2 * np.pi * rb2n / z2 - sb2n
        j0 = internal_backlash(eb2, sb1, rb1, rb2, a)
        j1 = internal_backlash(eb2n, sb1n, rb1n, rb2n, a + da)
        lin = linearised_backlash_change(True, g.operating_pressure_angle_rad, rb1n - rb1, rb2n - rb2,
                                         sb1n - sb1, eb2n - eb2, da)
    else:
        pb, pbn = 2 * np.pi * rb2 / z2, 2 * np.pi * rb2n / z2  # gear 2's own base pitch
        j0 = external_backlash(pb, sb1, sb2, rb1, rb2, a)
        j1 = external_backlash(pbn, sb1n, sb2n, rb1n, rb2n, a + da)
        lin = linearised_backlash_change(False, g.operating_pressure_angle_rad, rb1n - rb1, rb2n - rb2,
                                         sb1n - sb1, (pbn - pb) - (sb2n - sb2), da)
    return BacklashChange(mesh, s, float(np.mean(j0)), j1 - j0, lin, da)
