"""The profile writer used by `planetherm analytic`: CSV columns, PNG file, lazy matplotlib."""
import csv
import subprocess
import sys

import numpy as np

from planetherm.analytic import analytic_profiles, write_analytic_profiles
from planetherm.analytic.report import CSV_COLUMNS


def test_write_analytic_profiles(case, tmp_path):
    out = write_analytic_profiles(case, 5000.0, 100.0, tmp_path / "an")
    rows = list(csv.DictReader(out["csv"].open()))
    assert tuple(rows[0].keys()) == CSV_COLUMNS
    assert {r["mesh"] for r in rows} == {"sun_planet", "planet_ring"}
    assert out["png"].stat().st_size > 10_000
    sp = out["profiles"].sun_planet
    # the sun–planet mesh is the hot one: more flux and flash than planet–ring
    assert sp.flash_temperature_k.max() > out["profiles"].planet_ring.flash_temperature_k.max()


def test_profiles_rise_with_speed_and_torque(case):
    base = analytic_profiles(case, 523.6, 100.0, n=41, n_phase=20)
    fast = analytic_profiles(case, 2 * 523.6, 100.0, n=41, n_phase=20)
    heavy = analytic_profiles(case, 523.6, 300.0, n=41, n_phase=20)
    q = lambda p: np.trapezoid(p.sun_planet.flank_flux_1_w_per_m2, p.sun_planet.s_m)  # noqa: E731
    assert q(fast) > q(base) and q(heavy) > q(base)


def test_import_does_not_load_matplotlib_or_fem():
    code = "import sys, planetherm.analytic; print('matplotlib' in sys.modules, 'planetherm.fem' in sys.modules)"
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.split() == ["False", "False"]


def test_flank_fluxes_share_the_generated_heat(case):
    """Energy balance of the Blok partition (model.md §3): the two flanks of a contact take
    β₁ and β₂ = 1 − β₁ of the heat γ μ w v_s, so with q̄_i = n_i β_i γ μ w v_s/(2π ρ_i)
    the sum q̄₁ 2πρ₁/n₁ + q̄₂ 2πρ₂/n₂ is γ μ w v_s at every point of the path, whichever flank
    takes more (β₁ runs from 0.35 to 0.62 on the sun–planet path of the default case)."""
    from planetherm.analytic.contact import case_materials, mesh_contact_state, meshes_per_revolution

    op = case.operating_point
    prof = analytic_profiles(case, n=41, n_phase=20)
    for mesh in ("sun_planet", "planet_ring"):
        st = mesh_contact_state(case.gearset, mesh, case_materials(case), case.lubricant,
                                op.sun_speed_rad_per_s, op.sun_torque_n_m, n=41)
        p = getattr(prof, mesh)
        n1, n2 = (meshes_per_revolution(case.gearset, g) for g in (st.gear_1, st.gear_2))
        generated = st.conversion * st.friction_coefficient * st.load_per_length_n_per_m * st.sliding_speed_m_per_s
        shared = 2 * np.pi * (p.flank_flux_1_w_per_m2 * st.rho_1_m / n1 + p.flank_flux_2_w_per_m2 * st.rho_2_m / n2)
        assert np.any(st.partition_1 < 0.5) and np.any(st.partition_1 > 0.5)
        np.testing.assert_allclose(shared, generated, rtol=1e-12, atol=1e-12 * generated.max())
