"""Planetary model: the static transmission error's sine terms (sampled mutation campaign,
docs/testing.md). Reference: the trigonometric identity sin 2πx = cos 2π(x − 1/4), so a TE
b sin 2πhφ at time t is the TE b cos 2πhφ a quarter of its own period earlier (x − 1/4)."""
import dataclasses
import math

import numpy as np
import pytest

from planetherm.dynamics import pack_parameters, planetary_rhs, static_state

from dynamics_helpers import linear_parameters


@pytest.mark.parametrize("harmonic", [1, 2])
def test_sine_te_is_the_cosine_te_a_quarter_period_later(harmonic):
    base = dataclasses.replace(linear_parameters(), omega=0.9)
    amp = (0.0,) * (harmonic - 1) + (0.8e-6,)
    zero = (0.0,) * harmonic

    def packed(cos, sin):
        sp = dataclasses.replace(base.sun_planet, transmission_error_cos_m=cos, transmission_error_sin_m=sin)
        rp = dataclasses.replace(base.planet_ring, transmission_error_cos_m=cos, transmission_error_sin_m=sin)
        return pack_parameters(dataclasses.replace(base, sun_planet=sp, planet_ring=rp))

    p_sin, p_cos = packed(zero, amp), packed(amp, zero)
    # mesh phase φ = Ω t/(2π): a quarter period of harmonic h is Δt = (2π/Ω)/(4h)
    dt = 2 * math.pi / p_sin[1] / (4 * harmonic)   # p[1]: the packed mesh frequency
    rng = np.random.default_rng(7)
    y = static_state(base) + 0.2 * rng.standard_normal(8)
    for t in (0.3, 1.7, 5.2):
        a, b = np.zeros(8), np.zeros(8)
        planetary_rhs(t - dt, y, p_cos, a)
        planetary_rhs(t, y, p_sin, b)
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-12 * np.max(np.abs(a)))
        c = np.zeros(8)
        planetary_rhs(t, y, packed(zero, zero), c)
        assert np.max(np.abs(b - c)) > 1e-3 * np.max(np.abs(c))   # the TE does act


def test_mesh_phases_enter_as_time_shifts():
    """φ_i = Ωt/2π − γ_i on every mesh (parameters.py phase convention): delaying every planet's
    sun–planet and planet–ring phase by c periods is the same system seen c periods later, so
    rhs(t; γ) = rhs(t + c T; γ + c) for any state, and it differs from rhs(t; γ + c)."""
    base = dataclasses.replace(linear_parameters(), omega=0.9)
    te = dict(transmission_error_cos_m=(0.7e-6,), transmission_error_sin_m=(0.2e-6,))
    sp = dataclasses.replace(base.sun_planet, **te)
    rp = dataclasses.replace(base.planet_ring, **te)
    g_sp, g_pr, c = (0.0, 0.25, 0.6), (0.1, 0.45, 0.8), 0.15

    def packed(shift):
        return pack_parameters(dataclasses.replace(
            base, sun_planet=sp, planet_ring=rp,
            sun_planet_phases=tuple((g + shift) % 1.0 for g in g_sp),
            planet_ring_phases=tuple((g + shift) % 1.0 for g in g_pr)))

    p0, p1 = packed(0.0), packed(c)
    period = 2 * math.pi / p0[1]   # p[1]: the packed mesh frequency (cyc = p[1] t/2π in planetary_rhs)
    rng = np.random.default_rng(11)
    y = static_state(base) + 0.2 * rng.standard_normal(8)
    for t in (0.4, 2.3):
        a, b, d = np.zeros(8), np.zeros(8), np.zeros(8)
        planetary_rhs(t, y, p0, a)
        planetary_rhs(t + c * period, y, p1, b)
        planetary_rhs(t, y, p1, d)
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-12 * np.max(np.abs(a)))
        assert np.max(np.abs(d - a)) > 1e-4 * np.max(np.abs(a))   # the phases do act


def _phased_fourier_set(kind="fourier", te_cos=(1e-6, 0.3e-6), te_sin=(0.5e-6, -0.2e-6),
                        damping_ratio=None):
    """linear_parameters with distinct planet phases, friction, a TE and a 20-harmonic stiffness
    on both meshes, as a Fourier series or as a 401-point sampled table; k̄ fixed to the sun–planet
    mean (a sampled table's trapezoid mean only approximates the series' mean)."""
    from planetherm.dynamics import MeshStiffness

    base = dataclasses.replace(linear_parameters(), omega=0.9, friction_coefficient=0.05,
                               sun_planet_phases=(0.0, 0.31, 0.62),
                               planet_ring_phases=(0.17, 0.49, 0.83))
    rng = np.random.default_rng(5)
    h = np.arange(1, 21)
    meshes = []
    for mesh in (base.sun_planet, base.planet_ring):
        k0 = mesh.stiffness.mean
        st = MeshStiffness.fourier(k0, 0.1 * k0 * rng.standard_normal(20) / h,
                                   0.1 * k0 * rng.standard_normal(20) / h)
        if kind == "sampled":
            ph = np.linspace(0.0, 1.0, 401)
            st = MeshStiffness.sampled(tuple(ph), tuple(st(ph)))
        extra = {} if damping_ratio is None else {"damping_ratio": damping_ratio}
        meshes.append(dataclasses.replace(mesh, stiffness=st, transmission_error_cos_m=te_cos,
                                          transmission_error_sin_m=te_sin, **extra))
    return dataclasses.replace(base, sun_planet=meshes[0], planet_ring=meshes[1],
                               reference_stiffness_n_per_m=meshes[0].stiffness.mean)


