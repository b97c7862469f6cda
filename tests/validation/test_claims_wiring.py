"""The claims as wiring: constructed sweeps and dynamics results whose verdicts are known by
construction, passed through the real pipeline functions (``evaluate_claims``, ``dynamics_claims``).

The base construction makes every claim of paper-claims.md hold (each property is built in: the
order sun > planet > ring, T = a + b ln n, T = a + c·torque, the analytic ring deformation above
the FE one, |Δj| largest at E, SP above PR, stiffness falling with speed, …). Each variant then
breaks exactly one property: that claim, and only that one, must turn to "does not hold". A
pipeline that hands a claim the wrong series, the wrong mesh, the wrong sweep or the wrong
reading fails here.
"""
from dataclasses import dataclass, field

import dataclasses

import numpy as np
import pytest

import planetherm
from planetherm.case import rpm_to_rad_per_s
from planetherm.geometry import mesh_geometry
from planetherm.validation import claims as cl
from planetherm.validation.chain_result import ChainResult, GearResult, LoadedFlank, MeshResult
from planetherm.validation.pipeline_report import LOCATIONS, dynamics_claims, evaluate_claims
from planetherm.validation.thermal_sweep import ThermalSweep

from test_dynamics_stage import filled

RPM = np.array([1000.0, 2000.0, 3000.0, 5000.0, 7500.0, 10000.0])
TORQUE = np.array([100.0, 140.0, 180.0, 220.0, 260.0, 300.0])
READINGS = ("study", "backlash", "physical")
OFFSET = {"sun": 40.0, "planet": 20.0, "ring": 0.0}          # K above 330 K: sun > planet > ring
SLOPE = {"sun": 6.0, "planet": 4.0, "ring": 2.0}             # K per ln(rpm) and per 100 N·m


@pytest.fixture(scope="module")
def case():
    return planetherm.load_case()


def _point(case, temp, dj_scale, k_sp, k_pr, variant):
    gs = case.gearset
    circles = {}
    for g, locs in LOCATIONS.items():
        circles[g] = {f"{loc}_temperature_k": temp[g] + (1.0 if loc == "pitch" else 0.0) for loc in locs}
    if variant == "T1":  # planet below ring at the bore/outer location
        circles["planet"]["bore_temperature_k"] = circles["ring"]["outer_temperature_k"] - 1.0
    # ring flank, radii root (large) → tip; analytic and FE both rising root → tip, analytic ≥ FE
    r = np.linspace(0.094, 0.0985, 12)
    rise = (r.max() - r) / (r.max() - r.min())
    ring_flank = filled(LoadedFlank, gear="ring", flank="drive_flank", mesh="planet_ring", radius_m=r,
                         analytic_normal_displacement_m=1e-6 * (1 + 4 * rise),
                         fe_normal_displacement_m=(1.2 if variant == "D1" else 0.8) * 1e-6 * (1 + 4 * rise))
    gears = {g: filled(GearResult, gear=g, **circles[g],
                        loaded_flanks={"drive_flank": ring_flank} if g == "ring" else {}) for g in LOCATIONS}
    meshes = {}
    for mesh, sh in (("sun_planet", "sp"), ("planet_ring", "pr")):
        g = mesh_geometry(gs, mesh)
        s = np.linspace(g.s_a_m, g.s_e_m, 21)
        shape = 1.0 + 3.0 * (s - g.s_a_m) / (g.s_e_m - g.s_a_m)     # |Δj| grows A → E
        if variant == "B1":
            shape = shape[::-1]
        size = (0.5 if sh == "pr" else 1.0) * (2.5 if (variant == "B2" and sh == "pr") else 1.0)
        k = k_sp if sh == "sp" else k_pr
        meshes[mesh] = filled(MeshResult, mesh=mesh, position_m=s,
                               backlash_change_m=-1e-6 * dj_scale * size * shape,  # closing: Δj < 0
                               stiffness_coupled_n_per_m=k, stiffness_hot_n_per_m=k)
    return filled(ChainResult, gears=gears, meshes=meshes)


def _sweeps(case, variant=None):
    speed_pts, torque_pts = [], []
    for n in RPM:
        ln = np.log(n)
        temp = {g: 330.0 + OFFSET[g] + SLOPE[g] * (n / 1000.0 if variant == "T2" else ln) for g in OFFSET}
        dj = 1.0 + (0.4 * n / 1000.0 if variant == "B3" else 0.8 * np.log(n / 1000.0))
        k_sp, k_pr = 5.0e8 - 1e6 * ln, 6.0e8 - 1e6 * ln
        if variant == "K1":
            k_sp, k_pr = k_pr + 1e7, k_sp
        if variant == "K2":
            k_sp, k_pr = 5.0e8 + 1e6 * ln, 6.0e8 + 1e6 * ln
        speed_pts.append(_point(case, temp, dj, k_sp, k_pr, variant))
    for t in TORQUE:
        c = -1.0 if variant == "T3" else 1.0
        temp = {g: 330.0 + OFFSET[g] + c * SLOPE[g] * t / 100.0 for g in OFFSET}
        k_sp, k_pr = 5.0e8 + 1e5 * t, 6.0e8 + 1e5 * t
        torque_pts.append(_point(case, temp, t / 100.0, k_sp, k_pr, variant))
    return (ThermalSweep("speed", rpm_to_rad_per_s(RPM), tuple(speed_pts)),
            ThermalSweep("torque", TORQUE.copy(), tuple(torque_pts)))


