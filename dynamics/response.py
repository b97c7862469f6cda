"""A forced system (equations + forcing period + switching instants) and its steady response.

:class:`ForcedSystem` is what the analyses take: any ODE with a forcing period. The planetary
model provides one through :func:`planetary_system`; generic ODEs build one directly.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .analysis import classify_motion, impact_state, spectrum
from .lyapunov import periodic_run
from .model import (mesh_quantities, pack_parameters, planetary_jacobian, planetary_rhs,
                    planetary_switching, planetary_tangent, state_labels, static_state,
                    switch_phases)
from .parameters import PlanetaryParameters

__all__ = ["ForcedSystem", "planetary_system", "steady_response", "SteadyResponse"]


@dataclass(frozen=True)
class ForcedSystem:
    """ODE ``y' = rhs(t, y, p)`` forced with ``period``; vector field switches at
    ``(n + switch_phases[k]) · period``. ``y0`` default initial state, ``labels`` state names,
    ``params`` the source parameter set (or None)."""

    rhs: object
    jac: object
    p: np.ndarray
    period: float
    switch_phases: np.ndarray
    y0: np.ndarray
    labels: tuple = ()
    params: object = None
    #: optional fused ``[f, J v]`` right-hand side of the doubled state (see
    #: :func:`~planetherm.dynamics.lyapunov.periodic_run`); used by the variational LLE
    variational_rhs: object = None
    #: optional switching functions ``g(t, y, p, out)`` of the kinks of the vector field in the
    #: state, ``n_events`` of them (see :func:`~planetherm.dynamics.integrator.integrate`): they
    #: only steer the step size
    events: object = None
    n_events: int = 0


def planetary_system(params: PlanetaryParameters) -> ForcedSystem:
    """The dimensionless planetary model of :mod:`planetherm.dynamics.model` as a forced system
    (period = mesh period 2π/Ω, initial state = static equilibrium; the backlash boundaries
    as switching functions, 4 per planet)."""
    p = pack_parameters(params)
    return ForcedSystem(planetary_rhs, planetary_jacobian, p, params.mesh_period,
                        switch_phases(params), static_state(params, p),
                        state_labels(params.n_planets), params, planetary_tangent,
                        planetary_switching, 4 * params.n_planets)


@dataclass
class SteadyResponse:
    """Steady response over the recorded periods: Poincaré ``strobe`` points (K, n), ``dense``
    samples (K·m, n) at ``t_dense``, ``lle`` (per unit of dimensionless time and ``lle_per_period``),
    ``motion`` (:class:`~planetherm.dynamics.analysis.MotionClass`), ``impacts`` per mesh
    (planetary systems: dict mesh → list of ImpactState per planet), ``y_final``, counters
    (f-evaluations, accepted and rejected steps over all periods)."""

    strobe: np.ndarray
    t_strobe: np.ndarray
    dense: np.ndarray
    t_dense: np.ndarray
    lle: float
    lle_per_period: float
    motion: object
    impacts: dict = field(default_factory=dict)
    y_final: np.ndarray = None
    nfev: int = 0
    status: int = 0
    naccepted: int = 0
    nrejected: int = 0

    def spectrum(self, component=0):
        return spectrum(self.t_dense, self.dense[:, component])


def steady_response(system: ForcedSystem, *, n_transient=500, n_record=200, y0=None,
                    lyapunov="auto", n_dense=32, rtol=1e-6, atol=1e-9, n_max=64, tol=1e-4,
                    n_align=None, method="rk45") -> SteadyResponse:
    """Transient of ``n_transient`` forcing periods, then ``n_record`` recorded periods with
    stroboscopic points, ``n_dense`` samples per period, the LLE (``lyapunov``: "auto",
    "variational", "benettin" or None; the tangent vector is aligned over the last ``n_align``
    transient periods, default min(100, n_transient//2)) and the motion class. ``method``: the
    integrator (``"rk45"`` or ``"dop853"``, see :func:`~planetherm.dynamics.integrator.integrate`);
    the system's ``events`` steer its steps."""
    if lyapunov == "auto":
        lyapunov = "variational" if system.jac is not None else "benettin"
    n_align = min(100, n_transient // 2) if n_align is None else n_align
    y = system.y0 if y0 is None else y0
    run = periodic_run(system.rhs, y, system.p, system.period, n_transient + n_record,
                       n_skip=n_transient, n_plain=n_transient - n_align, lyapunov=lyapunov,
                       jac=system.jac if lyapunov == "variational" else None, n_dense=n_dense,
                       variational_rhs=(system.variational_rhs if lyapunov == "variational"
                                        else None),
                       rtol=rtol, atol=atol, switch_period=system.period,
                       switch_phases=system.switch_phases, events=system.events,
                       n_events=system.n_events, method=method)
    lle_pp = run.lle * system.period
    motion = classify_motion(run.strobe, None if lyapunov is None else run.lle, n_max=n_max,
                             tol=tol, period=system.period)
    impacts = {}
    if isinstance(system.params, PlanetaryParameters) and n_dense > 0:
        impacts = planetary_impacts(system, run.t_dense, run.dense)
    return SteadyResponse(run.strobe, run.t_strobe, run.dense, run.t_dense, run.lle, lle_pp,
                          motion, impacts, run.y_final, run.nfev, run.status, run.naccepted,
                          run.nrejected)


TANGENTIAL_BAND = 0.02  # grazing band of the impact states, in units of the characteristic length b_c


def planetary_impacts(system, t, Y):
    """Impact state of every mesh (dict mesh name → list over planets) from dense samples."""
    params = system.params
    mq = mesh_quantities(system.p, t, Y)
    out = {}
    bc = params.reference_length
    for j, name in enumerate(("sun_planet", "planet_ring")):
        mesh = getattr(params, name)
        b = mesh.backlash_per_planet(params.n_planets) / bc
        # grazing band: 2 % of the characteristic length b_c (deflections are in units of b_c)
        out[name] = [impact_state(mq.deflection_all[j][:, i], b[i], TANGENTIAL_BAND)
                     for i in range(params.n_planets)]
    return out
