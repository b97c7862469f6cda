"""The thermal chain's FE step in 3D: each plane gear mesh extruded over the face width.

:class:`Extruded3D` has the two entry points the chain calls, ``solve_heat`` and
``solve_thermoelastic``, with the plane signatures: it extrudes the plane mesh
(:func:`planetherm.geometry.mesh3d.extrude`, cached per mesh), carries every boundary condition
over unchanged (the side faces keep the plane names; coefficients of the plane position (x, y)
are evaluated at the (x, y) of the 3D points), turns the plane end-face sink into real
convection on ``end_face_0``/``end_face_1`` with the same h(r) and fluid temperature, and solves
the 3D models of :mod:`planetherm.fem`. The solutions come back as *width views*
(:class:`WidthMeanHeat`, :class:`WidthMeanElastic`): asked at plane points (2, N) they return the
mean over the face width (the quantity a plane model approximates), Gauss–Legendre with
``order + 1`` points per layer; at 3D points (3, N) the field itself; ``mid_plane=True`` gives
the value at z = b/2. Heat balances are per metre of face width like the plane ones.

Sector models: a plane sector mesh (one tooth pitch, ``cut_start``/``cut_end``) and the chain's
``periodicity`` give the 3D sector (its cut faces split alike, geometry/mesh3d.py) solved with
the 3D periodicity of :mod:`planetherm.fem`; the views then answer anywhere on the whole gear.
This is the default of the 3D chain (``ChainSettings(model="3d")``); whole gears stay available
(``sector=False``) and give the same fields to round-off (tests/fem/test_3d_periodic.py).

Mounting of the ring's outer wall (the chain holds it in the housing, u = ε x on the wall with
ε the housing's free thermal strain): ``"clamped"`` prescribes all three components (u_z = 0;
the study's ANSYS "fixed support", which also holds the rim axially); ``"radial"`` prescribes
only u_r = ε r (the wall may slide axially and circumferentially) — the two idealisations
between which a real housing fit lies.

:func:`thermal_chain_3d` runs :func:`planetherm.validation.thermal_chain.thermal_chain` with this
model and adds, per loaded flank, the mid-plane flank-normal displacement
(``LoadedFlank.fe_mid_plane_normal_displacement_m``) and, per gear, the wall-clock time of its 3D
solves (``GearResult.fe3d_seconds``, heat over all loop iterations plus thermoelasticity).
:class:`PlaneStrainFE` is the plane model with plane strain instead of plane stress.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from planetherm import fem
from planetherm.errors import InputError
from planetherm.geometry.mesh3d import END_FACES, cyclic_rank, extrude, layer_positions

__all__ = ["Extruded3D", "WidthMeanHeat", "WidthMeanElastic", "PlaneStrainFE", "thermal_chain_3d",
           "MOUNTINGS"]

MOUNTINGS = ("clamped", "radial")
#: largest 3D elasticity problem of the chain solved directly (unknowns): on these gear meshes
#: SuperLU (COLAMD) beat AMG-CG at every size measured (2 shared cores): sector 1.05e4 unknowns
#: 2.4 s against 5.2 s, sector of 10 layers 5.3e4: 24 s against 39 s, whole ring of 2 layers 6.05e4:
#: 1.0 s against 15 s (fem's own 3D default switches to AMG above 5e3, set for thick whole gears);
#: heat likewise: sector 1.6e4 unknowns 2.8 s against 11.6 s, whole ring of 2 layers 1.6e4: 0.23 s
#: against 3.7 s
DIRECT_MAX_DOFS_3D_ELASTIC = 65_000
DIRECT_MAX_DOFS_3D_HEAT = 20_000


def _planar(coefficient):
    """A coefficient of the plane position, evaluated at the (x, y) of 3D points."""
    if callable(coefficient):
        return lambda x: coefficient(np.asarray(x)[:2])
    return coefficient


class _WidthMean:
    """Gauss–Legendre mean over the face width, ``order + 1`` points per layer."""

    def __init__(self, face_width_m, layers, grading, order):
        z = layer_positions(face_width_m, layers, grading)
        g, w = np.polynomial.legendre.leggauss(order + 1)
        dz = np.diff(z)
        self.z = (z[:-1, None] + 0.5 * dz[:, None] * (1 + g[None, :])).ravel()
        self.w = (0.5 * dz[:, None] * w[None, :]).ravel() / face_width_m
        self.mid = 0.5 * face_width_m

    def __call__(self, f, points, mid_plane=False):
        x = np.asarray(points, dtype=float)
        if x.ndim == 2 and x.shape[0] == 3:
            return f(x)
        x = x.reshape(2, -1)
        if mid_plane:
            return f(np.vstack([x, np.full(x.shape[1], self.mid)]))
        n = x.shape[1]
        big = np.vstack([np.tile(x, self.z.size), np.repeat(self.z, n)[None, :]])
        vals = np.asarray(f(big))
        vals = vals.reshape(vals.shape[:-1] + (self.z.size, n))
        return np.tensordot(vals, self.w, axes=([-2], [0]))


@dataclass(frozen=True, eq=False)
class WidthMeanHeat:
    """A 3D heat solution seen from the plane (module notes). ``solution`` is the 3D one."""

    solution: object
    mean: object = field(repr=False)
    face_width_m: float
    seconds: float

    @property
    def order(self):
        return self.solution.order

    @property
    def balance(self):
        """Heat balance per metre of face width (W/m), as the plane model's."""
        b, s = self.face_width_m, self.solution.balance
        scale = lambda d: {k: v / b for k, v in d.items()}  # noqa: E731
        return replace(s, flux_in=scale(s.flux_in), convected_out=scale(s.convected_out),
                       fixed_temperature_out=scale(s.fixed_temperature_out),
                       end_face_sink=s.end_face_sink / b, source=s.source / b, unit="W/m")

    @property
    def max_temperature(self):
        return self.solution.max_temperature

    def temperature(self, points, mid_plane=False):
        """T [K]: width mean at plane points (2, N), the field at 3D points (3, N)."""
        return self.mean(self.solution.temperature, points, mid_plane)

    __call__ = temperature


