"""Benchmark: continuation of one periodic-orbit branch over the reference Ω range, and a
speed × torque operating map, of the original system of the reference case.

1. **Branch**: pseudo-arclength continuation of the period-1 orbit from Ω = omega_min to
   omega_max (case ``[dynamics]``), with fold/period-doubling/Neimark–Sacker detection and
   branch switching to the doubled orbits. Baseline measured in this run: a brute-force
   bifurcation sweep (one chain, state carried, 500 transient + 200 recorded periods, LLE) over
   the same range with ``--omega-points`` values — what a user had before.
2. **Map**: ``--speeds`` × ``--torques`` cells (1000–20000 rpm, 100–360 N·m; 300 transient + 100
   recorded mesh periods per cell, LLE, impact states) on ``--workers`` processes. Baseline
   measured in this run: the same cells' mean serial cost, from one torque row run serially,
   times the number of cells — the ratio is the parallel speed-up.

Wall and CPU times are printed (on a shared machine wall time includes descheduled time).

    python benchmarks/continuation.py [--omega-points 200] [--speeds 60] [--torques 40] [--workers 2]
"""
import argparse
import math
import os
import tempfile
import time

import numpy as np


def _times(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


_T0 = time.perf_counter()


def _progress(k, n, value, step, iterations):
    if n % 100 == 0 or n == 2:
        print(f"   ... {time.perf_counter() - _T0:7.1f} s  P{k} branch, {n} orbits, Omega = {value:.4f}",
              flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--omega-points", type=int, default=200)
    ap.add_argument("--speeds", type=int, default=60)
    ap.add_argument("--torques", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--max-points", type=int, default=5000, help="orbits per branch at most")
    ap.add_argument("--skip-branch", action="store_true")
    ap.add_argument("--figure", default=None, help="PNG of the branch over the brute-force diagram")
    ap.add_argument("--skip-map", action="store_true")
    args = ap.parse_args()

    from planetherm.dynamics import PlanetarySweep, bifurcation
    from planetherm.dynamics.continuation import continue_orbits
    from planetherm.dynamics.map_cli import case_parameters
    from planetherm.dynamics.operating_map import PlanetaryOperatingFactory, operating_map

    params, case = case_parameters(None)
    lo, hi = case.dynamics.omega_min, case.dynamics.omega_max
    if not args.skip_branch:
        fac = PlanetarySweep(params, "omega")
        # benchmark tolerances: integration rtol 1e-9 (the default 1e-10 costs ~1.5x more)
        br, wall, cpu = _times(lambda: continue_orbits(
            fac, lo, fac(lo).y0, stop=(lo, hi), n_settle=300, max_points=args.max_points,
            rtol=1e-9, atol=1e-11, newton_tol=1e-8, progress=_progress))
        allb = br.all_branches()
        print(f"branch: {sum(b.values.size for b in allb)} orbits on {len(allb)} branch(es) "
              f"over Omega {lo:g}..{hi:g}: wall {wall:.1f} s, CPU {cpu:.1f} s; stop: "
              f"{br.stop_reason}")
        for b in allb:
            for sp in b.special:
                print(f"   P{sp.period_multiple} {sp.kind:16s} Omega = {sp.value:.5f}  "
                      f"mu = {sp.critical:.6f}")
        values = np.linspace(lo, hi, args.omega_points)
        brute, bwall, bcpu = _times(lambda: bifurcation(fac, values, executor="serial",
                                                        chunks=1))
        print(f"baseline brute-force sweep, {values.size} points (1 chain): wall {bwall:.1f} s, "
              f"CPU {bcpu:.1f} s;  continuation / brute force = {wall / bwall:.3f} (wall), "
              f"{cpu / bcpu:.3f} (CPU)")
        if args.figure:
            from planetherm.dynamics.branch_plots import plot_branches

            plot_branches(br, brute, component=0, path=args.figure, xlabel="Omega",
                          ylabel="z (sun-carrier LOA coordinate / b_c) at t = kT")
            print(f"figure: {args.figure}")

    if not args.skip_map:
        speeds = np.linspace(1000.0, 20000.0, args.speeds) * math.pi / 30.0
        torques = np.linspace(100.0, 360.0, args.torques)
        fac = PlanetaryOperatingFactory(params)
        with tempfile.TemporaryDirectory() as tmp:
            row, rwall, _ = _times(lambda: operating_map(fac, speeds, torques[:1],
                                                         executor="serial"))
            per_cell = rwall / speeds.size
            import resource

            child0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            omap, wall, _ = _times(lambda: operating_map(
                fac, speeds, torques, executor="process", workers=args.workers,
                checkpoint_dir=os.path.join(tmp, "ck")))
            child1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (child1.ru_utime + child1.ru_stime) - (child0.ru_utime + child0.ru_stime)
        m, i = omap.counts()
        print(f"map {args.speeds} x {args.torques} on {args.workers} processes: wall "
              f"{wall:.1f} s ({wall / omap.motion.size * 1e3:.0f} ms per cell), worker CPU "
              f"{cpu:.1f} s; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
        print(f"baseline serial row: {per_cell * 1e3:.0f} ms per cell -> serial estimate "
              f"{per_cell * omap.motion.size:.1f} s; speed-up {per_cell * omap.motion.size / wall:.2f}")
        print("motion:", m, "\nimpacts:", i)


if __name__ == "__main__":
    main()
