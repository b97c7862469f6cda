"""validation/meshstudy.py: the study's numbers on a manufactured sequence of known order.

The thermal chain is replaced by a manufactured output φ(h) = φ₀ + C h^p on the study's real
meshes, so the exact answers are known in closed form (Celik et al. 2008, J. Fluids Eng. 130,
078001, eqs. 1–7; Roache 1998): the observed order is p, the Richardson extrapolation is φ₀ and
GCI_fine^21 = 1.25 e_a^21 / (r21^p − 1) with e_a^21 = |φ₁ − φ₂| / |φ₁|. The end-to-end run with
the real chain is tests/validation/test_pipeline.py::test_meshstudy_report.
"""
import math

import numpy as np
import pytest

import planetherm
import planetherm.validation.meshstudy as ms

# (φ₀, C, p) per key output: orders 2 (P1 nodal values), 1, 1.5 and a decreasing sequence
MANUFACTURED = ((420.0, 3.0e6, 2.0), (380.0, -2.0e4, 1.0), (-12.0, 4.0e4, 1.5), (5.0, -3.0e7, 2.0))


def _area_m2(mesh) -> float:
    # shoelace formula per triangle, written here so h does not come from the code under test
    x, y = mesh.p[0, mesh.t], mesh.p[1, mesh.t]
    return float(np.sum(0.5 * np.abs((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]))))


def _fake_chain(monkeypatch, case):
    """Replace the chain by φ(h) = φ₀ + C h^p on the study's real meshes; return (h seen, studies)."""
    copies = {g: case.gearset.teeth(g) for g in ("sun", "planet", "ring")}
    seen_h, studies = [], {}

    def fake_point(case_, op, settings, cache, meshes):
        m = meshes()
        # Celik et al. (2008) eq. 1 in 2-D, the sector standing for z teeth
        h = math.sqrt(sum(copies[g] * _area_m2(x) for g, x in m.items())
                      / sum(copies[g] * x.t.shape[1] for g, x in m.items()))
        seen_h.append(h)
        return {"h": h}

    def fake_outputs(res):
        return {k: phi0 + c * res["h"] ** p for k, (phi0, c, p) in zip(ms.KEY_OUTPUTS, MANUFACTURED)}

    real_table = ms.celik_table

    def spy_table(results):
        studies.update(results)
        return real_table(results)

    monkeypatch.setattr(ms, "thermal_point", fake_point)
    monkeypatch.setattr(ms, "key_outputs", fake_outputs)
    monkeypatch.setattr(ms, "celik_table", spy_table)
    return seen_h, studies


def test_meshstudy_reports_the_known_order_extrapolation_and_gci(tmp_path, monkeypatch):
    case = planetherm.load_case()
    seen_h, studies = _fake_chain(monkeypatch, case)
    html = ms.run_meshstudy(case, tmp_path, size_factors=(4.0, 3.0, 2.2))
    text = html.read_text()

    h1, h2, h3 = seen_h[2], seen_h[1], seen_h[0]   # fine, medium, coarse
    r21 = h2 / h1
    with np.load(tmp_path / "meshstudy.npz") as d:
        np.testing.assert_allclose(d["h_m"], seen_h, rtol=1e-12)   # h as Celik eq. 1, by hand
        for i, (name, (phi0, c, p)) in enumerate(zip(ms.KEY_OUTPUTS, MANUFACTURED)):
            phi = [phi0 + c * h ** p for h in seen_h]
            np.testing.assert_allclose(d[f"phi_{i}"], phi, rtol=1e-12)
            s = studies[name]
            phi1, phi2 = phi0 + c * h1 ** p, phi0 + c * h2 ** p
            # exact data of order p: Celik's eqs. 5-6 are solved by p itself; the tolerance is
            # the fixed-point iteration's stopping criterion (1e-12 in p) plus the round-off of φ₁ − φ₂
            assert s.order == pytest.approx(p, rel=1e-8), name
            assert s.extrapolated == pytest.approx(phi0, rel=1e-8, abs=1e-9), name
            gci = 1.25 * abs(phi1 - phi2) / abs(phi1) / (r21 ** p - 1)
            assert s.gci_fine == pytest.approx(gci, rel=1e-8), name
            # and the report shows those numbers (Report.table fmt "{:.5g}", GCI in percent)
            assert f"{100 * s.gci_fine:.5g}" in text and f"{s.order:.5g}" in text, name
    assert h3 > h2 > h1


