"""fem/heat.py: input errors of solve_heat, Fourier's law of HeatSolution.heat_flux_density, the
Picard starting temperature and the text of HeatBalance.summary().

References:
* slab 0 <= x <= L with T(0) = T1, T(L) = T2, insulated top and bottom, constant k: the exact
  solution T = T1 + (T2 - T1) x / L is linear, hence reproduced by P1 to round-off; the Fourier
  flux is q = -k (T2 - T1) / L e_x (Incropera, Fundamentals of Heat and Mass Transfer, §3.1).
* HeatBalance.summary(): the numbers formatted by hand from the fields set in the test.
"""
import dataclasses

import numpy as np
import pytest
from skfem import Basis, ElementTriP1, MeshQuad

from planetherm.fem import Convection, EndFaces, FixedTemperature, solve_heat
from planetherm.fem.heat import HeatBalance, interpolate_scalar
from planetherm.fem.simple_meshes import unit_square_mesh
from planetherm.geometry.mesh3d import extrude

T1, T2 = 300.0, 400.0
SLAB = [FixedTemperature("left", T1), FixedTemperature("right", T2)]
PTS = np.array([[0.1, 0.5, 0.9, 0.3], [0.2, 0.5, 0.7, 0.95]])


def _slab(conductivity=10.0, **kw):
    return solve_heat(unit_square_mesh(2), conductivity, SLAB, solver="direct", **kw)


def test_heat_flux_density_is_fourier_law_on_a_slab():
    # L = 1 m, k = 10 W/(m K): q = -10 * 100 / 1 = -1000 W/m^2 along x, 0 along y
    q = _slab(10.0).heat_flux_density(PTS)
    assert q.shape == (2, 4)
    # round-off of a P1 gradient on a 4 x 4 grid of 0.25 m cells: ~1e-13 relative
    assert q[0] == pytest.approx(np.full(4, -1000.0), rel=1e-12)
    assert np.abs(q[1]).max() <= 1e-9


def test_a_material_passed_as_conductivity_gives_its_k(steel):
    # steel fixture k = 46 W/(m K): q_x = -46 * 100 = -4600 W/m^2
    q = _slab(steel).heat_flux_density(PTS)
    assert q[0] == pytest.approx(np.full(4, -4600.0), rel=1e-12)


def test_heat_flux_density_evaluates_k_at_the_local_temperature():
    # the same linear field with k(T) = 0.1 T W/(m K): q_x = -0.1 T(x) * 100 = -10 T(x),
    # T(x) = 300 + 100 x (the slab solution above)
    sol = dataclasses.replace(_slab(10.0), conductivity=lambda T: 0.1 * T)
    q = sol.heat_flux_density(PTS)
    assert q[0] == pytest.approx(-10.0 * (T1 + 100.0 * PTS[0]), rel=1e-12)


def test_picard_starts_from_the_given_temperature():
    # k(T) = 1 + 0.01 T and both walls at 300 K: the solution is T = 300 K uniformly. Starting
    # from the default (mean of the fixed temperatures = 300 K) the first pass already gives
    # it (one solve); started at 400 K the first pass changes T by 100 K, the second by 0.
    k = lambda T: 1.0 + 0.01 * T  # noqa: E731
    bcs = [FixedTemperature("left", 300.0), FixedTemperature("right", 300.0)]
    mesh = unit_square_mesh(1)
    default = solve_heat(mesh, k, bcs, solver="direct")
    started = solve_heat(mesh, k, bcs, solver="direct", initial_temperature_k=400.0)
    assert default.picard_iterations == 1
    assert started.picard_iterations == 2
    assert np.allclose(started.dofs, 300.0, rtol=1e-13, atol=0)


def test_solve_heat_refuses_bad_conductivity_mesh_and_bc_types():
    mesh = unit_square_mesh(1)
    with pytest.raises(TypeError, match=r"conductivity must be a number \[W/\(m K\)\].*'steel'"):
        solve_heat(mesh, "steel", SLAB)
    with pytest.raises(TypeError, match="conductivity must be a number"):
        solve_heat(mesh, None, SLAB)
    with pytest.raises(ValueError, match=r"conductivity = 0.0 W/\(m K\) out of range: must be > 0"):
        solve_heat(mesh, 0.0, SLAB)
    with pytest.raises(TypeError, match=r"mesh must be a triangular skfem mesh .* or an affine MeshTet; got MeshQuad1"):
        solve_heat(MeshQuad().with_boundaries({"left": lambda x: x[0] < 1e-12}), 1.0,
                   [FixedTemperature("left", 300.0)])
    with pytest.raises(TypeError, match=r"bcs entries must be HeatFlux, Convection or FixedTemperature; got 300.0"):
        solve_heat(mesh, 1.0, [FixedTemperature("left", 300.0), 300.0])


