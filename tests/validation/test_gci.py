"""validation/gci.py: Celik et al. (2008) Table 1, manufactured power series, flags and bad input."""
import json
import math

import pytest

from planetherm.errors import InputError
from planetherm.validation.gci import celik_table, grid_convergence, observed_order


def h2d(cells):
    """Celik et al. (2008) eq. (2) in 2-D for a unit area: h = (1/N)^(1/2)."""
    return [n ** -0.5 for n in cells]


# Celik, Ghia, Roache, Freitas, Coleman & Raad (2008), "Procedure for estimation and reporting of
# uncertainty due to discretization in CFD applications", J. Fluids Eng. 130, 078001, Table 1
# ("Sample calculations of discretization error"; backward-facing step, 2-D, data of Celik &
# Karatekin). Printed values; relative errors in percent. Column 1 is the dimensionless
# reattachment length, columns 2-3 axial velocity at two locations (column 3 oscillatory).
CELIK_TABLE_1 = [
    # cells, phi1..phi3, r21, r32, p, phi_ext21, e_a21 %, e_ext21 %, GCI_fine21 %, convergence
    ((18000, 8000, 4500), (6.063, 5.972, 5.863), 1.5, 1.333, 1.53, 6.1685, 1.5, 1.7, 2.2,
     "monotonic"),
    ((18000, 4500, 980), (10.7880, 10.7250, 10.6050), 2.0, 2.143, 0.75, 10.8801, 0.6, 0.9, 1.1,
     "monotonic"),
    ((18000, 4500, 980), (6.0042, 5.9624, 6.0909), 2.0, 2.143, 1.51, 6.0269, 0.7, 0.4, 0.5,
     "oscillatory"),
]


@pytest.mark.parametrize("row", CELIK_TABLE_1, ids=["reattachment", "velocity-p<1", "oscillatory"])
def test_celik_2008_table_1(row):
    cells, phi, r21, r32, p, ext, ea, eext, gci, kind = row
    g = grid_convergence(h2d(cells), phi)
    assert g.convergence == kind
    assert g.r21 == pytest.approx(r21, abs=5e-4)
    assert g.r32 == pytest.approx(r32, abs=5e-4)
    assert g.order == pytest.approx(p, abs=5e-3)          # printed to 2 decimals
    assert g.extrapolated == pytest.approx(ext, abs=6e-5)  # printed to 4 decimals
    assert 100 * g.approx_error_21 == pytest.approx(ea, abs=0.05)
    # column 2 prints 0.9 % where the unrounded p gives 0.85 %: allow the rounding of p
    assert 100 * g.extrapolated_error_21 == pytest.approx(eext, abs=0.06)
    assert 100 * g.gci_fine == pytest.approx(gci, abs=0.05)
    assert g.flagged == (kind == "oscillatory")
    if kind == "oscillatory":
        assert "oscillatory" in g.message and "FLAG" in g.message
    json.dumps(g.to_dict(), allow_nan=False)  # no NaN anywhere


def test_celik_first_column_unrounded():
    """Independent reproductions of column 1 give p = 1.5340, GCI_fine = 2.1750 %."""
    g = grid_convergence(h2d((18000, 8000, 4500)), (6.063, 5.972, 5.863))
    assert g.order == pytest.approx(1.5340, abs=5e-5)
    assert g.gci_fine == pytest.approx(0.021750, abs=5e-6)
    assert g.asymptotic_ratio == pytest.approx(1.015, abs=1e-3)


