"""Input checks of the boundary-condition records (fem/boundary.py) and the coefficient
evaluation (fem/coefficients.py).

References: the documented ranges of the docstrings -- HeatFlux.q any finite number,
Convection.h >= 0, Convection.t_inf > 0, FixedTemperature.value > 0, EndFaces.face_width_m
> 0 (a number, not a callable), FixedDisplacement needs at least one component; a boundary
must exist and have facets; a callable coefficient returns shape (N,) (a scalar is broadcast),
finite values. Every limit is tested on both sides (the exact limit and just past it).
"""
import math

import numpy as np
import pytest

from planetherm.fem import (Convection, EndFaces, FixedDisplacement, FixedTemperature,
                            HeatFlux)
from planetherm.fem.boundary import boundary_facets
from planetherm.fem.coefficients import at_points, at_quadrature
from planetherm.fem.simple_meshes import unit_square_mesh

TINY = 5e-324  # smallest positive double: "just past" a limit of 0


@pytest.mark.parametrize("bad", ["hot", None, [1.0, 2.0], object()])
def test_a_non_numeric_coefficient_is_a_type_error_naming_the_field(bad):
    with pytest.raises(TypeError, match=r"HeatFlux\.q must be a number or a callable"):
        HeatFlux("left", bad)
    with pytest.raises(TypeError, match=r"Convection\.h must be a number"):
        Convection("left", bad, 300.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_non_finite_coefficient_is_refused(bad):
    with pytest.raises(ValueError, match=r"HeatFlux\.q = .* is not finite"):
        HeatFlux("left", bad)
    with pytest.raises(ValueError, match=r"Convection\.t_inf = .* is not finite"):
        Convection("left", 10.0, bad)
    with pytest.raises(ValueError, match=r"FixedDisplacement\.uy = .* is not finite"):
        FixedDisplacement("left", ux=0.0, uy=bad)


def test_heat_flux_accepts_any_finite_sign():
    # HeatFlux.q has no range (heat may enter or leave)
    assert HeatFlux("left", -1e6).q == -1e6


def test_convection_h_limit_is_inclusive_and_t_inf_limit_exclusive():
    # h >= 0: 0 is allowed, -TINY is not
    assert Convection("left", 0.0, 300.0).h == 0.0
    with pytest.raises(ValueError, match=r"Convection\.h = .* out of range: must be >= 0"):
        Convection("left", -TINY, 300.0)
    # t_inf > 0 K: TINY is allowed, 0 is not
    assert Convection("left", 1.0, TINY).t_inf == TINY
    with pytest.raises(ValueError, match=r"Convection\.t_inf = 0.0 out of range: must be > 0"):
        Convection("left", 1.0, 0.0)


def test_fixed_temperature_must_be_above_absolute_zero():
    assert FixedTemperature("left", TINY).value == TINY
    with pytest.raises(ValueError, match=r"FixedTemperature\.value = 0.0 out of range: must be > 0"):
        FixedTemperature("left", 0.0)
    with pytest.raises(ValueError, match=r"FixedTemperature\.value = -1.0 out of range"):
        FixedTemperature("left", -1.0)


def test_end_faces_ranges_and_callable_face_width():
    assert EndFaces(TINY, 0.0, TINY).face_width_m == TINY      # b > 0, h >= 0, t_inf > 0
    with pytest.raises(ValueError, match=r"EndFaces\.face_width_m = 0.0 out of range: must be > 0"):
        EndFaces(0.0, 10.0, 300.0)
    with pytest.raises(ValueError, match=r"EndFaces\.h = .* must be >= 0"):
        EndFaces(0.01, -TINY, 300.0)
    with pytest.raises(ValueError, match=r"EndFaces\.t_inf = 0.0 out of range"):
        EndFaces(0.01, 10.0, 0.0)
    # the sink 2 h / b needs one number b, a callable face width is refused
    with pytest.raises(TypeError, match=r"EndFaces\.face_width_m must be a number"):
        EndFaces(lambda x: 0.01 + 0 * x[0], 10.0, 300.0)
    # h and t_inf may be callables of x
    ef = EndFaces(0.02, lambda x: 5.0 + 0 * x[0], lambda x: 300.0 + 0 * x[0])
    assert callable(ef.h) and callable(ef.t_inf)


def test_fixed_displacement_needs_at_least_one_component():
    with pytest.raises(ValueError, match=r"FixedDisplacement\('left'\): ux, uy and uz are all None"):
        FixedDisplacement("left", ux=None, uy=None, uz=None)
    # any single component is enough (each one of the three conditions of the check)
    assert FixedDisplacement("left", ux=None, uy=None, uz=0.0).uz == 0.0
    assert FixedDisplacement("left", ux=None, uy=0.0, uz=None).uy == 0.0
    assert FixedDisplacement("left", ux=0.0, uy=None, uz=None).ux == 0.0


def test_boundary_facets_errors_and_values():
    mesh = unit_square_mesh(1)
    # unit_square_mesh(1): 2 boundary edges per side, the left ones at x = 0
    left = boundary_facets(mesh, "left")
    assert left.size == 2
    assert np.all(mesh.p[0, mesh.facets[:, left]] == 0.0)
    with pytest.raises(KeyError, match=r"unknown boundary 'nowhere'.*\['bottom', 'left', 'right', 'top'\]"):
        boundary_facets(mesh, "nowhere")
    with pytest.raises(KeyError, match="unknown boundary 3"):
        boundary_facets(mesh, 3)
    empty = mesh.with_boundaries({"empty": np.array([], dtype=np.int64)})
    with pytest.raises(ValueError, match=r"boundary 'empty' has no facets"):
        boundary_facets(empty, "empty")


# -- coefficients ---------------------------------------------------------------------------
X = np.array([[0.0, 1.0, 2.0], [3.0, 4.0, 5.0]])


def test_at_points_constant_callable_and_scalar_returning_callable():
    assert np.array_equal(at_points(2.5, X), [2.5, 2.5, 2.5])
    # a callable returning x + y: (0+3, 1+4, 2+5)
    assert np.array_equal(at_points(lambda x: x[0] + x[1], X), [3.0, 5.0, 7.0])
    # a callable returning a scalar is broadcast to (N,)
    v = at_points(lambda x: 4.0, X)
    assert v.shape == (3,) and np.array_equal(v, [4.0, 4.0, 4.0])


def test_at_points_wrong_shape_and_non_finite_values_name_the_coefficient():
    with pytest.raises(ValueError, match=r"my\.h: callable returned shape \(2,\), expected \(3,\)"):
        at_points(lambda x: x[0][:2], X, "my.h")
    with pytest.raises(ValueError, match=r"my\.h: callable returned shape \(2, 3\)"):
        at_points(lambda x: x, X, "my.h")
    with pytest.raises(ValueError, match=r"my\.q: non-finite values"):
        at_points(lambda x: np.array([1.0, np.nan, 1.0]), X, "my.q")
    with pytest.raises(ValueError, match=r"my\.q: non-finite values"):
        at_points(math.inf, X, "my.q")
    with pytest.raises(ValueError, match=r"my\.q: non-finite values"):
        at_points(lambda x: math.inf, X, "my.q")


def test_at_quadrature_evaluates_at_the_global_quadrature_points():
    from skfem import Basis, ElementTriP1
    mesh = unit_square_mesh(1)
    basis = Basis(mesh, ElementTriP1())
    xq = np.asarray(basis.global_coordinates())
    v = at_quadrature(lambda x: 2.0 * x[0] - x[1], basis)
    assert v.shape == xq.shape[1:]
    assert np.array_equal(v, 2.0 * xq[0] - xq[1])
