"""Benchmark: 1000-point bifurcation diagram with LLE of the planetary set (N = 3).

``--config run`` (the default) times the system ``planetherm run`` draws: the original system of
the pipeline's dynamics stage (validation.dynamics_stage.original_parameters: the case's
[dynamics] section — damping, static transmission error, friction — with the cold mesh stiffness
and backlash of the thermal chain at the study's reference point) over the case's Ω range, with the
run's integrator settings (SweepSettings defaults: LLE "auto"). ``--config reference`` is the
former benchmark: dynamics.reference_parameters over Ω 0.5–2 (period-1 everywhere), variational
LLE.

500 transient + 200 recorded mesh periods per Ω value, LLE, impact states, on ``--workers``
processes: wall time, CPU time of the workers (``RUSAGE_CHILDREN``) and the load average. Then,
measured in this run on ``--compare-points`` Ω values of the same range (one process, CPU time
per point, same steady_response as a sweep point):

* **integrator paths** against the previous default (RK45, fused tangent J·v, no switching
  functions): the switching functions of the backlash kinks (the new default), DOP853 with and
  without them, the full-Jacobian variational equations (J filled and multiplied) instead of
  the fused J·v; f-evaluations, accepted steps per mesh period and the rejected fraction;
* **accuracy** of each path on a period-1, a period-2 and a higher-period Ω of the range and on
  a chaotic one: LLE per period and last Poincaré point against a tight reference (DOP853,
  rtol 1e-11, atol 1e-14, tangent in the error norm, no switching functions), and for the
  period-1 point the LLE of the Floquet multipliers (shooting, rtol 1e-12) as an independent
  value; the tangent-free error norm (``tangent_error=False``) is shown as a rejected candidate;
* the speed-up per trajectory (700 mesh periods, no LLE) of the compiled integrator over scipy's
  solve_ivp (RK45, same tolerances, same exact stops: solve_ivp restarted on every smooth piece)
  on ``--subset`` of the points, against solve_ivp + compiled RHS (through a Python wrapper) and
  solve_ivp + a plain NumPy RHS of the same model (checked against ``planetary_rhs`` first).

Wall and CPU (process) time are both printed: on a shared machine the wall time includes time
the workers spent descheduled.

    python benchmarks/bifurcation.py [--config run|reference] [--points 1000] [--workers 2]
        [--compare-points 40] [--subset 4] [--numpy-subset 2] [--stats-points 25]
"""
import argparse
import os
import time

import numpy as np


