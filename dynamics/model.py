"""Torsional planetary model with backlash, time-varying mesh stiffness and tooth friction.

Equations (model.md §9; Kahraman 1994, Lin & Parker 1999, friction after He, Gunda & Singh 2007).
Ring fixed, sun input, carrier output, N planets. Absolute LOA coordinates x = r_b θ: sun x_s
(positive in the sun's driving sense), planet x_pi (absolute rotation, positive in the sense in
which the sun drives it), carrier x_c = r_bc θ_c (same sense as the sun), r_bc = r_c cos α'.
Mesh deflections, positive when the flanks are loaded (drive side):

    δ_si = x_s − x_pi − x_c − e_si(t),        δ_ri = x_pi − x_c − e_ri(t),

mesh force F = k(t) f(δ; b) + c δ̇ with the dead zone f = δ − b (δ > b), 0 (|δ| ≤ b), δ + b
(δ < −b); elastic normal load N = k(t) |f(δ; b)|.

Friction (Coulomb, μ, acting on the elastic load N so that the vector field stays continuous):
for each tooth pair in contact (equal load share between simultaneously engaged pairs) with
contact point s (from N₁ of gear 1) and direction coefficient λ = sign(s − s_C) (the sliding
velocity u₁ − u₂ changes sign at the pitch point), the friction power in the carrier frame is
P = −μ N λ (Ω₁ X₁ − Ω₂ X₂) ≤ 0, with the arms along the LOA X_s = s, X_p = L − s (sun–planet),
X_p = s, X_r = s + L (planet–ring) and the carrier-frame speeds Ω_s = θ̇_s − θ̇_c,
Ω_p = θ̇_p + θ̇_c, Ω_r = θ̇_c. The generalised forces are its derivatives with respect to the
velocities:

    sun–planet:  Q_s = −μNλX_s/r_bs,  Q_p = +μNλX_p/r_bp,  Q_c = +μNλL_sp/r_bc,
    planet–ring: Q_p = −μNλX_p/r_bp,  Q_c = +μNλL_pr/r_bc.

Equations of motion (masses m_s = I_s/r_bs², m_p = I_p/r_bp², m_c = (I_c + N m_pl r_c²)/r_bc²):

    m_s ẍ_s = T_s/r_bs − Σ F_si + Q_s,   m_p ẍ_pi = F_si − F_ri + Q_pi,
    m_c ẍ_c = Σ (F_si + F_ri) − T_c/r_bc + Q_c.

The rigid-body mode (x_s, x_p, x_c) ∝ (2, 1, 1) is removed with the relative coordinates
z = x_s − 2 x_c and w_i = x_pi − x_c (so δ_si = z − w_i − e_si, δ_ri = w_i − e_ri):
z̈ = ẍ_s − 2ẍ_c, ẅ_i = ẍ_pi − ẍ_c.

Dimensionless form: x̄ = x/b_c, τ = ω_n t, ω_n = √(k̄/m_e), m_e = m_s m_p/(m_s + m_p),
κ = k/k̄, F̄ = F/(k̄ b_c), c̄ = c/(m_e ω_n) = 2ζ√(k̄_j m_j)/√(k̄ m_e), Ω = ω_m/ω_n, mesh
phase φ_i = frac(Ω τ/2π − γ_i). State y = [z̄, w̄_1..w̄_N, z̄', w̄_1'..w̄_N'] (primes d/dτ).
"""
from __future__ import annotations

import math

import numba
import numpy as np

from .integrator import JAC_SIGNATURE, RHS_SIGNATURE
from .parameters import MeshParameters, PlanetaryParameters

__all__ = [
    "pack_parameters",
    "planetary_rhs",
    "planetary_jacobian",
    "planetary_tangent",
    "planetary_switching",
    "switch_phases",
    "friction_arms",
    "static_state",
    "mesh_quantities",
    "MeshQuantities",
    "mechanical_energy",
    "friction_power",
    "linear_matrices",
    "natural_frequencies",
    "state_labels",
]

TWO_PI = 2.0 * math.pi
_HEADER = 8
_MESH_BLOCK = 10
#: after the two mesh blocks: offset and length nw of the harmonic basis (cos hΩt, sin hΩt,
#: h = 1..nw), a scratch tail of the packed vector that the right-hand sides fill on each call
_BASIS = _HEADER + 2 * _MESH_BLOCK
_DATA = _BASIS + 2


# --------------------------------------------------------------------------------------------
# parameter packing
# --------------------------------------------------------------------------------------------
def friction_arms(mesh: MeshParameters, carrier_base_radius_m: float):
    """Friction arm functions over one mesh cycle (piecewise linear; duplicated phase = jump).

    Returns ``(phases, A1, A2, C)``: A1 = Σ share λ X₁/r_b1 (sun in SP, planet in PR),
    A2 = Σ share λ X₂/r_b2 (planet in SP; 0 in PR, the ring is fixed), C = Σ share λ L/r_bc.
    """
    eps, pb, sa, sc, L = (mesh.contact_ratio, mesh.base_pitch_m, mesh.s_a_m, mesh.s_c_m,
                          mesh.loa_length_m)
    brk = np.unique(np.concatenate(([0.0, 1.0], np.mod([eps, (sc - sa) / pb], 1.0))))
    ph, a1, a2, cc = [], [], [], []
    for a, b in zip(brk[:-1], brk[1:]):
        if b - a <= 1e-15:
            continue
        mid = 0.5 * (a + b)
        ks = [k for k in range(4) if 0.0 <= mid + k <= eps]
        share = 1.0 / len(ks)
        for phi in (a, b):
            v1 = v2 = v3 = 0.0
            for k in ks:
                s_mid = sa + (mid + k) * pb
                lam = 1.0 if s_mid > sc else -1.0
                s = sa + (phi + k) * pb
                v1 += share * lam * s / mesh.base_radius_1_m
                if not mesh.internal:
                    v2 += share * lam * (L - s) / mesh.base_radius_2_m
                v3 += share * lam * L / carrier_base_radius_m
            ph.append(phi)
            a1.append(v1)
            a2.append(v2)
            cc.append(v3)
    return np.array(ph), np.array(a1), np.array(a2), np.array(cc)


