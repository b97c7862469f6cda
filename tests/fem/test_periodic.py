"""Cyclic symmetry: a one-tooth sector with rotational periodicity equals the whole gear.

Reference: the whole-gear FE solution on the mesh built from the rotated sector
(planetherm.geometry.mesh_merge: the same nodes and triangles, tooth by tooth). For loads that are
the same on every tooth the exact discrete solution of the whole gear is cyclically symmetric
(Zienkiewicz, Taylor & Zhu, The Finite Element Method, 7th ed., vol. 1, §9.11), so the sector
solution, rotated onto every tooth, must reproduce it to the linear-solver round-off; both are
solved directly (SuperLU) here. A defect in the elimination matrix, the rotation of vectors or
gradients, the rigid-rotation removal or the sampling by rotation shows up as O(1) differences.
"""
import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from planetherm import fem
from planetherm.errors import InputError
from planetherm.fem.periodic import Periodicity
from planetherm.geometry.gearset import GearSet
from planetherm.geometry.mesh import gear_mesh

GS = GearSet()
STEEL = fem.ElasticMaterial(207e9, 0.3, 11.5e-6, reference_temperature_k=293.15)
# sector = whole gear to this relative accuracy (issue 10, "Must show")
REL = 1e-6


def _bcs(wall):
    # a flank flux that varies along the flank, convection on tips, roots and the wall
    return [fem.HeatFlux("drive_flank", lambda x: 2e5 * (1 + 10 * np.hypot(*x))),
            fem.HeatFlux("coast_flank", 5e4),
            fem.Convection("tip", 500.0, 343.15), fem.Convection("root", 300.0, 343.15),
            fem.Convection(wall, 100.0, 320.0)]


def _pair(gear, order):
    sf = 2.0 if order == 1 else 3.0
    return gear_mesh(GS, gear, sf, sector=True), gear_mesh(GS, gear, sf)


CASES = [("sun", 1), ("planet", 1), ("ring", 1),
         pytest.param("sun", 2), pytest.param("planet", 2, marks=pytest.mark.slow),
         pytest.param("ring", 2, marks=pytest.mark.slow)]


@pytest.mark.parametrize("gear,order", CASES)
def test_sector_equals_the_whole_gear(gear, order):
    sector, full = _pair(gear, order)
    z = GS.teeth(gear)
    wall = "outer" if gear == "ring" else "bore"
    per = Periodicity(2 * math.pi / z, "cut_start", "cut_end")
    ends = fem.EndFaces(0.03, 150.0, 343.15)
    hs = fem.solve_heat(sector, 46.0, _bcs(wall), end_faces=ends, order=order, periodicity=per,
                        solver="direct")
    hf = fem.solve_heat(full, 46.0, _bcs(wall), end_faces=ends, order=order, solver="direct")
    # heat balance of the sector closes like the whole gear's (issue 10: <= 1e-9)
    assert hs.balance.relative_imbalance <= 1e-9
    # the sector's heat input is 1/z of the whole gear's
    assert hs.balance.heat_in * z == pytest.approx(hf.balance.heat_in, rel=1e-12)
    x = hf.basis.doflocs                               # every dof of the whole gear, all teeth
    rise = np.abs(hf.dofs - 293.15).max()
    assert np.abs(hs.temperature(x) - hf.dofs).max() <= REL * rise
    # gradients (rotated with the sector) at element centroids on every tooth, where the
    # P1/P2 gradient is single-valued
    c = full.p[:, full.t].mean(axis=1)[:, ::5]
    g_f = hf.temperature_gradient(c)
    assert np.abs(hs.temperature_gradient(c) - g_f).max() <= REL * np.abs(g_f).max()

    fixed = ("outer",) if gear == "ring" else ()
    es = fem.solve_thermoelastic(sector, hs, STEEL, fixed=fixed, periodicity=per, solver="direct")
    ef = fem.solve_thermoelastic(full, hf, STEEL, fixed=fixed, solver="direct")
    assert es.rigid_body == ef.rigid_body
    if not fixed:   # self-equilibrated thermal load: the pinned dof carries no reaction
        assert es.pin_reaction_relative < 1e-9
    xe = ef.basis.doflocs[:, ef.basis.nodal_dofs[0]] if order == 1 else x
    u_f = ef.displacement(xe)
    assert np.abs(es.displacement(xe) - u_f).max() <= REL * np.abs(u_f).max()
    # stress needs the rotated displacement gradient
    s_f = ef.stress(c)
    assert np.abs(es.stress(c) - s_f).max() <= REL * np.abs(s_f).max()
    # vertex-averaged von Mises (cut vertices average both sides): the same maximum
    vm_s, vm_f = es.nodal_stress()["von_mises"], ef.nodal_stress()["von_mises"]
    assert vm_s.max() == pytest.approx(vm_f.max(), rel=REL)
    dist, nearest = cKDTree(full.p.T).query(sector.p.T)   # sector vertices = tooth 0's
    assert dist.max() < 1e-15
    assert np.abs(vm_s - vm_f[nearest]).max() <= REL * vm_f.max()


