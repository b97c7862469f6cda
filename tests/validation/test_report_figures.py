"""validation/meshstudy.py::report_figures, the FE figures whose GCI the run's report quotes, on a
constructed chain result (tests/validation/fake_chain_results.py): every figure is the named
quantity of the named gear or mesh, temperatures as rises over the oil inlet."""
import numpy as np
import pytest

from planetherm.validation.meshstudy import report_figures

from fake_chain_results import make_point


def test_each_figure_reads_its_own_circle_and_quantity():
    t_oil = 313.15
    ov = {}
    for i, g in enumerate(("sun", "planet", "ring")):
        for j, circle in enumerate(("pitch_temperature_k", "max_temperature_k", "flank_mean_temperature_k")):
            ov[(g, circle)] = 330.0 + 10 * i + j
        ov[(g, "tip_radial_displacement_m")] = 1e-6 * (i + 1)
    # the wall each gear's figure is read at: the bore of sun and planet, the ring's outer wall
    ov[("sun", "bore_temperature_k")] = 321.0
    ov[("planet", "bore_temperature_k")] = 322.0
    ov[("ring", "outer_temperature_k")] = 323.0
    dj = np.array([1e-6, -4e-6, 2e-6, 0.5e-6, 0.0, 1e-7, 3e-6])
    ov[("sun_planet", "backlash_change_m")] = dj
    ov[("planet_ring", "stiffness_coupled_n_per_m")] = 7.5e8
    res = make_point(base=1.0, overrides=ov)
    out = report_figures(res, t_oil)
    for i, g in enumerate(("sun", "planet", "ring")):
        for j, w in enumerate(("pitch", "max", "flank_mean")):
            assert out[f"ΔT {g} {w} (K)"] == pytest.approx(330.0 + 10 * i + j - t_oil, abs=1e-12)
        assert out[f"u_r {g} tip (m)"] == 1e-6 * (i + 1)
    assert out["ΔT sun bore (K)"] == pytest.approx(321.0 - t_oil, abs=1e-12)
    assert out["ΔT planet bore (K)"] == pytest.approx(322.0 - t_oil, abs=1e-12)
    assert out["ΔT ring outer (K)"] == pytest.approx(323.0 - t_oil, abs=1e-12)
    assert "ΔT ring bore (K)" not in out and "ΔT sun outer (K)" not in out
    assert out["max |dj_sp| (m)"] == -4e-6      # the signed value of largest magnitude
    assert out["kc_pr (N/m)"] == 7.5e8


def test_a_rise_is_the_difference_from_the_oil_even_a_discrete_undershoot():
    """P1 elements need not keep the discrete maximum principle, so a wall can come out a few mK
    below the oil it convects to: its rise is then negative, T − T_oil, not wrapped round."""
    t_oil = 313.15
    res = make_point(base=1.0, overrides={("sun", "bore_temperature_k"): t_oil - 0.004,
                                          ("ring", "outer_temperature_k"): 2.1 * t_oil})
    out = report_figures(res, t_oil)
    assert out["ΔT sun bore (K)"] == pytest.approx(-0.004, abs=1e-9)
    assert out["ΔT ring outer (K)"] == pytest.approx(1.1 * t_oil, rel=1e-12)  # any rise, however large