THERMAL_CLAIMS = ("T1", "T2", "T3", "D1", "B1", "B2", "B3", "K1", "K2")


def _verdicts(case, sweeps, dyn=None, reading="study"):
    return {r.id: r.verdict for r in evaluate_claims(case, *sweeps, dyn, reading)}


def test_constructed_sweeps_make_every_thermal_claim_hold(case):
    for reading in READINGS:
        v = _verdicts(case, _sweeps(case), reading=reading)
        assert {c: v[c] for c in THERMAL_CLAIMS} == {c: cl.HOLDS for c in THERMAL_CLAIMS}, reading
        # no dynamics given: N1–N5 inconclusive, never a verdict made up
        assert {v[f"N{i}"] for i in range(1, 6)} == {cl.INCONCLUSIVE}


@pytest.mark.parametrize("broken", THERMAL_CLAIMS)
def test_breaking_one_property_flips_exactly_its_claim(case, broken):
    v = _verdicts(case, _sweeps(case, broken), reading="physical")
    expect = {c: (cl.DOES_NOT_HOLD if c == broken else cl.HOLDS) for c in THERMAL_CLAIMS}
    assert {c: v[c] for c in THERMAL_CLAIMS} == expect


def test_k2_reads_the_reading_stiffness_series(case):
    # the study's k_c falls with speed, k_m(E(T)) rises: K2 holds for the study's reading only
    speed, torque = _sweeps(case)
    pts = []
    for i, p in enumerate(speed.points):
        hot = {"sun_planet": 4.0e8 + 1e6 * i, "planet_ring": 4.5e8 + 1e6 * i}
        pts.append(dataclasses.replace(p, meshes={m: dataclasses.replace(r, stiffness_hot_n_per_m=hot[m])
                                                  for m, r in p.meshes.items()}))
    speed = ThermalSweep("speed", speed.x, tuple(pts))
    k2 = {rd: _verdicts(case, (speed, torque), reading=rd)["K2"] for rd in READINGS}
    assert k2 == {"study": cl.HOLDS, "backlash": cl.DOES_NOT_HOLD, "physical": cl.DOES_NOT_HOLD}


def test_b1_uses_the_reference_point_profile(case):
    # only the point at the case's condition-2 speed (5000 rpm) carries a profile peaking at A:
    # B1 must read that one (the reference point), not the first or the last of the sweep
    speed, torque = _sweeps(case)
    bad = _sweeps(case, "B1")[0]
    i_ref = int(np.argmin(np.abs(RPM - 5000.0)))
    mixed = tuple(bad.points[i] if i == i_ref else p for i, p in enumerate(speed.points))
    assert _verdicts(case, (ThermalSweep("speed", speed.x, mixed), torque))["B1"] == cl.DOES_NOT_HOLD
    others = tuple(bad.points[i] if i != i_ref else p for i, p in enumerate(speed.points))
    assert _verdicts(case, (ThermalSweep("speed", speed.x, others), torque))["B1"] == cl.HOLDS


# ---------------------------------------------------------------------------------------------
# dynamics claims
# ---------------------------------------------------------------------------------------------
@dataclass
class Diagram:
    """The fields of a BifurcationResult that the claims read."""

    values: np.ndarray
    motion: list
    lle_per_period: np.ndarray
    impact_code: np.ndarray
    parameter: str = "omega"
    labels: tuple = field(default_factory=tuple)


@dataclass
class Stage:
    results: dict
    omega_rich: float = 1.0


OMEGA = np.round(np.linspace(0.2, 2.0, 10), 12)
# original: P1 P1 P1 QP QP C C C QP QP; thermal (every reading's "good" form): chaos later
# (onset 1.4 instead of 1.2) and shorter, QP → P1 at the two highest Ω
ORIG_OMEGA = ["P1", "P1", "P1", "QP", "QP", "C", "C", "C", "QP", "QP"]
THERM_OMEGA = ["P1", "P1", "P1", "QP", "QP", "QP", "C", "C", "P1", "P1"]
ORIG_TORQUE = ["P1", "P1", "QP", "QP", "P1", "P1"]
THERM_TORQUE = ["QP", "QP", "QP", "QP", "P1", "P1"]


