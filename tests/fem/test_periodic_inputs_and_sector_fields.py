"""fem/periodic.py: the Periodicity record's checks, the cut matching errors, and sector fields
(values and gradients together) sampled anywhere on the whole body.

Sector: the quarter annulus 0.5 <= r <= 1, 0 <= theta <= pi/2 (straight-sided triangles), built
here; ``cut_start`` is theta = 0, ``cut_end`` theta = pi/2 (= cut_start rotated by +pi/2).

Manufactured, cyclically symmetric solutions that lie in the FE space, so the discrete solution
equals them up to the round-off of a direct solve (relative 1e-9 asserted; cond < 1e4 on
<= 81 dofs gives ~1e-12):

* heat, P2: T = T0 + c r^2 solves -k lap T = s with s = -4 k c (lap r^2 = 4), T prescribed on
  both arcs; Fourier flux q = -k grad T = -2 k c x at every point of the whole annulus.
* elasticity, P1, free sector, uniform dT: u = alpha dT x, grad u = alpha dT I (Timoshenko &
  Goodier §150; a free sector keeps no rigid translation).
"""
import math

import numpy as np
import pytest
from skfem import Basis, ElementTriP1, MeshTri, MeshTri1

from planetherm import fem
from planetherm.errors import InputError
from planetherm.fem.periodic import PeriodicConstraint, PeriodicField, Periodicity, vertex_pairs
from planetherm.fem.thermoelastic3d import RadialSupport
from planetherm.geometry.mesh3d import extrude

A, B, NR, NT = 0.5, 1.0, 2, 4
QUARTER = Periodicity(math.pi / 2, "cut_start", "cut_end")
RT = 1e-9


def quarter_annulus():
    r = np.linspace(A, B, NR + 1)
    th = np.linspace(0.0, math.pi / 2, NT + 1)
    m = MeshTri.init_tensor(r, th)
    p = np.array([m.p[0] * np.cos(m.p[1]), m.p[0] * np.sin(m.p[1])])
    p[np.abs(p) < 1e-15] = 0.0          # exact zeros on the two cuts
    mesh = MeshTri1(p, m.t)
    dr, tol = (B - A) / NR, 1e-12
    arc = lambda x: (x[0] > tol) & (x[1] > tol)  # noqa: E731
    return mesh.with_boundaries({
        "cut_start": lambda x: np.abs(x[1]) < tol,
        "cut_end": lambda x: np.abs(x[0]) < tol,
        "cut_end_half": lambda x: (np.abs(x[0]) < tol) & (x[1] < 0.5 * (A + B)),
        "inner": lambda x: arc(x) & (np.hypot(x[0], x[1]) < A + 0.25 * dr),
        "outer": lambda x: arc(x) & (np.hypot(x[0], x[1]) > B - 0.25 * dr),
        # the half of the outer arc at theta < pi/4: it meets cut_start only
        "outer_lo": lambda x: arc(x) & (np.hypot(x[0], x[1]) > B - 0.25 * dr) & (x[1] < x[0]),
    })


# points all around the whole annulus, in the four quarters
ANG = np.array([0.3, 1.2, 2.0, 2.9, 3.6, 4.4, 5.1, 6.0])
RAD = np.array([0.6, 0.9, 0.7, 0.8, 0.55, 0.95, 0.65, 0.75])
PTS = np.array([RAD * np.cos(ANG), RAD * np.sin(ANG)])


def test_sector_heat_flux_anywhere_on_the_annulus():
    T0, c, k = 300.0, 1000.0, 10.0
    T = lambda x: T0 + c * (x[0] ** 2 + x[1] ** 2)  # noqa: E731
    mesh = quarter_annulus()
    sol = fem.solve_heat(mesh, k, [fem.FixedTemperature("inner", T), fem.FixedTemperature("outer", T)],
                         order=2, source=-4.0 * k * c, periodicity=QUARTER, solver="direct")
    q = sol.heat_flux_density(PTS)
    assert q == pytest.approx(-2.0 * k * c * PTS, abs=RT * 2.0 * k * c * B)
    assert sol.temperature(PTS) == pytest.approx(T(PTS), rel=RT)
    # one point as a (2,) vector, in the third quarter: r^2 = 0.49 + 0.04
    assert sol.temperature(np.array([-0.7, -0.2])) == pytest.approx([T0 + c * 0.53], rel=RT)
    # the balance closes: the source term is s * sector area = -4 k c * (pi/4)(B^2 - A^2) for
    # the exact area; the polygonal sector's area is sum of its triangles
    e1 = mesh.p[:, mesh.t[1]] - mesh.p[:, mesh.t[0]]
    e2 = mesh.p[:, mesh.t[2]] - mesh.p[:, mesh.t[0]]
    area = 0.5 * np.abs(e1[0] * e2[1] - e1[1] * e2[0]).sum()
    assert sol.balance.source == pytest.approx(-4.0 * k * c * area, rel=1e-12)


