"""The study's claims as data, and pure functions that give each one a verdict from arrays.

The claims are those of ``docs/paper-claims.md`` (the study's Figs 4-12). Every ``check_*``
function takes plain arrays (SI units, speeds in rpm where the claim is stated in rpm) and
returns a :class:`ClaimResult` whose verdict is ``"holds"``, ``"does not hold"`` or
``"inconclusive"`` (data missing, non-finite, or the claim not testable on these data), with a
sentence of evidence and the numbers behind it. Nothing here computes physics.

The tools the verdicts are built from live in :mod:`planetherm.validation.trends` (fits, slopes,
ordering) and :mod:`planetherm.validation.regimes` (regime and impact labels, chaotic intervals);
their public names are re-exported here.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from planetherm.errors import InputError
from planetherm.validation.regimes import (
    CHAOTIC, DOUBLE_SIDED, NO_IMPACT, PERIODIC, QUASI_PERIODIC, SINGLE_SIDED, TANGENTIAL, UNKNOWN,
    ChaoticInterval, _labels, chaotic_interval, impact_state, regime_complexity, regime_intervals,
    regime_kind, regime_period,
)
from planetherm.validation.trends import (
    Fit, InsufficientData, _arr, decreasing_slope, fit_linear, fit_log, is_monotone,
    maximum_position, ordered, pointwise_greater, secant_slopes,
)

__all__ = [
    "HOLDS", "DOES_NOT_HOLD", "INCONCLUSIVE", "VERDICTS", "Claim", "CLAIMS", "CLAIMS_BY_ID",
    "ClaimResult", "InsufficientData", "complete", "Fit", "fit_linear", "fit_log", "secant_slopes", "is_monotone",
    "decreasing_slope", "ordered", "pointwise_greater", "maximum_position",
    "PERIODIC", "QUASI_PERIODIC", "CHAOTIC", "UNKNOWN", "regime_kind", "regime_period",
    "regime_complexity", "regime_intervals", "ChaoticInterval", "chaotic_interval",
    "NO_IMPACT", "SINGLE_SIDED", "DOUBLE_SIDED", "impact_state",
    "check_t1", "check_t2", "check_t3", "check_d1", "check_b1", "check_b2", "check_b3",
    "check_k1", "check_k2", "check_n1", "check_n2", "check_n3", "check_n4", "check_n5",
]

HOLDS = "holds"
DOES_NOT_HOLD = "does not hold"
INCONCLUSIVE = "inconclusive"
VERDICTS = (HOLDS, DOES_NOT_HOLD, INCONCLUSIVE)


@dataclass(frozen=True)
class Claim:
    """One claim of the study: its id, the claim with its figure, and how it is tested."""

    id: str
    claim: str
    test: str


CLAIMS = (
    Claim("T1", "Temperatures fall from sun to planet to ring under the same conditions (Figs 4-5)",
          "pitch-circle, base-circle and bore temperatures ordered sun > planet > ring at every "
          "operating point"),
    Claim("T2", "Under variable speed, temperatures rise with speed at a falling rate, close to "
          "logarithmic (Fig. 4)", "fit T = a + b ln n over 1000-20000 rpm; R^2 >= 0.98 and dT/dn "
          "decreasing"),
    Claim("T3", "Under variable torque, temperatures rise linearly with torque (Fig. 5)",
          "linear fit over 100-360 N m; R^2 >= 0.99"),
    Claim("D1", "Analytic ring tooth deformation follows the FE trend along the meshing line, "
          "rising from root to tip, slightly above the FE values (Fig. 7)",
          "both monotone root -> tip; analytic >= FE; relative gap reported"),
    Claim("B1", "Backlash change grows along the line of engagement; SP maximum near the tooth "
          "tip, PR at the tooth top (Figs 8-9)", "position of the maximum on each mesh"),
    Claim("B2", "SP backlash change exceeds PR at the same operating point",
          "dj_SP > dj_PR pointwise in speed and torque"),
    Claim("B3", "Backlash change grows with speed at a falling rate, linearly with torque",
          "as T2, T3"),
    Claim("K1", "Coupled mesh stiffness of SP is below that of PR (Figs 10-11)",
          "at every operating point"),
    Claim("K2", "Coupled stiffness falls with speed and rises with torque", "monotone trends"),
    Claim("N1", "With rising meshing frequency the set goes from periodic to quasi-periodic and "
          "chaotic motion, with transitions between them (Fig. 12)",
          "bifurcation diagram and LLE over Omega; list of regimes with their Omega intervals"),
    Claim("N2", "Thermal deformation can turn no-impact meshing into single-sided impact",
          "impact state, original vs thermal, at the same Omega or torque"),
    Claim("N3", "Thermal deformation acts more at high meshing frequency (high temperature): "
          "high-period motions fall to lower periods, quasi-periodic turns periodic",
          "regime table original vs thermal by Omega band"),
    Claim("N4", "Thermal deformation enters chaos later and leaves it earlier: the chaotic "
          "interval shrinks", "length of the LLE > 0 interval, original vs thermal"),
    Claim("N5", "Under variable torque the set shows periodic and quasi-periodic motion; thermal "
          "deformation acts more at low torque and can also turn periodic into quasi-periodic",
          "bifurcation over torque, original vs thermal"),
)
CLAIMS_BY_ID = MappingProxyType({c.id: c for c in CLAIMS})


def _plain(v):
    """JSON-safe plain Python: numpy to Python, NaN/inf to None, tuples/arrays to lists."""
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_plain(x) for x in (v.tolist() if isinstance(v, np.ndarray) else v)]
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


@dataclass(frozen=True)
class ClaimResult:
    """The verdict on one claim.

    Attributes
    ----------
    id, claim : str
    verdict : str
        One of :data:`VERDICTS`.
    evidence : str
        One or two sentences: what was compared and what came out.
    numbers : dict
        The numbers behind the verdict (JSON-safe; units in the key names).
    """

    id: str
    claim: str
    verdict: str
    evidence: str
    numbers: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise InputError("ClaimResult.verdict", self.verdict, " | ".join(VERDICTS))
        object.__setattr__(self, "numbers", _plain(dict(self.numbers)))

    def to_dict(self) -> dict:
        return asdict(self)


def _result(cid: str, verdict: str, evidence: str, **numbers) -> ClaimResult:
    return ClaimResult(cid, CLAIMS_BY_ID[cid].claim, verdict, evidence, numbers)


def complete(results, reason: str = "not evaluated in this run") -> list[ClaimResult]:
    """One result per claim, in the order of :data:`CLAIMS`; missing claims are inconclusive.

    Raises
    ------
    InputError
        For a result whose id is not a claim, or two results for the same claim.
    """
    by_id: dict[str, ClaimResult] = {}
    for r in results:
        if r.id not in CLAIMS_BY_ID:
            raise InputError("ClaimResult.id", r.id, ", ".join(CLAIMS_BY_ID))
        if r.id in by_id:
            raise InputError("ClaimResult.id", r.id, "one result per claim")
        by_id[r.id] = r
    return [by_id.get(c.id) or ClaimResult(c.id, c.claim, INCONCLUSIVE, reason + ".")
            for c in CLAIMS]


def _guard(cid: str, fn, *args, **kw) -> ClaimResult:
    try:
        return fn(*args, **kw)
    except InsufficientData as exc:
        return _result(cid, INCONCLUSIVE, f"not testable on these data: {exc}")


# ---------------------------------------------------------------------------------------------
# Verdicts: temperatures, deformation, backlash, stiffness
# ---------------------------------------------------------------------------------------------
def check_t1(temperatures: Mapping[str, Sequence], tol_k: float = 0.0) -> ClaimResult:
    """T1: sun > planet > ring at every operating point, at each reporting location.

    Parameters
    ----------
    temperatures : mapping
        Location (``"pitch"``, ``"base"``, ``"bore"``) to ``(T_sun, T_planet, T_ring)``, each an
        array over all operating points (K).
    tol_k : float
        Required margin (K) between neighbours.
    """
    def run():
        nums, bad = {}, []
        for loc, (ts, tp, tr) in temperatures.items():
            ok, margin = ordered(ts, tp, tr, tol=tol_k)
            nums[f"min_margin_{loc}_k"] = margin
            if not ok:
                bad.append(loc)
        if not nums:
            raise InsufficientData("temperatures", {}, "at least one location")
        if bad:
            return _result("T1", DOES_NOT_HOLD, f"order sun > planet > ring broken at {', '.join(bad)} "
                           f"(smallest neighbour margin <= {tol_k:g} K).", **nums)
        return _result("T1", HOLDS, "sun > planet > ring at every operating point and location "
                       f"(smallest margin {min(nums.values()):.3g} K).", **nums)
    return _guard("T1", run)


#: a fitted rise counts only above this share of the data's magnitude: the least-squares slope of
#: exactly constant data is round-off of either sign (≈ 1e-16 of |y| per unit of x)
RISE_RTOL = 1e-9


def _rises(slope: float, x, y, sign: float = 1.0) -> bool:
    """Whether the fitted slope is a real rise (``sign`` −1: a fall) over the range of ``x``:
    sign · slope · (max x − min x) > RISE_RTOL · max |y|."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    return bool(sign * slope * float(np.ptp(x)) > RISE_RTOL * float(np.max(np.abs(y))))


