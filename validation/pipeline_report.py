"""Figures, claims and the HTML report of ``planetherm run``.

Conventions of the report: Δj is the change of the normal backlash (m; negative = the backlash
closes); the backlash claims (B1–B3) are tested on its magnitude |Δj|, as the study plots
"backlash variation". Coupled stiffness is the cycle mean of 1/k_c = 1/k_m + 1/k_T (N/m).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from planetherm.case import rad_per_s_to_rpm
from planetherm.geometry import mesh_geometry
from planetherm.validation import claims as cl
from planetherm.validation import figures
from planetherm.validation.compare import HEADERS as DEFORMATION_HEADERS
from planetherm.validation.compare import d1_results, deformation_panels, deformation_rows
from planetherm.errors import InputError
from planetherm.validation.dynamics_stage import READING_TITLES, READINGS, SYSTEM_TITLES
from planetherm.validation.dynamics_stage import __doc__ as DYNAMICS_DOC
from planetherm.validation.reference_point import reference_index, reference_note
from planetherm.validation.report_html import Report, docstring_paragraphs
from planetherm.validation.thermal_chain import __doc__ as CHAIN_DOC

__all__ = ["write_report", "evaluate_claims", "dynamics_claims", "claims_by_reading", "reading_dependence",
           "LOCATIONS"]

ZERO_C = 273.15
LOCATIONS = {"sun": ("pitch", "base", "bore"), "planet": ("pitch", "base", "bore"),
             "ring": ("pitch", "root", "outer")}
IMPACT_NAMES = ("none", "tangential", "single-sided", "double-sided")
# claim-test settings that the study leaves open (stated in the report)
B1_TOLERANCE = {"SP": 0.25, "PR": 0.10}   # fraction of the path of contact A–E
LLE_CHAOS_PER_PERIOD = 0.01


def _temperature(g, where):
    """Getter of a gear's temperature at a named circle (K) for :meth:`ThermalSweep.scalar`."""
    return lambda r: r.gears[g].circle_temperature_k(where)


def _temperature_series(sweep):
    return {f"{g} {w}": sweep.scalar(_temperature(g, w)) for g, ws in LOCATIONS.items() for w in ws}


def _reference_point(speed_sweep, case):
    i = reference_index(case, speed_sweep)
    return speed_sweep.points[i], speed_sweep.x[i]


def _dj_max(sweep, short):
    return np.max(np.abs(sweep.stack(lambda r: r.mesh(short).backlash_change_m)), axis=1)


def _impacts(res, mesh_index):
    return [IMPACT_NAMES[c] if c >= 0 else "none" for c in res.impact_code[:, mesh_index]]


def _worst_impacts(res):
    return [IMPACT_NAMES[max(int(a), int(b))] for a, b in res.impact_code]


def _stiffness(reading: str, short: str):
    """Getter of the stiffness a reading hands to the dynamics (N/m): the study's coupled k_c,
    else k_m(E(T)), of mesh ``short`` ("sp", "pr")."""
    if reading == "study":
        return lambda r: r.mesh(short).stiffness_coupled_n_per_m
    return lambda r: r.mesh(short).stiffness_hot_n_per_m