@pytest.mark.parametrize("p, phi0, c, h", [
    (2.0, 0.3, 4.0, (0.01, 0.0155, 0.026)),     # non-constant ratios 1.55, 1.68
    (1.2, -5.0, 2.0, (0.5, 0.8, 1.1)),          # r32 = 1.375
    (0.6, 10.0, -3.0, (1.0, 1.7, 2.6)),
    (1.0, 350.0, 20.0, (0.5, 1.0, 2.0)),        # constant ratio: q = 0, no iteration
    (3.0, 1.0, 1.0, (0.2, 0.3, 0.45, 0.7)),     # four grids
    (1.0, 5.0, 1.0, (1.0, 2.0, 2.6)),           # r21 = 2, r32 = 1.3: R = 1.67 > 1, yet converging
])
def test_manufactured_power_series_recovers_order(p, phi0, c, h):
    phi = [phi0 + c * x ** p for x in h]
    g = grid_convergence(h, phi)
    assert g.convergence == "monotonic" and not g.flagged
    assert g.order == pytest.approx(p, rel=1e-10)
    assert g.extrapolated == pytest.approx(phi0, rel=1e-10, abs=1e-10)
    assert g.extrapolated_32 == pytest.approx(phi0, rel=1e-9, abs=1e-9)
    r21 = h[1] / h[0]
    assert g.gci_fine == pytest.approx(1.25 * abs((phi[0] - phi[1]) / phi[0]) / (r21 ** p - 1))
    assert g.gci_coarse == pytest.approx(g.gci_fine * r21 ** p)
    # for an exact series GCI_32 / (r21^p GCI_21) = phi1/phi2 (relative errors use phi1, phi2)
    assert g.asymptotic_ratio == pytest.approx(phi[0] / phi[1], rel=1e-8)
    assert all(t == pytest.approx(p, rel=1e-8) for t in g.triplet_orders)


def test_input_order_does_not_matter():
    h, phi = (0.5, 0.8, 1.1), [2.0 + 0.3 * x ** 2 for x in (0.5, 0.8, 1.1)]
    a = grid_convergence(h, phi)
    b = grid_convergence(h[::-1], phi[::-1])
    assert a == b


def test_divergent_and_degenerate_are_flagged_never_nan():
    d = grid_convergence([1, 2, 4], [1.0, 1.5, 1.6])  # differences grow on refinement
    assert d.convergence == "divergent" and d.flagged
    assert d.order is None and d.gci_fine is None and d.extrapolated is None
    assert "divergent" in d.message
    osc_div = grid_convergence([1, 2, 4], [1.0, 1.5, 1.3])  # R = -2.5
    assert osc_div.convergence == "divergent"
    h = [1.0, 2.0, 2.6]  # unequal ratios: p < 0 (error grows on refinement) is divergent
    assert grid_convergence(h, [1 + x ** -0.5 for x in h]).convergence == "divergent"
    assert grid_convergence(h, [1 + x ** 0.05 for x in h]).convergence == "monotonic"
    z = grid_convergence([1, 2, 4], [1.0, 1.0, 1.2])
    assert z.convergence == "degenerate" and z.order is None and "does not apply" in z.message
    same = grid_convergence([1, 2, 4], [3.0, 3.0, 3.0])
    assert same.convergence == "grid-independent" and same.gci_fine == 0.0 and not same.flagged
    for g in (d, osc_div, z, same):
        json.dumps(g.to_dict(), allow_nan=False)


def test_small_ratio_is_noted_not_refused():
    h = [0.1, 0.12, 0.14]
    g = grid_convergence(h, [1 + x ** 2 for x in h])
    assert g.order == pytest.approx(2.0, rel=1e-8)
    assert any("not above 1.3" in n for n in g.notes)


def test_a_ratio_of_exactly_the_minimum_is_noted():
    """Celik et al. (2008), step 2: r "should be greater than 1.3", so r = 1.3 itself is noted.
    h = 1, 1.3, 2.6 gives r21 = 1.3 exactly in floating point and r32 = 2; a hair above 1.3 is
    not noted."""
    g = grid_convergence([1.0, 1.3, 2.6], [1.0, 1.1, 1.5])
    assert g.r21 == 1.3 and len(g.notes) == 1 and g.notes[0].startswith("r21 = 1.300 is not above 1.3")
    g = grid_convergence([1.0, 1.3 * (1 + 1e-12), 2.6], [1.0, 1.1, 1.5])
    assert not any("above" in n for n in g.notes), g.notes