def _log_trend(x_rpm, series, r2_min):
    _arr("speed_rpm", x_rpm, min_len=3)  # two points always fit a curve exactly
    nums, bad = {}, []
    for name, y in series.items():
        fit = fit_log(x_rpm, y)
        falling_rate = decreasing_slope(x_rpm, y)
        nums[f"{name}_a"], nums[f"{name}_b_per_ln_rpm"], nums[f"{name}_r2"] = fit
        nums[f"{name}_slope_decreasing"] = falling_rate
        if not (_rises(fit.slope, np.log(np.asarray(x_rpm, float)), y) and fit.r2 >= r2_min and falling_rate):
            bad.append(f"{name} (b = {fit.slope:.3g}, R^2 = {fit.r2:.4f}, "
                       f"slope decreasing: {'yes' if falling_rate else 'no'})")
    if not nums:
        raise InsufficientData("series", {}, "at least one series")
    return nums, bad


def check_t2(speed_rpm, temperatures: Mapping[str, Sequence], r2_min: float = 0.98) -> ClaimResult:
    """T2: ``T = a + b ln n`` with ``b > 0`` (a rise above round-off, :func:`_rises`), ``R^2 >= r2_min``
    and falling secant slopes.

    ``temperatures`` maps a series name (e.g. ``"sun_pitch"``) to T (K) over ``speed_rpm``.
    """
    def run():
        nums, bad = _log_trend(speed_rpm, temperatures, r2_min)
        if bad:
            return _result("T2", DOES_NOT_HOLD, "not logarithmic at a falling rate: "
                           + "; ".join(bad) + f" (need b > 0, R^2 >= {r2_min}).", **nums)
        r2 = min(v for k, v in nums.items() if k.endswith("_r2"))
        return _result("T2", HOLDS, f"every series rises as a + b ln n with falling slope "
                       f"(lowest R^2 = {r2:.4f} >= {r2_min}).", **nums)
    return _guard("T2", run)


