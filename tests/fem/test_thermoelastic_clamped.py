"""Clamped body under a uniform temperature rise: the stress is the thermal stress itself.

With every displacement held (u = 0 on the whole boundary, hence everywhere), ε = 0 and Hooke's law
with thermal strain gives, in-plane (Timoshenko & Goodier §151; Boley & Weiner, Theory of Thermal
Stresses (1960) §9.1):

* plane stress (σ_zz = 0): σ_xx = σ_yy = −E α ΔT/(1 − ν), σ_xy = 0;
* plane strain (ε_zz = 0): σ_xx = σ_yy = −E α ΔT/(1 − 2ν) and
  σ_zz = ν(σ_xx + σ_yy) − E α ΔT = −E α ΔT/(1 − 2ν).

The references are these closed forms with E, ν, α of the material — not the code's Lamé
parameters — so a wrong thermal modulus β or λ shows.
"""
import numpy as np
import pytest

from planetherm.fem import solve_thermoelastic
from planetherm.fem.simple_meshes import unit_square_mesh

DT = 60.0


@pytest.mark.parametrize("plane", ["stress", "strain"])
def test_clamped_square_carries_the_full_thermal_stress(steel, plane):
    mesh = unit_square_mesh(3, size=0.04)
    sol = solve_thermoelastic(mesh, steel.reference_temperature_k + DT, steel, plane=plane, order=1,
                              fixed=("left", "right", "bottom", "top"))
    E, nu, a = steel.youngs_modulus_pa, steel.poisson_ratio, steel.thermal_expansion_per_k
    s_ref = -E * a * DT / (1 - nu) if plane == "stress" else -E * a * DT / (1 - 2 * nu)
    szz_ref = 0.0 if plane == "stress" else -E * a * DT / (1 - 2 * nu)
    pts = mesh.p[:, ::5]
    s = sol.stress(pts)            # (sxx, syy, sxy, szz)
    assert np.max(np.abs(sol.displacement(pts))) < 1e-14
    assert np.allclose(s[0], s_ref, rtol=1e-9) and np.allclose(s[1], s_ref, rtol=1e-9)
    assert np.max(np.abs(s[2])) < 1e-9 * abs(s_ref)
    assert np.allclose(s[3], szz_ref, rtol=1e-9, atol=1e-9 * abs(s_ref))
