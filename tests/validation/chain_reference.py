"""Hand calculations for the thermal-chain reference tests, written without the package's physics.

Everything here is an independent implementation from the published sources (cited per function):
textbook fluid properties, the Walther/ASTM D341 oil viscosity, the Dorfman and Handschuh
convection correlations, ISO/TS 6336-20 friction, the friction power of one mesh by Gauss–Legendre
quadrature over the path of contact, the Timoshenko annulus, the involute flank-normal projection,
the linearised backlash increment and ISO 6336-1 method B stiffness. Only the gear geometry
(``planetherm.geometry``, verified by its own tests) and the case's input data are taken from the
package. SI units throughout.
"""
from __future__ import annotations

import math

import numpy as np

ZERO_C = 273.15
P_ATM = 101325.0

# Incropera, DeWitt, Bergman & Lavine, Fundamentals of Heat and Mass Transfer, 6th ed. (2007),
# Table A.4, air at 1 atm: T (K) -> rho (kg/m³), c_p (J/(kg K)), mu (Pa s), k (W/(m K))
INCROPERA_AIR = {300.0: (1.1614, 1007.0, 184.6e-7, 26.3e-3),
                 350.0: (0.9950, 1009.0, 208.2e-7, 30.0e-3),
                 400.0: (0.8711, 1014.0, 230.1e-7, 33.8e-3)}


def air_incropera(t_k):
    """(rho, cp, mu, k) of air from Incropera Table A.4, linear in T between the rows (rho·T
    interpolated, since rho ∝ 1/T at constant pressure)."""
    ts = sorted(INCROPERA_AIR)
    lo = max(t for t in ts if t <= t_k)
    hi = min(t for t in ts if t >= t_k)
    f = 0.0 if hi == lo else (t_k - lo) / (hi - lo)
    a, b = np.array(INCROPERA_AIR[lo]), np.array(INCROPERA_AIR[hi])
    rho_t = (1 - f) * a[0] * lo + f * b[0] * hi
    cp, mu, k = (1 - f) * a[1:] + f * b[1:]
    return rho_t / t_k, cp, mu, k


def air_white(t_k):
    """(rho, cp, mu, k) of air after White, Viscous Fluid Flow, 3rd ed. (2006) Table 1-2 and
    eqs. 1-36/1-40: ideal gas R = 287 J/(kg K), c_p = 1005 J/(kg K), Sutherland laws with
    mu_0 = 1.716e-5 Pa s, T_0 = 273 K, S = 111 K and k_0 = 0.0241 W/(m K), S = 194 K."""
    mu = 1.716e-5 * (t_k / 273.0) ** 1.5 * (273.0 + 111.0) / (t_k + 111.0)
    k = 0.0241 * (t_k / 273.0) ** 1.5 * (273.0 + 194.0) / (t_k + 194.0)
    return P_ATM / (287.0 * t_k), 1005.0, mu, k


def walther_nu_m2_per_s(lub, t_k):
    """ASTM D341-09: log10 log10(nu + 0.7) = A − B log10 T, nu in mm²/s, through the data
    sheet's 40 °C and 100 °C points."""
    t1, t2 = 313.15, 373.15
    z1 = math.log10(math.log10(lub.kinematic_viscosity_40_m2_per_s * 1e6 + 0.7))
    z2 = math.log10(math.log10(lub.kinematic_viscosity_100_m2_per_s * 1e6 + 0.7))
    b = (z1 - z2) / (math.log10(t2) - math.log10(t1))
    a = z1 + b * math.log10(t1)
    return (10.0 ** (10.0 ** (a - b * math.log10(t_k))) - 0.7) * 1e-6


def oil_density(lub, t_k):
    """Mineral-oil density from its 15 °C value, rho = rho_15[1 − 6.5e-4 (T − 288.15 K)]
    (the linear form of the ASTM D1250 volume correction for rho_15 ≈ 880 kg/m³)."""
    return lub.density_15_kg_per_m3 * (1 - 6.5e-4 * (t_k - 288.15))


def oil_viscosity_pa_s(lub, t_k):
    return walther_nu_m2_per_s(lub, t_k) * oil_density(lub, t_k)


def mist(lub, t_k, air):
    """Homogeneous oil–air mist of oil volume fraction phi (the case's "volume" rule): rho, mu
    and k volume-weighted, c_p from the volume-weighted heat capacity. ``air`` one of the
    functions above. Returns (rho, cp, mu, k)."""
    phi = lub.oil_volume_fraction
    ra, ca, ma, ka = air(t_k)
    ro, co, mo, ko = oil_density(lub, t_k), lub.specific_heat_j_per_kg_k, oil_viscosity_pa_s(lub, t_k), \
        lub.conductivity_w_per_m_k
    rho = phi * ro + (1 - phi) * ra
    cp = (phi * ro * co + (1 - phi) * ra * ca) / rho
    return rho, cp, phi * mo + (1 - phi) * ma, phi * ko + (1 - phi) * ka


