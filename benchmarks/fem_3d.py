"""Cost of the 3D gear models against the plane ones, per gear, at the reference point.

For each gear of the built-in case: the plane gmsh mesh (``--size-factor``, default 2, the
plane-vs-3D default of ``planetherm compare``) and its extrusion over the face width
(``--layers``, default 6), then one heat solve (the chain's boundary data at 5000 rpm /
100 N·m, oil-inlet fluxes) and one thermoelastic solve on it (ring outer wall clamped), plane
and 3D. Prints the solve times, their 3D/plane ratios (the baseline is the plane solve of the
same gear in the same run, so machine load largely cancels), CPU time (process time, which is
less affected by other users of the machine than wall time) and unknowns.

``--sector``: one tooth pitch per gear with rotational periodicity, plane and 3D (what the run
report's plane-vs-3D statement solves, at ``--size-factor 1 --layers 8``).

Usage:  python benchmarks/fem_3d.py [--size-factor 2] [--layers 6] [--sector]
"""
from __future__ import annotations

import argparse
import math
import time


def _timed(f):
    w, c = time.perf_counter(), time.process_time()
    out = f()
    return out, time.perf_counter() - w, time.process_time() - c


def main(argv=None):
    import planetherm
    from planetherm import analytic as an
    from planetherm import fem
    from planetherm.validation.model3d import Extruded3D
    from planetherm.validation.thermal_chain import _heat_problem
    from planetherm.validation.thermal_sweep import build_meshes

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size-factor", type=float, default=2.0)
    ap.add_argument("--layers", type=int, default=6)
    ap.add_argument("--sector", action="store_true", help="one tooth pitch per gear (cyclic symmetry)")
    args = ap.parse_args(argv)
    case = planetherm.load_case()
    gs, op = case.gearset, case.operating_point
    mats = an.case_materials(case)
    fluxes = an.flank_heat_fluxes(gs, mats, case.lubricant, op.sun_speed_rad_per_s, op.sun_torque_n_m,
                                  n_per_segment=200)
    meshes = build_meshes(gs, args.size_factor, sector=args.sector)
    model = Extruded3D(gs.face_width_m, args.layers)
    t_oil = case.lubricant.inlet_temperature_k
    print(f"size factor {args.size_factor:g}, {args.layers} layers{', sectors' if args.sector else ''}; "
          "times in s (wall / CPU)")
    print(f"{'gear':7s} {'nodes 2D':>9s} {'nodes 3D':>9s} {'heat 2D':>12s} {'heat 3D':>12s} {'ratio':>6s} "
          f"{'elastic 2D':>12s} {'elastic 3D':>12s} {'ratio':>6s}")
    for g in ("sun", "planet", "ring"):
        m = meshes[g]
        bcs, end = _heat_problem(case, g, m, fluxes, op.sun_speed_rad_per_s, t_oil)
        k = mats[g].conductivity_w_per_m_k
        fixed = ("outer",) if g == "ring" else ()
        per = {"periodicity": fem.Periodicity(2 * math.pi / gs.teeth(g), "cut_start", "cut_end")} if args.sector else {}
        _, tm, _ = _timed(lambda: model.mesh(m, per.get("periodicity")))
        h2, w2, c2 = _timed(lambda: fem.solve_heat(m, k, bcs, end_faces=end, **per))
        h3, w3, c3 = _timed(lambda: model.solve_heat(m, k, bcs, end_faces=end, **per))
        e2, we2, ce2 = _timed(lambda: fem.solve_thermoelastic(m, h2, mats[g], fixed=fixed, plane="stress", **per))
        e3, we3, ce3 = _timed(lambda: model.solve_thermoelastic(m, h3, mats[g], fixed=fixed, **per))
        assert h3.solution.balance.relative_imbalance <= 1e-9
        print(f"{g:7s} {m.p.shape[1]:9d} {model.mesh(m).p.shape[1]:9d} {w2:5.2f}/{c2:5.2f} {w3:6.2f}/{c3:5.2f} "
              f"{w3 / w2:6.1f} {we2:5.2f}/{ce2:5.2f} {we3:6.2f}/{ce3:5.2f} {we3 / we2:6.1f}   "
              f"(extrusion {tm:.2f} s, 3D unknowns {h3.solution.basis.N} / {e3.solution.basis.N})")
        del h2, h3, e2, e3
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
