"""3D P2 nodal stresses of an exact quadratic displacement (sampled mutation campaign,
docs/testing.md). Reference: u = ∇φ with the harmonic φ = (x³ − 3xy²)/3, i.e.
u = (x² − y², −2xy, 0), has ∇·u = ∇²φ = 0 and ∇²u = ∇(∇²φ) = 0, so it satisfies Navier's
equations μ∇²u + (λ + μ)∇(∇·u) = 0 without body force (Timoshenko & Goodier §131,
displacement potential). Prescribed on the whole boundary at the reference temperature, P2
elements hold it exactly; its stress is σ = 2μ ε (tr ε = 0) with
ε = [[2x, −2y, 0], [−2y, −2x, 0], [0, 0, 0]], linear, so the vertex-averaged nodal stress must
equal it at every vertex."""
import numpy as np

from planetherm.fem import FixedDisplacement, solve_thermoelastic
from planetherm.fem.simple_meshes import unit_square_mesh
from planetherm.geometry.mesh3d import extrude


def test_p2_nodal_stress_of_a_harmonic_quadratic_displacement(steel):
    mesh = extrude(unit_square_mesh(2, size=0.04), 0.02, 2)
    ux = lambda x: 1e-3 * (x[0] ** 2 - x[1] ** 2)        # noqa: E731  (m, with x in m)
    uy = lambda x: -2e-3 * x[0] * x[1]                    # noqa: E731
    walls = [FixedDisplacement(b, ux=ux, uy=uy, uz=0.0) for b in mesh.boundaries]
    sol = solve_thermoelastic(mesh, steel.reference_temperature_k, steel, fixed=walls, order=2)
    e, nu = steel.youngs_modulus_pa, steel.poisson_ratio
    mu = e / (2 * (1 + nu))
    x, y = mesh.p[0], mesh.p[1]
    want = {"sxx": 2 * mu * 2e-3 * x, "syy": -2 * mu * 2e-3 * x, "sxy": -2 * mu * 2e-3 * y,
            "szz": 0 * x, "syz": 0 * x, "sxz": 0 * x}
    got = sol.nodal_stress()
    scale = 2 * mu * 2e-3 * 0.04
    for k, v in want.items():
        np.testing.assert_allclose(got[k], v, rtol=0, atol=1e-7 * scale, err_msg=k)