# exponents of h in (rho, cp, mu, k) for each correlation: used to carry the difference between
# two property sources into a tolerance on h (first-order propagation)
EXPONENTS = {"flank": (0.731, 1 / 3, 1 / 3 - 0.731, 2 / 3),      # 0.228 Re^0.731 Pr^(1/3) k/L
             "laminar": (0.5, 0.5, 0.0, 0.5),                    # 0.308 k √(m+2) √Pr √(ω/ν)
             "turbulent": (0.8, 0.6, 0.6 - 0.8, 0.4)}            # 0.0197 (m+2.6)^0.2 k Pr^0.6 (ω/ν)^0.8 r^0.6


def flank_h(props, u, length):
    """Handschuh & Kicher (NASA TM-107170, 1996): h = 0.228 Re^0.731 Pr^(1/3) k/L, Re = uL/nu."""
    rho, cp, mu, k = props
    return 0.228 * (u * length * rho / mu) ** 0.731 * (mu * cp / k) ** (1 / 3) * k / length


def disc_h_laminar(props, omega, m=2.0):
    """Dorfman (1963) free rotating disc, laminar: h = 0.308 k (m+2)^0.5 Pr^0.5 (omega/nu)^0.5."""
    rho, cp, mu, k = props
    return 0.308 * k * math.sqrt(m + 2) * math.sqrt(mu * cp / k) * math.sqrt(omega * rho / mu)


def disc_h_turbulent(props, omega, r, m=2.0):
    """Dorfman (1963), turbulent: h = 0.0197 (m+2.6)^0.2 k Pr^0.6 (omega/nu)^0.8 r^0.6."""
    rho, cp, mu, k = props
    return 0.0197 * (m + 2.6) ** 0.2 * k * (mu * cp / k) ** 0.6 * (omega * rho / mu) ** 0.8 * r ** 0.6


def property_tolerance(kind, props_a, props_b, margin=1.25):
    """|Δh/h| bound from two property sets: margin × Σ |n_i| |ln(p_a/p_b)| (first order)."""
    return margin * sum(abs(n) * abs(math.log(a / b)) for n, a, b in zip(EXPONENTS[kind], props_a, props_b))


def carrier_frame_spins(w_s, z_s, z_p, z_r):
    """Ring fixed, sun input (Willis): omega_c = omega_s z_s/(z_s + z_r); in the carrier frame the
    sun turns at omega_s − omega_c, the planet at −(omega_s − omega_c) z_s/z_p, the ring at −omega_c."""
    w_c = w_s * z_s / (z_s + z_r)
    return {"sun": w_s - w_c, "planet": -(w_s - w_c) * z_s / z_p, "ring": -w_c, "carrier": w_c}


def body_spin(w_s, gs, gear):
    """The medium's reference of each body (the case's convention, stated in planetherm.analytic
    .convection.body_spin_rad_per_s): sun its absolute speed, planet its carrier-frame spin,
    ring the carrier speed."""
    w = carrier_frame_spins(w_s, gs.z_sun, gs.z_planet, gs.z_ring)
    return {"sun": w_s, "planet": abs(w["planet"]), "ring": w["carrier"]}[gear]


# ----------------------------------------------------------------------------------------------
# friction and heat
# ----------------------------------------------------------------------------------------------
def iso_friction(w_n_per_m, v_sum, rho_red_m, eta_pa_s, ra_m, d1_m):
    """ISO/TS 6336-20:2017 mean coefficient of friction,
    mu = 0.045 (w_Bt K_Bγ/(v_ΣC ρ_redC))^0.2 η^−0.05 X_R X_L, X_R = 3.8 (Ra/d_1)^0.25,
    w in N/mm, v in m/s, ρ in mm, η in mPa s, Ra in µm, d_1 in mm; K_Bγ = X_L = 1."""
    x_r = 3.8 * (ra_m * 1e6 / (d1_m * 1e3)) ** 0.25
    return 0.045 * (w_n_per_m * 1e-3 / (v_sum * rho_red_m * 1e3)) ** 0.2 * (eta_pa_s * 1e3) ** -0.05 * x_r


