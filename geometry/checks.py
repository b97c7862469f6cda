"""Assembly, undercut, pointed-tooth and interference checks of a planetary gear set.

Each check returns a :class:`Check`; :func:`check_gearset` raises :class:`InputError` on the first
failure. Sources: assembly conditions, Müller, *Epicyclic Drive Trains* (1982) ch. 2; undercut
limit of rack generation, ISO 21771 §4.2 / Niemann & Winter vol. II §21.2; minimum tip land
0.2 m (common design rule, Niemann & Winter §21.4); internal-gear interferences after Colbourne,
*The Geometry of Involute Gears* (1987) ch. 8.
"""
from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from planetherm.errors import InputError
from .involute import gear_radii, mesh_geometry, tooth_thickness

__all__ = ["Check", "geometry_checks", "check_gearset"]


@dataclass(frozen=True)
class Check:
    """Outcome of one geometric check: ``margin`` ≥ 0 passes; ``field``/``value`` name the culprit."""

    name: str
    passed: bool
    detail: str
    field: str = ""
    value: object = None
    allowed: str = ""
    severity: str = "error"  # "error" stops construction; "warning" is reported only


def geometry_checks(gs) -> list[Check]:
    """Run every check on gear set ``gs`` in a fixed order; the list stops at a fatal failure."""
    out: list[Check] = []
    m = gs.module_m
    shifted = any(gs.shift(g) != 0.0 for g in ("sun", "planet", "ring"))
    z_ok = gs.z_ring == gs.z_sun + 2 * gs.z_planet
    if not shifted:
        out.append(Check("coaxial: z_r = z_s + 2 z_p", z_ok,
                         f"z_r = {gs.z_ring}, z_s + 2 z_p = {gs.z_sun + 2 * gs.z_planet}",
                         "gearset.z_ring", gs.z_ring,
                         f"= z_s + 2 z_p = {gs.z_sun + 2 * gs.z_planet} when no profile shift is given"))
        if not z_ok:
            return out
    # an internal gear's tip circle must lie outside its base circle, or the ring has no
    # involute to contact (small pressure angles with many ring teeth)
    rr0 = gear_radii(gs, "ring")
    if rr0.tip_m <= rr0.base_m:
        out.append(Check("ring: tip circle outside the base circle", False,
                         f"ring tip radius {rr0.tip_m * 1e3:.3f} mm <= base radius {rr0.base_m * 1e3:.3f} mm",
                         "gearset.pressure_angle_rad", gs.pressure_angle_rad,
                         "a larger pressure angle (or a smaller ring addendum / positive x_ring)"))
        return out
    try:
        sp, pr = mesh_geometry(gs, "sun_planet"), mesh_geometry(gs, "planet_ring")
    except (InputError, ValueError) as exc:
        out.append(Check("operating centre distances", False, str(exc), "gearset.x_planet",
                         gs.x_planet, "shifts that mesh"))
        return out
    da = abs(sp.centre_distance_m - pr.centre_distance_m)
    out.append(Check("coaxial: equal operating centre distances", da <= 1e-6 * m,
                     f"a'_sp = {sp.centre_distance_m * 1e3:.6f} mm, a'_pr = {pr.centre_distance_m * 1e3:.6f} mm",
                     "gearset.x_ring", gs.x_ring,
                     f"a shift that gives a'_pr = a'_sp (difference now {da * 1e3:.4g} mm)"))
    if da > 1e-6 * m:
        return out
    q = (gs.z_sun + gs.z_ring) / gs.n_planets
    out.append(Check("equal spacing: (z_s + z_r)/N integer", float(q).is_integer(),
                     f"(z_s + z_r)/N = {q:g}", "gearset.n_planets", gs.n_planets,
                     f"a divisor of z_s + z_r = {gs.z_sun + gs.z_ring}"))
    ra_p = gear_radii(gs, "planet").tip_m
    if gs.n_planets > 1:
        gap = 2 * sp.centre_distance_m * math.sin(math.pi / gs.n_planets) - 2 * ra_p
        n_max = int(math.pi / math.asin(min(1.0, ra_p / sp.centre_distance_m)))
        out.append(Check("neighbouring planets' tips clear", gap > 0.0,
                         f"tip gap {gap * 1e3:.3f} mm", "gearset.n_planets", gs.n_planets,
                         f"<= {n_max} for these planets"))
    for g in ("sun", "planet"):
        rad = gear_radii(gs, g)
        # rack flank's lowest generating point must not pass the interference point (r sin²α below pitch line)
        need = m * (gs.dedendum_coef - gs.root_fillet_coef * (1 - math.sin(gs.pressure_angle_rad)) - gs.shift(g))
        have = rad.pitch_m * math.sin(gs.pressure_angle_rad) ** 2
        x_min = gs.dedendum_coef - gs.root_fillet_coef * (1 - math.sin(gs.pressure_angle_rad)) - have / m
        out.append(Check(f"{g}: no undercut", need <= have + 1e-12,
                         f"generating depth {need * 1e3:.3f} mm vs limit {have * 1e3:.3f} mm",
                         f"gearset.x_{g}", gs.shift(g), f">= {x_min:.3f} (or more teeth)"))
    for g in ("sun", "planet", "ring"):
        rad = gear_radii(gs, g)
        if rad.tip_m <= rad.base_m:
            out.append(Check(f"{g}: tip on the involute", False,
                             f"tip radius {rad.tip_m * 1e3:.3f} mm <= base radius {rad.base_m * 1e3:.3f} mm",
                             f"gearset.x_{g}", gs.shift(g), "a shift that puts the tip outside the base circle"))
            return out
        land = float(tooth_thickness(gs, g, rad.tip_m))
        out.append(Check(f"{g}: tip land >= 0.2 m", land >= 0.2 * m,
                         f"tip land {land * 1e3:.3f} mm ({land / m:.2f} m)", f"gearset.x_{g}", gs.shift(g),
                         "a smaller shift or addendum (tip land below 0.2 m: pointed tooth)"))
    for mg in (sp, pr):
        out.append(Check(f"{mg.name}: contact within N1N2 (involute interference)",
                         mg.s_a_m >= 0.0 and mg.s_e_m <= mg.loa_length_m + (1e9 if mg.internal else 0.0),
                         f"s_A = {mg.s_a_m * 1e3:.3f} mm, s_E = {mg.s_e_m * 1e3:.3f} mm, N1N2 = {mg.loa_length_m * 1e3:.3f} mm",
                         "gearset.addendum_coef", gs.addendum_coef, "a smaller addendum or other shifts"))
        out.append(Check(f"{mg.name}: contact ratio >= 1", mg.contact_ratio >= 1.0,
                         f"epsilon_alpha = {mg.contact_ratio:.4f}", "gearset.addendum_coef",
                         gs.addendum_coef, "values that give a contact ratio of at least 1"))
    rr = gear_radii(gs, "ring")
    r_end = float(pr.radius_2(pr.s_e_m))
    # form radius of the ring as its shaper cutter generates it (geometry/profile.py)
    from .profile import half_tooth

    try:
        form_r = half_tooth(gs, "ring").form_radius_m
    except InputError as exc:
        out.append(Check("ring: generated by its shaper cutter", False, str(exc), exc.field, exc.value, exc.allowed))
        return out
    out.append(Check("planet_ring: planet tip within the ring's involute (tip interference)",
                     r_end <= form_r, f"ring radius at E {r_end * 1e3:.3f} mm vs ring form radius "
                     f"{form_r * 1e3:.3f} mm", "gearset.x_planet", gs.x_planet, "a smaller planet addendum"))
    for mg in (sp, pr):
        for k, gear, radius in ((1, mg.gear_1, float(mg.radius_1(mg.s_a_m))),
                                (2, mg.gear_2, float(mg.radius_2(mg.s_e_m)))):
            if gear == "ring":
                continue  # the ring's lowest contact is checked above (tip interference)
            form = half_tooth(gs, gear).form_radius_m
            out.append(Check(f"{mg.name}: contact on the {gear}'s involute, above its form radius",
                             radius >= form - 1e-9,
                             f"lowest contact radius {radius * 1e3:.3f} mm, form radius {form * 1e3:.3f} mm"
                             + ("" if radius >= form - 1e-9 else
                                f"; the mate's tip works {1e3 * (form - radius):.3f} mm into the root fillet "
                                "(non-conjugate contact: shorten the mate's addendum or add tip relief)"),
                             "gearset.addendum_coef", gs.addendum_coef, "a contact that stays on the involute",
                             severity="warning"))
    pen = _trochoid_penetration(gs, pr)
    out.append(Check("planet_ring: no trochoid (tip-corner) interference", pen <= 1e-4 * m,
                     f"largest tip-corner penetration {pen * 1e6:.3f} um", "gearset.z_planet",
                     gs.z_planet, "a larger tooth-count difference z_r − z_p or shorter teeth"))
    for g, bore in (("sun", gs.bore_radius_sun_m), ("planet", gs.bore_radius_planet_m)):
        rf = gear_radii(gs, g).root_m
        out.append(Check(f"{g}: bore inside the root circle", bore < rf - m,
                         f"bore {bore * 1e3:.3f} mm, root {rf * 1e3:.3f} mm",
                         f"gearset.bore_radius_{g}_m", bore, f"< root radius − m = {(rf - m) * 1e3:.3f} mm"))
    out.append(Check("ring: rim outside the root circle", gs.ring_outer_radius_m > rr.root_m + m,
                     f"outer {gs.ring_outer_radius_m * 1e3:.3f} mm, root {rr.root_m * 1e3:.3f} mm",
                     "gearset.ring_outer_radius_m", gs.ring_outer_radius_m,
                     f"> ring root radius + m = {(rr.root_m + m) * 1e3:.3f} mm"))
    return out