def _linear_trend(x, series, r2_min, sign):
    _arr("torque_n_m", x, min_len=3)
    nums, bad = {}, []
    for name, y in series.items():
        fit = fit_linear(x, y)
        nums[f"{name}_a"], nums[f"{name}_b"], nums[f"{name}_r2"] = fit
        if not (_rises(fit.slope, x, y, sign) and fit.r2 >= r2_min):
            bad.append(f"{name} (b = {fit.slope:.3g}, R^2 = {fit.r2:.4f})")
    if not nums:
        raise InsufficientData("series", {}, "at least one series")
    return nums, bad


def check_t3(torque_n_m, temperatures: Mapping[str, Sequence], r2_min: float = 0.99) -> ClaimResult:
    """T3: temperatures linear in torque with positive slope (a rise above round-off,
    :func:`_rises`) and ``R^2 >= r2_min``."""
    def run():
        nums, bad = _linear_trend(torque_n_m, temperatures, r2_min, +1)
        if bad:
            return _result("T3", DOES_NOT_HOLD, "not a rising straight line: " + "; ".join(bad)
                           + f" (need b > 0, R^2 >= {r2_min}).", **nums)
        r2 = min(v for k, v in nums.items() if k.endswith("_r2"))
        return _result("T3", HOLDS, f"every series rises linearly with torque (lowest R^2 = "
                       f"{r2:.4f} >= {r2_min}).", **nums)
    return _guard("T3", run)


