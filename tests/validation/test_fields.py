"""validation/fields.py: the exported nodal fields and their rotation round a sector model.

References from outside the code: the inputs themselves (what must be copied where) and the
tensor transformation σ' = R σ Rᵀ, u' = R u done here with numpy matrix products.
"""
from types import SimpleNamespace

import numpy as np
import pytest

from planetherm.validation import fields


def _solutions(n=4, seed=3):
    rng = np.random.default_rng(seed)
    u = rng.normal(size=(2, n)) * 1e-5
    stress = {k: rng.normal(size=n) * 1e8 for k in ("sxx", "syy", "sxy", "szz", "von_mises")}
    heat = SimpleNamespace(nodal_temperature=350.0 + rng.random(n))
    elastic = SimpleNamespace(t_ref=293.15, nodal_displacement=u, nodal_stress=lambda: stress)
    return heat, elastic, u, stress


def test_field_arrays_copy_the_solution_components():
    heat, elastic, u, stress = _solutions()
    f = fields.field_arrays(heat, elastic)
    np.testing.assert_allclose(f["displacement_m"], np.column_stack([u[0], u[1], 0 * u[0]]), rtol=1e-6)
    np.testing.assert_allclose(f["temperature_rise_K"], heat.nodal_temperature - 293.15, rtol=1e-6)
    for short, name in (("sxx", "stress_xx_Pa"), ("syy", "stress_yy_Pa"), ("sxy", "stress_xy_Pa")):
        np.testing.assert_allclose(f[name], stress[short], rtol=1e-6)   # float32: 6e-8 relative


def test_sector_copies_turn_vectors_and_the_stress_tensor():
    heat, elastic, u, stress = _solutions()
    data = fields.field_arrays(heat, elastic)
    p = np.array([[0.02, 0.001], [0.021, 0.0], [0.02, -0.001], [0.022, 0.0005]])
    n = 5
    tri = np.array([[0, 1, 2], [1, 2, 3]])
    pts, tris, out = fields._whole_gear(p, tri, data, n)
    m = len(p)
    # copy k's triangles join copy k's nodes: the sector's triangles turned by 2πk/n
    assert tris.shape == (n * len(tri), 3) and tris.dtype.kind == "i"
    for k in range(n):
        a = 2 * np.pi * k / n
        r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        np.testing.assert_allclose(pts[tris[k * len(tri):(k + 1) * len(tri)]], p[tri] @ r.T, rtol=1e-12)
    for k in range(n):
        a = 2 * np.pi * k / n
        r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        sl = slice(k * m, (k + 1) * m)
        np.testing.assert_allclose(pts[sl], p @ r.T, rtol=1e-12)
        for i in range(m):
            sig = np.array([[data["stress_xx_Pa"][i], data["stress_xy_Pa"][i]],
                            [data["stress_xy_Pa"][i], data["stress_yy_Pa"][i]]], dtype=float)
            rot = r @ sig @ r.T
            got = [out["stress_xx_Pa"][sl][i], out["stress_xy_Pa"][sl][i], out["stress_yy_Pa"][sl][i]]
            # float32 storage: 1.2e-7 of the largest component
            np.testing.assert_allclose(got, [rot[0, 0], rot[0, 1], rot[1, 1]], atol=3e-7 * np.abs(sig).max())
            uv = r @ data["displacement_m"][i, :2].astype(float)
            np.testing.assert_allclose(out["displacement_m"][sl][i, :2], uv, atol=3e-7 * np.abs(uv).max())
        np.testing.assert_array_equal(out["von_mises_stress_Pa"][sl], data["von_mises_stress_Pa"])


def test_mid_plane_of_an_extruded_mesh_is_the_plane_mesh():
    """mid_plane of a field on tetrahedra (the 3D model's extruded mesh, 4 layers: z = 0, b/4,
    b/2, 3b/4, b) is the node layer z = b/2 with the triangles of the plane mesh it was extruded
    from: as many triangles, all counter-clockwise (positive signed area), together the square's
    (0.04 m)², and that
    layer's nodal values."""
    from planetherm.fem.simple_meshes import unit_square_mesh
    from planetherm.geometry.mesh3d import extrude

    plane = unit_square_mesh(2, size=0.04)
    solid = extrude(plane, 0.02, 4, grading=0.0)
    pts, tets = solid.p.T, solid.t.T
    data = {"temperature_K": 300.0 + 1e3 * pts[:, 2]}
    p2, tri, d2 = fields.mid_plane({"sun": (pts, tets, data)})["sun"]
    assert np.allclose(p2[:, 2], 0.01)
    assert len(tri) == plane.t.shape[1]
    x, y = p2[tri, 0], p2[tri, 1]
    # signed areas: every triangle counter-clockwise seen from +z, as the plane mesh's
    area = 0.5 * ((x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0]))
    assert np.sum(area) == pytest.approx(0.04 ** 2, rel=1e-12) and np.all(area > 0)
    np.testing.assert_allclose(d2["temperature_K"], 310.0, rtol=1e-12)


