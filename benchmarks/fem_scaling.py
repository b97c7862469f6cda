"""Scaling of the plane FE solvers: time and peak memory against mesh size,
direct (SuperLU), MKL PARDISO (optional package pypardiso) and
smoothed-aggregation AMG + CG.

Runs a thermal problem (flank flux, convection, end-face sink) and the
thermoelastic problem on its temperature (outer wall fixed) on the ring-gear
mesh of the built-in case (``planetherm.geometry.gear_mesh``), from about
1e4 nodes up to ``--max-nodes``.  If the geometry package is unavailable it
falls back to an annulus of the same radii and says so.  Each solve runs in
a forked child process so that its peak resident memory (VmHWM above the
RSS at the start) is measured on its own.  Prints a table and the fitted
exponent p of time ~ nodes^p for each solver, and the time ratios of
direct and pardiso against amg at each size.  The targets are checked for
the solver that ``solver="auto"`` picks at that size (pardiso if pypardiso is
installed, amg otherwise).  Mesh generation (gmsh) is timed apart and not
part of the solve times; ``--mesh-cache DIR`` pickles the meshes there and
reuses them on the next run.

The sector path (issue 10) solves the same problems on one tooth pitch with
rotational periodicity (``fem.Periodicity``), the whole-gear answer: it is timed
against whole-gear-equivalent nodes (z x the sector's own nodes), meshing +
thermal + thermoelastic, and its temperature is checked against the whole-gear
solve at the same size (the whole mesh is the rotated sector). Whole-gear
meshing is by rotating and merging the sector; ``--outline-max-nodes`` also
times gmsh on the whole outline (the old path) up to that size, for the ratio.

Usage:  python benchmarks/fem_scaling.py [--max-nodes 1.13e6] [--direct-max-nodes 1e5]
            [--solvers direct,pardiso,amg] [--mesh-cache DIR] [--paths full,sector]
            [--outline-max-nodes 1.5e5]
Targets (issues 3 and 10, 2 cores): ring at 1e6 nodes thermal <= 15 s, thermoelastic
<= 45 s, exponent <= 1.2; whole-ring meshing <= 10 s at 1e6 nodes; ring sector at
1.13e6 whole-gear-equivalent nodes meshing + thermal + thermoelastic <= 2 s.
"""
from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import pickle
import time

import numpy as np


def _rss_kb(field):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field):
                return int(line.split()[1])
    return 0


def _size_factor(target_nodes, state):
    import planetherm
    from planetherm.geometry import gear_mesh

    gs = planetherm.load_case().gearset
    if "n1" not in state:
        state["n1"] = gear_mesh(gs, "ring", size_factor=1.0).nvertices
    # nodes ~ size_factor^-1.925 on this mesh (graded sizes, fixed circle
    # segments), measured 4e4..1e6 nodes; not ^-2
    return gs, float((state["n1"] / target_nodes) ** (1.0 / 1.925))


def _ring_mesh(target_nodes, state, cache_dir=None):
    """Ring mesh with about ``target_nodes`` vertices, and a label."""
    if cache_dir:
        path = os.path.join(cache_dir, f"ring_mesh_{int(round(target_nodes))}.pkl")
        if os.path.exists(path):
            with open(path, "rb") as f:
                mesh, label = pickle.load(f)
            return mesh, label + " [cached]"
        mesh, label = _ring_mesh(target_nodes, state)
        os.makedirs(cache_dir, exist_ok=True)
        with open(path, "wb") as f:
            pickle.dump((mesh, label), f)
        return mesh, label
    try:
        from planetherm.geometry import gear_mesh

        gs, sf = _size_factor(target_nodes, state)
        return gear_mesh(gs, "ring", size_factor=sf), f"ring gear (gear_mesh, size_factor={sf:.3f})"
    except Exception as exc:  # fall back, loudly
        from planetherm.fem.simple_meshes import annulus_mesh

        r_in, r_out = 0.096, 0.110
        n_rad = max(2, int(round(np.sqrt(target_nodes * (r_out - r_in) / (2 * np.pi * 0.103)))))
        label = f"ANNULUS FALLBACK ({type(exc).__name__}: {exc})"
        return annulus_mesh(r_in, r_out, n_rad), label


