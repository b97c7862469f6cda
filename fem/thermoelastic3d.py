"""Linear thermoelasticity of a 3D body (tetrahedral meshes, P1 or P2).

Equations (Timoshenko & Goodier, *Theory of Elasticity*, 3rd ed., §150; forms of
:mod:`planetherm.fem.forms`, which are dimension-generic)::

    -div sigma = f,   sigma = lam tr(eps) I + 2 mu eps - beta (T - T_ref) I,   eps = sym grad u
    lam = E nu / ((1 + nu)(1 - 2 nu)),  mu = E / (2 (1 + nu)),  beta = E alpha / (1 - 2 nu)

(the plane-strain coefficients of :func:`~planetherm.fem.thermoelastic.lame_parameters` are
the 3D ones), with E(T) and alpha(T) at every quadrature point.

Mounting models of a wall (the user chooses; both are idealisations of a housing fit):

* :class:`~planetherm.fem.FixedDisplacement` (a boundary name alone): all three components
  prescribed — ANSYS's "fixed support", the study's ring model. It also holds the wall axially,
  so the thermal growth of the rim across the face width is restrained.
* :class:`RadialSupport`: only the radial component u·e_r = 0 about the axis (ANSYS's
  "cylindrical support" with the tangential and axial directions free); the wall may slide
  axially and circumferentially. It is imposed exactly by rotating the wall dofs to (r, θ, z)
  and fixing the r dof (u = Q u', K' = Qᵀ K Q).

Rigid modes. The six rigid modes r_i (three translations, three rotations about the centroid)
that the prescribed data leave free are found as the null space of the constrained rows of the
rigid-mode matrix R (all six for a free body; the z rotation and z translation for a radial
support). For each one, a dof is pinned (column-pivoted QR of those modes picks a well-conditioned
set, statically determinate: for a self-equilibrated load such as a thermal one the pins carry
no load, reported as ``pin_reaction_relative``), and the rigid motion is projected out afterwards
so that ``int r_i . u dV = 0`` for the free modes — the Lagrange-multiplier solution with those
constraints (whose multipliers vanish for a self-equilibrated load).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Optional, Sequence

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from skfem import ElementVector, asm
from skfem.assembly import Dofs

from . import assembly, forms
from .boundary import FixedDisplacement, boundary_facets
from .coefficients import at_points
from .heat import DIRECT_MAX_DOFS_3D, HeatSolution, _check_mesh, interpolate_scalar, lagrange_element
from .material import poisson_ratio, thermal_expansion, youngs_modulus
from .points import FEField
from .points3d import TetLocator
from .solvers import SolverReport, solve_linear
from .thermoelastic import lame_parameters

__all__ = ["solve_thermoelastic_3d", "ThermoelasticSolution3D", "RadialSupport"]

_TET_VERTICES = np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class RadialSupport:
    """Radial support of a wall of a 3D body: u · e_r = ``u_r`` about the axis through ``center``
    parallel to z; circumferential and axial motion free (module notes).

    Parameters
    ----------
    boundary : str
        Name in ``mesh.boundaries`` (e.g. the ring's ``outer`` wall).
    center : (float, float)
        Axis position (x, y) [m].
    u_r : float or callable of x (3, N)
        Prescribed radial displacement [m] (0: a rigid housing; ε r: a housing grown by ε).
    """

    boundary: str
    center: tuple = (0.0, 0.0)
    u_r: object = 0.0


class _Temperature3D:
    """Temperature given as a 3D HeatSolution, nodal array, callable of x (3, N) or constant."""

    def __init__(self, temperature, mesh):
        self.mesh = mesh
        self.kind = "fe"
        if isinstance(temperature, HeatSolution):
            if temperature.mesh is not mesh and not (
                    temperature.mesh.p.shape == mesh.p.shape
                    and np.array_equal(temperature.mesh.p, mesh.p)
                    and np.array_equal(temperature.mesh.t, mesh.t)):
                raise ValueError("temperature: the HeatSolution lives on a different mesh")
            self.element, self.dofs = temperature.basis.elem, temperature.dofs
        elif callable(temperature):
            self.kind, self.function = "callable", temperature
        elif np.ndim(temperature) == 0:
            self.kind, self.value = "constant", float(temperature)
        else:
            y = np.asarray(temperature, dtype=float)
            for order in (1, 2):
                e = lagrange_element(order, 3)
                if y.ndim == 1 and Dofs(mesh, e).N == y.size:
                    self.element, self.dofs = e, y
                    break
            else:
                raise ValueError(f"temperature array of shape {y.shape}: expected {mesh.nvertices} "
                                 f"vertex values (P1) or {Dofs(mesh, lagrange_element(2, 3)).N} (P2 dofs)")
        if self.kind == "fe" and not np.all(np.isfinite(self.dofs)):
            raise ValueError("temperature contains non-finite values")

    def at_quadrature(self, basis):
        if self.kind == "fe":
            sb = assembly.cell_basis(self.mesh, self.element, quadrature=basis.quadrature)
            return interpolate_scalar(sb, self.dofs)
        x = np.asarray(basis.global_coordinates())
        if self.kind == "callable":
            return at_points(self.function, x.reshape(3, -1), "temperature").reshape(x.shape[1:])
        return np.full(x.shape[1:], self.value)

    @cached_property
    def _field(self):
        b = assembly.cell_basis(self.mesh, self.element)
        return FEField(b, self.dofs, TetLocator(self.mesh, b.mapping))

    def at(self, cells, X):
        """T at reference points ``X`` (3, N) of ``cells``."""
        if self.kind == "fe":
            return self._field._gather(cells, X, "value")
        x = np.einsum("kn,ikn->in", np.vstack([1 - X.sum(axis=0), X]), self.mesh.p[:, self.mesh.t[:, cells]])
        if self.kind == "callable":
            return at_points(self.function, x, "temperature")
        return np.full(x.shape[1], self.value)


def _rigid_modes(x, center, length):
    """Six rigid modes (n, 6) at interleaved vector dofs located at ``x`` (3, n/3); the
    rotations about ``center`` are scaled by 1/``length`` (all columns of order one)."""
    d = (x - center[:, None]) / length
    n = x.shape[1]
    R = np.zeros((n, 3, 6))
    for c in range(3):
        R[:, c, c] = 1.0
    R[:, 1, 3], R[:, 2, 3] = -d[2], d[1]      # rotation about x
    R[:, 0, 4], R[:, 2, 4] = d[2], -d[0]      # about y
    R[:, 0, 5], R[:, 1, 5] = -d[1], d[0]      # about z
    return R.reshape(3 * n, 6)


def _normalise_supports(fixed):
    if isinstance(fixed, (str, FixedDisplacement, RadialSupport)):
        fixed = (fixed,)
    out = []
    for item in fixed:
        if isinstance(item, str):
            item = FixedDisplacement(item)
        if not isinstance(item, (FixedDisplacement, RadialSupport)):
            raise TypeError(f"fixed entries must be boundary names, FixedDisplacement or "
                            f"RadialSupport; got {item!r}")
        out.append(item)
    return out


def solve_thermoelastic_3d(mesh, temperature, material, fixed: Sequence = (),
                           t_ref: Optional[float] = None, order: Optional[int] = None,
                           body_force=None, solver: str = "auto", rtol: float = 1e-8,
                           intorder: Optional[int] = None) -> "ThermoelasticSolution3D":
    """Solve 3D linear thermoelasticity for a temperature field (module notes).

    Parameters
    ----------
    mesh : skfem.MeshTet [m] with named boundaries.
    temperature : HeatSolution (3D), ndarray, callable of x (3, N) or float
        T [K].
    material : material protocol (:mod:`planetherm.fem.material`).
    fixed : sequence of str, FixedDisplacement or RadialSupport
        Mounting of walls (module notes); a name clamps all three components. Empty: free body.
    t_ref : float, optional
        Stress-free temperature [K]; default ``material.reference_temperature_k``.
    order : {1, 2}, optional
        Default the heat solution's order, else 1.
    body_force : callable of x (3, N) → (3, N), optional
        f [N/m^3].
    solver, rtol, intorder :
        As :func:`planetherm.fem.solve_thermoelastic`.

    Returns
    -------
    ThermoelasticSolution3D
    """
    _check_mesh(mesh, allow_3d=True)
    if mesh.dim() != 3:
        raise TypeError("solve_thermoelastic_3d needs a tetrahedral mesh")
    temp = _Temperature3D(temperature, mesh)
    if order is None:
        order = temperature.order if isinstance(temperature, HeatSolution) else 1
    if t_ref is None:
        t_ref = float(getattr(material, "reference_temperature_k", 293.15))
    if not (np.isfinite(t_ref) and t_ref > 0):
        raise ValueError(f"t_ref = {t_ref} K out of range: must be > 0 K")
    supports = _normalise_supports(fixed)
    for s in supports:
        boundary_facets(mesh, s.boundary)

    basis = assembly.cell_basis(mesh, ElementVector(lagrange_element(order, 3)), intorder)
    N = basis.N
    Tq = temp.at_quadrature(basis)
    E = youngs_modulus(material, Tq)
    nu = poisson_ratio(material)
    alpha = thermal_expansion(material, Tq)
    lam, mu, beta = lame_parameters(E, nu, alpha, "strain")  # the 3D coefficients
    K = (assembly.elastic_stiffness(basis, lam, mu) if assembly.supports(basis)
         else asm(forms.elastic_stiffness, basis, lam=lam, mu=mu))
    f = asm(forms.thermal_load, basis, beta=beta, dT=Tq - t_ref)
    xq = np.asarray(basis.global_coordinates())
    if body_force is not None:
        fq = np.asarray(body_force(xq.reshape(3, -1)), dtype=float)
        if fq.shape != (3, xq[0].size):
            raise ValueError(f"body_force returned shape {fq.shape}; expected (3, N)")
        f = f + asm(forms.body_force_load, basis, f=fq.reshape(xq.shape))

    vol = float(np.sum(basis.dx))
    center = np.array([np.sum(xq[i] * basis.dx) for i in range(3)]) / vol
    loc = basis.doflocs[:, 0::3]  # dofs are interleaved (3 s + component)
    length = float(np.max(np.abs(loc - center[:, None]))) or 1.0
    R_cart = _rigid_modes(loc, center, length)
    R = R_cart

    # Radial supports: rotate the (x, y) dofs of their nodes to (r, theta)
    nn = N // 3
    rot, cartesian = np.zeros(nn, dtype=bool), np.zeros(nn, dtype=bool)
    cos, sin = np.ones(nn), np.zeros(nn)
    x_fixed = np.full(N, np.nan)
    for s in supports:
        D = basis.get_dofs(facets=boundary_facets(mesh, s.boundary)).all()
        nodes = np.unique(D // 3)
        if isinstance(s, RadialSupport):
            d = loc[:2, nodes] - np.asarray(s.center, dtype=float)[:, None]
            r = np.hypot(d[0], d[1])
            if np.any(r == 0):
                raise ValueError(f"RadialSupport({s.boundary!r}): a wall node lies on the axis")
            rot[nodes], cos[nodes], sin[nodes] = True, d[0] / r, d[1] / r
            x_fixed[3 * nodes] = at_points(s.u_r, loc[:, nodes], f"RadialSupport({s.boundary!r}).u_r")
            continue
        for c, value in enumerate((s.ux, s.uy, s.uz)):
            if value is not None:
                cartesian[nodes] |= c < 2
                x_fixed[3 * nodes + c] = at_points(value, loc[:, nodes],
                                                   f"FixedDisplacement({s.boundary!r}).u{'xyz'[c]}")
    Q = None
    if rot.any():
        if np.any(rot & cartesian):
            raise ValueError("a node is both radially supported and fixed in x or y; "
                             "give the two walls no common edge")
        i = np.nonzero(rot)[0]
        ix, iy = 3 * i, 3 * i + 1
        keep = np.setdiff1d(np.arange(N), np.concatenate([ix, iy]))
        rows = np.concatenate([keep, ix, ix, iy, iy])
        cols = np.concatenate([keep, ix, iy, ix, iy])
        vals = np.concatenate([np.ones(keep.size), cos[i], -sin[i], sin[i], cos[i]])
        Q = sp.csr_matrix((vals, (rows, cols)), shape=(N, N))  # u = Q u', u' = (u_r, u_t, u_z)
        K, f, R = (Q.T @ K @ Q).tocsr(), Q.T @ f, Q.T @ R_cart

    D_all = np.nonzero(~np.isnan(x_fixed))[0]
    # rigid modes left free by the prescribed data: null space of R on the constrained dofs
    G = R[D_all].T @ R[D_all]
    w, V = np.linalg.eigh(G)
    V0 = V[:, w <= 1e-10 * max(float(w.max()), 1.0)] if D_all.size else np.eye(6)
    pins = np.zeros(0, dtype=np.int64)
    if V0.shape[1]:
        Nf = R @ V0
        _, _, piv = sla.qr(Nf.T, mode="economic", pivoting=True)
        pins = np.sort(piv[:V0.shape[1]])
        if np.linalg.cond(Nf[pins]) > 1e8:
            raise RuntimeError("could not pin the free rigid modes (ill-conditioned choice)")
        x_fixed[pins] = 0.0
        D_all = np.union1d(D_all, pins)

    u, report = solve_linear(K, f, D_all, x_fixed[D_all], solver=solver, near_nullspace=R,
                             block_size=3, rtol=rtol, direct_max_dofs=DIRECT_MAX_DOFS_3D)
    pin_rel = 0.0
    if pins.size:
        fnorm = np.linalg.norm(f)
        pin_rel = float(np.linalg.norm((K @ u - f)[pins]) / fnorm) if fnorm > 0 else 0.0
    if Q is not None:
        u = Q @ u
    rigid = "fixed"
    if pins.size:
        rigid = "mean-motion free" if V0.shape[1] == 6 else f"{V0.shape[1]} rigid modes free"
        Rg = R_cart @ V0                                        # free modes, Cartesian
        # their moments int r . v dV with r at the quadrature points
        d = (xq - center[:, None, None]) / length
        rq = np.zeros((6, 3) + xq.shape[1:])
        for c in range(3):
            rq[c, c] = 1.0
        rq[3, 1], rq[3, 2] = -d[2], d[1]
        rq[4, 0], rq[4, 2] = d[2], -d[0]
        rq[5, 0], rq[5, 1] = -d[1], d[0]
        C = V0.T @ np.array([asm(forms.rigid_mode_moment, basis, r=rq[i]) for i in range(6)])
        u = u - Rg @ np.linalg.solve(C @ Rg, C @ u)
    return ThermoelasticSolution3D(mesh, basis, u, order, float(t_ref), material, temp, report,
                                   rigid, pin_rel)


def _axes(points, center):
    x = np.asarray(points, dtype=float).reshape(3, -1)
    d = x[:2] - np.asarray(center, dtype=float).reshape(2, 1)
    r = np.hypot(d[0], d[1])
    if np.any(r == 0):
        raise ValueError("radial/circumferential components undefined on the axis")
    er = np.vstack([d / r, np.zeros(r.size)])
    return er, np.vstack([-er[1], er[0], np.zeros(r.size)])


def _von_mises(s):
    sxx, syy, szz, syz, sxz, sxy = s
    return np.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2)
                   + 3 * (sxy ** 2 + syz ** 2 + sxz ** 2))


@dataclass(frozen=True, eq=False)
class ThermoelasticSolution3D:
    """Displacement field of :func:`solve_thermoelastic_3d` with stress recovery.

    Points are (3, N) [m]; stresses in Voigt order (xx, yy, zz, yz, xz, xy) [Pa].
    ``rigid_body``: ``"fixed"``, ``"mean-motion free"`` (no support) or ``"<k> rigid modes
    free"`` (e.g. 2 for a radial support); ``pin_reaction_relative`` as in the plane solution.
    """

    mesh: object
    basis: object
    dofs: np.ndarray
    order: int
    t_ref: float
    material: object = field(repr=False)
    temperature: object = field(repr=False)
    solver: SolverReport = None
    rigid_body: str = "fixed"
    pin_reaction_relative: float = 0.0
    plane: str = "3d"

    @cached_property
    def field(self) -> FEField:
        return FEField(self.basis, self.dofs, TetLocator(self.mesh, self.basis.mapping))

    def displacement(self, points, outside: str = "nearest") -> np.ndarray:
        """(u_x, u_y, u_z) [m] at ``points`` (3, N)."""
        return self.field.values(points, outside=outside)

    __call__ = displacement

    def radial_displacement(self, points, center=(0.0, 0.0), outside="nearest"):
        """u_r [m] about the axis through ``center`` (x, y), parallel to z."""
        er, _ = _axes(points, center)
        return np.sum(self.displacement(points, outside) * er, axis=0)

    def circumferential_displacement(self, points, center=(0.0, 0.0), outside="nearest"):
        """u_theta [m], counter-clockwise about the axis."""
        _, et = _axes(points, center)
        return np.sum(self.displacement(points, outside) * et, axis=0)

    def axial_displacement(self, points, outside="nearest"):
        """u_z [m]."""
        return self.displacement(points, outside)[2]

    def normal_displacement(self, points, normals, outside="nearest"):
        """Displacement along ``normals`` ((3,) or (3, N); a plane (2,…) normal gets n_z = 0) [m]."""
        n = np.asarray(normals, dtype=float)
        if n.ndim == 1:
            n = n[:, None]
        if n.shape[0] == 2:
            n = np.vstack([n, np.zeros((1, n.shape[1]))])
        n = n / np.linalg.norm(n, axis=0)
        return np.sum(self.displacement(points, outside) * n, axis=0)

    def _stress_at(self, cells, X):
        g = self.field._gather(cells, X, "grad")  # (3, 3, N)
        T = self.temperature.at(cells, X)
        return self._stress_from(g, T)

    def _stress_from(self, g, T):
        E = youngs_modulus(self.material, T)
        nu = poisson_ratio(self.material)
        lam, mu, beta = lame_parameters(E, nu, thermal_expansion(self.material, T), "strain")
        tr = g[0, 0] + g[1, 1] + g[2, 2]
        iso = lam * tr - beta * (T - self.t_ref)
        return np.array([iso + 2 * mu * g[0, 0], iso + 2 * mu * g[1, 1], iso + 2 * mu * g[2, 2],
                         mu * (g[1, 2] + g[2, 1]), mu * (g[0, 2] + g[2, 0]), mu * (g[0, 1] + g[1, 0])])

    def strain(self, points, outside="nearest"):
        """Total strain (xx, yy, zz, yz, xz, xy) [-] (tensor shear components), (6, N)."""
        g = self.field.gradients(points, outside=outside)
        return np.array([g[0, 0], g[1, 1], g[2, 2], 0.5 * (g[1, 2] + g[2, 1]),
                         0.5 * (g[0, 2] + g[2, 0]), 0.5 * (g[0, 1] + g[1, 0])])

    def stress(self, points, outside="nearest"):
        """Stress (xx, yy, zz, yz, xz, xy) [Pa], (6, N)."""
        cells, X = self.field.locator.locate(points, outside=outside)
        return self._stress_at(cells, X)

    def von_mises(self, points, outside="nearest"):
        """Von Mises equivalent stress [Pa]."""
        return _von_mises(self.stress(points, outside))

    @property
    def nodal_displacement(self) -> np.ndarray:
        """(u_x, u_y, u_z) at the mesh vertices [m], (3, nvertices)."""
        return self.dofs[self.basis.nodal_dofs]

    def nodal_stress(self) -> dict:
        """Vertex-averaged stress [Pa]: sxx, syy, szz, syz, sxz, sxy, von_mises."""
        ne = self.mesh.t.shape[1]
        cells = np.repeat(np.arange(ne), 4)
        X = np.tile(_TET_VERTICES, ne)
        s = self._stress_at(cells, X)
        idx = self.mesh.t.T.reshape(-1)
        count = np.bincount(idx, minlength=self.mesh.nvertices)
        names = ("sxx", "syy", "szz", "syz", "sxz", "sxy")
        out = {k: np.bincount(idx, weights=v, minlength=self.mesh.nvertices) / count
               for k, v in zip(names, s)}
        out["von_mises"] = _von_mises(np.array([out[k] for k in names]))
        return out