def evaluate_claims(case, speed_sweep, torque_sweep, dyn, reading: str = "study") -> list:
    """A verdict for every claim of paper-claims.md under one reading of :data:`READINGS`,
    computed from this run's data. T1–T3, D1 and B1–B3 do not depend on the reading; K1–K2 use
    the reading's stiffness, N1–N5 its bifurcation diagrams (inconclusive when ``dyn`` is None)."""
    n_rpm = rad_per_s_to_rpm(speed_sweep.x)
    torque = torque_sweep.x
    out = []
    temps = {}
    for loc_i, name in enumerate(("pitch", "base/root", "bore/outer")):
        series = []
        for g in ("sun", "planet", "ring"):
            w = LOCATIONS[g][loc_i]
            series.append(np.concatenate([speed_sweep.scalar(_temperature(g, w)), torque_sweep.scalar(_temperature(g, w))]))
        temps[name] = tuple(series)
    out.append(cl.check_t1(temps))
    out.append(cl.check_t2(n_rpm, {k.replace(" ", "_"): v for k, v in _temperature_series(speed_sweep).items()}))
    out.append(cl.check_t3(torque, {k.replace(" ", "_"): v for k, v in _temperature_series(torque_sweep).items()}))
    ref, _ = _reference_point(speed_sweep, case)
    # D1 as the study made it: its free-ring analytic model against the FE (outer wall held)
    out.append(d1_results(ref))
    profiles, expected, tol = {}, {}, {}
    for mesh, short, key in (("sun_planet", "sp", "SP"), ("planet_ring", "pr", "PR")):
        g = mesh_geometry(case.gearset, mesh)
        profiles[key] = (ref.meshes[mesh].position_m, np.abs(ref.meshes[mesh].backlash_change_m))
        expected[key] = g.s_e_m
        tol[key] = B1_TOLERANCE[key] * (g.s_e_m - g.s_a_m)
    out.append(cl.check_b1(profiles, expected, tol))
    out.append(cl.check_b2({"speed": (_dj_max(speed_sweep, "sp"), _dj_max(speed_sweep, "pr")),
                            "torque": (_dj_max(torque_sweep, "sp"), _dj_max(torque_sweep, "pr"))}))
    out.append(cl.check_b3(n_rpm, {"SP": _dj_max(speed_sweep, "sp"), "PR": _dj_max(speed_sweep, "pr")},
                           torque, {"SP": _dj_max(torque_sweep, "sp"), "PR": _dj_max(torque_sweep, "pr")}))
    k_sp, k_pr = _stiffness(reading, "sp"), _stiffness(reading, "pr")
    out.append(cl.check_k1({"speed": (speed_sweep.scalar(k_sp), speed_sweep.scalar(k_pr)),
                            "torque": (torque_sweep.scalar(k_sp), torque_sweep.scalar(k_pr))}))
    out.append(cl.check_k2(n_rpm, {"SP": speed_sweep.scalar(k_sp), "PR": speed_sweep.scalar(k_pr)},
                           torque, {"SP": torque_sweep.scalar(k_sp), "PR": torque_sweep.scalar(k_pr)}))
    if dyn is not None:
        out += dynamics_claims(dyn, reading)
    return cl.complete(out, "no dynamics results given")


def _common(orig, therm):
    """Indices of the original diagram's points at the thermal diagram's Ω values (same grid)."""
    ov = np.asarray(orig.values, float)
    idx = [int(np.argmin(np.abs(ov - v))) for v in np.asarray(therm.values, float)]
    if not np.allclose(ov[idx], therm.values, rtol=1e-12, atol=0):
        raise InputError("thermal Ω values", list(therm.values), "a subset of the original diagram's Ω values")
    return np.array(idx, int)


def _sub(res, idx):
    """(values, motion labels, LLE, worst impact states) of ``res`` at indices ``idx``."""
    return (np.asarray(res.values, float)[idx], [res.motion[i] for i in idx],
            np.asarray(res.lle_per_period, float)[idx], [_worst_impacts(res)[i] for i in idx])


def _inconclusive(cid: str, why: str, **numbers):
    return cl.ClaimResult(cid, cl.CLAIMS_BY_ID[cid].claim, cl.INCONCLUSIVE, why, numbers)


def dynamics_claims(dyn, reading: str = "study") -> list:
    """N1–N5 from the bifurcation results of one reading, original and thermal compared at the
    same Ω (the thermal diagram's points).

    N1 is judged on the reading's thermal diagram (the original system's N1 is in the report
    beside it). Where a test needs thermal data outside the Ω range the thermal diagram covers
    (``thermal_omega = "restrict"``) the verdict is inconclusive: N1 and N3 unless the thermal
    diagram spans the whole range (N3: its high band), N2's "does not hold" unless it does, N4
    when the original is chaotic outside it. N5 is judged at condition 2's Ω (as the study); the
    verdict at the rich Ω is in its numbers."""
    r = dyn.results
    om, ot = r["omega_original"], r[f"omega_{reading}"]
    to, tt = r["torque_original"], r[f"torque_{reading}"]
    tro, trt = r["torque_rich_original"], r[f"torque_rich_{reading}"]
    idx = _common(om, ot)
    x, o_lab, o_lle, o_imp = _sub(om, idx)
    full = idx.size == len(om.values)
    covered = dict(omega_covered=[float(np.min(ot.values)), float(np.max(ot.values))],
                   omega_range=[float(np.min(om.values)), float(np.max(om.values))])
    if full:
        n1 = cl.check_n1(ot.values, ot.motion, ot.lle_per_period, LLE_CHAOS_PER_PERIOD, unit="(–)")
    else:
        n1 = _inconclusive("N1", "the thermal diagram covers only part of the Ω range.", **covered)
    n2 = cl.check_n2({"omega": (x, o_imp, _worst_impacts(ot)),
                      "torque": (to.values, _worst_impacts(to), _worst_impacts(tt)),
                      "torque_rich": (tro.values, _worst_impacts(tro), _worst_impacts(trt))})
    if n2.verdict == cl.DOES_NOT_HOLD and not full:
        n2 = _inconclusive("N2", "no change to single-sided impact on the covered Ω range, but the thermal "
                                 "diagram covers only part of it. " + n2.evidence, **covered)
    split = float(np.median(om.values))  # the middle of the study's Ω range, whatever the thermal data cover
    high = np.asarray(om.values, float) >= split
    if np.all(np.isin(np.flatnonzero(high), idx)):
        n3 = cl.check_n3(x, o_lab, ot.motion, split)
    else:
        n3 = _inconclusive("N3", f"the thermal diagram does not cover the whole high band Ω >= {split:.4g}.",
                           omega_split=split, **covered)
    outside = np.ones(len(om.values), bool)
    outside[idx] = False
    chaotic_outside = np.asarray(om.lle_per_period, float)[outside] > LLE_CHAOS_PER_PERIOD
    if chaotic_outside.any():
        n4 = _inconclusive("N4", f"the original system is chaotic at {int(chaotic_outside.sum())} Ω point(s) "
                                 "outside the thermal data's Ω range, so its chaotic interval cannot be compared.",
                           **covered)
    else:
        n4 = cl.check_n4(x, o_lle, ot.lle_per_period, LLE_CHAOS_PER_PERIOD)
    n5 = cl.check_n5(to.values, to.motion, tt.motion, float(np.median(to.values)))
    rich = cl.check_n5(tro.values, tro.motion, trt.motion, float(np.median(tro.values)))
    n5 = dataclasses.replace(n5, evidence=n5.evidence + f" At the rich Ω = {dyn.omega_rich:.4g}: {rich.verdict} "
                             f"({rich.evidence})", numbers={**n5.numbers, "rich_omega": dyn.omega_rich,
                                                            "rich_omega_verdict": rich.verdict})
    return [n1, n2, n3, n4, n5]