def _lle(labels):
    return np.array([0.05 if lab == "C" else (0.0 if lab == "QP" else -0.2) for lab in labels])


def _codes(worst):
    """(K, 2) impact codes with the given worst state on the PR mesh, SP none."""
    return np.column_stack([np.zeros(len(worst), int), np.asarray(worst, int)])


def _stage(variant=None, reading="physical"):
    none = [0] * len(OMEGA)
    single_at_3 = [0, 0, 0, 2, 0, 0, 0, 0, 0, 0]
    res = {"omega_original": Diagram(OMEGA, ORIG_OMEGA, _lle(ORIG_OMEGA), _codes(none)),
           "torque_original": Diagram(TORQUE, ORIG_TORQUE, _lle(ORIG_TORQUE), _codes([0] * 6), "torque"),
           "torque_rich_original": Diagram(TORQUE, ORIG_TORQUE, _lle(ORIG_TORQUE), _codes([0] * 6), "torque")}
    for rd in READINGS:
        good = rd == reading
        th = THERM_OMEGA if good else ORIG_OMEGA
        lle = _lle(th)
        if good and variant == "N1":
            th = ["QP"] + THERM_OMEGA[1:]            # not periodic at the lowest Ω
        if good and variant == "N3":
            th = THERM_OMEGA[:5] + ["QP", "C", "C", "C", "C"]   # high Ω: more complications than simplifications
        if good and variant == "N4":
            lle = _lle(["P1", "P1", "P1", "QP", "C", "C", "C", "C", "C", "P1"])   # chaos earlier and longer
        imp = single_at_3 if good and variant != "N2" else none
        tt = THERM_TORQUE if good and variant != "N5" else ORIG_TORQUE
        res[f"omega_{rd}"] = Diagram(OMEGA, th, lle, _codes(imp))
        res[f"torque_{rd}"] = Diagram(TORQUE, tt, _lle(tt), _codes([0] * 6), "torque")
        res[f"torque_rich_{rd}"] = Diagram(TORQUE, tt, _lle(tt), _codes([0] * 6), "torque")
    return Stage(res)


DYN_CLAIMS = ("N1", "N2", "N3", "N4", "N5")


def test_constructed_dynamics_make_every_dynamics_claim_hold_for_its_reading(case):
    sweeps = _sweeps(case)
    for reading in READINGS:
        dyn = _stage(reading=reading)
        v = _verdicts(case, sweeps, dyn, reading)
        assert {c: v[c] for c in DYN_CLAIMS} == {c: cl.HOLDS for c in DYN_CLAIMS}, reading
        # the other readings' thermal diagrams equal the original: N2–N5 cannot hold there
        for other in READINGS:
            if other != reading:
                w = {r.id: r.verdict for r in dynamics_claims(dyn, other)}
                assert w["N2"] == cl.DOES_NOT_HOLD and w["N3"] == cl.DOES_NOT_HOLD
                assert w["N4"] == cl.DOES_NOT_HOLD and w["N5"] == cl.DOES_NOT_HOLD


@pytest.mark.parametrize("broken", DYN_CLAIMS)
def test_breaking_one_dynamics_property_flips_exactly_its_claim(broken):
    v = {r.id: r.verdict for r in dynamics_claims(_stage(broken), "physical")}
    assert v == {c: (cl.DOES_NOT_HOLD if c == broken else cl.HOLDS) for c in DYN_CLAIMS}


def test_dynamics_claims_compare_at_the_thermal_diagram_points():
    # thermal data cover only Ω ≥ 0.8 (points 3..9); the original is chaotic only inside that
    # range, so N4 compares the same Ω points; a chaotic original point outside it → inconclusive
    # (pipeline_report.dynamics_claims: what a claim needs beyond the covered range is never judged)
    dyn = _stage()
    for rd in READINGS:
        d = dyn.results[f"omega_{rd}"]
        dyn.results[f"omega_{rd}"] = Diagram(d.values[3:], d.motion[3:], d.lle_per_period[3:], d.impact_code[3:])
    v = {r.id: r.verdict for r in dynamics_claims(dyn, "physical")}
    # N1 needs the whole Ω range: inconclusive; N3's high band (Ω ≥ the median 1.1) is covered
    assert v == {"N1": cl.INCONCLUSIVE, "N2": cl.HOLDS, "N3": cl.HOLDS, "N4": cl.HOLDS, "N5": cl.HOLDS}
    o = dyn.results["omega_original"]
    lle = o.lle_per_period.copy()
    lle[0] = 0.05
    dyn.results["omega_original"] = Diagram(o.values, o.motion, lle, o.impact_code)
    assert {r.id: r.verdict for r in dynamics_claims(dyn, "physical")}["N4"] == cl.INCONCLUSIVE
