"""Sampled mutation campaign on the physics modules: hand-picked one-line physics mutations.

Each mutant replaces one exact source line fragment (a constant, a sign, a swapped argument, a
wrong gear or mesh, a dropped term, disabled continuation) in the installed (editable) package,
runs a subset of the default (non-slow) test suite with ``-x``, and restores the file. A mutant
is *killed* when the subset fails (or errors, or exceeds the time limit), *survives* otherwise.

Two scores are reported: ``before`` with the tests as on main (the files in ``NEW_TESTS`` left
out) and ``after`` with every test. The subset per mutant is the tests of its own layer and of
the layers that consume it (``LAYER_TESTS``; the end-to-end pipeline tests in ``EXCLUDED`` never
run), a sample of the suite chosen to keep a campaign short (~6 min on 2 shared cores); a mutant
the subset misses might still be caught elsewhere, so the score is a lower bound.

Developer command (not part of CI; it edits and restores package files, so run it on a clean
work tree and do not run other tests of the same tree meanwhile)::

    python tools/mutation_campaign.py                 # all mutants, before and after
    python tools/mutation_campaign.py --only 3 7 12   # some of them
    python tools/mutation_campaign.py --list          # the mutants

It writes ``mutation-report.json`` (``-o``) with every mutant's outcome.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

NEW_TESTS = ("tests/validation/test_chain_reference_values.py", "tests/validation/test_claims_wiring.py",
             "tests/validation/test_dynamics_stage_wiring.py", "tests/dynamics/test_invariants.py",
             "tests/fem/test_thermoelastic_clamped.py")

# always left out: the end-to-end pipeline runs (~8 min per run on 2 shared cores)
EXCLUDED = ("tests/validation/test_pipeline.py",)

LAYER_TESTS = {
    "analytic": ("tests/analytic", "tests/validation/test_thermal_chain.py", "tests/validation/test_dynamics_stage.py",
                 "tests/validation/test_chain_reference_values.py"),
    "fem": ("tests/fem", "tests/validation/test_thermal_chain.py", "tests/validation/test_chain_reference_values.py"),
    "dynamics": ("tests/dynamics", "tests/validation/test_dynamics_stage.py",
                 "tests/validation/test_dynamics_stage_wiring.py"),
    "geometry": ("tests/geometry/test_involute.py", "tests/geometry/test_checks.py", "tests/dynamics"),
    "validation": ("tests/validation",),
}

# (layer, file, exact fragment, replacement, what the mutation means)
MUTANTS = [
    ("analytic", "analytic/convection.py", "return (0.308 * fluid", "return (0.154 * fluid", "laminar end-face constant halved"),
    ("analytic", "analytic/convection.py", "return 0.228 * re ** 0.731", "return 0.114 * re ** 0.731", "flank convection constant halved"),
    ("analytic", "analytic/convection.py", "return (0.0197 * (wall_exponent", "return (0.0394 * (wall_exponent", "turbulent disc constant doubled"),
    ("analytic", "analytic/convection.py", "critical_reynolds: float = 2.5e5) -> float:", "critical_reynolds: float = 2.5e4) -> float:", "transition Reynolds number /10"),
    ("analytic", "analytic/convection.py", '"planet": abs(w.planet_c)', '"planet": abs(w.sun)', "planet end faces spin with the sun"),
    ("analytic", "analytic/convection.py", "        mu = phi * oil.dynamic_viscosity_pa_s + (1 - phi) * air.dynamic_viscosity_pa_s",
     "        mu = air.dynamic_viscosity_pa_s", "mist viscosity without the oil"),
    ("analytic", "analytic/convection.py", "    k = 0.0241 * (t / 273.15)", "    k = 0.0341 * (t / 273.15)", "air conductivity constant wrong"),
    ("analytic", "analytic/friction.py", "return 0.045 * (w * helix_factor / (v * rho)) ** 0.2", "return 0.045 * (w * helix_factor / (v * rho)) ** 0.25", "ISO friction exponent"),
    ("analytic", "analytic/contact.py", "d1 = gearset.module_m * g.z_1", "d1 = gearset.module_m * g.z_2", "friction: the wrong gear's diameter"),
    ("analytic", "analytic/contact.py", "/ (gearset.n_planets * r_bs)", "/ (r_bs)", "mesh force without the load split over the planets"),
    ("analytic", "analytic/contact.py", "vs, vsum = np.abs(u1 - u2), u1 + u2", "vs, vsum = u1 + u2, u1 + u2", "sliding speed = sum speed"),
    ("analytic", "analytic/heat_flux.py", "return np.where(a + b > 0, a / np.where(a + b > 0, a + b, 1.0), 0.5)",
     "return np.where(a + b > 0, b / np.where(a + b > 0, a + b, 1.0), 0.5)", "Blok partition swapped"),
    ("analytic", "analytic/heat_flux.py", "/ (2 * np.pi * positive(\"rho_m\", rho_m)))", "/ (np.pi * positive(\"rho_m\", rho_m)))", "flank flux doubled (π for 2π)"),
    ("analytic", "analytic/lubricant.py", "constants.b * np.log10(t))) - 0.7", "constants.b * np.log10(t))) - 0.8", "Walther constant 0.7 → 0.8 in the inverse"),
    ("analytic", "analytic/lubricant.py", "expansion_per_k: float = 6.5e-4):", "expansion_per_k: float = 6.5e-3):", "oil density expansion ×10"),
    ("analytic", "analytic/deformation.py", "        c1 = (1 - nu) * alpha * i_b / (b ** 2 - a ** 2)", "        c1 = (1 + nu) * alpha * i_b / (b ** 2 - a ** 2)", "free annulus constant C1"),
    ("analytic", "analytic/deformation.py", "u_t = u_b + _integral(a_dt, 0.0, r)", "u_t = u_b - _integral(a_dt, 0.0, r)", "external tooth grows inward"),
    ("analytic", "analytic/deformation.py", "s_new = s * (1 + alpha * dt(r))", "s_new = s * (1 + 2 * alpha * dt(r))", "tooth thickness grows twice"),
    ("analytic", "analytic/backlash.py", "        da = alpha_c * float(carrier_delta_t_k) * a", "        da = -alpha_c * float(carrier_delta_t_k) * a", "carrier growth sign flipped"),
    ("analytic", "analytic/backlash.py", 'alpha_c = materials["planet"].thermal_expansion_per_k if carrier_expansion_per_k is None',
     'alpha_c = materials["sun"].thermal_expansion_per_k if carrier_expansion_per_k is None', "default carrier α from the sun"),
    ("analytic", "analytic/coupling.py", "total = total + (1 if g.internal else -1) * da", "total = total + (-1 if g.internal else 1) * da", "carrier term of δ_T sign flipped"),
    ("analytic", "analytic/coupling.py", "return np.where(d > 0, f / np.where(d > 0, d, 1.0), np.inf)", "return np.where(d > 0, 2 * f / np.where(d > 0, d, 1.0), np.inf)", "thermal stiffness doubled"),
    ("analytic", "analytic/hertz.py", "x[ab] = 1 / 3 + (s[ab] - s_a_m) / (s_b_m - s_a_m) / 3", "x[ab] = 1 / 2 + (s[ab] - s_a_m) / (s_b_m - s_a_m) / 6", "ISO load sharing 1/3 → 1/2 at A"),
    ("analytic", "analytic/iso6336.py", "c_m: float = 0.8, c_r", "c_m: float = 1.0, c_r", "ISO C_M = 1"),
    ("fem", "fem/heat.py", "hv = 2.0 * hf / end_faces.face_width_m", "hv = 1.0 * hf / end_faces.face_width_m", "one end face instead of two"),
    ("fem", "fem/thermoelastic.py", "return E * nu / (1.0 - nu ** 2), mu, E * alpha / (1.0 - nu)", "return E * nu / (1.0 - nu ** 2), mu, E * alpha / (1.0 + nu)", "plane-stress thermal modulus"),
    ("fem", "fem/heat.py", "f_lin += asm(forms.exchange_load, basis, h=hv, t_inf=tf)", "f_lin += 0.0 * asm(forms.exchange_load, basis, h=hv, t_inf=tf)", "end-face sink to 0 K instead of the oil"),
    ("fem", "fem/thermoelastic.py", "return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), mu", "return E * nu / ((1.0 + nu) * (1.0 - nu)), mu", "plane-strain Lamé λ"),
    ("fem", "fem/thermoelastic.py", "mu = E / (2.0 * (1.0 + nu))", "mu = E / (2.0 * (1.0 - nu))", "shear modulus with 1 − ν"),
    ("analytic", "analytic/hertz.py", "return 1.0 / ((1 - nu_1 ** 2) / e_1_pa + (1 - nu_2 ** 2) / e_2_pa)", "return 2.0 / ((1 - nu_1 ** 2) / e_1_pa + (1 - nu_2 ** 2) / e_2_pa)", "contact modulus doubled"),
    ("dynamics", "dynamics/parameters.py", "carrier_inertia_kg_m2, _ = _disc_inertia(density, face_width / 3.0", "carrier_inertia_kg_m2, _ = _disc_inertia(density, face_width / 2.0", "default carrier disc thickness b/2"),
    ("dynamics", "dynamics/model.py", "        return d + bb, 1.0", "        return 0.0, 0.0", "no back-side contact in the dead zone"),
    ("dynamics", "dynamics/parameters.py", "pr_ph = np.mod(-np.asarray(ph.planet_ring, float), 1.0)", "pr_ph = np.mod(np.asarray(ph.planet_ring, float), 1.0)", "planet–ring phasing sign flipped"),
    ("dynamics", "dynamics/parameters.py", "pr_ph = np.mod(-z_r * psi + ring_sun_phase, 1.0)", "pr_ph = np.mod(z_r * psi + ring_sun_phase, 1.0)", "reference set: ring phasing sign"),
    ("dynamics", "dynamics/sweep.py", "y0 = y if (settings.carry_state and y is not None) else None", "y0 = None", "state continuation disabled"),
    ("dynamics", "dynamics/model.py", "head[base + 0] = 2.0 * mesh.damping_ratio", "head[base + 0] = 1.0 * mesh.damping_ratio", "mesh damping halved"),
    ("geometry", "geometry/planetary.py", "planet_ring=(ph_pr - delay) % 1.0", "planet_ring=(ph_pr + delay) % 1.0", "geometry: ring mesh lag sign"),
    ("validation", "validation/dynamics_stage.py", 'hb = float(self._row(f"half_backlash_{short}", xv)[0])', 'hb = 2 * float(self._row(f"half_backlash_{short}", xv)[0])', "thermal backlash doubled in the dynamics"),
    ("validation", "validation/dynamics_stage.py", 'kt = float(self._row(f"kt_{short}", xv)[0])', 'kt = 2 * float(self._row(f"kt_{short}", xv)[0])', "thermal stiffness doubled in the dynamics"),
    ("validation", "validation/dynamics_stage.py", 'self._row(f"te_cos_{short}", xv), -1.0),', 'self._row(f"te_cos_{short}", xv), 1.0),', "thermal TE sign"),
    ("validation", "validation/thermal_chain.py", "carrier = dict(carrier_delta_t_k=t_carrier - t_asm,", "carrier = dict(carrier_delta_t_k=t_asm - t_carrier,", "chain: carrier ΔT sign"),
    ("validation", "validation/thermal_chain.py", "lambda x: an.case_end_face_htc(case, gear, _radius(x), w_s)", 'lambda x: an.case_end_face_htc(case, "sun", _radius(x), w_s)', "chain: every end face with the sun's h"),
    ("validation", "validation/thermal_chain.py", "        t_contact_oil = float(np.mean(list(bulk.values())))", "        t_contact_oil = t_oil", "chain: friction at the inlet temperature only"),
    ("validation", "validation/pipeline_report.py", 'out.append(cl.check_b2({"speed": (_dj_max(speed_sweep, "sp"), _dj_max(speed_sweep, "pr")),',
     'out.append(cl.check_b2({"speed": (_dj_max(speed_sweep, "pr"), _dj_max(speed_sweep, "sp")),', "B2: SP and PR swapped"),
    ("validation", "validation/pipeline_report.py", "return lambda r: r.mesh(short).stiffness_hot_n_per_m", "return lambda r: r.mesh(short).stiffness_coupled_n_per_m", "K1/K2 read k_c under every reading"),
    ("validation", "validation/pipeline_report.py", "cl.check_n4(x, o_lle, ot.lle_per_period, LLE_CHAOS_PER_PERIOD)", "cl.check_n4(x, ot.lle_per_period, o_lle, LLE_CHAOS_PER_PERIOD)", "N4: original and thermal swapped"),
    ("validation", "validation/pipeline_report.py", 'ring.analytic_normal_displacement_m[order],', 'ring.analytic_held_normal_displacement_m[order],', "D1 fed the held ring instead of the study's free ring"),
]


def _run(tests, ignore, timeout):
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "-p", "no:warnings", *tests]
    for f in ignore:
        cmd += ["--ignore", f]
    t0 = time.perf_counter()
    try:
        rc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=timeout).returncode
    except subprocess.TimeoutExpired:
        rc = "timeout"
    return rc, time.perf_counter() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", type=int, nargs="*", help="mutant numbers (see --list)")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per test run")
    ap.add_argument("--full", action="store_true",
                    help="run the whole default suite (less EXCLUDED) for every mutant, not its layer subset")
    ap.add_argument("-o", "--output", default="mutation-report.json")
    a = ap.parse_args(argv)
    if a.list:
        for i, m in enumerate(MUTANTS):
            print(f"{i:3d} {m[0]:10s} {m[1]:32s} {m[4]}")
        return 0
    for layer, path, old, new, what in MUTANTS:   # every fragment must match exactly once
        n = (ROOT / path).read_text().count(old)
        if n != 1:
            raise SystemExit(f"mutant '{what}': fragment found {n} times in {path}")
    chosen = a.only if a.only else range(len(MUTANTS))
    report = []
    for i in chosen:
        layer, path, old, new, what = MUTANTS[i]
        f = ROOT / path
        original = f.read_text()
        try:
            f.write_text(original.replace(old, new, 1))
            tests = ("tests",) if a.full else LAYER_TESTS[layer]
            main_tests = [t for t in tests if t not in NEW_TESTS]
            rc_b, t_b = _run(main_tests, NEW_TESTS + EXCLUDED, a.timeout)
            killed_before = rc_b != 0
            if killed_before:
                rc_a, t_a = rc_b, 0.0
            else:   # only the new tests can still kill it
                new_tests = [t for t in NEW_TESTS if any(t.startswith(x) or x.startswith(t) for x in tests)
                             or t in tests]
                rc_a, t_a = _run(new_tests, EXCLUDED, a.timeout) if new_tests else (0, 0.0)
            killed_after = rc_a != 0
        finally:
            f.write_text(original)
        row = dict(index=i, layer=layer, file=path, mutation=what, killed_before=killed_before,
                   killed_after=killed_after, rc_before=rc_b, rc_after=rc_a, seconds=round(t_b + t_a, 1))
        report.append(row)
        Path(a.output).write_text(json.dumps(dict(partial=True, mutants=report), indent=1))  # survives an interrupt
        print(f"{i:3d} {'K' if killed_before else 's'} {'K' if killed_after else 's'} {t_b + t_a:6.0f}s  {path}: {what}",
              flush=True)
    n = len(report)
    kb, ka = sum(r["killed_before"] for r in report), sum(r["killed_after"] for r in report)
    print(f"killed before: {kb}/{n} ({100 * kb / n:.0f} %), after: {ka}/{n} ({100 * ka / n:.0f} %)")
    Path(a.output).write_text(json.dumps(dict(before=kb, after=ka, total=n, mutants=report), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