def original_n1(dyn):
    """N1 on the original system's Ω diagram (the claim's reading before thermal deformation)."""
    om = dyn.results["omega_original"]
    return cl.check_n1(om.values, om.motion, om.lle_per_period, LLE_CHAOS_PER_PERIOD, unit="(–)")


def claims_by_reading(case, speed_sweep, torque_sweep, dyn) -> dict:
    """{reading: [ClaimResult × 14]} for every reading of :data:`READINGS`."""
    return {rd: evaluate_claims(case, speed_sweep, torque_sweep, dyn, rd) for rd in READINGS}


def reading_dependence(by_reading: dict) -> dict:
    """{claim id: True if its verdict differs between the readings}."""
    ids = [c.id for c in cl.CLAIMS]
    return {cid: len({by_reading[rd][i].verdict for rd in by_reading}) > 1 for i, cid in enumerate(ids)}


def _figures(case, speed_sweep, torque_sweep, dyn, figdir) -> dict:
    from planetherm.dynamics.plots import plot_bifurcation

    n_rpm = rad_per_s_to_rpm(speed_sweep.x)
    torque = torque_sweep.x
    f = {}
    f["t_speed"] = figures.temperature_trends(n_rpm, _temperature_series(speed_sweep), "sun speed (rpm)",
                                              f"Temperatures at {case.sweeps.speed_torque_n_m:.0f} N·m (Fig. 4)",
                                              figdir, "temperature_vs_speed")
    f["t_torque"] = figures.temperature_trends(
        torque, _temperature_series(torque_sweep), "sun torque (N·m)",
        f"Temperatures at {rad_per_s_to_rpm(case.sweeps.torque_speed_rad_per_s):.0f} rpm (Fig. 5)",
        figdir, "temperature_vs_torque")
    ref, w_ref = _reference_point(speed_sweep, case)
    sp, pr = ref.meshes["sun_planet"], ref.meshes["planet_ring"]
    f["loa"] = figures.profiles_along_loa([
        {"x": sp.position_m, "ys": {"sun–planet": sp.flash_temperature_k}, "ylabel": "flash temperature (K)"},
        {"x": pr.position_m, "ys": {"planet–ring": pr.flash_temperature_k}, "ylabel": "flash temperature (K)"},
        {"x": sp.position_m, "ys": {"SP contact": sp.contact_temperature_k - ZERO_C,
                                    "SP bulk": sp.bulk_temperature_k - ZERO_C}, "ylabel": "temperature (°C)"},
        {"x": pr.position_m, "ys": {"PR contact": pr.contact_temperature_k - ZERO_C,
                                    "PR bulk": pr.bulk_temperature_k - ZERO_C}, "ylabel": "temperature (°C)"},
        {"x": sp.position_m, "ys": {"sun–planet": sp.peak_pressure_pa}, "ylabel": "peak Hertz pressure (MPa)",
         "scale": 1e-6},
        {"x": pr.position_m, "ys": {"planet–ring": pr.peak_pressure_pa}, "ylabel": "peak Hertz pressure (MPa)",
         "scale": 1e-6},
    ], figdir, "loa_profiles", title=f"Along the line of action at {rad_per_s_to_rpm(w_ref):.0f} rpm, "
                                     f"{case.sweeps.speed_torque_n_m:.0f} N·m")
    f["deformation"] = figures.deformation_comparison(deformation_panels(ref), figdir, "deformation_fe_vs_analytic",
                                                      title="Thermal deformation along the meshing line (Fig. 7)")
    for short, mesh in (("sp", "sun–planet"), ("pr", "planet–ring")):
        s = speed_sweep.points[0].mesh(short).position_m * 1e3
        dj = lambda r: r.mesh(short).backlash_change_m  # noqa: E731
        f[f"dj_speed_{short}"] = figures.contour_map(s, n_rpm, speed_sweep.stack(dj),
                                                     "s along the line of action (mm)", "sun speed (rpm)",
                                                     "Δj (µm)", f"Backlash change, {mesh} (Fig. 8)", figdir,
                                                     f"backlash_speed_{short}", scale=1e6)
        f[f"dj_torque_{short}"] = figures.contour_map(s, torque, torque_sweep.stack(dj),
                                                      "s along the line of action (mm)", "sun torque (N·m)",
                                                      "Δj (µm)", f"Backlash change, {mesh} (Fig. 9)", figdir,
                                                      f"backlash_torque_{short}", scale=1e6)
    series = lambda sw: {"coupled k_c, SP": sw.scalar(_stiffness("study", "sp")),  # noqa: E731
                         "coupled k_c, PR": sw.scalar(_stiffness("study", "pr")),
                         "mesh k_m(E(T)), SP": sw.scalar(_stiffness("backlash", "sp")),
                         "mesh k_m(E(T)), PR": sw.scalar(_stiffness("backlash", "pr"))}
    f["k_speed"] = figures.stiffness_trends(n_rpm, series(speed_sweep), "sun speed (rpm)",
                                            "Coupled mesh stiffness (Fig. 10)", figdir, "stiffness_vs_speed")
    f["k_torque"] = figures.stiffness_trends(torque, series(torque_sweep), "sun torque (N·m)",
                                             "Coupled mesh stiffness (Fig. 11)", figdir, "stiffness_vs_torque")
    import matplotlib.pyplot as plt

    for name, res in dyn.results.items():
        xl = "dimensionless mesh frequency Ω" if res.parameter == "omega" else "sun torque (N·m)"
        lab = res.labels[0] if res.labels else "y[0]"
        fig = plot_bifurcation(res, component=0, xlabel=xl, ylabel=f"{lab}: dimensionless relative displacement")
        fig.suptitle(SYSTEM_TITLES[name], fontsize=10)
        fig.tight_layout(rect=(0, 0, 1, 0.96))
        png = Path(figdir) / f"bifurcation_{name}.png"
        fig.savefig(png, dpi=110)
        fig.savefig(png.with_suffix(".svg"))
        plt.close(fig)
        f[f"bif_{name}"] = png
    return f