def _trochoid_penetration(gs, pr, n_steps: int = 240) -> float:
    from .profile import half_tooth

    """Largest depth (m) by which a planet tip corner enters a ring tooth during a mesh pass.

    Fixed centres, ring centre at the origin, planet centre at (a', 0); in the symmetric start
    position a planet tooth space and a ring tooth are centred on the +x axis. The planet turns by
    θ_1, the ring by θ_1 z_1/z_2 in the same sense. Both tip corners of every planet tooth are
    tracked in the ring frame over one planet pitch; a corner inside the ring tooth's thickness
    (between ring tip and ring form radius) counts as penetration. The design thickness
    allowances are kept (they centre the teeth in the symmetric position).
    """
    g0 = gs
    z1, z2, a = gs.z_planet, gs.z_ring, pr.centre_distance_m
    rp, rr = gear_radii(g0, "planet"), gear_radii(g0, "ring")
    half_tip = float(tooth_thickness(g0, "planet", rp.tip_m)) / (2 * rp.tip_m)
    form_r = half_tooth(gs, "ring").form_radius_m
    # every planet tooth over one planet pitch of rotation covers every relative position
    th1 = np.linspace(0.0, 2 * np.pi / z1, n_steps, endpoint=False)[:, None]
    k = np.arange(z1)[None, :]
    centres = th1 + np.pi / z1 + 2 * np.pi * k / z1
    worst = 0.0
    for sgn in (-1.0, 1.0):
        phi = centres + sgn * half_tip
        x = a + rp.tip_m * np.cos(phi)
        y = rp.tip_m * np.sin(phi)
        R = np.hypot(x, y)
        ang = np.arctan2(y, x) - th1 * z1 / z2  # into the ring frame
        pitch = 2 * np.pi / z2
        d = np.abs((ang + pitch / 2) % pitch - pitch / 2)
        inside = (R > rr.tip_m) & (R < form_r)
        if np.any(inside):
            half = tooth_thickness(g0, "ring", R[inside]) / (2 * R[inside])
            worst = max(worst, float(np.max((half - d[inside]) * R[inside], initial=0.0)))
    return worst


def check_gearset(gs) -> None:
    """Raise :class:`InputError` naming field, value and allowed range at the first failed check."""
    for c in geometry_checks(gs):
        if not c.passed and c.severity == "error":
            raise InputError(c.field, c.value, c.allowed, hint=f"Check '{c.name}' failed: {c.detail}.")