def _piece_value(ph, v, mid, x):
    """Linear piece of the table (ph, v) that contains ``mid``, evaluated at ``x``."""
    k = int(np.clip(np.searchsorted(ph, mid, side="right") - 1, 0, ph.size - 2))
    while ph[k + 1] <= ph[k] and k + 1 < ph.size - 1:
        k += 1
    a, b = ph[k], ph[k + 1]
    return v[k] + (x - a) / (b - a) * (v[k + 1] - v[k])


def _merge_tables(tables):
    """Piecewise-linear periodic tables on a common node set (a duplicated node is a jump)."""
    brk = np.unique(np.concatenate([np.asarray(t[0]) for t in tables] + [np.array([0.0, 1.0])]))
    nodes, cols = [], [[] for _ in tables]
    for a, b in zip(brk[:-1], brk[1:]):
        if b - a <= 1e-15:
            continue
        mid = 0.5 * (a + b)
        for x in (a, b):
            nodes.append(x)
            for c, (ph, v) in zip(cols, tables):
                c.append(_piece_value(np.asarray(ph, float), np.asarray(v, float), mid, x))
    return np.asarray(nodes), [np.asarray(c) for c in cols]


#: uniform bins per mesh cycle of the O(1) piece look-up (a bin holds the first piece it meets)
_LOOKUP_BINS = 64


def _piece_block(nodes, cols, n_bins=_LOOKUP_BINS):
    """Flat piece data of a merged periodic table: ``[hi_0..hi_{P−1}, (κ0, κ1, A1_0, A1_1,
    A2_0, A2_1, C0, C1) × P, bin → first piece × n_bins]``; every column is c0 + c1 φ on the
    piece [hi_{k−1}, hi_k) (hi_{−1} = 0, hi_{P−1} = 1). Returns (block, P, n_bins)."""
    lo_nodes, hi_nodes, coef = [], [], []
    for k in range(nodes.size - 1):
        a, b = float(nodes[k]), float(nodes[k + 1])
        if not b > a:
            continue  # duplicated node: a jump
        row = []
        for c in cols:
            c1 = (c[k + 1] - c[k]) / (b - a)
            row += [c[k] - c1 * a, c1]
        lo_nodes.append(a)
        hi_nodes.append(b)
        coef.append(row)
    hi = np.asarray(hi_nodes, float)
    hi[-1] = np.inf  # φ ∈ [0, 1) always ends in the last piece
    lo = np.asarray(lo_nodes, float)
    start = np.searchsorted(lo, np.arange(n_bins) / n_bins, side="right") - 1
    block = np.concatenate([hi, np.asarray(coef, float).ravel(), start.astype(float)])
    return block, hi.size, n_bins


def pack_parameters(params: PlanetaryParameters) -> np.ndarray:
    """Flat float64 vector read by :func:`planetary_rhs` (layout private to this module).

    Its tail is scratch: the right-hand sides write the harmonic basis of Ωt there on every call
    (:func:`_fill_basis`), so one packed vector serves one integration at a time (each sweep
    point and each worker packs its own)."""
    n = params.n_planets
    kbar, bc = params.reference_stiffness, params.reference_length
    me, om_n = params.equivalent_mass_kg, params.natural_frequency_rad_per_s
    rbs = params.sun_planet.base_radius_1_m
    head = np.zeros(_DATA)
    head[0] = n
    head[1] = params.omega
    head[2] = me / params.sun_mass_kg
    head[3] = me / params.planet_mass_kg
    head[4] = me / params.carrier_mass_kg
    head[5] = params.sun_torque_n_m / (rbs * kbar * bc)
    head[6] = params.carrier_torque / (params.carrier_base_radius_m * kbar * bc)
    head[7] = params.friction_coefficient
    data = []
    offset = _DATA
    n_basis = 0
    meshes = (params.sun_planet, params.planet_ring)
    m_eq = (me, params.planet_mass_kg)
    phases = (params.sun_planet_phases, params.planet_ring_phases)
    for j, mesh in enumerate(meshes):
        base = _HEADER + j * _MESH_BLOCK
        kj = mesh.stiffness.mean
        head[base + 0] = 2.0 * mesh.damping_ratio * math.sqrt(kj * m_eq[j]) / (me * om_n)
        st = mesh.stiffness
        arms = friction_arms(mesh, params.carrier_base_radius_m)
        if st.kind == "fourier":
            kcol = (np.asarray([0.0, 1.0]), np.zeros(2))
            # planet i's wave a_h cos h(Ωt − 2πγ_i) + b_h sin h(Ωt − 2πγ_i) as a row on the
            # shared basis (cos hΩt, sin hΩt): α_h = a_h C − b_h S, β_h = a_h S + b_h C with
            # (C, S) = (cos, sin) 2πhγ_i
            a = np.asarray(st.cos_n_per_m, float) / kbar
            b = np.asarray(st.sin_n_per_m, float) / kbar
            hg = TWO_PI * np.outer(np.asarray(phases[j], float), np.arange(1, a.size + 1))
            C, S = np.cos(hg), np.sin(hg)
            rows = np.hstack([a * C - b * S, a * S + b * C])  # (n, 2 nf)
            four = np.concatenate([[st.mean_n_per_m / kbar], rows.ravel()])
            kind, count = 0, a.size
            n_basis = max(n_basis, count)
        else:
            kcol = (np.asarray(st.phases), np.asarray(st.values_n_per_m) / kbar)
            four, kind, count = [], 1, 0
        nodes, cols = _merge_tables([kcol, (arms[0], arms[1]), (arms[0], arms[2]),
                                     (arms[0], arms[3])])
        block = _piece_block(nodes, cols)
        head[base + 1], head[base + 2], head[base + 3] = offset, block[1], kind
        head[base + 9] = block[2]
        data.append(block[0])
        offset += block[0].size
        head[base + 4], head[base + 5] = offset, count
        data.append(np.asarray(four, float))
        offset += len(four)
        te = []
        for a, b in zip(mesh.transmission_error_cos_m, mesh.transmission_error_sin_m):
            te += [a / bc, b / bc]
        head[base + 6], head[base + 7] = offset, len(mesh.transmission_error_cos_m)
        data.append(np.asarray(te, float))
        offset += len(te)
        pl = np.empty(4 * n)  # per planet: b̄, γ, cos 2πγ, sin 2πγ
        pl[0::4] = mesh.backlash_per_planet(n) / bc
        pl[1::4] = np.asarray(phases[j])
        pl[2::4] = np.cos(TWO_PI * pl[1::4])
        pl[3::4] = np.sin(TWO_PI * pl[1::4])
        head[base + 8] = offset
        data.append(pl)
        offset += 4 * n
    head[_BASIS], head[_BASIS + 1] = offset, n_basis
    data.append(np.zeros(2 * n_basis))
    return np.ascontiguousarray(np.concatenate([head] + data))


