"""Thermal stiffness, coupled mesh stiffness, and the alternative that carries the thermal
displacement as backlash and transmission error.

Source: model.md §8 [L]: δ_T = thermal displacement of both flanks along the line of action at the
contact point K (positive toward the mate), k_T = F_n/δ_T, 1/k_c = 1/k_m(E(T)) + 1/k_T — the
study's reading. Its use of a thermal "stiffness" has no mechanical basis of its own (a thermal
displacement is an imposed strain, not a compliance), so the cleaner alternative is offered:
the thermal displacement as an imposed mesh error e_T and the hot backlash j + Δj. SI: N/m, m, N.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ._common import as_array, geometry
from .backlash import backlash_change
from .contact import mesh_normal_force_n
from .deformation import flank_normal_displacement, tooth_thermal_deformation
from .stiffness import mesh_stiffness_cycle, pair_stiffness_function

__all__ = ["thermal_displacement", "thermal_stiffness", "coupled_stiffness", "CoupledMeshStiffness",
           "coupled_mesh_stiffness"]


def thermal_displacement(gearset, mesh: str, materials: dict, delta_t: dict, s_m, carrier_delta_t_k=None,
                         carrier_expansion_per_k=None, **deformation_options):
    """δ_T(s): thermal flank displacements of both gears along the LOA at s, toward the mate (m).

    δ_T = δ_n1(r_1(s)) + δ_n2(r_2(s)) ∓ Δa sin α_w (carrier growth separates external gears and
    closes internal ones) (model.md §8).
    """
    g = geometry.mesh_geometry(gearset, mesh)
    s = as_array(s_m)
    total = np.zeros_like(s)
    for gear, rad, rb in ((g.gear_1, g.radius_1(s), g.base_radius_1_m), (g.gear_2, g.radius_2(s), g.base_radius_2_m)):
        m = materials[gear]
        d = tooth_thermal_deformation(gearset, gear, rad, delta_t[gear], m.thermal_expansion_per_k,
                                      m.poisson_ratio, **deformation_options)
        total = total + flank_normal_displacement(d, rb, gear == "ring")
    if carrier_delta_t_k is not None:
        alpha_c = materials["planet"].thermal_expansion_per_k if carrier_expansion_per_k is None \
            else carrier_expansion_per_k
        da = alpha_c * float(carrier_delta_t_k) * g.centre_distance_m
        total = total + (1 if g.internal else -1) * da * math.sin(g.operating_pressure_angle_rad)
    return total


def thermal_stiffness(normal_force_n, thermal_displacement_m):
    """k_T = F_n/|δ_T| (N/m) (model.md §8, the study's reading); ∞ where δ_T = 0. The magnitude is
    used: a flank receding from its mate (δ_T < 0) has the same 'stiffness' as one approaching."""
    d = np.abs(as_array(thermal_displacement_m))
    f = as_array(normal_force_n)
    with np.errstate(divide="ignore"):
        return np.where(d > 0, f / np.where(d > 0, d, 1.0), np.inf)


def coupled_stiffness(mesh_stiffness_n_per_m, thermal_stiffness_n_per_m):
    """1/k_c = 1/k_m + 1/k_T (N/m) (model.md §8)."""
    return 1.0 / (1.0 / as_array(mesh_stiffness_n_per_m) + 1.0 / as_array(thermal_stiffness_n_per_m))


@dataclass(frozen=True)
class CoupledMeshStiffness:
    """Hot mesh stiffness of one mesh over a mesh cycle (N/m, m).

    ``mesh_stiffness_n_per_m``: k_m(φ) with E(T); ``thermal_displacement_m``: δ_T(φ), the
    stiffness-weighted mean over the pairs in contact; ``thermal_stiffness_n_per_m`` = F_n/|δ_T|;
    ``coupled_n_per_m`` = (1/k_m + 1/k_T)⁻¹ and its mean ``coupled_mean_n_per_m`` (study's
    reading). Alternative: ``transmission_error_m`` e_T(φ) = δ_T(φ) as an imposed mesh error
    (positive = interference) and ``hot_half_backlash_m`` = (j + Δj)/2 at the pitch point.
    """

    mesh: str
    phase: np.ndarray
    normal_force_n: float
    mesh_stiffness_n_per_m: np.ndarray
    thermal_displacement_m: np.ndarray
    thermal_stiffness_n_per_m: np.ndarray
    coupled_n_per_m: np.ndarray
    mesh_mean_n_per_m: float
    coupled_mean_n_per_m: float
    transmission_error_m: np.ndarray
    nominal_half_backlash_m: float
    hot_half_backlash_m: float


def coupled_mesh_stiffness(gearset, mesh: str, materials: dict, delta_t: dict, sun_torque_n_m: float,
                           bulk_temperature_k: dict | None = None, n_phase: int = 200,
                           carrier_delta_t_k=None, carrier_expansion_per_k=None,
                           stiffness_options: dict | None = None,
                           **deformation_options) -> CoupledMeshStiffness:
    """Coupled (thermal + elastic) mesh stiffness over one mesh cycle, and the alternative.

    Parameters
    ----------
    gearset, mesh, materials
        As elsewhere.
    delta_t : dict
        Temperature rise per gear (number, callable or (radii, values)) (K).
    sun_torque_n_m : float
        For F_n = T_s/(N r_bs).
    bulk_temperature_k : dict, optional
        Absolute bulk temperature per gear for E(T) in k_m (default: E_0).
    carrier_delta_t_k, carrier_expansion_per_k : float, optional
        Carrier temperature rise (K) and α_c (1/K).
    deformation_options
        ``ring_boundary``, ``housing_delta_t_k``, … of
        :func:`~planetherm.analytic.deformation.tooth_thermal_deformation`.
    """
    g = geometry.mesh_geometry(gearset, mesh)
    opts = stiffness_options or {}
    cyc = mesh_stiffness_cycle(gearset, mesh, materials, n_phase=n_phase, temperature_k=bulk_temperature_k, **opts)
    k_pair = pair_stiffness_function(gearset, mesh, materials, bulk_temperature_k, **opts)
    phase = cyc.phase
    num = np.zeros_like(phase)
    den = np.zeros_like(phase)
    for j in range(int(np.ceil(g.contact_ratio)) + 1):
        s = g.s_a_m + (phase + j) * g.base_pitch_m
        ok = s <= g.s_e_m
        if np.any(ok):
            k = k_pair(s[ok])
            d = thermal_displacement(gearset, mesh, materials, delta_t, s[ok], carrier_delta_t_k,
                                     carrier_expansion_per_k, **deformation_options)
            num[ok] += k * d
            den[ok] += k
    delta = num / den
    f_n = mesh_normal_force_n(gearset, sun_torque_n_m)
    k_t = thermal_stiffness(f_n, delta)
    k_c = coupled_stiffness(cyc.stiffness_n_per_m, k_t)
    bl = backlash_change(gearset, mesh, materials, delta_t, s_m=np.array([g.s_c_m]),
                         carrier_delta_t_k=carrier_delta_t_k, carrier_expansion_per_k=carrier_expansion_per_k,
                         **deformation_options)
    return CoupledMeshStiffness(mesh, phase, f_n, cyc.stiffness_n_per_m, delta, k_t, k_c, cyc.mean_n_per_m,
                                float(np.mean(k_c)), delta, bl.nominal_m / 2,
                                float((bl.nominal_m + bl.exact_m[0]) / 2))
