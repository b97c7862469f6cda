"""The vectorised P1 assembly on tetrahedra equals skfem's assembly of the same forms.

Reference: skfem.asm of planetherm.fem.forms with the same quadrature-point coefficients;
equal to round-off (1e-12 relative to the largest entry).
"""
import numpy as np
from skfem import Basis, ElementTetP1, ElementTetP2, ElementVector, FacetBasis, asm

from planetherm.fem import assembly, forms
from planetherm.fem.simple_meshes import annulus_mesh
from planetherm.geometry.mesh3d import extrude


def _rel(A, B):
    return abs(A - B).max() / abs(B).max()


def test_tet_p1_assembly_matches_skfem():
    mesh = extrude(annulus_mesh(0.05, 0.11, 3), 0.03, 3)
    rng = np.random.default_rng(3)
    b = Basis(mesh, ElementTetP1())
    k = 40.0 + 10.0 * rng.random(b.dx.shape)
    assert assembly.supports(b)
    assert _rel(assembly.conduction(b, k), asm(forms.conduction, b, k=k)) < 1e-12
    fb = FacetBasis(mesh, ElementTetP1(), facets=mesh.boundaries["end_face_1"])
    hf = 1e2 * (1.0 + rng.random(fb.dx.shape))
    assert _rel(assembly.exchange(fb, hf), asm(forms.exchange, fb, h=hf)) < 1e-12
    v = Basis(mesh, ElementVector(ElementTetP1()))
    lam = 1e11 * (1.0 + rng.random(v.dx.shape))
    mu = 8e10 * (1.0 + rng.random(v.dx.shape))
    assert assembly.supports(v)
    assert _rel(assembly.elastic_stiffness(v, lam, mu),
                asm(forms.elastic_stiffness, v, lam=lam, mu=mu)) < 1e-12
    assert not assembly.supports(Basis(mesh, ElementTetP2()))