@dataclass(frozen=True, eq=False)
class WidthMeanElastic:
    """A 3D thermoelastic solution seen from the plane (module notes)."""

    solution: object
    mean: object = field(repr=False)
    seconds: float

    def displacement(self, points, mid_plane=False):
        """(u_x, u_y, u_z) [m]: width mean at plane points, the field at 3D points."""
        return self.mean(self.solution.displacement, points, mid_plane)

    def normal_displacement(self, points, normals, mid_plane=False):
        """Displacement along the plane ``normals`` (2, N) [m]."""
        n = np.asarray(normals, dtype=float).reshape(2, -1)
        n = n / np.linalg.norm(n, axis=0)
        u = self.displacement(points, mid_plane)
        return u[0] * n[0] + u[1] * n[1]

    def radial_displacement(self, points, mid_plane=False):
        """u_r [m] about the gear axis."""
        x = np.asarray(points, dtype=float)
        u = self.displacement(x, mid_plane)
        r = np.hypot(x[0], x[1])
        return (u[0] * x[0] + u[1] * x[1]) / r

    def nodal_stress(self):
        return self.solution.nodal_stress()


class Extruded3D:
    """The chain's FE model in 3D (module notes).

    Parameters
    ----------
    face_width_m : float
        Face width b (m).
    layers : int
        Layers over the face width.
    grading : float
        Layer grading toward the end faces (0 uniform … 1 cosine).
    ring_mounting : {"clamped", "radial"}
        Model of the walls the chain names in ``fixed`` (module notes).
    """

    def __init__(self, face_width_m: float, layers: int = 6, grading: float = 1.0,
                 ring_mounting: str = "clamped"):
        layer_positions(face_width_m, layers, grading)  # validates
        if ring_mounting not in MOUNTINGS:
            raise InputError("ring_mounting", ring_mounting, " or ".join(map(repr, MOUNTINGS)))
        self.face_width_m, self.layers, self.grading = face_width_m, layers, grading
        self.ring_mounting = ring_mounting
        self._meshes = {}      # id(plane mesh) -> (plane mesh, 3D mesh)
        self.elastic = {}      # id(plane mesh) -> last WidthMeanElastic
        self.heat_seconds = {}  # id(plane mesh) -> accumulated heat solve time (s)
        self.teeth = {}         # id(plane mesh) -> teeth of a whole gear (cyclic ranks, see mesh)

    def mesh(self, plane, periodicity=None):
        """The extruded mesh of ``plane`` (built once). A sector (``periodicity``) or a whole gear
        of ``teeth[id(plane)]`` teeth built from the rotated sector gets the cyclic ranks of
        :func:`planetherm.geometry.mesh3d.cyclic_rank` (cut faces split alike; the whole gear is
        the 3D sector rotated); other meshes the node numbers."""
        entry = self._meshes.get(id(plane))
        if entry is None or entry[0] is not plane:
            z = (periodicity.n_sectors if periodicity is not None else self.teeth.get(id(plane)))
            rank = None
            if z is not None:
                try:
                    rank = cyclic_rank(plane, z)
                except RuntimeError:
                    if periodicity is not None:
                        raise
                    rank = None  # a whole gear meshed from its whole outline: not cyclic node for node
            entry = self._meshes[id(plane)] = (plane, extrude(plane, self.face_width_m, self.layers,
                                                              self.grading, rank=rank))
        return entry[1]

    def _mean(self, order):
        return _WidthMean(self.face_width_m, self.layers, self.grading, order)

    def solve_heat(self, mesh2d, conductivity, bcs, end_faces=None, order=1, **kwargs):
        """:func:`planetherm.fem.solve_heat` on the extruded mesh; returns a :class:`WidthMeanHeat`."""
        t0 = time.perf_counter()
        mesh = self.mesh(mesh2d, kwargs.get("periodicity"))
        out = []
        for bc in bcs:
            if isinstance(bc, fem.HeatFlux):
                out.append(fem.HeatFlux(bc.boundary, _planar(bc.q)))
            elif isinstance(bc, fem.Convection):
                out.append(fem.Convection(bc.boundary, _planar(bc.h), _planar(bc.t_inf)))
            else:
                out.append(fem.FixedTemperature(bc.boundary, _planar(bc.value)))
        if end_faces is not None:
            out += [fem.Convection(n, _planar(end_faces.h), _planar(end_faces.t_inf)) for n in END_FACES]
        if order == 1 and mesh.p.shape[1] <= DIRECT_MAX_DOFS_3D_HEAT:
            kwargs.setdefault("solver", "direct")
        sol = fem.solve_heat(mesh, conductivity, out, order=order, **kwargs)
        dt = time.perf_counter() - t0
        self.heat_seconds[id(mesh2d)] = self.heat_seconds.get(id(mesh2d), 0.0) + dt
        return WidthMeanHeat(sol, self._mean(order), self.face_width_m, dt)

    def solve_thermoelastic(self, mesh2d, temperature, material, fixed=(), t_ref=None, **kwargs):
        """:func:`planetherm.fem.solve_thermoelastic` on the extruded mesh (``plane`` keyword
        of the plane model ignored); walls named in ``fixed`` mounted as ``ring_mounting``."""
        kwargs.pop("plane", None)
        t0 = time.perf_counter()
        mesh = self.mesh(mesh2d, kwargs.get("periodicity"))
        if isinstance(temperature, WidthMeanHeat):
            temperature = temperature.solution
        if 3 * mesh.p.shape[1] <= DIRECT_MAX_DOFS_3D_ELASTIC and getattr(temperature, "order", 1) == 1:
            kwargs.setdefault("solver", "direct")
        walls = [self._wall(item) for item in ((fixed,) if isinstance(fixed, (str, fem.FixedDisplacement))
                                               else fixed)]
        sol = fem.solve_thermoelastic(mesh, temperature, material, fixed=walls, t_ref=t_ref, **kwargs)
        view = WidthMeanElastic(sol, self._mean(sol.order), time.perf_counter() - t0)
        self.elastic[id(mesh2d)] = view
        return view


    def _wall(self, item):
        """A plane wall condition as a 3D one: "clamped" adds u_z = 0 (a plane FixedDisplacement
        has u_z = 0 by default); "radial" keeps only the radial component of its (u_x, u_y)
        (u_r = (u_x x + u_y y)/r about the axis) and frees the other two."""
        if isinstance(item, str):
            item = fem.FixedDisplacement(item)
        if self.ring_mounting == "clamped" or not isinstance(item, fem.FixedDisplacement):
            return item
        if item.ux is None or item.uy is None:
            raise InputError("fixed", item, "both in-plane components given for a radial mounting")
        ux, uy = item.ux, item.uy

        def u_r(x):
            x = np.asarray(x, dtype=float)
            ax = ux(x) if callable(ux) else np.full(x.shape[1], float(ux))
            ay = uy(x) if callable(uy) else np.full(x.shape[1], float(uy))
            return (ax * x[0] + ay * x[1]) / np.hypot(x[0], x[1])
        return fem.RadialSupport(item.boundary, u_r=u_r)


