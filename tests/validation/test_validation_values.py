"""Numbers of the validation layer that the sampled mutation campaign (docs/testing.md) found
unchecked: plane-vs-3D error, sensitivity table and tornado figure, flank normals, claim numbers.
Each reference is worked out here by hand from the definition.
"""

import numpy as np
import pytest

import planetherm
from planetherm.validation import claims as cl
from planetherm.validation import compare, sensitivity
from planetherm.validation.thermal_chain import flank_samples
from planetherm.validation.thermal_sweep import build_meshes


def _flank_results(values_m):
    """A chain result holding only what compare.plane_vs_3d reads: every loaded flank's FE
    flank-normal displacement (m)."""
    from types import SimpleNamespace

    gears = {}
    for g, name in compare._flanks():
        flank = SimpleNamespace(fe_normal_displacement_m=np.asarray(values_m))
        gears.setdefault(g, SimpleNamespace(loaded_flanks={})).loaded_flanks[name] = flank
    return SimpleNamespace(gears=gears)


def test_plane_vs_3d_error_by_hand():
    # error = 100 · max|dn_plane − dn_3D| / max|dn_3D| per flank (compare.plane_vs_3d docstring)
    solid = _flank_results([1.0e-6, 2.0e-6, 4.0e-6])
    stress = _flank_results([1.1e-6, 2.0e-6, 3.8e-6])   # largest difference 0.2e-6
    strain = _flank_results([0.9e-6, 2.3e-6, 4.0e-6])   # largest difference 0.3e-6
    err = compare.plane_vs_3d(stress, strain, solid)
    assert len(err) == len(compare._flanks())
    for t in err:
        assert err[t]["stress"] == pytest.approx(5.0, rel=1e-12)    # 100 · 0.2/4
        assert err[t]["strain"] == pytest.approx(7.5, rel=1e-12)    # 100 · 0.3/4


def _sensitivity():
    names = list(sensitivity.OUTPUTS)
    base = {k: 100.0 + i for i, k in enumerate(names)}
    up = sensitivity.Variant("friction", "model", "friction", 0.08, "μ 0.08")
    down = sensitivity.Variant("friction", "model", "friction", 0.03, "μ 0.03")
    return sensitivity.ReferenceSensitivity(base, ((up, {k: base[k] + 2.5 for k in names}),
                                                   (down, {k: base[k] - 0.5 for k in names})))


def test_sensitivity_rows_are_changes_against_the_base():
    rows = _sensitivity().rows()
    assert rows[0][:2] == ["friction", "μ 0.08"] and rows[0][2:] == pytest.approx([2.5] * len(sensitivity.OUTPUTS))
    assert rows[1][2:] == pytest.approx([-0.5] * len(sensitivity.OUTPUTS))


def test_tornado_titles_carry_the_output_unit_and_labels_face_away(tmp_path, monkeypatch):
    from planetherm.validation import figures

    figs = []
    monkeypatch.setattr(figures, "save", lambda fig, outdir, stem: figs.append(fig) or tmp_path / f"{stem}.png")
    sensitivity.tornado_figure(_sensitivity(), tmp_path)
    axes = [a for a in figs[0].axes if a.get_title()]
    assert len(axes) == len(sensitivity.OUTPUTS)
    for ax, (name, (unit, _)) in zip(axes, sensitivity.OUTPUTS.items()):
        assert ax.get_title().endswith(f" {unit})") and name in ax.get_title()
        # a bar to the right is labelled on its right, a bar to the left on its left
        ha = {round(t.get_position()[0], 6): t.get_ha() for t in ax.texts}
        assert ha == {2.5: "left", -0.5: "right"}
        # bars of +2.5 and −0.5 start at zero change, and the reference line is drawn there
        assert sorted((p.get_x(), p.get_width()) for p in ax.patches) == [(0.0, -0.5), (0.0, 2.5)]
        assert [tuple(line.get_xdata()) for line in ax.lines] == [(0, 0)]


