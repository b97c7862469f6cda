"""3D cyclic symmetry: a one-tooth 3D sector with rotational periodicity equals the 3D whole gear.

Reference: the whole-gear 3D FE solution on the mesh that is the 3D sector rotated z times
(geometry/mesh3d.py: the same nodes and tetrahedra on every tooth, checked in
tests/geometry/test_mesh3d.py). For loads that are the same on every tooth the exact discrete
solution of the whole gear is cyclically symmetric (Zienkiewicz, Taylor & Zhu, The Finite Element
Method, 7th ed., vol. 1, §9.11): T(Qx) = T(x), u(Qx) = Q u(x) with Q the rotation about the gear
axis (u_z equal). The sector solution, rotated onto every tooth, must reproduce it to the solver
round-off; both are solved directly (SuperLU). A wrong elimination matrix (e.g. rotating u_z,
or not rotating u_x, u_y), a wrong rigid-mode treatment (a free sector keeps only the rotation
about the axis and the axial translation) or wrong sampling by rotation gives O(1) differences.
"""
import math

import numpy as np
import pytest

from planetherm import fem
from planetherm.fem.periodic import Periodicity
from planetherm.geometry.gearset import GearSet
from planetherm.geometry.mesh3d import gear_mesh_3d

GS = GearSet()
STEEL = fem.ElasticMaterial(207e9, 0.3, 11.5e-6, reference_temperature_k=293.15)
REL = 1e-6   # sector = whole gear (issue 14, "Tests")


def _bcs(wall):
    # a flank flux varying along the flank and across the width, convection everywhere else
    return [fem.HeatFlux("drive_flank", lambda x: 2e5 * (1 + 10 * np.hypot(x[0], x[1])) * (1 + 20 * x[2])),
            fem.HeatFlux("coast_flank", 5e4),
            fem.Convection("tip", 500.0, 343.15), fem.Convection("root", 300.0, 343.15),
            fem.Convection(wall, 100.0, 320.0)]


def _solve_pair(gear, order, sf, layers, fixed):
    sector = gear_mesh_3d(GS, gear, sf, layers, sector=True)
    whole = gear_mesh_3d(GS, gear, sf, layers)
    z = GS.teeth(gear)
    wall = "outer" if gear == "ring" else "bore"
    per = Periodicity(2 * math.pi / z, "cut_start", "cut_end")
    ends = fem.EndFaces(0.03, 150.0, 343.15)
    hs = fem.solve_heat(sector, 46.0, _bcs(wall), end_faces=ends, order=order, periodicity=per,
                        solver="direct")
    hf = fem.solve_heat(whole, 46.0, _bcs(wall), end_faces=ends, order=order, solver="direct")
    es = fem.solve_thermoelastic(sector, hs, STEEL, fixed=fixed, periodicity=per, solver="direct")
    ef = fem.solve_thermoelastic(whole, hf, STEEL, fixed=fixed, solver="direct")
    return z, whole, hs, hf, es, ef


def _check(z, whole, hs, hf, es, ef):
    # heat balance of the sector closes (issue 14: <= 1e-9); its input is 1/z of the gear's
    assert hs.balance.relative_imbalance <= 1e-9
    assert hs.balance.heat_in * z == pytest.approx(hf.balance.heat_in, rel=1e-12)
    x = hf.basis.doflocs                               # every dof of the whole gear, every tooth
    rise = np.abs(hf.dofs - 293.15).max()
    assert np.abs(hs.temperature(x) - hf.dofs).max() <= REL * rise
    assert es.rigid_body == ef.rigid_body
    if ef.rigid_body != "fixed":  # thermal load is self-equilibrated: the pins carry nothing
        assert es.pin_reaction_relative < 1e-9
    xe = ef.basis.doflocs[:, ef.basis.nodal_dofs[0]]
    u_f = ef.displacement(xe)
    assert np.abs(es.displacement(xe) - u_f).max() <= REL * np.abs(u_f).max()
    # stress needs the rotated displacement gradient; at element centroids on every tooth
    c = whole.p[:, whole.t].mean(axis=1)[:, ::9]
    s_f = ef.stress(c)
    assert np.abs(es.stress(c) - s_f).max() <= REL * np.abs(s_f).max()
    # vertex-averaged von Mises (cut vertices average both sides of the cut)
    assert es.nodal_stress()["von_mises"].max() == pytest.approx(ef.nodal_stress()["von_mises"].max(), rel=REL)