class PlaneStrainFE:
    """The plane FE model with plane strain (the chain asks for plane stress)."""

    solve_heat = staticmethod(fem.solve_heat)

    @staticmethod
    def solve_thermoelastic(mesh, temperature, material, fixed=(), plane="stress", **kwargs):
        return fem.solve_thermoelastic(mesh, temperature, material, fixed=fixed, plane="strain", **kwargs)


def thermal_chain_3d(case, op, meshes: dict, settings, fields=None):
    """The thermal chain with :class:`Extruded3D` (``settings.layers``, ``settings.ring_mounting``)
    on the plane ``meshes``: the plane chain's :class:`~planetherm.validation.chain_result.ChainResult`
    with, per gear, the 3D solve time and node count and, per loaded flank, the mid-plane
    flank-normal displacement (module notes). ``fields`` as in the plane chain; it receives the
    3D solutions (:mod:`planetherm.validation.fields` writes them as 3D fields)."""
    import dataclasses

    from planetherm.validation.thermal_chain import flank_samples, thermal_chain

    model = Extruded3D(case.gearset.face_width_m, settings.layers, ring_mounting=settings.ring_mounting)
    model.teeth = {id(mesh): case.gearset.teeth(g) for g, mesh in meshes.items()}
    res = thermal_chain(case, op, meshes, settings, fe=model, fields=fields)
    gears = {}
    for g, mesh in meshes.items():
        view = model.elastic[id(mesh)]
        gr = res.gears[g]
        loaded = {}
        for name, flank in gr.loaded_flanks.items():
            pts, normals, r = flank_samples(mesh, name)
            keep = np.isin(r, flank.radius_m)
            loaded[name] = dataclasses.replace(flank, fe_mid_plane_normal_displacement_m=view.normal_displacement(
                pts[:, keep], normals[:, keep], mid_plane=True))
        gears[g] = dataclasses.replace(gr, loaded_flanks=loaded, fe3d_nodes=int(model.mesh(mesh).p.shape[1]),
                                       fe3d_seconds=model.heat_seconds[id(mesh)] + view.seconds)
    return dataclasses.replace(res, gears=gears)
