"""``planetherm sensitivity``: how the least certain inputs move the results and the verdicts.

Each input is varied to the ends of its plausible range, one at a time, from the case as given
(docs/model.md §3–4, §9; sources in :data:`INPUTS`):

* the oil–air mist's property rule — volume-weighted mixture vs dilute suspension (Einstein, Maxwell);
* the flank length scale L of the Handschuh correlation — pitch radius vs tooth depth;
* every convection coefficient × 0.5 and × 2 (the correlations' scatter; Handschuh & Kicher 1996
  report agreement within about a factor of two);
* the friction coefficient ± 30 % (ISO/TS 6336-20's scatter band for the mean coefficient);
* the oil volume fraction of the mist, 0.5 % and 5 %;
* the mesh damping ratio ζ 0.025 and 0.10 and the static transmission error 2.5 and 10 µm
  (ISO 1328-1 grades about 5 to 8 at m = 2 mm) of ``[dynamics]``.

Outputs: a tornado figure of the reference point's bulk flank temperatures, backlash change and
mesh stiffness (:func:`reference_point_sensitivity`, cheap: one chain run per variant), and, with
:func:`verdict_sensitivity`, every claim's verdict under every reading for every variant on a
reduced profile, with the claims whose verdict flips listed.
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from planetherm.case import OperatingPoint

__all__ = ["Variant", "INPUTS", "variants", "ReferenceSensitivity", "reference_point_sensitivity",
           "OUTPUTS", "verdict_sensitivity", "SENSITIVITY_PROFILE"]


@dataclass(frozen=True)
class Variant:
    """One input at one end of its range: ``section.key = value`` of the case, with its label."""

    input: str
    section: str
    key: str
    value: object
    label: str

    def apply(self, case):
        sec = getattr(case, self.section)
        return dataclasses.replace(case, **{self.section: dataclasses.replace(sec, **{self.key: self.value})})


# input -> (section, key, (low, high) values, labels, source)
INPUTS = {
    "mist property rule": ("model", "mist_property_rule", ("volume", "dilute"), ("volume-weighted", "dilute suspension"),
                           "homogeneous mixture vs Einstein (1906) viscosity and Maxwell (1873) conductivity"),
    "flank length scale": ("model", "flank_length_scale", ("pitch_radius", "tooth_depth"), ("pitch radius", "tooth depth"),
                           "characteristic length of Handschuh & Kicher (1996), not fixed by the correlation"),
    "convection coefficients": ("model", "convection_factor", (0.5, 2.0), ("× 0.5", "× 2"),
                                "scatter of the disc and flank correlations (Handschuh & Kicher 1996)"),
    "friction": ("model", "friction_factor", (0.7, 1.3), ("− 30 %", "+ 30 %"),
                 "scatter band of the mean coefficient of ISO/TS 6336-20"),
    "oil fraction": ("lubricant", "oil_volume_fraction", (0.005, 0.05), ("0.5 %", "5 %"),
                     "lean to rich splash mist (model.md §4)"),
    "damping ratio": ("dynamics", "damping_ratio", (0.025, 0.10), ("ζ 0.025", "ζ 0.10"),
                      "usual range of gear-mesh damping ratios (Kahraman & Singh 1991)"),
    "static TE": ("dynamics", "transmission_error_m", (2.5e-6, 10e-6), ("2.5 µm", "10 µm"),
                  "ISO 1328-1 grades about 5–8 at m = 2 mm"),
}
THERMAL_INPUTS = ("mist property rule", "flank length scale", "convection coefficients", "friction", "oil fraction")


def variants(case) -> list[Variant]:
    """Both ends of every input of :data:`INPUTS`, skipping an end equal to the case's own value."""
    out = []
    for name, (section, key, values, labels, _) in INPUTS.items():
        own = getattr(getattr(case, section), key)
        for v, lab in zip(values, labels):
            if v != own:
                out.append(Variant(name, section, key, v, lab))
    return out


# reference-point outputs: label -> (unit, value in that unit from a chain result)
OUTPUTS = {
    "sun flank temperature": ("°C", lambda r: r.gears["sun"].flank_mean_temperature_k - 273.15),
    "planet flank temperature": ("°C", lambda r: r.gears["planet"].flank_mean_temperature_k - 273.15),
    "ring flank temperature": ("°C", lambda r: r.gears["ring"].flank_mean_temperature_k - 273.15),
    "max |Δj| SP": ("µm", lambda r: 1e6 * float(np.max(np.abs(r.meshes["sun_planet"].backlash_change_m)))),
    "max |Δj| PR": ("µm", lambda r: 1e6 * float(np.max(np.abs(r.meshes["planet_ring"].backlash_change_m)))),
    "k_m(E(T)) SP": ("N/µm", lambda r: 1e-6 * r.meshes["sun_planet"].stiffness_hot_n_per_m),
    "k_m(E(T)) PR": ("N/µm", lambda r: 1e-6 * r.meshes["planet_ring"].stiffness_hot_n_per_m),
    "coupled k_c SP": ("N/µm", lambda r: 1e-6 * r.meshes["sun_planet"].stiffness_coupled_n_per_m),
    "coupled k_c PR": ("N/µm", lambda r: 1e-6 * r.meshes["planet_ring"].stiffness_coupled_n_per_m),
}


@dataclass(frozen=True)
class ReferenceSensitivity:
    """Reference-point outputs (:data:`OUTPUTS`, in their units) for the base case and each variant."""

    base: dict
    variants: tuple  # ((Variant, {output: value}), ...)

    def rows(self) -> list[list]:
        """Table rows: input, end, then each output's change against the base."""
        return [[v.input, v.label] + [vals[k] - self.base[k] for k in OUTPUTS] for v, vals in self.variants]


