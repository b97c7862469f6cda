"""Thermal transmission error of one mesh over a mesh cycle: the physical way thermal deformation
enters the dynamics (docs/model.md §8, "physical reading").

Derivation. Axisymmetric heating leaves every tooth centre line at its angle, so each flank moves
along its own normal by δ_n,i(r) (:func:`~planetherm.analytic.deformation.flank_normal_displacement`).
A tooth pair in contact at s along the line of action (positions s_j = s_A + (φ + j) p_b,
φ ∈ [0, 1) the mesh phase) therefore has the unloaded approach (interference, positive toward the
mate) e_j = δ_n1(r_1(s_j)) + δ_n2(r_2(s_j)) ∓ Δa sin α_w (:func:`.coupling.thermal_displacement`).
Successive pairs differ by e(s + p_b) − e(s): for a gear grown by a homothety ε this is ε p_b,
its base-pitch growth, so the hot base-pitch mismatch of the two gears is contained in e_j — it is
the standard pitch-error transmission error (Welbourn 1979; Munro's loaded TE; Velex & Maatar 1996).

Load sharing in double contact is the static one at the mesh force F_n: the approach x of the gear
bodies solves Σ_j k_j max(x + e_j, 0) = F_n (a pair whose mismatch exceeds its share separates),
with k_j the pair stiffness of the potential-energy model at E(T)
(:func:`~planetherm.analytic.stiffness.pair_stiffness_function`), or equal pair stiffnesses
(``load_sharing="equal"``). The cold mesh has x_0 = F_n/k_m(φ). The thermal transmission error
e_T(φ) = x_0 − x is the imposed mesh error that makes a linear mesh of stiffness k_m(φ) carry F_n
at the same deflection as the exact load sharing; with every pair loaded it is the
stiffness-weighted mean e_T = Σ k_j e_j / Σ k_j. Only its variation over the cycle acts on a
torque-driven set (a constant is taken up by a rigid rotation); its mean is kept for reports.

Closed form used as a check (tests): gear 1 uniformly ΔT hotter than a cold gear 2 (no carrier
growth), equal pair stiffness, every pair loaded: e_j = ε s_j with ε = α ΔT, so with n pairs in
contact e_T = ε(s_A + (φ + (n − 1)/2) p_b): it ramps by Δp_b = ε p_b (the base-pitch mismatch) per
cycle and drops by Δp_b/2 whenever a pair enters or leaves. With f = frac(ε_α) its peak-to-peak
over a cycle is Δp_b · max(f, 1 − f), for any contact ratio.
SI units: m, N, N/m.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._common import as_array, choice, geometry
from .contact import mesh_normal_force_n
from .coupling import thermal_displacement
from .stiffness import pair_stiffness_function

__all__ = ["ThermalTransmissionError", "thermal_transmission_error", "static_load_sharing",
           "LOAD_SHARING"]

LOAD_SHARING = ("stiffness", "equal")


def static_load_sharing(stiffness_n_per_m, approach_m, force_n):
    """Body approach x (m) with Σ_j k_j max(x + e_j, 0) = F (pairs along axis 0).

    Pairs not in contact carry k_j = 0. The pairs with the largest unloaded approach e_j take load
    first; x is found by adding them one at a time until the next one stays unloaded.
    """
    k = np.asarray(stiffness_n_per_m, float)
    e = np.asarray(approach_m, float)
    e = np.where(k > 0, e, -np.inf)
    order = np.argsort(-e, axis=0)
    ks = np.take_along_axis(k, order, axis=0)
    es = np.take_along_axis(e, order, axis=0)
    es_finite = np.where(np.isfinite(es), es, 0.0)
    x = np.full(k.shape[1:], np.nan)
    ksum = np.zeros(k.shape[1:])
    kesum = np.zeros(k.shape[1:])
    for m in range(k.shape[0]):
        ksum = ksum + ks[m]
        kesum = kesum + ks[m] * es_finite[m]
        with np.errstate(invalid="ignore", divide="ignore"):
            xm = (force_n - kesum) / ksum
        nxt = es[m + 1] if m + 1 < k.shape[0] else np.full(k.shape[1:], -np.inf)
        ok = np.isnan(x) & (ksum > 0) & (xm + nxt <= 0)
        x = np.where(ok, xm, x)
    return x


@dataclass(frozen=True)
class ThermalTransmissionError:
    """Thermal transmission error of one mesh over a mesh cycle (m).

    ``phase`` φ on [0, 1); ``transmission_error_m`` e_T(φ), positive = the flanks approach
    (the mesh closes); ``pair_approach_m`` (pairs, phases) the unloaded approach e_j of every pair
    (NaN out of contact); ``separated`` where a pair in geometric contact carries no load;
    ``mean_m``, ``cosine_m``, ``sine_m``: Fourier series e_T = mean + Σ_h a_h cos 2πhφ + b_h sin 2πhφ;
    ``base_pitch_mismatch_m``: e(s + p_b) − e(s) for two positions one base pitch apart inside the
    path of contact, centred on the pitch point where they fit: the hot base-pitch difference felt
    by successive pairs; ``normal_force_n``: the mesh force of the load sharing.
    """

    mesh: str
    phase: np.ndarray
    transmission_error_m: np.ndarray
    pair_approach_m: np.ndarray
    separated: np.ndarray
    mean_m: float
    cosine_m: np.ndarray
    sine_m: np.ndarray
    base_pitch_mismatch_m: float
    normal_force_n: float

    def evaluate(self, phase, harmonics: int | None = None):
        """Fourier-series value of e_T at ``phase`` (m), first ``harmonics`` terms."""
        p = as_array(phase)
        n = len(self.cosine_m) if harmonics is None else harmonics
        e = np.full_like(p, self.mean_m)
        for h in range(1, n + 1):
            e = e + self.cosine_m[h - 1] * np.cos(2 * np.pi * h * p) + self.sine_m[h - 1] * np.sin(2 * np.pi * h * p)
        return e

    @property
    def peak_to_peak_m(self) -> float:
        return float(np.max(self.transmission_error_m) - np.min(self.transmission_error_m))


def thermal_transmission_error(gearset, mesh: str, materials: dict, delta_t: dict, sun_torque_n_m: float,
                               bulk_temperature_k: dict | None = None, carrier_delta_t_k=None,
                               carrier_expansion_per_k=None, n_phase: int = 400, harmonics: int = 20,
                               load_sharing: str = "stiffness", stiffness_options: dict | None = None,
                               **deformation_options) -> ThermalTransmissionError:
    """Thermal transmission error e_T(φ) of ``mesh`` over one mesh cycle (see the module text).

    Parameters
    ----------
    gearset, mesh, materials
        As elsewhere (``mesh`` in {"sun_planet", "planet_ring"}).
    delta_t : dict
        Temperature rise over the assembly temperature per gear (number, callable or
        (radii, values)) (K).
    sun_torque_n_m : float
        Sun torque (N·m): F_n = T_s/(N r_bs) of the static load sharing.
    bulk_temperature_k : dict, optional
        Absolute bulk temperature per gear for E(T) of the pair stiffness (default E_0).
    carrier_delta_t_k, carrier_expansion_per_k : float, optional
        Carrier temperature rise (K) and α_c (1/K) for the centre-distance growth.
    n_phase : int
        Samples of the returned cycle; ``harmonics`` Fourier terms.
    load_sharing : {"stiffness", "equal"}
        Static load sharing with the pair stiffness of the potential-energy model (separation
        included), or equal shares with every pair loaded (e_T = mean of the e_j; for checks).
    deformation_options
        ``ring_boundary``, ``housing_delta_t_k``, … of
        :func:`~planetherm.analytic.deformation.tooth_thermal_deformation`.
    """
    choice("load_sharing", load_sharing, LOAD_SHARING)
    g = geometry.mesh_geometry(gearset, mesh)
    p_b = g.base_pitch_m
    n_pairs = int(np.ceil(g.contact_ratio)) + 1
    f_n = mesh_normal_force_n(gearset, sun_torque_n_m)
    if load_sharing == "stiffness":
        k_pair = pair_stiffness_function(gearset, mesh, materials, bulk_temperature_k, **(stiffness_options or {}))
    else:
        def k_pair(s):
            s = as_array(s)
            return np.where((s >= g.s_a_m - 1e-12) & (s <= g.s_e_m + 1e-12), 1.0, 0.0)

    def approach(s):
        return thermal_displacement(gearset, mesh, materials, delta_t, s, carrier_delta_t_k,
                                    carrier_expansion_per_k, **deformation_options)

    def cycle(phi):
        k = np.zeros((n_pairs, phi.size))
        e = np.full((n_pairs, phi.size), np.nan)
        for j in range(n_pairs):
            s = g.s_a_m + (phi + j) * p_b
            ok = s <= g.s_e_m
            if np.any(ok):
                k[j, ok] = k_pair(s[ok])
                e[j, ok] = approach(s[ok])
        k_m = k.sum(axis=0)
        if load_sharing == "equal":  # every pair loaded, equal shares: the plain mean
            return np.nansum(np.where(k > 0, e, 0.0), axis=0) / k_m, e, np.zeros(k.shape, bool)
        x = static_load_sharing(k, e, f_n)
        sep = (k > 0) & (np.nan_to_num(e, nan=-np.inf) + x < 0)
        return f_n / k_m - x, e, sep

    phase = np.linspace(0.0, 1.0, n_phase, endpoint=False)
    e_t, e_pairs, separated = cycle(phase)
    # Fourier coefficients by Gauss–Legendre on short sub-pieces split at the pair exits
    cuts = sorted({0.0, 1.0, float(((g.s_e_m - g.s_a_m) / p_b) % 1.0)})
    xg, wg = np.polynomial.legendre.leggauss(16)
    nodes, weights = [], []
    for a0, b0 in zip(cuts[:-1], cuts[1:]):
        if b0 - a0 <= 1e-12:
            continue
        edges = np.linspace(a0, b0, int(np.ceil((b0 - a0) * max(harmonics, 1))) + 1)
        for a, b in zip(edges[:-1], edges[1:]):
            nodes.append(0.5 * (a + b) + 0.5 * (b - a) * xg)
            weights.append(0.5 * (b - a) * wg)
    nodes, weights = np.concatenate(nodes), np.concatenate(weights)
    en = cycle(nodes)[0]
    mean = float(np.sum(weights * en))
    cos_c = np.array([2 * np.sum(weights * en * np.cos(2 * np.pi * h * nodes)) for h in range(1, harmonics + 1)])
    sin_c = np.array([2 * np.sum(weights * en * np.sin(2 * np.pi * h * nodes)) for h in range(1, harmonics + 1)])
    s_lo = min(max(g.s_c_m - 0.5 * p_b, g.s_a_m), g.s_e_m - p_b)  # both inside A–E (ε_α > 1)
    e_c = approach(np.array([s_lo, s_lo + p_b]))
    return ThermalTransmissionError(mesh, phase, e_t, e_pairs, separated, mean, cos_c, sin_c,
                                    float(e_c[1] - e_c[0]), float(f_n))
