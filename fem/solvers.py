"""Linear solvers for the assembled FE systems: direct, PARDISO or AMG-preconditioned CG.

``solver="auto"`` uses a sparse direct factorisation (SuperLU, COLAMD column
ordering) up to :data:`DIRECT_MAX_DOFS` unknowns.  Above it, it
uses the multithreaded sparse Cholesky of Intel MKL PARDISO (``"pardiso"``,
through the optional package ``pypardiso``; parallel nested-dissection
ordering, two-level parallel factorisation) when that package is importable,
and otherwise conjugate gradients preconditioned by one smoothed-aggregation
AMG V-cycle (``"amg"``; pyamg; Vanek, Mandel & Brezina 1996) with the
supplied near-nullspace (constants for heat, the three plane rigid-body modes
for elasticity).  On the ring mesh at 1e6 nodes on 2 cores PARDISO is ~2x
(heat) and ~4x (elasticity) faster than AMG-CG (benchmarks/fem_scaling.py).
If PARDISO finds the matrix not positive definite, ``"auto"`` falls back to
AMG-CG.
Dirichlet unknowns are eliminated symmetrically (rows and columns replaced by
the identity), which keeps the matrix SPD and its 2x2 nodal blocks intact.
After CG the fixed values are imposed exactly and the solution gets a
Galerkin correction in the span of the near-nullspace (free dofs), so that
the residual is orthogonal to it; for heat this makes the residuals sum to
zero, i.e. the heat balance closes whatever the CG tolerance.
Every solve checks the relative residual ``||A x - b|| / ||b||`` and raises
:class:`SolverError` if it exceeds ``check_tol``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Optional

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["SolverError", "SolverReport", "solve_linear", "release_cache", "pardiso_available",
           "DIRECT_MAX_DOFS", "SOLVERS"]

#: ``solver="auto"`` switches from direct to AMG above this many unknowns.
DIRECT_MAX_DOFS = 40_000
SOLVERS = ("auto", "direct", "pardiso", "amg")


def pardiso_available() -> bool:
    """True if the optional MKL PARDISO backend (package ``pypardiso``) loads."""
    global _PARDISO_OK
    if _PARDISO_OK is None:
        try:
            import pypardiso  # noqa: F401

            pypardiso.PyPardisoSolver()  # locates and loads libmkl_rt
            _PARDISO_OK = True
        except Exception:  # ImportError, OSError: no MKL runtime
            _PARDISO_OK = False
    return _PARDISO_OK


_PARDISO_OK = None


class SolverError(RuntimeError):
    """The linear solve did not reach the requested residual."""


@dataclass(frozen=True)
class SolverReport:
    """How a linear system was solved.

    Attributes
    ----------
    method : str
        ``"direct"``, ``"pardiso"`` or ``"amg"``.
    n_dofs : int
        Unknowns including eliminated Dirichlet ones.
    iterations : int or None
        CG iterations (AMG) or ``None`` (direct, pardiso).
    relative_residual : float
        ``||A x - b|| / ||b||`` of the (Dirichlet-eliminated) system.
    seconds : float
        Wall time of setup plus solve [s].
    """

    method: str
    n_dofs: int
    iterations: Optional[int]
    relative_residual: float
    seconds: float


def _eliminate(A, b, fixed_dofs, fixed_values):
    n = A.shape[0]
    A = A.tocsr()
    if fixed_dofs is None or len(fixed_dofs) == 0:
        return A, np.asarray(b, dtype=float).copy()
    D = np.asarray(fixed_dofs, dtype=np.int64)
    xD = np.zeros(n)
    xD[D] = fixed_values
    keep = np.ones(n)
    keep[D] = 0.0
    rhs = keep * (b - A @ xD) + (1.0 - keep) * xD
    # Zero the fixed rows and columns in place of the entries (no sparse
    # products) and put 1 on their diagonal; falls back to K A K + I_D if a
    # fixed dof has no stored diagonal entry.
    rows = np.repeat(np.arange(n), np.diff(A.indptr))
    cols = A.indices
    data = A.data * (keep[rows] * keep[cols])
    on_diag = (rows == cols) & (keep[rows] == 0.0)
    if np.count_nonzero(on_diag) == np.unique(D).size:
        data[on_diag] = 1.0
        Am = sp.csr_matrix((data, cols.copy(), A.indptr.copy()), shape=A.shape)
    else:
        K = sp.diags(keep)
        Am = (K @ A @ K + sp.diags(1.0 - keep)).tocsr()
    Am.eliminate_zeros()
    return Am, rhs


#: pyamg smoothed-aggregation settings by nodal block size (1: heat, 2:
#: plane elasticity); see :func:`amg_hierarchy`.  Chosen on the ring mesh
#: (benchmarks/fem_scaling.py, 2.7e5 nodes, CG to 1e-10 / 1e-8, forward /
#: backward Gauss-Seidel; iterations heat 38 -> 20, elasticity 54 -> 21
#: against theta = 0 with the Arnoldi-weighted prolongation smoother):
#:
#: * strength threshold theta = 0.05 keeps the coarse levels from
#:   aggregating across the weak couplings of the graded mesh;
#: * prolongation smoother with "local" weighting, omega / sum_j |a_ij|
#:   per row (a Gershgorin bound of rho(D^-1 A)) instead of pyamg's
#:   Arnoldi estimate of rho on every level, which was ~2/3 of the
#:   elasticity setup time; omega is raised to compensate for the bound
#:   (elasticity omega 4/3: 40 iterations, 2.0: 21, 3.0: 40);
#: * no ``improve_candidates`` (the supplied near-nullspace is exact for the
#:   operator without boundary terms);
#: * sparse LU on the coarsest level (pyamg's default dense pseudo-inverse
#:   took seconds for ~1e3 coarse unknowns).
AMG_OPTIONS = {
    1: dict(strength=("symmetric", {"theta": 0.05}), aggregate="standard",
            smooth=("jacobi", {"omega": 1.7, "weighting": "local"}),
            improve_candidates=None, max_coarse=500, coarse_solver="splu"),
    2: dict(strength=("symmetric", {"theta": 0.05}), aggregate="standard",
            smooth=("jacobi", {"omega": 2.0, "weighting": "local"}),
            improve_candidates=None, max_coarse=500, coarse_solver="splu"),
}


def amg_hierarchy(A, B, block_size: int = 1):
    """Smoothed-aggregation hierarchy for SPD ``A`` with near-nullspace ``B``.

    One forward Gauss-Seidel sweep before and one backward sweep after the
    coarse correction keep the V-cycle symmetric (a valid CG preconditioner)
    at half the cost of symmetric sweeps on both sides.  Interleaved
    elasticity is aggregated by 2x2 nodal blocks (BSR); pointwise
    Gauss-Seidel gave the same iteration count as block Gauss-Seidel there
    (21 at 2.7e5 nodes) at lower cost per sweep.
    """
    import pyamg

    gs = "gauss_seidel"
    Aa = A.tobsr(blocksize=(block_size, block_size)) if block_size > 1 else A.tocsr()
    return pyamg.smoothed_aggregation_solver(
        Aa, B=B, presmoother=(gs, {"sweep": "forward"}),
        postsmoother=(gs, {"sweep": "backward"}), symmetry="symmetric",
        **AMG_OPTIONS[1 if block_size == 1 else 2])


def pyamg_cg(A, b, **kw):
    from pyamg.krylov import cg

    return cg(A, b, criteria="rr", **kw)


def _nullspace_correction(A, b, x, B, fixed_dofs):
    """Galerkin correction of ``x`` in span(B) (free dofs only).

    ``x += B_f (B_f^T A B_f)^-1 B_f^T (b - A x)`` never increases the energy
    error and makes the residual orthogonal to the near-nullspace: for heat
    (B = constants) the residuals sum to zero, i.e. the global heat balance
    closes independently of the CG tolerance.
    """
    Bf = B.copy()
    if fixed_dofs is not None and len(fixed_dofs):
        Bf[np.asarray(fixed_dofs, dtype=np.int64)] = 0.0
    if not np.any(Bf):
        return x
    C = Bf.T @ (A @ Bf)
    try:
        c = np.linalg.solve(C, Bf.T @ (b - A @ x))
    except np.linalg.LinAlgError:
        return x
    return x + Bf @ c


#: MKL PARDISO controls (1-based numbering of the MKL manual; iparm(1) = 1
#: means "use these, not the defaults").  Measured on the ring mesh at 1e6
#: nodes, 2 cores (heat 8.8e5 / elasticity 1.8e6 unknowns): the reordering
#: (analysis) dominates; OpenMP-parallel nested dissection (iparm(2) = 3)
#: and the two-level factorisation (iparm(24) = 1) took heat 6.4 -> 3.5 s and
#: elasticity 10.3 -> 7.5 s against the defaults.  No scaling/matching
#: (SPD), pivot perturbation 1e-8, up to 2 refinement steps if perturbed.
PARDISO_IPARM = {1: 1, 2: 3, 8: 0, 10: 8, 11: 0, 13: 0, 18: -1, 21: 1, 24: 1, 35: 0}


def _upper_csr(A):
    """Upper triangle (with diagonal) of CSR ``A``, sorted indices, as PARDISO's
    symmetric storage wants it; a masked copy of the arrays (no sparse ops)."""
    A.sort_indices()
    n = A.shape[0]
    rows = np.repeat(np.arange(n, dtype=A.indices.dtype), np.diff(A.indptr))
    keep = A.indices >= rows
    counts = np.concatenate(([0], np.cumsum(keep, dtype=np.int64)))
    indptr = counts[A.indptr]
    U = sp.csr_matrix((A.data[keep], A.indices[keep], indptr), shape=A.shape)
    U.has_sorted_indices = True
    return U


class _PardisoNotSPD(RuntimeError):
    pass


def _pardiso_solve(Am, rhs, cache: Optional[dict]):
    """Solve SPD ``Am x = rhs`` by MKL PARDISO (real symmetric positive definite,
    mtype 2).  With ``cache``, the analysis (ordering, symbolic factorisation)
    is kept and reused when the sparsity pattern repeats (Picard passes):
    then only the numerical factorisation and the solve are redone."""
    from pypardiso import PyPardisoSolver
    from pypardiso.pardiso_wrapper import PyPardisoError

    U = _upper_csr(Am)
    prev = cache.get("pardiso") if cache is not None else None
    if (prev is not None and np.array_equal(prev[1], U.indptr)
            and np.array_equal(prev[2], U.indices)):
        ps, phase = prev[0], 23  # numerical factorisation + solve
    else:
        if prev is not None:
            prev[0].free_memory(everything=True)
            cache.pop("pardiso", None)
        ps, phase = PyPardisoSolver(mtype=2), 13  # analysis + factorisation + solve
        for i, v in PARDISO_IPARM.items():
            ps.set_iparm(i, v)
    ps._check_A(U)  # CSR, sorted, no empty row; sets the CSR/CSC flag
    ps.set_phase(phase)
    try:
        x = ps._call_pardiso(U, np.asfortranarray(rhs, dtype=float))
    except PyPardisoError as e:
        ps.free_memory(everything=True)
        if cache is not None:
            cache.pop("pardiso", None)
        raise _PardisoNotSPD(str(e)) from e
    if cache is not None:
        cache["pardiso"] = (ps, U.indptr, U.indices)
    else:
        ps.free_memory(everything=True)
    return np.asarray(x, dtype=float).ravel()


def release_cache(cache: Optional[dict]) -> None:
    """Free what :func:`solve_linear` kept in ``cache`` (PARDISO factors)."""
    if not cache:
        return
    prev = cache.pop("pardiso", None)
    if prev is not None:
        prev[0].free_memory(everything=True)
    cache.pop("hierarchy", None)


def solve_linear(A, b, fixed_dofs=None, fixed_values=None, solver: str = "auto",
                 near_nullspace: Optional[np.ndarray] = None, block_size: int = 1,
                 rtol: float = 1e-11, maxiter: int = 400,
                 check_tol: Optional[float] = None,
                 direct_max_dofs: int = None, x0: Optional[np.ndarray] = None,
                 amg_cache: Optional[dict] = None):
    """Solve ``A x = b`` with ``x[fixed_dofs] = fixed_values``.

    Parameters
    ----------
    A : sparse matrix (n, n), symmetric positive (semi-)definite before the
        Dirichlet elimination.
    b : ndarray (n,)
    fixed_dofs, fixed_values : index array and values, optional
    solver : {"auto", "direct", "pardiso", "amg"}
        ``"auto"``: ``"direct"`` up to ``direct_max_dofs`` unknowns, above it
        ``"pardiso"`` if :func:`pardiso_available`, else ``"amg"``.
    near_nullspace : ndarray (n, m), optional
        AMG near-nullspace (default: constant vector).
    block_size : int
        Nodal block size for AMG aggregation (2 for interleaved plane
        elasticity).
    rtol : float
        CG stopping tolerance on the relative residual.
    maxiter : int
        Maximum CG iterations.
    check_tol : float, optional
        Accepted relative residual; default ``1e-9`` (direct) or ``10 rtol``
        (AMG).
    direct_max_dofs : int, optional
        Threshold for ``"auto"``; default :data:`DIRECT_MAX_DOFS`.
    x0 : ndarray (n,), optional
        CG starting vector (AMG only), e.g. the previous Picard iterate.
    amg_cache : dict, optional
        Holds the AMG hierarchy under ``"hierarchy"``: built on the first
        call, reused as the (fixed, SPD) preconditioner of later systems of
        the same size (Picard iterations); CG still iterates on the current
        matrix, and the residual is checked against it.  For ``"pardiso"`` it
        holds the analysis (ordering) under ``"pardiso"``, reused while the
        sparsity pattern repeats; call :func:`release_cache` when done.

    Returns
    -------
    x : ndarray (n,)
    report : SolverReport
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver={solver!r}; allowed: {SOLVERS}")
    t0 = time.perf_counter()
    n = A.shape[0]
    if fixed_values is None and fixed_dofs is not None:
        fixed_values = np.zeros(len(fixed_dofs))
    Am, rhs = _eliminate(A, b, fixed_dofs, fixed_values)
    threshold = DIRECT_MAX_DOFS if direct_max_dofs is None else direct_max_dofs
    if solver == "pardiso" and not pardiso_available():
        raise ImportError('solver="pardiso" needs the optional package pypardiso (MKL PARDISO): '
                          "pip install pypardiso")
    auto = solver == "auto"
    if auto:
        method = ("direct" if n <= threshold else
                  "pardiso" if pardiso_available() else "amg")
    else:
        method = solver
    bnorm = np.linalg.norm(rhs)
    if bnorm == 0.0:
        return np.zeros(n), SolverReport(method, n, 0, 0.0, time.perf_counter() - t0)
    iterations = None
    if method == "direct":
        # COLAMD column ordering: SuperLU's minimum degree on A^T + A took 149 s to factor the
        # ring's 8.3e4-dof elasticity matrix against 0.74 s with COLAMD (1.4x the fill; 2 cores,
        # scipy 1.x SuperLU); on the 6e3-dof sector matrices 1.0-1.3 s against 0.07 s
        lu = spla.splu(Am.tocsc(), permc_spec="COLAMD")
        x = lu.solve(rhs)
        tol = 1e-9 if check_tol is None else check_tol
    if method == "pardiso":
        try:
            x = _pardiso_solve(Am, rhs, amg_cache)
            if fixed_dofs is not None and len(fixed_dofs):
                x[np.asarray(fixed_dofs, dtype=np.int64)] = fixed_values
            B = near_nullspace
            B = np.ones((n, 1)) if B is None else np.asarray(B, dtype=float).reshape(n, -1)
            x = _nullspace_correction(Am, rhs, x, B, fixed_dofs)
            tol = 1e-9 if check_tol is None else check_tol
        except _PardisoNotSPD as e:
            if not auto:
                raise SolverError(f"pardiso solve of {n} unknowns failed: {e} (matrix not "
                                  "positive definite? check the boundary conditions)") from e
            method = "amg"
    if method == "amg":
        B = near_nullspace
        if B is None:
            B = np.ones((n, 1))
        B = np.asarray(B, dtype=float).reshape(n, -1)
        ml = None
        if amg_cache is not None:
            ml = amg_cache.get("hierarchy")
            if ml is not None and ml.levels[0].A.shape != Am.shape:
                ml = None
        if ml is None:
            ml = amg_hierarchy(Am, B, block_size)
            if amg_cache is not None:
                amg_cache["hierarchy"] = ml
        residuals = []
        x, _ = pyamg_cg(Am, rhs, x0=None if x0 is None else np.asarray(x0, float).copy(),
                        tol=rtol, maxiter=maxiter, M=ml.aspreconditioner(cycle="V"),
                        residuals=residuals)
        iterations = max(len(residuals) - 1, 0)
        if fixed_dofs is not None and len(fixed_dofs):
            # the eliminated rows are decoupled identities: impose them exactly
            x[np.asarray(fixed_dofs, dtype=np.int64)] = fixed_values
        x = _nullspace_correction(Am, rhs, x, B, fixed_dofs)
        tol = 10.0 * rtol if check_tol is None else check_tol
    res = float(np.linalg.norm(Am @ x - rhs) / bnorm)
    seconds = time.perf_counter() - t0
    if not np.all(np.isfinite(x)) or res > tol:
        raise SolverError(
            f"{method} solve of {n} unknowns failed: relative residual {res:.3e} > "
            f"{tol:.1e}" + (f" after {iterations} CG iterations (maxiter={maxiter})"
                            if iterations is not None else
                            " (singular or ill-conditioned matrix? check the boundary conditions)"))
    return x, SolverReport(method, n, iterations, res, seconds)