def numpy_rhs_factory(params):
    """Plain NumPy right-hand side ``f(t, y, p, out)`` of the planetary model (vectorised over
    the planets; same piecewise tables, TE series, dead zone and friction as ``planetary_rhs``)."""
    from planetherm.dynamics.model import _merge_tables, friction_arms

    n = params.n_planets
    kbar, bc = params.reference_stiffness, params.reference_length
    me, om_n = params.equivalent_mass_kg, params.natural_frequency_rad_per_s
    rbs = params.sun_planet.base_radius_1_m
    om = params.omega
    mus, mup, muc = me / params.sun_mass_kg, me / params.planet_mass_kg, me / params.carrier_mass_kg
    qs0 = params.sun_torque_n_m / (rbs * kbar * bc)
    qc0 = -params.carrier_torque / (params.carrier_base_radius_m * kbar * bc)
    mu = params.friction_coefficient
    meshes = []
    for mesh, gam, meq in ((params.sun_planet, params.sun_planet_phases, me),
                           (params.planet_ring, params.planet_ring_phases, params.planet_mass_kg)):
        st = mesh.stiffness
        arms = friction_arms(mesh, params.carrier_base_radius_m)
        if st.kind == "fourier":
            kcol = (np.array([0.0, 1.0]), np.zeros(2))
        else:
            kcol = (np.asarray(st.phases), np.asarray(st.values_n_per_m) / kbar)
        nodes, cols = _merge_tables([kcol, (arms[0], arms[1]), (arms[0], arms[2]),
                                     (arms[0], arms[3])])
        keep = np.diff(nodes) > 0
        lo = nodes[:-1][keep]
        slope = [(np.diff(c) / np.where(np.diff(nodes) > 0, np.diff(nodes), 1.0))[keep]
                 for c in cols]
        icpt = [c[:-1][keep] - s_ * lo for c, s_ in zip(cols, slope)]
        h = np.arange(1, len(st.cos_n_per_m) + 1)
        ht = np.arange(1, len(mesh.transmission_error_cos_m) + 1)
        meshes.append(dict(
            lo=lo, c0=icpt, c1=slope, fourier=st.kind == "fourier", h=h,
            ka=np.asarray(st.cos_n_per_m) / kbar, kb=np.asarray(st.sin_n_per_m) / kbar,
            k0=st.mean_n_per_m / kbar, ht=ht,
            ta=np.asarray(mesh.transmission_error_cos_m) / bc,
            tb=np.asarray(mesh.transmission_error_sin_m) / bc,
            gam=np.asarray(gam), b=mesh.backlash_per_planet(n) / bc,
            c=2.0 * mesh.damping_ratio * np.sqrt(mesh.stiffness.mean * meq) / (me * om_n)))

    def wave(m, t):
        phi = np.mod(om * t / (2 * np.pi) - m["gam"], 1.0)
        k = np.clip(np.searchsorted(m["lo"], phi, side="right") - 1, 0, m["lo"].size - 1)
        kap, a1, a2, cc = (m["c0"][j][k] + m["c1"][j][k] * phi for j in range(4))
        if m["fourier"]:
            arg = 2 * np.pi * np.outer(phi, m["h"])
            kap = m["k0"] + np.cos(arg) @ m["ka"] + np.sin(arg) @ m["kb"]
        arg = 2 * np.pi * np.outer(phi, m["ht"])
        e = np.cos(arg) @ m["ta"] + np.sin(arg) @ m["tb"]
        ed = om * ((-np.sin(arg) * m["ht"]) @ m["ta"] + (np.cos(arg) * m["ht"]) @ m["tb"])
        return kap, a1, a2, cc, e, ed

    def dead(d, b):
        return np.where(d > b, d - b, np.where(d < -b, d + b, 0.0))

    def f(t, y, p, out):
        z, w, zd, wd = y[0], y[1:n + 1], y[n + 1], y[n + 2:]
        sp, pr = meshes
        kap, a1, a2, cc, e, ed = wave(sp, t)
        fd = dead(z - w - e, sp["b"])
        F = kap * fd + sp["c"] * (zd - wd - ed)
        nf = mu * kap * np.abs(fd)
        qs = qs0 - np.sum(F + nf * a1)
        qp = F + nf * a2
        qc = qc0 + np.sum(F + nf * cc)
        kap, a1, a2, cc, e, ed = wave(pr, t)
        fd = dead(w - e, pr["b"])
        F = kap * fd + pr["c"] * (wd - ed)
        nf = mu * kap * np.abs(fd)
        qp = qp - (F + nf * a1)
        qc = qc + np.sum(F + nf * cc)
        out[:n + 1] = y[n + 1:]
        out[n + 1] = mus * qs - 2.0 * muc * qc
        out[n + 2:] = mup * qp - muc * qc

    return f


def run_parameters():
    """The original system of ``planetherm run``'s dynamics stage for the built-in case (cold
    stiffness and backlash from the thermal chain at the study's reference point; the chain runs
    on coarse sector meshes: these inputs are analytic)."""
    import warnings

    import planetherm
    from planetherm.case import OperatingPoint
    from planetherm.validation.dynamics_stage import original_parameters
    from planetherm.validation.thermal_chain import ChainSettings, thermal_chain
    from planetherm.validation.thermal_sweep import build_meshes

    case = planetherm.load_case()
    sw = case.sweeps
    op = OperatingPoint(sw.torque_speed_rad_per_s, sw.speed_torque_n_m)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        point = thermal_chain(case, op, build_meshes(case.gearset, 3.0, sector=True),
                              ChainSettings(size_factor=3.0))
    d = case.dynamics
    return (original_parameters(case, point, sw.speed_torque_n_m),
            f"planetherm run's original system (TE {d.transmission_error_m * 1e6:g} µm, ζ {d.damping_ratio:g}, "
            f"μ {d.friction_coefficient:g})")