def _maps_section(rep, maps, outdir: Path) -> None:
    from planetherm.dynamics.operating_map import MOTION_TYPES
    from planetherm.validation.operating_maps import THERMAL_GRID_SPEEDS_RPM

    rep.section("Operating maps (speed × torque)")
    any_map = next(iter(maps.values()))
    rep.text(f"{len(any_map.speeds_rad_per_s)} sun speeds × {len(any_map.torques_n_m)} torques per system; each torque "
             "row is a run-up in speed with the state carried. Motion type by the stroboscopic period and the LLE "
             "(chaos: LLE per period > 0.01), impact state of the worst mesh. The thermal readings' data are the chain's "
             f"on a grid of sun speeds ({', '.join(f'{v:g}' for v in THERMAL_GRID_SPEEDS_RPM)} rpm within the map's "
             "range) × three torques, interpolated linearly. The lines are the study's two operating conditions.")
    rows = []
    for name, m in maps.items():
        mc, ic = m.counts()
        rows.append([name] + [mc[k] for k in MOTION_TYPES[:4]] + [ic[k] for k in ic])
        title = "original system" if name == "original" else READING_TITLES[name]
        png = outdir / "figures" / f"operating_map_{name}.png"
        rep.figure(png, f"Operating map — {title}.", svg_path=png.with_suffix(".svg"))
    _, ic0 = any_map.counts()
    rep.table(["system"] + list(MOTION_TYPES[:4]) + [f"{k} (cells)" for k in ic0], rows,
              caption="Cells of each motion type and impact state")


