"""Which quantity of which mesh reaches the thermal systems over a torque sweep.

The Ω-sweep wiring is tested in test_dynamics_stage.py with equal SP and PR data; here every
table value differs between the meshes and between the two torques, so a swap of meshes, of
keys (hot vs cold, k_T vs k_m) or of operating points changes a number that is asserted. The
reference is the hand interpolation at a torque one quarter of the way between the two points.
"""
import dataclasses

import numpy as np
import pytest

import planetherm
from planetherm import analytic as an
from planetherm.validation.dynamics_stage import ThermalSweepFactory, original_parameters, thermal_tables
from planetherm.validation.thermal_sweep import ThermalSweep

from test_dynamics_stage import _analytic_point

# (torque point, mesh) → half backlash (m), k_m (N/m), k cos1 (N/m), k_T (N/m), e_T cos1 (m),
# e_T sin1 (m)
DATA = {(0, "sp"): (40e-6, 5.0e8, 1.0e7, 1.0e9, 1.0e-7, 3.0e-8), (1, "sp"): (48e-6, 5.4e8, 3.0e7, 3.0e9, 5.0e-7, 7.0e-8),
        (0, "pr"): (30e-6, 7.0e8, 2.0e7, 4.0e9, -2.0e-7, -4.0e-8), (1, "pr"): (34e-6, 7.8e8, 6.0e7, 8.0e9, 2.0e-7, 8.0e-8)}


@pytest.fixture(scope="module")
def setup():
    case = planetherm.load_case()
    base_point = _analytic_point(case, an.case_materials(case), 0.0)
    pts = []
    for i in range(2):
        meshes = {}
        for sh, mesh in (("sp", "sun_planet"), ("pr", "planet_ring")):
            hb, km, kc1, kt, te1, ts1 = DATA[(i, sh)]
            meshes[mesh] = dataclasses.replace(
                base_point.meshes[mesh], half_backlash_hot_m=hb, stiffness_hot_n_per_m=km,
                stiffness_hot_cos_n_per_m=np.array([kc1]), stiffness_hot_sin_n_per_m=np.array([0.0]),
                stiffness_thermal_n_per_m=kt, te_cos_m=np.array([te1]), te_sin_m=np.array([ts1]),
                # the cold values must not leak into a thermal system: make them distinct
                half_backlash_cold_m=1e-3, stiffness_cold_n_per_m=1.0e7)
        pts.append(dataclasses.replace(base_point, meshes=meshes))
    sweep = ThermalSweep("torque", np.array([100.0, 300.0]), tuple(pts))
    base = original_parameters(case, base_point, 100.0)
    return case, base, sweep


def _interp(sh, j):
    return 0.75 * DATA[(0, sh)][j] + 0.25 * DATA[(1, sh)][j]


@pytest.mark.parametrize("reading", ["study", "backlash", "physical"])
def test_torque_sweep_hands_each_mesh_its_own_quantities(setup, reading):
    case, base, sweep = setup
    torque = 150.0   # a quarter of the way from 100 to 300 N·m
    p = ThermalSweepFactory(base, "torque", tuple(sweep.x), thermal_tables(sweep), reading).parameters(torque)
    assert p.sun_torque_n_m == pytest.approx(torque, rel=1e-12)
    phases = np.linspace(0, 1, 7, endpoint=False)
    static = case.dynamics.transmission_error_m
    for sh, mesh in (("sp", p.sun_planet), ("pr", p.planet_ring)):
        hb, km, kc1, kt, te1, ts1 = (_interp(sh, j) for j in range(6))
        assert mesh.half_backlash_m == pytest.approx(hb, rel=1e-12)
        k_hot = km + kc1 * np.cos(2 * np.pi * phases)
        if reading == "study":
            # series with k_T, sampled at 257 phases and interpolated: ≤ (2π/256)²/8 of the
            # cosine term's share (≈ 1e-5 relative here)
            assert np.allclose(mesh.stiffness(phases), 1 / (1 / k_hot + 1 / kt), rtol=2e-5)
        else:
            assert np.allclose(mesh.stiffness(phases), k_hot, rtol=1e-12)
        # physical: the model's TE opens the mesh when positive, e_T closes it → static − e_T
        te = static - te1 if reading == "physical" else static
        assert mesh.transmission_error_cos_m[0] == pytest.approx(te, rel=1e-12, abs=1e-18)
        # the case's static TE is a cosine: its sine term is e_T's alone, with the same sign
        ts = -ts1 if reading == "physical" else 0.0
        assert mesh.transmission_error_sin_m[0] == pytest.approx(ts, rel=1e-12, abs=1e-18)