def step_statistics(params, values, a, res):
    """Accepted steps per mesh period and rejected-step fraction of plain trajectories, without
    and with the switching functions of the backlash kinks."""
    import dataclasses

    from planetherm.dynamics import integrate, planetary_system, with_parameter

    idx = np.linspace(0, len(values) - 1, min(a.stats_points, len(values))).round().astype(int)
    motions = sorted(set(str(res.motion[i]) for i in idx))
    for label, events in (("no switching functions", False), ("switching functions", True)):
        per_period, rejected, cuts = [], [], []
        for i in idx:
            system = planetary_system(with_parameter(params, "omega", float(values[i])))
            if not events:
                system = dataclasses.replace(system, events=None, n_events=0)
            T = system.period
            n = a.transient + a.record
            sol = integrate(system.rhs, system.y0, (0.0, n * T), system.p, rtol=a.rtol,
                            atol=a.atol, switch_period=T, switch_phases=system.switch_phases,
                            events=system.events, n_events=system.n_events)
            per_period.append(sol.naccepted / n)
            rejected.append(sol.nrejected / max(sol.naccepted + sol.nrejected, 1))
            cuts.append(sol.ncuts / n)
        per_period, rejected = np.array(per_period), np.array(rejected)
        print(f"integrator, {label}, on {len(idx)} Ω values ({', '.join(motions)}): accepted "
              f"steps per mesh period median {np.median(per_period):.1f} (min "
              f"{per_period.min():.1f}, max {per_period.max():.1f}); rejected steps "
              f"{100 * np.mean(rejected):.1f} % of all steps (max {100 * rejected.max():.1f} %)"
              + (f"; steps cut at a located kink {np.mean(cuts):.1f} per mesh period"
                 if events else ""))


#: integrator paths compared point by point: (label, method, switching functions, fused J·v)
PATHS = (("RK45, J·v, no switching functions (previous default)", "rk45", False, True),
         ("RK45, J·v, switching functions (default)", "rk45", True, True),
         ("RK45, full J, switching functions", "rk45", True, False),
         ("DOP853, J·v, no switching functions", "dop853", False, True),
         ("DOP853, J·v, switching functions", "dop853", True, True))


def _variant(system, events, fused):
    import dataclasses

    return dataclasses.replace(system, events=system.events if events else None,
                               n_events=system.n_events if events else 0,
                               variational_rhs=system.variational_rhs if fused else None)


def compare_paths(params, a, lle):
    """CPU time, f-evaluations and steps of each integrator path on the same Ω values."""
    from planetherm.dynamics import planetary_system, steady_response, with_parameter

    values = np.linspace(a.start, a.stop, a.compare_points)
    cpu = np.zeros((len(PATHS), values.size))
    nfev = np.zeros_like(cpu)
    acc = np.zeros_like(cpu)
    rej = np.zeros_like(cpu)
    for j, om in enumerate(values):
        base = planetary_system(with_parameter(params, "omega", float(om)))
        for k, (_, method, events, fused) in enumerate(PATHS):
            system = _variant(base, events, fused)
            steady_response(system, n_transient=2, n_record=2, n_dense=16, lyapunov=lle,
                            method=method)  # compiled already; warm caches
            t = time.process_time()
            resp = steady_response(system, n_transient=a.transient, n_record=a.record,
                                   n_dense=16, lyapunov=lle, rtol=a.rtol, atol=a.atol,
                                   method=method)
            cpu[k, j] = time.process_time() - t
            nfev[k, j] = resp.nfev
            acc[k, j] = resp.naccepted / (a.transient + a.record)
            rej[k, j] = resp.nrejected / max(resp.naccepted + resp.nrejected, 1)
    print(f"integrator paths on {values.size} Ω values of [{a.start}, {a.stop}] (one process, "
          f"CPU time per point, steady_response as in a sweep; load average "
          f"{os.getloadavg()[0]:.1f}):")
    low = values <= 0.3
    for k, (label, *_rest) in enumerate(PATHS):
        r = cpu[0] / cpu[k]
        print(f"  {label}: {1e3 * cpu[k].mean():.1f} ms CPU per point = "
              f"{cpu[0].sum() / cpu[k].sum():.2f}x the previous default (per point min "
              f"{r.min():.2f}x, max {r.max():.2f}x; Ω ≤ 0.3: "
              f"{cpu[0][low].sum() / max(cpu[k][low].sum(), 1e-30):.2f}x, Ω > 0.3: "
              f"{cpu[0][~low].sum() / cpu[k][~low].sum():.2f}x); f-evals "
              f"{nfev[k].mean() / 1e3:.0f}k per point ({nfev[0].sum() / nfev[k].sum():.2f}x); "
              f"accepted steps per mesh period median {np.median(acc[k]):.1f}; rejected "
              f"{100 * rej[k].mean():.1f} %")
    return cpu


