"""Command-line interface: ``planetherm <command> [CASE] ...``.

Thin: parses arguments, converts edge units (rpm, N·m, mm), calls the library, prints. Every
command takes an optional case file; without one it uses the shipped reference case. Bad
arguments stop with exit status 2 and a message naming them before any work starts
(:mod:`planetherm.cli_args`); messages go to stderr through :mod:`logging` (``-q``/``-v``).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from planetherm.cli_args import (connect_scheduler, float_in, int_in, mesh_output, output_file, output_folder,
                                 png_output, positive_int, size_factor_list, speed_rpm, torque_n_m)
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


def _scheduler(args):
    """The Dask client of ``--scheduler`` (None without), checked before any work; exit 2 if unreachable."""
    if not getattr(args, "scheduler", None):
        return None
    try:
        return connect_scheduler(args.scheduler)
    except ValueError as exc:
        args.parser.error(f"argument --scheduler: {exc}")


def cmd_dynamics(args) -> int:
    from planetherm.dynamics.cli_support import dynamics_command

    case = _case(args)
    client = _scheduler(args)
    try:
        return dynamics_command(args, case=case, scheduler=client)
    finally:
        if client is not None:
            client.close()


def cmd_map(args) -> int:
    from planetherm.dynamics.map_cli import map_command

    return map_command(args)


def cmd_run(args) -> int:
    from planetherm.validation.pipeline import run_pipeline

    case = _case(args)
    client = _scheduler(args)
    try:
        out = run_pipeline(case, Path(args.output), quick=args.quick, scheduler=client,
                           workers=args.workers, case_path=args.case, model=args.model)
    finally:
        if client is not None:
            client.close()
    try:
        summary = json.loads((out.parent / "data" / "run.json").read_text(encoding="utf-8")).get("summary", [])
    except (OSError, ValueError):
        summary = []
    for line in summary:
        print(line)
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
    print(f"report: {run_meshstudy(case, Path(args.output), size_factors=args.size_factors)}")
    return 0


# > 0 and at most 10 (far elements ≤ 5 m); the element-count bound is checked before meshing
SIZE_FACTOR = float_in(0.0, 10.0, lo_open=True)


def cmd_init(args) -> int:
    from planetherm.case_template import case_template

    path = Path(args.file)
    if path.exists() and not args.force:
        args.parser.error(f"argument FILE: {str(path)!r} exists (use --force to overwrite)")
    path.write_text(case_template(), encoding="utf-8")
    print(f"wrote {path} (every key with its reference value; edit, then: planetherm run {path})")
    return 0


def _mesh_file(text: str) -> str:
    return mesh_output(output_file(text))


def _png_file(text: str) -> str:
    return png_output(output_file(text))


class _Formatter(argparse.RawDescriptionHelpFormatter):
    """Help with the default of every option that has one (argparse's %(default)s convention)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if ("%(default)" not in text and action.default not in (None, False, argparse.SUPPRESS)
                and action.option_strings and action.nargs != 0):
            text += " (default: %(default)s)"
        return text