def test_vector_sector_field_values_and_gradients_together(steel):
    a, t0 = steel.thermal_expansion_per_k, steel.reference_temperature_k
    dT = 100.0
    sol = fem.solve_thermoelastic(quarter_annulus(), t0 + dT, steel, periodicity=QUARTER,
                                  solver="direct")
    v, g = sol.field.values_and_gradients(PTS)
    assert v == pytest.approx(a * dT * PTS, abs=RT * a * dT * B)
    eye = np.broadcast_to(np.eye(2)[:, :, None], (2, 2, PTS.shape[1]))
    assert g == pytest.approx(a * dT * eye, abs=RT * a * dT)


@pytest.mark.parametrize("angle", [True, "pi/2", math.nan, math.inf, None])
def test_angle_must_be_a_finite_number(angle):
    with pytest.raises(InputError, match=r"Periodicity\.angle_rad = .* is invalid: allowed 2π/n"):
        Periodicity(angle, "s", "i")


@pytest.mark.parametrize("angle", [math.pi * (1 + 1e-6), 2 * math.pi, -math.pi / 2, 0.0,
                                   2 * math.pi / 2.5, 2 * math.pi / (3 + 1e-7),
                                   # n = 1 + 8e-10: an integer within round-off, but one "sector" is the whole body
                                   2 * math.pi / (1 + 8e-10)])
def test_angle_must_be_2pi_over_an_integer_of_at_least_2(angle):
    with pytest.raises(InputError, match=r"Periodicity\.angle_rad"):
        Periodicity(angle, "s", "i")


@pytest.mark.parametrize("n", [2, 3, 3 + 1e-12, 96])
def test_angle_of_n_sectors_is_accepted(n):
    # 2π/(3 + 1e-12): |n - 3| = 1e-12 < 1e-9 n, within the documented round-off of "integer"
    assert Periodicity(2 * math.pi / n, "s", "i").n_sectors == round(n)


def test_names_and_centre_are_checked():
    with pytest.raises(InputError, match=r"Periodicity\.source = 3 is invalid: allowed a boundary name"):
        Periodicity(math.pi / 2, 3, "i")
    with pytest.raises(InputError, match=r"Periodicity\.image = None is invalid"):
        Periodicity(math.pi / 2, "s", None)
    with pytest.raises(InputError, match=r"Periodicity\.center_m = .* two finite numbers"):
        Periodicity(math.pi / 2, "s", "i", center_m=(0.0, 0.0, 0.0))
    with pytest.raises(InputError, match=r"Periodicity\.center_m"):
        Periodicity(math.pi / 2, "s", "i", center_m=(0.0, math.nan))
    with pytest.raises(InputError, match=r"Periodicity\.center_m"):
        Periodicity(math.pi / 2, "s", "i", center_m=(1.0,))
    per = Periodicity(math.pi / 2, "s", "i", center_m=[1, 2])
    assert per.center_m == (1.0, 2.0) and isinstance(per.center_m[0], float)


def test_vertex_pairs_and_a_wrong_angle():
    mesh = quarter_annulus()
    img, src = vertex_pairs(mesh, QUARTER)
    # rotation by +pi/2: (x, y) -> (-y, x)
    assert src.size == NR + 1
    assert mesh.p[:, img] == pytest.approx(np.array([-mesh.p[1, src], mesh.p[0, src]]), abs=1e-15)
    with pytest.raises(ValueError, match=r"the vertices of 'cut_end' are not those of 'cut_start' rotated by 1.0472 rad"):
        vertex_pairs(mesh, Periodicity(math.pi / 3, "cut_start", "cut_end"))


def test_cuts_that_share_or_miscount_dofs_are_refused():
    mesh = quarter_annulus()
    basis = Basis(mesh, ElementTriP1())
    # cut_start and inner meet at (A, 0)
    with pytest.raises(ValueError, match=r"boundaries 'cut_start' and 'inner' share dofs"):
        PeriodicConstraint(basis, Periodicity(math.pi / 2, "cut_start", "inner"))
    # cut_start has NR + 1 = 3 vertices, the half cut 2
    with pytest.raises(ValueError, match=r"'cut_start' has 3 dofs of component 0, 'cut_end_half' has 2"):
        PeriodicConstraint(basis, Periodicity(math.pi / 2, "cut_start", "cut_end_half"))


def test_a_sector_field_needs_a_radial_source_cut():
    mesh = quarter_annulus()
    hs = fem.solve_heat(mesh, 1.0, [fem.FixedTemperature("inner", 300.0)], solver="direct")
    with pytest.raises(ValueError, match=r"boundary 'inner' is not a radial line through the centre"):
        PeriodicField(hs.field, Periodicity(math.pi / 2, "inner", "outer"), False, mesh)
    # the straight cut through the centre is accepted; the sector starts at theta = 0
    pf = PeriodicField(hs.field, QUARTER, False, mesh)
    assert pf.start == pytest.approx(0.0, abs=1e-15)


