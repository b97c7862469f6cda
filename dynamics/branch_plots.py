"""Figures of continued branches and of up/down sweeps (matplotlib, lazily, Agg backend).

* :func:`plot_branches` — stable (solid) and unstable (dashed) periodic-orbit branches with their
  folds (F), period doublings (PD) and Neimark–Sacker points (NS), over a brute-force diagram.
* :func:`plot_up_down` — up and down sweeps together, hysteresis intervals shaded.
"""
from __future__ import annotations

import numpy as np

from .plots import _plt

__all__ = ["plot_branches", "plot_up_down"]

_MARK = {"fold": ("o", "F"), "period-doubling": ("s", "PD"), "neimark-sacker": ("D", "NS")}


def _runs(mask):
    """(start, stop) index runs of equal values of a boolean array."""
    out, k = [], 0
    while k < mask.size:
        j = k
        while j + 1 < mask.size and mask[j + 1] == mask[k]:
            j += 1
        out.append((k, j, bool(mask[k])))
        k = j + 1
    return out


def plot_branches(branch, brute=None, component=0, path=None, measure="strobe", xlabel=None,
                  ylabel=None, ax=None, title=None):
    """Branches of :func:`~planetherm.dynamics.continuation.continue_orbits` (with children).

    ``measure`` "strobe": the orbits' stroboscopic values of ``component`` (comparable with the
    brute-force diagram ``brute``, a :class:`BifurcationResult` or a list of them, drawn in grey
    dots); "amplitude": max |y_component| over the orbit (frequency-response curve).
    """
    plt = _plt()
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
    else:
        fig = ax.figure
    for res in ([] if brute is None else (brute if isinstance(brute, (list, tuple)) else [brute])):
        x = np.repeat(res.values, res.strobe.shape[1])
        ax.plot(x, res.strobe[:, :, component].ravel(), ".", ms=1.5, color="0.45", alpha=0.8, zorder=1)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown"]
    seen = set()
    for b in branch.all_branches():
        colour = colours[int(np.log2(b.period_multiple)) % len(colours)] if b.period_multiple & (
            b.period_multiple - 1) == 0 else "tab:red"
        ys = (b.strobe[:, :, component] if measure == "strobe"
              else b.amplitude[:, component][:, None])
        for i0, i1, stable in _runs(b.stable):
            sl = slice(max(i0 - 1, 0), i1 + 1)  # overlap one point so the curve is continuous
            lab = f"P{b.period_multiple} {'stable' if stable else 'unstable'}"
            for j in range(ys.shape[1]):
                ax.plot(b.values[sl], ys[sl, j], "-" if stable else "--", color=colour, lw=1.3,
                        label=None if (lab in seen or j) else lab)
            seen.add(lab)
        for sp in b.special:
            mk, txt = _MARK[sp.kind]
            # amplitude: that of the branch point just before the event (no orbit is sampled at it)
            yv = (sp.state[component] if measure == "strobe"
                  else b.amplitude[sp.index, component])
            ax.plot(sp.value, yv, mk, mfc="white", mec="k", ms=6, zorder=5)
            ax.annotate(txt, (sp.value, yv), textcoords="offset points", xytext=(4, 4),
                        fontsize=8)
    ax.set_xlabel(xlabel or branch.parameter)
    ax.set_ylabel(ylabel or (f"y[{component}] at t = kT" if measure == "strobe"
                             else f"max |y[{component}]|"))
    ax.legend(loc="best", fontsize=8)
    if title:
        ax.set_title(title)
    if own:
        fig.tight_layout()
        if path:
            fig.savefig(path, dpi=150)
            plt.close(fig)
    return fig


def plot_up_down(result, component=0, path=None, xlabel=None, ylabel=None, title=None):
    """Up sweep (red) and down sweep (blue) stroboscopic points on one axis, LLE below, the
    hysteresis intervals of an :class:`~planetherm.dynamics.updown.UpDownResult` shaded."""
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 6.0),
                                   gridspec_kw={"height_ratios": [2, 1]})
    for res, colour, dx in ((result.up, "tab:red", 0.0), (result.down, "tab:blue", 0.0)):
        x = np.repeat(res.values + dx, res.strobe.shape[1])
        ax1.plot(x, res.strobe[:, :, component].ravel(), ".", ms=2.0, color=colour, alpha=0.7,
                 label=f"{res.direction} sweep")
        if np.any(np.isfinite(res.lle_per_period)):
            ax2.plot(res.values, res.lle_per_period, "-", color=colour, lw=0.8)
    for iv in result.intervals:
        for ax in (ax1, ax2):
            ax.axvspan(iv.inner[0], iv.inner[1], color="gold", alpha=0.3, lw=0)
    ax2.axhline(0.0, color="0.5", lw=0.5)
    ax1.set_ylabel(ylabel or (result.up.labels[component] if result.up.labels
                              else f"y[{component}]"))
    ax2.set_ylabel("LLE per period")
    ax2.set_xlabel(xlabel or result.up.parameter)
    ax1.legend(loc="best", markerscale=4)
    if title:
        ax1.set_title(title)
    fig.tight_layout()
    if path:
        fig.savefig(path, dpi=150)
        plt.close(fig)
    return fig