def test_flank_normals_are_outward_unit_vectors():
    # the FE flank-normal displacement is u·n: n must be a unit vector pointing out of the body
    case = planetherm.load_case()
    meshes = build_meshes(case.gearset, 3.0, sector=True)
    flipped = 0
    for gear, mesh in meshes.items():
        for b in ("drive_flank", "coast_flank"):
            mid, n, r = flank_samples(mesh, b)
            np.testing.assert_allclose(np.hypot(n[0], n[1]), 1.0, rtol=1e-12)
            # outward: from the adjacent element's centroid towards the facet (by hand here)
            facets = mesh.boundaries[b]
            cen = mesh.p[:, mesh.t[:, mesh.f2t[0, facets]]].mean(axis=1)
            mids = 0.5 * (mesh.p[:, mesh.facets[0, facets]] + mesh.p[:, mesh.facets[1, facets]])
            order = np.argsort(np.hypot(*mids))
            assert np.all(np.sum((mids[:, order] - cen[:, order]) * n, axis=0) > 0), (gear, b)
            assert np.all(np.diff(r) >= 0)
            flipped += 1
    assert flipped == 6


def test_t2_a_falling_temperature_never_holds():
    # T2: the temperature rises with speed at a falling rate. A concave but falling curve has
    # falling secant slopes and still contradicts the claim
    rpm = np.array([1000.0, 2000.0, 5000.0, 10000.0, 20000.0])
    r = cl.check_t2(rpm, {"sun_pitch": 400.0 - 1e-7 * rpm ** 2})
    assert r.verdict == cl.DOES_NOT_HOLD
    assert r.numbers["sun_pitch_slope_decreasing"] is True


def test_k2_relative_change_by_hand():
    # change_rel = (k_last − k_first)/k_first along the sorted sweep
    rpm = np.array([1000.0, 5000.0, 10000.0])
    torque = np.array([100.0, 200.0, 300.0])
    r = cl.check_k2(rpm, {"SP": np.array([3.0e8, 2.9e8, 2.7e8])}, torque, {"SP": np.array([2.0e8, 2.1e8, 2.4e8])})
    assert r.numbers["speed_SP_change_rel"] == pytest.approx(-0.1, rel=1e-12)
    assert r.numbers["torque_SP_change_rel"] == pytest.approx(0.2, rel=1e-12)


def test_representative_speed_is_the_middle_of_the_longest_run():
    from planetherm.validation.dynamics_stage import _representatives

    labels = ["P1"] * 6 + ["P2"] * 4 + ["C"] * 1
    omega = np.arange(11.0)
    # runs by hand: P1 on indices 0–5 (middle 2), P2 on 6–9 (middle 7), C on 10 alone
    assert _representatives(omega, labels, k=3) == [(2.0, "P1"), (7.0, "P2"), (10.0, "C")]
    assert _representatives(omega, labels, k=2) == [(2.0, "P1"), (7.0, "P2")]
    # a label in two runs is represented by its longer one, whichever comes first and whatever
    # the Ω values (dimensionless, below 1 here): P1 on 0–2 (middle 1) beats P1 on 4 alone
    labels = ["P1"] * 3 + ["C"] + ["P1"] + ["C"] * 2
    omega = np.linspace(0.1, 0.7, 7)
    assert _representatives(omega, labels) == [(omega[1], "P1"), (omega[5], "C")]


def test_the_readings_run_on_the_omegas_the_thermal_points_cover():
    """The thermal readings' Ω diagram keeps the Ω in [Ω_lo, Ω_hi] of the thermal points, the ends
    included up to 1e-9 relative (round-off of the speed → Ω conversion), and nothing beyond."""
    from planetherm.validation.dynamics_stage import _within

    lo, hi = 0.8, 1.6
    omegas = np.array([0.5, lo * (1 - 2e-9), lo * (1 - 5e-10), lo, 1.2, hi, hi * (1 + 5e-10), hi * (1 + 2e-9), 2.0])
    np.testing.assert_array_equal(_within(omegas, lo, hi), omegas[2:7])


def test_nearest_sweep_point_is_the_closest_in_x():
    """dynamics_stage._nearest: the point whose x is closest to the asked one (|x_i − x| least),
    on either side, and the first of two at equal distance."""
    from types import SimpleNamespace

    from planetherm.validation.dynamics_stage import _nearest

    sweep = SimpleNamespace(x=np.array([100.0, 200.0, 300.0]), points=["a", "b", "c"])
    assert [_nearest(sweep, x) for x in (210.0, 190.0, 99.0, 1e4, 250.0)] == ["b", "b", "a", "c", "b"]


