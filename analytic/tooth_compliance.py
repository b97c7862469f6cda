"""Compliance of one spur-gear tooth by the potential-energy (beam) method.

Sources: Yang & Lin, *J. Mech. Trans. Autom. Des.* 109 (1987) 189–196 (bending, axial);
Tian, MSc thesis, Univ. of Alberta (2004) (shear); Wu, Zuo & Parey, *Mech. Mach. Theory* 43 (2008)
1138–1153; Sainsot, Velex & Duverger, *J. Mech. Des.* 126 (2004) 748–752 (fillet foundation,
coefficients of their Table 1); Liang, Zuo & Pandey, *Mech. Mach. Theory* 76 (2014) 20–38 (ring
teeth); the correction for a root circle inside the base circle follows Wan et al., *Eng. Fail.
Anal.* 42 (2014) and Ma et al., *Mech. Syst. Signal Process.* 70 (2016) (a straight profile from
the base circle to the root circle). SI units; compliances in m/N.

The tooth is a cantilever on the root circle with half-thickness h(x) along its centre line x
(distance from the gear centre). A force F normal to the flank at K, at load angle α_1 to the
perpendicular of the centre line, gives

1/k_b = ∫ [(x_K − x) cos α_1 − h_K sin α_1]²/(E I_x) dx,  I_x = (2h)³b/12,
1/k_s = ∫ 1.2 cos² α_1/(G A_x) dx,  1/k_a = ∫ sin² α_1/(E A_x) dx,  A_x = 2hb, G = E/(2(1+ν)).

External teeth: α_1 = α_K − θ(r_K); ring teeth: α_1 = α_K + θ(r_K), with α_K the pressure angle
and θ the half tooth angle at the contact radius, and |x_K − x| as the arm (the ring tooth points
inward).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from planetherm.errors import ModelValidityWarning

from ._common import InputError, as_array, choice, geometry, positive

__all__ = ["SAINSOT_COEFFICIENTS", "SAINSOT_VALIDITY", "SainsotRangeWarning", "sainsot_in_range",
           "sainsot_polynomials",
           "fillet_foundation_compliance", "ToothModel", "tooth_model", "ToothCompliance",
           "tooth_compliance", "hertz_contact_stiffness", "ROOT_CORRECTIONS", "PLANE_MODELS",
           "RING_FOUNDATIONS"]

ROOT_CORRECTIONS = ("radial", "parallel", "none")
PLANE_MODELS = ("stress", "strain")
RING_FOUNDATIONS = ("sainsot", "none")

# Sainsot, Velex & Duverger (2004), Table 1: X_i*(h_fi, θ_f) = A_i/θ_f² + B_i h_fi² + C_i h_fi/θ_f
# + D_i/θ_f + E_i h_fi + F_i for X = L*, M*, P*, Q*  (rows: A, B, C, D, E, F).
SAINSOT_COEFFICIENTS = {
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}
# Domain of the fit (Sainsot et al. 2004) [M]: 1.4 <= h_f <= 7, 0.01 <= θ_f <= 0.12 rad.
SAINSOT_VALIDITY = {"h_f": (1.4, 7.0), "theta_f": (0.01, 0.12)}


class SainsotRangeWarning(ModelValidityWarning):
    """The fillet-foundation formula is used outside the (h_f, θ_f) domain of its fit."""


def sainsot_in_range(h_f: float, theta_f_rad: float) -> bool:
    """Whether (h_f, θ_f) lies in the fit domain :data:`SAINSOT_VALIDITY` of Sainsot et al. 2004."""
    (h0, h1), (t0, t1) = SAINSOT_VALIDITY["h_f"], SAINSOT_VALIDITY["theta_f"]
    return h0 <= float(h_f) <= h1 and t0 <= float(theta_f_rad) <= t1


def sainsot_polynomials(h_f: float, theta_f_rad: float) -> dict:
    """L*, M*, P*, Q* of Sainsot et al. (2004) Table 1 at h_f = r_f/r_int and θ_f (rad)."""
    h, t = float(h_f), float(theta_f_rad)
    return {k: a / t ** 2 + b * h ** 2 + c * h / t + d / t + e * h + f
            for k, (a, b, c, d, e, f) in SAINSOT_COEFFICIENTS.items()}


def fillet_foundation_compliance(load_angle_rad, u_f_m, root_thickness_m: float, h_f: float,
                                 theta_f_rad: float, youngs_modulus_pa: float, face_width_m: float):
    """Fillet-foundation compliance 1/k_f (m/N) (Sainsot, Velex & Duverger 2004, eq. 7).

    δ_f/F = cos²α_m/(E b) [L*(u_f/S_f)² + M*(u_f/S_f) + P*(1 + Q* tan²α_m)].

    Parameters
    ----------
    load_angle_rad : array_like
        α_m, angle of the force to the perpendicular of the tooth centre line (rad).
    u_f_m : array_like
        Distance from the root circle to the point where the line of the force meets the tooth
        centre line (m).
    root_thickness_m : float
        S_f = 2 r_f θ_f, tooth thickness at the root circle (m).
    h_f : float
        r_f/r_int (root radius over bore radius).
    theta_f_rad : float
        Half angle of the tooth at the root circle (rad).
    youngs_modulus_pa, face_width_m : float
        E (Pa, plane-strain value for wide teeth if wanted) and b (m).
    """
    if not sainsot_in_range(h_f, theta_f_rad):
        import warnings

        warnings.warn(f"Sainsot et al. (2004) fillet-foundation fit used outside its domain: h_f = "
                      f"{float(h_f):.3f} (fit 1.4–7), θ_f = {float(theta_f_rad):.4f} rad (fit 0.01–0.12)",
                      SainsotRangeWarning, stacklevel=2)
    p = sainsot_polynomials(h_f, theta_f_rad)
    a = as_array(load_angle_rad)
    ratio = as_array(u_f_m) / float(positive("root_thickness_m", root_thickness_m))
    return (np.cos(a) ** 2 / (float(positive("youngs_modulus_pa", youngs_modulus_pa))
                              * float(positive("face_width_m", face_width_m)))
            * (p["L"] * ratio ** 2 + p["M"] * ratio + p["P"] * (1 + p["Q"] * np.tan(a) ** 2)))


def _inv(a):
    return np.tan(a) - a


@dataclass(frozen=True)
class ToothModel:
    """Geometry of one tooth for the potential-energy method (m, rad).

    ``theta_ref`` fixes the involute half angle: external θ(r) = θ_ref − inv α_r, ring
    θ(r) = θ_ref + inv α_r, with cos α_r = r_b/r (θ_ref = s/(2r) + inv α on the reference circle,
    resp. π/z − e/(2r) − inv α for the ring). ``theta_root`` is the half angle at the root circle
    (external: fillet end, from the basic rack; ring: the involute value). ``body_radius_m``: bore
    radius (external) or rim outer radius (ring).
    """

    gear: str
    internal: bool
    teeth: int
    base_radius_m: float
    root_radius_m: float
    tip_radius_m: float
    theta_ref: float
    theta_root: float
    body_radius_m: float

    def half_angle(self, radius_m):
        """Half tooth angle θ(r) on the involute (rad); r >= r_b."""
        r = as_array(radius_m)
        a = np.arccos(np.clip(self.base_radius_m / r, -1.0, 1.0))
        return self.theta_ref + _inv(a) if self.internal else self.theta_ref - _inv(a)

    def load_angle(self, radius_m):
        """Load angle α_1 at a contact at ``radius_m`` (rad): α_K ∓ θ(r_K) (module docstring)."""
        r = as_array(radius_m)
        a = np.arccos(np.clip(self.base_radius_m / r, -1.0, 1.0))
        return a + self.half_angle(r) if self.internal else a - self.half_angle(r)


def tooth_model(gearset, gear: str) -> ToothModel:
    """:class:`ToothModel` of ``gear`` of ``gearset`` (thickness allowance included).

    External root half angle from the basic rack of :class:`GearSet` (fillet end on the root
    circle): θ_f = [π/2 + 2(h_f* − ρ_f*) tan α + 2ρ_f*/cos α]/z (profile shift does not move it).
    """
    choice("gear", gear, ("sun", "planet", "ring"))
    rad = geometry.gear_radii(gearset, gear)
    z = gearset.teeth(gear)
    a0 = gearset.pressure_angle_rad
    s_ref = float(geometry.tooth_thickness(gearset, gear, rad.pitch_m))
    if gear == "ring":
        theta_ref = s_ref / (2 * rad.pitch_m) - float(_inv(a0))
        theta_root = theta_ref + float(_inv(math.acos(rad.base_m / rad.root_m)))
        body = gearset.ring_outer_radius_m
    else:
        theta_ref = s_ref / (2 * rad.pitch_m) + float(_inv(a0))
        hf, rho = gearset.dedendum_coef, gearset.root_fillet_coef
        theta_root = (math.pi / 2 + 2 * (hf - rho) * math.tan(a0) + 2 * rho / math.cos(a0)) / z
        body = gearset.bore_radius_sun_m if gear == "sun" else gearset.bore_radius_planet_m
    return ToothModel(gear, gear == "ring", z, rad.base_m, rad.root_m, rad.tip_m, theta_ref,
                      theta_root, body)


@dataclass(frozen=True)
class ToothCompliance:
    """Compliances (m/N) of one tooth at the contact radii ``radius_m``."""

    radius_m: np.ndarray
    load_angle_rad: np.ndarray
    bending: np.ndarray
    shear: np.ndarray
    axial: np.ndarray
    fillet: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.bending + self.shear + self.axial + self.fillet


_XG, _WG = np.polynomial.legendre.leggauss(48)


def _segment(r0, r1):
    """Gauss nodes and weights on [r0, r1] (arrays over contact points × nodes)."""
    r0, r1 = np.broadcast_arrays(as_array(r0), as_array(r1))
    half = 0.5 * (r1 - r0)[..., None]
    return 0.5 * (r0 + r1)[..., None] + half * _XG, half * _WG


def tooth_compliance(tooth: ToothModel, radius_m, youngs_modulus_pa: float, poisson_ratio: float,
                     face_width_m: float, *, plane: str = "stress", root_correction: str = "radial",
                     ring_foundation: str = "sainsot") -> ToothCompliance:
    """Bending, shear, axial and fillet-foundation compliances of one tooth (m/N).

    Parameters
    ----------
    tooth : ToothModel
    radius_m : array_like
        Radii of the contact point on this gear (m), on the involute (r_b <= r <= r_a).
    youngs_modulus_pa, poisson_ratio : float
        E (Pa) — pass E(T) for a hot gear — and ν.
    face_width_m : float
        b (m).
    plane : {"stress", "strain"}
        "stress" (default, as in Yang & Lin, Tian, Sainsot, Liang et al.) uses E; "strain" uses
        E/(1 − ν²) in the bending, axial and fillet terms (wide faces).
    root_correction : {"radial", "parallel", "none"}
        Profile between root and base circle when r_f < r_b: straight radial line (default),
        constant thickness h_b, or ignored (integrate from the base circle, the uncorrected form).
    ring_foundation : {"sainsot", "none"}
        Ring rim foundation [L]: "sainsot" (default) applies Sainsot's formula mirrored to the rim,
        h_f = r_outer/r_f, u_f measured outward from the root circle — an extrapolation below the
        fit range h_f >= 1.4, chosen because it brings the mean planet–ring stiffness of the
        reference set within a few per cent of ISO 6336-1's c_γα·b; "none" is a rigid rim (the
        tooth alone, +37 % against ISO for the reference set).
    """
    choice("plane", plane, PLANE_MODELS)
    choice("root_correction", root_correction, ROOT_CORRECTIONS)
    choice("ring_foundation", ring_foundation, RING_FOUNDATIONS)
    r_k = as_array(radius_m)
    rb = tooth.base_radius_m
    if np.any(r_k < rb * (1 - 1e-9)):
        raise InputError("radius_m", float(np.min(r_k)), f">= base radius {rb:.6g} m")
    e = float(positive("youngs_modulus_pa", youngs_modulus_pa))
    nu = float(poisson_ratio)
    b = float(positive("face_width_m", face_width_m))
    g_mod = e / (2 * (1 + nu))
    e_eff = e / (1 - nu ** 2) if plane == "strain" else e
    a1 = tooth.load_angle(r_k)
    th_k = tooth.half_angle(r_k)
    x_k, h_k = r_k * np.cos(th_k), r_k * np.sin(th_k)
    ca, sa = np.cos(a1)[..., None], np.sin(a1)[..., None]

    def integrate(r, w, h, x, dxdr):
        arm = np.abs(x_k[..., None] - x)
        bend = (arm * ca - h_k[..., None] * sa) ** 2 / (e_eff * (2 * h) ** 3 * b / 12)
        shear = 1.2 * ca ** 2 / (g_mod * 2 * h * b)
        axial = sa ** 2 / (e_eff * 2 * h * b)
        jac = np.abs(dxdr) * w
        return (np.sum(bend * jac, -1), np.sum(shear * jac, -1), np.sum(axial * jac, -1))

    def involute_part(r0, r1):
        r, w = _segment(r0, r1)
        th = tooth.half_angle(r)
        sin_a = np.sqrt(np.clip(1 - (rb / r) ** 2, 0, None))
        dth = (sin_a / rb) * (1 if tooth.internal else -1)
        return integrate(r, w, r * np.sin(th), r * np.cos(th), np.cos(th) - r * np.sin(th) * dth)

    if tooth.internal:
        kb, ks, ka = involute_part(r_k, np.full_like(r_k, tooth.root_radius_m))
    else:
        r_start = max(tooth.root_radius_m, rb)
        kb, ks, ka = involute_part(np.full_like(r_k, r_start), r_k)
        if tooth.root_radius_m < rb and root_correction != "none":
            th_b = tooth.half_angle(rb)
            r, w = _segment(np.full_like(r_k, tooth.root_radius_m), np.full_like(r_k, rb))
            if root_correction == "radial":
                parts = integrate(r, w, r * np.sin(th_b), r * np.cos(th_b), np.cos(th_b) + 0 * r)
            else:
                parts = integrate(r, w, rb * np.sin(th_b) + 0 * r, r, 1.0 + 0 * r)
            kb, ks, ka = kb + parts[0], ks + parts[1], ka + parts[2]
    rf = tooth.root_radius_m
    s_f = 2 * rf * tooth.theta_root
    if not tooth.internal:
        u_f = x_k - h_k * np.tan(a1) - rf
        kf = fillet_foundation_compliance(a1, u_f, s_f, rf / tooth.body_radius_m, tooth.theta_root, e_eff, b)
    elif ring_foundation == "sainsot":
        u_f = rf - (x_k + h_k * np.tan(a1))
        kf = fillet_foundation_compliance(a1, u_f, s_f, tooth.body_radius_m / rf, tooth.theta_root, e_eff, b)
    else:
        kf = np.zeros_like(r_k)
    return ToothCompliance(r_k, a1, kb, ks, ka, kf)


def hertz_contact_stiffness(e_star_pa: float, face_width_m: float) -> float:
    """Hertz contact stiffness k_h = π b E*/2 (N/m), i.e. πEb/(4(1 − ν²)) for two equal materials
    (Yang & Sun, *J. Mech. Trans. Autom. Des.* 107 (1985); model.md §8); load-independent."""
    return math.pi * float(positive("face_width_m", face_width_m)) * float(positive("e_star_pa", e_star_pa)) / 2
