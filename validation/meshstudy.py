"""``planetherm meshstudy``: mesh convergence of the key outputs of the thermal chain.

The chain runs at the case's operating point on at least three meshes made by scaling every
element size with ``size_factor``. For each key output the observed order, the Richardson
extrapolation, the GCI (F_s = 1.25) and the asymptotic ratio follow Celik et al. (2008), with the
representative cell size h = √(total area / total number of elements) of the three gear meshes.

Key outputs: maximum flank temperature (the sun's, the hottest gear), sun bore temperature,
ring tip deformation (FE flank-normal displacement at the ring tooth tip end of the flank), and
the sun–planet backlash change at the end of contact E (the sun's tip).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from planetherm.case import rad_per_s_to_rpm
from planetherm.errors import InputError
from planetherm.validation import figures
from planetherm.validation.cache import Cache
from planetherm.validation.gci import celik_table, grid_convergence
from planetherm.validation.progress import progress
from planetherm.validation.report_html import Report, docstring_paragraphs
from planetherm.validation.thermal_chain import ChainSettings
from planetherm.validation.thermal_sweep import build_meshes, thermal_point

__all__ = ["KEY_OUTPUTS", "key_outputs", "representative_size_m", "run_meshstudy", "report_figures",
           "MeshResolution", "mesh_resolution"]

KEY_OUTPUTS = ("max flank temperature (K)", "sun bore temperature (K)", "ring tip deformation (µm)",
               "SP backlash change at the tip (µm)")


def key_outputs(res) -> dict:
    """The mesh-study quantities from one thermal-chain result (edge units: K, µm)."""
    ring = res.gears["ring"].loaded_flanks["drive_flank"]
    tip = int(np.argmin(ring.radius_m))  # ring teeth point inward: the tip is the smallest radius
    return {KEY_OUTPUTS[0]: float(np.max(res.gears["sun"].drive_flank_temperature_k)),
            KEY_OUTPUTS[1]: float(res.gears["sun"].bore_temperature_k),
            KEY_OUTPUTS[2]: float(ring.fe_normal_displacement_m[tip]) * 1e6,
            KEY_OUTPUTS[3]: float(res.meshes["sun_planet"].backlash_change_m[-1]) * 1e6}


def report_figures(res, t_oil_k: float) -> dict:
    """The FE-derived figures the run's report quotes, from one thermal-chain result (SI).

    Temperatures enter as rises over the oil inlet ``t_oil_k`` (a GCI relative to kelvin would be
    ~5x smaller for nothing); per-position arrays by their largest magnitude.
    """
    out = {}
    for g in ("sun", "planet", "ring"):
        wall = "outer" if g == "ring" else "bore"
        for w in ("pitch", "max", "flank_mean", wall):
            out[f"ΔT {g} {w} (K)"] = float(res.gears[g].circle_temperature_k(w)) - t_oil_k
        out[f"u_r {g} tip (m)"] = float(res.gears[g].tip_radial_displacement_m)
    for mesh, m in (("sun_planet", "sp"), ("planet_ring", "pr")):
        mr = res.meshes[mesh]
        for k, a in (("dj", mr.backlash_change_m), ("delta_t", mr.thermal_displacement_m)):
            out[f"max |{k}_{m}| (m)"] = float(a[np.argmax(np.abs(a))])
        out[f"kc_{m} (N/m)"] = float(mr.stiffness_coupled_n_per_m)
    return out


@dataclass(frozen=True)
class MeshResolution:
    """GCI of the report's FE figures on the run's mesh (the finest of three).

    ``size_factors`` coarse to fine (the last is the run's), ``gci`` figure -> GCI on the run's
    mesh (fraction) and ``how`` figure -> "Celik" (observed order, Celik et al. 2008 eq. 7) or
    "two-grid" (no observed order because the changes are at round-off level and not monotonic:
    Roache's 1998 conservative form 3 |φ1 − φ2| / |φ1| / (r21 − 1), order 1); ``nodes`` the
    whole-gear-equivalent node counts of the run's meshes.
    """

    size_factors: tuple
    gci: dict
    how: dict
    nodes: dict

    @property
    def worst(self) -> tuple:
        """(figure, GCI) with the largest GCI."""
        k = max(self.gci, key=self.gci.get)
        return k, self.gci[k]


def mesh_resolution(case, settings: ChainSettings, cache: Cache, op=None) -> MeshResolution:
    """GCI of :func:`report_figures` at ``op`` (default the case's point) on the meshes of
    ``settings`` and two coarser ones (size factors ×2 and ×√2, refinement ratios ≈ 1.41)."""
    from dataclasses import replace

    op = case.operating_point if op is None else op
    sf = settings.size_factor
    factors = (2.0 * sf, math.sqrt(2.0) * sf, sf)
    copies = {g: case.gearset.teeth(g) for g in ("sun", "planet", "ring")} if settings.sector else {}
    h, vals, nodes = [], [], {}
    for f in factors:
        meshes = build_meshes(case.gearset, f, sector=settings.sector)
        h.append(representative_size_m(meshes, copies))
        res = thermal_point(case, op, replace(settings, size_factor=f), cache, lambda m=meshes: m)
        vals.append(report_figures(res, case.lubricant.inlet_temperature_k))
        nodes = {g: int(m.nvertices) * copies.get(g, 1) for g, m in meshes.items()}
    gci, how = {}, {}
    for k in vals[0]:
        gc = grid_convergence(h, [v[k] for v in vals])
        if gc.gci_fine is not None:
            gci[k], how[k] = float(gc.gci_fine), "Celik"
        else:
            phi1, phi2 = vals[2][k], vals[1][k]
            gci[k] = 3.0 * abs(phi1 - phi2) / max(abs(phi1), 1e-300) / (h[1] / h[2] - 1.0)
            how[k] = "two-grid"
    return MeshResolution(factors, gci, how, nodes)


def representative_size_m(meshes: dict, copies: dict | None = None) -> float:
    """h = √(Σ area / Σ elements) over the gear meshes (Celik et al. 2008, eq. 1) (m).

    ``copies[gear]`` counts a sector mesh as that many copies (z: the whole gear it stands for).
    """
    from planetherm.geometry.mesh import mesh_quality

    w = {g: (copies or {}).get(g, 1) for g in meshes}
    q = {g: mesh_quality(m) for g, m in meshes.items()}
    return float(np.sqrt(sum(w[g] * x.area_m2 for g, x in q.items())
                         / sum(w[g] * x.n_elements for g, x in q.items())))


def run_meshstudy(case, outdir: Path, size_factors=(2.0, 1.41, 1.0), order: int = 1, cache_dir=None,
                  sector: bool = True) -> Path:
    """Run the study, write figures, data and ``meshstudy.html`` into ``outdir``; return its path."""
    factors = sorted((float(f) for f in size_factors), reverse=True)
    if len(factors) < 3:
        raise InputError("size_factors", tuple(size_factors), "at least three values (coarse to fine)")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    cache = Cache(cache_dir if cache_dir is not None else outdir / "cache")
    op = case.operating_point
    h, values, counts = [], {k: [] for k in KEY_OUTPUTS}, []
    copies = {g: case.gearset.teeth(g) for g in ("sun", "planet", "ring")} if sector else None
    for f in progress(factors, desc="mesh study", unit="mesh"):
        meshes = build_meshes(case.gearset, f, sector=sector)
        h.append(representative_size_m(meshes, copies))
        # whole-gear-equivalent element counts (a sector stands for z teeth)
        counts.append(sum(m.t.shape[1] * (copies or {}).get(g, 1) for g, m in meshes.items()))
        res = thermal_point(case, op, ChainSettings(size_factor=f, order=order, sector=sector), cache,
                            lambda m=meshes: m)
        for k, v in key_outputs(res).items():
            values[k].append(v)
    studies = {k: grid_convergence(h, values[k]) for k in KEY_OUTPUTS}
    np.savez(outdir / "meshstudy.npz", size_factor=np.array(factors), h_m=np.array(h),
             elements=np.array(counts), **{f"phi_{i}": np.array(values[k]) for i, k in enumerate(KEY_OUTPUTS)})
    ext = {k: s.extrapolated for k, s in studies.items() if s.extrapolated is not None}
    png = figures.convergence_plot(h, values, outdir, "meshstudy_loglog", extrapolated=ext)
    rep = Report("planetherm — mesh convergence study",
                 f"{case.title}; {rad_per_s_to_rpm(op.sun_speed_rad_per_s):.0f} rpm, {op.sun_torque_n_m:.0f} N·m; "
                 f"P{order} elements")
    rep.section("Method")
    rep.text(*docstring_paragraphs(__doc__.split("\n\n", 1)[1]))
    rep.section("Meshes")
    rep.table(["size factor", ("h", "mm"), "elements (sun + planet + ring)"] + list(KEY_OUTPUTS),
              [[f, hh * 1e3, n] + [values[k][i] for k in KEY_OUTPUTS]
               for i, (f, hh, n) in enumerate(zip(factors, h, counts))], fmt="{:.6g}")
    rep.section("Grid convergence (Celik et al. 2008, Table 1 layout)")
    headers, rows = celik_table(studies)
    rep.table(headers, rows, fmt="{:.5g}")
    notes = [f"{k}: {s.message}" for k, s in studies.items() if s.message]
    if notes:
        rep.text(*notes, note=True)
    rep.figure(png, "Relative difference to the Richardson extrapolation against the representative cell size "
               "(log–log), with slopes 1 and 2 for orientation.", svg_path=png.with_suffix(".svg"))
    return rep.write(outdir / "meshstudy.html")