def test_zero_fine_value_keeps_absolute_band():
    h = [1.0, 2.0, 4.0]
    phi = [0.0, 3.0, 15.0]  # eps32/eps21 = 4 = r^2: p = 2 exactly
    g = grid_convergence(h, phi)
    assert g.order == pytest.approx(2.0)
    assert g.gci_fine is None and g.gci_fine_absolute == pytest.approx(1.25 * 3 / 3)
    assert any("phi1 = 0" in n for n in g.notes)


def test_bad_input():
    with pytest.raises(InputError, match="at least three"):
        grid_convergence([1, 2], [1, 2])
    with pytest.raises(InputError, match="as many values"):
        grid_convergence([1, 2, 3], [1, 2])
    with pytest.raises(InputError, match="finite"):
        grid_convergence([1, 2, 3], [1, 2, math.nan])
    with pytest.raises(InputError, match="> 0"):
        grid_convergence([0, 1, 2], [1, 2, 3])
    with pytest.raises(InputError, match="> 0"):  # a negative size, not only zero
        grid_convergence([-1, 1, 2], [1, 2, 3])
    with pytest.raises(InputError, match="distinct"):
        grid_convergence([1, 1, 2], [1, 2, 3])
    with pytest.raises(InputError, match="safety_factor"):
        grid_convergence([1, 2, 4], [1, 2, 3], safety_factor=0)


def test_observed_order_constant_ratio_is_roache():
    p, it = observed_order(2.0, 2.0, -0.1, -0.4)
    assert p == pytest.approx(2.0) and it == 1


@pytest.mark.parametrize("tol", [1e-4, 1e-8])
def test_observed_order_stops_where_its_tolerance_says(tol):
    """φ = h² on h = 1, 2, 3 (r21 = 2, r32 = 1.5: unequal ratios, a contracting fixed point).
    Celik et al. (2008) eqs. (3a)-(3c), iterated here by hand from p₀ = |ln(ε32/ε21)|/ln r21
    (q = 0) until the documented rule |p_new − p| ≤ tol·max(1, |p|): the same iterate and the
    same count must come out, and p within that tolerance of the exact order 2."""
    r21, r32 = 2.0, 1.5
    e21, e32 = 2.0 ** 2 - 1.0, 3.0 ** 2 - 2.0 ** 2
    p, n = abs(math.log(e32 / e21)) / math.log(r21), 0
    while True:
        n += 1
        p_new = abs(math.log(e32 / e21) + math.log((r21 ** p - 1) / (r32 ** p - 1))) / math.log(r21)
        if abs(p_new - p) <= tol * max(1.0, abs(p)):
            break
        p = p_new
    got, it = observed_order(r21, r32, e21, e32, tol=tol)
    assert (got, it) == (p_new, n) and 2 < n < 500
    # error ≤ last step · c/(1 − c) with the map's slope c = |g'(2)| = 0.280 (central difference,
    # by hand) and the last step ≤ 2 tol: ≤ 0.78 tol
    assert got == pytest.approx(2.0, abs=0.78 * tol)


def test_celik_table_rows():
    g = grid_convergence(h2d((18000, 8000, 4500)), (6.063, 5.972, 5.863))
    headers, rows = celik_table({"reattachment length (-)": g})
    assert len(rows) == 1 and len(rows[0]) == len(headers)
    row = dict(zip(headers, rows[0]))
    assert row["GCI_fine^21 (%)"] == pytest.approx(2.175, abs=1e-3)
    # every other cell against Celik et al. (2008) Table 1, column 1 (printed values and
    # tolerances of test_celik_2008_table_1; asymptotic ratio of test_celik_first_column_unrounded)
    assert row["quantity"] == "reattachment length (-)"
    assert [row["phi1"], row["phi2"], row["phi3"]] == [6.063, 5.972, 5.863]
    assert row["r21"] == pytest.approx(1.5, abs=5e-4) and row["r32"] == pytest.approx(1.333, abs=5e-4)
    assert row["convergence"] == "monotonic" and row["p"] == pytest.approx(1.53, abs=5e-3)
    assert row["phi_ext^21"] == pytest.approx(6.1685, abs=6e-5)
    assert row["e_a^21 (%)"] == pytest.approx(1.5, abs=0.05)
    assert row["e_ext^21 (%)"] == pytest.approx(1.7, abs=0.06)
    assert row["asymptotic ratio"] == pytest.approx(1.015, abs=1e-3)