def test_negative_convection_or_end_face_coefficients_are_refused():
    mesh = unit_square_mesh(1)
    # h(x) = -5 + 0 x: min -5 W/(m^2 K)
    neg = lambda x: -5.0 + 0.0 * x[0]  # noqa: E731
    with pytest.raises(ValueError, match=r"Convection\('left'\)\.h min = -5.0 W/\(m\^2 K\) out of range: must be >= 0"):
        solve_heat(mesh, 1.0, [Convection("left", neg, 300.0), FixedTemperature("right", 300.0)])
    with pytest.raises(ValueError, match=r"EndFaces\.h min = -5.0 W/\(m\^2 K\) out of range: must be >= 0"):
        solve_heat(mesh, 1.0, SLAB, end_faces=EndFaces(0.01, neg, 300.0))
    # h(x) = 0 everywhere is the limit and is accepted: no heat exchanged there
    zero = lambda x: 0.0 * x[0]  # noqa: E731
    sol = solve_heat(mesh, 10.0, SLAB + [Convection("top", zero, 500.0)],
                     end_faces=EndFaces(0.01, zero, 500.0), solver="direct")
    assert sol.balance.convected_out["top"] == 0.0 and sol.balance.end_face_sink == 0.0
    # the slab is unchanged: heat through the walls +-k (T2 - T1) / L * height = +-1000 W/m
    assert sol.balance.fixed_temperature_out["left"] == pytest.approx(1000.0, rel=1e-12)
    assert sol.balance.fixed_temperature_out["right"] == pytest.approx(-1000.0, rel=1e-12)


def test_end_faces_and_periodicity_must_have_their_types():
    mesh = unit_square_mesh(1)
    with pytest.raises(TypeError, match=r"end_faces must be an EndFaces; got \(0.01, 10.0, 300.0\)"):
        solve_heat(mesh, 1.0, SLAB, end_faces=(0.01, 10.0, 300.0))
    with pytest.raises(TypeError, match=r"periodicity must be a Periodicity; got 'quarter'"):
        solve_heat(mesh, 1.0, SLAB, periodicity="quarter")
    # in 3D the end faces become convection boundaries: same type check
    mesh3 = extrude(mesh, 0.1, 1, grading=0.0)
    with pytest.raises(TypeError, match=r"end_faces must be an EndFaces; got 5.0"):
        solve_heat(mesh3, 1.0, SLAB, end_faces=5.0)


def test_interpolate_scalar_checks_the_vector_length():
    basis = Basis(unit_square_mesh(1), ElementTriP1())   # 9 vertices -> 9 dofs
    with pytest.raises(ValueError, match="vector has 8 entries; the basis has 9 dofs"):
        interpolate_scalar(basis, np.zeros(8))
    # a linear function 2 x + 3 y is reproduced exactly at the quadrature points
    w = 2.0 * basis.doflocs[0] + 3.0 * basis.doflocs[1]
    xq = np.asarray(basis.global_coordinates())
    assert interpolate_scalar(basis, w) == pytest.approx(2.0 * xq[0] + 3.0 * xq[1], abs=1e-14)


def test_balance_summary_lists_every_term_by_hand():
    bal = HeatBalance(flux_in={"flank": 120.0, "tip": 30.0},
                      convected_out={"root": 100.0},
                      fixed_temperature_out={"bore": 40.0},
                      end_face_sink=15.0, source=5.0)
    # heat in = 120 + 30 + 5 = 155; heat out = 100 + 15 + 40 = 155 -> imbalance 0
    text = bal.summary().splitlines()
    assert text == [
        "heat in  155 W/m",
        "heat out 155 W/m",
        "  flux in                 flank: 120 W/m",
        "  flux in                   tip: 30 W/m",
        "  convected                root: 100 W/m",
        "  fixed T out              bore: 40 W/m",
        "  end faces: 15 W/m, source: 5 W/m",
        "relative imbalance 0.00e+00",
    ]


def test_balance_summary_of_an_unbalanced_3d_solution():
    # in = 10 + 2 = 12 W, out = 9 + 0 + 1 = 10 W: imbalance 2 W; the scale is half the sum of
    # the absolute terms, (10 + 9 + 1 + 0 + 2) / 2 = 11 -> relative 2 / 11 = 1.82e-01
    bal = HeatBalance({"a": 10.0}, {"end_face_0": 9.0}, {"b": 1.0}, 0.0, 2.0, unit="W")
    assert bal.heat_in == 12.0 and bal.heat_out == 10.0 and bal.imbalance == 2.0
    assert bal.relative_imbalance == pytest.approx(2.0 / 11.0, rel=1e-15)
    # names right-aligned in 16 characters
    assert bal.summary().splitlines() == [
        "heat in  12 W",
        "heat out 10 W",
        "  flux in                     a: 10 W",
        "  convected          end_face_0: 9 W",
        "  fixed T out                 b: 1 W",
        "  end faces: 0 W, source: 2 W",
        "relative imbalance 1.82e-01",
    ]


def test_an_empty_balance_has_zero_relative_imbalance():
    bal = HeatBalance({}, {}, {}, 0.0, 0.0)
    assert bal.relative_imbalance == 0.0
    assert bal.summary().splitlines() == ["heat in  0 W/m", "heat out 0 W/m",
                                          "  end faces: 0 W/m, source: 0 W/m",
                                          "relative imbalance 0.00e+00"]
