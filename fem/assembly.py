"""Vectorised assembly of the P1 (affine triangle) matrices of :mod:`.forms`.

skfem assembles any form by evaluating it at every quadrature point for
every pair of local basis functions (36 kernel calls for a vector P1
element).  For affine P1 triangles (and tetrahedra) the gradients are constant on each
element, so the stiffness matrices reduce to

    K_e[i, j] = (sum_q k_q dx_q) grad phi_i . grad phi_j                   (conduction)
    K_e[i, j] = (sum_q lam_q dx_q) div phi_i div phi_j
              + 2 (sum_q mu_q dx_q) eps(phi_i) : eps(phi_j)                 (elasticity)

with the element-averaged coefficients, and the coefficient mass matrix
(exchange / end-face sink) to ``sum_q h_q phi_i phi_j dx_q``.  The gradients,
basis values and weights are skfem's own (``basis.basis``, ``basis.dx``), so
the matrices equal :func:`skfem.asm` of the corresponding forms to round-off
(tests/fem/test_assembly.py).  :func:`supports` says when the fast path applies;
the callers fall back to skfem otherwise (P2, curved MeshTri2).  The same
formulas hold in 3D (P1 on MeshTet1).
"""
from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sp
from skfem import Basis, ElementTetP1, ElementTriP1, ElementVector, MeshTet1, MeshTri1
from skfem.quadrature import get_quadrature

__all__ = ["supports", "conduction", "exchange", "elastic_stiffness", "cell_basis"]


def _elem_key(elem):
    if isinstance(elem, ElementVector):
        return ("vector", elem.dim, _elem_key(elem.elem))
    return (type(elem).__module__, type(elem).__qualname__)


_BASES = {}  # id(mesh) -> (weakref to mesh, WeakValueDictionary of its bases)


def cell_basis(mesh, elem, intorder=None, quadrature=None):
    """``skfem.Basis(mesh, elem, ...)``, shared while it is alive.

    Building a CellBasis costs seconds at 1e6 nodes (mapping, transformed
    gradients at every quadrature point).  The bases are kept weakly on the
    mesh, keyed by element and quadrature rule: a heat solve and the
    thermoelastic solve on its temperature (whose P1 temperature is needed at
    the same quadrature points) share one scalar basis while the heat
    solution holds it, and every basis of the mesh shares one affine mapping.
    Nothing is kept alive by the cache itself.
    """
    if quadrature is None:
        quadrature = get_quadrature(mesh.refdom,
                                    intorder if intorder is not None else 2 * elem.maxdeg)
    X, W = (np.asarray(q, dtype=float) for q in quadrature)
    key = (_elem_key(elem), X.shape, X.tobytes(), W.tobytes())
    # kept beside the mesh, not on it (a mesh must stay picklable)
    entry = _BASES.get(id(mesh))
    if entry is None or entry[0]() is not mesh:
        try:
            entry = _BASES[id(mesh)] = (weakref.ref(mesh), weakref.WeakValueDictionary())
            weakref.finalize(mesh, _BASES.pop, id(mesh), None)
        except TypeError:  # not weak-referenceable: no cache
            return Basis(mesh, elem, quadrature=(X, W))
    cache = entry[1]
    b = cache.get(key)
    if b is None:
        mapping = next((v.mapping for v in list(cache.values())), None)
        b = Basis(mesh, elem, quadrature=(X, W), mapping=mapping)
        cache[key] = b
    return b


_P1 = {MeshTri1: ElementTriP1, MeshTet1: ElementTetP1}


def supports(basis) -> bool:
    """True for scalar or vector P1 on an affine triangle or tetrahedral mesh."""
    p1 = _P1.get(type(basis.mesh))
    if p1 is None:
        return False
    e = basis.elem
    if isinstance(e, ElementVector):
        return type(e.elem) is p1 and e.dim == basis.mesh.dim()
    return type(e) is p1


def _coo(basis, Ke):
    """CSR matrix from element matrices ``Ke`` (nb, nb, nelems)."""
    dofs = basis.element_dofs  # (nb, nelems)
    nb = dofs.shape[0]
    idx = dofs.astype(np.int32) if basis.N < 2 ** 31 else dofs
    rows = np.broadcast_to(idx[:, None, :], (nb, nb, idx.shape[1])).ravel()
    cols = np.broadcast_to(idx[None, :, :], (nb, nb, idx.shape[1])).ravel()
    A = sp.coo_matrix((Ke.ravel(), (rows, cols)), shape=(basis.N, basis.N)).tocsr()
    A.sum_duplicates()
    return A


def conduction(basis, k) -> sp.csr_matrix:
    """``int k grad u . grad v`` for scalar P1; ``k`` at quadrature points (nelems, nqp)."""
    kbar = np.sum(np.broadcast_to(k, basis.dx.shape) * basis.dx, axis=1)  # (nelems,)
    g = np.array([basis.basis[i][0].grad[:, :, 0] for i in range(basis.Nbfun)])  # (nb, dim, ne)
    Ke = np.einsum("ide,jde->ije", g, g)
    Ke *= kbar
    return _coo(basis, Ke)


def exchange(basis, h) -> sp.csr_matrix:
    """``int h u v`` for scalar P1 (cells or facets); ``h`` at quadrature points."""
    phi = np.array([np.asarray(basis.basis[i][0]) for i in range(basis.Nbfun)])  # (nb, ne, nq)
    hw = np.broadcast_to(h, basis.dx.shape) * basis.dx
    Ke = np.einsum("ieq,jeq,eq->ije", phi, phi, hw)
    return _coo(basis, Ke)


def elastic_stiffness(basis, lam, mu) -> sp.csr_matrix:
    """``int lam tr eps(u) tr eps(v) + 2 mu eps(u):eps(v)`` for vector P1."""
    lbar = np.sum(np.broadcast_to(lam, basis.dx.shape) * basis.dx, axis=1)
    mbar = np.sum(np.broadcast_to(mu, basis.dx.shape) * basis.dx, axis=1)
    G = np.array([basis.basis[i][0].grad[:, :, :, 0] for i in range(basis.Nbfun)])  # (nb,d,d,ne)
    eps = 0.5 * (G + np.swapaxes(G, 1, 2))
    tr = np.einsum("iaae->ie", eps)  # (nb, ne)
    nb, d = eps.shape[0], eps.shape[1]
    E = np.ascontiguousarray(np.moveaxis(eps.reshape(nb, d * d, -1), -1, 0))  # (ne, nb, d²)
    Ke = np.moveaxis(np.matmul(E, np.swapaxes(E, 1, 2)), 0, -1)  # eps_i : eps_j, batched GEMM
    Ke *= 2.0 * mbar
    Ke += np.einsum("ie,je->ije", tr, tr) * lbar
    return _coo(basis, Ke)
