"""Argparse-free core of ``planetherm dynamics [CASE] --sweep NAME --from A --to B --points N -o DIR``.

The integrator wires :func:`dynamics_command` into ``planetherm/cli.py``; :func:`run_dynamics`
takes plain arguments and writes data and figures.
"""
from __future__ import annotations

import json
import os

import numpy as np

__all__ = ["run_dynamics", "dynamics_command", "add_dynamics_arguments", "parameters_for_case"]


def parameters_for_case(case=None, **overrides):
    """PlanetaryParameters of a case file (via planetherm.case.load_case and the geometry
    builder) or, when that is unavailable or ``case`` is None, the built-in reference set."""
    from .parameters import planetary_parameters, reference_parameters

    if case is not None:
        from planetherm.case import load_case

        c = load_case(case)
        material = getattr(c, "material", None) or getattr(c, "sun_material")
        return planetary_parameters(c.gearset, material,
                                    sun_torque_n_m=c.operating_point.sun_torque_n_m, **overrides)
    return reference_parameters(**overrides)


def run_dynamics(output_dir, *, case=None, params=None, sweep="omega", start=0.5, stop=2.0,
                 points=101, direction="up", both=False, n_transient=500, n_record=200,
                 workers=None, scheduler=None, checkpoint=True, figures=True, panel_at=None,
                 component=0):
    """Run a bifurcation sweep and write ``bifurcation_<dir>.npz/.json``, ``bifurcation.png``
    and a response panel ``response.png`` (at ``panel_at``, default mid-range). With ``both``
    the up and down sweeps (:func:`~planetherm.dynamics.updown.up_down_sweep`) also give
    ``updown_hysteresis.json`` and ``updown.png`` and print the hysteresis intervals. Returns
    the result(s) list."""
    from .response import steady_response
    from .sweep import PlanetarySweep, bifurcation

    params = params if params is not None else parameters_for_case(case)
    values = np.linspace(float(start), float(stop), int(points))
    factory = PlanetarySweep(params, sweep)
    for v in values:  # every value is checked before the folder is made or a worker starts
        factory(v)
    os.makedirs(output_dir, exist_ok=True)
    executor = "dask" if scheduler else "process"
    results = []
    ckdir = os.path.join(output_dir, "checkpoints") if checkpoint else None
    updown = None
    if both:
        # each direction one chain with the state carried (chunks would break the
        # continuation that reveals hysteresis); the two directions run in parallel
        from .updown import up_down_sweep

        updown = up_down_sweep(factory, values, executor=executor, scheduler=scheduler,
                               checkpoint_dir=ckdir, n_transient=n_transient,
                               n_record=n_record)
        for res in (updown.up, updown.down):
            res.save(output_dir, stem=f"bifurcation_{res.direction}")
            results.append(res)
        updown.save(output_dir, stem="updown")
        print(updown.table())
    else:
        res = bifurcation(factory, values, direction=direction, executor=executor,
                          workers=workers, scheduler=scheduler, n_transient=n_transient,
                          n_record=n_record, checkpoint_dir=ckdir)
        res.save(output_dir, stem=f"bifurcation_{direction}")
        results.append(res)
    summary = {"sweep": sweep, "from": start, "to": stop, "points": points,
               "natural_frequency_rad_per_s": params.natural_frequency_rad_per_s,
               "reference_length_m": params.reference_length,
               "reference_stiffness_n_per_m": params.reference_stiffness,
               "wall_time_s": [r.wall_time_s for r in results]}
    with open(os.path.join(output_dir, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    if figures:
        from .plots import plot_bifurcation, plot_response_panel

        plot_bifurcation(results[0], component=component, results=results[1:],
                         path=os.path.join(output_dir, "bifurcation.png"))
        if updown is not None:
            from .branch_plots import plot_up_down

            plot_up_down(updown, component=component, path=os.path.join(output_dir, "updown.png"))
        v = 0.5 * (start + stop) if panel_at is None else panel_at
        system = factory(v)
        resp = steady_response(system, n_transient=n_transient, n_record=n_record, n_dense=64)
        plot_response_panel(resp, component=component, labels=list(system.labels),
                            path=os.path.join(output_dir, "response.png"),
                            title=f"{sweep} = {v:g}: {resp.motion.label}")
    return results


def add_dynamics_arguments(parser):
    """Add the ``dynamics`` sub-command options to an argparse parser."""
    from planetherm.cli_args import float_in, int_in, output_folder

    parser.add_argument("case", nargs="?", default=None, help="case TOML (default: reference)")
    parser.add_argument("--sweep", default="omega", help="parameter to sweep (default omega)")
    parser.add_argument("--from", dest="start", type=float_in(), default=0.5)
    parser.add_argument("--to", dest="stop", type=float_in(), default=2.0)
    parser.add_argument("--points", type=int_in(1, 100_000), default=101)
    parser.add_argument("--direction", choices=("up", "down"), default="up")
    parser.add_argument("--both", action="store_true", help="up and down sweeps")
    parser.add_argument("--transient", type=int_in(0, 10_000_000), default=500, help="transient mesh periods")
    parser.add_argument("--record", type=int_in(1, 10_000_000), default=200, help="recorded mesh periods")
    parser.add_argument("--workers", type=int_in(1, 1024), default=None)
    parser.add_argument("--scheduler", default=None, help="dask scheduler address")
    parser.add_argument("-o", "--output", default="dynamics_out", type=output_folder)
    return parser


def dynamics_command(args):
    """Entry for an argparse namespace made with :func:`add_dynamics_arguments`."""
    run_dynamics(args.output, case=args.case, sweep=args.sweep, start=args.start, stop=args.stop,
                 points=args.points, direction=args.direction, both=args.both,
                 n_transient=args.transient, n_record=args.record, workers=args.workers,
                 scheduler=args.scheduler)
    return 0