def test_free_sector_removes_only_the_rotation():
    # A uniform temperature rise on a free body: u = alpha dT x exactly (Timoshenko & Goodier
    # §150, plane stress), which has no rotation; the sector must give it, mean rotation zero.
    sector = gear_mesh(GS, "sun", 3.0, sector=True)
    per = Periodicity(2 * math.pi / 24, "cut_start", "cut_end")
    es = fem.solve_thermoelastic(sector, 393.15, STEEL, periodicity=per, solver="direct")
    p = sector.p
    exact = 11.5e-6 * 100.0 * p
    assert np.abs(es.nodal_displacement - exact).max() <= 1e-9 * np.abs(exact).max()


def test_free_sector_pin_reports_the_load_it_carries():
    # The pin of a free sector only fixes the rotation: a self-equilibrated load (uniform
    # heating) leaves it a round-off reaction; a tangential body force adds a net torque about
    # the axis that nothing else can hold (statics), so the pin's reaction appears and grows in
    # proportion to that torque (linear elasticity), on top of the same heating
    sector = gear_mesh(GS, "sun", 3.0, sector=True)
    per = Periodicity(2 * math.pi / 24, "cut_start", "cut_end")
    free = fem.solve_thermoelastic(sector, 393.15, STEEL, periodicity=per, solver="direct")
    assert free.pin_reaction_relative < 1e-11
    rel = [fem.solve_thermoelastic(sector, 393.15, STEEL, periodicity=per, solver="direct",
                                   body_force=lambda x, c=c: np.array([-x[1], x[0]]) * c).pin_reaction_relative
           for c in (1e5, 2e5)]     # N/m³ per m of radius
    assert rel[0] > 1e3 * free.pin_reaction_relative
    assert rel[1] / rel[0] == pytest.approx(2.0, rel=1e-4)
    # no load at all (T = T_ref, no body force): u = 0, and the pin carries nothing (0, by
    # definition, not a ratio of zeros)
    unloaded = fem.solve_thermoelastic(sector, STEEL.reference_temperature_k, STEEL, periodicity=per, solver="direct")
    assert unloaded.pin_reaction_relative == 0.0
    assert np.abs(unloaded.displacement(sector.p[:, :5])).max() == 0.0


def test_periodicity_input_is_checked():
    with pytest.raises(InputError, match="angle_rad"):
        Periodicity(1.0, "cut_start", "cut_end")           # 2π/1 is not an integer count
    with pytest.raises(InputError, match="image"):
        Periodicity(math.pi / 12, "cut_start", "cut_start")
    sector = gear_mesh(GS, "sun", 3.0, sector=True)
    wrong = Periodicity(2 * math.pi / 12, "cut_start", "cut_end")   # not the sector's angle
    with pytest.raises(ValueError, match="rotated"):
        fem.solve_heat(sector, 46.0, [fem.Convection("tip", 100.0, 300.0)], periodicity=wrong)


def test_fixed_temperature_on_a_wall_that_meets_the_cuts():
    # The bore touches both cuts, so one of its dofs is an eliminated image dof: the sector's wall
    # heat (reactions of the reduced system) must be 1/z of the whole gear's, T the same.
    sector, full = _pair("sun", 1)
    per = Periodicity(2 * math.pi / 24, "cut_start", "cut_end")
    bcs = [fem.HeatFlux("drive_flank", 3e5), fem.Convection("tip", 400.0, 343.15),
           fem.FixedTemperature("bore", 330.0)]
    hs = fem.solve_heat(sector, 46.0, bcs, periodicity=per, solver="direct")
    hf = fem.solve_heat(full, 46.0, bcs, solver="direct")
    assert hs.balance.relative_imbalance <= 1e-9
    assert 24 * hs.balance.fixed_temperature_out["bore"] == pytest.approx(
        hf.balance.fixed_temperature_out["bore"], rel=1e-9)
    assert np.abs(hs.temperature(full.p) - hf.nodal_temperature).max() <= REL * 100.0


def test_inconsistent_values_on_the_image_cut_are_refused():
    # u prescribed on the image cut must be the rotation of u on the source cut
    sector = gear_mesh(GS, "ring", 3.0, sector=True)
    per = Periodicity(2 * math.pi / 96, "cut_start", "cut_end")
    wrong = fem.FixedDisplacement("outer", ux=1e-6, uy=0.0)   # a translation is not cyclic
    with pytest.raises(ValueError, match="do not follow"):
        fem.solve_thermoelastic(sector, 300.0, STEEL, fixed=(wrong,), periodicity=per)


@pytest.mark.parametrize("z", [17, 30, 96])
def test_a_tooth_pitch_sector_counts_z_sectors(z):
    """Periodicity(2π/z).n_sectors is z (the thermal chain multiplies a sector's heat by it)."""
    per = Periodicity(2 * math.pi / z, "cut_lo", "cut_hi")
    assert per.n_sectors == z
