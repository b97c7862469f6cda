"""Pictures of the FE fields for the report: temperature and deformed shape of each gear, and the
meshed set coloured by temperature (matplotlib ``tripcolor``; mm, °C, µm on the axes).

Input is the reference point's fields as :func:`planetherm.validation.fields.load_fields` gives
them. The set picture places the one modelled planet's field at every planet position (the
planets carry equal loads in the thermal model) with the pose of :func:`planetherm.geometry.plot_set.set_pose`.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from planetherm.validation.figures import ZERO_C, _plt


def save(fig, outdir, stem) -> Path:
    """Write ``stem``.png only and close the figure: an SVG of a million-triangle field would
    only embed the same raster again, at twice the drawing time. Returns the PNG path."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    png = outdir / f"{stem}.png"
    fig.savefig(png, bbox_inches="tight")
    _plt().close(fig)
    return png


__all__ = ["temperature_maps", "deformed_maps", "set_temperature_map", "field_figures",
           "add_field_section", "deformation_scale"]

GEARS = ("sun", "planet", "ring")


def _boundary_edges(tri):
    """Edges (k, 2) of a triangulation that belong to one triangle only (the outline)."""
    e = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    uniq, count = np.unique(e, axis=0, return_counts=True)
    return uniq[count == 1]


def _outline(ax, xy_mm, tri, **kw):
    from matplotlib.collections import LineCollection

    # a gear tiled from sector copies has each cut node twice: merge coincident nodes first, so
    # the cuts do not show as outline
    _, ident = np.unique(np.round(xy_mm, 3), axis=0, return_inverse=True)  # 1 µm: far below any element
    e = _boundary_edges(ident.ravel()[tri])
    first = np.zeros(ident.max() + 1, dtype=np.int64)
    first[ident.ravel()] = np.arange(len(ident.ravel()))
    e = first[e]
    ax.add_collection(LineCollection(np.stack([xy_mm[e[:, 0]], xy_mm[e[:, 1]]], axis=1), **kw))


def deformation_scale(points_m, displacement_m, fraction: float = 0.04) -> float:
    """Magnification that draws the largest displacement as ``fraction`` of the part's size."""
    size = float(np.max(np.hypot(points_m[:, 0], points_m[:, 1])))
    umax = float(np.max(np.hypot(displacement_m[:, 0], displacement_m[:, 1])))
    if umax == 0.0:
        return 1.0
    raw = fraction * size / umax
    decade = 10.0 ** math.floor(math.log10(raw))
    mant = raw / decade
    return decade * (5 if mant >= 5 else 2 if mant >= 2 else 1)  # a round 1-2-5 factor


def temperature_maps(fields: dict, outdir, stem: str = "fe_temperature_maps", title: str = "") -> Path:
    """One panel per gear: T (°C) over the cross-section (mm)."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(14.0, 4.6), gridspec_kw={"width_ratios": (1, 1.2, 1.6)}, layout="constrained")
    for ax, g in zip(axes, GEARS):
        p, tri, data = fields[g]
        xy = p[:, :2] * 1e3
        pc = ax.tripcolor(xy[:, 0], xy[:, 1], tri, data["temperature_K"] - ZERO_C, shading="gouraud",
                          cmap="inferno", rasterized=True)
        _outline(ax, xy, tri, colors="k", linewidths=0.3)
        fig.colorbar(pc, ax=ax, shrink=0.8, label="temperature (°C)")
        ax.set_aspect("equal")
        ax.set_title(g)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.grid(False)
    fig.suptitle(title or "FE temperature of each gear")
    return save(fig, outdir, stem)


def deformed_maps(fields: dict, outdir, stem: str = "fe_deformed_shapes", title: str = "") -> Path:
    """One panel per gear: the deformed shape (displacements magnified, factor in the title),
    coloured by the displacement magnitude (µm), over the undeformed outline (grey)."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(14.0, 4.6), gridspec_kw={"width_ratios": (1, 1.2, 1.6)}, layout="constrained")
    for ax, g in zip(axes, GEARS):
        p, tri, data = fields[g]
        u = data["displacement_m"].astype(float)
        scale = deformation_scale(p, u)
        xy0 = p[:, :2] * 1e3
        xy = (p[:, :2] + scale * u[:, :2]) * 1e3
        pc = ax.tripcolor(xy[:, 0], xy[:, 1], tri, np.hypot(u[:, 0], u[:, 1]) * 1e6, shading="gouraud",
                          cmap="viridis", rasterized=True)
        _outline(ax, xy0, tri, colors="0.6", linewidths=0.4)
        _outline(ax, xy, tri, colors="k", linewidths=0.3)
        fig.colorbar(pc, ax=ax, shrink=0.8, label="|u| (µm)")
        ax.set_aspect("equal")
        ax.set_title(f"{g} (displacement × {scale:g})")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.grid(False)
    fig.suptitle(title or "FE thermal deformation of each gear")
    return save(fig, outdir, stem)


