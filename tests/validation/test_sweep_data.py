"""Bifurcation data files without a pipeline: an empty diagram still writes a valid file."""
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
