"""Bifurcation data files without a pipeline: an empty diagram still writes a valid file."""
import math

import numpy as np
import xarray as xr

import planetherm
from planetherm.dynamics import PlanetarySweep, planetary_parameters
from planetherm.dynamics.sweep import BifurcationResult
from planetherm.validation.sweep_data import bifurcation_dataset, write_netcdf


def test_empty_diagram_writes_a_labelled_file_with_its_scales(tmp_path):
    # a thermal diagram whose Ω range the thermal data cut to nothing (thermal_omega = "restrict")
    case = planetherm.load_case()
    p = planetary_parameters(case.gearset, case.material, sun_torque_n_m=100.0, half_backlash_m=47e-6)
    empty = BifurcationResult("omega", np.array([]), "up", np.zeros((0,)), np.array([]), np.array([]), [],
                              np.array([], int), np.zeros((0, 2), int), np.zeros((0, 2, 3)), tuple(p_ for p_ in "ab"))
    path = write_netcdf(bifurcation_dataset(empty, PlanetarySweep(p, "omega"), "omega_study"), tmp_path / "b.nc")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.sizes["omega"] == 0 and ds["strobe"].dims == ("omega", "record", "state")
        # b_c = the given half backlash (the default reference length, dynamics.parameters)
        assert float(ds["characteristic_length_m"]) == 47e-6
        assert all("units" in ds[k].attrs for k in list(ds.data_vars) + list(ds.coords))


def test_half_backlash_of_a_diagram_is_planet_one_s(tmp_path):
    """docs/outputs.md: ``half_backlash_m`` is the system's half backlash b of planet 1 and
    ``half_backlash_dimensionless`` b/b_c; with a different b on every planet the file must carry
    planet 1's (and b_c, set explicitly here, must divide it)."""
    import dataclasses

    case = planetherm.load_case()
    p = planetary_parameters(case.gearset, case.material, sun_torque_n_m=100.0, half_backlash_m=47e-6)
    sp = dataclasses.replace(p.sun_planet, half_backlash_m=(41e-6, 45e-6, 49e-6))
    pr = dataclasses.replace(p.planet_ring, half_backlash_m=(31e-6, 35e-6, 39e-6))
    p = dataclasses.replace(p, sun_planet=sp, planet_ring=pr, reference_length_m=50e-6)
    one = BifurcationResult("omega", np.array([0.5]), "up", np.zeros((1, 2, 8)), np.array([-0.1]),
                            np.array([-0.5]), ["period-1"], np.array([1]), np.zeros((1, 2), int),
                            np.zeros((1, 2, 3)), tuple(f"y{i}" for i in range(8)))
    path = write_netcdf(bifurcation_dataset(one, PlanetarySweep(p, "omega"), "omega_study"), tmp_path / "b.nc")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        np.testing.assert_allclose(ds["half_backlash_m"].values, [[41e-6, 31e-6]], rtol=1e-12)
        np.testing.assert_allclose(ds["half_backlash_dimensionless"].values, [[0.82, 0.62]], rtol=1e-12)
        # the exponent per second from the one per τ = ω_n t: λ_s = λ_τ ω_n, ω_n = √(k̄/m_e) (model.md §9)
        w_n = math.sqrt(p.reference_stiffness / p.equivalent_mass_kg)
        np.testing.assert_allclose(ds["lle_per_s"].values, [-0.1 * w_n], rtol=1e-12, atol=0)
        assert ds["lle_per_s"].attrs["units"] == "1/s"
