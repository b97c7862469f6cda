"""AMG-preconditioned CG agrees with the direct solver; failures are reported."""
import numpy as np
import pytest

from planetherm.fem import (Convection, EndFaces, FixedTemperature, HeatFlux, SolverError,
                            solve_heat, solve_linear, solve_thermoelastic)
from planetherm.fem.solvers import pardiso_available
from planetherm.fem.simple_meshes import annulus_mesh

A, B = 0.05, 0.11


@pytest.fixture(scope="module")
def ring():
    return annulus_mesh(A, B, 24)  # ~ 9e3 vertices


def heat_bcs():
    return [HeatFlux("inner", lambda x: 2e4 * (1 + np.cos(3 * np.arctan2(x[1], x[0])))),
            Convection("outer", 300.0, 343.15)]


def test_heat_amg_matches_direct(ring):
    ef = EndFaces(0.03, lambda x: 50 + 1e4 * (x[0] ** 2 + x[1] ** 2), 343.15)
    d = solve_heat(ring, 46.0, heat_bcs(), end_faces=ef, solver="direct")
    a = solve_heat(ring, 46.0, heat_bcs(), end_faces=ef, solver="amg")
    assert (d.solver.method, a.solver.method) == ("direct", "amg")
    rise = d.dofs - 343.15
    assert np.max(np.abs(a.dofs - d.dofs)) < 1e-8 * np.max(np.abs(rise))
    for s in (d, a):
        assert s.balance.relative_imbalance <= 1e-9


@pytest.mark.parametrize("fixed", [(), ("outer",)])
def test_thermoelastic_amg_matches_direct(ring, steel, fixed):
    T = lambda x: 330.0 + 2e3 * (x[0] ** 2 + x[1] ** 2) + 5 * np.sin(3 * x[1] / A)
    d = solve_thermoelastic(ring, T, steel, fixed=fixed, solver="direct")
    a = solve_thermoelastic(ring, T, steel, fixed=fixed, solver="amg")
    assert a.solver.method == "amg" and a.solver.iterations < 200
    assert np.max(np.abs(a.dofs - d.dofs)) < 1e-7 * np.max(np.abs(d.dofs))


def test_auto_switches_on_dof_threshold(ring):
    s = solve_heat(ring, 46.0, heat_bcs())
    assert s.solver.method == "direct"
    A_ = s.basis.mesh  # noqa: F841
    import scipy.sparse as sp
    M = sp.diags(np.full(10, 2.0)) - sp.eye(10, k=1) - sp.eye(10, k=-1)
    x, rep = solve_linear(M, np.ones(10), solver="auto", direct_max_dofs=5)
    assert rep.method == ("pardiso" if pardiso_available() else "amg")
    assert np.allclose(M @ x, 1.0)


needs_pardiso = pytest.mark.skipif(not pardiso_available(), reason="pypardiso not installed")


@needs_pardiso
def test_heat_pardiso_matches_direct_and_closes_balance(ring):
    ef = EndFaces(0.03, lambda x: 50 + 1e4 * (x[0] ** 2 + x[1] ** 2), 343.15)
    d = solve_heat(ring, 46.0, heat_bcs(), end_faces=ef, solver="direct")
    p = solve_heat(ring, 46.0, heat_bcs(), end_faces=ef, solver="pardiso")
    assert p.solver.method == "pardiso" and p.solver.relative_residual < 1e-10
    rise = d.dofs - 343.15
    assert np.max(np.abs(p.dofs - d.dofs)) < 1e-10 * np.max(np.abs(rise))
    assert p.balance.relative_imbalance <= 1e-9
    # k(T) by Picard: the PARDISO analysis is reused across passes
    k = lambda T: 46.0 * (1.0 - 1e-3 * (T - 343.15))
    dk = solve_heat(ring, k, heat_bcs(), end_faces=ef, solver="direct")
    pk = solve_heat(ring, k, heat_bcs(), end_faces=ef, solver="pardiso")
    assert pk.picard_iterations == dk.picard_iterations > 1
    assert np.max(np.abs(pk.dofs - dk.dofs)) < 1e-9 * np.max(np.abs(rise))
    assert pk.balance.relative_imbalance <= 1e-9


@needs_pardiso
@pytest.mark.parametrize("fixed", [(), ("outer",)])
def test_thermoelastic_pardiso_matches_direct(ring, steel, fixed):
    T = lambda x: 330.0 + 2e3 * (x[0] ** 2 + x[1] ** 2) + 5 * np.sin(3 * x[1] / A)
    d = solve_thermoelastic(ring, T, steel, fixed=fixed, solver="direct")
    p = solve_thermoelastic(ring, T, steel, fixed=fixed, solver="pardiso")
    assert p.solver.method == "pardiso"
    assert np.max(np.abs(p.dofs - d.dofs)) < 1e-9 * np.max(np.abs(d.dofs))


