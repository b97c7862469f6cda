"""Limits of the 3D models: thin disc → plane stress, axially held body → plane strain,
small end-face Biot number → the 2.5D heat model (the plane model with the end-face sink).

Tolerances derived here:

* Thin free disc, T = T0 + Θ r²/R² (independent of z). Plane stress is the thickness mean of
  the 3D field (generalised plane stress, Timoshenko & Goodier §98); the first correction
  follows from sigma_rz = 0 with u_z = eps_z (z - b/2): d u_r/dz = -(z - b/2) d eps_z/dr, and for
  a free annulus d eps_z/dr = alpha (1 + nu) dT/dr (sigma_r + sigma_theta = alpha E (mean - T),
  ibid. §149), so at the mid-plane u_r - u_r,ps = (b²/24) alpha (1 + nu) dT/dr + O(b⁴). The
  test asserts the difference equals that prediction to 15 % (the rest: O(b⁴), discretisation)
  and falls as b² (observed order in b within 0.3 of 2).
* Body with both end faces held axially (u_z = 0) and T independent of z: u_z ≡ 0 and
  u_x, u_y independent of z satisfy every 3D equation and boundary condition, so plane strain is
  exact; the 3D–plane-strain difference is discretisation only and must fall at the P2 rate
  (≥ 1.8 in the nodal max norm, polygonal boundary).
* Heat, end-face Biot number Bi = h b / (2 k): across the width the temperature is parabolic,
  T̄ - T_face = (Bi/3)(T_face - T_f), so the plane fin sink 2 h (T̄ - T_f)/b overstates the
  end-face loss by the factor 1 + Bi/3; the rise then differs by at most (Bi/3)·(share of the
  heat leaving by the end faces) to first order. Asserted: between half and (1 + Bi) times
  that estimate, at Bi = 0.01 and 0.04.
"""
import numpy as np

from planetherm.fem import (Convection, EndFaces, FixedDisplacement, HeatFlux, solve_heat,
                            solve_thermoelastic)
from planetherm.fem.simple_meshes import annulus_mesh
from planetherm.geometry.mesh3d import extrude

T0, R, THETA = 293.15, 0.05, 60.0
temperature = lambda x: T0 + THETA * (x[0] ** 2 + x[1] ** 2) / R ** 2  # noqa: E731


def test_thin_disc_approaches_plane_stress(steel):
    plane = annulus_mesh(0.01, R, 6)
    ps = solve_thermoelastic(plane, temperature, steel, plane="stress", order=2)
    a, nu = steel.thermal_expansion_per_k, steel.poisson_ratio
    diffs = []
    for b in (0.01, 0.005):
        sol = solve_thermoelastic(extrude(plane, b, 2, grading=0.0), temperature, steel, order=2)
        assert sol.rigid_body == "mean-motion free"
        x = sol.mesh.p[:, np.isclose(sol.mesh.p[2], b / 2)]
        r = np.hypot(x[0], x[1])
        d = sol.radial_displacement(x) - ps.radial_displacement(x[:2])
        predicted = b ** 2 / 24 * a * (1 + nu) * 2 * THETA * r / R ** 2
        assert np.max(np.abs(d - predicted)) < 0.15 * np.max(predicted), (b, d, predicted)
        diffs.append(np.max(np.abs(d)))
    assert abs(np.log2(diffs[0] / diffs[1]) - 2.0) < 0.3, diffs


def test_axially_held_body_is_plane_strain(steel):
    held = [FixedDisplacement(n, ux=None, uy=None, uz=0.0) for n in ("end_face_0", "end_face_1")]
    errors = []
    for n in (3, 6):
        plane = annulus_mesh(0.01, R, n)
        pe = solve_thermoelastic(plane, temperature, steel, plane="strain", order=2)
        sol = solve_thermoelastic(extrude(plane, 2 * R, 2, grading=0.0), temperature, steel,
                                  fixed=held, order=2)
        assert sol.rigid_body == "3 rigid modes free"  # x, y translation, rotation about z
        x = sol.mesh.p
        u2 = pe.displacement(x[:2])
        u3 = sol.displacement(x)
        errors.append(max(np.max(np.abs(u3[:2] - u2)), np.max(np.abs(u3[2]))) / np.max(np.abs(u2)))
    assert errors[1] < 5e-3, errors  # 0.27 % at n = 6
    assert np.log2(errors[0] / errors[1]) > 1.8, errors


def test_small_biot_heat_equals_plane_model():
    k, b, t_f = 46.0, 0.03, 330.0
    plane = annulus_mesh(0.02, 0.06, 6)
    mesh = extrude(plane, b, 6)
    z, w = np.polynomial.legendre.leggauss(6)
    pts = plane.p[:, ::5]
    for bi in (0.01, 0.04):
        h_face = 2 * k * bi / b
        bcs = [HeatFlux("inner", 2e4), Convection("outer", 200.0, t_f)]
        flat = solve_heat(plane, k, bcs, end_faces=EndFaces(b, h_face, t_f), order=2)
        solid = solve_heat(mesh, k, bcs, end_faces=EndFaces(b, h_face, t_f), order=2)
        assert solid.balance.relative_imbalance <= 1e-9, solid.balance.summary()
        ends = solid.balance.convected_out
        share = (ends["end_face_0"] + ends["end_face_1"]) / solid.balance.heat_in
        mean = sum(wi / 2 * solid.temperature(np.vstack([pts, np.full(pts.shape[1], b / 2 * (1 + zi))]))
                   for zi, wi in zip(z, w))
        t2 = flat.temperature(pts)
        rel = np.max(np.abs(mean - t2)) / np.max(t2 - t_f)
        estimate = bi / 3 * share
        assert 0.5 * estimate < rel < (1 + bi) * estimate, (bi, rel, estimate)
