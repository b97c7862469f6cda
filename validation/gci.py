"""Grid convergence: observed order, Richardson extrapolation and the grid convergence index.

The three-grid procedure of Celik, Ghia, Roache, Freitas, Coleman & Raad (2008), "Procedure for
estimation and reporting of uncertainty due to discretization in CFD applications",
J. Fluids Eng. 130, 078001, eqs. (1)-(7), with the safety factor F_s = 1.25 of Roache (1998),
*Verification and Validation in Computational Science and Engineering*, Hermosa, ch. 5.

Notation (Celik et al. 2008): grid 1 is the finest, ``h1 < h2 < h3``; ``r21 = h2/h1``,
``r32 = h3/h2``; ``eps21 = phi2 - phi1``, ``eps32 = phi3 - phi2``. The ratios need not be equal;
the observed order then solves

    p = |ln|eps32/eps21| + q(p)| / ln r21,   q(p) = ln((r21^p - s)/(r32^p - s)),
    s = sign(eps32/eps21)                                               (Celik eqs. 3a-3c)

by fixed-point iteration. For a constant ratio the convergence ratio ``R = eps21/eps32``
classifies the sequence: ``0 < R < 1`` monotonic, ``-1 < R < 0`` oscillatory, ``|R| >= 1``
divergent (Stern et al. 2001, J. Fluids Eng. 123, 793). With unequal ratios a converging
sequence can have ``R >= 1`` (e.g. ``r21 = 2``, ``r32 = 1.3``), so the test used here is the
condition for eq. (3) to have a root ``p > 0``: with ``F(p) = r21^p (r32^p - s)/(r21^p - s)``,
increasing in ``p``, ``eps32/eps21 = F(p)`` needs ``eps32/eps21 > ln r32/ln r21`` (monotonic,
``F(0+)``) or ``|eps32/eps21| > 1`` (oscillatory, ``F(0)``); both reduce to Stern's for
``r21 = r32``.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Mapping, Sequence

from planetherm.errors import InputError

__all__ = [
    "SAFETY_FACTOR",
    "MIN_REFINEMENT_RATIO",
    "GridConvergence",
    "grid_convergence",
    "observed_order",
    "celik_table",
]

SAFETY_FACTOR = 1.25
"""Roache (1998): F_s for a three-grid study with an observed order."""

MIN_REFINEMENT_RATIO = 1.3
"""Celik et al. (2008), step 2: the refinement ratio should exceed 1.3 (experience, not theory)."""

MONOTONIC = "monotonic"
OSCILLATORY = "oscillatory"
DIVERGENT = "divergent"
GRID_INDEPENDENT = "grid-independent"
DEGENERATE = "degenerate"


@dataclass(frozen=True)
class GridConvergence:
    """Result of a grid-convergence study on the three finest grids.

    Relative quantities are fractions (0.022 is 2.2 %). A quantity that cannot be given for this
    sequence is ``None``, never NaN; ``convergence`` and ``message`` say why.

    Attributes
    ----------
    h, phi : tuple of float
        Representative grid sizes (any length unit) and values, sorted finest first; all grids.
    r21, r32 : float
        Refinement ratios ``h2/h1`` and ``h3/h2`` of the three finest grids.
    eps21, eps32 : float
        ``phi2 - phi1`` and ``phi3 - phi2`` (units of phi).
    convergence_ratio : float
        ``R = eps21/eps32`` (Stern et al. 2001); None if eps32 = 0.
    convergence : str
        ``"monotonic"``, ``"oscillatory"``, ``"divergent"``, ``"grid-independent"`` or
        ``"degenerate"`` (one difference zero, the other not: Celik's procedure does not apply).
    order : float or None
        Observed order ``p`` (Celik eq. 3).
    extrapolated, extrapolated_32 : float or None
        Richardson extrapolations ``phi_ext^21``, ``phi_ext^32`` (Celik eq. 4).
    approx_error_21, approx_error_32 : float or None
        ``e_a^21 = |(phi1 - phi2)/phi1|``, ``e_a^32 = |(phi2 - phi3)/phi2|`` (Celik eq. 5).
    extrapolated_error_21, extrapolated_error_32 : float or None
        ``e_ext^21 = |(phi_ext^21 - phi1)/phi_ext^21|`` and likewise for 32 (Celik eq. 6).
    gci_fine : float or None
        ``GCI_fine^21 = F_s e_a^21 / (r21^p - 1)``, the relative error band on phi1 (Celik eq. 7).
    gci_coarse : float or None
        ``GCI_coarse^21 = F_s e_a^21 r21^p / (r21^p - 1)``, the band on phi2 relative to phi1
        (Roache 1998, eq. 5.6.2).
    gci_32 : float or None
        ``GCI_fine^32 = F_s e_a^32 / (r32^p - 1)`` (Roache's GCI_23).
    gci_fine_absolute : float or None
        ``F_s |eps21| / (r21^p - 1)``, the band on phi1 in the units of phi (usable when phi1 ~ 0).
    asymptotic_ratio : float or None
        ``GCI_32 / (r21^p GCI_fine)``; about 1 in the asymptotic range (Roache 1998, eq. 5.10.5.1).
        For an exact power series it equals ``phi1/phi2``.
    safety_factor : float
    iterations : int
        Fixed-point iterations used for ``p`` (0 for constant ratio or when not computed).
    triplet_orders : tuple of (float or None)
        Observed order of every consecutive triplet, finest first (a cross-check with > 3 grids).
    notes : tuple of str
        Warnings that do not stop the computation (ratio not above 1.3, oscillation, ...).
    message : str
        One-line summary, stating the flag when the convergence is not monotonic.
    """

    h: tuple
    phi: tuple
    r21: float
    r32: float
    eps21: float
    eps32: float
    convergence_ratio: float | None
    convergence: str
    order: float | None
    extrapolated: float | None
    extrapolated_32: float | None
    approx_error_21: float | None
    approx_error_32: float | None
    extrapolated_error_21: float | None
    extrapolated_error_32: float | None
    gci_fine: float | None
    gci_coarse: float | None
    gci_32: float | None
    gci_fine_absolute: float | None
    asymptotic_ratio: float | None
    safety_factor: float
    iterations: int
    triplet_orders: tuple
    notes: tuple
    message: str

    @property
    def monotonic(self) -> bool:
        """True for monotonic convergence (the case the GCI is meant for)."""
        return self.convergence == MONOTONIC

    @property
    def flagged(self) -> bool:
        """True unless the convergence is monotonic or the grids agree exactly."""
        return self.convergence not in (MONOTONIC, GRID_INDEPENDENT)

    def to_dict(self) -> dict:
        """Plain dict (JSON-serialisable: no NaN, tuples as lists by ``json``)."""
        return asdict(self)


def _relative(num: float, den: float) -> float | None:
    return abs(num / den) if den != 0.0 else None


def observed_order(r21: float, r32: float, eps21: float, eps32: float, *,
                   tol: float = 1e-12, max_iter: int = 500) -> tuple[float | None, int]:
    """Observed order of accuracy from three grids, by fixed-point iteration.

    Celik et al. (2008), eqs. (3a)-(3c). For ``r21 == r32`` the term ``q`` vanishes and the
    result is Roache's ``ln(eps32/eps21)/ln r``. If the iteration does not settle (it contracts
    only when ``|dq/dp| < ln r21``), the fixed point is bracketed and found by Brent's method.

    Parameters
    ----------
    r21, r32 : float
        Refinement ratios (> 1).
    eps21, eps32 : float
        ``phi2 - phi1`` and ``phi3 - phi2``, both non-zero.
    tol : float
        Stopping tolerance of the iteration: ``|p_new - p| <= tol * max(1, |p|)`` (absolute for
        orders up to 1, relative above); also Brent's ``xtol`` in the fallback.
    max_iter : int
        Fixed-point iteration limit.

    Returns
    -------
    p : float or None
        The observed order, or None when no positive fixed point exists.
    iterations : int
    """
    s = math.copysign(1.0, eps32 / eps21)
    ln_ratio = math.log(abs(eps32 / eps21))
    ln_r21 = math.log(r21)

    def g(p: float) -> float:
        a, b = r21 ** p - s, r32 ** p - s
        if a <= 0.0 or b <= 0.0:
            raise ValueError("q(p) undefined")
        return abs(ln_ratio + math.log(a / b)) / ln_r21

    # |eps32/eps21| = 1 starts at p = 0, where q is undefined: the bracketing below decides
    # (p = 1 for phi = c + h on unequal ratios; none on equal ones)
    p = abs(ln_ratio) / ln_r21
    for it in range(1, max_iter + 1):
        try:
            p_new = g(p)
        except (ValueError, OverflowError):
            break
        if abs(p_new - p) <= tol * max(1.0, abs(p)):
            return p_new, it
        p = p_new
        if p <= 0.0 or p > 1e3:
            break
    # Fallback: bracket a sign change of p - g(p) on a log-spaced grid, then Brent.
    from scipy.optimize import brentq

    def f(p: float) -> float:
        return p - g(p)

    grid = [10.0 ** (k / 20.0) for k in range(-80, 41)]  # 1e-4 .. 100
    prev = None
    for pk in grid:
        try:
            fk = f(pk)
        except (ValueError, OverflowError):
            prev = None
            continue
        if prev is not None and prev[1] * fk <= 0.0:
            root = brentq(f, prev[0], pk, xtol=tol)
            return root, max_iter
        prev = (pk, fk)
    return None, max_iter


def _classify(r21: float, r32: float, eps21: float, eps32: float, scale: float,
              zero_tol: float) -> str:
    z21 = abs(eps21) <= zero_tol * scale
    z32 = abs(eps32) <= zero_tol * scale
    if z21 and z32:
        return GRID_INDEPENDENT
    if z21 or z32:
        return DEGENERATE
    growth = eps32 / eps21  # 1/R of Stern et al. (2001)
    if growth > 0.0:
        return MONOTONIC if growth > math.log(r32) / math.log(r21) else DIVERGENT
    return OSCILLATORY if -growth > 1.0 else DIVERGENT


def _triplet_order(h, phi, zero_tol) -> float | None:
    r21, r32 = h[1] / h[0], h[2] / h[1]
    e21, e32 = phi[1] - phi[0], phi[2] - phi[1]
    scale = max(abs(v) for v in phi) or 1.0
    if _classify(r21, r32, e21, e32, scale, zero_tol) not in (MONOTONIC, OSCILLATORY):
        return None
    return observed_order(r21, r32, e21, e32)[0]


def _validated(h: Sequence[float], phi: Sequence[float]) -> tuple[list, list]:
    try:
        hs = [float(v) for v in h]
        ps = [float(v) for v in phi]
    except (TypeError, ValueError):
        raise InputError("h, phi", (h, phi), "sequences of real numbers") from None
    if len(hs) != len(ps):
        raise InputError("phi", phi, f"as many values as grid sizes ({len(hs)})")
    if len(hs) < 3:
        raise InputError("h", h, "at least three grids", "Celik et al. (2008) need three grids.")
    for name, seq in (("h", hs), ("phi", ps)):
        if not all(math.isfinite(v) for v in seq):
            raise InputError(name, seq, "finite numbers")
    if min(hs) <= 0.0:
        raise InputError("h", hs, "grid sizes > 0")
    order = sorted(range(len(hs)), key=lambda i: hs[i])
    hs, ps = [hs[i] for i in order], [ps[i] for i in order]
    for a, b in zip(hs, hs[1:]):
        if not b > a:
            raise InputError("h", hs, "distinct grid sizes (refinement ratio > 1)")
    return hs, ps


def grid_convergence(h: Sequence[float], phi: Sequence[float], *,
                     safety_factor: float = SAFETY_FACTOR,
                     min_ratio: float = MIN_REFINEMENT_RATIO,
                     zero_tol: float = 1e-12) -> GridConvergence:
    """Observed order, Richardson extrapolation and GCI from three or more grids.

    Celik et al. (2008), J. Fluids Eng. 130, 078001, steps 1-5, on the three finest grids; the
    GCI with F_s = 1.25 and the asymptotic check of Roache (1998). Grids may come in any order
    and with unequal refinement ratios.

    Parameters
    ----------
    h : sequence of float
        Representative grid size of each grid (> 0, distinct; e.g. ``(A/N)^(1/2)`` in 2-D, m).
    phi : sequence of float
        The quantity of interest on each grid (any unit).
    safety_factor : float
        F_s; 1.25 for three grids (Roache 1998). Use 3 to mimic a two-grid estimate.
    min_ratio : float
        A ratio not above this adds a note (Celik et al. recommend r > 1.3); it is not an error.
    zero_tol : float
        A difference below ``zero_tol * max|phi|`` counts as zero.

    Returns
    -------
    GridConvergence
        For oscillatory sequences the numbers are computed (Celik's Table 1 does so) and flagged;
        for divergent or degenerate ones the order, extrapolation and GCI are None.

    Raises
    ------
    InputError
        Fewer than three grids, mismatched lengths, non-finite values, or repeated grid sizes.
    """
    if not (math.isfinite(safety_factor) and safety_factor > 0.0):
        raise InputError("safety_factor", safety_factor, "a finite number > 0")
    hs, ps = _validated(h, phi)
    h1, h2, h3 = hs[:3]
    p1, p2, p3 = ps[:3]
    r21, r32 = h2 / h1, h3 / h2
    eps21, eps32 = p2 - p1, p3 - p2
    scale = max(abs(v) for v in ps[:3]) or 1.0
    kind = _classify(r21, r32, eps21, eps32, scale, zero_tol)

    notes = []
    for name, r in (("r21", r21), ("r32", r32)):
        if not r > min_ratio:
            notes.append(f"{name} = {r:.3f} is not above {min_ratio:g}: differences may be "
                         "dominated by noise (Celik et al. 2008, step 2)")
    triplets = tuple(_triplet_order(hs[i:i + 3], ps[i:i + 3], zero_tol)
                     for i in range(len(hs) - 2))

    base = dict(h=tuple(hs), phi=tuple(ps), r21=r21, r32=r32, eps21=eps21, eps32=eps32,
                convergence_ratio=eps21 / eps32 if eps32 != 0.0 else None, convergence=kind, safety_factor=float(safety_factor), triplet_orders=triplets)
    empty = dict(order=None, extrapolated=None, extrapolated_32=None,
                 approx_error_21=_relative(eps21, p1), approx_error_32=_relative(eps32, p2),
                 extrapolated_error_21=None, extrapolated_error_32=None, gci_fine=None,
                 gci_coarse=None, gci_32=None, gci_fine_absolute=None, asymptotic_ratio=None,
                 iterations=0)

    if kind == GRID_INDEPENDENT:
        res = dict(empty, extrapolated=p1, extrapolated_32=p2, gci_fine=0.0, gci_coarse=0.0,
                   gci_32=0.0, gci_fine_absolute=0.0, extrapolated_error_21=0.0,
                   extrapolated_error_32=0.0)
        msg = "grid-independent: the three finest grids give the same value; no order exists"
        return GridConvergence(**base, **res, notes=tuple(notes), message=msg)
    if kind == DEGENERATE:
        msg = (f"degenerate: eps21 = {eps21:.6g}, eps32 = {eps32:.6g}; one difference is zero, "
               "so Celik's procedure does not apply (add a grid or refine further)")
        return GridConvergence(**base, **empty, notes=tuple(notes), message=msg)
    if kind == DIVERGENT:
        msg = (f"divergent: eps21 = {eps21:.6g}, eps32 = {eps32:.6g} (R = eps21/eps32 = "
               f"{eps21 / eps32:.4g}, r21 = {r21:.4g}, r32 = {r32:.4g}); the differences do not "
               "shrink with refinement as any order p > 0 would make them, so no order, "
               "extrapolation or GCI is given")
        return GridConvergence(**base, **empty, notes=tuple(notes), message=msg)

    p, iterations = observed_order(r21, r32, eps21, eps32)
    if p is None:
        msg = (f"{kind}: no positive observed order solves Celik eq. (3) for "
               f"r21 = {r21:.4g}, r32 = {r32:.4g}, eps32/eps21 = {eps32 / eps21:.4g}")
        return GridConvergence(**base, **empty, notes=tuple(notes), message=msg)

    a21, a32 = r21 ** p, r32 ** p
    ext21 = (a21 * p1 - p2) / (a21 - 1.0)
    ext32 = (a32 * p2 - p3) / (a32 - 1.0)
    ea21, ea32 = empty["approx_error_21"], empty["approx_error_32"]
    gci_fine = safety_factor * ea21 / (a21 - 1.0) if ea21 is not None else None
    gci_coarse = safety_factor * ea21 * a21 / (a21 - 1.0) if ea21 is not None else None
    gci_32 = safety_factor * ea32 / (a32 - 1.0) if ea32 is not None else None
    ratio = gci_32 / (a21 * gci_fine) if gci_fine and gci_32 is not None else None
    if ea21 is None:
        notes.append("phi1 = 0: relative errors and GCI undefined; use gci_fine_absolute")
    if kind == OSCILLATORY:
        notes.append("oscillatory convergence (-1 < R < 0): the GCI is indicative only; "
                     "report the oscillation (Celik et al. 2008, step 3)")
    res = dict(order=p, extrapolated=ext21, extrapolated_32=ext32, approx_error_21=ea21,
               approx_error_32=ea32, extrapolated_error_21=_relative(ext21 - p1, ext21),
               extrapolated_error_32=_relative(ext32 - p2, ext32), gci_fine=gci_fine,
               gci_coarse=gci_coarse, gci_32=gci_32,
               gci_fine_absolute=safety_factor * abs(eps21) / (a21 - 1.0),
               asymptotic_ratio=ratio, iterations=iterations)
    gci_txt = f"{100 * gci_fine:.3g} %" if gci_fine is not None else "n/a"
    msg = f"{kind}: p = {p:.3f}, phi_ext = {ext21:.6g}, GCI_fine = {gci_txt}"
    if kind == OSCILLATORY:
        msg += " (FLAG: oscillatory convergence, the GCI is indicative only)"
    return GridConvergence(**base, **res, notes=tuple(notes), message=msg)


def celik_table(results: Mapping[str, GridConvergence]) -> tuple[list, list]:
    """Headers and rows in the layout of Celik et al. (2008), Table 1, one row per quantity.

    Parameters
    ----------
    results : mapping of str to GridConvergence
        Quantity name (with its unit, e.g. ``"bore temperature (K)"``) to its study.

    Returns
    -------
    headers, rows : list
        Ready for ``Report.table``; relative quantities in percent, missing values None.
    """
    headers = ["quantity", "phi1", "phi2", "phi3", "r21", "r32", "convergence", "p",
               "phi_ext^21", "e_a^21 (%)", "e_ext^21 (%)", "GCI_fine^21 (%)",
               "asymptotic ratio"]

    def pct(v):
        return None if v is None else 100.0 * v

    rows = []
    for name, g in results.items():
        rows.append([name, g.phi[0], g.phi[1], g.phi[2], g.r21, g.r32, g.convergence, g.order,
                     g.extrapolated, pct(g.approx_error_21), pct(g.extrapolated_error_21),
                     pct(g.gci_fine), g.asymptotic_ratio])
    return headers, rows