def switch_phases(params: PlanetaryParameters) -> np.ndarray:
    """Instants (fractions of the mesh period) where the vector field jumps or kinks in time:
    every node of the stiffness wave and of the friction-arm tables, for every planet."""
    out = []
    for mesh, gam in ((params.sun_planet, params.sun_planet_phases),
                      (params.planet_ring, params.planet_ring_phases)):
        nodes = np.concatenate((mesh.stiffness.switch_phases(),
                                friction_arms(mesh, params.carrier_base_radius_m)[0]))
        if params.friction_coefficient == 0.0:
            nodes = mesh.stiffness.switch_phases()
        for g in gam:
            out.append(np.mod(nodes + g, 1.0))
    if not out:
        return np.zeros(0)
    ph = np.unique(np.round(np.concatenate(out), 15) % 1.0)
    return ph


def state_labels(n_planets):
    q = ["z"] + [f"w{i + 1}" for i in range(n_planets)]
    return tuple(q + [s + "'" for s in q])


# --------------------------------------------------------------------------------------------
# compiled right-hand side and Jacobian
# --------------------------------------------------------------------------------------------
@numba.njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _fill_basis(p, w, nw, c1, s1):
    """Write cos hθ, sin hθ (h = 1..nw; c1 = cos θ, s1 = sin θ) to p[w:w + nw], p[w + nw:w + 2nw].

    Rotation recurrence (cos, sin)(h + 4)θ = R(4θ)(cos, sin)hθ in four interleaved chains
    h ≡ 1, 2, 3, 0 (mod 4): one chain is a single long dependency (each multiply waits for the
    last), four let the processor overlap them. Every mesh's wave is a dot product with this one
    basis of the mesh angle Ωt (its phase is in its coefficients), so it is built once per call."""
    c2, s2 = c1 * c1 - s1 * s1, 2.0 * c1 * s1
    c3, s3 = c2 * c1 - s2 * s1, s2 * c1 + c2 * s1
    c4, s4 = c2 * c2 - s2 * s2, 2.0 * c2 * s2
    xa, ya, xb, yb, xc, yc, xd, yd = c1, s1, c2, s2, c3, s3, c4, s4
    # unsigned indices (uint64 throughout: uint64 + int64 is float64 in numba): no
    # negative-index wraparound test on every store
    one, two, three, four = numba.uint64(1), numba.uint64(2), numba.uint64(3), numba.uint64(4)
    wc, ws, n = numba.uint64(w), numba.uint64(w + nw), numba.uint64(nw)
    h = numba.uint64(0)  # index of harmonic h + 1
    while h + three < n:
        p[wc + h], p[ws + h] = xa, ya
        p[wc + h + one], p[ws + h + one] = xb, yb
        p[wc + h + two], p[ws + h + two] = xc, yc
        p[wc + h + three], p[ws + h + three] = xd, yd
        xa, ya = xa * c4 - ya * s4, ya * c4 + xa * s4
        xb, yb = xb * c4 - yb * s4, yb * c4 + xb * s4
        xc, yc = xc * c4 - yc * s4, yc * c4 + xc * s4
        xd, yd = xd * c4 - yd * s4, yd * c4 + xd * s4
        h += four
    while h < n:  # the last nw mod 4 harmonics, on from chain a (which holds harmonic h + 1)
        p[wc + h], p[ws + h] = xa, ya
        xa, ya = xa * c1 - ya * s1, ya * c1 + xa * s1
        h += one