def check_d1(s_m, analytic_m, fe_m, monotone_tol: float = 0.005) -> ClaimResult:
    """D1: analytic and FE ring deformation both rise root -> tip, analytic >= FE.

    Parameters
    ----------
    s_m : array
        Position on the flank, increasing from the ring's root to its tip (m); only its order is
        read (the run passes the radial distance from the root circle).
    analytic_m, fe_m : array
        Normal thermal deformation (m) at those positions.
    monotone_tol : float
        Allowed step against the trend, as a fraction of each curve's range (FE noise).
    """
    def run():
        s = _arr("s_m", s_m, min_len=2)
        an = _arr("analytic_m", analytic_m, n=s.size)
        fe = _arr("fe_m", fe_m, n=s.size)
        i = np.argsort(s, kind="stable")
        an, fe = an[i], fe[i]
        scale = float(np.max(np.abs(fe))) or 1.0
        gap = (an - fe) / scale
        mono_an = is_monotone(an, tol=monotone_tol * float(np.ptp(an)))
        mono_fe = is_monotone(fe, tol=monotone_tol * float(np.ptp(fe)))
        above = bool(np.all(an >= fe))
        nums = dict(analytic_monotone=mono_an, fe_monotone=mono_fe, analytic_above_fe=above,
                    rel_gap_max=float(gap.max()), rel_gap_mean=float(gap.mean()),
                    rel_gap_min=float(gap.min()), max_abs_gap_m=float(np.max(np.abs(an - fe))))
        fails = [t for t, ok in (("analytic not monotone root to tip", mono_an),
                                 ("FE not monotone root to tip", mono_fe),
                                 ("analytic below FE somewhere", above)) if not ok]
        gap_txt = f"relative gap (analytic - FE)/max|FE| from {gap.min():.3g} to {gap.max():.3g}"
        if fails:
            return _result("D1", DOES_NOT_HOLD, "; ".join(fails) + f"; {gap_txt}.", **nums)
        return _result("D1", HOLDS, f"both rise root to tip, analytic >= FE; {gap_txt} "
                       f"(mean {gap.mean():.3g}).", **nums)
    return _guard("D1", run)


def check_b1(profiles: Mapping[str, tuple], expected_m: Mapping[str, float],
             tolerance_m: float | Mapping[str, float]) -> ClaimResult:
    """B1: backlash change grows along the LOA and peaks where expected on each mesh.

    Parameters
    ----------
    profiles : mapping
        Mesh (``"SP"``, ``"PR"``) to ``(s_m, dj_m)``: position along the line of action (m) and
        backlash change (m) there, at one operating point.
    expected_m : mapping
        Mesh to the position of the expected maximum (SP: near the tooth tip, PR: the tooth top),
        in the same coordinate (m).
    tolerance_m : float or mapping
        How far from the expected position the maximum may lie (m).
    """
    def run():
        nums, fails = {}, []
        for mesh, (s, dj) in profiles.items():
            if mesh not in expected_m:
                raise InputError(f"expected_m[{mesh!r}]", None, "a position for every mesh profiled")
            tol = tolerance_m[mesh] if isinstance(tolerance_m, Mapping) else tolerance_m
            s_max, frac = maximum_position(s, dj)
            trend = fit_linear(s, dj).slope
            near = abs(s_max - expected_m[mesh]) <= tol
            nums.update({f"{mesh}_s_max_m": s_max, f"{mesh}_s_max_fraction": frac,
                         f"{mesh}_s_expected_m": expected_m[mesh], f"{mesh}_trend_m_per_m": trend,
                         f"{mesh}_max_near_expected": near})
            if not _rises(trend, s, dj):
                fails.append(f"{mesh} does not grow along the LOA (slope {trend:.3g})")
            if not near:
                fails.append(f"{mesh} maximum at s = {s_max:.4g} m, expected {expected_m[mesh]:.4g}"
                             f" +- {tol:.2g} m")
        if not nums:
            raise InsufficientData("profiles", {}, "at least one mesh")
        if fails:
            return _result("B1", DOES_NOT_HOLD, "; ".join(fails) + ".", **nums)
        return _result("B1", HOLDS, "backlash change grows along the LOA and peaks at the expected "
                       "position on every mesh.", **nums)
    return _guard("B1", run)