def _sensitivity_section(rep, sens, outdir: Path) -> None:
    import json

    from planetherm.validation.sensitivity import INPUTS, OUTPUTS, tornado_figure

    rep.section("Sensitivity to the least certain inputs")
    png = tornado_figure(sens, outdir / "figures")
    rep.figure(png, "Change of the reference point's results at each end of each input's range (one at a time).",
               svg_path=png.with_suffix(".svg"))
    rep.table(["input", "end"] + [(k, OUTPUTS[k][0]) for k in OUTPUTS], sens.rows(),
              caption="Reference point: change against the case as given", fmt="{:+.3g}")
    rep.table(["input", "range", "source"], [[k, " / ".join(v[3]), v[4]] for k, v in INPUTS.items()],
              caption="Inputs and their ranges")
    path = outdir / "sensitivity.json"
    if path.is_file():
        data = json.loads(path.read_text())
        rows = [[v["input"], v["end"], "; ".join(f"{c} ({READING_TITLES.get(rd, rd)}): {a} → {b}"
                                                 for rd, c, a, b in v["flips"]) or "none"] for v in data["variants"]]
        rep.table(["input", "end", "verdicts that flip"], rows,
                  caption=f"Verdict flips from `planetherm sensitivity` (profile '{data['profile']['name']}')")
    else:
        rep.text("Which verdicts flip within these ranges: run `planetherm sensitivity -o <this folder>`; its "
                 "table then appears here on the next run.")


def _mapping_text(dyn) -> str:
    if dyn.thermal_omega == "extend":
        ext = ", ".join(f"{v:.0f}" for v in dyn.extension_rpm) or "none needed"
        return ("extend: thermal data computed up to the speed of Ω_max at the speed sweep's torque "
                f"(added sun speeds, rpm: {ext}); no Ω uses data beyond the computed speeds. The added speeds lie "
                "beyond the study's speed range: there the thermal chain's correlations (convection, friction) are "
                "used outside the range they were fitted on, and the thermal diagrams' high-Ω band rests on them")
    return "restrict: thermal diagrams only over the Ω of the computed speeds; claims needing more are inconclusive"


def _labelled_points(speed_sweep, torque_sweep):
    out = [(f"{n:.0f} rpm", p) for n, p in zip(rad_per_s_to_rpm(speed_sweep.x), speed_sweep.points)]
    return out + [(f"{t:.0f} N·m", p) for t, p in zip(torque_sweep.x, torque_sweep.points)]


def _split_rows(speed_sweep, torque_sweep):
    rows = []
    for lab, p in _labelled_points(speed_sweep, torque_sweep):
        i = len(p.meshes["sun_planet"].position_m) // 2
        rows.append([lab] + [v[i] * 1e6 for m in (p.meshes["sun_planet"], p.meshes["planet_ring"])
                             for v in (m.backlash_change_m, m.backlash_change_preheat_m, m.backlash_change_operating_m)])
    return rows


def _regime_rows(res, unit_scale=1.0):
    rows = []
    for label, lo, hi in cl.regime_intervals(res.values, res.motion):
        rows.append([label, lo * unit_scale, hi * unit_scale])
    return rows


def _mesh_rows(case, prof, outdir):
    """Run-summary rows on the FE models and their mesh resolution (GCI at the case's point)."""
    from planetherm.validation.cache import Cache
    from planetherm.validation.meshstudy import mesh_resolution

    settings = prof.chain_settings()
    mr = mesh_resolution(case, settings, Cache(Path(outdir) / "cache"))
    worst, g = mr.worst
    model = ("one tooth pitch per gear with rotational periodicity (equal to the whole gear to round-off)"
             if settings.sector else "whole gears")
    nodes = " / ".join(f"{mr.nodes[k] / 1e6:.3f}" for k in ("sun", "planet", "ring"))
    return [["FE models, size factor", f"{model}; {settings.size_factor:g}"],
            ["FE nodes sun / planet / ring (whole-gear equivalent, millions)", nodes],
            ["mesh resolution: largest GCI of the FE figures quoted here (case point)",
             f"{100 * g:.3f} % ({worst}; {mr.how[worst]}), size factors "
             + ", ".join(f"{f:.3g}" for f in mr.size_factors) + "; every figure below 0.5 %: "
             + ("yes" if max(mr.gci.values()) < 0.005 else "NO")]]


