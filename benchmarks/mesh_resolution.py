"""Mesh resolution of the pipeline's FE figures on the sector models: GCI by size factor.

Runs the thermal chain (sector models, the pipeline's default) at the case's operating point and
at the highest speed of its speed sweep on a sequence of size factors, and prints, for every
three consecutive meshes, the grid convergence index of the finest (Celik et al. 2008, F_s =
1.25; planetherm.validation.gci) of each FE figure the report quotes: the gears' temperature
rises above the oil inlet (pitch, maximum, flank mean, bore / rim), the FE tip deformation, the
backlash change and the thermal displacement along both lines of action (largest magnitude),
and the coupled mesh stiffness. Temperatures enter as rises over the oil temperature: a GCI
relative to kelvin would be ~5x smaller for nothing. Where the three values do not converge
monotonically (changes at round-off level, e.g. 1e-6 relative) Celik's observed order does not
exist; the GCI is then Roache's (1998, ch. 5) conservative two-grid form with F_s = 3 and order
p = 1 (P1's lowest, for gradients), 3 |phi1 - phi2| / |phi1| / (r21 - 1), marked "*". Also prints the time of each chain run and
the whole-gear-equivalent node counts, so the default size factor can be chosen as the coarsest
whose finest-grid GCI is below 0.5 % for every figure.

Usage: python benchmarks/mesh_resolution.py [--factors 1,0.707,0.5,0.354,0.25,0.177]
"""
from __future__ import annotations

import argparse
import time
import warnings


def main(argv=None):
    import planetherm
    from planetherm.case import OperatingPoint
    from planetherm.validation.gci import grid_convergence
    from planetherm.validation.meshstudy import report_figures as figures
    from planetherm.validation.meshstudy import representative_size_m
    from planetherm.validation.thermal_chain import ChainSettings, thermal_chain
    from planetherm.validation.thermal_sweep import build_meshes

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--factors", default="1,0.707,0.5,0.354,0.25,0.177")
    args = ap.parse_args(argv)
    factors = sorted((float(f) for f in args.factors.split(",")), reverse=True)
    case = planetherm.load_case()
    gs = case.gearset
    t_oil = case.lubricant.inlet_temperature_k
    ops = {"case point": case.operating_point,
           "top speed": OperatingPoint(max(case.sweeps.speed_rad_per_s), case.sweeps.speed_torque_n_m)}
    copies = {g: gs.teeth(g) for g in ("sun", "planet", "ring")}
    h, vals = [], {k: [] for k in ops}
    print(f"{'size factor':>11} {'sun':>9} {'planet':>9} {'ring':>9} {'mesh s':>7} {'chain s':>8}")
    for f in factors:
        t0 = time.perf_counter()
        meshes = build_meshes(gs, f, sector=True)
        t_mesh = time.perf_counter() - t0
        h.append(representative_size_m(meshes, copies))
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for name, op in ops.items():
                vals[name].append(figures(thermal_chain(case, op, meshes, ChainSettings(size_factor=f)), t_oil))
        t_chain = (time.perf_counter() - t0) / len(ops)
        n = {g: m.nvertices * copies[g] for g, m in meshes.items()}
        print(f"{f:>11.3f} {n['sun']:>9d} {n['planet']:>9d} {n['ring']:>9d} {t_mesh:>7.2f} {t_chain:>8.2f}",
              flush=True)
    for name in ops:
        keys = list(vals[name][0])
        print(f"\nGCI of the finest of three meshes (%), {name}; columns = finest size factor")
        print(f"{'figure':<26}" + "".join(f"{factors[i + 2]:>9.3f}" for i in range(len(factors) - 2)))
        worst = [0.0] * (len(factors) - 2)
        for k in keys:
            row = []
            for i in range(len(factors) - 2):
                gc = grid_convergence(h[i:i + 3][::-1], [vals[name][j][k] for j in range(i, i + 3)][::-1])
                g, mark = gc.gci_fine, " "
                if g is None:
                    p1, p2 = vals[name][i + 2][k], vals[name][i + 1][k]
                    r21 = h[i + 1] / h[i + 2]
                    g, mark = 3.0 * abs(p1 - p2) / abs(p1) / (r21 - 1.0), "*"
                row.append(f"{100 * g:>8.3f}{mark}")
                worst[i] = max(worst[i], g)
            print(f"{k:<26}" + "".join(row))
        print(f"{'worst':<26}" + "".join(f"{100 * w:>9.3f}" for w in worst))


if __name__ == "__main__":
    main()