def _pointwise(cid, pairs, first, second, relation):
    nums, bad = {}, []
    for sweep, (a, b) in pairs.items():
        ok, margin = pointwise_greater(a, b)
        nums[f"min_margin_{sweep}"] = margin
        nums[f"n_points_{sweep}"] = int(np.asarray(a).size)
        if not ok:
            n_bad = int(np.sum(np.asarray(a, float) <= np.asarray(b, float)))
            bad.append(f"{sweep}: {n_bad} point(s) with {first} <= {second}")
    if not nums:
        raise InsufficientData("sweeps", {}, "at least one sweep")
    if bad:
        return _result(cid, DOES_NOT_HOLD, f"{relation} fails: " + "; ".join(bad) + ".", **nums)
    return _result(cid, HOLDS, f"{relation} at every operating point of every sweep.", **nums)


def check_b2(sp_pr: Mapping[str, tuple]) -> ClaimResult:
    """B2: ``dj_SP > dj_PR`` pointwise; ``sp_pr`` maps sweep (``"speed"``, ``"torque"``) to (SP, PR)."""
    return _guard("B2", _pointwise, "B2", sp_pr, "SP", "PR", "dj_SP > dj_PR")


def check_k1(sp_pr: Mapping[str, tuple]) -> ClaimResult:
    """K1: ``k_SP < k_PR`` pointwise; ``sp_pr`` maps sweep to (k_SP, k_PR) (N/m)."""
    swapped = {k: (pr, sp) for k, (sp, pr) in sp_pr.items()}
    return _guard("K1", _pointwise, "K1", swapped, "PR", "SP", "k_PR > k_SP")


def check_b3(speed_rpm, dj_speed: Mapping[str, Sequence], torque_n_m,
             dj_torque: Mapping[str, Sequence], r2_log: float = 0.98,
             r2_linear: float = 0.99) -> ClaimResult:
    """B3: backlash change rises with speed at a falling rate (as T2) and linearly with torque (as T3)."""
    def run():
        n1, bad1 = _log_trend(speed_rpm, {f"speed_{k}": v for k, v in dj_speed.items()}, r2_log)
        n2, bad2 = _linear_trend(torque_n_m, {f"torque_{k}": v for k, v in dj_torque.items()},
                                 r2_linear, +1)
        nums = {**n1, **n2}
        if bad1 or bad2:
            return _result("B3", DOES_NOT_HOLD, "; ".join(bad1 + bad2)
                           + f" (need log fit R^2 >= {r2_log} with falling slope, linear R^2 >= "
                           f"{r2_linear}, both rising).", **nums)
        return _result("B3", HOLDS, "backlash change rises logarithmically with speed and "
                       "linearly with torque on every mesh.", **nums)
    return _guard("B3", run)


def check_k2(speed_rpm, k_speed: Mapping[str, Sequence], torque_n_m,
             k_torque: Mapping[str, Sequence], rtol: float = 0.0) -> ClaimResult:
    """K2: coupled stiffness falls monotonically with speed and rises with torque.

    ``rtol`` allows steps against the trend up to ``rtol * max|k|`` (numerical noise).
    """
    def run():
        nums, bad = {}, []
        for sweep, x, series, inc in (("speed", speed_rpm, k_speed, False),
                                      ("torque", torque_n_m, k_torque, True)):
            x = _arr(f"{sweep} values", x, min_len=2)
            i = np.argsort(x, kind="stable")
            for name, k in series.items():
                k = _arr(f"{sweep}_{name}", k, n=x.size)[i]
                ok = is_monotone(k, increasing=inc, tol=rtol * float(np.max(np.abs(k))))
                nums[f"{sweep}_{name}_monotone"] = ok
                nums[f"{sweep}_{name}_change_rel"] = float((k[-1] - k[0]) / k[0]) if k[0] else None
                if not ok:
                    bad.append(f"{name} not {'rising' if inc else 'falling'} with {sweep}")
        if not nums:
            raise InsufficientData("series", {}, "at least one series")
        if bad:
            return _result("K2", DOES_NOT_HOLD, "; ".join(bad) + ".", **nums)
        return _result("K2", HOLDS, "stiffness falls with speed and rises with torque on every mesh.",
                       **nums)
    return _guard("K2", run)


