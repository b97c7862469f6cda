"""Labelled run data: thermal sweeps and bifurcation diagrams as xarray Datasets in netCDF.

The files of a run's ``data/`` folder (docs/outputs.md lists every variable) open with plain
xarray and h5netcdf, without planetherm: ``xarray.open_dataset(path, engine="h5netcdf")``.
Every variable and coordinate carries a ``units`` attribute (UDUNITS spelling, "1" for
dimensionless) and a ``long_name``.

* :func:`sweep_dataset` — a :class:`~planetherm.validation.thermal_sweep.ThermalSweep` over the
  dimension ``point`` (coordinates sun speed in rad/s and rpm, sun torque in N·m). Arrays of a
  chain result run along named dimensions with their own coordinates: ``radius_<gear>`` (radius
  bins of the temperature profile), ``drive_flank_radius_<gear>``/``coast_flank_radius_<gear>``
  (flank temperature samples), ``flank_radius_<gear>_<flank>`` (loaded-flank deformation
  samples), ``s_<mesh>`` (position along the line of action), ``stiffness_phase_<mesh>`` and
  ``te_phase_<mesh>`` (mesh-cycle phase), ``stiffness_harmonic`` and ``te_harmonic`` (Fourier
  order). Variables are named ``<gear>_<field>``, ``<gear>_<flank>_<field>``, ``<mesh>_<field>``
  after the fields of :mod:`planetherm.validation.chain_result`, whose units they take.
* :func:`bifurcation_dataset` — one bifurcation diagram over its sweep parameter (``omega`` Ω,
  or ``torque`` in N·m) with the dimensionless results (Poincaré points, LLE, period, motion,
  impact states and time fractions) and the scales that make them physical (docs/model.md §9):
  b_c (m), ω_n = √(k̄/m_e) (rad/s), k̄ (N/m), m_e (kg), the force scale k̄ b_c (N), and per
  sweep value the sun speed (rad/s) and each mesh's half backlash (m and in units of b_c).
* :func:`operating_map_dataset` — a speed × torque operating map (dimensions ``torque`` in N·m and
  ``speed`` in rad/s, with Ω and rpm beside the speed) with the same scales.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from planetherm.validation.atomic import write_atomic
from planetherm.validation.chain_result import (ChainResult, GearResult, LoadedFlank, MeshResult,
                                                ReferenceState)

__all__ = ["sweep_dataset", "bifurcation_dataset", "operating_map_dataset", "write_netcdf", "ENGINE"]

ENGINE = "h5netcdf"
_RPM_PER_RAD_S = 60.0 / (2.0 * np.pi)
# axis of a result array -> (dimension name template, field holding its coordinate or None)
_AXES = {
    GearResult: {"radius": ("radius_{g}", "profile_radius_m"),
                 "drive_sample": ("drive_flank_radius_{g}", "drive_flank_radius_m"),
                 "coast_sample": ("coast_flank_radius_{g}", "coast_flank_radius_m")},
    LoadedFlank: {"flank": ("flank_radius_{g}_{f}", "radius_m")},
    MeshResult: {"loa": ("s_{m}", "position_m"), "te_phase": ("te_phase_{m}", "te_phase"),
                 "stiffness_phase": ("stiffness_phase_{m}", None),
                 "stiffness_harmonic": ("stiffness_harmonic", None), "te_harmonic": ("te_harmonic", None)},
}
_COORD_DOC = {"stiffness_phase": ("1", "mesh-cycle phase of the stiffness samples"),
              "stiffness_harmonic": ("1", "Fourier order of the stiffness series"),
              "te_harmonic": ("1", "Fourier order of the thermal TE series")}


def _attrs(spec) -> dict:
    return {"units": spec.metadata["units"], "long_name": spec.metadata["doc"]}


def _quantities(cls):
    return [f for f in dataclasses.fields(cls) if "units" in f.metadata]


def _parts(point: ChainResult):
    """(prefix, names for the dimension templates, object) of every typed part of a chain result."""
    yield "", {}, point
    yield "", {}, point.reference
    for g, gr in point.gears.items():
        yield f"{g}_", {"g": g}, gr
        for name, fl in gr.loaded_flanks.items():
            yield f"{g}_{name}_", {"g": g, "f": name}, fl
    for m, mr in point.meshes.items():
        yield f"{m}_", {"m": m}, mr


def sweep_dataset(sweep, fixed: float, title: str = ""):
    """The :class:`ThermalSweep` ``sweep`` as an :class:`xarray.Dataset` (module notes).

    ``fixed``: the operating variable the sweep holds, the sun torque (N·m) of a speed sweep or
    the sun speed (rad/s) of a torque sweep.
    """
    import xarray as xr

    points = sweep.points
    n = len(points)
    x = np.asarray(sweep.x, float)
    speed, torque = (x, np.full(n, float(fixed))) if sweep.variable == "speed" else (np.full(n, float(fixed)), x)
    coords = {"sun_speed_rad_per_s": ("point", speed, {"units": "rad/s", "long_name": "sun speed"}),
              "sun_speed_rpm": ("point", speed * _RPM_PER_RAD_S, {"units": "rpm", "long_name": "sun speed"}),
              "sun_torque_n_m": ("point", torque, {"units": "N m", "long_name": "sun torque"})}
    data = {}
    for prefix, names, obj in _parts(points[0]):
        cls = type(obj)
        axes = _AXES.get(cls, {})
        others = [_same_part(p, prefix, names, cls) for p in points]
        coord_fields = {field for _, field in axes.values() if field}
        for spec in _quantities(cls):
            values = [getattr(o, spec.name) for o in others]
            if all(v is None for v in values):
                continue
            axis = spec.metadata["axis"]
            var = prefix + spec.name
            if axis is None:
                data[var] = ("point", np.array([np.nan if v is None else v for v in values], dtype=float),
                             _attrs(spec))
                continue
            dim = axes[axis][0].format(**names)
            shapes = {np.shape(v) for v in values}
            if len(shapes) > 1:
                from planetherm.errors import InputError

                raise InputError(f"sweep points' {var}", sorted(shapes), "one shape at every point (one FE mesh "
                                 "and the same settings for all points of a sweep)")
            rows = np.vstack([np.asarray(v, float) for v in values])
            if spec.name in coord_fields:
                if np.all(rows == rows[0]):  # the same mesh at every point: a dimension coordinate
                    coords[dim] = (dim, rows[0], _attrs(spec))
                    continue
                var = f"{dim}_values"  # samples that moved (another mesh): keep them per point
            data[var] = (("point", dim), rows, _attrs(spec))
            if dim not in coords and axes[axis][1] is None:
                units, doc = _COORD_DOC[axis]
                k = rows.shape[1]
                values_c = np.linspace(0.0, 1.0, k, endpoint=False) if axis == "stiffness_phase" else np.arange(1, k + 1)
                coords[dim] = (dim, values_c, {"units": units, "long_name": doc})
    ds = xr.Dataset({k: xr.Variable(*v) for k, v in data.items()},
                    coords={k: xr.Variable(*v) for k, v in coords.items()})
    ds.attrs.update(title=title or f"planetherm thermal chain over {sweep.variable}",
                    sweep_variable=sweep.variable, conventions="units: UDUNITS; variables <gear>_<field>, "
                    "<gear>_<flank>_<field>, <mesh>_<field> (planetherm.validation.chain_result)")
    return ds


def _same_part(point, prefix, names, cls):
    if cls is ChainResult:
        return point
    if cls is ReferenceState:
        return point.reference
    if cls is GearResult:
        return point.gears[names["g"]]
    if cls is LoadedFlank:
        return point.gears[names["g"]].loaded_flanks[names["f"]]
    return point.meshes[names["m"]]


def _system_parameters(factory, value):
    """Physical parameters of the system ``factory`` builds at ``value`` (original or thermal)."""
    from planetherm.dynamics import with_parameter

    if hasattr(factory, "parameters"):  # the thermal systems of validation.dynamics_stage
        return factory.parameters(value)
    return with_parameter(factory.params, factory.name, float(value))  # dynamics.PlanetarySweep


def bifurcation_dataset(result, factory, name: str, title: str = ""):
    """One bifurcation diagram (:class:`planetherm.dynamics.BifurcationResult`) with its scales.

    ``factory`` builds the diagram's systems (a :class:`planetherm.dynamics.PlanetarySweep` or a
    thermal factory with ``base`` and ``parameters(value)``; its parameters fix b_c, k̄, m_e,
    ω_n, shared by every system of a run); ``name`` is the diagram's ``<sweep>_<system>`` name.
    """
    import xarray as xr

    from planetherm.dynamics.analysis import IMPACT_STATES

    base = getattr(factory, "base", None) or factory.params
    b_c, k_bar = float(base.reference_length), float(base.reference_stiffness)
    m_e, w_n = float(base.equivalent_mass_kg), float(base.natural_frequency_rad_per_s)
    values = np.asarray(result.values, float)
    dim = result.parameter
    param_attrs = ({"units": "1", "long_name": "dimensionless mesh frequency Omega = omega_m/omega_n"}
                   if dim == "omega" else {"units": "N m", "long_name": "sun torque"})
    params = [_system_parameters(factory, v) for v in values]
    meshes = ("sun_planet", "planet_ring")
    half = np.array([[getattr(p, m).backlash_per_planet(p.n_planets)[0] for m in meshes]
                     for p in params], float).reshape(len(values), 2)
    speed = np.array([p.sun_speed_from_omega() for p in params], float)
    strobe = np.asarray(result.strobe, float)
    labels = list(result.labels) or [f"y{i}" for i in range(strobe.shape[-1] if strobe.ndim == 3 else 0)]
    if strobe.ndim != 3:  # an empty sweep (an Ω range cut to nothing): no recorded points
        strobe = strobe.reshape(len(values), 0, len(labels))
    one = {"units": "1"}
    data = {
        "strobe": (("value", "record", "state"), strobe,
                   {**one, "long_name": "Poincare (stroboscopic) points of the dimensionless state: displacements "
                    "in units of b_c, velocities in units of b_c omega_n"}),
        "lle": ("value", np.asarray(result.lle, float), {**one, "long_name": "largest Lyapunov exponent per "
                                                         "dimensionless time unit tau = omega_n t"}),
        "lle_per_period": ("value", np.asarray(result.lle_per_period, float),
                           {**one, "long_name": "largest Lyapunov exponent per mesh period"}),
        "lle_per_s": ("value", np.asarray(result.lle, float) * w_n,
                      {"units": "1/s", "long_name": "largest Lyapunov exponent per second (lle omega_n)"}),
        "period": ("value", np.asarray(result.period, np.int64),
                   {**one, "long_name": "period in mesh periods (0: not periodic)"}),
        "motion": ("value", np.asarray(result.motion, dtype=str), {**one, "long_name": "motion class"}),
        "impact_code": (("value", "mesh"), np.asarray(result.impact_code, np.int64),
                        {**one, "long_name": "impact state of the worst planet (index into impact_state)",
                         "flag_values": np.arange(len(IMPACT_STATES)), "flag_meanings": " ".join(
                             s.replace("-", "_") for s in IMPACT_STATES)}),
        "fractions": (("value", "mesh", "contact_state"), np.asarray(result.fractions, float),
                      {**one, "long_name": "time fractions in contact, separated and in back contact, planet mean"}),
        "sun_speed_rad_per_s": ("value", speed, {"units": "rad/s", "long_name": "sun speed of the system"}),
        "half_backlash_m": (("value", "mesh"), half, {"units": "m", "long_name": "half backlash b of the system "
                                                      "(planet 1)"}),
        "half_backlash_dimensionless": (("value", "mesh"), half / b_c,
                                        {**one, "long_name": "half backlash in units of b_c"}),
        **_scales(base),
    }
    coords = {"value": ("value", values, param_attrs),
              "mesh": ("mesh", np.array(meshes), {**one, "long_name": "mesh"}),
              "state": ("state", np.array(labels, dtype=str), {**one, "long_name": "state component"}),
              "contact_state": ("contact_state", np.array(["contact", "separation", "back_contact"]),
                                {**one, "long_name": "contact state of the time fractions"}),
              "impact_state": ("impact_state", np.array(IMPACT_STATES, dtype=str),
                               {**one, "long_name": "impact state names of impact_code"})}
    ds = xr.Dataset({k: xr.Variable(*v) for k, v in data.items()},
                    coords={k: xr.Variable(*v) for k, v in coords.items()})
    ds = ds.rename({"value": dim})
    ds.attrs.update(title=title or name, system=name, sweep_parameter=dim, direction=result.direction,
                    complete=int(bool(result.complete)), characteristic_length_m=b_c,
                    natural_frequency_rad_per_s=w_n, reference_stiffness_n_per_m=k_bar, equivalent_mass_kg=m_e,
                    time_scale="tau = omega_n t", conventions="units: UDUNITS; docs/model.md section 9")
    return ds


def _scales(base) -> dict:
    """The dynamics scales of docs/model.md §9 as scalar variables (SI)."""
    b_c, k_bar = float(base.reference_length), float(base.reference_stiffness)
    return {"characteristic_length_m": ((), b_c, {"units": "m", "long_name": "characteristic length b_c"}),
            "natural_frequency_rad_per_s": ((), float(base.natural_frequency_rad_per_s),
                                            {"units": "rad/s", "long_name": "omega_n = sqrt(k_bar/m_e)"}),
            "reference_stiffness_n_per_m": ((), k_bar, {"units": "N/m", "long_name": "k_bar, reference mesh stiffness"}),
            "equivalent_mass_kg": ((), float(base.equivalent_mass_kg),
                                   {"units": "kg", "long_name": "m_e = m_s m_p/(m_s + m_p)"}),
            "force_scale_n": ((), k_bar * b_c, {"units": "N", "long_name": "force scale k_bar b_c"})}


def operating_map_dataset(omap, base, name: str, title: str = ""):
    """A speed × torque operating map (:class:`planetherm.dynamics.operating_map.OperatingMap`) with
    the scales of the original parameters ``base`` (shared by every system of a run)."""
    import xarray as xr

    from planetherm.dynamics.analysis import IMPACT_STATES
    from planetherm.dynamics.operating_map import MOTION_TYPES

    one = {"units": "1"}
    code = np.asarray(omap.motion, np.int64)
    labels = np.where(code >= 0, np.asarray(MOTION_TYPES)[np.clip(code, 0, None)], "missing")
    data = {
        "motion_code": (("torque", "speed"), code, {**one, "long_name": "motion class (-1: missing)",
                                                    "flag_values": np.arange(len(MOTION_TYPES)),
                                                    "flag_meanings": " ".join(MOTION_TYPES)}),
        "motion": (("torque", "speed"), labels.astype(str), {**one, "long_name": "motion class"}),
        "period": (("torque", "speed"), np.asarray(omap.period, np.int64),
                   {**one, "long_name": "period in mesh periods (0: not periodic)"}),
        "lle_per_period": (("torque", "speed"), np.asarray(omap.lle_per_period, float),
                           {**one, "long_name": "largest Lyapunov exponent per mesh period"}),
        "impact_code": (("torque", "speed", "mesh"), np.asarray(omap.impact_code, np.int64),
                        {**one, "long_name": "impact state of the worst planet (-1: no data)",
                         "flag_values": np.arange(len(IMPACT_STATES)),
                         "flag_meanings": " ".join(st.replace("-", "_") for st in IMPACT_STATES)}),
        **_scales(base),
    }
    speeds = np.asarray(omap.speeds_rad_per_s, float)
    coords = {"torque": ("torque", np.asarray(omap.torques_n_m, float), {"units": "N m", "long_name": "sun torque"}),
              "speed": ("speed", speeds, {"units": "rad/s", "long_name": "sun speed"}),
              "speed_rpm": ("speed", speeds * _RPM_PER_RAD_S, {"units": "rpm", "long_name": "sun speed"}),
              "omega": ("speed", np.array([base.omega_from_sun_speed(w) for w in speeds], float),
                        {**one, "long_name": "dimensionless mesh frequency Omega = omega_m/omega_n"}),
              "mesh": ("mesh", np.array(["sun_planet", "planet_ring"]), {**one, "long_name": "mesh"})}
    ds = xr.Dataset({k: xr.Variable(*v) for k, v in data.items()},
                    coords={k: xr.Variable(*v) for k, v in coords.items()})
    ds.attrs.update(title=title or name, system=name, complete=int(bool(omap.complete)),
                    conventions="units: UDUNITS; docs/model.md section 9")
    return ds


def write_netcdf(ds, path):
    """Write ``ds`` to ``path`` as netCDF-4 (engine h5netcdf), atomically, mode 0644."""
    import dask

    # the data are in memory: with a Dask client active (--scheduler) xarray would otherwise ask
    # the cluster for a write lock named after the in-memory buffer, which the cluster refuses
    with dask.config.set(scheduler="synchronous"):
        data = bytes(ds.to_netcdf(engine=ENGINE))
    return write_atomic(path, data)