@pytest.mark.parametrize("gear", ["sun", "planet", "ring"])
def test_3d_sector_equals_the_3d_whole_gear_p1(gear):
    fixed = ("outer",) if gear == "ring" else ()     # ring clamped (ANSYS fixed support)
    _check(*_solve_pair(gear, 1, 3.0, 2, fixed))


def test_3d_ring_sector_with_radial_support():
    # the radially supported ring keeps the rotation about the axis and the axial translation,
    # in the sector as in the whole gear ("2 rigid modes free")
    z, whole, hs, hf, es, ef = _solve_pair("ring", 1, 3.0, 2, (fem.RadialSupport("outer"),))
    assert es.rigid_body == "2 rigid modes free"
    _check(z, whole, hs, hf, es, ef)


@pytest.mark.slow
def test_3d_sector_equals_the_3d_whole_gear_p2():
    _check(*_solve_pair("sun", 2, 4.0, 1, ()))


def test_free_3d_sector_uniform_heating_is_pure_expansion():
    # A free body at uniform ΔT: u = α ΔT (x − x_c) exactly (Timoshenko & Goodier §150). The
    # sector removes only the cyclic rigid motions; with x_c on the axis at mid-width
    # (the whole gear's centroid) the sector must give exactly this field.
    sector = gear_mesh_3d(GS, "sun", 3.0, 2, sector=True)
    per = Periodicity(2 * math.pi / 24, "cut_start", "cut_end")
    es = fem.solve_thermoelastic(sector, 393.15, STEEL, periodicity=per, solver="direct")
    p = sector.p - np.array([[0.0], [0.0], [0.5 * GS.face_width_m]])
    exact = 11.5e-6 * 100.0 * p
    assert np.abs(es.nodal_displacement - exact).max() <= 1e-9 * np.abs(exact).max()
    assert np.abs(es.stress(sector.p[:, ::7])).max() < 1e-6 * 207e9 * 11.5e-6 * 100.0


def test_3d_sector_refuses_non_cyclic_wall_data():
    sector = gear_mesh_3d(GS, "ring", 3.0, 1, sector=True)
    per = Periodicity(2 * math.pi / 96, "cut_start", "cut_end")
    wrong = fem.FixedDisplacement("outer", ux=1e-6, uy=0.0)   # a translation is not cyclic
    with pytest.raises(ValueError, match="do not follow"):
        fem.solve_thermoelastic(sector, 300.0, STEEL, fixed=(wrong,), periodicity=per)
    with pytest.raises(ValueError, match="radial displacement"):
        fem.solve_thermoelastic(sector, 300.0, STEEL, periodicity=per,
                                fixed=(fem.RadialSupport("outer", u_r=lambda x: 1e-6 * x[1]),))


def test_tet_locator_finds_points_of_elements_long_across_the_layer():
    # One layer over the face width: the tetrahedra are 30 mm tall and ~2 mm wide, so the
    # elements around a vertical edge's midpoint are not among its nearest centroids. Reference:
    # a quadratic is reproduced exactly by its P2 interpolant, at every dof location.
    from skfem import Basis, ElementTetP2
    from planetherm.fem.points import FEField
    from planetherm.fem.points3d import TetLocator

    mesh = gear_mesh_3d(GS, "sun", 4.0, 1, sector=True)
    basis = Basis(mesh, ElementTetP2())
    f = lambda x: x[0] ** 2 + 3 * x[1] * x[2] + x[2] ** 2  # noqa: E731
    field = FEField(basis, f(basis.doflocs), TetLocator(mesh, basis.mapping))
    assert np.abs(field.values(basis.doflocs) - f(basis.doflocs)).max() <= 1e-12 * 0.03 ** 2
