"""Analytic thermal deformation of an external gear and of the ring from a radial temperature rise.

Sources: Timoshenko & Goodier, *Theory of Elasticity* (1970) §150 (thin annulus, plane stress,
u = (1+ν)α I(r)/r + C_1 r + C_2/r, I(r) = ∫_a^r ΔT ξ dξ); model.md §6–7 (tooth as a radial strip
on the body, thickness s'(r') = s(r)(1 + αΔT(r)) at r' = r + u_t(r), no double counting of the hoop
growth). Lengths m, temperatures K (rises ΔT over the assembly temperature).

Boundary conditions: the sun and planet bodies (bore → root circle) are free annuli. The ring rim
(root circle → outer radius) is either **free on its outer face** (``"free"``: the study's analytic
model, model.md §7) or **held by the housing** (``"outer_fixed"``: the outer wall follows the
housing's own thermal growth u(b) = α_h ΔT_h b, zero for a housing at the assembly temperature —
the boundary of the FE model, used for backlash and stiffness).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._common import InputError, as_array, choice, geometry, positive

__all__ = ["temperature_profile", "annulus_radial_displacement", "ToothThermalDeformation",
           "tooth_thermal_deformation", "flank_normal_displacement", "BOUNDARIES"]

BOUNDARIES = ("free", "outer_fixed")


def temperature_profile(delta_t):
    """A callable ΔT(r) (K) from a number (uniform), a callable, or sampled ``(radii_m, values_k)``
    (linear interpolation, constant beyond the samples)."""
    if callable(delta_t):
        return lambda r: as_array(delta_t(as_array(r))) + 0 * as_array(r)
    if isinstance(delta_t, tuple) and len(delta_t) == 2:
        rr, tt = as_array(delta_t[0]), as_array(delta_t[1])
        if rr.shape != tt.shape or rr.ndim != 1 or rr.size < 2 or np.any(np.diff(rr) <= 0):
            raise InputError("delta_t", "(radii, values)", "two 1-D arrays of equal length, radii increasing")
        return lambda r: np.interp(as_array(r), rr, tt)
    v = float(as_array(delta_t))
    return lambda r: np.full_like(as_array(r), v)


_XG, _WG = np.polynomial.legendre.leggauss(32)


def _integral(f, a, b):
    """∫_a^b f(ξ) dξ, vectorized over b (Gauss–Legendre on [a, b], 32 points)."""
    b = as_array(b)
    half = 0.5 * (b - a)[..., None]
    xi = 0.5 * (b + a)[..., None] + half * _XG
    return np.sum(f(xi) * half * _WG, axis=-1)


def annulus_radial_displacement(radius_m, delta_t, inner_radius_m: float, outer_radius_m: float,
                                expansion_per_k: float, poisson_ratio: float, boundary: str = "free",
                                plane: str = "stress", outer_displacement_m: float = 0.0):
    """Radial displacement u(r) (m) of an annulus a <= r <= b heated by ΔT(r) (model.md §6).

    u = (1+ν)α I(r)/r + C_1 r + C_2/r with
    free–free: C_1 = (1−ν)α I_b/(b² − a²), C_2 = (1+ν)α a² I_b/(b² − a²);
    outer wall at u(b) = u_b, inner free (σ_r(a) = 0):
    u = (1+ν)α I/r − (1+ν)α I_b[(1−ν)r + (1+ν)a²/r]/[(1−ν)b² + (1+ν)a²]
    + u_b [(1−ν)r + (1+ν)a²/r]/[(1−ν)b + (1+ν)a²/b]
    (Timoshenko & Goodier §150 with the homogeneous solution A r + B/r fitted to u(b) = u_b).
    Plane strain: ν → ν/(1−ν), α → (1+ν)α. A solid disc is a = 0.

    Parameters
    ----------
    radius_m : array_like
        Radii (m) in [a, b].
    delta_t : float, callable or (radii, values)
        Temperature rise ΔT(r) (K), see :func:`temperature_profile`.
    inner_radius_m, outer_radius_m : float
        a >= 0 and b > a (m).
    expansion_per_k, poisson_ratio : float
        α (1/K) and ν.
    boundary : {"free", "outer_fixed"}
    plane : {"stress", "strain"}
    outer_displacement_m : float
        u(b) of ``"outer_fixed"`` (m): the housing's growth; 0 holds the wall where it was.
    """
    choice("boundary", boundary, BOUNDARIES)
    choice("plane", plane, ("stress", "strain"))
    a, b = float(inner_radius_m), float(positive("outer_radius_m", outer_radius_m))
    if not 0 <= a < b:
        raise InputError("inner_radius_m", a, f"0 <= a < outer radius {b}")
    nu, alpha = float(poisson_ratio), float(expansion_per_k)
    if plane == "strain":
        nu, alpha = nu / (1 - nu), (1 + nu) * alpha
    r = positive("radius_m", radius_m)
    dt = temperature_profile(delta_t)
    f = lambda xi: dt(xi) * xi  # noqa: E731
    i_r = _integral(f, a, r)
    i_b = float(_integral(f, a, np.array(b)))
    if boundary == "free":
        c1 = (1 - nu) * alpha * i_b / (b ** 2 - a ** 2)
        c2 = (1 + nu) * alpha * a ** 2 * i_b / (b ** 2 - a ** 2)
        return (1 + nu) * alpha * i_r / r + c1 * r + c2 / r
    shape = (1 - nu) * r + (1 + nu) * a ** 2 / r
    return (1 + nu) * alpha * i_r / r - (1 + nu) * alpha * i_b * shape / ((1 - nu) * b ** 2 + (1 + nu) * a ** 2) \
        + float(outer_displacement_m) * shape / ((1 - nu) * b + (1 + nu) * a ** 2 / b)


@dataclass(frozen=True)
class ToothThermalDeformation:
    """Thermal deformation of the teeth of one gear at radii ``radius_m`` on the tooth.

    ``body_displacement_m``: u_body at the root circle; ``radial_m``: tooth radial growth u_t(r);
    ``thickness_m``/``thickness_change_m``: circular thickness s'(r') and s'(r') − s(r);
    ``new_radius_m`` r' = r + u_t; ``half_angle_rad``/``new_half_angle_rad``: θ = s/(2r) and
    θ' = s'/(2r').
    """

    gear: str
    radius_m: np.ndarray
    body_displacement_m: float
    radial_m: np.ndarray
    new_radius_m: np.ndarray
    thickness_m: np.ndarray
    thickness_change_m: np.ndarray
    half_angle_rad: np.ndarray
    new_half_angle_rad: np.ndarray


def tooth_thermal_deformation(gearset, gear: str, radius_m, delta_t, expansion_per_k: float,
                              poisson_ratio: float, ring_boundary: str = "free",
                              plane: str = "stress", housing_delta_t_k: float = 0.0,
                              housing_expansion_per_k: float | None = None) -> ToothThermalDeformation:
    """Tooth radial and circumferential thermal growth on ``gear`` (model.md §7).

    External: u_t(r) = u_body(r_f) + ∫_{r_f}^{r} αΔT dξ (body = free annulus bore → r_f).
    Ring (teeth inward): u_t(r) = u_body(r_f2) − ∫_r^{r_f2} αΔT dξ (rim r_f2 → r_out, outer face
    free by default — ``ring_boundary="outer_fixed"`` holds it in a housing whose temperature
    rise ``housing_delta_t_k`` (K) and expansion ``housing_expansion_per_k`` (1/K; default the
    ring's α) move the wall by u(r_out) = α_h ΔT_h r_out).
    Thickness s'(r') = s(r)(1 + αΔT(r)) at r' = r + u_t. Uniform ΔT gives r' = r(1 + αΔT) and
    θ' = θ: the homothety (tested).

    Parameters
    ----------
    gearset : GearSet
    gear : {"sun", "planet", "ring"}
    radius_m : array_like
        Radii on the involute flank (m), r >= r_b.
    delta_t : float, callable or (radii, values)
        ΔT(r) over the body and teeth (K).
    expansion_per_k, poisson_ratio : float
        α (1/K), ν.
    """
    choice("gear", gear, ("sun", "planet", "ring"))
    rad = geometry.gear_radii(gearset, gear)
    r = positive("radius_m", radius_m)
    dt = temperature_profile(delta_t)
    alpha = float(expansion_per_k)
    a_dt = lambda xi: alpha * dt(xi)  # noqa: E731
    rf = rad.root_m
    if gear == "ring":
        r_out = gearset.ring_outer_radius_m
        a_h = alpha if housing_expansion_per_k is None else float(housing_expansion_per_k)
        u_b = float(annulus_radial_displacement(np.array(rf), dt, rf, r_out, alpha, poisson_ratio,
                                                ring_boundary, plane,
                                                outer_displacement_m=a_h * float(housing_delta_t_k) * r_out))
        u_t = u_b - (_integral(a_dt, 0.0, np.full_like(r, rf)) - _integral(a_dt, 0.0, r))
    else:
        bore = gearset.bore_radius_sun_m if gear == "sun" else gearset.bore_radius_planet_m
        u_b = float(annulus_radial_displacement(np.array(rf), dt, bore, rf, alpha, poisson_ratio,
                                                "free", plane))
        u_t = u_b + _integral(a_dt, 0.0, r) - float(_integral(a_dt, 0.0, np.array(rf)))
    s = as_array(geometry.tooth_thickness(gearset, gear, r))
    s_new = s * (1 + alpha * dt(r))
    r_new = r + u_t
    return ToothThermalDeformation(gear, r, u_b, u_t, r_new, s_new, s_new - s, s / (2 * r),
                                   s_new / (2 * r_new))


def flank_normal_displacement(deformation: ToothThermalDeformation, base_radius_m: float,
                              internal: bool):
    """Displacement of the flank points along the flank normal, toward the mate (m) (model.md §7).

    The flank point P = r(sin θ, cos θ) (tooth centre line on y) moves to P' = r'(sin θ', cos θ').
    The normal is the line of action through P, tangent to the base circle at T: outward normal
    n = (P − T)/|P − T| for external teeth, (T − P)/|P − T| for ring teeth (the ring tooth
    occupies the side of larger θ). δ_n = (P' − P)·n; a homothety ε gives δ_n = ερ (external) and
    −ερ (ring), ρ = √(r² − r_b²).
    """
    d = deformation
    r, th = d.radius_m, d.half_angle_rad
    rb = float(base_radius_m)
    alpha_r = np.arccos(np.clip(rb / r, -1, 1))
    # tangency point: at polar angle θ − α_r (external) or θ + α_r (ring), radius r_b
    phi_t = th + alpha_r if internal else th - alpha_r
    p = np.stack([r * np.sin(th), r * np.cos(th)])
    t = np.stack([rb * np.sin(phi_t), rb * np.cos(phi_t)])
    p_new = np.stack([d.new_radius_m * np.sin(d.new_half_angle_rad), d.new_radius_m * np.cos(d.new_half_angle_rad)])
    n = (t - p) if internal else (p - t)
    norm = np.linalg.norm(n, axis=0)
    n = n / np.where(norm > 0, norm, 1.0)
    return np.sum((p_new - p) * n, axis=0)