@numba.njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _wave(p, off, m, nb, kind, foff, nf, toff, nt, om, phi, c1, s1, i, w, nw):
    """Phase-dependent data of planet i's mesh at phase φ, c1 = cos 2πφ, s1 = sin 2πφ:
    (κ, A1, A2, C, e, e'). A Fourier stiffness (kind 0) is planet i's row of phase-rotated
    coefficients dotted with the harmonic basis at p[w:] (:func:`_fill_basis`, filled by the
    caller); nf = 0 skips it (κ is then the mean)."""
    ib = int(phi * nb)
    if ib >= nb:  # φ rounded up to 1.0
        ib = nb - 1
    k = int(p[off + 9 * m + ib])  # O(1) look-up: bin → first piece, then a few steps forward
    while phi >= p[off + k]:
        k += 1
    c = off + m + 8 * k
    kap = p[c] + p[c + 1] * phi
    a1 = p[c + 2] + p[c + 3] * phi
    a2 = p[c + 4] + p[c + 5] * phi
    cc = p[c + 6] + p[c + 7] * phi
    e = 0.0
    ed = 0.0
    if kind == 0 or nt > 0:
        if kind == 0:
            # unsigned indices: no negative-index wraparound test, so the compiler vectorises
            # the dot product (5× faster than with signed indices)
            qa = numba.uint64(foff + 1 + 2 * nf * i)
            qb = qa + numba.uint64(nf)
            wa, wb = numba.uint64(w), numba.uint64(w + nw)
            kap = p[foff]
            for h in range(numba.uint64(nf)):
                kap += p[qa + h] * p[wa + h] + p[qb + h] * p[wb + h]
        ch, sh = c1, s1
        for h in range(1, nt + 1):
            ah = p[toff + 2 * h - 2]
            bh = p[toff + 2 * h - 1]
            e += ah * ch + bh * sh
            ed += h * om * (bh * ch - ah * sh)
            ch, sh = ch * c1 - sh * s1, sh * c1 + ch * s1
    return kap, a1, a2, cc, e, ed


@numba.njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _dead_zone(d, bb):
    """(f(δ; b), ∂f/∂δ) of the backlash dead zone."""
    if d > bb:
        return d - bb, 1.0
    if d < -bb:
        return d + bb, 1.0
    return 0.0, 0.0


@numba.njit(cache=True, inline="always", fastmath=True, error_model="numpy")
def _mesh_state(p, j, i, t, y, n):
    """(δ, δ', κ, f(δ), g = ∂f/∂δ, A1, A2, C) of mesh j (0 SP, 1 PR) of planet i."""
    base = 8 + j * 10
    om = p[1]
    poff = int(p[base + 8])
    bb = p[poff + 4 * i]
    x = om * t * 0.15915494309189535 - p[poff + 4 * i + 1]
    phi = x - np.floor(x)
    c0, s0, cg, sg = np.cos(om * t), np.sin(om * t), p[poff + 4 * i + 2], p[poff + 4 * i + 3]
    w, nw = int(p[_BASIS]), int(p[_BASIS + 1])
    if nw > 0:
        _fill_basis(p, w, nw, c0, s0)
    kap, a1, a2, cc, e, ed = _wave(p, int(p[base + 1]), int(p[base + 2]), int(p[base + 9]),
                                   int(p[base + 3]), int(p[base + 4]), int(p[base + 5]),
                                   int(p[base + 6]), int(p[base + 7]), om, phi,
                                   c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)
    if j == 0:
        d = y[0] - y[1 + i] - e
        dd = y[n + 1] - y[n + 2 + i] - ed
    else:
        d = y[1 + i] - e
        dd = y[n + 2 + i] - ed
    fd, g = _dead_zone(d, bb)
    return d, dd, kap, fd, g, a1, a2, cc


@numba.njit(RHS_SIGNATURE, cache=True, fastmath=True, error_model="numpy")
def planetary_rhs(t, y, p, dydt):
    """Dimensionless planetary equations (module docstring); signature of :func:`integrate`.

    Header data are read once into locals and each planet's two meshes are handled together,
    so that ``dydt`` is written once per component (no aliasing reloads of ``y``/``p``)."""
    n = int(p[0])
    om = p[1]
    mus, mup, muc = p[2], p[3], p[4]
    mu = p[7]
    qs = p[5]
    qc = -p[6]
    cs, cr = p[8], p[18]
    s_off, s_m, s_kind, s_foff, s_nf = int(p[9]), int(p[10]), int(p[11]), int(p[12]), int(p[13])
    s_toff, s_nt, s_pl, s_nb = int(p[14]), int(p[15]), int(p[16]), int(p[17])
    r_off, r_m, r_kind, r_foff, r_nf = int(p[19]), int(p[20]), int(p[21]), int(p[22]), int(p[23])
    r_toff, r_nt, r_pl, r_nb = int(p[24]), int(p[25]), int(p[26]), int(p[27])
    cyc = om * t * 0.15915494309189535
    # one cos/sin pair per call: each mesh's angle 2π(cyc − γ) by the addition theorem, and
    # one harmonic basis of Ωt shared by every Fourier stiffness
    c0 = np.cos(om * t)
    s0 = np.sin(om * t)
    w, nw = int(p[_BASIS]), int(p[_BASIS + 1])
    if nw > 0:
        _fill_basis(p, w, nw, c0, s0)
    z = y[0]
    zd = y[n + 1]
    for i in range(n):
        wi = y[1 + i]
        wid = y[n + 2 + i]
        # sun–planet mesh
        x = cyc - p[s_pl + 4 * i + 1]
        cg, sg = p[s_pl + 4 * i + 2], p[s_pl + 4 * i + 3]
        kap, a1, a2, cc, e, ed = _wave(p, s_off, s_m, s_nb, s_kind, s_foff, s_nf, s_toff, s_nt, om,
                                       x - np.floor(x),
                                       c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)
        fd, g = _dead_zone(z - wi - e, p[s_pl + 4 * i])
        F = kap * fd + cs * (zd - wid - ed)
        nf = mu * kap * abs(fd)
        qs -= F + nf * a1
        qp = F + nf * a2
        qc += F + nf * cc
        # planet–ring mesh
        x = cyc - p[r_pl + 4 * i + 1]
        cg, sg = p[r_pl + 4 * i + 2], p[r_pl + 4 * i + 3]
        kap, a1, a2, cc, e, ed = _wave(p, r_off, r_m, r_nb, r_kind, r_foff, r_nf, r_toff, r_nt, om,
                                       x - np.floor(x),
                                       c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)
        fd, g = _dead_zone(wi - e, p[r_pl + 4 * i])
        F = kap * fd + cr * (wid - ed)
        nf = mu * kap * abs(fd)
        qp -= F + nf * a1
        qc += F + nf * cc
        dydt[n + 2 + i] = mup * qp
    ac = muc * qc
    for k in range(n + 1):
        dydt[k] = y[n + 1 + k]
    dydt[n + 1] = mus * qs - 2.0 * ac
    for i in range(n):
        dydt[n + 2 + i] -= ac


