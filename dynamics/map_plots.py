"""Figure of an operating map: motion type and impact state over sun speed × sun torque.

Two panels on the same axes (speed in rpm, torque in N·m), each cell coloured by its class;
the study's two operating conditions are drawn as lines (constant torque over speed, constant
speed over torque), and Ω = ω_m/ω_n is given on a top axis when the map knows it.
"""
from __future__ import annotations

import numpy as np

from .analysis import IMPACT_STATES
from .operating_map import MOTION_TYPES
from .plots import _plt

__all__ = ["plot_operating_map"]

MOTION_COLOURS = {"P1": "#4daf4a", "Pk": "#377eb8", "QP": "#ff7f00", "chaos": "#e41a1c",
                  "failed": "#999999"}
IMPACT_COLOURS = {"none": "#f7f7f7", "tangential": "#fee08b", "single-sided": "#fc8d59",
                  "double-sided": "#b2182b"}
MOTION_NAMES = {"P1": "period-1", "Pk": "period-k (k > 1)", "QP": "quasi-periodic",
                "chaos": "chaotic (LLE > 0)", "failed": "integration failed"}


def _edges(v):
    v = np.asarray(v, float)
    if v.size == 1:
        return np.array([v[0] * 0.95, v[0] * 1.05])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def plot_operating_map(omap, path=None, *, torque_line_n_m=100.0, speed_line_rpm=5000.0,
                       title=None):
    """Motion-type and impact-state panels of an :class:`OperatingMap`; the operating lines
    ``torque_line_n_m`` (speed sweep at constant torque) and ``speed_line_rpm`` (torque sweep at
    constant speed) are drawn when given (None: not drawn)."""
    plt = _plt()
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    x, y = _edges(omap.speeds_rpm), _edges(omap.torques_n_m)
    fig, axs = plt.subplots(1, 2, figsize=(13.0, 5.2), sharey=True)
    panels = [
        (omap.motion, MOTION_TYPES, MOTION_COLOURS, "motion type", MOTION_NAMES),
        (omap.worst_impact, IMPACT_STATES, IMPACT_COLOURS, "impact state (worst mesh)",
         {k: k for k in IMPACT_STATES}),
    ]
    for ax, (codes, names, colours, ttl, long) in zip(axs, panels):
        cmap = ListedColormap(["white"] + [colours[n] for n in names])
        norm = BoundaryNorm(np.arange(-1.5, len(names)), cmap.N)
        ax.pcolormesh(x, y, np.asarray(codes), cmap=cmap, norm=norm, shading="flat",
                      edgecolors="face")
        present = [n for k, n in enumerate(names) if np.any(np.asarray(codes) == k)]
        handles = [Patch(facecolor=colours[n], edgecolor="0.3", label=long[n]) for n in present]
        if torque_line_n_m is not None and y[0] <= torque_line_n_m <= y[-1]:
            ax.axhline(torque_line_n_m, color="k", lw=1.6, ls="-")
            handles.append(plt.Line2D([], [], color="k", lw=1.6,
                                      label=f"condition 1: {torque_line_n_m:g} N·m over speed"))
        if speed_line_rpm is not None and x[0] <= speed_line_rpm <= x[-1]:
            ax.axvline(speed_line_rpm, color="k", lw=1.6, ls="--")
            handles.append(plt.Line2D([], [], color="k", lw=1.6, ls="--",
                                      label=f"condition 2: {speed_line_rpm:g} rpm over torque"))
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2,
                  fontsize=8, frameon=False)
        ax.set_xlabel("sun speed (rpm)")
        ax.set_title(ttl)
        ax.set_xlim(x[0], x[-1])
        ax.set_ylim(y[0], y[-1])
        if omap.omega is not None and omap.omega.size > 1:
            k = float(np.polyfit(omap.speeds_rpm, omap.omega, 1)[0])  # Ω ∝ speed
            top = ax.secondary_xaxis("top", functions=(lambda r, k=k: r * k,
                                                       lambda o, k=k: o / k))
            top.set_xlabel("Ω = ω_m / ω_n")
    axs[0].set_ylabel("sun torque (N·m)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    if path:
        fig.savefig(path, dpi=150, bbox_inches="tight")
        plt.close(fig)
    return fig
