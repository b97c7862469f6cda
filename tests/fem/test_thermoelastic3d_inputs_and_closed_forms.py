"""fem/thermoelastic3d.py: free expansion with axially held end faces, displacement along a
normal, von Mises, and the input errors (temperature, supports, arguments).

Closed forms (Timoshenko & Goodier, Theory of Elasticity, 3rd ed., §150), uniform dT = T - T_ref,
steel fixture E, nu, alpha, on the box [0, 1]^2 x [0, 0.5] (the extruded unit square):

* both end faces held axially (u_z = 0), sides free: eps_xx = eps_yy = (1 + nu) alpha dT,
  eps_zz = 0, so sigma_xx = sigma_yy = 0, sigma_zz = -E alpha dT, von Mises E alpha dT; the free
  x, y translations and z rotation removed about the centroid: u = (1 + nu) alpha dT (x - 0.5,
  y - 0.5, 0).
* end face z = 0 held axially only: free expansion u = alpha dT (x - 0.5, y - 0.5, z), no stress.

Both are linear, exact in P1; tolerance 1e-9 relative from the round-off of a direct solve on
< 60 dofs (cond(K) < 1e4 -> ~2e-12), as in the plane tests.
"""
import numpy as np
import pytest

from planetherm.fem import FixedDisplacement, FixedTemperature, solve_heat, solve_thermoelastic
from planetherm.fem.thermoelastic3d import RadialSupport, solve_thermoelastic_3d
from planetherm.fem.simple_meshes import unit_square_mesh
from planetherm.geometry.mesh3d import extrude

RT = 1e-9
DT = 100.0
HELD = [FixedDisplacement(n, ux=None, uy=None, uz=0.0) for n in ("end_face_0", "end_face_1")]
PTS = np.array([[0.2, 0.5, 0.8], [0.3, 0.6, 0.1], [0.1, 0.25, 0.4]])


def _box(layers=1):
    return extrude(unit_square_mesh(1), 0.5, layers, grading=0.0)