def _thermal_bcs(mesh):
    from planetherm.fem import Convection, EndFaces, HeatFlux

    names = set(mesh.boundaries)
    bcs = []
    if "drive_flank" in names:
        bcs.append(HeatFlux("drive_flank", 2.0e5))
        for name in ("drive_flank", "coast_flank", "tip", "root"):
            bcs.append(Convection(name, 800.0, 343.15))
        bcs.append(Convection("outer", 200.0, 343.15))
    else:
        bcs = [HeatFlux("inner", 2.0e4), Convection("inner", 800.0, 343.15),
               Convection("outer", 200.0, 343.15)]
    return bcs, EndFaces(0.03, lambda x: 100.0 + 2e4 * (x[0] ** 2 + x[1] ** 2), 343.15)


def _run(kind, mesh, solver, temperature, queue, periodicity=None):
    try:
        try:
            with open("/proc/self/clear_refs", "w") as f:
                f.write("5")  # reset VmHWM to the current RSS
        except OSError:
            pass
        rss0 = _rss_kb("VmRSS")
        from planetherm.fem import ElasticMaterial, solve_heat, solve_thermoelastic

        t0 = time.perf_counter()
        if kind == "thermal":
            bcs, ef = _thermal_bcs(mesh)
            sol = solve_heat(mesh, 46.0, bcs, end_faces=ef, solver=solver, periodicity=periodicity)
            extra = f"imbalance {sol.balance.relative_imbalance:.1e}"
            result = sol.nodal_temperature
        else:
            steel = ElasticMaterial(207e9, 0.3, 11.5e-6, reference_temperature_k=293.15)
            fixed = ("outer",) if "outer" in mesh.boundaries else ()
            sol = solve_thermoelastic(mesh, temperature, steel, fixed=fixed, solver=solver,
                                      periodicity=periodicity)
            extra = f"max|u| {np.abs(sol.dofs).max():.3e} m"
            result = None
        seconds = time.perf_counter() - t0
        peak_mb = (_rss_kb("VmHWM") - rss0) / 1024.0
        queue.put((seconds, peak_mb, sol.solver.iterations, sol.solver.relative_residual,
                   extra, result))
    except Exception as exc:  # report, don't hang the parent
        queue.put(exc)


def measure(kind, mesh, solver, temperature=None, periodicity=None):
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_run, args=(kind, mesh, solver, temperature, q, periodicity))
    p.start()
    out = q.get()
    p.join()
    if isinstance(out, Exception):
        raise out
    return out