# ---------------------------------------------------------------------------------------------
# Verdicts: nonlinear dynamics
# ---------------------------------------------------------------------------------------------
def _intervals_text(iv, unit):
    return ", ".join(f"{n} {a:.4g}-{b:.4g}" if a != b else f"{n} {a:.4g}" for n, a, b in iv) + f" {unit}"


def check_n1(omega, labels, lle, lle_threshold: float = 0.0, unit: str = "rad/s") -> ClaimResult:
    """N1: with rising Omega, periodic first, then quasi-periodic and chaotic, with transitions.

    Holds if periodic, quasi-periodic and chaotic regimes all occur, the lowest-Omega regime is
    periodic, and the kind changes at least twice. The LLE is used to report how many points
    labelled chaotic have ``LLE > lle_threshold`` (a consistency check, not part of the verdict).
    """
    def run():
        x = _arr("omega", omega, min_len=3)
        lab = _labels("labels", labels, x.size)
        lam = _arr("lle", lle, n=x.size)
        kinds = [regime_kind(v) for v in lab]
        iv = regime_intervals(x, lab)
        order = np.argsort(x, kind="stable")
        seq = [kinds[j] for j in order]
        transitions = sum(a != b for a, b in zip(seq, seq[1:]))
        present = {k: k in kinds for k in (PERIODIC, QUASI_PERIODIC, CHAOTIC)}
        n_unknown = kinds.count(UNKNOWN)
        chaos_lbl = np.array([k == CHAOTIC for k in kinds])
        agree = int(np.sum(lam[chaos_lbl] > lle_threshold))
        nums = dict(regimes=[list(r) for r in iv], n_points=int(x.size), kind_transitions=transitions,
                    periodic_found=present[PERIODIC], quasi_periodic_found=present[QUASI_PERIODIC],
                    chaotic_found=present[CHAOTIC], unknown_points=n_unknown,
                    chaotic_labels_with_positive_lle=f"{agree}/{int(chaos_lbl.sum())}")
        text = "regimes: " + _intervals_text(iv, unit)
        if n_unknown > x.size // 2:
            return _result("N1", INCONCLUSIVE, f"{n_unknown} of {x.size} points unclassified; {text}.",
                           **nums)
        fails = [f"no {k} motion" for k, ok in present.items() if not ok]
        if seq[0] != PERIODIC:
            fails.append(f"lowest-Omega regime is {seq[0]}, not periodic")
        if transitions < 2:
            fails.append(f"only {transitions} change(s) of regime kind")
        if fails:
            return _result("N1", DOES_NOT_HOLD, "; ".join(fails) + f"; {text}.", **nums)
        return _result("N1", HOLDS, f"periodic at low Omega, then quasi-periodic and chaotic with "
                       f"{transitions} transitions; {text}.", **nums)
    return _guard("N1", run)