def test_axially_held_box_by_hand(steel):
    E, nu, a, t0 = (steel.youngs_modulus_pa, steel.poisson_ratio, steel.thermal_expansion_per_k,
                    steel.reference_temperature_k)
    mesh = _box()
    # a callable temperature: the stress recovery evaluates it at the sampled points
    sol = solve_thermoelastic(mesh, lambda x: t0 + DT + 0.0 * x[0], steel, fixed=HELD,
                              solver="direct")
    assert sol.rigid_body == "3 rigid modes free"
    g = (1 + nu) * a * DT
    exact = np.array([g * (mesh.p[0] - 0.5), g * (mesh.p[1] - 0.5), 0.0 * mesh.p[2]])
    assert np.abs(sol.nodal_displacement - exact).max() <= RT * g
    s = sol.stress(PTS)
    scale = E * a * DT
    assert np.abs(s[[0, 1, 3, 4, 5]]).max() <= RT * scale
    assert s[2] == pytest.approx(np.full(3, -scale), rel=RT)
    assert sol.von_mises(PTS) == pytest.approx(np.full(3, scale), rel=RT)
    # displacement along normals: a plane (2,) normal gets n_z = 0 and is normalised:
    # n = (1, 1, 0)/sqrt 2 -> u.n = g ((x - 0.5) + (y - 0.5)) / sqrt 2
    un = sol.normal_displacement(PTS, np.array([3.0, 3.0]))
    assert un == pytest.approx(g * (PTS[0] + PTS[1] - 1.0) / np.sqrt(2.0), abs=RT * g)
    # one (3,) normal along y: u_y; one normal per point (3, N), columns (1, 0, 0), (0, -4, 0),
    # (0, 0, 1) at the points (0.2, 0.3, 0.1), (0.5, 0.6, 0.25), (0.8, 0.1, 0.4): x, -y, z
    assert sol.normal_displacement(PTS, np.array([0.0, 2.0, 0.0])) == pytest.approx(
        g * (PTS[1] - 0.5), abs=RT * g)
    normals = np.diag([1.0, -4.0, 1.0])
    assert sol.normal_displacement(PTS, normals) == pytest.approx(
        [g * (0.2 - 0.5), -g * (0.6 - 0.5), 0.0], abs=RT * g)
    # plane (2, N) normals, one per point: (1, 0), (0, 1), (-1, 0)
    n2 = np.array([[1.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    assert sol.normal_displacement(PTS, n2) == pytest.approx(
        [g * (0.2 - 0.5), g * (0.6 - 0.5), -g * (0.8 - 0.5)], abs=RT * g)


def test_a_single_support_object_is_accepted(steel):
    a, t0 = steel.thermal_expansion_per_k, steel.reference_temperature_k
    mesh = _box()
    sol = solve_thermoelastic(mesh, t0 + DT, steel, solver="direct",
                              fixed=FixedDisplacement("end_face_0", ux=None, uy=None, uz=0.0))
    g = a * DT
    exact = np.array([g * (mesh.p[0] - 0.5), g * (mesh.p[1] - 0.5), g * mesh.p[2]])
    assert np.abs(sol.nodal_displacement - exact).max() <= RT * g
    assert np.abs(sol.stress(PTS)).max() <= RT * steel.youngs_modulus_pa * g


def test_temperature_errors(steel):
    mesh = _box()
    nv, ne = mesh.nvertices, mesh.edges.shape[1]   # P2 dofs = vertices + edges
    msg = rf"temperature array of shape \(7,\): expected {nv} vertex values \(P1\) or {nv + ne} \(P2 dofs\)"
    with pytest.raises(ValueError, match=msg):
        solve_thermoelastic(mesh, np.full(7, 300.0), steel)
    with pytest.raises(ValueError, match=rf"temperature array of shape \(1, {nv}\)"):
        solve_thermoelastic(mesh, np.full((1, nv), 300.0), steel)
    bad = np.full(nv, 300.0)
    bad[0] = np.inf
    with pytest.raises(ValueError, match="temperature contains non-finite values"):
        solve_thermoelastic(mesh, bad, steel)
    hs = solve_heat(_box(2), 10.0, [FixedTemperature("end_face_0", 300.0)], solver="direct")
    with pytest.raises(ValueError, match="temperature: the HeatSolution lives on a different mesh"):
        solve_thermoelastic(mesh, hs, steel)


def test_argument_errors(steel):
    mesh = _box()
    with pytest.raises(TypeError, match=r"fixed entries must be boundary names, FixedDisplacement or RadialSupport; got 1.5"):
        solve_thermoelastic(mesh, 300.0, steel, fixed=["left", 1.5])
    with pytest.raises(TypeError, match="solve_thermoelastic_3d needs a tetrahedral mesh"):
        solve_thermoelastic_3d(unit_square_mesh(1), 300.0, steel)
    for bad in (0.0, -5.0, np.inf):
        with pytest.raises(ValueError, match=r"t_ref = .* K out of range: must be > 0 K"):
            solve_thermoelastic(mesh, 300.0, steel, t_ref=bad)
    with pytest.raises(TypeError, match=r"periodicity must be a Periodicity; got 'sector'"):
        solve_thermoelastic(mesh, 300.0, steel, periodicity="sector")
    with pytest.raises(ValueError, match=r"body_force returned shape \(2, .*\); expected \(3, N\)"):
        solve_thermoelastic(mesh, 300.0, steel, body_force=lambda x: np.zeros((2, x.shape[1])))


def test_radial_support_errors(steel):
    mesh = _box()
    # the left wall x = 0 contains the axis x = y = 0
    with pytest.raises(ValueError, match=r"RadialSupport\('left'\): a wall node lies on the axis"):
        solve_thermoelastic(mesh, 300.0, steel, fixed=[RadialSupport("left")])
    c = (-1.0, -1.0)
    # left and bottom share the corner edge x = y = 0
    with pytest.raises(ValueError, match="two radial supports share a node"):
        solve_thermoelastic(mesh, 300.0, steel,
                            fixed=[RadialSupport("left", c), RadialSupport("bottom", c)])
    with pytest.raises(ValueError, match="a node is both radially supported and fixed in x or y"):
        solve_thermoelastic(mesh, 300.0, steel, fixed=[RadialSupport("left", c), "bottom"])
    # only u_z fixed on the shared nodes: allowed, and the wall's radial displacement is 0
    sol = solve_thermoelastic(mesh, 393.15, steel, solver="direct",
                              fixed=[RadialSupport("left", c)] + HELD)
    wall = mesh.p[:, mesh.p[0] == 0.0]
    u_r = sol.radial_displacement(wall, center=c)
    assert np.abs(u_r).max() <= RT * steel.thermal_expansion_per_k * DT


def test_polar_components_are_undefined_on_the_axis(steel):
    sol = solve_thermoelastic(_box(), 300.0, steel, solver="direct")
    with pytest.raises(ValueError, match="radial/circumferential components undefined on the axis"):
        sol.radial_displacement(np.array([[0.0], [0.0], [0.2]]))
    with pytest.raises(ValueError, match="undefined on the axis"):
        sol.circumferential_displacement(np.array([[0.5], [0.5], [0.2]]), center=(0.5, 0.5))