def test_points_of_interest_are_the_reference_and_each_sweep_top():
    """fields.points_of_interest: the speed-sweep point nearest the case's torque-sweep speed at
    the speed sweep's torque, the last (highest) speed and the last (highest) torque."""
    from types import SimpleNamespace

    sweeps = SimpleNamespace(torque_speed_rad_per_s=520.0, speed_torque_n_m=100.0)
    case = SimpleNamespace(sweeps=sweeps)
    speed = SimpleNamespace(x=np.array([100.0, 510.0, 1000.0, 2000.0]))
    torque = SimpleNamespace(x=np.array([100.0, 200.0, 360.0]))
    pts = fields.points_of_interest(case, speed, torque)
    got = {k: (v.sun_speed_rad_per_s, v.sun_torque_n_m) for k, v in pts.items()}
    assert got == {"reference": (510.0, 100.0), "highest speed": (2000.0, 100.0),
                   "highest torque": (520.0, 360.0)}


def test_mid_plane_does_not_depend_on_the_node_order_of_the_tetrahedra():
    """The same extruded mesh with the four nodes of every tetrahedron in a random order (still the
    same tetrahedra): the mid-plane slice must have the same triangles."""
    from planetherm.fem.simple_meshes import unit_square_mesh
    from planetherm.geometry.mesh3d import extrude

    solid = extrude(unit_square_mesh(2, size=0.04), 0.02, 4, grading=0.0)
    pts, tets = solid.p.T, solid.t.T
    rng = np.random.default_rng(2)
    shuffled = np.take_along_axis(tets, np.argsort(rng.random(tets.shape), axis=1), axis=1)
    data = {"temperature_K": 300.0 + 0 * pts[:, 0]}
    a = fields.mid_plane({"g": (pts, tets, data)})["g"][1]
    b = fields.mid_plane({"g": (pts, shuffled, data)})["g"][1]
    assert len(a) == len(b) > 0
    np.testing.assert_array_equal(np.unique(np.sort(a, axis=1), axis=0), np.unique(np.sort(b, axis=1), axis=0))


def test_3d_sector_copies_turn_the_whole_stress_tensor_and_keep_z():
    """3D copies: the tetrahedron's points and the displacement turn about z (u_z unchanged), the
    full stress tensor turns as σ' = R σ Rᵀ with R the 3 × 3 rotation about z (so σ_zz, and
    (σ_xz, σ_yz) turning as a vector), by hand here with an arbitrary tensor; T is a scalar."""
    rng = np.random.default_rng(3)
    p = np.array([[0.02, 0.001, 0.0], [0.021, 0.0, 0.0], [0.02, -0.001, 0.005], [0.022, 0.0005, 0.01]])
    tet = np.array([[0, 1, 2, 3]])
    names = ("xx", "yy", "zz", "xy", "xz", "yz")
    data = {"displacement_m": rng.normal(size=(4, 3)).astype(np.float32) * 1e-5,
            "temperature_K": np.array([350.0, 351.0, 352.0, 353.0], dtype=np.float32)}
    data.update({f"stress_{q}_Pa": rng.normal(size=4).astype(np.float32) * 1e7 for q in names})
    n = 4
    pts, cells, out = fields._whole_gear(p, tet, data, n)
    assert cells.shape == (n, 4)
    for k in range(n):
        a = 2 * np.pi * k / n
        r = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
        sl = slice(4 * k, 4 * k + 4)
        np.testing.assert_allclose(pts[sl], p @ r.T, rtol=0, atol=1e-15)
        u = data["displacement_m"].astype(float)
        np.testing.assert_allclose(out["displacement_m"][sl], u @ r.T, rtol=0, atol=3e-7 * np.abs(u).max())
        np.testing.assert_array_equal(out["temperature_K"][sl], data["temperature_K"])
        for i in range(4):
            s = {q: float(data[f"stress_{q}_Pa"][i]) for q in names}
            sig = np.array([[s["xx"], s["xy"], s["xz"]], [s["xy"], s["yy"], s["yz"]], [s["xz"], s["yz"], s["zz"]]])
            rot = r @ sig @ r.T
            got = [out[f"stress_{q}_Pa"][sl][i] for q in names]
            want = [rot[0, 0], rot[1, 1], rot[2, 2], rot[0, 1], rot[0, 2], rot[1, 2]]
            np.testing.assert_allclose(got, want, rtol=0, atol=3e-7 * np.abs(sig).max())