def check_n2(sweeps: Mapping[str, tuple]) -> ClaimResult:
    """N2: some point is "no impact" in the original system and "single-sided" with thermal.

    ``sweeps`` maps a sweep name (``"omega"``, ``"torque"``) to ``(x, original, thermal)`` impact
    states. Inconclusive when the original system never meshes without impact.
    """
    def run():
        nums, hits, opportunities = {}, [], 0
        for name, (x, orig, therm) in sweeps.items():
            x = _arr(f"{name} values", x)
            o = [impact_state(v) for v in _labels(f"{name} original", orig, x.size)]
            t = [impact_state(v) for v in _labels(f"{name} thermal", therm, x.size)]
            at = [float(x[j]) for j in range(x.size) if o[j] == NO_IMPACT and t[j] == SINGLE_SIDED]
            n_none = sum(v == NO_IMPACT for v in o)
            opportunities += n_none
            nums[f"{name}_no_impact_points_original"] = n_none
            nums[f"{name}_no_impact_to_single_sided_at"] = at
            if at:
                hits.append(f"{name} at {', '.join(f'{v:.4g}' for v in at[:5])}"
                            + (" ..." if len(at) > 5 else ""))
        if not nums:
            raise InsufficientData("sweeps", {}, "at least one sweep")
        if hits:
            return _result("N2", HOLDS, "no-impact meshing turns single-sided with thermal "
                           "deformation: " + "; ".join(hits) + ".", **nums)
        if opportunities == 0:
            return _result("N2", INCONCLUSIVE, "the original system never meshes without impact, "
                           "so the claim cannot be tested here.", **nums)
        return _result("N2", DOES_NOT_HOLD, f"none of the {opportunities} no-impact points of the "
                       "original system becomes single-sided with thermal deformation.", **nums)
    return _guard("N2", run)


def _compare_regimes(x, orig, therm, split, low_side_name, high_side_name):
    x = _arr("x", x, min_len=2)
    o = _labels("original", orig, x.size)
    t = _labels("thermal", therm, x.size)
    co = np.array([regime_complexity(v) for v in o])
    ct = np.array([regime_complexity(v) for v in t])
    known = np.isfinite(co) & np.isfinite(ct)
    changed = known & (co != ct)
    simpler, richer = known & (ct < co), known & (ct > co)
    bands = {low_side_name: known & (x < split), high_side_name: known & (x >= split)}
    stats = {}
    for band, m in bands.items():
        n = int(m.sum())
        if n == 0:
            raise InsufficientData(f"{band} band", "no classified points",
                                   f"points on both sides of the split {split:.4g}")
        stats[band] = dict(n=n, changed=int((changed & m).sum()),
                           simpler=int((simpler & m).sum()), richer=int((richer & m).sum()))
        stats[band]["fraction_changed"] = stats[band]["changed"] / n
    return o, t, known, stats


def check_n3(omega, labels_original, labels_thermal, omega_high: float) -> ClaimResult:
    """N3: thermal deformation simplifies motion mostly at high Omega.

    Holds if, at ``Omega >= omega_high``, the thermal system has more simplifications (lower
    period, QP -> periodic, chaos -> QP/periodic) than complications, at least one, and the
    fraction of changed points there is at least that below ``omega_high``.
    """
    def run():
        o, t, known, st = _compare_regimes(omega, labels_original, labels_thermal, omega_high,
                                           "low", "high")
        x = np.asarray(omega, float)
        qp_to_p = [float(x[j]) for j in range(x.size)
                   if regime_kind(o[j]) == QUASI_PERIODIC and regime_kind(t[j]) == PERIODIC]
        period_drop = [float(x[j]) for j in range(x.size)
                       if regime_kind(o[j]) == PERIODIC and regime_kind(t[j]) == PERIODIC
                       and regime_complexity(t[j]) < regime_complexity(o[j])]
        hi, lo = st["high"], st["low"]
        nums = dict(omega_split=omega_high, high_band=hi, low_band=lo,
                    qp_to_periodic_at=qp_to_p, period_reduced_at=period_drop)
        fails = []
        if not (hi["simpler"] >= 1 and hi["simpler"] > hi["richer"]):
            fails.append(f"at high Omega {hi['simpler']} simplification(s) vs {hi['richer']} "
                         "complication(s)")
        if hi["fraction_changed"] < lo["fraction_changed"]:
            fails.append(f"fewer changes at high Omega ({hi['fraction_changed']:.0%}) than at low "
                         f"({lo['fraction_changed']:.0%})")
        if fails:
            return _result("N3", DOES_NOT_HOLD, "; ".join(fails) + ".", **nums)
        return _result("N3", HOLDS, f"at Omega >= {omega_high:.4g}, {hi['simpler']} of {hi['n']} "
                       f"points simplify ({len(qp_to_p)} QP -> periodic, {len(period_drop)} lower "
                       f"period); {hi['fraction_changed']:.0%} changed vs "
                       f"{lo['fraction_changed']:.0%} below.", **nums)
    return _guard("N3", run)


