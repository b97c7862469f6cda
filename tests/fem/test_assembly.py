"""The vectorised P1 assembly equals skfem's assembly of the same forms.

Reference: skfem.asm of planetherm.fem.forms (conduction, exchange,
elastic_stiffness) with the same quadrature-point coefficients; equal to
round-off (1e-12 relative to the largest entry).
"""
import numpy as np
import pytest
from skfem import Basis, ElementTriP1, ElementTriP2, ElementVector, FacetBasis, asm

from planetherm.fem import assembly, forms
from planetherm.fem.heat import interpolate_scalar
from planetherm.fem.simple_meshes import annulus_mesh


@pytest.fixture(scope="module")
def mesh():
    return annulus_mesh(0.05, 0.11, 6)


def _rel(A, B):
    return abs(A - B).max() / abs(B).max()


def test_conduction_and_exchange_match_skfem(mesh):
    b = Basis(mesh, ElementTriP1())
    rng = np.random.default_rng(1)
    k = 40.0 + 10.0 * rng.random(b.dx.shape)
    h = 1e3 * rng.random(b.dx.shape)
    assert assembly.supports(b)
    assert _rel(assembly.conduction(b, k), asm(forms.conduction, b, k=k)) < 1e-12
    assert _rel(assembly.exchange(b, h), asm(forms.exchange, b, h=h)) < 1e-12
    fb = FacetBasis(mesh, ElementTriP1(), facets=mesh.boundaries["outer"])
    hf = 1e2 * (1.0 + rng.random(fb.dx.shape))
    assert _rel(assembly.exchange(fb, hf), asm(forms.exchange, fb, h=hf)) < 1e-12


def test_elastic_stiffness_matches_skfem(mesh):
    b = Basis(mesh, ElementVector(ElementTriP1()))
    rng = np.random.default_rng(2)
    lam = 1e11 * (1.0 + rng.random(b.dx.shape))
    mu = 8e10 * (1.0 + rng.random(b.dx.shape))
    assert assembly.supports(b)
    assert _rel(assembly.elastic_stiffness(b, lam, mu),
                asm(forms.elastic_stiffness, b, lam=lam, mu=mu)) < 1e-12


def test_fast_path_only_for_affine_p1(mesh):
    assert not assembly.supports(Basis(mesh, ElementTriP2()))
    assert not assembly.supports(Basis(mesh, ElementVector(ElementTriP2())))
    curved = annulus_mesh(0.05, 0.11, 3, curved=True)
    assert not assembly.supports(Basis(curved, ElementTriP1()))
    # the vector kernel is the 2-component one of a triangle mesh: a 1- or 3-component P1 field
    # on triangles is not a displacement it can assemble
    assert assembly.supports(Basis(mesh, ElementVector(ElementTriP1())))
    for dim in (1, 3):
        assert not assembly.supports(Basis(mesh, ElementVector(ElementTriP1(), dim)))


@pytest.mark.parametrize("elem", [ElementTriP1(), ElementTriP2()])
def test_interpolate_scalar_matches_skfem(mesh, elem):
    b = Basis(mesh, elem)
    w = np.sin(7 * b.doflocs[0]) * np.cos(5 * b.doflocs[1])
    assert np.allclose(interpolate_scalar(b, w), np.asarray(b.interpolate(w)), rtol=0, atol=1e-14)