def test_ratio_above_celiks_minimum_is_not_noted():
    # Celik et al. (2008) step 2 asks for r > 1.3; r21 = r32 = 2 meets it and must not be flagged
    h = [1.0, 2.0, 4.0]
    g = grid_convergence(h, [1 + 0.01 * x ** 2 for x in h])
    assert not any("above" in n for n in g.notes), g.notes


# 99: near the top of the bracketing grid's documented range 1e-4 … 100
@pytest.mark.parametrize("p_true, r21, r32", [(2.0, 1.1, 2.0), (1.0, 1.1, 1.3), (0.5, 1.5, 4.0),
                                              (99.0, 1.1, 2.0)])
def test_observed_order_where_the_fixed_point_iteration_fails_is_found_by_bracketing(p_true, r21, r32):
    """Manufactured three-grid series φ_k = h_k^p (h1 = 1, h2 = r21, h3 = r21 r32) with unequal
    ratios for which Celik's fixed-point map does not contract (|dq/dp| ≥ ln r21): the exact
    order p must still come out, from the bracketing fallback (signalled by iterations =
    max_iter)."""
    h = (1.0, r21, r21 * r32)
    phi = [x ** p_true for x in h]
    p, it = observed_order(r21, r32, phi[1] - phi[0], phi[2] - phi[1], max_iter=500)
    assert it == 500
    assert p == pytest.approx(p_true, rel=1e-9)


def test_the_zero_test_of_a_difference_is_relative_to_the_largest_value():
    """'Zero' means |ε| ≤ zero_tol · max|φ| (relative): with φ ≈ 10⁶ a change of 10⁻⁷ between two
    grids is 10⁻¹³ of the value, below the default 10⁻¹², so the triplet is degenerate; scaled
    down by 10⁹ (φ ≈ 10⁻³, same relative sizes) the verdict must be the same, and a change of 10⁻⁷
    relative (above the tolerance) is a real difference again."""
    big = grid_convergence([1, 2, 4], [1.0e6, 1.0e6 + 1e-7, 1.0e6 + 1.0])
    assert big.convergence == "degenerate"
    # the same with the vanishing difference between the medium and the coarse grid (ε32)
    assert grid_convergence([1, 2, 4], [1.0e6, 1.0e6 + 1.0, 1.0e6 + 1.0 + 1e-7]).convergence == "degenerate"
    small = grid_convergence([1, 2, 4], [1.0e-3, 1.0e-3 + 1e-16, 1.0e-3 + 1e-9])
    assert small.convergence == "degenerate"
    # ε21 = 1e-10 (relative 1e-7), ε32 = 1e-9: both real, differences shrink on refinement
    real = grid_convergence([1, 2, 4], [1.0e-3, 1.0e-3 + 1e-10, 1.0e-3 + 1.1e-9])
    assert real.convergence == "monotonic"


def test_a_study_read_back_from_its_json_record_keeps_its_convergence_kind():
    """GridConvergence(**json.loads(json.dumps(g.to_dict()))): the record's strings are new objects
    (not the module's constants), so the kind must be compared by value. Celik et al. (2008)
    Table 1 column 1 is monotonic; column 3 is oscillatory."""
    from planetherm.validation.gci import GridConvergence

    for phi, monotonic in (((6.063, 5.972, 5.863), True), ((6.0042, 5.9624, 6.0909), False)):
        cells = (18000, 8000, 4500) if monotonic else (18000, 4500, 980)
        g = GridConvergence(**json.loads(json.dumps(grid_convergence(h2d(cells), phi).to_dict())))
        assert g.monotonic is monotonic and g.flagged is not monotonic
