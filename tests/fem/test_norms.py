"""Error norms' default quadrature (sampled mutation campaign, docs/testing.md). Reference: with
u_h = 0 the L2 error is ‖u‖ itself, for u = x^q on the unit square ∫∫ x^{2q} = 1/(2q + 1)
exactly; the default rule (order 2p + 4 for P_p elements) must integrate u² of degree 2q = 2p + 4
exactly, a rule of lower order does not (on a coarse mesh the quadrature error is far above
round-off)."""
import numpy as np
import pytest
from skfem import Basis, ElementTriP1, ElementTriP2

from planetherm.fem.norms import error_norms
from planetherm.fem.simple_meshes import unit_square_mesh


@pytest.mark.parametrize("elem, p", [(ElementTriP1(), 1), (ElementTriP2(), 2)])
def test_default_quadrature_is_exact_for_degree_two_p_plus_four(elem, p):
    basis = Basis(unit_square_mesh(1), elem)
    q = p + 2
    l2, h1 = error_norms(basis, np.zeros(basis.N), lambda x: x[0] ** q,
                         exact_gradient=lambda x: np.array([q * x[0] ** (q - 1), 0 * x[1]]))
    assert l2 == pytest.approx(np.sqrt(1.0 / (2 * q + 1)), rel=1e-13)
    # |∇u|² = q² x^{2q−2}: ∫∫ = q²/(2q − 1)
    assert h1 == pytest.approx(np.sqrt(q * q / (2 * q - 1)), rel=1e-13)