def test_fourier_stiffness_enters_each_planet_at_its_own_phase():
    """A 20-harmonic Fourier mesh stiffness (the run's chain stiffness) in planetary_rhs against
    the same stiffness given as a sampled table (the piecewise-linear path, no Fourier code)
    whose nodes include every planet's phase φ_i = Ωt/2π − γ_i at the instant tested, with
    values from MeshStiffness.__call__ (numpy cos/sin of every harmonic): linear interpolation
    is exact at a node, so the two right-hand sides agree to round-off. Distinct planet phases
    on both meshes, friction and TE on, so a wrong phase rotation of any harmonic shows."""
    from planetherm.dynamics import MeshStiffness

    # no damping: its coefficient is set from the stiffness's cycle mean, which the table's
    # trapezoid mean only approximates
    four = _phased_fourier_set(te_cos=(1e-6,), te_sin=(0.5e-6,), damping_ratio=0.0)
    rng = np.random.default_rng(5)
    p_four = pack_parameters(four)
    head = p_four[:int(p_four[28])].copy()   # the basis tail after it is scratch
    y = static_state(four, p_four) + 0.05 * rng.standard_normal(8)
    for t in (0.7, 123.4):
        sampled = []
        for mesh, gam in ((four.sun_planet, four.sun_planet_phases),
                          (four.planet_ring, four.planet_ring_phases)):
            phi = np.mod(four.omega * t / (2 * math.pi) - np.asarray(gam), 1.0)
            nodes = np.unique(np.concatenate([np.linspace(0.0, 1.0, 401), phi]))
            sampled.append(dataclasses.replace(
                mesh, stiffness=MeshStiffness.sampled(tuple(nodes), tuple(mesh.stiffness(nodes)))))
        p_tab = pack_parameters(dataclasses.replace(four, sun_planet=sampled[0], planet_ring=sampled[1]))
        a, b = np.zeros(8), np.zeros(8)
        planetary_rhs(t, y, p_four, a)
        planetary_rhs(t, y, p_tab, b)
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12 * np.max(np.abs(b)))
    # the right-hand side writes nothing but its basis tail
    np.testing.assert_array_equal(p_four[:head.size], head)


def test_fused_tangent_state_half_equals_the_rhs_with_te_on_both_meshes():
    """planetary_tangent's first half is f(t, y) itself: the same mesh angles, stiffness and TE
    (cosine and sine terms, two harmonics, on both meshes, distinct planet phases, friction on),
    so it must equal planetary_rhs to round-off for any state and tangent."""
    from planetherm.dynamics.model import planetary_tangent

    base = dataclasses.replace(linear_parameters(), omega=0.8, friction_coefficient=0.05,
                               sun_planet_phases=(0.0, 0.37, 0.71),
                               planet_ring_phases=(0.13, 0.52, 0.88))
    te = dict(transmission_error_cos_m=(0.9e-6, -0.3e-6), transmission_error_sin_m=(0.4e-6, 0.2e-6))
    params = dataclasses.replace(base, sun_planet=dataclasses.replace(base.sun_planet, **te),
                                 planet_ring=dataclasses.replace(base.planet_ring, **te))
    p = pack_parameters(params)
    rng = np.random.default_rng(9)
    for t in (0.3, 7.9, 41.0):
        y = static_state(params, p) + 0.3 * rng.standard_normal(8)
        f = np.zeros(8)
        planetary_rhs(t, y, p, f)
        out = np.zeros(16)
        planetary_tangent(t, np.concatenate([y, rng.standard_normal(8)]), p, out)
        np.testing.assert_allclose(out[:8], f, rtol=1e-12, atol=1e-14 * np.max(np.abs(f)))


def test_jacobian_of_a_phased_fourier_set_matches_finite_differences():
    """planetary_jacobian on a freshly packed vector (its harmonic basis not yet filled by any
    right-hand side call) against central differences of planetary_rhs, for distinct planet
    phases on both meshes: every planet's phase and its own stiffness harmonics must enter J."""
    from planetherm.dynamics.model import planetary_jacobian

    params = _phased_fourier_set()
    rng = np.random.default_rng(4)
    y0 = static_state(params, pack_parameters(params))
    # states near equilibrium and states spread over the backlash, some of whose meshes then lie
    # within a TE amplitude of a backlash boundary (where J's dead-zone slope depends on e)
    for t, spread in [(0.3, 0.05), (5.1, 0.05)] + [(0.37 * k, 1.5) for k in range(60)]:
        p = pack_parameters(params)
        y = y0 + spread * rng.standard_normal(8)
        J = np.zeros((8, 8))
        planetary_jacobian(t, y, p, J)
        Jn = np.zeros((8, 8))
        for k in range(8):
            e = np.zeros(8)
            e[k] = 1e-7
            a, b = np.zeros(8), np.zeros(8)
            planetary_rhs(t, y + e, p, a)
            planetary_rhs(t, y - e, p, b)
            Jn[:, k] = (a - b) / 2e-7
        np.testing.assert_allclose(J, Jn, rtol=0, atol=1e-6 * np.max(np.abs(Jn)))


