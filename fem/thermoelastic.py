"""Plane linear thermoelasticity (plane stress or plane strain).

Equations (Timoshenko & Goodier, *Theory of Elasticity*, 3rd ed., §150-151;
forms in :mod:`planetherm.fem.forms`)::

    -div sigma = f
    sigma = lam tr(eps) I + 2 mu eps - beta (T - T_ref) I,   eps = sym grad u

plane stress: lam = E nu / (1 - nu^2),           beta = E alpha / (1 - nu)
plane strain: lam = E nu / ((1 + nu)(1 - 2 nu)), beta = E alpha / (1 - 2 nu)

E(T) and alpha(T) are evaluated at every quadrature point from the
temperature field.

Rigid-body modes.  When no displacement is prescribed (sun, planets), the
three plane rigid-body modes are removed without restraining the free thermal
expansion: three displacement components are pinned (statically determinate
support: both components at the vertex nearest the centroid, one component
at the farthest vertex), which for self-equilibrated thermal loading gives
zero reactions (reported as ``pin_reaction_relative``), and the rigid
motion is then projected out so that the mean displacement and mean rotation
vanish,

    int u dA = 0,     int (x - x_c) x u dA = 0,

identical to the Lagrange-multiplier formulation with those constraints
(whose multipliers vanish for a self-equilibrated load).

Cyclic symmetry (``periodicity``, :mod:`planetherm.fem.periodic`): on one sector of a body that
repeats under rotation, u on the image cut is the rotation of u on the source cut (image dofs
eliminated). A translation is not cyclically symmetric, so a free sector keeps only the rigid
rotation about the centre: one tangential dof is pinned and that rotation is then projected out,
``int (x - x_c) x u dA = 0`` over the sector, which is the whole body's condition (its centroid
is the centre and its mean displacement vanishes by symmetry) divided by the number of sectors.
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
from .periodic import PeriodicField, Periodicity, rotate_tensor, vertex_pairs
from .points import FEField, PointLocator
from .rigid import solve_full, solve_periodic
from .solvers import SolverReport

__all__ = ["solve_thermoelastic", "ThermoelasticSolution", "PLANES", "lame_parameters"]

PLANES = ("stress", "strain")


def lame_parameters(E, nu, alpha, plane):
    """(lam, mu, beta) of the plane model; see the module docstring."""
    mu = E / (2.0 * (1.0 + nu))
    if plane == "stress":
        return E * nu / (1.0 - nu ** 2), mu, E * alpha / (1.0 - nu)
    if plane == "strain":
        return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), mu, E * alpha / (1.0 - 2.0 * nu)
    raise ValueError(f"plane = {plane!r}; allowed: {PLANES}")


# ---------------------------------------------------------------------------
class _Temperature:
    """Temperature given as HeatSolution, nodal array, callable or constant."""

    def __init__(self, temperature, mesh):
        self.kind = None
        if isinstance(temperature, HeatSolution):
            if temperature.mesh is not mesh and not (
                    temperature.mesh.p.shape == mesh.p.shape
                    and np.array_equal(temperature.mesh.p, mesh.p)
                    and np.array_equal(temperature.mesh.t, mesh.t)):
                raise ValueError("temperature: the HeatSolution lives on a different mesh")
            self.kind, self.element, self.dofs = "fe", temperature.basis.elem, temperature.dofs
            self._solution = temperature
        elif callable(temperature):
            self.kind, self.function = "callable", temperature
        elif np.ndim(temperature) == 0:
            self.kind, self.value = "constant", float(temperature)
        else:
            y = np.asarray(temperature, dtype=float)
            if y.ndim != 1:
                raise ValueError(f"temperature array must be 1D nodal values; got shape {y.shape}")
            for order in (1, 2):
                e = lagrange_element(order)
                if Dofs(mesh, e).N == y.size:  # dof count only: no basis built
                    self.kind, self.element, self.dofs = "fe", e, y
                    self._solution = None
                    break
            else:
                raise ValueError(
                    f"temperature array has {y.size} values; expected {mesh.nvertices} (P1 "
                    f"vertices) or {Dofs(mesh, lagrange_element(2)).N} (P2 dofs)")
        if self.kind == "fe" and not np.all(np.isfinite(self.dofs)):
            raise ValueError("temperature contains non-finite values")
        self.mesh = mesh

    def at_quadrature(self, basis):
        x = np.asarray(basis.global_coordinates())
        if self.kind == "fe":
            sb = assembly.cell_basis(self.mesh, self.element, quadrature=basis.quadrature)
            return interpolate_scalar(sb, self.dofs)
        if self.kind == "callable":
            return at_points(self.function, x.reshape(2, -1), "temperature").reshape(x.shape[1:])
        return np.full(x.shape[1:], self.value)

    @cached_property
    def _field(self):
        if self._solution is not None:
            return self._solution.field
        b = assembly.cell_basis(self.mesh, self.element)
        return FEField(b, self.dofs, PointLocator(self.mesh, b.mapping))

    def at_points(self, x, outside="nearest"):
        if self.kind == "fe":
            return self._field.values(x, outside=outside)
        if self.kind == "callable":
            return at_points(self.function, x, "temperature")
        return np.full(x.shape[1], self.value)

    def at_element_vertices(self):
        if self.kind == "fe":
            return self._field.on_element_vertices()[1]
        x = self.mesh.p[:, self.mesh.t]  # (2, 3, nelems)
        x = np.transpose(x, (0, 2, 1))
        if self.kind == "callable":
            return at_points(self.function, x.reshape(2, -1), "temperature").reshape(x.shape[1:])
        return np.full(x.shape[1:], self.value)


def _normalise_fixed(fixed):
    if isinstance(fixed, (str, FixedDisplacement)):
        fixed = (fixed,)
    out = []
    for item in fixed:
        if isinstance(item, str):
            out.append(FixedDisplacement(item))
        elif isinstance(item, FixedDisplacement):
            out.append(item)
        else:
            raise TypeError(f"fixed entries must be boundary names or FixedDisplacement; got {item!r}")
    return out


def _components(basis):
    comp = np.empty(basis.N, dtype=np.int64)
    for i, idx in enumerate(basis.split_indices()):
        comp[idx] = i
    return comp


def _rigid_modes(basis, comp, center):
    x = basis.doflocs
    R = np.zeros((basis.N, 3))
    R[comp == 0, 0] = 1.0
    R[comp == 1, 1] = 1.0
    R[comp == 0, 2] = -(x[1, comp == 0] - center[1])
    R[comp == 1, 2] = x[0, comp == 1] - center[0]
    return R


# ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class ThermoelasticSolution:
    """Displacement field of :func:`solve_thermoelastic` with stress recovery.

    Stress and strain are evaluated from the discrete displacement gradient
    and the temperature at the requested points (no smoothing); use
    :meth:`nodal_stress` for vertex-averaged fields (export).

    Attributes
    ----------
    dofs : ndarray
        Interleaved displacement dofs [m].
    rigid_body : str
        ``"fixed"`` (Dirichlet data given) or ``"mean-motion free"``
        (rigid modes removed, see module docstring).
    pin_reaction_relative : float
        ``||reactions at the pins|| / ||load||`` (≈ 0 when free expansion is
        unrestrained); 0 when ``rigid_body == "fixed"``.
    periodicity : Periodicity or None
        Set for a sector of a cyclically symmetric body: displacement, strain and
        stress methods then accept points anywhere on the whole body.
    """

    mesh: object
    basis: object
    dofs: np.ndarray
    order: int
    plane: str
    t_ref: float
    material: object = field(repr=False)
    temperature: object = field(repr=False)
    solver: SolverReport = None
    rigid_body: str = "fixed"
    pin_reaction_relative: float = 0.0
    periodicity: Optional[Periodicity] = None

    @cached_property
    def field(self) -> FEField:
        f = FEField(self.basis, self.dofs, PointLocator(self.mesh, self.basis.mapping))
        if self.periodicity is not None:
            return PeriodicField(f, self.periodicity, True, self.mesh)
        return f

    # -- displacement -------------------------------------------------------
    def displacement(self, points, outside: str = "nearest") -> np.ndarray:
        """Cartesian displacement (u_x, u_y) [m] at ``points`` (2, N)."""
        return self.field.values(points, outside=outside)

    __call__ = displacement

    def radial_displacement(self, points, center=(0.0, 0.0), outside="nearest"):
        """u_r [m], positive away from ``center``."""
        er, _ = _polar_axes(points, center)
        return np.sum(self.displacement(points, outside) * er, axis=0)

    def circumferential_displacement(self, points, center=(0.0, 0.0), outside="nearest"):
        """u_theta [m], positive counter-clockwise about ``center``."""
        _, et = _polar_axes(points, center)
        return np.sum(self.displacement(points, outside) * et, axis=0)

    def normal_displacement(self, points, normals, outside="nearest"):
        """Displacement component along ``normals`` [m].

        ``normals`` is one direction (2,) or one per point (2, N) (e.g. the
        flank normal or the line-of-action direction); normalised here.
        """
        n = np.asarray(normals, dtype=float)
        if n.ndim == 1:
            n = n[:, None]
        n = n / np.linalg.norm(n, axis=0)
        return np.sum(self.displacement(points, outside) * n, axis=0)

    # -- strain and stress --------------------------------------------------
    def _state(self, points, outside):
        x = np.asarray(points, dtype=float).reshape(2, -1)
        g = self.field.gradients(x, outside=outside)
        T = self.temperature.at_points(x, outside=outside)
        return g, T

    def strain(self, points, outside="nearest"):
        """In-plane total strain (eps_xx, eps_yy, eps_xy) [-], shape (3, N)."""
        g, _ = self._state(points, outside)
        return np.array([g[0, 0], g[1, 1], 0.5 * (g[0, 1] + g[1, 0])])

    def _stress_from(self, g, T):
        E = youngs_modulus(self.material, T)
        nu = poisson_ratio(self.material)
        alpha = thermal_expansion(self.material, T)
        lam, mu, beta = lame_parameters(E, nu, alpha, self.plane)
        dT = T - self.t_ref
        tr = g[0, 0] + g[1, 1]
        sxx = lam * tr + 2 * mu * g[0, 0] - beta * dT
        syy = lam * tr + 2 * mu * g[1, 1] - beta * dT
        sxy = mu * (g[0, 1] + g[1, 0])
        szz = np.zeros_like(sxx) if self.plane == "stress" else nu * (sxx + syy) - E * alpha * dT
        return np.array([sxx, syy, sxy, szz])

    def stress(self, points, outside="nearest"):
        """(sigma_xx, sigma_yy, sigma_xy, sigma_zz) [Pa], shape (4, N).

        sigma_zz = 0 in plane stress, nu (sxx + syy) - E alpha dT in plane strain.
        """
        return self._stress_from(*self._state(points, outside))

    def radial_stress(self, points, center=(0.0, 0.0), outside="nearest"):
        """sigma_r [Pa] about ``center``."""
        return _polar_stress(self.stress(points, outside), points, center)[0]

    def hoop_stress(self, points, center=(0.0, 0.0), outside="nearest"):
        """sigma_theta [Pa] about ``center``."""
        return _polar_stress(self.stress(points, outside), points, center)[1]

    def radial_strain(self, points, center=(0.0, 0.0), outside="nearest"):
        """eps_r [-] about ``center``."""
        return _polar_stress(self.strain(points, outside), points, center)[0]

    def hoop_strain(self, points, center=(0.0, 0.0), outside="nearest"):
        """eps_theta [-] about ``center``."""
        return _polar_stress(self.strain(points, outside), points, center)[1]

    def von_mises(self, points, outside="nearest"):
        """Von Mises equivalent stress [Pa] including sigma_zz."""
        return _von_mises(self.stress(points, outside))

    # -- nodal fields (export) ---------------------------------------------
    @property
    def nodal_displacement(self) -> np.ndarray:
        """(u_x, u_y) at the mesh vertices [m], shape (2, nvertices)."""
        return self.dofs[self.basis.nodal_dofs]

    def nodal_stress(self) -> dict:
        """Vertex-averaged stress [Pa]: keys sxx, syy, sxy, szz, von_mises (on the sector's
        vertices for a periodic solution, cut vertices averaged over both sides)."""
        _, _, grad = self.field.on_element_vertices()  # (2, 2, nelems, 3)
        T = self.temperature.at_element_vertices()     # (nelems, 3)
        s = self._stress_from(grad.reshape(2, 2, -1), T.reshape(-1))
        idx = self.mesh.t.T.reshape(-1)
        count = np.bincount(idx, minlength=self.mesh.nvertices).astype(float)
        sums = {name: np.bincount(idx, weights=comp, minlength=self.mesh.nvertices)
                for name, comp in zip(("sxx", "syy", "sxy", "szz"), s)}
        if self.periodicity is not None:
            # a cut vertex averages the elements on both sides: the image side's stress is the
            # rotated source side's (sector of a cyclically symmetric body)
            img, src = vertex_pairs(self.mesh, self.periodicity)
            a = self.periodicity.angle_rad
            back = rotate_tensor(sums["sxx"][img], sums["syy"][img], sums["sxy"][img], -a)
            for name, extra in zip(("sxx", "syy", "sxy"), back):
                sums[name][src] += extra
            sums["szz"][src] += sums["szz"][img]
            count[src] += count[img]
            fwd = rotate_tensor(sums["sxx"][src], sums["syy"][src], sums["sxy"][src], a)
            for name, val in zip(("sxx", "syy", "sxy"), fwd):
                sums[name][img] = val
            sums["szz"][img] = sums["szz"][src]
            count[img] = count[src]
        out = {name: sums[name] / count for name in ("sxx", "syy", "sxy", "szz")}
        out["von_mises"] = _von_mises(np.array([out["sxx"], out["syy"], out["sxy"], out["szz"]]))
        return out


def _polar_axes(points, center):
    x = np.asarray(points, dtype=float).reshape(2, -1)
    d = x - np.asarray(center, dtype=float).reshape(2, 1)
    r = np.linalg.norm(d, axis=0)
    if np.any(r == 0):
        raise ValueError("radial/circumferential components undefined at the centre point")
    er = d / r
    return er, np.array([-er[1], er[0]])


def _polar_stress(s, points, center):
    """(rr, θθ) components of the in-plane tensor (xx, yy, xy) about ``center``."""
    er, _ = _polar_axes(points, center)
    c, sn = er
    sxx, syy, sxy = s[0], s[1], s[2]
    srr = sxx * c ** 2 + syy * sn ** 2 + 2 * sxy * c * sn
    stt = sxx * sn ** 2 + syy * c ** 2 - 2 * sxy * c * sn
    return srr, stt


def _von_mises(s):
    sxx, syy, sxy, szz = s
    return np.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) + 3 * sxy ** 2)


# ---------------------------------------------------------------------------
def solve_thermoelastic(mesh, temperature, material, fixed: Sequence = (),
                        plane: str = "stress", t_ref: Optional[float] = None,
                        order: Optional[int] = None, body_force=None,
                        solver: str = "auto", rtol: float = 1e-8,
                        intorder: Optional[int] = None,
                        periodicity: Optional[Periodicity] = None) -> ThermoelasticSolution:
    """Solve plane thermoelasticity for a temperature field.

    Equations and rigid-body treatment: module docstring.

    Parameters
    ----------
    mesh : skfem.MeshTri or MeshTri2 [m] with named boundaries.
    temperature : HeatSolution, ndarray, callable or float
        T [K]: a heat solution on the same mesh, nodal values (P1 vertices or
        P2 dofs), a callable of ``x`` (2, N) or a constant.
    material : material protocol (see :mod:`planetherm.fem.material`).
    fixed : sequence of str or FixedDisplacement
        Boundaries with prescribed displacement; a name clamps both
        components to zero (the ring's ``outer`` wall).  Empty: free body,
        rigid modes removed (module docstring).
    plane : {"stress", "strain"}
    t_ref : float, optional
        Stress-free temperature [K]; default
        ``material.reference_temperature_k`` (293.15 K if absent).
    order : {1, 2}, optional
        Element order; default the heat solution's order, else 1.
    body_force : callable of x, optional
        f [N/m^3], returning shape (2, N).
    solver : {"auto", "direct", "pardiso", "amg"}
    rtol : float
        CG tolerance for the AMG solver.
    intorder : int, optional
        Quadrature order (default 2 * order).
    periodicity : Periodicity, optional
        The mesh is one sector of a cyclically symmetric body; u on the
        ``image`` cut = Q(angle) u on the ``source`` cut (module docstring).

    Returns
    -------
    ThermoelasticSolution
        (:class:`~planetherm.fem.thermoelastic3d.ThermoelasticSolution3D` for a tetrahedral
        mesh: solved by :func:`~planetherm.fem.thermoelastic3d.solve_thermoelastic_3d`, where
        ``plane`` does not apply and ``fixed`` may also hold ``RadialSupport`` walls.)
    """
    if getattr(mesh, "dim", lambda: 2)() == 3:
        from .thermoelastic3d import solve_thermoelastic_3d
        return solve_thermoelastic_3d(mesh, temperature, material, fixed, t_ref=t_ref, order=order,
                                      body_force=body_force, solver=solver, rtol=rtol,
                                      intorder=intorder, periodicity=periodicity)
    _check_mesh(mesh)
    if plane not in PLANES:
        raise ValueError(f"plane = {plane!r}; allowed: {PLANES}")
    temp = _Temperature(temperature, mesh)
    if order is None:
        order = temperature.order if isinstance(temperature, HeatSolution) else 1
    if t_ref is None:
        t_ref = float(getattr(material, "reference_temperature_k", 293.15))
    if not (np.isfinite(t_ref) and t_ref > 0):
        raise ValueError(f"t_ref = {t_ref} K out of range: must be > 0 K")
    fixed = _normalise_fixed(fixed)
    for fx in fixed:
        boundary_facets(mesh, fx.boundary)

    basis = assembly.cell_basis(mesh, ElementVector(lagrange_element(order)), intorder)
    Tq = temp.at_quadrature(basis)
    E = youngs_modulus(material, Tq)
    nu = poisson_ratio(material)
    alpha = thermal_expansion(material, Tq)
    lam, mu, beta = lame_parameters(E, nu, alpha, plane)
    K = (assembly.elastic_stiffness(basis, lam, mu) if assembly.supports(basis)
         else asm(forms.elastic_stiffness, basis, lam=lam, mu=mu))
    f = asm(forms.thermal_load, basis, beta=beta, dT=Tq - t_ref)
    if body_force is not None:
        x = np.asarray(basis.global_coordinates())
        fx_q = np.asarray(body_force(x.reshape(2, -1)), dtype=float)
        if fx_q.shape != (2, x[0].size):
            raise ValueError(f"body_force returned shape {fx_q.shape}; expected (2, N)")
        f = f + asm(forms.body_force_load, basis, f=fx_q.reshape(x.shape))

    comp = _components(basis)
    # centroid x_c = int x dA / int dA (rotation axis of the mean-motion constraint)
    xq = np.asarray(basis.global_coordinates())
    area = float(np.sum(basis.dx))
    center = np.array([np.sum(xq[0] * basis.dx), np.sum(xq[1] * basis.dx)]) / area
    R = _rigid_modes(basis, comp, center)

    x_fixed = np.full(basis.N, np.nan)
    for fx in fixed:
        D = basis.get_dofs(facets=boundary_facets(mesh, fx.boundary)).all()
        for c, value in ((0, fx.ux), (1, fx.uy)):
            if value is None:
                continue
            Dc = D[comp[D] == c]
            x_fixed[Dc] = at_points(value, basis.doflocs[:, Dc],
                                    f"FixedDisplacement({fx.boundary!r}).u{'xy'[c]}")
    D_all = np.nonzero(~np.isnan(x_fixed))[0]
    if periodicity is not None:
        if not isinstance(periodicity, Periodicity):
            raise TypeError(f"periodicity must be a Periodicity; got {periodicity!r}")
        u, report, rigid, pin_rel = solve_periodic(basis, comp, K, f, D_all, x_fixed, R,
                                                    periodicity, solver, rtol)
    else:
        u, report, rigid, pin_rel = solve_full(basis, K, f, D_all, x_fixed, R, center, xq,
                                                solver, rtol)
    return ThermoelasticSolution(mesh, basis, u, order, plane, float(t_ref), material, temp,
                                 report, rigid, pin_rel, periodicity)

