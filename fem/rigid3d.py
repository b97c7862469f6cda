"""The linear solve of 3D elasticity with its supports and rigid-body treatment: a whole body or one
periodic sector, clamped walls, radial supports, free rigid modes pinned and projected out.

Equations and reasons: :mod:`planetherm.fem.thermoelastic3d` (supports, whole-body rigid modes)
and :mod:`planetherm.fem.periodic` (elimination u = P u_r of the image cut).

The unknowns of the solve are u = Z T u', with Z = P for a sector (identity for a whole body) and
T the rotation of the radially supported nodes' (x, y) dofs to (r, θ) (identity elsewhere); the
system is (Z T)ᵀ K (Z T) u' = (Z T)ᵀ f. An image-cut node of a radial wall needs no condition of
its own: u_image = Q u_source and e_r(Q x) = Q e_r(x), so its radial displacement is its source's.

Rigid modes. A whole body has six; a sector only the two that are cyclically symmetric, the
rotation about the periodicity axis and the translation along it (a translation t or a rotation
vector ω with a component across the axis is not mapped onto itself by Q). The modes that the
prescribed data leave free (all for a free body; for a radial support the rotation about the axis
and the axial translation, in the sector as in the whole body) are pinned and then projected out
so that ``int r_i . u dV = 0``. For a free sector these two conditions over the sector are the
whole body's six divided by the number of sectors: the body's centroid lies on the axis, the
x, y translations and the x, y rotations of the expanded field vanish by symmetry (the sum of the
rotated copies Q^k v of an in-plane vector v is zero), and the z moment and the z translation
are n times the sector's.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.spatial import cKDTree
from skfem import asm

from . import forms
from .heat import DIRECT_MAX_DOFS_3D
from .periodic import PeriodicConstraint, _rotate_points
from .solvers import solve_linear

__all__ = ["rigid_modes", "solve_supported"]

#: columns of :func:`rigid_modes` that are cyclically symmetric: z translation, rotation about z
CYCLIC_MODES = (2, 5)


def rigid_modes(x, center, length):
    """Six rigid modes (n, 6) at interleaved vector dofs located at ``x`` (3, n/3): translations
    x, y, z, rotations about x, y, z through ``center``, the rotations scaled by 1/``length``
    (all columns of order one)."""
    d = (x - center[:, None]) / length
    n = x.shape[1]
    R = np.zeros((n, 3, 6))
    for c in range(3):
        R[:, c, c] = 1.0
    R[:, 1, 3], R[:, 2, 3] = -d[2], d[1]      # rotation about x
    R[:, 0, 4], R[:, 2, 4] = d[2], -d[0]      # about y
    R[:, 0, 5], R[:, 1, 5] = -d[1], d[0]      # about z
    return R.reshape(3 * n, 6)


def _mode_moments(basis, xq, center, length, modes):
    """Rows ``int r_i . v dV`` of the rigid modes ``modes`` (indices into :func:`rigid_modes`)."""
    d = (xq - center[:, None, None]) / length
    rq = np.zeros((6, 3) + xq.shape[1:])
    for c in range(3):
        rq[c, c] = 1.0
    rq[3, 1], rq[3, 2] = -d[2], d[1]
    rq[4, 0], rq[4, 2] = d[2], -d[0]
    rq[5, 0], rq[5, 1] = -d[1], d[0]
    return np.array([asm(forms.rigid_mode_moment, basis, r=rq[i]) for i in modes])


class _Whole:
    """The identity in place of a :class:`PeriodicConstraint` (a whole body)."""

    def __init__(self, n):
        self.kept = np.arange(n)
        self.reduced = np.arange(n)

    def reduce_matrix(self, A):
        return A.tocsr()

    def reduce_vector(self, b):
        return b

    def expand(self, x):
        return x

    def reduce_fixed(self, dofs, values):
        return dofs, values


def _radial_image_check(loc, nodes, values, kept, periodicity):
    """Radial values prescribed on image-cut nodes must equal their source nodes' (cyclic data)."""
    img = nodes[~kept]
    if not img.size:
        return
    back = _rotate_points(loc[:, img], -periodicity.angle_rad, periodicity.center_m)
    d, j = cKDTree(loc[:, nodes[kept]].T).query(back.T)
    scale = max(float(np.abs(values).max()), 1e-300)
    if d.max() > 1e-9 * float(np.ptp(loc, axis=1).max()) or \
            np.abs(values[~kept] - values[kept][j]).max() > 1e-12 * scale:
        raise ValueError(f"periodicity: the radial displacement prescribed on "
                         f"{periodicity.image!r} is not that of {periodicity.source!r}")