def fit_exponent(nodes, seconds):
    n, s = np.asarray(nodes, float), np.asarray(seconds, float)
    if len(n) < 2:
        return float("nan")
    return float(np.polyfit(np.log(n), np.log(s), 1)[0])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--max-nodes", type=float, default=1.13e6)
    ap.add_argument("--min-nodes", type=float, default=1e4)
    ap.add_argument("--direct-max-nodes", type=float, default=1e5,
                    help="skip the direct solver above this size (SuperLU, COLAMD "
                         "ordering; its memory grows fastest)")
    ap.add_argument("--steps", type=int, default=None, help="number of mesh sizes")
    ap.add_argument("--solvers", default="direct,pardiso,amg",
                    help="comma-separated backends to time (pardiso is skipped if "
                         "pypardiso is not installed)")
    ap.add_argument("--mesh-cache", default=None, help="directory to pickle/reuse meshes")
    ap.add_argument("--paths", default="full,sector", help="whole-gear and/or sector path")
    ap.add_argument("--outline-max-nodes", type=float, default=1.5e5,
                    help="also time gmsh on the whole outline (the pre-sector path) up to this size")
    args = ap.parse_args(argv)
    paths = set(args.paths.split(","))
    from planetherm.fem.solvers import pardiso_available

    solvers = [s for s in args.solvers.split(",") if s]
    if "pardiso" in solvers and not pardiso_available():
        print("(pypardiso not installed: pardiso skipped; pip install pypardiso)")
        solvers.remove("pardiso")
    auto = "pardiso" if pardiso_available() else "amg"
    steps = args.steps or max(2, int(np.ceil(np.log10(args.max_nodes / args.min_nodes) * 2)) + 1)
    targets = np.geomspace(args.min_nodes, args.max_nodes, steps)
    state, rows, sector_rows = {}, [], []
    print(f"{'problem':<14}{'solver':<8}{'nodes':>10}{'dofs':>10}{'time s':>9}"
          f"{'peak MB':>9}{'iters':>7}{'resid':>10}  note")
    for target in targets:
        full_T = None
        if "full" not in paths:
            _sector_path(target, state, None, None, sector_rows)
            continue
        t0 = time.perf_counter()
        mesh, label = _ring_mesh(target, state, args.mesh_cache)
        t_mesh = time.perf_counter() - t0
        # skfem's lazily built connectivity (facets, facet-to-element map),
        # built once here so that the forked solves share it; reported apart
        t0 = time.perf_counter()
        mesh.t2f, mesh.f2t  # noqa: B018
        t_topo = time.perf_counter() - t0
        nn = mesh.nvertices
        print(f"-- mesh: {label}: {nn} nodes, {mesh.nelements} triangles, meshing "
              f"{t_mesh:.1f} s (sector rotated and merged), skfem connectivity {t_topo:.1f} s",
              flush=True)
        if nn <= args.outline_max_nodes:
            from planetherm.geometry import gear_mesh

            gs, sf = _size_factor(target, state)
            t0 = time.perf_counter()
            other = gear_mesh(gs, "ring", size_factor=sf, from_sector=False)
            t_outline = time.perf_counter() - t0
            print(f"   gmsh on the whole outline (old path): {other.nvertices} nodes, {t_outline:.1f} s; "
                  f"merged / outline time ratio {t_mesh / t_outline:.3f}", flush=True)
        temperature = None
        for kind, dof_per_node in (("thermal", 1), ("thermoelastic", 2)):
            for solver in solvers:
                if solver == "direct" and nn > args.direct_max_nodes:
                    continue
                try:
                    sec, mb, it, res, extra, result = measure(kind, mesh, solver, temperature)
                except Exception as exc:  # report the failure and go on
                    print(f"{kind:<14}{solver:<8}{nn:>10d}  FAILED: {exc}", flush=True)
                    continue
                if kind == "thermal" and result is not None and temperature is None:
                    temperature = result
                    full_T = (mesh, result)
                rows.append((kind, solver, nn, sec, mb))
                print(f"{kind:<14}{solver:<8}{nn:>10d}{nn * dof_per_node:>10d}{sec:>9.2f}"
                      f"{mb:>9.0f}{'' if it is None else it:>7}{res:>10.1e}  {extra}", flush=True)
        if "sector" in paths:
            _sector_path(target, state, full_T, rows, sector_rows)
    if sector_rows:
        _sector_summary(sector_rows, rows)
    print("\nfitted exponent p (time ~ nodes^p) and time ratios, this run:")
    for kind in ("thermal", "thermoelastic"):
        for solver in solvers:
            sel = [(n, s, m) for k, sv, n, s, m in rows if k == kind and sv == solver]
            if len(sel) >= 2:
                n, s, m = map(np.array, zip(*sel))
                print(f"  {kind:<14}{solver:<7} p = {fit_exponent(n, s):.2f}   "
                      f"nodes {n[0]}..{n[-1]}, time {s[0]:.2f}..{s[-1]:.2f} s, "
                      f"peak {m[0]:.0f}..{m[-1]:.0f} MB")
        both = {}
        for k, sv, n, s, m in rows:
            if k == kind:
                both.setdefault(n, {})[sv] = s
        for other in ("direct", "pardiso"):
            ratios = [(n, d[other] / d["amg"]) for n, d in sorted(both.items())
                      if other in d and "amg" in d]
            if ratios:
                print(f"  {kind:<14}{other}/amg time ratio: " +
                      ", ".join(f"{n}: {r:.2f}" for n, r in ratios))
    print(f'solver="auto" above the direct threshold here: {auto}')
    big = [r for r in rows if r[1] == auto and r[2] >= 0.9e6]
    for kind, target in (("thermal", 15.0), ("thermoelastic", 45.0)):
        for r in big:
            if r[0] == kind:
                print(f"target {kind} ({auto}) at {r[2]} nodes: {r[3]:.1f} s (target <= {target} s) "
                      f"{'OK' if r[3] <= target else 'MISSED'}")