def test_line_fit_of_exact_constant_data_has_unit_r2():
    from planetherm.validation.trends import fit_linear

    # a horizontal line fits constant data exactly: SS_res = 0, R² = 1 by the definition's limit
    for y in (0.0, 5.0, -3.0e8):
        fit = fit_linear([1.0, 2.0, 3.0], [y, y, y])
        assert fit.slope == pytest.approx(0.0, abs=1e-12 * max(1.0, abs(y))) and fit.r2 == 1.0, y
    assert fit_linear([1.0, 2.0, 3.0], [5.0, 5.0, 5.0 + 1e-6]).r2 < 1.0
    # data in SI metres, whose total sum of squares is far below 1: y = (0, 1, 2.1) µm gives
    # b = 1.05 µm per unit, SS_tot = 6.62/3 µm², SS_res = 1/600 µm², R² = 1 − 1/1324 by hand
    small = fit_linear([1.0, 2.0, 3.0], [0.0, 1.0e-6, 2.1e-6])
    assert small.slope == pytest.approx(1.05e-6, rel=1e-9, abs=0)
    assert small.r2 == pytest.approx(1 - 1 / 1324, rel=1e-9, abs=0)


def test_temperature_rows_in_celsius_by_hand():
    """compare.temperature_rows: kelvin − 273.15, in the table's column order (pitch circle, max,
    flank mean), also below 0 °C and above 273.15 °C (where T mod 273.15 would differ)."""
    from types import SimpleNamespace

    gears = {"sun": SimpleNamespace(pitch_temperature_k=250.0, max_temperature_k=600.0,
                                    flank_mean_temperature_k=373.15),
             "ring": SimpleNamespace(pitch_temperature_k=273.15, max_temperature_k=300.0,
                                     flank_mean_temperature_k=293.15)}
    rows = compare.temperature_rows(SimpleNamespace(gears=gears))
    assert [r[0] for r in rows] == ["sun", "ring"]
    assert rows[0][1:] == pytest.approx([-23.15, 326.85, 100.0], rel=1e-12, abs=0)
    assert rows[1][1:] == pytest.approx([0.0, 26.85, 20.0], rel=1e-12, abs=0)


def test_deformation_rows_by_hand():
    """compare.deformation_rows on a hand-made result (samples listed root to tip; the ring's
    root is its largest radius): FE and analytic largest magnitude, max
    and mean |difference| in µm and in % of max |FE|, the "both rise root to tip" column and
    the "analytic ≥ FE" column, by hand; an analytic flank that falls must read "no"."""
    from types import SimpleNamespace

    r = np.array([0.030, 0.031, 0.032, 0.033])
    fe = np.array([1.0e-6, 2.0e-6, 3.0e-6, 4.0e-6])          # rises root to tip
    an_up = np.array([1.5e-6, 2.5e-6, 3.0e-6, 4.5e-6])       # rises, ≥ FE everywhere
    an_down = np.array([4.5e-6, 3.0e-6, 2.5e-6, 1.5e-6])     # falls (its differences: < −1e-3 · 4 µm)
    gears = {}
    for g, name in compare._flanks():
        a = an_down if g == "planet" else an_up
        rr = r[::-1] if g == "ring" else r              # the ring's root is its largest radius
        flank = SimpleNamespace(radius_m=rr, fe_normal_displacement_m=fe, analytic_normal_displacement_m=a,
                                analytic_held_normal_displacement_m=a - 1.0e-6)
        gears.setdefault(g, SimpleNamespace(loaded_flanks={})).loaded_flanks[name] = flank
    rows = compare.deformation_rows(SimpleNamespace(gears=gears))
    by_title = {row[0]: row for row in rows}
    assert len(rows) == len(compare._flanks()) + 1        # + the ring held by the housing
    sun = by_title[compare.FLANK_TITLES[("sun", "drive_flank")]]
    # |an − fe| = 0.5, 0.5, 0, 0.5 µm: max 0.5, mean 0.375; % of max |FE| = 4 µm: 12.5, 9.375
    assert sun[1:7] == pytest.approx([4.0, 4.5, 0.5, 0.375, 12.5, 9.375], rel=1e-12)
    assert sun[7] == "yes" and sun[8] == "yes"
    for (g, name), row in ((k, by_title[compare.FLANK_TITLES[k]]) for k in compare._flanks()):
        assert row[7] == ("no" if g == "planet" else "yes"), (g, name)
    held = by_title["ring (analytic: held by the housing)"]
    # held: an − 1 µm − fe = −0.5, −0.5, −1, −0.5 µm: max 1, mean 0.625; none ≥ 0; in % of the
    # FE's max |u| = 4 µm: 25, 15.625
    assert held[3:7] == pytest.approx([1.0, 0.625, 25.0, 15.625], rel=1e-12)
    assert held[8] == "no (0 % of points)"


