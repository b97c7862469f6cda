"""Reference forced oscillators with known answers, for verifying the periodic-orbit tools.

The forced Duffing oscillator (Duffing 1918; Nayfeh & Mook, *Nonlinear Oscillations*, 1979, §4.1)

    x'' + 2ζ x' + α x + γ x³ = F cos Ω t,

as a :class:`~planetherm.dynamics.response.ForcedSystem` (state ``[x, x']``, period 2π/Ω,
no switching instants) with its exact Jacobian. α = 1, γ > 0 is the hardening single-well
oscillator (folds of the frequency response, harmonic balance); α = −1, γ = 1 is the twin-well
oscillator (Guckenheimer & Holmes 1983, §2.2), whose period-doubling route to chaos under growing
F is the classic test of period-doubling detection. γ = 0 is the linear oscillator.

Parameter vector ``p = [ζ, α, γ, F, Ω]`` (all dimensionless).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .integrator import ode_function, ode_jacobian
from .response import ForcedSystem

__all__ = ["duffing_rhs", "duffing_jacobian", "DuffingFactory", "duffing_system"]


@ode_function
def duffing_rhs(t, y, p, d):
    d[0] = y[1]
    d[1] = (p[3] * np.cos(p[4] * t) - 2.0 * p[0] * y[1] - p[1] * y[0]
            - p[2] * y[0] * y[0] * y[0])


@ode_jacobian
def duffing_jacobian(t, y, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -p[1] - 3.0 * p[2] * y[0] * y[0]
    J[1, 1] = -2.0 * p[0]


_NAMES = ("zeta", "alpha", "gamma", "force", "omega")


def duffing_system(zeta=0.05, alpha=1.0, gamma=0.0, force=0.1, omega=1.0, y0=(0.0, 0.0)):
    """The forced Duffing oscillator as a :class:`ForcedSystem` (module docstring)."""
    if not omega > 0:
        from planetherm.errors import InputError
        raise InputError("omega", omega, "> 0 (forcing frequency)")
    p = np.array([zeta, alpha, gamma, force, omega], float)
    return ForcedSystem(duffing_rhs, duffing_jacobian, p, 2.0 * np.pi / omega, np.zeros(0),
                        np.asarray(y0, float), ("x", "x'"))


@dataclass(frozen=True)
class DuffingFactory:
    """Picklable value → Duffing :class:`ForcedSystem` with ``parameter`` (one of zeta, alpha,
    gamma, force, omega) set to the value and the other coefficients fixed."""

    parameter: str = "omega"
    zeta: float = 0.05
    alpha: float = 1.0
    gamma: float = 0.0
    force: float = 0.1
    omega: float = 1.0

    def __post_init__(self):
        if self.parameter not in _NAMES:
            from planetherm.errors import InputError
            raise InputError("parameter", self.parameter, "one of " + ", ".join(_NAMES))

    @property
    def name(self):
        return self.parameter

    def __call__(self, value) -> ForcedSystem:
        kw = {k: getattr(self, k) for k in _NAMES}
        kw[self.parameter] = float(value)
        return duffing_system(**kw)
