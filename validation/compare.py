"""FE against analytic thermal deformation along the meshing line (the study's Fig. 7).

At one operating point (default: the case's, 5000 rpm and 100 N·m for the reference case) the
thermal chain gives, on each loaded flank from root to tip, the flank-normal thermal
displacement from the scikit-fem thermoelastic solution and from the analytic model of
model.md §7 fed with the FE's radial temperature profile. The ring's FE model holds the outer wall
in the housing (at the case's housing temperature, [thermal_state]), as the study's ANSYS run did.
Two analytic ring models are shown: the study's, with a free outer face (claim D1 is judged on it,
as the study did), and the ring held by its housing — the model that backlash, stiffness and the
thermal transmission error use.

The plane models are then judged against 3D, as the study's FE was 3D: each gear's plane mesh
extruded over the face width (:mod:`planetherm.validation.model3d`; end faces as real
convecting boundaries, the ring's outer wall clamped in all three directions like ANSYS's fixed
support, or held radially only). Side by side per loaded flank: plane stress, plane strain and
3D (mean over the face width and mid-plane), all on the same plane mesh, each with its own heat
solution and analytic–FE loop; the plane models' error is relative to the 3D width mean. D1 is
judged against the plane-stress FE and against the 3D FE, each with the analytic model fed by
that FE's temperature profile.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from planetherm.case import rad_per_s_to_rpm
from planetherm.validation import figures
from planetherm.validation import claims
from planetherm.validation.cache import Cache
from planetherm.validation.chain_result import from_flat, to_flat
from planetherm.validation.model3d import PlaneStrainFE
from planetherm.validation.report_html import Report, docstring_paragraphs
from planetherm.validation.thermal_chain import LOADED_FLANKS, ChainSettings, thermal_chain
from planetherm.validation.thermal_sweep import CHAIN_VERSION, _inputs, build_meshes, thermal_point

__all__ = ["deformation_rows", "deformation_panels", "run_compare", "FLANK_TITLES", "sector_rows",
           "model_rows", "model_temperature_rows", "temperature_rows", "d1_results", "plane_vs_3d",
           "MODEL_HEADERS"]

FLANK_TITLES = {("sun", "drive_flank"): "sun (planet side)",
                ("planet", "drive_flank"): "planet, sun-side flank",
                ("planet", "coast_flank"): "planet, ring-side flank",
                ("ring", "drive_flank"): "ring (analytic: the study's free ring)"}

# "largest": the signed value of largest magnitude (the ring's flank moves away from its mate, < 0)
HEADERS = ["flank", ("FE largest", "µm"), ("analytic largest", "µm"), ("max |difference|", "µm"),
           ("mean |difference|", "µm"), ("max relative difference", "%"), ("mean relative difference", "%"),
           "both rise root → tip", "analytic ≥ FE"]


def _flanks():
    return [(g, name) for g in ("sun", "planet", "ring") for name in LOADED_FLANKS[g]]


def _root_to_tip(gear, r, *arrays):
    """Order samples from root to tip (ring teeth point inward: decreasing radius)."""
    order = np.argsort(-r) if gear == "ring" else np.argsort(r)
    return (r[order],) + tuple(np.asarray(a)[order] for a in arrays)


def _flank(res, g, name):
    return res.gears[g].loaded_flanks[name]


def largest_magnitude(v) -> float:
    """The signed entry of largest magnitude."""
    return float(v[np.argmax(np.abs(v))])


def deformation_rows(res) -> list[list]:
    """One table row per loaded flank of a :class:`ChainResult`: FE vs analytic flank-normal
    thermal displacement."""
    rows = []
    for g, name in _flanks():
        fl = _flank(res, g, name)
        r, fe, an = _root_to_tip(g, fl.radius_m, fl.fe_normal_displacement_m, fl.analytic_normal_displacement_m)
        diff = an - fe
        scale = np.max(np.abs(fe))
        rise = bool(np.all(np.diff(fe) >= -1e-3 * scale) and np.all(np.diff(an) >= -1e-3 * scale))
        rows.append([FLANK_TITLES[(g, name)], largest_magnitude(fe) * 1e6, largest_magnitude(an) * 1e6,
                     np.max(np.abs(diff)) * 1e6,
                     np.mean(np.abs(diff)) * 1e6, 100 * np.max(np.abs(diff)) / scale,
                     100 * np.mean(np.abs(diff)) / scale, "yes" if rise else "no",
                     "yes" if np.all(diff >= 0) else f"no ({100 * np.mean(diff >= 0):.0f} % of points)"])
        if g == "ring":
            an_fixed = _root_to_tip(g, fl.radius_m, fl.analytic_held_normal_displacement_m)[1]
            d2 = an_fixed - fe
            rows.append(["ring (analytic: held by the housing)", largest_magnitude(fe) * 1e6, largest_magnitude(an_fixed) * 1e6,
                         np.max(np.abs(d2)) * 1e6, np.mean(np.abs(d2)) * 1e6,
                         100 * np.max(np.abs(d2)) / scale, 100 * np.mean(np.abs(d2)) / scale, "–",
                         "yes" if np.all(d2 >= 0) else f"no ({100 * np.mean(d2 >= 0):.0f} % of points)"])
    return rows


def deformation_panels(res) -> list[dict]:
    """Plot panels (distance from the root along the radius, FE, analytic) for every loaded flank."""
    panels = []
    for g, name in _flanks():
        fl = _flank(res, g, name)
        r, fe, an = _root_to_tip(g, fl.radius_m, fl.fe_normal_displacement_m, fl.analytic_normal_displacement_m)
        panels.append({"title": FLANK_TITLES[(g, name)], "x": np.abs(r - r[0]), "fe": fe, "analytic": an,
                       "xlabel": "radial distance from the start of the involute (mm)"})
    return panels


#: Figures of the chain compared between the sector model and the whole gears (``--full``):
#: scalars, and the maxima of the per-position arrays along the lines of action.
def _sector_keys():
    gears, out = ("sun", "planet", "ring"), []
    for field in ("pitch_temperature_k", "max_temperature_k", "flank_mean_temperature_k"):
        out += [(f"{g} {field}", lambda r, g=g, f=field: getattr(r.gears[g], f)) for g in gears]
    out += [("sun bore_temperature_k", lambda r: r.gears["sun"].bore_temperature_k),
            ("planet bore_temperature_k", lambda r: r.gears["planet"].bore_temperature_k),
            ("ring outer_temperature_k", lambda r: r.gears["ring"].outer_temperature_k)]
    for field in ("tip_radial_displacement_m", "von_mises_max_pa", "heat_in_w_per_m"):
        out += [(f"{g} {field}", lambda r, g=g, f=field: getattr(r.gears[g], f)) for g in gears]
    for m in ("sun_planet", "planet_ring"):
        out += [(f"{m} {field}", lambda r, m=m, f=field: getattr(r.meshes[m], f))
                for field in ("backlash_change_m", "stiffness_coupled_n_per_m", "contact_temperature_k",
                              "thermal_displacement_m")]
    return out


SECTOR_KEYS = _sector_keys()


def sector_rows(sector, full) -> list[list]:
    """Rows (figure, sector value, whole-gear value, relative difference) for :data:`SECTOR_KEYS`
    ((label, getter of a :class:`ChainResult`) pairs)."""
    rows = []
    for key, get in SECTOR_KEYS:
        a, b = np.asarray(get(sector), dtype=float), np.asarray(get(full), dtype=float)
        if a.ndim:  # per-position arrays: the largest magnitude and the largest difference
            va, vb = largest_magnitude(a), largest_magnitude(b)
            diff = float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))
            key = f"max |{key}|"
        else:
            va, vb = float(a), float(b)
            diff = abs(va - vb) / max(abs(vb), 1e-300)
        rows.append([key, va, vb, diff])
    return rows


MODEL_HEADERS = ["flank", ("plane stress", "µm"), ("plane strain", "µm"), ("3D, width mean", "µm"),
                 ("3D, mid-plane", "µm"), ("plane stress − 3D", "%"), ("plane strain − 3D", "%"),
                 ("3D solve", "s")]


MODEL_TITLES = {**FLANK_TITLES, ("ring", "drive_flank"): "ring"}


def _flank_max(res, g, name, mid_plane=False):
    """The signed FE flank-normal displacement of largest magnitude along the flank (m)."""
    fl = _flank(res, g, name)
    return largest_magnitude(np.asarray(fl.fe_mid_plane_normal_displacement_m if mid_plane
                                        else fl.fe_normal_displacement_m))


def plane_vs_3d(stress, strain, solid) -> dict:
    """Relative error (%) of the plane models against the 3D width mean, per loaded flank:
    the largest flank-normal displacement difference over the flank, relative to the 3D maximum
    (all three on the same plane mesh, so the samples coincide)."""
    out = {}
    for g, name in _flanks():
        tag = f"{g}_{name}"
        ref = _flank(solid, g, name).fe_normal_displacement_m
        scale = np.max(np.abs(ref))
        out[tag] = {m: float(100 * np.max(np.abs(_flank(res, g, name).fe_normal_displacement_m - ref)) / scale)
                    for m, res in (("stress", stress), ("strain", strain))}
    return out


def model_rows(stress, strain, solid) -> list[list]:
    """One row per loaded flank: maxima of the flank-normal thermal displacement of the three
    models and the plane models' error against 3D (:func:`plane_vs_3d`)."""
    err = plane_vs_3d(stress, strain, solid)
    rows = []
    for g, name in _flanks():
        tag = f"{g}_{name}"
        seconds = solid.gears[g].fe3d_seconds
        rows.append([MODEL_TITLES[(g, name)], _flank_max(stress, g, name) * 1e6, _flank_max(strain, g, name) * 1e6,
                     _flank_max(solid, g, name) * 1e6, _flank_max(solid, g, name, mid_plane=True) * 1e6,
                     err[tag]["stress"], err[tag]["strain"], float("nan") if seconds is None else seconds])
    return rows


