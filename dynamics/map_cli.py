"""Argparse-free core of ``planetherm map [CASE] --speeds A:B:N --torques A:B:N -o DIR``.

The original system of a case (its gear set, material, and ``[dynamics]`` damping, static
transmission error and friction; cold backlash and ISO stiffness) mapped over sun speed (rpm)
× sun torque (N·m): ``operating_map.npz/.json``, ``operating_map.png`` and ``.svg``, and
resumable checkpoints in ``DIR/checkpoints``.
"""
from __future__ import annotations

import math
import os

import numpy as np

__all__ = ["parse_grid", "case_parameters", "run_map", "add_map_arguments", "map_command"]


def parse_grid(text, field):
    """``"A:B:N"`` → N values from A to B (N ≥ 1; A = B allowed when N = 1)."""
    from planetherm.errors import InputError

    parts = str(text).split(":")
    try:
        a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
    except (IndexError, ValueError):
        raise InputError(field, text, "A:B:N (start, stop, number of points)") from None
    if len(parts) != 3 or n < 1 or not (a > 0 and b >= a) or (n == 1 and b != a):
        raise InputError(field, text, "A:B:N with 0 < A <= B and N >= 1 (N = 1 only if A = B)")
    return np.linspace(a, b, n)


def case_parameters(case=None):
    """Original-system :class:`PlanetaryParameters` of a case file (None: the reference case)."""
    from planetherm.case import load_case

    from .parameters import planetary_parameters

    c = load_case(case) if case is not None else load_case()
    d = c.dynamics
    te = ((d.transmission_error_m,), (0.0,))
    return planetary_parameters(c.gearset, c.material,
                                sun_torque_n_m=c.operating_point.sun_torque_n_m,
                                damping_ratio=d.damping_ratio,
                                friction_coefficient=d.friction_coefficient,
                                transmission_error_sun_planet=te,
                                transmission_error_planet_ring=te), c


def run_map(output_dir, *, case=None, speeds_rpm=(1000.0, 20000.0, 20),
            torques_n_m=(100.0, 360.0, 14), n_transient=300, n_record=100, workers=None,
            scheduler=None, figures=True, progress=None):
    """Compute, save and draw the operating map of a case's original system; returns it."""
    from .map_plots import plot_operating_map
    from .operating_map import PlanetaryOperatingFactory, operating_map

    params, c = case_parameters(case)
    speeds = np.linspace(*speeds_rpm[:2], int(speeds_rpm[2])) if isinstance(
        speeds_rpm, tuple) else np.asarray(speeds_rpm, float)
    torques = np.linspace(*torques_n_m[:2], int(torques_n_m[2])) if isinstance(
        torques_n_m, tuple) else np.asarray(torques_n_m, float)
    os.makedirs(output_dir, exist_ok=True)
    omap = operating_map(PlanetaryOperatingFactory(params), speeds * math.pi / 30.0, torques,
                         executor="dask" if scheduler else "process", workers=workers,
                         scheduler=scheduler, n_transient=n_transient, n_record=n_record,
                         checkpoint_dir=os.path.join(output_dir, "checkpoints"),
                         progress=progress)
    omap.save(output_dir)
    if figures:
        sw = getattr(c, "sweeps", None)
        tl = getattr(sw, "speed_torque_n_m", 100.0)
        sl = getattr(sw, "torque_speed_rad_per_s", 5000.0 * math.pi / 30.0) * 30.0 / math.pi
        for ext in ("png", "svg"):
            plot_operating_map(omap, os.path.join(output_dir, f"operating_map.{ext}"),
                               torque_line_n_m=tl, speed_line_rpm=sl,
                               title="operating map of the original system")
    return omap


def add_map_arguments(parser):
    """Add the ``map`` sub-command options to an argparse parser (bad numbers are refused by
    argparse, before any work)."""
    from planetherm.cli_args import int_in, output_folder

    parser.add_argument("case", nargs="?", default=None, help="case file (TOML); default: reference case")
    parser.add_argument("--speeds", default="1000:20000:20", help="sun speeds A:B:N (rpm)")
    parser.add_argument("--torques", default="100:360:14", help="sun torques A:B:N (N·m)")
    parser.add_argument("--transient", type=int_in(0, 10**7), default=300,
                        help="transient mesh periods per cell")
    parser.add_argument("--record", type=int_in(1, 10**7), default=100,
                        help="recorded mesh periods per cell")
    parser.add_argument("--workers", type=int_in(1, 1024), default=None,
                        help="local worker processes (default: CPU count)")
    parser.add_argument("--scheduler", default=None, help="Dask scheduler address")
    parser.add_argument("-o", "--output", default="planetherm-map", type=output_folder,
                        help="output folder")
    return parser


def map_command(args):
    """Entry for an argparse namespace made with :func:`add_map_arguments`."""
    s = parse_grid(args.speeds, "--speeds")
    q = parse_grid(args.torques, "--torques")
    omap = run_map(args.output, case=args.case, speeds_rpm=s, torques_n_m=q,
                   n_transient=args.transient, n_record=args.record, workers=args.workers,
                   scheduler=args.scheduler)
    m, i = omap.counts()
    print("motion:", ", ".join(f"{k} {v}" for k, v in m.items() if v))
    print("impacts:", ", ".join(f"{k} {v}" for k, v in i.items() if v))
    print(f"written: {os.path.join(args.output, 'operating_map.png')}")
    return 0