@numba.njit(JAC_SIGNATURE, cache=True, fastmath=True, error_model="numpy")
def planetary_jacobian(t, y, p, J):
    """Exact Jacobian of :func:`planetary_rhs` (piecewise constant in the state).

    Per planet i: ∂δ_si/∂(z, w_i) = (1, −1), ∂δ_ri/∂w_i = 1 (likewise for the rates); the
    carrier reaction −μ_c Q_c enters every row, so its column sums are accumulated first."""
    n = int(p[0])
    m = n + 1
    om = p[1]
    mus, mup, muc = p[2], p[3], p[4]
    mu = p[7]
    cs, cr = p[8], p[18]
    s_off, s_m, s_kind, s_foff, s_nf = int(p[9]), int(p[10]), int(p[11]), int(p[12]), int(p[13])
    s_toff, s_nt, s_pl, s_nb = int(p[14]), int(p[15]), int(p[16]), int(p[17])
    r_off, r_m, r_kind, r_foff, r_nf = int(p[19]), int(p[20]), int(p[21]), int(p[22]), int(p[23])
    r_toff, r_nt, r_pl, r_nb = int(p[24]), int(p[25]), int(p[26]), int(p[27])
    cyc = om * t * 0.15915494309189535
    # one cos/sin pair per call: each mesh's angle 2π(cyc − γ) by the addition theorem, and
    # one harmonic basis of Ωt shared by every Fourier stiffness
    c0 = np.cos(om * t)
    s0 = np.sin(om * t)
    w, nw = int(p[_BASIS]), int(p[_BASIS + 1])
    if nw > 0:
        _fill_basis(p, w, nw, c0, s0)
    for a in range(2 * m):
        for b in range(2 * m):
            J[a, b] = 0.0
    for k in range(m):
        J[k, m + k] = 1.0
    # carrier column sums ∂Q_c/∂(z, z'), kept in the z'' row until the end
    qcz = 0.0
    for i in range(n):
        wi = y[1 + i]
        x = cyc - p[s_pl + 4 * i + 1]
        cg, sg = p[s_pl + 4 * i + 2], p[s_pl + 4 * i + 3]
        kap, a1, a2, cc, e, ed = _wave(p, s_off, s_m, s_nb, s_kind, s_foff, s_nf, s_toff, s_nt, om,
                                       x - np.floor(x),
                                       c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)
        fd, g = _dead_zone(y[0] - wi - e, p[s_pl + 4 * i])
        sg = 1.0 if fd > 0.0 else (-1.0 if fd < 0.0 else 0.0)
        kel = kap * g
        kf = mu * kap * sg * g
        ds, dp, dc = -(kel + kf * a1), kel + kf * a2, kel + kf * cc
        # z column (+1) and w_i column (−1); rates with the damping −c, +c, +c
        J[m, 0] += mus * ds
        J[m, m] += -mus * cs
        J[m, 1 + i] -= mus * ds
        J[m, m + 1 + i] += mus * cs
        J[m + 1 + i, 0] += mup * dp
        J[m + 1 + i, m] += mup * cs
        J[m + 1 + i, 1 + i] -= mup * dp
        J[m + 1 + i, m + 1 + i] -= mup * cs
        qcz += dc
        qcw = -dc
        qcwd = -cs
        x = cyc - p[r_pl + 4 * i + 1]
        cg, sg = p[r_pl + 4 * i + 2], p[r_pl + 4 * i + 3]
        kap, a1, a2, cc, e, ed = _wave(p, r_off, r_m, r_nb, r_kind, r_foff, r_nf, r_toff, r_nt, om,
                                       x - np.floor(x),
                                       c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)
        fd, g = _dead_zone(wi - e, p[r_pl + 4 * i])
        sg = 1.0 if fd > 0.0 else (-1.0 if fd < 0.0 else 0.0)
        kel = kap * g
        kf = mu * kap * sg * g
        J[m + 1 + i, 1 + i] -= mup * (kel + kf * a1)
        J[m + 1 + i, m + 1 + i] -= mup * cr
        qcw += kel + kf * cc
        qcwd += cr
        # carrier reaction of the w_i columns: −2μ_c in the z'' row, −μ_c in every w'' row
        for r in range(n):
            J[m + 1 + r, 1 + i] -= muc * qcw
            J[m + 1 + r, m + 1 + i] -= muc * qcwd
        J[m, 1 + i] -= 2.0 * muc * qcw
        J[m, m + 1 + i] -= 2.0 * muc * qcwd
    qczd = n * cs
    for r in range(n):
        J[m + 1 + r, 0] -= muc * qcz
        J[m + 1 + r, m] -= muc * qczd
    J[m, 0] -= 2.0 * muc * qcz
    J[m, m] -= 2.0 * muc * qczd


