"""Canonical small systems for the dynamics tests (Lorenz, forced Duffing, planetary sets)."""
import dataclasses

import numpy as np

from planetherm.dynamics import MeshStiffness, ode_function, ode_jacobian, reference_parameters

LORENZ_P = np.array([10.0, 28.0, 8.0 / 3.0])
#: Sprott (2003), Chaos and Time-Series Analysis, Table A.1: λ₁ = 0.9056 for σ=10, ρ=28, β=8/3
LORENZ_LLE = 0.9056


@ode_function
def lorenz(t, y, p, d):
    d[0] = p[0] * (y[1] - y[0])
    d[1] = y[0] * (p[1] - y[2]) - y[1]
    d[2] = y[0] * y[1] - p[2] * y[2]


@ode_jacobian
def lorenz_jac(t, y, p, J):
    J[0, 0] = -p[0]
    J[0, 1] = p[0]
    J[0, 2] = 0.0
    J[1, 0] = p[1] - y[2]
    J[1, 1] = -1.0
    J[1, 2] = -y[0]
    J[2, 0] = y[1]
    J[2, 1] = y[0]
    J[2, 2] = -p[2]


@ode_function
def duffing(t, y, p, d):
    """x'' + δ x' − x + x³ = γ cos ω t ; p = (δ, γ, ω)."""
    d[0] = y[1]
    d[1] = -p[0] * y[1] + y[0] - y[0] ** 3 + p[1] * np.cos(p[2] * t)


@ode_function
def hardening_duffing(t, y, p, d):
    """x'' + 2ζx' + x + βx³ = F cos ωt; p = (ζ, β, F, ω) (the hysteresis test)."""
    d[0] = y[1]
    d[1] = -2.0 * p[0] * y[1] - y[0] - p[1] * y[0] ** 3 + p[2] * np.cos(p[3] * t)


@ode_jacobian
def duffing_jac(t, y, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = 1.0 - 3.0 * y[0] ** 2
    J[1, 1] = -p[0]


@ode_function
def switched_oscillator(t, y, p, d):
    """x'' + 2ζ x' + k(t) x = 0, k = 1 on the first 30 % of each period p[0], else 2."""
    ph = t / p[0] - np.floor(t / p[0])
    k = 1.0 if ph < 0.3 else 2.0
    d[0] = y[1]
    d[1] = -k * y[0] - 0.02 * y[1]


def rattling_parameters(**kw):
    """Reference set at light load with a transmission error: contact loss near resonance."""
    p = reference_parameters(sun_torque_n_m=kw.pop("sun_torque_n_m", 20.0), **kw)
    sp = dataclasses.replace(p.sun_planet, transmission_error_cos_m=(4e-6,),
                             transmission_error_sin_m=(0.0,))
    return dataclasses.replace(p, sun_planet=sp)


def linear_parameters(n_planets=3, damping_ratio=0.05, te_m=1e-6):
    """Constant stiffness, no backlash, no friction, a first-harmonic TE on the sun–planet
    meshes: the linear limit."""
    p = reference_parameters(n_planets=n_planets, half_backlash_m=0.0,
                             damping_ratio=damping_ratio, friction_coefficient=0.0,
                             sun_planet_stiffness=MeshStiffness.constant(6.0e8),
                             planet_ring_stiffness=MeshStiffness.constant(7.0e8))
    sp = dataclasses.replace(p.sun_planet, transmission_error_cos_m=(te_m,),
                             transmission_error_sin_m=(0.0,))
    return dataclasses.replace(p, sun_planet=sp, reference_length_m=1e-6)