@needs_pardiso
def test_pardiso_indefinite_matrix():
    import scipy.sparse as sp
    M = (sp.diags(np.full(50, 2.0)) - sp.eye(50, k=1) - sp.eye(50, k=-1)).tocsr()
    M[10, 10] = -5.0  # not positive definite
    with pytest.raises(SolverError, match="pardiso"):
        solve_linear(M, np.ones(50), solver="pardiso")


def test_residual_failure_raises():
    import scipy.sparse as sp
    n = 4000
    M = (sp.diags(np.full(n, 2.0)) - sp.eye(n, k=1) - sp.eye(n, k=-1)).tocsr()
    M[0, 0] = 1.0  # one Neumann end: well-posed but slow without enough iterations
    with pytest.raises(SolverError, match="relative residual"):
        solve_linear(M, np.ones(n), fixed_dofs=[n - 1], solver="amg", maxiter=1, rtol=1e-14)
    with pytest.raises(ValueError, match="solver="):
        solve_linear(M, np.ones(n), solver="cholesky")


def test_input_errors_name_the_field(ring, steel):
    with pytest.raises(ValueError, match=r"conductivity = -1.0 W/\(m K\) out of range"):
        solve_heat(ring, -1.0, heat_bcs())
    with pytest.raises(KeyError, match=r"unknown boundary 'bore'.*\['inner', 'outer'\]"):
        solve_heat(ring, 46.0, [FixedTemperature("bore", 300.0)])
    with pytest.raises(ValueError, match=r"Convection.h = -5.0 out of range"):
        Convection("outer", -5.0, 300.0)
    with pytest.raises(ValueError, match="order = 3"):
        solve_heat(ring, 46.0, heat_bcs(), order=3)
    with pytest.raises(ValueError, match="singular"):
        solve_heat(ring, 46.0, [HeatFlux("inner", 1.0)])
    with pytest.raises(ValueError, match="plane = 'membrane'"):
        solve_thermoelastic(ring, 300.0, steel, plane="membrane")
    with pytest.raises(ValueError, match=r"k\(T\) = .* out of range"):
        solve_heat(ring, lambda T: 46.0 - T, heat_bcs())
    with pytest.raises(KeyError, match="unknown boundary 'rim'"):
        solve_thermoelastic(ring, 300.0, steel, fixed=["rim"])


def test_release_cache_drops_what_solve_linear_kept():
    """release_cache(cache): the kept AMG hierarchy (and PARDISO factors) leave the cache; a
    missing or empty cache is a no-op."""
    from planetherm.fem.solvers import release_cache

    cache = {"hierarchy": object(), "other": 1}
    release_cache(cache)
    assert "hierarchy" not in cache and cache == {"other": 1}
    release_cache(None)
    release_cache({})


def test_pardiso_symmetric_storage_is_the_upper_triangle():
    """PARDISO's real symmetric mode reads the upper triangle with the diagonal, rows sorted
    (MKL manual, "Sparse matrix storage formats"): _upper_csr of an unsorted CSR matrix must be
    scipy's triu of it, entry for entry. Needs no pypardiso."""
    import scipy.sparse as sp

    from planetherm.fem.solvers import _upper_csr

    rng = np.random.default_rng(3)
    B = sp.random(30, 30, density=0.2, random_state=rng, format="csr")
    A = (B + B.T + sp.identity(30)).tocsr()
    A.indices, A.data = A.indices.copy(), A.data.copy()
    A.has_sorted_indices = False
    for r in range(30):  # reverse each row's column order: unsorted storage
        lo, hi = A.indptr[r], A.indptr[r + 1]
        A.indices[lo:hi], A.data[lo:hi] = A.indices[lo:hi][::-1].copy(), A.data[lo:hi][::-1].copy()
    U = _upper_csr(A)
    ref = sp.triu(A, format="csr")
    ref.sort_indices()
    np.testing.assert_array_equal(U.indptr, ref.indptr)
    np.testing.assert_array_equal(U.indices, ref.indices)
    np.testing.assert_array_equal(U.data, ref.data)


def test_pardiso_controls_are_the_documented_ones():
    """The controls the solvers module documents (MKL manual numbering): iparm(1) = 1 (use the
    given values, not the defaults), iparm(2) = 3 (OpenMP nested-dissection ordering) and
    iparm(24) = 1 (two-level factorisation), no scaling or matching (iparm(11) = iparm(13) = 0,
    SPD), pivot perturbation 1e-8 (iparm(10) = 8), up to 2 refinement steps (iparm(8) = 0)."""
    from planetherm.fem.solvers import PARDISO_IPARM

    assert {k: PARDISO_IPARM[k] for k in (1, 2, 8, 10, 11, 13, 24)} == {1: 1, 2: 3, 8: 0, 10: 8, 11: 0, 13: 0, 24: 1}