@numba.njit(RHS_SIGNATURE, cache=True, fastmath=True, error_model="numpy")
def planetary_tangent(t, ya, p, out):
    """Right-hand side and variational equations in one pass: ``ya = [y, v]`` (2·(2N+2)),
    ``out = [f(t, y), J(t, y) v]`` with J of :func:`planetary_jacobian` (the linearised mesh
    forces of the same pieces; half the work of calling f and the Jacobian separately)."""
    n = int(p[0])
    ns = 2 * n + 2
    om = p[1]
    mus, mup, muc = p[2], p[3], p[4]
    mu = p[7]
    qs = p[5]
    qc = -p[6]
    vqs = 0.0
    vqc = 0.0
    cs, cr = p[8], p[18]
    s_off, s_m, s_kind, s_foff, s_nf = int(p[9]), int(p[10]), int(p[11]), int(p[12]), int(p[13])
    s_toff, s_nt, s_pl, s_nb = int(p[14]), int(p[15]), int(p[16]), int(p[17])
    r_off, r_m, r_kind, r_foff, r_nf = int(p[19]), int(p[20]), int(p[21]), int(p[22]), int(p[23])
    r_toff, r_nt, r_pl, r_nb = int(p[24]), int(p[25]), int(p[26]), int(p[27])
    cyc = om * t * 0.15915494309189535
    # one cos/sin pair per call: each mesh's angle 2π(cyc − γ) by the addition theorem, and
    # one harmonic basis of Ωt shared by every Fourier stiffness
    c0 = np.cos(om * t)
    s0 = np.sin(om * t)
    w, nw = int(p[_BASIS]), int(p[_BASIS + 1])
    if nw > 0:
        _fill_basis(p, w, nw, c0, s0)
    z = ya[0]
    zd = ya[n + 1]
    vz = ya[ns]
    vzd = ya[ns + n + 1]
    for i in range(n):
        wi = ya[1 + i]
        wid = ya[n + 2 + i]
        vw = ya[ns + 1 + i]
        vwd = ya[ns + n + 2 + i]
        # sun–planet mesh
        x = cyc - p[s_pl + 4 * i + 1]
        cg, sg = p[s_pl + 4 * i + 2], p[s_pl + 4 * i + 3]
        kap, a1, a2, cc, e, ed = _wave(p, s_off, s_m, s_nb, s_kind, s_foff, s_nf, s_toff, s_nt, om,
                                       x - np.floor(x),
                                       c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)
        fd, g = _dead_zone(z - wi - e, p[s_pl + 4 * i])
        F = kap * fd + cs * (zd - wid - ed)
        nf = mu * kap * abs(fd)
        sg = 1.0 if fd > 0.0 else (-1.0 if fd < 0.0 else 0.0)
        dF = kap * g * (vz - vw) + cs * (vzd - vwd)
        dn = mu * kap * sg * g * (vz - vw)
        qs -= F + nf * a1
        qp = F + nf * a2
        qc += F + nf * cc
        vqs -= dF + dn * a1
        vqp = dF + dn * a2
        vqc += dF + dn * cc
        # planet–ring mesh
        x = cyc - p[r_pl + 4 * i + 1]
        cg, sg = p[r_pl + 4 * i + 2], p[r_pl + 4 * i + 3]
        kap, a1, a2, cc, e, ed = _wave(p, r_off, r_m, r_nb, r_kind, r_foff, r_nf, r_toff, r_nt, om,
                                       x - np.floor(x),
                                       c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)
        fd, g = _dead_zone(wi - e, p[r_pl + 4 * i])
        F = kap * fd + cr * (wid - ed)
        nf = mu * kap * abs(fd)
        sg = 1.0 if fd > 0.0 else (-1.0 if fd < 0.0 else 0.0)
        dF = kap * g * vw + cr * vwd
        dn = mu * kap * sg * g * vw
        qp -= F + nf * a1
        qc += F + nf * cc
        vqp -= dF + dn * a1
        vqc += dF + dn * cc
        out[n + 2 + i] = mup * qp
        out[ns + n + 2 + i] = mup * vqp
    ac = muc * qc
    vac = muc * vqc
    for k in range(n + 1):
        out[k] = ya[n + 1 + k]
        out[ns + k] = ya[ns + n + 1 + k]
    out[n + 1] = mus * qs - 2.0 * ac
    out[ns + n + 1] = mus * vqs - 2.0 * vac
    for i in range(n):
        out[n + 2 + i] -= ac
        out[ns + n + 2 + i] -= vac


