"""Continuation of periodic orbits: Duffing folds against harmonic balance, the twin-well Duffing
period-doubling cascade against a brute-force diagram, Neimark–Sacker at zero damping."""
import numpy as np
import pytest
from scipy.optimize import brentq

from planetherm.dynamics import bifurcation
from planetherm.dynamics.continuation import continue_orbits
from planetherm.dynamics.oscillators import DuffingFactory
from planetherm.dynamics.shooting import monodromy, periodic_orbit
from planetherm.errors import InputError

from test_shooting import scipy_monodromy


def harmonic_balance_folds(zeta, gamma, F, lo=0.5, hi=2.0):
    """Fold frequencies of x'' + 2ζx' + x + γx³ = F cos Ωt by one-term harmonic balance
    (Nayfeh & Mook 1979, §4.1.3): x = A cos(Ωt − θ) gives the frequency-response equation, a cubic
    in a = A²,  (9γ²/16) a³ + (3γ/2)(1 − Ω²) a² + [(1 − Ω²)² + 4ζ²Ω²] a − F² = 0.
    The folds are where two of its roots merge: the zeros of the cubic's discriminant in Ω."""
    def disc(Om):
        a, b = 9 * gamma ** 2 / 16, 1.5 * gamma * (1 - Om ** 2)
        c, d = (1 - Om ** 2) ** 2 + 4 * zeta ** 2 * Om ** 2, -F ** 2
        return (18 * a * b * c * d - 4 * b ** 3 * d + b ** 2 * c ** 2 - 4 * a * c ** 3
                - 27 * a ** 2 * d ** 2)

    Om = np.linspace(lo, hi, 20001)
    D = disc(Om)
    idx = np.nonzero(np.sign(D[1:]) != np.sign(D[:-1]))[0]
    return [brentq(disc, Om[i], Om[i + 1], xtol=1e-14) for i in idx]


DUFFING = dict(zeta=0.02, gamma=0.2, force=0.05)  # γF² = 5e-4: harmonic balance is accurate