def check_n4(omega, lle_original, lle_thermal, threshold: float = 0.0) -> ClaimResult:
    """N4: the chaotic (LLE > threshold) interval shrinks; chaos starts later and ends earlier."""
    def run():
        x = _arr("omega", omega, min_len=2)
        co = chaotic_interval(x, lle_original, threshold)
        ct = chaotic_interval(x, lle_thermal, threshold)
        nums = dict(threshold=threshold, length_original=co.length, length_thermal=ct.length,
                    onset_original=co.onset, onset_thermal=ct.onset, exit_original=co.exit,
                    exit_thermal=ct.exit)
        if co.n_points == 0:
            return _result("N4", INCONCLUSIVE, "the original system shows no LLE > "
                           f"{threshold:g} on this range, so no chaotic interval to compare.", **nums)
        fails = []
        if not ct.length < co.length:
            fails.append(f"chaotic length {ct.length:.4g} (thermal) vs {co.length:.4g} (original)")
        if ct.n_points:
            if ct.onset < co.onset:
                fails.append(f"thermal chaos starts earlier ({ct.onset:.4g} < {co.onset:.4g})")
            if ct.exit > co.exit:
                fails.append(f"thermal chaos ends later ({ct.exit:.4g} > {co.exit:.4g})")
        if fails:
            return _result("N4", DOES_NOT_HOLD, "; ".join(fails) + ".", **nums)
        def g(v):
            return "none" if v is None else f"{v:.4g}"
        return _result("N4", HOLDS, f"chaotic interval shrinks from {co.length:.4g} to "
                       f"{ct.length:.4g} (onset {g(co.onset)} -> {g(ct.onset)}, exit "
                       f"{g(co.exit)} -> {g(ct.exit)}).", **nums)
    return _guard("N4", run)


def check_n5(torque_n_m, labels_original, labels_thermal, torque_low: float) -> ClaimResult:
    """N5: periodic and QP motion over torque; thermal acts more below ``torque_low``; P -> QP occurs.

    Holds if periodic and quasi-periodic motion both occur (in either system), the fraction of
    changed regimes below ``torque_low`` exceeds that above, and some point is periodic in the
    original and quasi-periodic with thermal deformation.
    """
    def run():
        o, t, known, st = _compare_regimes(torque_n_m, labels_original, labels_thermal,
                                           torque_low, "low", "high")
        x = np.asarray(torque_n_m, float)
        kinds = {regime_kind(v) for v in o + t}
        p_to_qp = [float(x[j]) for j in range(x.size)
                   if regime_kind(o[j]) == PERIODIC and regime_kind(t[j]) == QUASI_PERIODIC]
        lo, hi = st["low"], st["high"]
        nums = dict(torque_split_n_m=torque_low, low_band=lo, high_band=hi,
                    periodic_to_qp_at_n_m=p_to_qp, chaos_found=CHAOTIC in kinds,
                    regimes_original=[list(r) for r in regime_intervals(x, o)],
                    regimes_thermal=[list(r) for r in regime_intervals(x, t)])
        fails = []
        if not {PERIODIC, QUASI_PERIODIC} <= kinds:
            fails.append("periodic and quasi-periodic motion do not both occur")
        if not lo["fraction_changed"] > hi["fraction_changed"]:
            fails.append(f"thermal changes {lo['fraction_changed']:.0%} of points at low torque vs "
                         f"{hi['fraction_changed']:.0%} at high")
        if not p_to_qp:
            fails.append("no periodic -> quasi-periodic change")
        if fails:
            return _result("N5", DOES_NOT_HOLD, "; ".join(fails) + ".", **nums)
        return _result("N5", HOLDS, f"periodic and QP motion; thermal changes "
                       f"{lo['fraction_changed']:.0%} of points below {torque_low:g} N m vs "
                       f"{hi['fraction_changed']:.0%} above; periodic -> QP at "
                       f"{', '.join(f'{v:g}' for v in p_to_qp)} N m.", **nums)
    return _guard("N5", run)