def set_temperature_map(gearset, fields: dict, outdir, stem: str = "fe_set_temperature", title: str = "") -> Path:
    """The meshed set in mesh position, every gear coloured by its FE temperature (°C, one scale)."""
    from planetherm.geometry.plot_set import set_pose

    plt = _plt()
    pose = set_pose(gearset)
    placed = [("sun", pose.sun_rotation_rad, (0.0, 0.0))]
    for psi, phi in zip(pose.planet_angles_rad, pose.planet_rotation_rad):
        placed.append(("planet", phi, (pose.carrier_radius_m * math.cos(psi), pose.carrier_radius_m * math.sin(psi))))
    placed.append(("ring", pose.ring_rotation_rad, (0.0, 0.0)))
    t_all = np.concatenate([fields[g][2]["temperature_K"] for g in GEARS]) - ZERO_C
    vmin, vmax = float(t_all.min()), float(t_all.max())
    fig, ax = plt.subplots(figsize=(7.0, 6.2), layout="constrained")
    pc = None
    for g, rot, centre in placed:
        p, tri, data = fields[g]
        c, s = math.cos(rot), math.sin(rot)
        x = (c * p[:, 0] - s * p[:, 1] + centre[0]) * 1e3
        y = (s * p[:, 0] + c * p[:, 1] + centre[1]) * 1e3
        pc = ax.tripcolor(x, y, tri, data["temperature_K"] - ZERO_C, shading="gouraud", cmap="inferno",
                          vmin=vmin, vmax=vmax, rasterized=True)
        _outline(ax, np.column_stack([x, y]), tri, colors="k", linewidths=0.25)
    fig.colorbar(pc, ax=ax, shrink=0.85, label="temperature (°C)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.grid(False)
    ax.set_title(title or "The set in mesh position, coloured by FE temperature")
    return save(fig, outdir, stem)


def field_figures(case, fields, outdir) -> dict | None:
    """The three field figures at the reference point, or None without fields; the fields of the
    3D model are drawn at mid face width (:func:`planetherm.validation.fields.mid_plane`)."""
    from planetherm.validation.fields import mid_plane

    if fields is None:
        return None
    solid = any(cells.shape[1] == 4 for _, cells, _ in fields.values())
    fields = mid_plane(fields)
    sw = case.sweeps
    from planetherm.case import rad_per_s_to_rpm

    at = f"{rad_per_s_to_rpm(sw.torque_speed_rad_per_s):.0f} rpm, {sw.speed_torque_n_m:.0f} N·m"
    return {"temperature": temperature_maps(fields, outdir, title=f"FE temperature at {at}"),
            "deformed": deformed_maps(fields, outdir, title=f"FE thermal deformation at {at}"),
            "set": set_temperature_map(case.gearset, fields, outdir,
                                       title=f"The set in mesh position at {at}, FE temperature"),
            "at": at, "model": "3D FE model at mid face width" if solid else "plane FE model"}


def add_field_section(rep, figs) -> None:
    """The report's 'FE fields' section (nothing without figures)."""
    if not figs:
        return
    rep.section("FE fields at the reference point")
    rep.text(f"Temperature and thermal deformation of each gear's {figs.get('model', 'plane FE model')} at "
             f"{figs['at']}. The "
             "fields of every operating point are in fields/: VTU files at the reference point and the "
             "hottest point of each condition, and one XDMF time series per gear and condition "
             "(open either in ParaView; names and units in fields/fields.json).")
    rep.figure(figs["temperature"], "FE temperature of sun, planet and ring (°C); the heat enters at the "
               "loaded flanks.")
    rep.figure(figs["deformed"], "Deformed shape (displacement magnified by the factor in each title; grey: "
               "undeformed outline), coloured by the in-plane displacement magnitude (µm). Sun and planet free "
               "(rigid motion removed); the ring's outer wall held by the housing, which grows with its own "
               "temperature ([thermal_state]).")
    rep.figure(figs["set"], "The meshed set in mesh position coloured by FE temperature on one scale (°C); "
               "every planet shows the field of the one modelled planet.")