def test_duffing_folds_match_harmonic_balance_and_middle_branch_is_unstable():
    hb = harmonic_balance_folds(DUFFING["zeta"], DUFFING["gamma"], DUFFING["force"])
    assert len(hb) == 2
    branch = continue_orbits(DuffingFactory("omega", **DUFFING), 0.8, [0.0, 0.0],
                             stop=(0.8, 1.4), n_settle=300)
    assert branch.stop_reason == "left the parameter range"
    folds = branch.special_points("fold")
    assert len(folds) == 2
    assert not branch.special_points("period-doubling")
    assert not branch.special_points("neimark-sacker")
    # along the branch the upper (jump-down) fold comes first, then the lower (jump-up) one
    np.testing.assert_allclose(sorted(f.value for f in folds), hb, rtol=1e-2)
    for f in folds:
        assert abs(f.critical - 1.0) < 1e-6
    i1, i2 = sorted(f.index for f in folds)
    # between the folds: the middle branch, one real multiplier > 1; outside: stable
    assert not branch.stable[i1 + 1:i2 + 1].any()
    mu_max = branch.multipliers[i1 + 1:i2 + 1, 0]
    assert np.all(np.abs(mu_max.imag) < 1e-9) and np.all(mu_max.real > 1.0)
    assert branch.stable[:i1 + 1].all() and branch.stable[i2 + 1:].all()
    # the middle branch lies between the upper and lower amplitudes at the same Ω
    om_mid = branch.values[(i1 + i2) // 2 + 1]
    amp = branch.amplitude[:, 0]
    on = [amp[s][np.argmin(np.abs(branch.values[s] - om_mid))]
          for s in (slice(0, i1 + 1), slice(i1 + 1, i2 + 1), slice(i2 + 1, None))]
    assert on[0] > on[1] > on[2]


TWIN_WELL = dict(zeta=0.15, alpha=-1.0, gamma=1.0, omega=1.2)


def test_twin_well_duffing_period_doubling_cascade_matches_brute_force():
    """x'' + 0.3x' − x + x³ = F cos 1.2t: the period-doubling route to chaos of the twin-well
    oscillator under growing F (Guckenheimer & Holmes 1983, *Nonlinear Oscillations, Dynamical
    Systems, and Bifurcations of Vector Fields*, §2.2). Reference: a brute-force diagram of the
    same equation (steady runs, state carried, period by return of the stroboscopic points)."""
    factory = DuffingFactory("force", **TWIN_WELL)
    branch = continue_orbits(factory, 0.2, [1.0, 0.0], stop=(0.2, 0.3), n_settle=200,
                             max_doublings=2)
    pds = sorted(branch.special_points("period-doubling"), key=lambda s: s.value)
    assert [s.period_multiple for s in pds[:2]] == [1, 2]
    values = np.round(np.arange(0.2, 0.2951, 0.0025), 6)
    brute = bifurcation(factory, values, executor="serial", n_transient=600, n_record=64,
                        lyapunov=None)
    step = values[1] - values[0]
    for sp, (k_before, k_after) in zip(pds[:2], [(1, 2), (2, 4)]):
        first_after = values[np.nonzero(brute.period == k_after)[0][0]]
        last_before = values[np.nonzero(brute.period == k_before)[0][-1]]
        # critical slowing down (|μ| → 1) blurs the brute-force transition by one grid step
        assert last_before - step <= sp.value <= first_after + step
        # multiplier −1 at the located point, checked with the independent scipy monodromy
        M = scipy_monodromy(factory(sp.value), sp.state, sp.period_multiple)
        assert np.min(np.abs(np.linalg.eigvals(M) + 1.0)) < 1e-5
        # the point reports that multiplier as the critical one, with its eigenvector (unit):
        # M v = μ v with μ within 1e-5 of −1, so |M v + v| ≤ 1e-5 plus the two monodromies'
        # difference (integration tolerances, ≪ 1e-5)
        v = sp.eigenvector
        assert abs(sp.critical + 1.0) < 1e-5 and np.linalg.norm(v) == pytest.approx(1.0, rel=1e-12)
        assert np.linalg.norm(M @ v + v) < 2e-5
    # the branch switched to at the first doubling leads to the brute-force period-2 orbit
    doubled = [b for b in branch.all_branches() if b.period_multiple == 2][0]
    at = 0.275
    assert doubled.values.min() < at < doubled.values.max()
    j = int(np.argmin(np.abs(doubled.values - at)))
    orbit = periodic_orbit(factory(at), doubled.states[j], period_multiple=2)
    assert orbit.converged and orbit.stable
    k = int(np.argmin(np.abs(values - at)))
    assert brute.period[k] == 2
    y1, _, _ = monodromy(factory(at), orbit.state, 1)
    pts_brute = brute.strobe[k, -2:, :]
    d = min(np.max(np.abs(pts_brute - np.array([orbit.state, y1]))),
            np.max(np.abs(pts_brute - np.array([y1, orbit.state]))))
    assert d < 1e-6
    # Feigenbaum: the ratio of successive doubling intervals approaches δ = 4.669...
    if len(pds) >= 3:
        ratio = (pds[1].value - pds[0].value) / (pds[2].value - pds[1].value)
        assert 3.5 < ratio < 6.0


def test_neimark_sacker_detected_where_damping_changes_sign():
    """x'' + 2ζx' + x = 0.1 cos 1.3t continued in ζ: the multipliers exp((−ζ ± i√(1−ζ²)) T) leave
    the unit circle as a complex pair exactly at ζ = 0 (closed form)."""
    branch = continue_orbits(DuffingFactory("zeta", gamma=0.0, force=0.1, omega=1.3), 0.05,
                             [0.0, 0.0], stop=(-0.05, 0.05), direction=-1, step=0.02)
    ns = branch.special_points("neimark-sacker")
    assert len(ns) == 1 and not branch.special_points("fold")
    assert abs(ns[0].value) < 1e-8
    T = 2 * np.pi / 1.3
    assert abs(abs(ns[0].critical) - 1.0) < 1e-8
    assert abs(abs(np.angle(ns[0].critical)) - np.mod(T, 2 * np.pi)) < 1e-6 or abs(
        abs(np.angle(ns[0].critical)) - (2 * np.pi - np.mod(T, 2 * np.pi))) < 1e-6


def test_doubled_branch_split_is_absolute_for_small_states_and_relative_for_large():
    """The split max|P^{k/2}(y) − y| / max(1, max|y|) that ends a doubled branch at 1e-7 (as a
    mixed rtol/atol). Hand values: states of 1e-3 with a difference of 1e-9 give 1e-9 (absolute,
    below the rejoin threshold; read relative it would be 5e-7, above it); states of 20 with a
    difference of 1e-6 give 1e-6 / 20 = 5e-8."""
    from planetherm.dynamics.continuation import _split

    y = np.array([1e-3, -2e-3])
    assert _split(y + np.array([1e-9, 0.0]), y) == pytest.approx(1e-9, rel=1e-6)
    y = np.array([10.0, -20.0])
    assert _split(y + np.array([0.0, 1e-6]), y) == pytest.approx(5e-8, rel=1e-9)


def test_a_doubling_is_skipped_only_where_a_doubled_branch_already_rejoined():
    """A bubble's second period doubling is where its doubled branch rejoined: no second switch
    there. Hand cases with max_step 0.01 (so "there" is within 0.02): a branch that rejoined at
    0.36 covers a doubling at 0.375 but not one at 0.385 or 0.5; one that left the range at 0.36
    covers none."""
    from types import SimpleNamespace

    from planetherm.dynamics.continuation import _known_rejoin

    rejoined = SimpleNamespace(stop_reason="rejoined the period-k/2 branch", values=np.array([0.3, 0.36]))
    left = SimpleNamespace(stop_reason="left the parameter range", values=np.array([0.3, 0.36]))
    assert _known_rejoin([rejoined], 0.375, 0.01) and _known_rejoin([left, rejoined], 0.345, 0.01)
    assert not _known_rejoin([rejoined], 0.385, 0.01) and not _known_rejoin([rejoined], 0.5, 0.01)
    assert not _known_rejoin([left], 0.36, 0.01) and not _known_rejoin([], 0.36, 0.01)


def _textbook_illinois(g, a, b, n):
    """Illinois regula falsi (Dowell & Jarratt 1971, BIT 11:168): the false-position point
    replaces the end whose g has its sign; when the same end is replaced twice running, the
    value kept at the other end is halved. Returns the abscissae evaluated, in order."""
    ga, gb, last, xs = g(a), g(b), None, []
    for _ in range(n):
        x = b - gb * (b - a) / (gb - ga)
        xs.append(x)
        gx = g(x)
        if np.sign(gx) == np.sign(gb):
            b, gb = x, gx
            if last == "b":
                ga /= 2.0
            last = "b"
        else:
            a, ga = x, gx
            if last == "a":
                gb /= 2.0
            last = "a"
    return xs


@pytest.mark.parametrize("g, root", [
    (lambda s: s ** 3 - 0.1, 0.1 ** (1 / 3)),             # the end s = 0 is replaced twice running
    (lambda s: 0.1 - (1 - s) ** 3, 1 - 0.1 ** (1 / 3)),   # its mirror: the end s = h is
], ids=["convex", "mirrored"])
def test_special_point_search_is_the_illinois_iteration(g, root):
    """The special-point search along a step from s = 0 to h is Illinois regula falsi on the
    test function ψ(s). A stand-in problem makes ψ(s) exactly a cubic on (0, 1) (a 1 × 1
    monodromy μ = ψ − 1, whose period-doubling function is μ + 1) and records where the corrector
    is called; the abscissae must be those of a textbook Illinois iteration written here. By the
    8th point Illinois is within 5e-8 of the root; plain regula falsi, which keeps one end for
    ever on these convex ψ, is 2.4e-2 short. Each ψ exercises one end's halving (three times)."""
    from planetherm.dynamics.continuation import ContinuationSettings, _locate, _Point

    calls = []

    def point(s):
        return _Point(X=np.array([s, 0.5]), M=np.array([[g(s) - 1.0]]), t=np.array([1.0, 0.0]))

    class StandIn:
        s, k = ContinuationSettings(refine_iterations=8), 1

        def correct(self, X0, t, J):
            calls.append(float(X0[0]))
            return point(float(X0[0])), None

    _locate(StandIn(), "period-doubling", point(0.0), point(1.0), 1.0, 0)
    ref = _textbook_illinois(g, 0.0, 1.0, 8)
    assert calls == pytest.approx(ref, rel=1e-12, abs=1e-15)
    assert ref[-1] == pytest.approx(root, abs=1e-7)


def test_start_outside_range_is_rejected():
    with pytest.raises(InputError, match="start"):
        continue_orbits(DuffingFactory(), 2.0, [0.0, 0.0], stop=(0.5, 1.5))


def test_torque_continuation_of_the_linear_planetary_set_follows_the_static_compliance():
    """Loaded set, constant stiffness, meshes always in contact (linear): continued in torque,
    the mean sun–planet deflection of the orbit is b + T/(N r_bs k_sp) (statics: each of the N
    meshes carries T/(N r_bs)), and the multipliers do not change (no bifurcation)."""
    from planetherm.dynamics import PlanetarySweep, mesh_quantities, pack_parameters
    from planetherm.dynamics.shooting import orbit_samples

    from test_shooting import _loaded_linear_planetary

    params = _loaded_linear_planetary(0.83)
    factory = PlanetarySweep(params, "torque")
    branch = continue_orbits(factory, 100.0, factory(100.0).y0, stop=(100.0, 300.0), step=20.0,
                             max_step=60.0)
    assert branch.stop_reason == "left the parameter range" and not branch.special
    n, bc = params.n_planets, params.reference_length
    b = params.sun_planet.backlash_per_planet(n)[0]
    for j in (0, branch.values.size // 2, branch.values.size - 2):
        T = branch.values[j]
        system = factory(T)
        orbit = periodic_orbit(system, branch.states[j])
        t, Y = orbit_samples(system, orbit, 128)
        d = mesh_quantities(pack_parameters(system.params), t, Y).deflection_all[0].mean(axis=0)
        ref = (b + T / (n * params.sun_planet.base_radius_1_m * params.sun_planet.stiffness.mean)
               ) / bc
        np.testing.assert_allclose(d, ref, rtol=1e-8)
        np.testing.assert_allclose(np.abs(branch.multipliers[j]), np.abs(branch.multipliers[0]),
                                   rtol=1e-7)


@pytest.mark.slow
def test_period_doubling_bubble_of_the_planetary_set_is_followed_and_closed():
    """Original system of the reference case near Ω = 0.35: the period-1 branch doubles twice
    (a period-2 bubble); the switched period-2 branch must rejoin the period-1 branch at the
    second doubling (switched once, not twice), and inside the bubble it must be the motion a
    brute-force run-up settles on (reference: steady runs, 400 transient periods each)."""
    from planetherm.dynamics import PlanetarySweep, steady_response
    from planetherm.dynamics.map_cli import case_parameters

    params, _ = case_parameters(None)
    factory = PlanetarySweep(params, "omega")
    start = steady_response(factory(0.33), n_transient=300, n_record=2, lyapunov=None)
    branch = continue_orbits(factory, 0.33, start.strobe[-1], stop=(0.33, 0.38), rtol=1e-9,
                             atol=1e-11, newton_tol=1e-8)
    pds = sorted(s.value for s in branch.special if s.kind == "period-doubling")
    assert len(pds) == 2 and len(branch.children) == 1
    bubble = branch.children[0]
    assert bubble.period_multiple == 2 and bubble.stop_reason.startswith("rejoined")
    assert abs(bubble.values[0] - pds[0]) < 2e-3 and abs(bubble.values[-1] - pds[1]) < 2e-3
    # brute force as a rig run-up: state carried from Ω = 0.33 (where the continuation started).
    # rtol 1e-8: at the sweep default 1e-6 the run-up's two Poincaré points carry 1–3e-5 of
    # integration error against the rtol-1e-9 orbit (measured: 9.9e-6 and 2.7e-5 with the
    # integrator before the switching functions, 1.4e-5 and 2.8e-5 with them), i.e. the bound
    # below was met by 1 %; at 1e-8 they are 2e-7 before and 1.3e-9 now
    grid = np.array([0.33, 0.335, 0.34, 0.345, 0.35])
    brute = bifurcation(factory, grid, executor="serial", chunks=1, n_transient=400,
                        n_record=64, lyapunov=None, rtol=1e-8, atol=1e-11)
    assert list(brute.period[grid < pds[0]]) == [1, 1, 1] and brute.period[-1] == 2
    om = 0.35
    j = int(np.argmin(np.abs(bubble.values - om)))
    orbit = periodic_orbit(factory(om), bubble.states[j], period_multiple=2, tol=1e-8,
                           rtol=1e-9, atol=1e-11)
    assert orbit.converged and orbit.stable
    y1, _, _ = monodromy(factory(om), orbit.state, 1, rtol=1e-9, atol=1e-11)
    pair = np.array([orbit.state, y1])
    last = brute.strobe[-1, -2:]
    d = min(np.max(np.abs(last - pair)), np.max(np.abs(last - pair[::-1])))
    assert d < 1e-5 * np.max(np.abs(pair))
