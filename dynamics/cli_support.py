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
    """PlanetaryParameters of the original (cold) system of a case, as ``planetherm run`` builds it.

    ``case``: a :class:`planetherm.case.Case`, a case-file path, or None for the shipped reference
    case (``core/data/reference.toml``). Mesh stiffness: the cold potential-energy stiffness wave
    of each mesh (:func:`planetherm.analytic.mesh_stiffness_cycle`, Fourier series); half backlash:
    half the cold normal backlash of the design allowances (:func:`planetherm.analytic.backlash_change`);
    damping ratio, first-harmonic static transmission error (both meshes) and friction coefficient
    from the case's ``[dynamics]`` section; sun torque from ``[operating_point]``. ``overrides``
    go to :func:`planetherm.dynamics.planetary_parameters`.
    """
    from planetherm import analytic as an
    from planetherm.case import Case, load_case

    from .parameters import MeshStiffness, planetary_parameters

    c = case if isinstance(case, Case) else load_case(case)
    gs, d = c.gearset, c.dynamics
    mats = an.case_materials(c)
    cold = {g: 0.0 for g in ("sun", "planet", "ring")}
    stiffness, half_backlash = {}, {}
    for mesh in ("sun_planet", "planet_ring"):
        cyc = an.mesh_stiffness_cycle(gs, mesh, mats)
        stiffness[mesh] = MeshStiffness.fourier(float(cyc.mean_n_per_m), np.asarray(cyc.cosine_n_per_m, float),
                                                np.asarray(cyc.sine_n_per_m, float))
        half_backlash[mesh] = float(an.backlash_change(gs, mesh, mats, cold).nominal_m) / 2
    te = ((d.transmission_error_m,), (0.0,))
    kw = dict(sun_torque_n_m=c.operating_point.sun_torque_n_m, damping_ratio=d.damping_ratio,
              friction_coefficient=d.friction_coefficient, transmission_error_sun_planet=te,
              transmission_error_planet_ring=te, half_backlash_m=half_backlash,
              sun_planet_stiffness=stiffness["sun_planet"], planet_ring_stiffness=stiffness["planet_ring"])
    kw.update(overrides)
    return planetary_parameters(gs, c.material, **kw)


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

    parser.add_argument("case", nargs="?", default=None, metavar="CASE",
                        help="case file (TOML); default: the shipped reference case")
    parser.add_argument("--sweep", default="omega",
                        help="parameter to sweep: omega (Ω = ω_m/ω_n), torque (N·m), backlash (m), damping, "
                             "friction, sun_speed_rpm, stiffness_scale, or a field of PlanetaryParameters")
    parser.add_argument("--from", dest="start", type=float_in(), default=0.5, help="first value of the sweep")
    parser.add_argument("--to", dest="stop", type=float_in(), default=2.0, help="last value of the sweep")
    parser.add_argument("--points", type=int_in(1, 100_000), default=101, help="number of sweep values")
    parser.add_argument("--direction", choices=("up", "down"), default="up", help="sweep direction")
    parser.add_argument("--both", action="store_true", help="up and down sweeps")
    parser.add_argument("--transient", type=int_in(0, 10_000_000), default=500,
                        help="transient mesh periods discarded per point")
    parser.add_argument("--record", type=int_in(1, 10_000_000), default=200, help="recorded mesh periods per point")
    parser.add_argument("--workers", type=int_in(1, 1024), default=None,
                        help="local worker processes (default: one per CPU)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="Dask scheduler address, e.g. tcp://host:8786 (default: local processes)")
    parser.add_argument("-o", "--output", default="dynamics_out", type=output_folder, metavar="DIR",
                        help="output folder")
    return parser


def dynamics_command(args, case=None, scheduler=None):
    """Entry for an argparse namespace made with :func:`add_dynamics_arguments`.

    ``case``: the loaded case (default: ``args.case`` or the reference case); ``scheduler``: a
    connected Dask client or an address (default ``args.scheduler``). The swept parameter is
    checked before any work (an unknown name stops with :class:`planetherm.errors.InputError`).
    """
    from .parameters import with_parameter

    params = parameters_for_case(case if case is not None else args.case)
    with_parameter(params, args.sweep, float(args.start))
    run_dynamics(args.output, params=params, sweep=args.sweep, start=args.start, stop=args.stop,
                 points=args.points, direction=args.direction, both=args.both,
                 n_transient=args.transient, n_record=args.record, workers=args.workers,
                 scheduler=scheduler if scheduler is not None else args.scheduler)
    return 0