def build_parser() -> argparse.ArgumentParser:
    from planetherm import __version__

    p = argparse.ArgumentParser(prog="planetherm", description=__doc__.splitlines()[0],
                                formatter_class=_Formatter,
                                epilog="Run 'planetherm COMMAND -h' for the options of a command.")
    p.add_argument("--version", action="version", version=f"planetherm {__version__}")
    common = argparse.ArgumentParser(add_help=False)
    noise = common.add_mutually_exclusive_group()
    noise.add_argument("-v", "--verbose", action="store_const", const=1, dest="verbosity", default=0,
                       help="more detail (cache hits, solver choices)")
    noise.add_argument("-q", "--quiet", action="store_const", const=-1, dest="verbosity",
                       help="warnings and errors only, no progress bars")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name, func, help_, case=True):
        sp = sub.add_parser(name, help=help_, description=help_, parents=[common], formatter_class=_Formatter)
        if case:
            sp.add_argument("case", nargs="?", default=None, metavar="CASE",
                            help="case file (TOML); default: the shipped reference case")
        sp.set_defaults(func=func, parser=sp)
        return sp

    sp = add("run", cmd_run, "full pipeline on both operating conditions; writes data, FE fields, figures "
             "and an HTML report")
    sp.add_argument("-o", "--output", default="planetherm-run", type=output_folder, metavar="DIR", help="output folder")
    sp.add_argument("--quick", action="store_true", help="smoke-run profile: coarse meshes, few points")
    sp.add_argument("--model", choices=("plane", "3d"), default="plane",
                    help="FE model of the thermal chain: plane (2.5D) or 3D (meshes extruded over the face width)")
    sp.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="Dask scheduler address, e.g. tcp://host:8786 (default: local processes)")
    sp.add_argument("--workers", type=int_in(1, 1024), default=None,
                    help="local worker processes (default: one per CPU, at most one per point)")
    add("geometry", cmd_geometry, "print radii, contact ratios, line-of-action points, phasing and checks")
    sp = add("mesh", cmd_mesh, "mesh one gear with gmsh and write .msh (4.1) or .vtu")
    sp.add_argument("--gear", choices=("sun", "planet", "ring"), required=True, help="which gear")
    sp.add_argument("--size-factor", type=SIZE_FACTOR, default=1.0, help="scales every element size")
    sp.add_argument("--sector", action="store_true",
                    help="one tooth pitch with the periodic cuts cut_start / cut_end")
    sp.add_argument("-o", "--output", type=_mesh_file, required=True, metavar="FILE", help="FILE.msh or FILE.vtu")
    sp = add("plot-set", cmd_plot_set, "draw the meshed set in mesh position to a PNG")
    sp.add_argument("--size-factor", type=SIZE_FACTOR, default=2.0, help="scales every element size")
    sp.add_argument("-o", "--output", type=_png_file, default="planetary-set.png", metavar="FILE", help="FILE.png")
    sp = add("analytic", cmd_analytic, "profiles along the line of action of both meshes (CSV + figure)")
    sp.add_argument("--speed", type=speed_rpm, default=5000.0, help="sun speed (rpm)")
    sp.add_argument("--torque", type=torque_n_m, default=100.0, help="sun torque (N·m)")
    sp.add_argument("-o", "--output", default="planetherm-analytic", type=output_folder, metavar="DIR",
                    help="output folder")
    sp = add("dynamics", cmd_dynamics, "bifurcation diagram with LLE over a parameter (data + figures); "
             "the model of the case's original system with its [dynamics] section", case=False)
    from planetherm.dynamics.cli_support import add_dynamics_arguments

    add_dynamics_arguments(sp)
    sp = add("sensitivity", cmd_sensitivity, "verdict of every claim under every reading at both ends of each "
             "uncertain input (reduced profile; resumable)")
    sp.add_argument("-o", "--output", default="planetherm-run", type=output_folder, metavar="DIR",
                    help="output folder (a run folder: its report then lists the flips)")
    sp.add_argument("--inputs", default=None, help="comma-separated input names (default: all)")
    sp.add_argument("--workers", type=int_in(1, 1024), default=None,
                    help="local worker processes (default: CPU count)")
    sp = sub.add_parser("map", help="speed × torque operating map: motion type and impact state (data + figure)",
                        description="speed × torque operating map: motion type and impact state (data + figure)",
                        parents=[common], formatter_class=_Formatter)
    from planetherm.dynamics.map_cli import add_map_arguments

    add_map_arguments(sp)
    sp.set_defaults(func=cmd_map, parser=sp)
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
    sp.add_argument("-o", "--output", default="planetherm-compare", type=output_folder, metavar="DIR",
                    help="output folder")
    sp = add("meshstudy", cmd_meshstudy, "mesh-convergence study: observed order, Richardson, GCI")
    sp.add_argument("--size-factors", type=size_factor_list, default="0.354,0.25,0.177", metavar="F1,F2,...",
                    help="comma-separated element-size factors, coarse to fine (default: ending at the run's mesh)")
    sp.add_argument("-o", "--output", default="planetherm-meshstudy", type=output_folder, metavar="DIR",
                    help="output folder")
    sp = add("init", cmd_init, "write a case file template with every key, its unit and reference value",
             case=False)
    sp.add_argument("file", nargs="?", default="case.toml", metavar="FILE", help="the file to write (default: case.toml)")
    sp.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    return p


def main(argv=None) -> int:
    from planetherm.logs import configure

    args = build_parser().parse_args(argv)
    configure(args.verbosity)
    from planetherm.validation.validity import ModelWarnings

    try:
        with ModelWarnings(emit=True):  # each model-validity warning once, through logging
            return args.func(args)
    except InputError as exc:
        print(f"planetherm: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like: stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("planetherm: interrupted (finished stages are cached; run again to resume)", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