def test_3d_sector_with_a_grown_radial_housing_on_one_side_of_the_wall(steel):
    """A 3D sector (the quarter annulus extruded over b = 0.2 m), uniform dT, radially supported
    on part of its outer wall by a housing grown by eps = alpha dT (u_r = eps r, the
    RadialSupport docstring's "housing grown by eps"); the supported part meets the source cut
    only, so no image-cut node carries the condition. Free thermal expansion satisfies every
    condition, and the axial translation is removed by int u_z dV = 0 (rigid3d module notes):
    u = alpha dT (x, y, z - b/2), stress-free; exact in P1 (round-off tolerance as above)."""
    a, t0, dT, b = steel.thermal_expansion_per_k, steel.reference_temperature_k, 100.0, 0.2
    mesh = extrude(quarter_annulus(), b, 1, grading=0.0)
    eps = a * dT
    sup = RadialSupport("outer_lo", u_r=lambda x: eps * np.hypot(x[0], x[1]))
    sol = fem.solve_thermoelastic(mesh, t0 + dT, steel, fixed=[sup], periodicity=QUARTER,
                                  solver="direct")
    assert sol.rigid_body == "2 rigid modes free"     # rotation about z, translation along z
    exact = eps * (mesh.p - np.array([[0.0], [0.0], [b / 2]]))
    assert np.abs(sol.nodal_displacement - exact).max() <= RT * eps
    # anywhere on the whole body (rotated into the sector): u = eps (x, y, z - b/2)
    x3 = np.vstack([PTS, np.full(PTS.shape[1], 0.05)])
    assert sol.displacement(x3) == pytest.approx(
        eps * (x3 - np.array([[0.0], [0.0], [b / 2]])), abs=RT * eps)
    assert np.abs(sol.stress(x3)).max() <= RT * steel.youngs_modulus_pa * eps


def test_the_consistency_test_of_fixed_image_values_is_relative_to_their_size():
    """reduce_fixed accepts image-cut values that follow from the source cut by the rotation to
    within 1e-12 of the largest prescribed value (round-off of the rotation), and refuses a real
    contradiction: here u = 1e4 × (the rotated source values) with a 1e-14 relative perturbation
    (accepted, 1e-10 absolute) and a 1e-6 relative one (refused)."""
    from skfem import ElementVector

    mesh = quarter_annulus()
    basis = Basis(mesh, ElementVector(ElementTriP1()))
    con = PeriodicConstraint(basis, QUARTER, components=np.arange(basis.N) % 2)
    img, src = vertex_pairs(mesh, QUARTER)
    rng = np.random.default_rng(4)
    u_src = 1e4 * (1.0 + rng.random((2, src.size)))
    u_img = np.array([-u_src[1], u_src[0]])       # rotation by +π/2: (u_x, u_y) → (−u_y, u_x)
    dofs = np.concatenate([2 * src, 2 * src + 1, 2 * img, 2 * img + 1])

    def reduced(rel):
        return con.reduce_fixed(dofs, np.concatenate([u_src[0], u_src[1], u_img[0] * (1 + rel), u_img[1]]))

    d_r, v_r = reduced(1e-14)
    assert d_r.size == 2 * src.size     # the image dofs are dropped
    np.testing.assert_array_equal(np.sort(v_r), np.sort(np.concatenate(u_src)))
    with pytest.raises(ValueError, match="do not follow"):
        reduced(1e-6)


def test_sector_gradients_of_a_rotating_linear_field_are_not_transposed():
    """u = A x with A = [[a, −b], [b, a]] commutes with every rotation, so it is cyclic on any
    sector, and its gradient ∂u_i/∂x_j = A_ij is not symmetric (b ≠ 0): the whole-body field built
    from the quarter must give u = A x and ∇u = A (not Aᵀ) at points in all four quarters; P1
    interpolates a linear field exactly (round-off tolerance)."""
    from skfem import ElementVector

    from planetherm.fem.points import FEField, PointLocator

    a, b = 2e-4, 7e-4
    A = np.array([[a, -b], [b, a]])
    mesh = quarter_annulus()
    basis = Basis(mesh, ElementVector(ElementTriP1()))
    dofs = basis.project(lambda x: np.einsum("ij,j...->i...", A, x))
    field = PeriodicField(FEField(basis, dofs, PointLocator(mesh)), QUARTER, vector=True, mesh=mesh)
    v, g = field.values_and_gradients(PTS)
    np.testing.assert_allclose(v, A @ PTS, rtol=0, atol=1e-12 * b)
    np.testing.assert_allclose(g, np.broadcast_to(A[:, :, None], (2, 2, PTS.shape[1])), rtol=0, atol=1e-12 * b)
    np.testing.assert_allclose(field.gradients(PTS), g, rtol=0, atol=1e-15)