def test_mesh_quantities_of_a_sampled_stiffness_are_the_table():
    """mesh_quantities (the per-mesh κ used for energies, friction power and the report) on a
    sampled stiffness table with distinct planet phases: κ_i(t) = MeshStiffness(φ_i) with
    φ_i = Ωt/2π − γ_i, the table's own linear interpolation (np.interp)."""
    from planetherm.dynamics import mesh_quantities

    params = _phased_fourier_set("sampled")
    p = pack_parameters(params)
    t = np.linspace(0.0, 3 * params.mesh_period, 61)
    Y = np.tile(static_state(params, p), (t.size, 1))
    mq = mesh_quantities(p, t, Y)
    kbar = params.reference_stiffness
    for j, (mesh, gam) in enumerate(((params.sun_planet, params.sun_planet_phases),
                                     (params.planet_ring, params.planet_ring_phases))):
        for i in range(3):
            phi = np.mod(params.omega * t / (2 * math.pi) - gam[i], 1.0)
            want = np.interp(phi, mesh.stiffness.phases, mesh.stiffness.values_n_per_m) / kbar
            np.testing.assert_allclose(mq.stiffness_all[j][:, i], want, rtol=1e-10)


def test_nominal_velocities_by_hand():
    """u' = r_bc ω_c/(b_c ω_n) with ω_c = ω_m/z_r and ω_m = Ω ω_n, so u' = r_bc Ω/(z_r b_c); the
    sun, planet and carrier line-of-action speeds are (2, 1, 1) u' (model.md §9)."""
    from planetherm.dynamics.model import nominal_velocities

    params = dataclasses.replace(linear_parameters(), omega=0.9)
    u = params.carrier_base_radius_m * 0.9 / (params.z_ring * params.reference_length)
    assert nominal_velocities(params) == pytest.approx((2 * u, u, u), rel=1e-14)


def test_switching_functions_are_each_planets_dead_zone_edges():
    """planetary_switching's 4N entries are δ̄ ∓ b̄ on each planet's two meshes, by hand: δ̄_si =
    x̄_s − x̄_i − ē_si, δ̄_ri = x̄_i − ē_ri with the TE ē = Σ_h a_h cos 2πhφ + b_h sin 2πhφ over the
    reference length b_c (the sun–planet half backlash of planet 1), at each planet's own mesh
    phase φ = Ωt/2π − γ; per-planet backlash b̄ = b/b_c. Distinct phases and backlash per planet,
    so reading another planet's phase or backlash shows."""
    from planetherm.dynamics.model import planetary_switching

    base = dataclasses.replace(linear_parameters(), omega=0.9,
                               sun_planet_phases=(0.0, 0.31, 0.62), planet_ring_phases=(0.17, 0.49, 0.83))
    te = {"sun_planet": ((1e-6, 0.3e-6), (0.5e-6, -0.2e-6)), "planet_ring": ((0.7e-6, -0.4e-6), (0.2e-6, 0.6e-6))}
    b = {"sun_planet": (30e-6, 33e-6, 27e-6), "planet_ring": (40e-6, 36e-6, 44e-6)}
    meshes = {name: dataclasses.replace(getattr(base, name), half_backlash_m=b[name],
                                        transmission_error_cos_m=te[name][0], transmission_error_sin_m=te[name][1])
              for name in ("sun_planet", "planet_ring")}
    params = dataclasses.replace(base, **meshes, reference_length_m=None)  # b_c: the default
    p = pack_parameters(params)
    bc = b["sun_planet"][0]
    rng = np.random.default_rng(2)
    y = rng.standard_normal(8)
    for t in (0.45, 7.9):
        out = np.zeros(12)
        planetary_switching(t, y, p, out)
        for i in range(3):
            for j, (name, gam) in enumerate((("sun_planet", params.sun_planet_phases),
                                             ("planet_ring", params.planet_ring_phases))):
                phi = p[1] * t / (2 * math.pi) - gam[i]
                e = sum(a * math.cos(2 * math.pi * h * phi) + s * math.sin(2 * math.pi * h * phi)
                        for h, (a, s) in enumerate(zip(*te[name]), start=1)) / bc
                d = (y[0] - y[1 + i] if j == 0 else y[1 + i]) - e
                bb = b[name][i] / bc
                np.testing.assert_allclose(out[4 * i + 2 * j: 4 * i + 2 * j + 2], [d - bb, d + bb],
                                           rtol=1e-12, atol=1e-12)