def _outputs(result) -> dict:
    return {name: float(fn(result)) for name, (_, fn) in OUTPUTS.items()}


def reference_point_sensitivity(case, settings, cache, run_points, op: OperatingPoint | None = None
                                ) -> ReferenceSensitivity:
    """Chain at the reference point ``op`` for the base case and every variant of a thermal input.
    ``run_points(case, ops)`` runs the chain. ``op`` defaults to where the two conditions meet,
    (condition 2's speed, condition 1's torque); a run passes its reference point
    (:func:`~planetherm.validation.reference_point.reference_operating_point`), the same unless
    condition 2's speed is not one of condition 1's."""
    sw = case.sweeps
    op = OperatingPoint(sw.torque_speed_rad_per_s, sw.speed_torque_n_m) if op is None else op
    base = _outputs(run_points(case, [op])[0])
    rows = []
    for v in variants(case):
        if v.input in THERMAL_INPUTS:
            rows.append((v, _outputs(run_points(v.apply(case), [op])[0])))
    return ReferenceSensitivity(base, tuple(rows))


def tornado_figure(sens: ReferenceSensitivity, outdir, stem="sensitivity_tornado") -> Path:
    """One horizontal-bar panel per output: the change from the base value at each end of each input."""
    from planetherm.validation.figures import _plt, save

    plt = _plt()
    names = list(OUTPUTS)
    inputs = list(dict.fromkeys(v.input for v, _ in sens.variants))
    fig, axes = plt.subplots(1, len(names), figsize=(2.6 * len(names), 0.5 * len(inputs) + 1.6), sharey=True)
    for ax, name in zip(np.atleast_1d(axes), names):
        for i, inp in enumerate(inputs):
            for v, vals in sens.variants:
                if v.input == inp:
                    d = vals[name] - sens.base[name]
                    ax.barh(i, d, color="tab:red" if d > 0 else "tab:blue", alpha=0.7)
                    ax.text(d, i, f" {v.label}", va="center", fontsize=6, ha="left" if d >= 0 else "right")
        ax.axvline(0, color="k", lw=0.8)
        ax.set_title(f"{name}\n(base {sens.base[name]:.3g} {OUTPUTS[name][0]})", fontsize=7)
        ax.set_xlabel(f"change ({OUTPUTS[name][0]})", fontsize=7)
        ax.tick_params(labelsize=6)
    np.atleast_1d(axes)[0].set_yticks(range(len(inputs)), inputs)
    fig.suptitle("Sensitivity of the reference point to the least certain inputs", fontsize=9)
    fig.tight_layout()
    return save(fig, outdir, stem)


SENSITIVITY_PROFILE = dict(name="sensitivity", size_factor=2.0, speeds_rpm=(1000.0, 5000.0, 10000.0, 20000.0),
                           torques_n_m=(100.0, 230.0, 360.0), omega_points=30, torque_points=8,
                           n_transient=150, n_record=48)


def verdict_sensitivity(case, outdir: Path, profile=None, inputs=None, workers=None, scheduler=None) -> dict:
    """Every claim under every reading, for the base case and each variant, on a reduced profile.

    Returns (and writes to ``outdir``/sensitivity.json) ``{"profile": ..., "base": {reading: {claim:
    verdict}}, "variants": [{"input", "end", "verdicts", "flips": [[reading, claim, base, new], ...]}]}``.
    Finished variants are cached, so an interrupted study resumes.
    """
    from planetherm.validation.cache import Cache
    from planetherm.validation.dynamics_stage import run_dynamics_stage
    from planetherm.validation.pipeline import RunProfile
    from planetherm.validation.pipeline_report import claims_by_reading
    from planetherm.validation.progress import progress
    from planetherm.validation.thermal_sweep import run_thermal_points, run_thermal_sweep
    from planetherm.case import rpm_to_rad_per_s

    outdir = Path(outdir)
    prof = profile or RunProfile(**SENSITIVITY_PROFILE)
    cache = Cache(outdir / "cache")
    chosen = [v for v in variants(case) if inputs is None or v.input in inputs]

    def verdicts(c, sub):
        d = outdir / "variants" / sub
        (d / "data").mkdir(parents=True, exist_ok=True)
        (d / "figures").mkdir(parents=True, exist_ok=True)
        settings = prof.chain_settings()
        speeds = [rpm_to_rad_per_s(n) for n in prof.speeds_rpm]
        s_sw, t_sw = run_thermal_sweep(c, settings, cache, speeds, prof.torques_n_m, workers=workers, scheduler=scheduler)
        dyn = run_dynamics_stage(c, prof, s_sw, t_sw, d, cache,
                                 lambda ops: run_thermal_points(c, settings, cache, ops, workers=workers,
                                                                scheduler=scheduler),
                                 scheduler=scheduler, workers=workers, panels=False)
        return {rd: {r.id: r.verdict for r in res} for rd, res in claims_by_reading(c, s_sw, t_sw, dyn).items()}

    base = verdicts(case, "base")
    out = {"profile": dataclasses.asdict(prof), "base": base, "variants": []}
    for i, v in enumerate(progress(chosen, desc="sensitivity variants", unit="variant")):
        got = verdicts(v.apply(case), f"{i:02d}")
        flips = [[rd, cid, base[rd][cid], got[rd][cid]] for rd in base for cid in base[rd]
                 if got[rd][cid] != base[rd][cid]]
        out["variants"].append({"input": v.input, "end": v.label, "verdicts": got, "flips": flips})
    (outdir / "sensitivity.json").write_text(json.dumps(out, indent=1))
    return out
