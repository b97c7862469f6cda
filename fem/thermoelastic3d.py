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

Cyclic symmetry (``periodicity``): on one sector, (u_x, u_y) on the image cut is the rotation
of (u_x, u_y) on the source cut and u_z is equal (image dofs eliminated,
:mod:`planetherm.fem.periodic`); only the rotation about the axis and the axial translation are
cyclically symmetric rigid motions, so those are the ones a free sector keeps
(:mod:`planetherm.fem.rigid3d`, where the whole body's six conditions reduce to them).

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
from skfem import ElementVector, asm
from skfem.assembly import Dofs

from . import assembly, forms
from .boundary import FixedDisplacement, boundary_facets
from .coefficients import at_points
from .heat import HeatSolution, _check_mesh, interpolate_scalar, lagrange_element
from .material import poisson_ratio, thermal_expansion, youngs_modulus
from .points import FEField
from .periodic import PeriodicField, Periodicity, rotate_voigt, vertex_pairs
from .points3d import TetLocator
from .rigid3d import solve_supported
from .solvers import SolverReport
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
                           intorder: Optional[int] = None,
                           periodicity: Optional[Periodicity] = None) -> "ThermoelasticSolution3D":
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
    periodicity : Periodicity, optional
        The mesh is one sector of a cyclically symmetric body (e.g. one tooth pitch of
        :func:`planetherm.geometry.gear_mesh_3d` with ``sector=True``): (u_x, u_y) on the image
        cut = Q (u_x, u_y) on the source cut, u_z equal (image dofs eliminated); a free sector
        keeps only the rotation about the axis and the axial translation
        (:mod:`planetherm.fem.rigid3d`).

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
    if periodicity is not None and not isinstance(periodicity, Periodicity):
        raise TypeError(f"periodicity must be a Periodicity; got {periodicity!r}")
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

    loc = basis.doflocs[:, 0::3]  # dofs are interleaved (3 s + component)
    x_fixed = np.full(N, np.nan)
    rad_nodes, rad_cos, rad_sin, rad_u = [], [], [], []
    for s in supports:
        D = basis.get_dofs(facets=boundary_facets(mesh, s.boundary)).all()
        nodes = np.unique(D // 3)
        if isinstance(s, RadialSupport):
            d = loc[:2, nodes] - np.asarray(s.center, dtype=float)[:, None]
            r = np.hypot(d[0], d[1])
            if np.any(r == 0):
                raise ValueError(f"RadialSupport({s.boundary!r}): a wall node lies on the axis")
            rad_nodes.append(nodes), rad_cos.append(d[0] / r), rad_sin.append(d[1] / r)
            rad_u.append(at_points(s.u_r, loc[:, nodes], f"RadialSupport({s.boundary!r}).u_r"))
            continue
        for c, value in enumerate((s.ux, s.uy, s.uz)):
            if value is not None:
                x_fixed[3 * nodes + c] = at_points(value, loc[:, nodes],
                                                   f"FixedDisplacement({s.boundary!r}).u{'xyz'[c]}")
    if rad_nodes:
        radial = tuple(np.concatenate(a) for a in (rad_nodes, rad_cos, rad_sin, rad_u))
        if np.unique(radial[0]).size != radial[0].size:
            raise ValueError("two radial supports share a node; merge them into one boundary")
        if np.any(~np.isnan(x_fixed[3 * radial[0]]) | ~np.isnan(x_fixed[3 * radial[0] + 1])):
            raise ValueError("a node is both radially supported and fixed in x or y; "
                             "give the two walls no common edge")
    else:
        radial = (np.zeros(0, dtype=np.int64),) + (np.zeros(0),) * 3
    u, report, rigid, pin_rel = solve_supported(basis, K, f, x_fixed, radial, xq, periodicity,
                                                solver, rtol)
    return ThermoelasticSolution3D(mesh, basis, u, order, float(t_ref), material, temp, report,
                                   rigid, pin_rel, periodicity=periodicity)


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

    Points are (3, N) [m] (for a sector, with ``periodicity``, anywhere on the whole body);
    stresses in Voigt order (xx, yy, zz, yz, xz, xy) [Pa].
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
    periodicity: Optional[Periodicity] = None

    @cached_property
    def field(self):
        f = FEField(self.basis, self.dofs, TetLocator(self.mesh, self.basis.mapping))
        if self.periodicity is not None:
            return PeriodicField(f, self.periodicity, True, self.mesh)
        return f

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
        f = self.field.field if self.periodicity is not None else self.field  # the sector's own
        g = f._gather(cells, X, "grad")  # (3, 3, N)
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
        """Stress (xx, yy, zz, yz, xz, xy) [Pa], (6, N) (a sector's: anywhere on the whole body)."""
        if self.periodicity is None:
            cells, X = self.field.locator.locate(points, outside=outside)
            return self._stress_at(cells, X)
        xs, cs, sn = self.field._to_sector(points)
        cells, X = self.field.locator.locate(xs, outside=outside)
        return rotate_voigt(self._stress_at(cells, X), np.arctan2(sn, cs))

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
        count = np.bincount(idx, minlength=self.mesh.nvertices).astype(float)
        names = ("sxx", "syy", "szz", "syz", "sxz", "sxy")
        sums = np.array([np.bincount(idx, weights=v, minlength=self.mesh.nvertices) for v in s])
        if self.periodicity is not None:
            # a cut vertex averages the elements on both sides of the cut: the image side's are
            # the source side's rotated (as in the plane solution)
            img, src = vertex_pairs(self.mesh, self.periodicity)
            a = self.periodicity.angle_rad
            sums[:, src] += rotate_voigt(sums[:, img], -a)
            count[src] += count[img]
            sums[:, img], count[img] = rotate_voigt(sums[:, src], a), count[src]
        out = {k: v / count for k, v in zip(names, sums)}
        out["von_mises"] = _von_mises(np.array([out[k] for k in names]))
        return out