@numba.njit(RHS_SIGNATURE, cache=True, fastmath=True, error_model="numpy")
def planetary_switching(t, y, p, out):
    """Switching functions of the backlash kinks, 4N of them: per planet i
    ``out[4i:4i+4] = (δ̄_si − b̄_si, δ̄_si + b̄_si, δ̄_ri − b̄_ri, δ̄_ri + b̄_ri)``.

    The dead zone f(δ; b) (model.md §9) and the friction load μκ|f| change slope where one of
    them crosses zero; only the first 2N + 2 entries of ``y`` (the state) are read."""
    n = int(p[0])
    om = p[1]
    s_off, s_m, s_kind, s_foff = int(p[9]), int(p[10]), int(p[11]), int(p[12])
    s_toff, s_nt, s_pl, s_nb = int(p[14]), int(p[15]), int(p[16]), int(p[17])
    r_off, r_m, r_kind, r_foff = int(p[19]), int(p[20]), int(p[21]), int(p[22])
    r_toff, r_nt, r_pl, r_nb = int(p[24]), int(p[25]), int(p[26]), int(p[27])
    cyc = om * t * 0.15915494309189535
    # one cos/sin pair per call: each mesh's angle 2π(cyc − γ) by the addition theorem
    c0 = np.cos(om * t)
    s0 = np.sin(om * t)
    w, nw = 0, 0  # no stiffness needed, so no basis
    for i in range(n):
        x = cyc - p[s_pl + 4 * i + 1]
        cg, sg = p[s_pl + 4 * i + 2], p[s_pl + 4 * i + 3]
        e = _wave(p, s_off, s_m, s_nb, s_kind, s_foff, 0, s_toff, s_nt, om,
                                       x - np.floor(x),
                  c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)[4]
        d = y[0] - y[1 + i] - e
        bb = p[s_pl + 4 * i]
        out[4 * i] = d - bb
        out[4 * i + 1] = d + bb
        x = cyc - p[r_pl + 4 * i + 1]
        cg, sg = p[r_pl + 4 * i + 2], p[r_pl + 4 * i + 3]
        e = _wave(p, r_off, r_m, r_nb, r_kind, r_foff, 0, r_toff, r_nt, om,
                                       x - np.floor(x),
                  c0 * cg + s0 * sg, s0 * cg - c0 * sg, i, w, nw)[4]
        d = y[1 + i] - e
        bb = p[r_pl + 4 * i]
        out[4 * i + 2] = d - bb
        out[4 * i + 3] = d + bb


@numba.njit(cache=True)
def _mesh_table(ts, Y, p, out):
    """out[k, j, i, :] = (δ, δ', κ, f, F, N, Q_s, Q_p, Q_c friction parts) at ts[k]."""
    n = int(p[0])
    mu = p[7]
    for k in range(ts.size):
        y = Y[k]
        for j in range(2):
            cbar = p[8 + j * 10]
            for i in range(n):
                d, dd, kap, fd, g, a1, a2, cc = _mesh_state(p, j, i, ts[k], y, n)
                nf = mu * kap * abs(fd)
                out[k, j, i, 0] = d
                out[k, j, i, 1] = dd
                out[k, j, i, 2] = kap
                out[k, j, i, 3] = fd
                out[k, j, i, 4] = kap * fd + cbar * dd
                out[k, j, i, 5] = kap * abs(fd)
                out[k, j, i, 6] = -nf * a1 if j == 0 else 0.0
                out[k, j, i, 7] = nf * a2 if j == 0 else -nf * a1
                out[k, j, i, 8] = nf * cc


class MeshQuantities:
    """Per-mesh time histories, arrays of shape (m, N) for each of the two meshes.

    ``deflection`` δ̄, ``deflection_rate`` δ̄', ``stiffness`` κ, ``dead_zone`` f(δ̄; b̄),
    ``force`` F̄ (elastic + damping), ``normal_load`` κ|f|; friction generalised forces on sun,
    planet and carrier ``friction_sun``, ``friction_planet``, ``friction_carrier``.
    Index 0 of the leading axis of every ``*_all`` array is the sun–planet mesh, 1 planet–ring.
    """

    FIELDS = ("deflection", "deflection_rate", "stiffness", "dead_zone", "force", "normal_load",
              "friction_sun", "friction_planet", "friction_carrier")

    def __init__(self, table):
        self.table = table  # (m, 2, N, 9)
        for k, name in enumerate(self.FIELDS):
            setattr(self, name + "_all", table[..., k].transpose(1, 0, 2))

    def mesh(self, name):
        j = {"sun_planet": 0, "planet_ring": 1}[name]
        return {f: self.table[:, j, :, k] for k, f in enumerate(self.FIELDS)}


def mesh_quantities(packed, t, Y) -> MeshQuantities:
    """Evaluate mesh deflections, forces and friction forces along a trajectory (t (m,), Y (m, n))."""
    n = int(packed[0])
    ts = np.ascontiguousarray(np.asarray(t, float).ravel())
    Y = np.ascontiguousarray(np.atleast_2d(Y), dtype=float)
    out = np.zeros((ts.size, 2, n, 9))
    _mesh_table(ts, Y, packed, out)
    return MeshQuantities(out)


# --------------------------------------------------------------------------------------------
# static state, energy, friction power, linear model
# --------------------------------------------------------------------------------------------
def static_state(params: PlanetaryParameters, packed=None):
    """Dimensionless state of static equilibrium under mean stiffness (all meshes loaded, no TE):
    a good initial condition. δ̄_s = F̄_s/κ̄_s + b̄_s per sun–planet mesh, δ̄_r likewise.
    ``packed`` is not needed (the state follows from ``params`` alone) and is ignored."""
    n = params.n_planets
    bc = params.reference_length
    f_sp = params.sun_torque_n_m / (params.sun_planet.base_radius_1_m * n)  # N per mesh
    y = np.zeros(2 * (n + 1))
    b_sp = params.sun_planet.backlash_per_planet(n) / bc
    b_pr = params.planet_ring.backlash_per_planet(n) / bc
    d_s = f_sp / params.sun_planet.stiffness.mean / bc + b_sp
    d_r = f_sp / params.planet_ring.stiffness.mean / bc + b_pr
    y[1:n + 1] = d_r
    y[0] = np.mean(d_s + d_r)
    return y


