"""validation/sweep_data.py::sweep_dataset on constructed points: a coordinate array that moves
between points is kept per point (``<dim>_values``), and arrays of different lengths (another
mesh at some point) are refused, naming the variable."""
import numpy as np
import pytest

from planetherm.errors import InputError
from planetherm.validation.sweep_data import sweep_dataset
from planetherm.validation.thermal_sweep import ThermalSweep

from fake_chain_results import AXIS_LENGTH, make_point


def test_moving_line_of_action_samples_are_kept_per_point():
    s1 = np.linspace(0.0, 1e-3, AXIS_LENGTH["loa"])
    s2 = s1 + 1e-5  # the second point's samples moved
    pts = (make_point(1.0, overrides={("sun_planet", "position_m"): s1}),
           make_point(2.0, overrides={("sun_planet", "position_m"): s2}))
    ds = sweep_dataset(ThermalSweep("torque", np.array([100.0, 200.0]), pts), fixed=500.0)
    assert "s_sun_planet" not in ds.coords
    np.testing.assert_array_equal(ds["s_sun_planet_values"].values, np.vstack([s1, s2]))
    assert ds["s_sun_planet_values"].dims == ("point", "s_sun_planet")
    assert ds["s_sun_planet_values"].attrs["units"] == "m"
    # points with equal samples (same base): a dimension coordinate instead
    same = (make_point(1.0), make_point(1.0, overrides={("top", "oil_temperature_k"): 5.0}))
    ds2 = sweep_dataset(ThermalSweep("torque", np.array([100.0, 200.0]), same), fixed=500.0)
    assert "s_sun_planet" in ds2.coords and "s_sun_planet_values" not in ds2
    np.testing.assert_array_equal(ds2["oil_temperature_k"].values, [1.0, 5.0])
    # torque sweep: the fixed value is the sun speed (rad/s); rpm = rad/s * 60 / (2 pi)
    np.testing.assert_allclose(ds2["sun_speed_rpm"].values, [500.0 * 60 / (2 * np.pi)] * 2, rtol=1e-15)
    np.testing.assert_array_equal(ds2["sun_torque_n_m"].values, [100.0, 200.0])


def test_arrays_of_different_lengths_are_refused():
    pts = (make_point(1.0), make_point(1.0, lengths={"loa": AXIS_LENGTH["loa"] + 2}))
    with pytest.raises(InputError, match=r"sweep points' sun_planet_position_m = \[\(7,\), \(9,\)\]") as exc:
        sweep_dataset(ThermalSweep("speed", np.array([100.0, 200.0]), pts), fixed=100.0)
    assert exc.value.field == "sweep points' sun_planet_position_m"
    assert exc.value.allowed.startswith("one shape at every point")


def test_axes_without_a_coordinate_field_get_their_documented_coordinates():
    """Stiffness samples are uniform on one mesh period and the Fourier series are numbered from 1
    (MeshResult's docs): sweep_dataset builds those coordinates itself, k/K for k = 0..K−1 and
    1..K, dimensionless ("1"), as no field of the result carries them."""
    pts = (make_point(1.0), make_point(2.0))
    ds = sweep_dataset(ThermalSweep("torque", np.array([100.0, 200.0]), pts), fixed=500.0)
    k = AXIS_LENGTH["stiffness_phase"]
    for mesh in ("sun_planet", "planet_ring"):
        phase = ds.coords[f"stiffness_phase_{mesh}"]
        np.testing.assert_array_equal(phase.values, np.arange(k) / k)
        assert phase.attrs == {"units": "1", "long_name": "mesh-cycle phase of the stiffness samples"}
    for dim in ("stiffness_harmonic", "te_harmonic"):
        coord = ds.coords[dim]
        np.testing.assert_array_equal(coord.values, np.arange(1, AXIS_LENGTH[dim] + 1))
        assert coord.attrs["units"] == "1"