def write_report(case, prof, speed_sweep, torque_sweep, dyn, outdir: Path, elapsed_s: float,
                 sensitivity=None, maps=None, model_warnings=(), field_figures=None, plane_vs_3d=None) -> Path:
    """Figures, claims, data summary and ``report.html`` in ``outdir``; ``sensitivity`` a
    :class:`~planetherm.validation.sensitivity.ReferenceSensitivity` (and ``outdir``/sensitivity.json
    of ``planetherm sensitivity``, if there) adds the sensitivity section.

    ``model_warnings``: distinct model-validity messages of the run (listed in the summary);
    ``field_figures``: the FE field maps of :func:`planetherm.validation.field_figures.field_figures`;
    ``plane_vs_3d``: the :class:`~planetherm.validation.plane_vs_3d.PlaneVs3D` statement (its section).
    """
    from planetherm.validation.field_figures import add_field_section
    from planetherm.validation.validity import add_to_report
    figdir = Path(outdir) / "figures"
    fig = _figures(case, speed_sweep, torque_sweep, dyn, figdir)
    by_reading = claims_by_reading(case, speed_sweep, torque_sweep, dyn)
    depends = reading_dependence(by_reading)
    import json

    (Path(outdir) / "data" / "claims.json").write_text(json.dumps(
        {"readings": {rd: [r.to_dict() for r in res] for rd, res in by_reading.items()},
         "depends_on_reading": depends}, indent=1))
    verdicts = by_reading["physical"]
    ref, w_ref = _reference_point(speed_sweep, case)
    n_rpm = rad_per_s_to_rpm(speed_sweep.x)
    rep = Report("planetherm — thermal–structural–dynamic analysis of a planetary set",
                 f"{case.title}; profile '{prof.name}' (size factor {prof.size_factor:g}); run time {elapsed_s:.0f} s")
    rep.section("Summary")
    counts = {rd: {v: sum(r.verdict == v for r in by_reading[rd]) for v in cl.VERDICTS} for rd in READINGS}
    gs = case.gearset
    rep.text(f"Reference operating conditions: condition 1 — {case.sweeps.speed_torque_n_m:.0f} N·m at "
             f"{n_rpm.min():.0f}–{n_rpm.max():.0f} rpm ({len(n_rpm)} points); condition 2 — "
             f"{rad_per_s_to_rpm(case.sweeps.torque_speed_rad_per_s):.0f} rpm at {torque_sweep.x.min():.0f}–"
             f"{torque_sweep.x.max():.0f} N·m ({len(torque_sweep.x)} points). Of the study's {len(verdicts)} claims, "
             + "; ".join(f"under the {READING_TITLES[rd]} reading {c['holds']} hold, {c['does not hold']} do not "
                         f"hold and {c['inconclusive']} are inconclusive" for rd, c in counts.items())
             + f". {sum(depends.values())} verdicts depend on the reading: "
             + (", ".join(cid for cid, d in depends.items() if d) or "none")
             + " (table at the end; a claim that does not hold is a finding, not a failure).",
             "Reference state: " + case.thermal_state.describe(case.material.thermal_expansion_per_k) + ". Backlash, stiffness and thermal transmission "
             "error use the ring held in its housing (the FE's boundary); the study's free-ring model is used only "
             "for claim D1.")
    note = reference_note(case, speed_sweep)
    if note:
        rep.text(note, note=True)
    rep.table(["quantity", "value"], [
        ["teeth z_s / z_p / z_r, planets", f"{gs.z_sun} / {gs.z_planet} / {gs.z_ring}, {gs.n_planets}"],
        ["module, face width (mm)", f"{gs.module_m * 1e3:g}, {gs.face_width_m * 1e3:g}"],
        ["contact ratio SP / PR", f"{mesh_geometry(gs, 'sun_planet').contact_ratio:.4f} / "
                                  f"{mesh_geometry(gs, 'planet_ring').contact_ratio:.4f}"],
        ["medium, oil inlet (°C)", f"{case.lubricant.medium} ({100 * case.lubricant.oil_volume_fraction:g} % oil), "
                                   f"{case.lubricant.inlet_temperature_k - ZERO_C:.0f}"],
        ["largest heat-balance imbalance of the FE runs",
         f"{max(gr.heat_imbalance for sw in (speed_sweep, torque_sweep) for p in sw.points for gr in p.gears.values()):.2e}"],
        ["analytic–FE iterations (max)", f"{max(p.iterations for sw in (speed_sweep, torque_sweep) for p in sw.points)}"],
        ["natural frequency ω_n (rad/s), Ω covered by thermal data",
         f"{dyn.natural_frequency_rad_per_s:.0f}, {dyn.omega_covered[0]:.3f}–{dyn.omega_covered[1]:.3f}"],
        ["Ω mapping of the thermal diagrams", _mapping_text(dyn)],
        ["torque sweeps at Ω", f"{dyn.omega_torque_sweep:.4f} (condition 2's speed) and {dyn.omega_rich:.4f} "
                               "(largest LLE of the original diagram inside the thermal data)"],
        ["carrier / housing temperature (°C)", f"{ref.reference.carrier_temperature_k - ZERO_C:.1f} / "
                                               f"{ref.reference.housing_temperature_k - ZERO_C:.1f}"
                                               " at the reference point"],
        *_mesh_rows(case, prof, outdir),
    ], caption="Run summary")
    add_to_report(rep, model_warnings)

    rep.section("Thermal model")
    rep.text(*docstring_paragraphs(CHAIN_DOC.split("\n\n", 1)[1]))
    rep.section("Temperatures (Figs 4–5)")
    rep.figure(fig["t_speed"], "Temperatures at the pitch and base (ring: root) circles on the tooth centre line "
               "and the bore (ring: outer wall) mean, against sun speed.", svg_path=fig["t_speed"].with_suffix(".svg"))
    rep.figure(fig["t_torque"], "The same against sun torque.", svg_path=fig["t_torque"].with_suffix(".svg"))
    headers = ["sun speed (rpm)"] + [(f"{g} {w}", "°C") for g, ws in LOCATIONS.items() for w in ws]
    rows = [[n] + [speed_sweep.scalar(_temperature(g, w))[i] - ZERO_C for g, ws in LOCATIONS.items() for w in ws]
            for i, n in enumerate(n_rpm)]
    rep.table(headers, rows, caption=f"Temperatures, condition 1 ({case.sweeps.speed_torque_n_m:.0f} N·m)", fmt="{:.2f}")
    rows = [[t] + [torque_sweep.scalar(_temperature(g, w))[i] - ZERO_C for g, ws in LOCATIONS.items() for w in ws]
            for i, t in enumerate(torque_sweep.x)]
    rep.table(["sun torque (N·m)"] + headers[1:], rows, caption="Temperatures, condition 2", fmt="{:.2f}")
    add_field_section(rep, field_figures)
    rep.section("Along the line of action: flash and contact temperature")
    rep.figure(fig["loa"], "Flash temperature (Blok, AGMA 925 form), bulk (FE, at the contact point) and contact "
               "temperature, Hertz pressure and backlash change along each line of action.",
               svg_path=fig["loa"].with_suffix(".svg"))
    rep.section("FE against analytic thermal deformation (Fig. 7)")
    rep.figure(fig["deformation"], "Flank-normal thermal displacement toward the mate, FE (ring outer wall held by the housing) "
               "and analytic (ring outer face free, the study's model).", svg_path=fig["deformation"].with_suffix(".svg"))
    rep.table(DEFORMATION_HEADERS, deformation_rows(ref),
              caption=f"FE vs analytic at {rad_per_s_to_rpm(w_ref):.0f} rpm, {case.sweeps.speed_torque_n_m:.0f} N·m")
    if plane_vs_3d is not None:
        from planetherm.validation.plane_vs_3d import add_section
        add_section(rep, plane_vs_3d)
    rep.section("Backlash change (Figs 8–9)")
    rep.text("Δj < 0: the normal backlash closes. Nominal (cold) normal backlash: "
             f"SP {ref.meshes['sun_planet'].backlash_nominal_m * 1e6:.1f} µm, "
             f"PR {ref.meshes['planet_ring'].backlash_nominal_m * 1e6:.1f} µm. "
             "Reference state: " + case.thermal_state.describe(case.material.thermal_expansion_per_k) + ". Each Δj splits into its preheat part "
             "(every body uniformly at the oil temperature, carrier and housing in their state for it) and its "
             "operating part (frictional heating).")
    rep.table(["operating point", ("Δj SP", "µm"), ("preheat SP", "µm"), ("operating SP", "µm"),
               ("Δj PR", "µm"), ("preheat PR", "µm"), ("operating PR", "µm")],
              _split_rows(speed_sweep, torque_sweep), caption="Backlash change at the middle of the path of contact and its two parts",
              fmt="{:.3f}")
    for k in ("dj_speed_sp", "dj_speed_pr", "dj_torque_sp", "dj_torque_pr"):
        rep.figure(fig[k], "Backlash change over the position on the line of action (A → E) and the operating "
                   "variable.", svg_path=fig[k].with_suffix(".svg"))
    rep.section("Coupled mesh stiffness (Figs 10–11)")
    rep.figure(fig["k_speed"], "Cycle-mean coupled stiffness 1/k_c = 1/k_m + 1/k_T (the study's reading) and the "
               "hot potential-energy mesh stiffness.", svg_path=fig["k_speed"].with_suffix(".svg"))
    rep.figure(fig["k_torque"], "The same against torque.", svg_path=fig["k_torque"].with_suffix(".svg"))
    rep.section("Thermal transmission error")
    rep.text("The physical reading's e_T(φ) per mesh (positive: the flanks approach), from the thermal flank "
             "displacements along the line of action with the hot base-pitch mismatch and static load sharing.")
    rep.table(["operating point", ("e_T peak-to-peak SP", "µm"), ("pitch mismatch SP", "µm"),
               ("e_T peak-to-peak PR", "µm"), ("pitch mismatch PR", "µm"), "a pair separates"],
              [[lab, p.mesh("sp").te_peak_to_peak_m * 1e6, p.mesh("sp").te_pitch_mismatch_m * 1e6,
                p.mesh("pr").te_peak_to_peak_m * 1e6, p.mesh("pr").te_pitch_mismatch_m * 1e6,
                "yes" if p.mesh("sp").te_separated or p.mesh("pr").te_separated else "no"]
               for lab, p in _labelled_points(speed_sweep, torque_sweep)],
              caption="Thermal transmission error", fmt="{:.3f}")
    rep.section("Nonlinear dynamics, original against thermal (Fig. 12)")
    rep.text(*docstring_paragraphs(DYNAMICS_DOC.split("\n\n", 1)[1]))
    rep.text(f"Torque sweeps at Ω = {dyn.omega_torque_sweep:.4f} (condition 2's speed) and Ω = {dyn.omega_rich:.4f} "
             f"(the largest LLE of the original diagram inside the thermal data). Per point: {prof.n_transient} transient and "
             f"{prof.n_record} recorded mesh periods; LLE by the variational equations; chaos where the LLE per "
             f"forcing period exceeds {LLE_CHAOS_PER_PERIOD}.")
    for name, res in dyn.results.items():
        title = SYSTEM_TITLES[name]
        rep.figure(fig[f"bif_{name}"], f"Bifurcation diagram with the LLE beneath — {title}.",
                   svg_path=fig[f"bif_{name}"].with_suffix(".svg"))
        rep.table(["motion", "from", "to"], _regime_rows(res), caption=f"Regimes — {title}", fmt="{:.4g}")
        rows = []
        for j, mesh in enumerate(("sun–planet", "planet–ring")):
            counts = [int(np.sum(res.impact_code[:, j] == i)) for i in range(len(IMPACT_NAMES))]
            frac = np.nanmean(res.fractions[:, j, :], axis=0)
            rows.append([mesh] + counts + list(frac))
        rep.table(["mesh (worst planet)"] + [f"{s} (points)" for s in IMPACT_NAMES]
                  + ["contact (time fraction)", "separation", "back contact"], rows,
                  caption=f"Impact states — {title}", fmt="{:.3g}")
    for png, title in dyn.panels:
        rep.figure(png, f"Poincaré map, phase portrait and spectrum — {title}", svg_path=png.with_suffix(".svg"))
    rep.section("Claims of the study")
    rep.text(f"Settings of the claim tests that the study leaves open: B1 — the maximum of |Δj| must lie within "
             f"{B1_TOLERANCE['SP']:.0%} (SP) and {B1_TOLERANCE['PR']:.0%} (PR) of the path of contact from E (the "
             f"driving gear's tip); B2, B3 use the maximum of |Δj| along the line of action; N3 and N5 split the "
             f"sweeps at their median; chaos: LLE per period > {LLE_CHAOS_PER_PERIOD}.")
    rows = []
    for i, c in enumerate(cl.CLAIMS):
        rows.append([c.id, c.claim] + [by_reading[rd][i].verdict for rd in READINGS]
                    + ["yes" if depends[c.id] else "no"])
    rep.table(["claim", "statement"] + [READING_TITLES[rd] for rd in READINGS] + ["depends on the reading"], rows,
              caption="Verdicts under each reading (evidence and numbers below)")
    n1o = original_n1(dyn)
    rep.text("What the readings do not change: T1–T3, D1 and B1–B3 rest on the thermal chain alone; they depend "
             "instead on the reference state (case [thermal_state]) and on the least certain inputs (case [model], "
             "`planetherm sensitivity`). K1–K2 test the stiffness each reading hands to the dynamics: the study's "
             "coupled k_c, or k_m(E(T)) for the other two, which cannot rise with torque (a linear tooth model's "
             "stiffness does not depend on load, and the teeth run hotter), so K2 cannot hold under them. N1 is "
             "judged on each reading's thermal diagram; on the original system's diagram it "
             f"{'is ' if n1o.verdict == cl.INCONCLUSIVE else ''}{n1o.verdict} "
             f"({n1o.evidence}) The study's reading is the study's formula with this project's reference state and "
             "ring model, not the study's own numbers.")
    for rd in READINGS:
        rep.claims(by_reading[rd], caption=f"Claims under the {READING_TITLES[rd]} reading")
    if maps:
        _maps_section(rep, maps, Path(outdir))
    if sensitivity is not None:
        _sensitivity_section(rep, sensitivity, Path(outdir))
    rep.section("Provenance")
    rep.text("The case as used is in case.toml, software versions in versions.json, the data in data/ "
             "(npz + JSON), figures in figures/ (PNG and SVG).")
    return rep.write(Path(outdir) / "report.html")