def test_d1_reads_the_ring_flank_from_root_to_tip():
    """compare.d1_results hands check_d1 the ring flank ordered root (largest radius) → tip:
    a flank whose analytic and FE deformation both rise towards the tip (smaller radius), the
    analytic above the FE, must hold; the same flank read tip → root would fall and fail."""
    from types import SimpleNamespace

    r = np.array([0.0870, 0.0875, 0.0880, 0.0885, 0.0890])   # samples in any order of radius
    toward_tip = (r.max() - r) / (r.max() - r.min())          # 0 at the root, 1 at the tip
    fe = -20e-6 + 5e-6 * toward_tip
    an = fe + 1e-6
    flank = SimpleNamespace(radius_m=r, analytic_normal_displacement_m=an, fe_normal_displacement_m=fe)
    res = SimpleNamespace(gears={"ring": SimpleNamespace(loaded_flanks={"drive_flank": flank})})
    assert compare.d1_results(res).verdict == "holds"


def test_model_rows_and_temperature_rows_by_hand():
    """compare.model_rows: per flank the largest-magnitude FE displacement (µm) of plane stress,
    plane strain, the 3D width mean and the 3D mid-plane (each its own array), and the plane
    errors against 3D; model_temperature_rows: plane and 3D temperatures in °C and the plane's
    difference as % of the 3D rise above the oil, 100 (T_plane − T_3D)/(T_3D − T_oil)."""
    from types import SimpleNamespace

    def result(width, mid, temps):
        gears = {}
        for g, name in compare._flanks():
            fl = SimpleNamespace(fe_normal_displacement_m=np.asarray(width), fe_mid_plane_normal_displacement_m=np.asarray(mid))
            gr = gears.setdefault(g, SimpleNamespace(loaded_flanks={}, fe3d_seconds=1.5,
                                                     circle_temperature_k=lambda where, t=temps: t[where]))
            gr.loaded_flanks[name] = fl
        return SimpleNamespace(gears=gears)

    t_plane = {"flank_mean": 360.0, "pitch": 355.0, "max": 370.0}
    t_solid = {"flank_mean": 362.0, "pitch": 354.0, "max": 373.0}
    stress = result([1e-6, -3e-6, 2e-6], [0.0, 0.0, 0.0], t_plane)
    strain = result([1e-6, -4e-6, 2e-6], [0.0, 0.0, 0.0], t_plane)
    solid = result([1e-6, -2.5e-6, 2e-6], [1e-6, 2.75e-6, -2e-6], t_solid)
    for row in compare.model_rows(stress, strain, solid):
        assert row[1:5] == pytest.approx([-3.0, -4.0, -2.5, 2.75], rel=1e-12)
        assert row[5:7] == pytest.approx([20.0, 60.0], rel=1e-12)   # 100 · 0.5/2.5, 100 · 1.5/2.5
        assert row[7] == 1.5
    t_oil = 343.15
    rows = compare.model_temperature_rows(stress, solid, t_oil)
    assert len(rows) == 9
    for row in rows:
        where = {"loaded flanks": "flank_mean", "pitch circle": "pitch", "largest anywhere": "max"}[row[1]]
        a, b = t_plane[where], t_solid[where]
        assert row[2:] == pytest.approx([a - 273.15, b - 273.15, 100 * (a - b) / (b - t_oil)], rel=1e-12)
