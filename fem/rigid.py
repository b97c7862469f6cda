"""The linear solve of plane elasticity with its rigid-body treatment: a whole body (fixed, or free
with the three rigid modes removed) or one periodic sector (fixed, or free with the rotation about
the centre removed). Equations and reasons: :mod:`planetherm.fem.thermoelastic`.
"""
from __future__ import annotations

import numpy as np
from skfem import asm

from . import forms
from .periodic import PeriodicConstraint
from .solvers import solve_linear

__all__ = ["solve_full", "solve_periodic", "rigid_moments"]


def rigid_moments(basis, xq, center, modes=(0, 1, 2)):
    """Rows ``int r_i . v dA`` of the rigid modes r_i (x, y translation, rotation about center)."""
    rq = np.zeros((3,) + xq.shape)
    rq[0, 0] = 1.0
    rq[1, 1] = 1.0
    rq[2, 0] = -(xq[1] - center[1])
    rq[2, 1] = xq[0] - center[0]
    return np.array([asm(forms.rigid_mode_moment, basis, r=rq[i]) for i in modes])


def solve_full(basis, K, f, D_all, x_fixed, R, center, xq, solver, rtol):
    rigid = "fixed"
    pins = None
    if D_all.size == 0:
        rigid = "mean-motion free"
        p = basis.doflocs[:, basis.nodal_dofs[0]]  # vertex positions (also for MeshTri2)
        a = int(np.argmin(np.sum((p - center[:, None]) ** 2, axis=0)))
        d = p - p[:, [a]]
        b = int(np.argmax(np.sum(d ** 2, axis=0)))
        cb = 1 if abs(d[0, b]) >= abs(d[1, b]) else 0
        nd = basis.nodal_dofs
        pins = np.array([nd[0, a], nd[1, a], nd[cb, b]])
        D_all = pins
        x_fixed[pins] = 0.0

    u, report = solve_linear(K, f, D_all, x_fixed[D_all], solver=solver,
                             near_nullspace=R, block_size=2, rtol=rtol)
    pin_rel = 0.0
    if pins is not None:
        reaction = (K @ u - f)[pins]
        fnorm = np.linalg.norm(f)
        pin_rel = float(np.linalg.norm(reaction) / fnorm) if fnorm > 0 else 0.0
        # project out the rigid motion: int r_i . (u - R c) dA = 0, i = 1..3
        C = rigid_moments(basis, xq, center)
        u = u - R @ np.linalg.solve(C @ R, C @ u)
    return u, report, rigid, pin_rel


def solve_periodic(basis, comp, K, f, D_all, x_fixed, R, periodicity, solver, rtol):
    """Reduced solve u = P u_r on a sector; free sectors lose the rotation about the centre."""
    con = PeriodicConstraint(basis, periodicity, components=comp)
    K_r, f_r = con.reduce_matrix(K), con.reduce_vector(f)
    D_r, v_r = con.reduce_fixed(D_all, x_fixed[D_all])
    c = np.asarray(periodicity.center_m)
    rot = np.zeros(basis.N)                    # rigid rotation about the periodicity centre
    x = basis.doflocs
    rot[comp == 0] = -(x[1, comp == 0] - c[1])
    rot[comp == 1] = x[0, comp == 1] - c[0]
    rigid, pin = "fixed", None
    if D_r.size == 0:
        rigid = "mean-motion free"
        # pin the most tangential component of the kept vertex farthest from the centre
        nd = basis.nodal_dofs
        keep_v = con.reduced[nd[0]] >= 0
        d = basis.doflocs[:, nd[0]] - c[:, None]
        r2 = np.where(keep_v, np.sum(d ** 2, axis=0), -1.0)
        a = int(np.argmax(r2))
        cb = 1 if abs(d[0, a]) >= abs(d[1, a]) else 0   # tangent (-y, x): larger component
        pin = np.array([con.reduced[nd[cb, a]]])
        D_r, v_r = pin, np.zeros(1)
    # AMG near-nullspace of the reduced operator: the rigid modes at the kept dofs
    u_r, report = solve_linear(K_r, f_r, D_r, v_r, solver=solver,
                               near_nullspace=R[con.kept], block_size=2, rtol=rtol)
    u = con.expand(u_r)
    pin_rel = 0.0
    if pin is not None:
        fnorm = np.linalg.norm(f_r)
        pin_rel = float(np.linalg.norm((K_r @ u_r - f_r)[pin]) / fnorm) if fnorm > 0 else 0.0
        xq = np.asarray(basis.global_coordinates())
        C = rigid_moments(basis, xq, c, modes=(2,))[0]
        u = u - rot * (C @ u) / (C @ rot)
    return u, report, rigid, pin_rel
