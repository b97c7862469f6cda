"""Steady plane heat conduction with flux, convection, fixed temperature and
the end-face sink of a gear (model.md §3-4).

Strong form (per unit face width, SI units)::

    -div(k(T) grad T) + 2 h_f(x) (T - T_f) / b = s(x)        in Omega
     k dT/dn = q(x)                      on HeatFlux boundaries
    -k dT/dn = h(x) (T - T_inf(x))       on Convection boundaries
     T = T_D(x)                          on FixedTemperature boundaries
     k dT/dn = 0                         elsewhere

discretised with Lagrange P1 or P2 triangles (skfem).  Temperature-dependent
conductivity is handled by Picard iteration: k is evaluated at the quadrature
points from the previous iterate until ``max |T_n - T_{n-1}| <= picard_tol_k``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import cached_property
from typing import Dict, Optional, Sequence

import numpy as np
from skfem import (ElementTetP1, ElementTetP2, ElementTriP1, ElementTriP2, FacetBasis, MeshTet1,
                   MeshTri1, asm)

from . import assembly, forms
from .boundary import Convection, EndFaces, FixedTemperature, HeatFlux, boundary_facets
from .coefficients import at_points, at_quadrature
from .periodic import PeriodicConstraint, PeriodicField, Periodicity
from .points import FEField
from .points3d import locator_for
from .solvers import SolverError, SolverReport, release_cache, solve_linear

#: "auto" solver threshold on tetrahedral meshes: SuperLU's fill-in grows much faster in 3D
#: (a 3.6e4-unknown heat problem took 350 s direct against 3 s with AMG on 2 cores)
DIRECT_MAX_DOFS_3D = 5000

__all__ = ["solve_heat", "HeatSolution", "HeatBalance", "lagrange_element"]


def lagrange_element(order: int, dim: int = 2):
    """Lagrange P1 or P2 element for ``order`` 1 or 2 on triangles (``dim`` 2) or tetrahedra (3)."""
    if order in (1, 2):
        if dim == 3:
            return ElementTetP1() if order == 1 else ElementTetP2()
        return ElementTriP1() if order == 1 else ElementTriP2()
    raise ValueError(f"order = {order!r} not supported; allowed: 1 (P1), 2 (P2)")


def interpolate_scalar(basis, w) -> np.ndarray:
    """Scalar FE function ``w`` at the quadrature points of ``basis``, (nelems, nqp).

    Same values as ``basis.interpolate(w)`` but without skfem's
    per-call ``split_indices`` (a ``np.unique`` over all dofs that dominated
    large solves).
    """
    w = np.asarray(w, dtype=float)
    if w.shape[0] != basis.N:
        raise ValueError(f"vector has {w.shape[0]} entries; the basis has {basis.N} dofs")
    out = w[basis.element_dofs[0]][:, None] * np.asarray(basis.basis[0][0])
    for i in range(1, basis.Nbfun):
        out += w[basis.element_dofs[i]][:, None] * np.asarray(basis.basis[i][0])
    return out


def _asm_exchange(basis, h):
    """``int h u v``: vectorised for P1 on straight triangles, skfem otherwise."""
    if assembly.supports(basis):
        return assembly.exchange(basis, h)
    return asm(forms.exchange, basis, h=h)


def _check_mesh(mesh, allow_3d: bool = False):
    if isinstance(mesh, MeshTri1) or (allow_3d and type(mesh) is MeshTet1):
        return
    raise TypeError(
        f"mesh must be a triangular skfem mesh (MeshTri/MeshTri2){' or an affine MeshTet' * allow_3d}; "
        f"got {type(mesh).__name__}")


def _end_face_convection(mesh, end_faces):
    """3D: the end faces are real boundaries ``end_face_0``/``end_face_1`` with convection."""
    if not isinstance(end_faces, EndFaces):
        raise TypeError(f"end_faces must be an EndFaces; got {end_faces!r}")
    return [Convection(name, end_faces.h, end_faces.t_inf) for name in ("end_face_0", "end_face_1")]


@dataclass(frozen=True)
class HeatBalance:
    """Global heat balance of a plane solution, per metre of face width [W/m]
    (of a 3D solution in W; its ``end_face_sink`` is then 0 and the end faces
    appear in ``convected_out``).

    All boundary and volume integrals use the quadrature of the assembly, so
    the balance closes to the linear-solver residual (conduction contributes
    exactly zero to the sum of all equations because the basis functions sum
    to one).  Heat through fixed-temperature boundaries is the consistent
    nodal reaction ``-(A T - f)`` summed over their dofs.

    Multiply by the face width ``b`` for watts.
    """

    flux_in: Dict[str, float]
    convected_out: Dict[str, float]
    fixed_temperature_out: Dict[str, float]
    end_face_sink: float
    source: float
    unit: str = "W/m"  # "W" for a 3D solution

    @property
    def heat_in(self) -> float:
        """Heat entering through flux boundaries plus volume sources [W/m]."""
        return float(sum(self.flux_in.values()) + self.source)

    @property
    def heat_out(self) -> float:
        """Heat leaving by convection, end faces and fixed-temperature walls [W/m]."""
        return float(sum(self.convected_out.values()) + self.end_face_sink
                     + sum(self.fixed_temperature_out.values()))

    @property
    def imbalance(self) -> float:
        """``heat_in - heat_out`` [W/m]."""
        return self.heat_in - self.heat_out

    @property
    def relative_imbalance(self) -> float:
        """``|imbalance|`` over the larger of the summed absolute in/out terms."""
        terms = (list(self.flux_in.values()) + list(self.convected_out.values())
                 + list(self.fixed_temperature_out.values())
                 + [self.end_face_sink, self.source])
        scale = 0.5 * sum(abs(t) for t in terms)
        return abs(self.imbalance) / scale if scale > 0 else 0.0

    def summary(self) -> str:
        u = self.unit
        lines = [f"heat in  {self.heat_in:.6g} {u}", f"heat out {self.heat_out:.6g} {u}"]
        for name, v in self.flux_in.items():
            lines.append(f"  flux in      {name:>16s}: {v:.6g} {u}")
        for name, v in self.convected_out.items():
            lines.append(f"  convected    {name:>16s}: {v:.6g} {u}")
        for name, v in self.fixed_temperature_out.items():
            lines.append(f"  fixed T out  {name:>16s}: {v:.6g} {u}")
        lines.append(f"  end faces: {self.end_face_sink:.6g} {u}, source: {self.source:.6g} {u}")
        lines.append(f"relative imbalance {self.relative_imbalance:.2e}")
        return "\n".join(lines)


@dataclass(frozen=True, eq=False)
class HeatSolution:
    """Temperature field of :func:`solve_heat`.

    Attributes
    ----------
    mesh, basis : skfem objects the solution lives on.
    dofs : ndarray
        Temperature degrees of freedom [K].
    order : int
        Lagrange order (1 or 2).
    balance : HeatBalance
    picard_iterations : int
        Linear solves performed (1 for constant conductivity).
    solver : SolverReport
        Report of the last linear solve.
    periodicity : Periodicity or None
        Set when the mesh is one sector of a cyclically symmetric body: the field methods then
        accept points anywhere on the whole body (rotated into the sector).
    """

    mesh: object
    basis: object
    dofs: np.ndarray
    order: int
    balance: HeatBalance
    picard_iterations: int
    solver: SolverReport
    conductivity: object = field(repr=False)
    periodicity: Optional[Periodicity] = None

    @cached_property
    def field(self) -> FEField:
        f = FEField(self.basis, self.dofs, locator_for(self.mesh, self.basis.mapping))
        if self.periodicity is not None:
            return PeriodicField(f, self.periodicity, False, self.mesh)
        return f

    def temperature(self, points, outside: str = "nearest") -> np.ndarray:
        """T [K] at ``points`` (2, N) [m] ((3, N) on a 3D mesh); see :meth:`PointLocator.locate`."""
        return self.field.values(points, outside=outside)

    __call__ = temperature

    def temperature_gradient(self, points, outside: str = "nearest") -> np.ndarray:
        """grad T [K/m] at ``points``, shape (dim, N)."""
        return self.field.gradients(points, outside=outside)

    def heat_flux_density(self, points, outside: str = "nearest") -> np.ndarray:
        """Fourier heat flux ``-k grad T`` [W/m^2], shape (dim, N)."""
        value, gradient = self.field.values_and_gradients(points, outside=outside)
        k = _conductivity_values(self.conductivity, value)
        return -k * gradient

    @property
    def nodal_temperature(self) -> np.ndarray:
        """T [K] at the mesh vertices, shape (nvertices,)."""
        return self.dofs[self.basis.nodal_dofs[0]]

    @property
    def max_temperature(self) -> float:
        return float(self.dofs.max())


def _conductivity_spec(conductivity):
    if hasattr(conductivity, "conductivity_w_per_m_k"):
        conductivity = conductivity.conductivity_w_per_m_k
    if callable(conductivity):
        return conductivity
    try:
        k = float(conductivity)
    except (TypeError, ValueError):
        raise TypeError(f"conductivity must be a number [W/(m K)], a callable k(T) or a "
                        f"material with conductivity_w_per_m_k; got {conductivity!r}") from None
    if not (np.isfinite(k) and k > 0):
        raise ValueError(f"conductivity = {k} W/(m K) out of range: must be > 0")
    return k


def _conductivity_values(spec, temperature):
    t = np.asarray(temperature, dtype=float)
    k = np.asarray(spec(t), dtype=float) if callable(spec) else np.full_like(t, spec)
    k = np.broadcast_to(k, t.shape)
    if not np.all(np.isfinite(k)) or np.any(k <= 0):
        bad = k[~(np.isfinite(k) & (k > 0))].ravel()[0]
        raise ValueError(
            f"conductivity k(T) = {bad} W/(m K) out of range (must be > 0) for "
            f"T in {t.min():.2f}..{t.max():.2f} K")
    return k


def _initial_temperature(bcs, end_faces, given):
    if given is not None:
        return float(given)
    refs = [b.t_inf for b in bcs if isinstance(b, Convection) and not callable(b.t_inf)]
    refs += [b.value for b in bcs if isinstance(b, FixedTemperature) and not callable(b.value)]
    if end_faces is not None and not callable(end_faces.t_inf):
        refs.append(end_faces.t_inf)
    return float(np.mean(refs)) if refs else 293.15


def solve_heat(mesh, conductivity, bcs: Sequence, end_faces: Optional[EndFaces] = None,
               order: int = 1, source=None, solver: str = "auto",
               picard_tol_k: float = 1e-8, picard_max_iter: int = 100,
               initial_temperature_k: Optional[float] = None,
               intorder: Optional[int] = None, rtol: float = 1e-10,
               periodicity: Optional[Periodicity] = None) -> HeatSolution:
    """Solve steady heat conduction on a named-boundary triangular (plane) or tetrahedral mesh.

    Equations: module docstring; end-face sink 2 h_f (T - T_f)/b after
    model.md §4 (fin approximation of the two convecting end faces).  On a
    3D mesh (:func:`planetherm.geometry.mesh3d.extrude`) the same equations
    hold without the sink term: the end faces are real boundaries and
    ``end_faces`` becomes the convection ``h (T - t_inf)`` on ``end_face_0``
    and ``end_face_1`` (``face_width_m`` unused); the balance is then in W.

    Parameters
    ----------
    mesh : skfem.MeshTri, MeshTri2 or MeshTet (affine)
        Coordinates in metres, with ``mesh.boundaries`` naming facet sets.
    conductivity : float, callable or material
        k [W/(m K)] > 0; a callable ``k(T)`` of temperature [K] (arrays in,
        arrays out) triggers Picard iteration; an object with
        ``conductivity_w_per_m_k`` is accepted.
    bcs : sequence of HeatFlux, Convection, FixedTemperature
        Boundary conditions by boundary name; natural ones on one boundary add.
    end_faces : EndFaces, optional
        End-face convection sink.
    order : {1, 2}
        Lagrange element order.
    source : float or callable of x, optional
        Volumetric heat generation s [W/m^3].
    solver : {"auto", "direct", "pardiso", "amg"}
        See :func:`planetherm.fem.solvers.solve_linear`.
    picard_tol_k : float
        Picard stopping tolerance on ``max |T_n - T_{n-1}|`` [K].
    picard_max_iter : int
        Maximum Picard iterations (error if not converged).
    initial_temperature_k : float, optional
        Picard starting temperature [K]; default the mean of the constant
        fluid and fixed temperatures.
    intorder : int, optional
        Quadrature order (default skfem's 2 * order).
    rtol : float
        CG tolerance on the relative residual when the AMG solver is used
        (the heat balance closes independently of it: the AMG solution is
        corrected so that the residuals sum to zero, see
        :func:`planetherm.fem.solvers.solve_linear`).
    periodicity : Periodicity, optional
        The mesh is one sector of a cyclically symmetric body: T on the ``image`` cut equals T
        on the ``source`` cut (image dofs eliminated, :mod:`planetherm.fem.periodic`); the
        cuts carry no boundary condition. The data must be the same in every sector.

    Returns
    -------
    HeatSolution
    """
    _check_mesh(mesh, allow_3d=True)
    spec = _conductivity_spec(conductivity)
    elem = lagrange_element(order, mesh.dim())
    if mesh.dim() == 3 and end_faces is not None:
        bcs, end_faces = list(bcs) + _end_face_convection(mesh, end_faces), None
    basis = assembly.cell_basis(mesh, elem, intorder)  # shared with later solves
    n = basis.N
    bcs = list(bcs)
    for bc in bcs:
        if not isinstance(bc, (HeatFlux, Convection, FixedTemperature)):
            raise TypeError(f"bcs entries must be HeatFlux, Convection or FixedTemperature; "
                            f"got {bc!r}")
        boundary_facets(mesh, bc.boundary)

    # Terms linear in T and independent of k: assembled once.
    A_lin = None
    f_lin = np.zeros(n)
    natural = []  # (kind, name, facet basis, coefficient arrays)
    facet_bases = {}  # one FacetBasis per boundary name (several conditions may share it)
    for bc in bcs:
        if isinstance(bc, FixedTemperature):
            continue
        fb = facet_bases.get(bc.boundary)
        if fb is None:
            # the cell basis's mapping and dofs are reused and the global dof locations (a
            # whole-mesh computation, ~0.5 s per boundary at 1e6 nodes) are not needed here
            fb = facet_bases[bc.boundary] = FacetBasis(
                mesh, elem, facets=boundary_facets(mesh, bc.boundary), intorder=intorder,
                mapping=basis.mapping, dofs=basis.dofs, disable_doflocs=True)
        if isinstance(bc, HeatFlux):
            q = at_quadrature(bc.q, fb, f"HeatFlux({bc.boundary!r}).q")
            f_lin += asm(forms.heat_flux, fb, q=q)
            natural.append(("flux", bc.boundary, fb, {"q": q}))
        else:
            h = at_quadrature(bc.h, fb, f"Convection({bc.boundary!r}).h")
            if np.any(h < 0):
                raise ValueError(f"Convection({bc.boundary!r}).h min = {h.min()} W/(m^2 K) "
                                 "out of range: must be >= 0")
            t_inf = at_quadrature(bc.t_inf, fb, f"Convection({bc.boundary!r}).t_inf")
            H = _asm_exchange(fb, h)
            A_lin = H if A_lin is None else A_lin + H
            f_lin += asm(forms.exchange_load, fb, h=h, t_inf=t_inf)
            natural.append(("convection", bc.boundary, fb, {"h": h, "t_inf": t_inf}))
    sink = None
    if end_faces is not None:
        if not isinstance(end_faces, EndFaces):
            raise TypeError(f"end_faces must be an EndFaces; got {end_faces!r}")
        hf = at_quadrature(end_faces.h, basis, "EndFaces.h")
        if np.any(hf < 0):
            raise ValueError(f"EndFaces.h min = {hf.min()} W/(m^2 K) out of range: must be >= 0")
        hv = 2.0 * hf / end_faces.face_width_m
        tf = at_quadrature(end_faces.t_inf, basis, "EndFaces.t_inf")
        S = _asm_exchange(basis, hv)
        A_lin = S if A_lin is None else A_lin + S
        f_lin += asm(forms.exchange_load, basis, h=hv, t_inf=tf)
        sink = {"h": hv, "t_inf": tf}
    s_q = None
    if source is not None:
        s_q = at_quadrature(source, basis, "source")
        f_lin += asm(forms.heat_source, basis, s=s_q)

    # Dirichlet data (later conditions overwrite earlier ones on shared dofs).
    fixed_sets = []
    x_fixed = np.full(n, np.nan)
    for bc in bcs:
        if isinstance(bc, FixedTemperature):
            D = basis.get_dofs(facets=boundary_facets(mesh, bc.boundary)).all()
            x_fixed[D] = at_points(bc.value, basis.doflocs[:, D],
                                   f"np.asarray(FixedTemperature({bc.boundary!r}))")
            fixed_sets.append((bc.boundary, D))
    D_all = np.nonzero(~np.isnan(x_fixed))[0]
    if D_all.size == 0 and A_lin is None:
        raise ValueError("the heat problem is singular: give at least one Convection, "
                         "FixedTemperature or EndFaces (pure-flux problems have no unique T)")

    con = None
    D_solve, x_solve, f_solve = D_all, x_fixed[D_all], f_lin
    if periodicity is not None:
        if not isinstance(periodicity, Periodicity):
            raise TypeError(f"periodicity must be a Periodicity; got {periodicity!r}")
        con = PeriodicConstraint(basis, periodicity)
        D_solve, x_solve = con.reduce_fixed(D_all, x_fixed[D_all])
        f_solve = con.reduce_vector(f_lin)

    # Picard iteration on k(T) (a single pass for constant k).
    T = np.full(n, _initial_temperature(bcs, end_faces, initial_temperature_k))
    T[D_all] = x_fixed[D_all]
    iterations = 0
    direct_max = DIRECT_MAX_DOFS_3D if mesh.dim() == 3 else None
    amg_cache = {}  # AMG hierarchy of the first Picard pass, reused as preconditioner
    try:
        while True:
            iterations += 1
            kq = _conductivity_values(spec, interpolate_scalar(basis, T))
            A = (assembly.conduction(basis, kq) if assembly.supports(basis)
                 else asm(forms.conduction, basis, k=kq))
            if A_lin is not None:
                A = A + A_lin
            if con is None:
                T_new, report = solve_linear(A, f_lin, D_all, x_fixed[D_all], solver=solver,
                                             rtol=rtol, x0=T if iterations > 1 else None,
                                             amg_cache=amg_cache, direct_max_dofs=direct_max)
            else:
                T_r, report = solve_linear(con.reduce_matrix(A), f_solve, D_solve, x_solve,
                                           solver=solver, rtol=rtol,
                                           x0=T[con.kept] if iterations > 1 else None,
                                           amg_cache=amg_cache, direct_max_dofs=direct_max)
                T_new = con.expand(T_r)
            change = float(np.max(np.abs(T_new - T)))
            T = T_new
            if not callable(spec) or change <= picard_tol_k:
                break
            if iterations >= picard_max_iter:
                raise SolverError(
                    f"Picard iteration for k(T) did not converge: max |dT| = {change:.3e} K > "
                    f"picard_tol_k = {picard_tol_k:.1e} K after {iterations} iterations")
    finally:
        release_cache(amg_cache)  # PARDISO factors kept for the Picard passes

    # Heat balance with the assembly quadrature.
    flux_in: Dict[str, float] = {}
    convected: Dict[str, float] = {}
    for kind, name, fb, c in natural:
        if kind == "flux":
            flux_in[name] = flux_in.get(name, 0.0) + float(forms.boundary_flux_rate.assemble(fb, **c))
        else:
            Tq = interpolate_scalar(fb, T)
            convected[name] = convected.get(name, 0.0) + float(
                forms.exchange_rate.assemble(fb, T=Tq, **c))
    sink_out = 0.0
    if sink is not None:
        sink_out = float(forms.exchange_rate.assemble(basis, T=interpolate_scalar(basis, T), **sink))
    src = float(forms.source_rate.assemble(basis, s=s_q)) if s_q is not None else 0.0
    fixed_out: Dict[str, float] = {}
    if D_all.size:
        r = A @ T - f_lin
        counted = np.zeros(n, dtype=bool)
        if con is not None:
            # reactions of the reduced system: an image dof's reaction adds to its source's
            r = np.zeros(n)
            r[con.kept] = con.reduce_vector(A @ T - f_lin)
            counted[con.image_dofs] = True
        for name, D in fixed_sets:
            mine = D[~counted[D]]
            counted[mine] = True
            fixed_out[name] = fixed_out.get(name, 0.0) - float(r[mine].sum())
    balance = HeatBalance(flux_in, convected, fixed_out, sink_out, src,
                          "W" if mesh.dim() == 3 else "W/m")
    return HeatSolution(mesh, basis, T, order, balance, iterations, report, spec, periodicity)