class Line:
    """Line of action of one mesh from the gear radii (standard involute relations)."""

    def __init__(self, gs, mesh, radii):
        self.internal = mesh == "planet_ring"
        g1, g2 = ("sun", "planet") if mesh == "sun_planet" else ("planet", "ring")
        self.g1, self.g2 = g1, g2
        r1, r2 = radii[g1], radii[g2]
        self.z1, self.z2 = gs.teeth(g1), gs.teeth(g2)
        self.rb1, self.rb2 = r1.base_m, r2.base_m
        # x = 0 and standard centre distance: the operating pressure angle is the tool's
        self.alpha_w = gs.pressure_angle_rad
        self.a = (r2.pitch_m - r1.pitch_m) if self.internal else (r1.pitch_m + r2.pitch_m)
        self.L = self.a * math.sin(self.alpha_w)
        self.pb = 2 * math.pi * self.rb1 / self.z1
        self.s_e = math.sqrt(r1.tip_m ** 2 - self.rb1 ** 2)          # gear 1's tip
        rho2_tip = math.sqrt(r2.tip_m ** 2 - self.rb2 ** 2)
        self.s_a = rho2_tip - self.L if self.internal else self.L - rho2_tip
        self.s_b, self.s_d = self.s_e - self.pb, self.s_a + self.pb
        self.s_c = self.rb1 * math.tan(self.alpha_w)

    def rho1(self, s):
        return s

    def rho2(self, s):
        return s + self.L if self.internal else self.L - s

    def r1(self, s):
        return np.hypot(self.rb1, s)

    def r2(self, s):
        return np.hypot(self.rb2, self.rho2(s))

    def share(self, s):
        """ISO/TR 13989-1 load sharing: 1/3 → 2/3 on A–B, 1 on B–D, 2/3 → 1/3 on D–E."""
        s = np.asarray(s, float)
        return np.where(s < self.s_b, 1 / 3 + (s - self.s_a) / (self.s_b - self.s_a) / 3,
                        np.where(s <= self.s_d, 1.0, 2 / 3 - (s - self.s_d) / (self.s_e - self.s_d) / 3))

    def knots(self):
        return sorted({self.s_a, self.s_b, self.s_c, self.s_d, self.s_e})


def gauss_over_path(line, f, n=24):
    """∫_A^E f(s) ds by n-point Gauss–Legendre on each piece between A, B, C, D, E (f smooth
    on each piece)."""
    xg, wg = np.polynomial.legendre.leggauss(n)
    total = 0.0
    k = line.knots()
    for a, b in zip(k[:-1], k[1:]):
        s = 0.5 * (a + b) + 0.5 * (b - a) * xg
        total += float(np.sum(0.5 * (b - a) * wg * f(s)))
    return total


def mesh_friction(gs, mesh, radii, w_s, torque, mu, effusivity_ratio=1.0):
    """Friction power of one mesh averaged over a mesh cycle and its Blok split (W).

    Each pair crosses A → E at the constant speed p_b per mesh period, so the time average of
    Σ_pairs μ X F_n v_s is (1/p_b) ∫_A^E μ X(s) F_n v_s(s) ds; F_n = T_s/(N r_bs); v_s = |u_1 − u_2|,
    u_i = |ω_i^c| ρ_i in the carrier frame. Blok (1937): β_1 = B_1√u_1/(B_1√u_1 + B_2√u_2)
    (``effusivity_ratio`` = B_2/B_1). Returns (P̄, P̄_1, P̄_2) with P̄_i the part entering gear i.
    """
    line = Line(gs, mesh, radii)
    w = carrier_frame_spins(w_s, gs.z_sun, gs.z_planet, gs.z_ring)
    om1, om2 = abs(w[line.g1]), abs(w[line.g2])
    f_n = torque / (gs.n_planets * radii["sun"].base_m)

    def p(s):
        u1, u2 = om1 * line.rho1(s), om2 * line.rho2(s)
        return mu * line.share(s) * f_n * np.abs(u1 - u2)

    def beta1(s):
        u1, u2 = om1 * line.rho1(s), om2 * line.rho2(s)
        return np.sqrt(u1) / (np.sqrt(u1) + effusivity_ratio * np.sqrt(u2))

    total = gauss_over_path(line, p) / line.pb
    p1 = gauss_over_path(line, lambda s: beta1(s) * p(s)) / line.pb
    return total, p1, total - p1


# ----------------------------------------------------------------------------------------------
# thermal deformation
# ----------------------------------------------------------------------------------------------
def integral_of_profile(r_nodes, dt_nodes, f_weight, a, b, n=4001):
    """∫_a^b ΔT(ξ) w(ξ) dξ with ΔT linear between the nodes (constant beyond), by the trapezoid
    rule on a grid that contains every node in [a, b] (exact for the linear pieces up to the
    weight's curvature, O(h²) with h ≤ (b − a)/4000)."""
    grid = np.union1d(np.linspace(a, b, n), r_nodes[(r_nodes > a) & (r_nodes < b)])
    return float(np.trapezoid(np.interp(grid, r_nodes, dt_nodes) * f_weight(grid), grid))


