"""FE against analytic thermal deformation along the meshing line (the study's Fig. 7).

At one operating point (default: the case's, 5000 rpm and 100 N·m for the reference case) the
thermal chain gives, on each loaded flank from root to tip, the flank-normal thermal
displacement from the scikit-fem thermoelastic solution and from the analytic model of
model.md §7 fed with the FE's radial temperature profile. The ring's FE model holds the outer wall
in the housing (at the case's housing temperature, [thermal_state]), as the study's ANSYS run did.
Two analytic ring models are shown: the study's, with a free outer face (claim D1 is judged on it,
as the study did), and the ring held by its housing — the model that backlash, stiffness and the
thermal transmission error use.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from planetherm.case import rad_per_s_to_rpm
from planetherm.validation import figures
from planetherm.validation.cache import Cache
from planetherm.validation.report_html import Report, docstring_paragraphs
from planetherm.validation.thermal_chain import LOADED_FLANKS, ChainSettings
from planetherm.validation.thermal_sweep import build_meshes, thermal_point

__all__ = ["deformation_rows", "deformation_panels", "run_compare", "FLANK_TITLES", "sector_rows"]

FLANK_TITLES = {("sun", "drive_flank"): "sun (planet side)",
                ("planet", "drive_flank"): "planet, sun-side flank",
                ("planet", "coast_flank"): "planet, ring-side flank",
                ("ring", "drive_flank"): "ring (analytic: the study's free ring)"}

HEADERS = ["flank", ("FE max", "µm"), ("analytic max", "µm"), ("max |difference|", "µm"),
           ("mean |difference|", "µm"), ("max relative difference", "%"), ("mean relative difference", "%"),
           "both rise root → tip", "analytic ≥ FE"]


def _flanks():
    return [(g, name) for g in ("sun", "planet", "ring") for name in LOADED_FLANKS[g]]


def _root_to_tip(gear, r, *arrays):
    """Order samples from root to tip (ring teeth point inward: decreasing radius)."""
    order = np.argsort(-r) if gear == "ring" else np.argsort(r)
    return (r[order],) + tuple(np.asarray(a)[order] for a in arrays)


def deformation_rows(res: dict) -> list[list]:
    """One table row per loaded flank: FE vs analytic flank-normal thermal displacement."""
    rows = []
    for g, name in _flanks():
        tag = f"{g}_{name}"
        r, fe, an = _root_to_tip(g, res[f"flank_r_{tag}"], res[f"fe_dn_{tag}"], res[f"an_dn_{tag}"])
        diff = an - fe
        scale = np.max(np.abs(fe))
        rise = bool(np.all(np.diff(fe) >= -1e-3 * scale) and np.all(np.diff(an) >= -1e-3 * scale))
        rows.append([FLANK_TITLES[(g, name)], fe.max() * 1e6, an.max() * 1e6, np.max(np.abs(diff)) * 1e6,
                     np.mean(np.abs(diff)) * 1e6, 100 * np.max(np.abs(diff)) / scale,
                     100 * np.mean(np.abs(diff)) / scale, "yes" if rise else "no",
                     "yes" if np.all(diff >= 0) else f"no ({100 * np.mean(diff >= 0):.0f} % of points)"])
        if g == "ring":
            an_fixed = _root_to_tip(g, res[f"flank_r_{tag}"], res[f"an_held_dn_{tag}"])[1]
            d2 = an_fixed - fe
            rows.append(["ring (analytic: held by the housing)", fe.max() * 1e6, an_fixed.max() * 1e6,
                         np.max(np.abs(d2)) * 1e6, np.mean(np.abs(d2)) * 1e6,
                         100 * np.max(np.abs(d2)) / scale, 100 * np.mean(np.abs(d2)) / scale, "–",
                         "yes" if np.all(d2 >= 0) else f"no ({100 * np.mean(d2 >= 0):.0f} % of points)"])
    return rows


def deformation_panels(res: dict) -> list[dict]:
    """Plot panels (distance from the root along the radius, FE, analytic) for every loaded flank."""
    panels = []
    for g, name in _flanks():
        tag = f"{g}_{name}"
        r, fe, an = _root_to_tip(g, res[f"flank_r_{tag}"], res[f"fe_dn_{tag}"], res[f"an_dn_{tag}"])
        panels.append({"title": FLANK_TITLES[(g, name)], "x": np.abs(r - r[0]), "fe": fe, "analytic": an,
                       "xlabel": "radial distance from the start of the involute (mm)"})
    return panels


#: Figures of the chain compared between the sector model and the whole gears (``--full``):
#: scalars, and the maxima of the per-position arrays along the lines of action.
SECTOR_KEYS = ([f"T_{g}_{w}" for g in ("sun", "planet", "ring") for w in ("pitch", "max", "flank_mean")]
               + ["T_sun_bore", "T_planet_bore", "T_ring_outer"]
               + [f"fe_ur_{g}_tip" for g in ("sun", "planet", "ring")]
               + [f"von_mises_{g}_max_pa" for g in ("sun", "planet", "ring")]
               + [f"heat_in_{g}_w_per_m" for g in ("sun", "planet", "ring")]
               + [f"{k}_{m}" for m in ("sp", "pr") for k in ("dj", "kc", "contact_T", "delta_t")])


def sector_rows(sector: dict, full: dict) -> list[list]:
    """Rows (figure, sector value, whole-gear value, relative difference) for :data:`SECTOR_KEYS`."""
    rows = []
    for key in SECTOR_KEYS:
        a, b = np.asarray(sector[key], dtype=float), np.asarray(full[key], dtype=float)
        if a.ndim:  # per-position arrays: the largest magnitude and the largest difference
            va, vb = float(a[np.argmax(np.abs(a))]), float(b[np.argmax(np.abs(b))])
            diff = float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))
            key = f"max |{key}|"
        else:
            va, vb = float(a), float(b)
            diff = abs(va - vb) / max(abs(vb), 1e-300)
        rows.append([key, va, vb, diff])
    return rows


def run_compare(case, outdir: Path, size_factor: float = 1.0, cache_dir=None, full: bool = False) -> Path:
    """Write the compare report (HTML + figures + npz) into ``outdir``; return the HTML path.

    The chain runs on sector models (one tooth pitch, cyclic symmetry); ``full`` runs it on the
    whole gears as well and reports how the two agree.
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    settings = ChainSettings(size_factor=size_factor)
    cache = Cache(cache_dir if cache_dir is not None else outdir / "cache")
    op = case.operating_point
    res = thermal_point(case, op, settings, cache,
                        lambda: build_meshes(case.gearset, size_factor, sector=settings.sector))
    whole = None
    if full:
        s_full = ChainSettings(size_factor=size_factor, sector=False)
        whole = thermal_point(case, op, s_full, cache,
                              lambda: build_meshes(case.gearset, size_factor, sector=False))
    np.savez(outdir / "compare.npz", **{k: np.asarray(v) for k, v in res.items()})
    png = figures.deformation_comparison(deformation_panels(res), outdir, "deformation_fe_vs_analytic")
    rep = Report("planetherm — FE against analytic thermal deformation",
                 f"{case.title}; {rad_per_s_to_rpm(op.sun_speed_rad_per_s):.0f} rpm, {op.sun_torque_n_m:.0f} N·m, "
                 f"size factor {size_factor:g}")
    rep.section("What is compared")
    rep.text(*docstring_paragraphs(__doc__.split("\n\n", 1)[1]))
    rep.section("Differences")
    rep.table(HEADERS, deformation_rows(res),
              caption="Flank-normal thermal displacement (toward the mate), FE vs analytic; relative to the FE maximum")
    rep.figure(png, "Thermal deformation along the loaded flanks, root → tip (the study's Fig. 7 is the ring panel)",
               svg_path=png.with_suffix(".svg"))
    if whole is not None:
        rows = sector_rows(res, whole)
        rep.section("Sector model against the whole gears")
        rep.text("Every gear is solved on one tooth pitch with rotational periodicity (the flank loads "
                 "are the same on every tooth) and, here, also on the whole gear built from the same "
                 f"rotated sector mesh. Largest relative difference: {max(r[3] for r in rows):.2e}.")
        rep.table(["figure (SI)", "sector", "whole gear", "relative difference"], rows, fmt="{:.6g}")
    rep.section("Temperatures")
    rep.table(["gear", ("pitch circle", "°C"), ("max", "°C"), ("flank mean", "°C")],
              [[g, res[f"T_{g}_pitch"] - 273.15, res[f"T_{g}_max"] - 273.15, res[f"T_{g}_flank_mean"] - 273.15]
               for g in ("sun", "planet", "ring")])
    return rep.write(outdir / "compare.html")