def solve_supported(basis, K, f, x_fixed, radial, xq, periodicity, solver, rtol):
    """Solve K u = f with the supports and rigid-mode treatment of the module notes.

    Parameters
    ----------
    basis : skfem vector basis (interleaved dofs 3 s + component).
    K, f : assembled stiffness and load (Cartesian).
    x_fixed : (N,) prescribed Cartesian values, NaN where free.
    radial : (nodes, cos, sin, u_r) of the radially supported dof locations (may be empty).
    xq : quadrature points (3, nelems, nqp).
    periodicity : Periodicity or None.

    Returns
    -------
    (u (N,), SolverReport, rigid-body label, pin reaction relative)
    """
    N = basis.N
    loc = basis.doflocs[:, 0::3]
    vol = float(np.sum(basis.dx))
    center = np.array([np.sum(xq[i] * basis.dx) for i in range(3)]) / vol
    if periodicity is not None:
        center[:2] = periodicity.center_m            # the cyclic rotation is about the axis
        con = PeriodicConstraint(basis, periodicity, components=np.arange(N) % 3)
        modes = CYCLIC_MODES
    else:
        con, modes = _Whole(N), tuple(range(6))
    length = float(np.max(np.abs(loc - center[:, None]))) or 1.0
    R6 = rigid_modes(loc, center, length)
    R = R6[:, list(modes)]

    K_s, f_s = con.reduce_matrix(K), con.reduce_vector(f)
    D_c = np.nonzero(~np.isnan(x_fixed))[0]
    D_s, v_s = con.reduce_fixed(D_c, x_fixed[D_c])
    D_s = np.asarray(D_s, dtype=np.int64)
    v_s = np.asarray(v_s, dtype=float)
    n_s = con.kept.size
    R_s, B_s = R[con.kept], R6[con.kept]             # free-mode candidates, AMG near-nullspace
    T = None
    nodes, cos, sin, u_r = radial
    if nodes.size:
        kept = con.reduced[3 * nodes] >= 0
        if periodicity is not None:
            _radial_image_check(loc, nodes, u_r, kept, periodicity)
        nodes, cos, sin, u_r = nodes[kept], cos[kept], sin[kept], u_r[kept]
        ix, iy = con.reduced[3 * nodes], con.reduced[3 * nodes + 1]
        if np.intersect1d(np.concatenate([ix, iy]), D_s).size:
            raise ValueError("a node is both radially supported and fixed in x or y; "
                             "give the two walls no common edge")
        rest = np.setdiff1d(np.arange(n_s), np.concatenate([ix, iy]))
        rows = np.concatenate([rest, ix, ix, iy, iy])
        cols = np.concatenate([rest, ix, iy, ix, iy])
        vals = np.concatenate([np.ones(rest.size), cos, -sin, sin, cos])
        T = sp.csr_matrix((vals, (rows, cols)), shape=(n_s, n_s))  # u_s = T u', u' = (u_r, u_t, u_z)
        K_s, f_s, R_s, B_s = (T.T @ K_s @ T).tocsr(), T.T @ f_s, T.T @ R_s, T.T @ B_s
        D_s, v_s = np.concatenate([D_s, ix]), np.concatenate([v_s, u_r])
    prescribed = D_s.size > 0
    # rigid modes left free by the prescribed data: null space of R_s on the constrained dofs
    G = R_s[D_s].T @ R_s[D_s]
    w, V = np.linalg.eigh(G)
    V0 = V[:, w <= 1e-10 * max(float(w.max()), 1.0)] if prescribed else np.eye(len(modes))
    pins = np.zeros(0, dtype=np.int64)
    if V0.shape[1]:
        Nf = R_s @ V0
        _, _, piv = sla.qr(Nf.T, mode="economic", pivoting=True)
        pins = np.sort(piv[:V0.shape[1]])
        if np.linalg.cond(Nf[pins]) > 1e8:
            raise RuntimeError("could not pin the free rigid modes (ill-conditioned choice)")
        D_s, v_s = np.concatenate([D_s, pins]), np.concatenate([v_s, np.zeros(pins.size)])
    order = np.argsort(D_s, kind="stable")
    D_s, v_s = D_s[order], v_s[order]
    u_s, report = solve_linear(K_s, f_s, D_s, v_s, solver=solver, near_nullspace=B_s,
                               block_size=3, rtol=rtol, direct_max_dofs=DIRECT_MAX_DOFS_3D)
    pin_rel = 0.0
    if pins.size:
        fnorm = np.linalg.norm(f_s)
        pin_rel = float(np.linalg.norm((K_s @ u_s - f_s)[pins]) / fnorm) if fnorm > 0 else 0.0
    if T is not None:
        u_s = T @ u_s
    u = con.expand(u_s)
    rigid = "fixed"
    if pins.size:
        rigid = "mean-motion free" if not prescribed else f"{V0.shape[1]} rigid modes free"
        Rg = R @ V0                                          # free modes, Cartesian, full numbering
        C = V0.T @ _mode_moments(basis, xq, center, length, modes)
        u = u - Rg @ np.linalg.solve(C @ Rg, C @ u)
    return u, report, rigid, pin_rel
