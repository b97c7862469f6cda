"""Command-line interface: ``planetherm <command> [CASE] ...``.

Thin: parses arguments, converts edge units (rpm, N·m, mm), calls the library, prints. Every
command takes an optional case file; without one it uses the shipped reference case.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from planetherm.cli_args import float_in, int_in, output_file, output_folder, speed_rpm, torque_n_m
from planetherm.errors import InputError

__all__ = ["main"]


def _case(args):
    from planetherm.case import load_case

    return load_case(args.case)


def cmd_geometry(args) -> int:
    from planetherm.geometry import (MESHES, gear_radii, geometry_checks, mesh_geometry, mesh_phasing,
                                     tooth_thickness)

    case = _case(args)
    gs = case.gearset
    print(case.title)
    print(f"\n{'gear':8s} {'z':>4s} {'x':>6s} {'r_pitch':>9s} {'r_base':>9s} {'r_tip':>9s} {'r_root':>9s} {'s_pitch':>9s}   (mm)")
    for g in ("sun", "planet", "ring"):
        r = gear_radii(gs, g)
        s = float(tooth_thickness(gs, g, r.pitch_m))
        print(f"{g:8s} {gs.teeth(g):4d} {gs.shift(g):6.3f} {r.pitch_m*1e3:9.4f} {r.base_m*1e3:9.4f} "
              f"{r.tip_m*1e3:9.4f} {r.root_m*1e3:9.4f} {s*1e3:9.4f}")
    print(f"\n{'mesh':12s} {'alpha_w':>8s} {'a_w':>9s} {'eps_a':>7s} {'s_A':>8s} {'s_B':>8s} {'s_C':>8s} "
          f"{'s_D':>8s} {'s_E':>8s}   (deg, mm)")
    for m in MESHES:
        mg = mesh_geometry(gs, m)
        import math

        print(f"{m:12s} {math.degrees(mg.operating_pressure_angle_rad):8.4f} {mg.centre_distance_m*1e3:9.4f} "
              f"{mg.contact_ratio:7.4f} " + " ".join(f"{v*1e3:8.4f}" for v in
                                                    (mg.s_a_m, mg.s_b_m, mg.s_c_m, mg.s_d_m, mg.s_e_m)))
    ph = mesh_phasing(gs)
    print("\nmesh phases at t = 0 (fraction of a mesh cycle), planet 1..N:")
    print("  sun-planet  " + " ".join(f"{v:.4f}" for v in ph.sun_planet))
    print("  planet-ring " + " ".join(f"{v:.4f}" for v in ph.planet_ring))
    print(f"  ring-sun gamma_rs = {ph.ring_sun:.4f}")
    print("\nchecks:")
    for c in geometry_checks(gs):
        mark = "pass" if c.passed else ("WARN" if c.severity == "warning" else "FAIL")
        print(f"  [{mark}] {c.name}: {c.detail}")
    return 0


def cmd_mesh(args) -> int:
    from planetherm.geometry.mesh import gear_mesh, mesh_quality
    from planetherm.geometry.mesh_io import write_mesh

    case = _case(args)
    mesh = gear_mesh(case.gearset, args.gear, size_factor=args.size_factor, sector=args.sector)
    write_mesh(mesh, args.output)
    q = mesh_quality(mesh)
    print(f"{args.gear}: {q} -> {args.output}")
    return 0


def cmd_plot_set(args) -> int:
    from planetherm.geometry.plot_set import plot_set

    case = _case(args)
    plot_set(case.gearset, args.output, size_factor=args.size_factor)
    print(f"wrote {args.output}")
    return 0


def cmd_analytic(args) -> int:
    from planetherm.analytic.report import write_analytic_profiles

    case = _case(args)
    out = write_analytic_profiles(case, args.speed, args.torque, args.output)
    for kind, path in out.items():
        if isinstance(path, (str, Path)):
            print(f"{kind}: {path}")
    return 0


def cmd_dynamics(args) -> int:
    from planetherm.dynamics.cli_support import dynamics_command

    return dynamics_command(args)


def cmd_map(args) -> int:
    from planetherm.dynamics.map_cli import map_command

    return map_command(args)


def cmd_run(args) -> int:
    from planetherm.validation.pipeline import run_pipeline

    case = _case(args)
    out = run_pipeline(case, Path(args.output), quick=args.quick, scheduler=args.scheduler,
                       workers=args.workers, case_path=args.case, model=args.model)
    print(f"report: {out}")
    return 0


def cmd_sensitivity(args) -> int:
    from planetherm.validation.sensitivity import INPUTS, verdict_sensitivity

    case = _case(args)
    inputs = None if args.inputs is None else [i.strip() for i in args.inputs.split(",")]
    for name in inputs or ():
        if name not in INPUTS:
            raise InputError("--inputs", name, "names among " + ", ".join(INPUTS))
    out = verdict_sensitivity(case, Path(args.output), inputs=inputs, workers=args.workers)
    for v in out["variants"]:
        flips = "; ".join(f"{c} [{rd}] {a} -> {b}" for rd, c, a, b in v["flips"]) or "no verdict flips"
        print(f"{v['input']} ({v['end']}): {flips}")
    print(f"results: {Path(args.output) / 'sensitivity.json'}")
    return 0


def cmd_compare(args) -> int:
    from planetherm.validation.compare import run_compare

    case = _case(args)
    sf = args.size_factor
    if sf is None:
        from planetherm.validation.pipeline import PROFILES

        sf = PROFILES["default"].size_factor
    out = run_compare(case, Path(args.output), size_factor=sf, full=args.full,
                      size_factor_3d=args.size_factor_3d, layers=args.layers,
                      ring_mounting=args.ring_mounting, with_3d=not args.no_3d)
    print(f"report: {out}")
    return 0


def cmd_meshstudy(args) -> int:
    from planetherm.validation.meshstudy import run_meshstudy

    case = _case(args)
    factors = tuple(float(f) for f in args.size_factors.split(","))
    print(f"report: {run_meshstudy(case, Path(args.output), size_factors=factors)}")
    return 0


# > 0 and at most 10 (far elements ≤ 5 m); the element-count bound is checked before meshing
SIZE_FACTOR = float_in(0.0, 10.0, lo_open=True)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="planetherm", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    def add(name, func, help_):
        sp = sub.add_parser(name, help=help_, description=help_)
        sp.add_argument("case", nargs="?", default=None, help="case file (TOML); default: reference case")
        sp.set_defaults(func=func)
        return sp

    sp = add("run", cmd_run, "full pipeline on both operating conditions; writes data, figures and an HTML report")
    sp.add_argument("-o", "--output", default="planetherm-run", type=output_folder, help="output folder")
    sp.add_argument("--quick", action="store_true", help="smoke-run profile: coarse meshes, few points")
    sp.add_argument("--model", choices=("plane", "3d"), default="plane",
                    help="FE model of the thermal chain: plane (2.5D) or 3D (meshes extruded over the face width)")
    sp.add_argument("--scheduler", default=None, help="Dask scheduler address (default: local processes)")
    sp.add_argument("--workers", type=int_in(1, 1024), default=None,
                    help="local worker processes (default: CPU count)")
    add("geometry", cmd_geometry, "print radii, contact ratios, line-of-action points, phasing and checks")
    sp = add("mesh", cmd_mesh, "mesh one gear with gmsh and write .msh (4.1) or .vtu")
    sp.add_argument("--gear", choices=("sun", "planet", "ring"), required=True)
    sp.add_argument("--size-factor", type=SIZE_FACTOR, default=1.0, help="scales every element size")
    sp.add_argument("--sector", action="store_true",
                    help="one tooth pitch with the periodic cuts cut_start / cut_end")
    sp.add_argument("-o", "--output", required=True, type=output_file, help="FILE.msh or FILE.vtu")
    sp = add("plot-set", cmd_plot_set, "draw the meshed set in mesh position to a PNG")
    sp.add_argument("--size-factor", type=SIZE_FACTOR, default=2.0)
    sp.add_argument("-o", "--output", default="planetary-set.png", type=output_file)
    sp = add("analytic", cmd_analytic, "profiles along the line of action of both meshes (CSV + figure)")
    sp.add_argument("--speed", type=speed_rpm, default=5000.0, help="sun speed (rpm)")
    sp.add_argument("--torque", type=torque_n_m, default=100.0, help="sun torque (N·m)")
    sp.add_argument("-o", "--output", default="planetherm-analytic", type=output_folder)
    sp = sub.add_parser("dynamics", help="bifurcation diagram with LLE over a parameter (data + figures)",
                        description="bifurcation diagram with LLE over a parameter (data + figures)")
    from planetherm.dynamics.cli_support import add_dynamics_arguments

    add_dynamics_arguments(sp)
    sp.set_defaults(func=cmd_dynamics)
    sp = add("sensitivity", cmd_sensitivity, "verdict of every claim under every reading at both ends of each "
             "uncertain input (reduced profile; resumable)")
    sp.add_argument("-o", "--output", default="planetherm-run", type=output_folder,
                    help="output folder (a run folder: its report then lists the flips)")
    sp.add_argument("--inputs", default=None, help="comma-separated input names (default: all)")
    sp.add_argument("--workers", type=int_in(1, 1024), default=None,
                    help="local worker processes (default: CPU count)")
    sp = sub.add_parser("map", help="speed × torque operating map: motion type and impact state (data + figure)",
                        description="speed × torque operating map: motion type and impact state (data + figure)")
    from planetherm.dynamics.map_cli import add_map_arguments

    add_map_arguments(sp)
    sp.set_defaults(func=cmd_map)
    sp = add("compare", cmd_compare, "FE against analytic thermal deformation along the meshing line")
    sp.add_argument("--size-factor", type=SIZE_FACTOR, default=None,
                    help="element-size scale (default: the run's, 0.177; sector models)")
    sp.add_argument("--full", action="store_true",
                    help="also solve the whole gears and show that they agree with the sector models "
                         "(at the default size factor the whole ring has 1.2e6 nodes: minutes)")
    sp.add_argument("--size-factor-3d", type=SIZE_FACTOR, default=None,
                    help="plane mesh size factor of the plane-vs-3D comparison (default: max(size factor, 2))")
    sp.add_argument("--layers", type=int_in(1, 1000), default=6, help="3D layers over the face width")
    sp.add_argument("--ring-mounting", choices=("clamped", "radial"), default="clamped",
                    help="ring outer wall in 3D: all components held (fixed support) or radial only")
    sp.add_argument("--no-3d", action="store_true", help="skip the plane-vs-3D comparison")
    sp.add_argument("-o", "--output", default="planetherm-compare", type=output_folder)
    sp = add("meshstudy", cmd_meshstudy, "mesh-convergence study: observed order, Richardson, GCI")
    sp.add_argument("--size-factors", default="0.354,0.25,0.177",
                    help="comma-separated, coarse to fine (default: ending at the run's mesh)")
    sp.add_argument("-o", "--output", default="planetherm-meshstudy", type=output_folder)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as exc:
        print(f"planetherm: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