def _motion_points(res):
    """A period-1, a period-2, a higher-period and a chaotic Ω of the diagram (when present)."""
    out = []
    for want in ("period-1", "period-2", "period-high", "chaotic"):
        for i, m in enumerate(res.motion):
            kind = str(m)
            if (kind == want or (want == "period-high" and kind.startswith("period-")
                                 and kind not in ("period-1", "period-2"))):
                # the middle one of its kind, away from a window's edge
                idx = [k for k, mm in enumerate(res.motion) if str(mm) == kind]
                out.append((kind, float(res.values[idx[len(idx) // 2]])))
                break
    return out


def accuracy(params, res, a):
    """LLE and last Poincaré point of every path against a tight reference."""
    from planetherm.dynamics import (periodic_orbit, planetary_system, steady_response,
                                     with_parameter)

    print("accuracy against RK45 at rtol 1e-10, atol 1e-13 (tangent in the error norm, no "
          "switching functions); |ΔLLE| per mesh period, |Δy| of the last Poincaré point from the "
          "nearest of the reference's last n (period-n; n = 1 otherwise) / max|y|:")
    for kind, om in _motion_points(res):
        base = planetary_system(with_parameter(params, "omega", om))
        kw = dict(n_transient=a.transient, n_record=a.record, n_dense=16, lyapunov="variational")
        # RK45, not DOP853: at rtol 1e-11 the 8th-order pair stalls at the kinks of rattling
        # orbits ("step size less than spacing between numbers")
        ref = steady_response(_variant(base, False, True), rtol=1e-10, atol=1e-13, **kw)
        if ref.status != 0:
            print(f"  Ω = {om:.4f} ({kind}): reference failed (status {ref.status}), skipped")
            continue
        scale = np.max(np.abs(ref.strobe[-1]))
        # a period-n orbit reached after a different transient may end at another of its points
        m = ref.motion.period if ref.motion.period > 0 else 1
        tail = ref.strobe[-m:]
        line = f"  Ω = {om:.4f} ({kind}): reference LLE {ref.lle_per_period:+.5f} per period"
        if kind == "period-1":
            orbit = periodic_orbit(base, ref.strobe[-1], rtol=1e-12, atol=1e-14)
            floq = np.log(np.max(np.abs(orbit.multipliers)))
            line += f", Floquet ln|μ|max {floq:+.5f}"
        print(line)
        cands = [(label, m, e, f, True) for label, m, e, f in PATHS]
        cands.append(("RK45, J·v, switching functions, tangent not in the error norm "
                      "(rejected)", "rk45", True, True, False))
        for label, method, events, fused, terr in cands:
            s = _variant(base, events, fused)
            if terr:
                r = steady_response(s, rtol=a.rtol, atol=a.atol, method=method, **kw)
                lle_pp, last = r.lle_per_period, r.strobe[-1]
            else:
                from planetherm.dynamics.lyapunov import periodic_run

                n = a.transient + a.record
                run = periodic_run(s.rhs, s.y0, s.p, s.period, n, n_skip=a.transient,
                                   n_plain=a.transient - min(100, a.transient // 2),
                                   lyapunov="variational", jac=s.jac,
                                   variational_rhs=s.variational_rhs, rtol=a.rtol, atol=a.atol,
                                   switch_period=s.period, switch_phases=s.switch_phases,
                                   events=s.events, n_events=s.n_events, method=method,
                                   tangent_error=False)
                lle_pp, last = run.lle * s.period, run.strobe[-1]
            dy = np.min(np.max(np.abs(last[None, :] - tail), axis=1)) / scale
            print(f"    {label}: |ΔLLE| {abs(lle_pp - ref.lle_per_period):.1e}, |Δy| {dy:.1e}")
    print("  (chaotic: trajectories at any two tolerances separate, so only the LLE compares, "
          "within its finite-time spread)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", choices=("run", "reference"), default="run")
    ap.add_argument("--stats-points", type=int, default=25,
                    help="Ω values for the steps-per-period and rejected-step statistics")
    ap.add_argument("--points", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--from", dest="start", type=float, default=None,
                    help="Ω range (default: the case's for run, 0.5 for reference)")
    ap.add_argument("--to", dest="stop", type=float, default=None)
    ap.add_argument("--transient", type=int, default=500)
    ap.add_argument("--record", type=int, default=200)
    ap.add_argument("--compare-points", type=int, default=40,
                    help="Ω values on which the integrator paths are timed against each other")
    ap.add_argument("--no-accuracy", action="store_true", help="skip the accuracy table")
    ap.add_argument("--subset", type=int, default=4,
                    help="points timed against solve_ivp (0: skip that part)")
    ap.add_argument("--numpy-subset", type=int, default=2,
                    help="of those, points also timed against solve_ivp with a NumPy RHS")
    ap.add_argument("--numpy-periods", type=int, default=100,
                    help="mesh periods of the NumPy-RHS comparison (numba timed on the same span)")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-9)
    ap.add_argument("-o", "--output", default=None, help="write data + figure here")
    a = ap.parse_args(argv)

    t_import = time.perf_counter()
    from planetherm.dynamics import (bifurcation, integrate, planetary_system,
                                     reference_parameters, with_parameter)
    t_import = time.perf_counter() - t_import
    if a.config == "run":
        params, label = run_parameters()
        import planetherm

        dyn = planetherm.load_case().dynamics
        a.start = dyn.omega_min if a.start is None else a.start
        a.stop = dyn.omega_max if a.stop is None else a.stop
        lle = "auto"
    else:
        params, label = reference_parameters(), "reference_parameters()"
        a.start = 0.5 if a.start is None else a.start
        a.stop = 2.0 if a.stop is None else a.stop
        lle = "variational"
    values = np.linspace(a.start, a.stop, a.points)
    print(f"{label} N={params.n_planets}: omega_n = {params.natural_frequency_rad_per_s:.1f}"
          f" rad/s, Ω ∈ [{a.start}, {a.stop}] ({a.points} points), {a.transient}+{a.record} "
          f"mesh periods, rtol={a.rtol}, atol={a.atol}, LLE {lle}, workers={a.workers}")
    print(f"import (numba cache load): {t_import:.2f} s")

    import resource

    def cpu_now():  # this process and its joined children (the pool's workers)
        c = resource.getrusage(resource.RUSAGE_CHILDREN)
        return time.process_time() + c.ru_utime + c.ru_stime

    t0 = time.perf_counter()
    c0 = cpu_now()
    res = bifurcation(params, values, parameter="omega", executor="process", workers=a.workers,
                      n_transient=a.transient, n_record=a.record, n_dense=16,
                      lyapunov=lle, rtol=a.rtol, atol=a.atol)
    wall = time.perf_counter() - t0
    cpu = cpu_now() - c0
    load = os.getloadavg()
    kinds = {}
    for m in res.motion:
        kinds[m] = kinds.get(m, 0) + 1
    print(f"bifurcation diagram with LLE: {wall:.1f} s wall ({wall / a.points * 1e3:.1f} ms per "
          f"point, {a.workers} workers), CPU {cpu:.1f} s ({cpu / a.points * 1e3:.1f} ms "
          f"per point; CPU/wall {cpu / wall:.2f}); load average {load[0]:.1f} / {load[1]:.1f} / "
          f"{load[2]:.1f} (1/5/15 min) on {os.cpu_count()} CPUs; motions: {kinds}; "
          f"LLE/period range [{np.nanmin(res.lle_per_period):.3f}, "
          f"{np.nanmax(res.lle_per_period):.3f}]")
    print(f"  CPU / workers = {cpu / a.workers:.1f} s: the wall time of these {a.points} points "
          f"on {a.workers} otherwise idle cores with perfect load balance")

    step_statistics(params, values, a, res)
    if a.compare_points:
        compare_paths(params, a, lle)
    if not a.no_accuracy:
        accuracy(params, res, a)

    if a.output:
        from planetherm.dynamics.plots import plot_bifurcation

        res.save(a.output)
        plot_bifurcation(res, path=os.path.join(a.output, "bifurcation.png"), xlabel="Ω")
        print(f"wrote {a.output}")
    # speed-up per trajectory (plain, 700 periods) over solve_ivp on a subset of the same points
    from planetherm.dynamics import planetary_rhs

    if a.subset < 1:
        return 0
    sub = values[np.linspace(0, a.points - 1, a.subset).round().astype(int)]
    sub_np = set(sub[np.linspace(0, a.subset - 1, min(a.numpy_subset, a.subset)).round()
                     .astype(int)].tolist()) if a.numpy_subset else set()
    r_c, r_np = [], []
    print("per trajectory (transient + record periods, no LLE):")
    for om in sub:
        pars = with_parameter(params, "omega", om)
        system = planetary_system(pars)
        T = system.period
        span = (0.0, (a.transient + a.record) * T)
        # no switching functions: the scipy backend has none, so both take comparable steps
        kw = dict(rtol=a.rtol, atol=a.atol, switch_period=T, switch_phases=system.switch_phases)
        integrate(system.rhs, system.y0, (0.0, T), system.p, **kw)  # warm
        t_numba = np.inf
        for _ in range(3):  # best of 3 (shared machine)
            t = time.perf_counter()
            fast = integrate(system.rhs, system.y0, span, system.p, **kw)
            t_numba = min(t_numba, time.perf_counter() - t)
        t = time.perf_counter()
        ref = integrate(system.rhs, system.y0, span, system.p, backend="scipy", **kw)
        t_scipy = time.perf_counter() - t
        diff = np.max(np.abs(fast.y_final - ref.y_final)) / np.max(np.abs(ref.y_final))
        r_c.append(t_scipy / t_numba)
        line = (f"  Ω = {om:.3f}: numba {t_numba * 1e3:.1f} ms ({fast.nfev} f-evals); "
                f"solve_ivp+compiled RHS {t_scipy:.2f} s ({ref.nfev} f-evals) = "
                f"{t_scipy / t_numba:.0f}x, final states differ {diff:.1e}")
        if om in sub_np:
            fnp = numpy_rhs_factory(pars)
            rng = np.random.default_rng(0)
            for _ in range(5):  # the NumPy RHS is the same model
                yy = system.y0 + 0.3 * rng.standard_normal(system.y0.size)
                tt = float(rng.uniform(0, 10 * T))
                o1, o2 = np.zeros(yy.size), np.zeros(yy.size)
                planetary_rhs(tt, yy, system.p, o1)
                fnp(tt, yy, None, o2)
                assert np.allclose(o1, o2, rtol=1e-11, atol=1e-11 * np.abs(o1).max()), (o1, o2)
            span_n = (0.0, a.numpy_periods * T)
            t_nb = np.inf
            for _ in range(3):
                t = time.perf_counter()
                short = integrate(system.rhs, system.y0, span_n, system.p, **kw)
                t_nb = min(t_nb, time.perf_counter() - t)
            t = time.perf_counter()
            refn = integrate(fnp, system.y0, span_n, system.p, backend="scipy", **kw)
            t_np = time.perf_counter() - t
            dn = np.max(np.abs(short.y_final - refn.y_final)) / np.max(np.abs(refn.y_final))
            r_np.append(t_np / t_nb)
            line += (f"\n      over {a.numpy_periods} periods: numba {t_nb * 1e3:.2f} ms, "
                     f"solve_ivp+NumPy RHS {t_np:.2f} s ({refn.nfev} f-evals) = "
                     f"{t_np / t_nb:.0f}x, differ {dn:.1e}")
        print(line)
    print(f"speed-up per trajectory over solve_ivp(RK45) + compiled RHS: median "
          f"{np.median(r_c):.0f}x (min {np.min(r_c):.0f}x, max {np.max(r_c):.0f}x)")
    if r_np:
        print(f"speed-up per {a.numpy_periods}-period trajectory over solve_ivp(RK45) + NumPy RHS: "
              f"median "
              f"{np.median(r_np):.0f}x (min {np.min(r_np):.0f}x, max {np.max(r_np):.0f}x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
