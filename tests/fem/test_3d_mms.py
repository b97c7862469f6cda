"""Manufactured solutions for the 3D heat and thermoelastic models on the unit cube
(an extruded unit square, uniform layers), with observed orders.

Reference: a priori orders of Lagrange P_p elements, p+1 in L2 and p in the H1 seminorm
(Brenner & Scott, *The Mathematical Theory of Finite Element Methods*, 3rd ed., Thm 5.4.8 and
§0.8 (Aubin–Nitsche)); model.md §10.

Heat: T_ex = 300 + 50 sin(pi x) cos(pi y / 2) cos(pi z / 3) + 20 x y z, Robin + flux data on all
six faces (the end faces are real boundaries) and the source s = -k lap T_ex.
Thermoelasticity: u_ex = U0 (cos x sin(y + z), e^-x y z + x, sin(x y z) + y²) prescribed on all
six faces, T = T0 + 80 x y + 30 sin(pi z), E(T), alpha(T) at the quadrature points;
f = -div sigma(u_ex, T) by 4th-order central differences of the analytic stress (truncation
~1e-12 relative, far below the FE errors).
"""
from dataclasses import dataclass

import numpy as np
import pytest

from planetherm.fem import Convection, FixedDisplacement, HeatFlux, solve_heat, solve_thermoelastic
from planetherm.fem.norms import error_norms, observed_orders
from planetherm.fem.simple_meshes import unit_square_mesh
from planetherm.fem.thermoelastic import lame_parameters
from planetherm.geometry.mesh3d import extrude


def cube(n):
    """Unit cube, 2^n cells per side (uniform layers)."""
    return extrude(unit_square_mesh(n), 1.0, 2 ** n, grading=0.0)


# ---- heat ------------------------------------------------------------------
K, T_INF = 2.0, 290.0
h = lambda x: 10.0 * (1.0 + x[0] + x[2])  # noqa: E731


def t_exact(x):
    return (300 + 50 * np.sin(np.pi * x[0]) * np.cos(np.pi * x[1] / 2) * np.cos(np.pi * x[2] / 3)
            + 20 * x[0] * x[1] * x[2])


def t_grad(x):
    s, c, p = np.sin, np.cos, np.pi
    return np.array([
        50 * p * c(p * x[0]) * c(p * x[1] / 2) * c(p * x[2] / 3) + 20 * x[1] * x[2],
        -25 * p * s(p * x[0]) * s(p * x[1] / 2) * c(p * x[2] / 3) + 20 * x[0] * x[2],
        -50 * p / 3 * s(p * x[0]) * c(p * x[1] / 2) * s(p * x[2] / 3) + 20 * x[0] * x[1]])


def t_source(x):
    lap = -50 * np.pi ** 2 * (1 + 0.25 + 1 / 9) * (
        np.sin(np.pi * x[0]) * np.cos(np.pi * x[1] / 2) * np.cos(np.pi * x[2] / 3))
    return -K * lap


FACES = {"left": (-1, 0, 0), "right": (1, 0, 0), "bottom": (0, -1, 0), "top": (0, 1, 0),
         "end_face_0": (0, 0, -1), "end_face_1": (0, 0, 1)}


def heat_bcs():
    out = []
    for name, n in FACES.items():
        q = (lambda n: lambda x: K * np.tensordot(n, t_grad(x), 1) + h(x) * (t_exact(x) - T_INF))(n)
        out += [Convection(name, h, T_INF), HeatFlux(name, q)]
    return out


@pytest.mark.parametrize("order, refs, l2_rate, h1_rate", [(1, [1, 2, 3, 4], 2.0, 1.0),
                                                          (2, [1, 2, 3], 3.0, 2.0)])
def test_heat_3d_mms_orders(order, refs, l2_rate, h1_rate):
    l2, h1 = [], []
    for n in refs:
        sol = solve_heat(cube(n), K, heat_bcs(), source=t_source, order=order)
        assert sol.balance.relative_imbalance <= 1e-9, sol.balance.summary()
        assert set(sol.balance.convected_out) >= {"end_face_0", "end_face_1"}
        e0, e1 = error_norms(sol.basis, sol.dofs, t_exact, t_grad)
        l2.append(e0)
        h1.append(e1)
    hs = 2.0 ** -np.array(refs, dtype=float)
    p_l2, p_h1 = observed_orders(hs, l2), observed_orders(hs, h1)
    assert abs(p_l2[-1] - l2_rate) < 0.15 and np.all(p_l2 > l2_rate - 0.5), (l2, p_l2)
    assert abs(p_h1[-1] - h1_rate) < 0.15 and np.all(p_h1 > h1_rate - 0.5), (h1, p_h1)