def _abs_velocities(params, Y):
    """Absolute vibratory LOA velocities (x_s', x_p', x_c') with zero rigid-body momentum."""
    n = params.n_planets
    ms, mp, mc = params.sun_mass_kg, params.planet_mass_kg, params.carrier_mass_kg
    zd = Y[:, n + 1]
    wd = Y[:, n + 2:2 * n + 2]
    xc = -(2 * ms * zd + mp * wd.sum(axis=1)) / (4 * ms + n * mp + mc)
    return zd + 2 * xc, wd + xc[:, None], xc


def mechanical_energy(params: PlanetaryParameters, t, Y):
    """Dimensionless energy (units k̄ b_c²): kinetic energy of the motion with zero rigid-body
    momentum plus Σ ½ κ f(δ̄)² (conserved when ζ = μ = 0, constant stiffness and TE)."""
    Y = np.atleast_2d(Y)
    p = pack_parameters(params)
    me = params.equivalent_mass_kg
    xs, xp, xc = _abs_velocities(params, Y)
    kin = 0.5 * (params.sun_mass_kg * xs ** 2 + params.planet_mass_kg * (xp ** 2).sum(axis=1)
                 + params.carrier_mass_kg * xc ** 2) / me
    mq = mesh_quantities(p, t, Y)
    pot = 0.5 * (mq.stiffness_all * mq.dead_zone_all ** 2).sum(axis=(0, 2))
    return kin + pot


def nominal_velocities(params: PlanetaryParameters):
    """Dimensionless nominal (rigid-body) LOA speeds (x_s', x_p', x_c') at mesh frequency Ω:
    u' = r_bc ω_c/(b_c ω_n) with ω_c = ω_m/z_r, and (x_s', x_p', x_c') = (2, 1, 1) u'."""
    u = params.carrier_base_radius_m * params.omega / (params.z_ring * params.reference_length)
    return 2 * u, u, u


def friction_power(params: PlanetaryParameters, t, Y, include_vibration=True, packed=None):
    """Power of the friction forces (units k̄ b_c² ω_n), one value per instant.

    Generalised friction forces from the model times the absolute velocities: the nominal
    rigid-body rotation plus (optionally) the vibratory part with zero rigid-body momentum.
    By construction it equals −μ Σ share N |u₁ − u₂| ≤ 0 while the nominal sliding dominates.
    """
    Y = np.atleast_2d(Y)
    mq = mesh_quantities(pack_parameters(params) if packed is None else packed, t, Y)
    vs, vp, vc = nominal_velocities(params)
    xs = np.full(Y.shape[0], vs)
    xp = np.full((Y.shape[0], params.n_planets), vp)
    xc = np.full(Y.shape[0], vc)
    if include_vibration:
        a, b, c = _abs_velocities(params, Y)
        xs, xp, xc = xs + a, xp + b, xc + c
    qs = mq.friction_sun_all.sum(axis=(0, 2))
    qp = mq.friction_planet_all.sum(axis=0)
    qc = mq.friction_carrier_all.sum(axis=(0, 2))
    return qs * xs + (qp * xp).sum(axis=1) + qc * xc


def linear_matrices(params: PlanetaryParameters):
    """Absolute-coordinate linear model (mean stiffness, no backlash, no friction), dimensionless.

    Coordinates (x_s, x_p1..x_pN, x_c); returns ``M`` (masses / m_e), ``K`` (κ̄), ``C`` (c̄) built
    independently of :func:`planetary_rhs` from δ_si = x_s − x_pi − x_c, δ_ri = x_pi − x_c; the
    rigid-body mode (2, 1, ..., 1) is their common null vector of K.
    """
    n = params.n_planets
    me, kbar = params.equivalent_mass_kg, params.reference_stiffness
    p = pack_parameters(params)
    M = np.diag([params.sun_mass_kg] + [params.planet_mass_kg] * n + [params.carrier_mass_kg]) / me
    K = np.zeros((n + 2, n + 2))
    C = np.zeros((n + 2, n + 2))
    for i in range(n):
        gs = np.zeros(n + 2)
        gs[0], gs[1 + i], gs[n + 1] = 1.0, -1.0, -1.0
        gr = np.zeros(n + 2)
        gr[1 + i], gr[n + 1] = 1.0, -1.0
        ks = params.sun_planet.stiffness.mean / kbar
        kr = params.planet_ring.stiffness.mean / kbar
        K += ks * np.outer(gs, gs) + kr * np.outer(gr, gr)
        C += p[8] * np.outer(gs, gs) + p[18] * np.outer(gr, gr)
    return M, K, C


def natural_frequencies(params: PlanetaryParameters):
    """Dimensionless natural frequencies ω/ω_n of the linear model (rigid-body mode removed),
    sorted, with the absolute-coordinate mode shapes (columns)."""
    from scipy.linalg import eigh

    M, K, _ = linear_matrices(params)
    w2, vec = eigh(K, M)
    keep = w2 > 1e-9 * np.max(w2)
    return np.sqrt(w2[keep]), vec[:, keep]