def temperature_rows(res) -> list[list]:
    """One row per gear of a :class:`ChainResult`: pitch-circle, largest and loaded-flank mean
    temperature (°C)."""
    return [[g, gr.pitch_temperature_k - 273.15, gr.max_temperature_k - 273.15,
             gr.flank_mean_temperature_k - 273.15] for g, gr in res.gears.items()]


def model_temperature_rows(plane, solid, t_oil_k: float) -> list[list]:
    """Temperatures (°C) of the plane (2.5D) and 3D heat models and their difference as a share
    of the 3D rise above the oil inlet ``t_oil_k``: on the loaded flanks and the pitch circle
    (3D: width means) and the largest anywhere (3D: in the volume, end-face corners included)."""
    rows = []
    for g in ("sun", "planet", "ring"):
        for where, label in (("flank_mean", "loaded flanks"), ("pitch", "pitch circle"),
                             ("max", "largest anywhere")):
            a, b = plane.gears[g].circle_temperature_k(where), solid.gears[g].circle_temperature_k(where)
            rows.append([g, label, a - 273.15, b - 273.15,
                         100 * (a - b) / (b - t_oil_k) if b != t_oil_k else float("nan")])
    return rows


def d1_results(res) -> "claims.ClaimResult":
    """Claim D1 on one chain result (ring, analytic against FE, root → tip)."""
    ring = _flank(res, "ring", "drive_flank")
    r = ring.radius_m
    order = np.argsort(-r)  # ring root (large r) → tip
    return claims.check_d1(np.abs(r[order] - r[order][0]), ring.analytic_normal_displacement_m[order],
                           ring.fe_normal_displacement_m[order])