# ---- thermoelasticity --------------------------------------------------------
U0, T0 = 1e-4, 293.15


@dataclass(frozen=True)
class SteelET:
    """Material protocol with youngs_modulus_at (like planetherm.case.Material)."""
    youngs_modulus_pa: float = 207e9
    poisson_ratio: float = 0.3
    reference_temperature_k: float = T0

    def youngs_modulus_at(self, t):
        return self.youngs_modulus_pa * (1 - 3e-4 * (t - T0))

    def thermal_expansion_per_k(self, t):
        return 11.5e-6 * (1 + 1e-3 * (t - T0))


MAT = SteelET()
temperature = lambda x: T0 + 80 * x[0] * x[1] + 30 * np.sin(np.pi * x[2])  # noqa: E731


def u_exact(x):
    X, Y, Z = x
    return U0 * np.array([np.cos(X) * np.sin(Y + Z), np.exp(-X) * Y * Z + X, np.sin(X * Y * Z) + Y ** 2])


def u_grad(x):
    X, Y, Z = x
    c = np.cos(X * Y * Z)
    return U0 * np.array([
        [-np.sin(X) * np.sin(Y + Z), np.cos(X) * np.cos(Y + Z), np.cos(X) * np.cos(Y + Z)],
        [1 - np.exp(-X) * Y * Z, np.exp(-X) * Z, np.exp(-X) * Y],
        [c * Y * Z, c * X * Z + 2 * Y, c * X * Y]])


def exact_walls():
    """u = u_ex prescribed on all six faces (three callables per face)."""
    comp = lambda i: lambda x: u_exact(x)[i]  # noqa: E731
    return [FixedDisplacement(name, comp(0), comp(1), comp(2)) for name in FACES]


def sigma(x):
    g = u_grad(x)
    T = temperature(x)
    lam, mu, beta = lame_parameters(MAT.youngs_modulus_at(T), MAT.poisson_ratio,
                                    MAT.thermal_expansion_per_k(T), "strain")  # 3D coefficients
    eps = 0.5 * (g + np.swapaxes(g, 0, 1))
    tr = eps[0, 0] + eps[1, 1] + eps[2, 2]
    eye = np.eye(3).reshape((3, 3) + (1,) * (x.ndim - 1))
    return (lam * tr - beta * (T - T0)) * eye + 2 * mu * eps


def body_force(x, step=1e-3):
    out = np.zeros_like(x)
    for j in range(3):
        e = np.zeros((3,) + (1,) * (x.ndim - 1))
        e[j] = step
        d = (-sigma(x + 2 * e) + 8 * sigma(x + e) - 8 * sigma(x - e) + sigma(x - 2 * e)) / (12 * step)
        out -= d[:, j]
    return out


@pytest.mark.parametrize("order, refs, l2_rate, h1_rate", [(1, [1, 2, 3, 4], 2.0, 1.0),
                                                          (2, [1, 2, 3], 3.0, 2.0)])
def test_thermoelastic_3d_mms_orders(order, refs, l2_rate, h1_rate):
    l2, h1 = [], []
    for n in refs:
        sol = solve_thermoelastic(cube(n), temperature, MAT, fixed=exact_walls(), order=order,
                                  body_force=body_force)
        assert sol.rigid_body == "fixed"
        e0, e1 = error_norms(sol.basis, sol.dofs, u_exact, u_grad)
        l2.append(e0)
        h1.append(e1)
    hs = 2.0 ** -np.array(refs, dtype=float)
    p_l2, p_h1 = observed_orders(hs, l2), observed_orders(hs, h1)
    assert abs(p_l2[-1] - l2_rate) < 0.15 and np.all(p_l2 > l2_rate - 0.5), (l2, p_l2)
    assert abs(p_h1[-1] - h1_rate) < 0.15 and np.all(p_h1 > h1_rate - 0.5), (h1, p_h1)