def _sector_path(target, state, full_T, rows, out):
    """One tooth pitch with rotational periodicity: meshing, thermal, thermoelastic (auto solver)."""
    from planetherm.fem import ElasticMaterial, Periodicity, solve_heat, solve_thermoelastic
    from planetherm.geometry import gear_mesh

    gs, sf = _size_factor(target, state)
    z = gs.teeth("ring")
    t0 = time.perf_counter()
    sector = gear_mesh(gs, "ring", size_factor=sf, sector=True)
    t_mesh = time.perf_counter() - t0
    per = Periodicity(2 * np.pi / z, "cut_start", "cut_end")
    bcs, ef = _thermal_bcs(sector)
    t0 = time.perf_counter()
    heat = solve_heat(sector, 46.0, bcs, end_faces=ef, periodicity=per)
    t_heat = time.perf_counter() - t0
    steel = ElasticMaterial(207e9, 0.3, 11.5e-6, reference_temperature_k=293.15)
    t0 = time.perf_counter()
    el = solve_thermoelastic(sector, heat, steel, fixed=("outer",), periodicity=per)
    t_el = time.perf_counter() - t0
    n_cut = np.unique(sector.facets[:, sector.boundaries["cut_start"]]).size
    n_eq = z * (sector.nvertices - n_cut)
    check = ""
    if full_T is not None and full_T[0].nvertices == n_eq:
        mesh, T = full_T
        diff = np.abs(heat.temperature(mesh.p) - T).max() / np.abs(T - 343.15).max()
        check = f"max |T_sector - T_full| / max rise = {diff:.1e}"
    total = t_mesh + t_heat + t_el
    out.append((n_eq, t_mesh, t_heat, t_el, total))
    print(f"sector        {heat.solver.method + '/' + el.solver.method:<8}{n_eq:>10d}{'':>10}{total:>9.2f}"
          f"   (mesh {t_mesh:.2f} + thermal {t_heat:.2f} + thermoelastic {t_el:.2f} s; "
          f"{sector.nvertices} sector nodes; imbalance {heat.balance.relative_imbalance:.1e}) {check}",
          flush=True)


def _sector_summary(sector_rows, rows):
    print("\nsector path (time against whole-gear-equivalent nodes), this run:")
    n, tm, th, te, tot = map(np.array, zip(*sector_rows))
    print(f"  total p = {fit_exponent(n, tot):.2f}, nodes {n[0]}..{n[-1]}, total {tot[0]:.2f}..{tot[-1]:.2f} s")
    for nn, total in zip(n, tot):
        full = {k: s for k, sv, m, s, _ in (rows or []) if m == nn and sv == "amg"}
        if len(full) == 2:
            print(f"  {nn} nodes: whole-gear solves (amg) {full['thermal'] + full['thermoelastic']:.1f} s "
                  f"/ sector meshing + solves {total:.2f} s = {(full['thermal'] + full['thermoelastic']) / total:.0f}x")
    if n[-1] >= 1.1e6:
        print(f"target sector at {n[-1]} whole-gear-equivalent nodes: meshing + thermal + thermoelastic "
              f"{tot[-1]:.2f} s (target <= 2 s) {'OK' if tot[-1] <= 2.0 else 'MISSED'}")


if __name__ == "__main__":
    main()