def test_default_study_refines_by_more_than_celiks_minimum_ratio(tmp_path, monkeypatch):
    # Celik et al. (2008) §2: "it is desirable that the grid refinement factor r = h_coarse/h_fine
    # be greater than 1.3"; the default study must meet it on its real meshes
    case = planetherm.load_case()
    seen_h, studies = _fake_chain(monkeypatch, case)
    ms.run_meshstudy(case, tmp_path)
    assert len(seen_h) == 3
    assert seen_h[0] / seen_h[1] > 1.3 and seen_h[1] / seen_h[2] > 1.3


def test_default_study_uses_the_runs_element_order(tmp_path, monkeypatch):
    # the study qualifies the run's mesh, so it must solve with the run's elements (ChainSettings)
    from planetherm.validation.thermal_chain import ChainSettings

    case = planetherm.load_case()
    _fake_chain(monkeypatch, case)
    orders = []
    inner = ms.thermal_point
    monkeypatch.setattr(ms, "thermal_point", lambda c, op, st, cache, m: (orders.append(st.order), inner(c, op, st, cache, m))[1])
    ms.run_meshstudy(case, tmp_path, size_factors=(4.0, 3.0, 2.2))
    assert orders == [ChainSettings().order] * 3


def test_report_mesh_resolution_celik_and_two_grid_gci(monkeypatch):
    """ms.mesh_resolution (the run report's GCI): a figure of known order 2 gets Celik's GCI, a
    figure that changes only between the two finest meshes (no observed order) gets Roache's
    (1998) two-grid form 3 |φ₁ − φ₂| / |φ₁| / (r21 − 1), both by hand here."""
    from planetherm.validation.cache import Cache
    from planetherm.validation.thermal_chain import ChainSettings

    case = planetherm.load_case()
    copies = {g: case.gearset.teeth(g) for g in ("sun", "planet", "ring")}
    seen_h = []

    def fake_point(case_, op, settings, cache, meshes):
        m = meshes()
        seen_h.append(math.sqrt(sum(copies[g] * _area_m2(x) for g, x in m.items())
                                / sum(copies[g] * x.t.shape[1] for g, x in m.items())))
        return {"h": seen_h[-1], "i": len(seen_h) - 1}

    monkeypatch.setattr(ms, "thermal_point", fake_point)
    monkeypatch.setattr(ms, "report_figures", lambda res, t_oil: {
        "order 2": 420.0 + 3.0e6 * res["h"] ** 2, "flat": 1.001 if res["i"] == 2 else 1.0})
    out = ms.mesh_resolution(case, ChainSettings(size_factor=2.0), Cache(None))
    assert out.size_factors == pytest.approx((4.0, 2.0 * math.sqrt(2.0), 2.0))
    h3, h2, h1 = seen_h
    r21 = h2 / h1
    phi1, phi2 = 420.0 + 3.0e6 * h1 ** 2, 420.0 + 3.0e6 * h2 ** 2
    assert out.how == {"order 2": "Celik", "flat": "two-grid"}
    assert out.gci["order 2"] == pytest.approx(1.25 * abs(phi1 - phi2) / phi1 / (r21 ** 2 - 1), rel=1e-8)
    assert out.gci["flat"] == pytest.approx(3 * 0.001 / 1.001 / (r21 - 1), rel=1e-12)
    assert out.worst == ("flat", out.gci["flat"])


def test_key_outputs_read_the_named_samples_of_a_chain_result():
    """key_outputs on a hand-made chain result: the sun's hottest drive-flank temperature, its
    bore temperature, the ring drive flank's FE displacement at its tip (the smallest radius: ring
    teeth point inward) and the sun–planet backlash change at the sun's tip, the last position of
    the line of action (A → E: the driving sun's tip meets the planet's root at E); µm at the edge."""
    from types import SimpleNamespace

    ring = SimpleNamespace(radius_m=np.array([0.0985, 0.094, 0.096]),
                           fe_normal_displacement_m=np.array([-1e-6, -7e-6, -3e-6]))
    res = SimpleNamespace(
        gears={"sun": SimpleNamespace(drive_flank_temperature_k=np.array([350.0, 362.5, 355.0]),
                                      bore_temperature_k=340.0),
               "ring": SimpleNamespace(loaded_flanks={"drive_flank": ring})},
        meshes={"sun_planet": SimpleNamespace(position_m=np.array([1e-3, 5e-3, 9e-3]),
                                              backlash_change_m=np.array([2e-6, 4e-6, 5.5e-6]))})
    out = ms.key_outputs(res)
    assert list(out) == list(ms.KEY_OUTPUTS)
    assert list(out.values()) == pytest.approx([362.5, 340.0, -7.0, 5.5], rel=1e-14)