def model_results(case, op, size_factor: float, layers: int, ring_mounting: str, cache: Cache,
                  sector: bool = True) -> tuple:
    """(plane stress, plane strain, 3D) chain results on the meshes of ``size_factor`` (cached):
    one tooth pitch per gear with rotational periodicity (``sector``, the default; 3D: the plane
    sector extruded) or the whole gears."""
    meshes = {}

    def get():
        if not meshes:
            meshes.update(build_meshes(case.gearset, size_factor, sector=sector))
        return meshes

    stress = thermal_point(case, op, ChainSettings(size_factor=size_factor, sector=sector), cache, get)
    strain_settings = ChainSettings(size_factor=size_factor, sector=sector)
    strain = from_flat(cache.get_or_compute(
        "thermal_chain_plane_strain", _inputs(case, op, strain_settings),
        lambda: to_flat(thermal_chain(case, op, get(), strain_settings, fe=PlaneStrainFE())), version=CHAIN_VERSION))
    solid = thermal_point(case, op, ChainSettings(size_factor=size_factor, model="3d", layers=layers,
                                                  ring_mounting=ring_mounting, sector=sector), cache, get)
    return stress, strain, solid


def run_compare(case, outdir: Path, size_factor: float = 1.0, cache_dir=None, full: bool = False, *,
                size_factor_3d: float | None = None, layers: int = 6, ring_mounting: str = "clamped",
                with_3d: bool = True) -> Path:
    """Write the compare report (HTML + figures + npz) into ``outdir``; return the HTML path.

    The chain runs on sector models (one tooth pitch, cyclic symmetry); ``full`` runs it on the
    whole gears as well and reports how the two agree. The plane-vs-3D part runs plane stress,
    plane strain and 3D on the sector meshes of ``size_factor_3d`` (default
    ``max(size_factor, 2)``; the 3D sector is the plane one extruded) with ``layers`` layers and
    the ring's outer wall ``ring_mounting`` ("clamped" or "radial"); ``with_3d=False`` skips it.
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
    np.savez(outdir / "compare.npz", **{k: np.asarray(v) for k, v in to_flat(res).items()})
    png = figures.deformation_comparison(deformation_panels(res), outdir, "deformation_fe_vs_analytic")
    rep = Report("planetherm — FE against analytic thermal deformation",
                 f"{case.title}; {rad_per_s_to_rpm(op.sun_speed_rad_per_s):.0f} rpm, {op.sun_torque_n_m:.0f} N·m, "
                 f"size factor {size_factor:g}")
    rep.section("What is compared")
    rep.text(*docstring_paragraphs(__doc__.split("\n\n", 1)[1]))
    rep.section("Differences")
    rep.table(HEADERS, deformation_rows(res),
              caption="Flank-normal thermal displacement (toward the mate), FE vs analytic; relative to the largest |FE|")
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
    rep.table(["gear", ("pitch circle", "°C"), ("max", "°C"), ("flank mean", "°C")], temperature_rows(res))
    if with_3d:
        sf3 = max(size_factor, 2.0) if size_factor_3d is None else size_factor_3d
        stress, strain, solid = model_results(case, op, sf3, layers, ring_mounting, cache)
        np.savez(outdir / "compare_3d.npz", **{f"{m}:{k}": np.asarray(v) for m, res in
                                               (("stress", stress), ("strain", strain), ("3d", solid))
                                               for k, v in to_flat(res).items()})
        mount = {"clamped": "clamped in all three directions (fixed support)",
                 "radial": "held radially only (axial and circumferential motion free)"}[ring_mounting]
        rep.section("Plane models against 3D")
        rep.text(f"All three models on the sector meshes (one tooth pitch per gear, rotational periodicity) of "
                 f"size factor {sf3:g}; 3D: the plane sector extruded into {layers} layers over the "
                 f"{case.gearset.face_width_m * 1e3:g} mm face width, graded toward the end faces; ring outer "
                 f"wall {mount}. '3D solve' is the wall-clock time of the gear's 3D solves (every heat "
                 "solve of the analytic–FE loop and the thermoelastic one).")
        rep.table(MODEL_HEADERS, model_rows(stress, strain, solid),
                  caption="Flank-normal thermal displacement of largest magnitude of each model; plane error = "
                          "largest difference from the 3D width mean along the flank, relative to the 3D maximum")
        rep.table(["gear", "where", ("2.5D plane", "°C"), ("3D", "°C"), ("2.5D − 3D", "% of the rise")],
                  model_temperature_rows(stress, solid, case.lubricant.inlet_temperature_k),
                  caption="Temperatures: plane model with the end-face sink against 3D with convecting "
                          "end faces")
        rows = []
        for label, res in (("plane-stress FE", stress), ("3D FE (width mean)", solid)):
            d1 = d1_results(res)
            rows.append([label, d1.verdict, d1.evidence])
        rep.table(["D1 judged against", "verdict", "detail"], rows,
                  caption="D1 (analytic ring deformation follows the FE, rising root → tip, slightly above "
                          "it) against each FE model, the analytic model fed by that model's temperatures")
    return rep.write(outdir / "compare.html")