def annulus_body_displacement(r_nodes, dt_nodes, a, b, alpha, nu, at, outer_u=None):
    """Radial displacement at radius ``at`` of a plane-stress annulus a ≤ r ≤ b with ΔT(r)
    (Timoshenko & Goodier, Theory of Elasticity (1970) §150): u = (1+ν)α I(r)/r + A r + B/r,
    I(r) = ∫_a^r ΔT ξ dξ, σ_r ∝ A(1+ν) − B(1−ν)/r² − (1−ν²)α I(r)/r². Free–free: σ_r(a) = σ_r(b) = 0;
    with ``outer_u``: σ_r(a) = 0 and u(b) = outer_u. A, B from the 2×2 system (solved here)."""
    i_b = integral_of_profile(r_nodes, dt_nodes, lambda x: x, a, b)
    i_at = integral_of_profile(r_nodes, dt_nodes, lambda x: x, a, at) if at > a else 0.0
    row_a = [1 + nu, -(1 - nu) / a ** 2]
    if outer_u is None:
        rows = [row_a, [1 + nu, -(1 - nu) / b ** 2]]
        rhs = [0.0, (1 - nu ** 2) * alpha * i_b / b ** 2]
    else:
        rows = [row_a, [b, 1 / b]]
        rhs = [0.0, outer_u - (1 + nu) * alpha * i_b / b]
    A, B = np.linalg.solve(np.array(rows), np.array(rhs))
    return (1 + nu) * alpha * i_at / at + A * at + B / at


def flank_normal_displacement(gs, gear, radii_gear, r, r_nodes, dt_nodes, alpha, nu, thickness_fn,
                              ring_outer_u=None):
    """Displacement of the flank points at radii ``r`` along the flank normal toward the mate (m).

    Body: annulus (bore → root; ring: root → outer wall, held at ``ring_outer_u`` or free when
    None); tooth: a radial strip on it, u_t(r) = u_body(r_f) ± ∫ αΔT dξ, circular thickness
    s' = s(1 + αΔT) at r' = r + u_t (model.md §7). A flank point at half angle θ = s/(2r) moves to
    r' at θ' = s'/(2r'). The involute's normal at radius r makes the angle 90° − α_r with the radius
    (sin α_r = ρ/r, the normal being tangent to the base circle): toward the mate it is
    n = ±sin α_r e_r + cos α_r e_t (+ external teeth, − ring teeth, which point inward), so
    δ_n = ±sin α_r (r' cos Δθ − r) + cos α_r r' sin Δθ, Δθ = θ' − θ.
    """
    rf = radii_gear.root_m
    if gear == "ring":
        u_b = annulus_body_displacement(r_nodes, dt_nodes, rf, gs.ring_outer_radius_m, alpha, nu, rf, ring_outer_u)
        u_t = np.array([u_b - alpha * integral_of_profile(r_nodes, dt_nodes, np.ones_like, x, rf) for x in r])
    else:
        bore = gs.bore_radius_sun_m if gear == "sun" else gs.bore_radius_planet_m
        u_b = annulus_body_displacement(r_nodes, dt_nodes, bore, rf, alpha, nu, rf)
        u_t = np.array([u_b + alpha * integral_of_profile(r_nodes, dt_nodes, np.ones_like, rf, x) for x in r])
    s = np.asarray(thickness_fn(r), float)
    s_new = s * (1 + alpha * np.interp(r, r_nodes, dt_nodes))
    r_new = r + u_t
    dth = s_new / (2 * r_new) - s / (2 * r)
    sin_a = np.sqrt(r ** 2 - radii_gear.base_m ** 2) / r
    cos_a = radii_gear.base_m / r
    sign = -1.0 if gear == "ring" else 1.0
    return sign * sin_a * (r_new * np.cos(dth) - r) + cos_a * r_new * np.sin(dth), u_t, s, s_new


def iso_6336_mesh_stiffness_n_per_m(z1, z2, eps, b, dedendum=1.25):
    """ISO 6336-1:2006 method B, x = 0, spur, solid blanks: q' = 0.04723 + 0.15551/z_1 + 0.25791/z_2
    (Table 9; z_2 = ∞ internal), c' = c'_th C_M C_R C_B with C_M = 0.8, C_R = 1,
    C_B = 1 + 0.5(1.2 − h_fP/m) (α_n = 20°), c_γα = c'(0.75 ε_α + 0.25) N/(mm µm) → N/m for b."""
    q = 0.04723 + 0.15551 / z1 + (0.25791 / z2 if math.isfinite(z2) else 0.0)
    c1 = (1 / q) * 0.8 * 1.0 * (1 + 0.5 * (1.2 - dedendum))
    return c1 * (0.75 * eps + 0.25) * 1e9 * b
