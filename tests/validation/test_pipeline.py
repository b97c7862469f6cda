"""End-to-end: `planetherm run --quick`, `compare` and `meshstudy` leave complete artifacts."""
import json

import numpy as np
import pytest

from planetherm.cli import main
from planetherm.validation.claims import CLAIMS
from planetherm.validation.report_html import external_references, referenced_files

# the longest module of the default suite: started first so that, under pytest-xdist, the rest runs
# beside it (tests/conftest.py)
pytestmark = pytest.mark.starts_first


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    assert main(["run", "--quick", "-o", str(out), "--workers", "2"]) == 0
    return out


def test_every_artifact_exists(quick_run):
    for name in ("report.html", "case.toml", "versions.json", "data/thermal_speed.nc", "data/thermal_torque.nc",
                 "data/thermal_speed_dynamics.nc", "data/thermal_torque_rich.nc", "data/run.json"):
        assert (quick_run / name).is_file(), name
    from planetherm.validation.dynamics_stage import SYSTEM_TITLES

    assert len(SYSTEM_TITLES) == 12  # Ω, torque at condition 2's Ω, torque at the rich Ω; original + 3 readings
    for sweep in SYSTEM_TITLES:
        assert (quick_run / "data" / f"bifurcation_{sweep}.nc").is_file()
        assert (quick_run / "figures" / f"bifurcation_{sweep}.png").is_file()
    pngs = list((quick_run / "figures").glob("*.png"))
    assert len(pngs) >= 14
    for p in pngs:  # vector copies of every figure but the raster FE field maps (fe_*)
        assert p.with_suffix(".svg").is_file() != p.name.startswith("fe_"), p.name
    assert not list((quick_run / "data").glob("*.npz"))  # labelled netCDF only


def test_report_references_exist_and_is_offline(quick_run):
    html = quick_run / "report.html"
    refs = referenced_files(html)
    assert len(refs) >= 14
    for ref in refs:
        assert (html.parent / ref).is_file(), ref
    assert external_references(html) == []


def test_claims_table_has_a_verdict_per_claim(quick_run):
    text = (quick_run / "report.html").read_text()
    for c in CLAIMS:
        assert f">{c.id}<" in text
    n_verdicts = sum(text.count(f'class="verdict {k}"') for k in ("holds", "fails", "inconclusive"))
    # one claims table with evidence per reading (study, backlash, physical)
    assert n_verdicts == 3 * len(CLAIMS)


def test_claims_json_has_every_claim_under_every_reading(quick_run):
    # 14 claims × 3 readings; claims that rest on the thermal chain alone (T, D, B) cannot depend
    # on the reading, and "depends_on_reading" is exactly "the three verdicts differ"
    data = json.loads((quick_run / "data" / "claims.json").read_text())
    readings = data["readings"]
    assert set(readings) == {"study", "backlash", "physical"}
    for rd, results in readings.items():
        assert [r["id"] for r in results] == [c.id for c in CLAIMS]
    for i, c in enumerate(CLAIMS):
        verdicts = {readings[rd][i]["verdict"] for rd in readings}
        assert data["depends_on_reading"][c.id] == (len(verdicts) > 1)
        if c.id[0] in "TDB":
            assert len(verdicts) == 1, c.id


@pytest.mark.slow  # a second quick run, 60 s: CI runs it
def test_rerun_resumes_from_cache(quick_run):
    # the second run finds every stage cached: the thermal points are not recomputed
    stamp = {p: p.stat().st_mtime_ns for p in (quick_run / "cache" / "thermal_chain").glob("*.json")}
    assert main(["run", "--quick", "-o", str(quick_run), "--workers", "2"]) == 0
    again = {p: p.stat().st_mtime_ns for p in (quick_run / "cache" / "thermal_chain").glob("*.json")}
    # 3 speeds + 3 torques (the 5000 rpm / 100 N·m point shared by both conditions), 5 speeds that
    # extend the thermal data to Ω_max = 2 (20000 rpm · 1.3^k up to 60920 rpm), 3 torques at the rich
    # Ω, 8 variants of the sensitivity tornado at the reference point, and the case point on the two
    # coarser meshes of the report's mesh-resolution (GCI) row, and the operating maps' thermal grid
    # of 5 speeds (1000, 3000, 7500, 12500, 20000 rpm) × 3 torques less the 2 points at 100 N·m
    # the speed sweep already has, and the 3D model of the report's plane-vs-3D statement (its
    # plane-stress model is the reference point's, its plane-strain model cached apart)
    assert stamp == again and len(stamp) == 5 + 5 + 3 + 8 + 2 + 13 + 1
    assert json.loads((quick_run / "data" / "run.json").read_text())["profile"]["name"] == "quick"


def test_compare_report(tmp_path):
    assert main(["compare", "--size-factor", "3", "--no-3d", "-o", str(tmp_path)]) == 0  # 3D part: test_model3d.py
    html = tmp_path / "compare.html"
    assert html.is_file() and all((tmp_path / r).is_file() for r in referenced_files(html))


def test_meshstudy_report(tmp_path):
    assert main(["meshstudy", "--size-factors", "4,3,2.2", "-o", str(tmp_path)]) == 0
    html = tmp_path / "meshstudy.html"
    text = html.read_text()
    # the Celik et al. (2008) Table 1 layout, one row per key output; the study's numbers are
    # checked against a manufactured sequence of known order in tests/validation/test_meshstudy.py
    from planetherm.validation.meshstudy import KEY_OUTPUTS

    assert "GCI_fine^21 (%)" in text and "asymptotic ratio" in text
    for name in KEY_OUTPUTS:
        assert text.count(name) >= 2  # in the meshes table and in the GCI table
    with np.load(tmp_path / "meshstudy.npz") as d:
        assert np.all(np.diff(d["h_m"]) < 0) and np.all(np.diff(d["elements"]) > 0)
    # the chain results are cached in <output>/cache by default, in cache_dir when one is given
    from planetherm import load_case
    from planetherm.validation.meshstudy import run_meshstudy

    cached = sorted(p.relative_to(tmp_path / "cache") for p in (tmp_path / "cache").rglob("*") if p.is_file())
    assert cached
    again = tmp_path / "again"
    run_meshstudy(load_case(), again, size_factors=(4, 3, 2.2), cache_dir=tmp_path / "cache")
    assert not (again / "cache").exists()
    assert sorted(p.relative_to(tmp_path / "cache") for p in (tmp_path / "cache").rglob("*") if p.is_file()) == cached
    with np.load(tmp_path / "meshstudy.npz") as a, np.load(again / "meshstudy.npz") as b:
        np.testing.assert_array_equal(a["h_m"], b["h_m"])


def test_bad_case_is_a_clean_error(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text("[gearset]\nz_ring = 95\n")
    assert main(["run", str(p), "--quick", "-o", str(tmp_path / "o")]) == 2
    assert "gearset.z_ring = 95 is invalid" in capsys.readouterr().err


@pytest.mark.slow  # 45 s, a whole second quick run; the Dask paths have their own fast tests (tests/dynamics)
def test_quick_run_on_a_dask_cluster_matches_local_processes(tmp_path, quick_run):
    # the same quick run on a loopback Dask cluster gives the same numbers (reproducibility)
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        assert main(["run", "--quick", "-o", str(tmp_path), "--scheduler", cluster.scheduler_address]) == 0
    import xarray as xr

    for name in ("thermal_speed", "thermal_torque"):
        with xr.open_dataset(quick_run / "data" / f"{name}.nc", engine="h5netcdf") as a, \
                xr.open_dataset(tmp_path / "data" / f"{name}.nc", engine="h5netcdf") as b:
            for key in ("sun_pitch_temperature_k", "sun_planet_backlash_change_m", "planet_ring_stiffness_coupled_n_per_m"):
                assert np.array_equal(a[key].values, b[key].values)
    with xr.open_dataset(quick_run / "data" / "bifurcation_omega_physical.nc", engine="h5netcdf") as a, \
            xr.open_dataset(tmp_path / "data" / "bifurcation_omega_physical.nc", engine="h5netcdf") as b:
        assert np.array_equal(a["lle"].values, b["lle"].values) and np.array_equal(a["strobe"].values, b["strobe"].values)


def test_run_folder_fields_open_in_meshio_with_names_and_units(quick_run):
    """fields/: VTU per point of interest and one XDMF time series per gear and condition; the
    names carry their units and the values are what the chain reported (issue 11)."""
    import meshio

    from planetherm.validation.fields import FIELD_UNITS

    index = json.loads((quick_run / "fields" / "fields.json").read_text())
    assert index["units"]["temperature_K"] == "K" and index["units"]["von_mises_stress_Pa"] == "Pa"
    # the run is the plane model: its index says so and lists the plane fields only
    assert index["model"] == "plane" and set(index["units"]) == set(FIELD_UNITS)
    import xarray as xr

    with xr.open_dataset(quick_run / "data" / "thermal_speed.nc", engine="h5netcdf") as d:
        t_max = {g: d[f"{g}_max_temperature_k"].values for g in ("sun", "planet", "ring")}
    for g in ("sun", "planet", "ring"):
        m = meshio.read(quick_run / "fields" / index["points"]["reference"]["files"][g])
        assert set(m.point_data) == set(FIELD_UNITS)
        assert m.point_data["displacement_m"].shape == (len(m.points), 3)
        t = m.point_data["temperature_K"].astype(float)
        # reference point = 5000 rpm, the second of the quick profile's speeds (1000, 5000, 20000)
        assert abs(t.max() - t_max[g][1]) < 1e-3 * t_max[g][1]          # K, float32 storage
        assert np.allclose(m.point_data["temperature_rise_K"], t - 293.15, atol=1e-3)  # T_ref 20 °C (reference.toml)
        s = {k: m.point_data[f"stress_{k}_Pa"].astype(float) for k in ("xx", "yy", "xy", "zz")}
        # von Mises of the plane state with sigma_zz (e.g. Timoshenko & Goodier): labels not swapped
        vm = np.sqrt(0.5 * ((s["xx"] - s["yy"]) ** 2 + (s["yy"] - s["zz"]) ** 2 + (s["zz"] - s["xx"]) ** 2)
                     + 3 * s["xy"] ** 2)
        assert np.allclose(m.point_data["von_mises_stress_Pa"], vm, rtol=1e-4, atol=1e-3 * vm.max())
        with meshio.xdmf.TimeSeriesReader(quick_run / "fields" / f"{g}_speed_sweep.xdmf") as reader:
            points, cells = reader.read_points_cells()
            assert len(points) == len(m.points)
            times = [reader.read_data(k)[0] for k in range(reader.num_steps)]
            assert times == [1000.0, 5000.0, 20000.0]   # rpm, the quick profile's speeds
            _, pd, _ = reader.read_data(2)
            assert abs(float(pd["temperature_K"].max()) - t_max[g][2]) < 1e-3 * t_max[g][2]
    text = (quick_run / "report.html").read_text()
    for stem in ("fe_temperature_maps", "fe_deformed_shapes", "fe_set_temperature"):
        assert f"figures/{stem}.png" in text
    assert "Model validity" in text
    summary = json.loads((quick_run / "data" / "run.json").read_text())["summary"]
    assert any("max temperature" in line for line in summary)
    from planetherm.case import load_case

    assert load_case(quick_run / "case.toml") == load_case()  # the case as used loads back (reference case)
    import os

    mask = os.umask(0o022)
    os.umask(mask)
    # what open() gives (0644 under the usual umask 022), not mkstemp's 0600
    assert (quick_run / "report.html").stat().st_mode & 0o777 == 0o666 & ~mask


def test_run_data_are_labelled_netcdf_that_open_without_planetherm(quick_run):
    """data/*.nc (issue 11): plain xarray + h5netcdf read them with planetherm made unimportable;
    every variable and coordinate has a units attribute; the dimensions are the named ones."""
    import subprocess
    import sys

    code = ("import sys, json; sys.modules['planetherm'] = None\n"  # any import of planetherm now fails
            "import xarray as xr; out = {}\n"
            "for p in sys.argv[1:]:\n"
            "    with xr.open_dataset(p, engine='h5netcdf') as ds:\n"
            "        names = list(ds.data_vars) + list(ds.coords)\n"
            "        out[p] = {'dims': {k: list(ds[k].dims) for k in names},\n"
            "                  'no_units': [k for k in names if 'units' not in ds[k].attrs]}\n"
            "print(json.dumps(out))")
    files = sorted(str(p) for p in (quick_run / "data").glob("*.nc"))
    assert len(files) == 4 + 12 + 4  # four thermal sweeps, twelve bifurcation diagrams, four operating maps
    got = json.loads(subprocess.run([sys.executable, "-c", code, *files], check=True, capture_output=True,
                                    text=True).stdout)
    for path, info in got.items():
        assert info["no_units"] == [], path
        dims = info["dims"]
        if "/thermal_" in path:
            assert dims["sun_max_temperature_k"] == ["point"]
            assert dims["sun_planet_backlash_change_m"] == ["point", "s_sun_planet"]
            assert dims["planet_ring_contact_temperature_k"] == ["point", "s_planet_ring"]
            assert dims["ring_profile_delta_t_k"] == ["point", "radius_ring"]
            assert dims["ring_drive_flank_fe_normal_displacement_m"] == ["point", "flank_radius_ring_drive_flank"]
            assert dims["sun_planet_te_cos_m"] == ["point", "te_harmonic"]
        elif "/operating_map_" in path:
            assert dims["lle_per_period"] == ["torque", "speed"] and dims["impact_code"] == ["torque", "speed", "mesh"]
            assert dims["omega"] == ["speed"] and dims["natural_frequency_rad_per_s"] == []
        else:
            sweep = "omega" if "_omega_" in path else "torque"
            assert dims["lle"] == [sweep] and dims["strobe"] == [sweep, "record", "state"]
            assert dims["impact_code"] == [sweep, "mesh"] and dims["fractions"] == [sweep, "mesh", "contact_state"]
            assert dims["characteristic_length_m"] == [] and dims["natural_frequency_rad_per_s"] == []


def test_thermal_netcdf_coordinates_and_units(quick_run):
    # coordinates against the profile and geometry: the quick profile's speeds (rpm) at the
    # case's condition-1 torque; s from A to E in n_loa = 41 steps (geometry.mesh_geometry)
    import xarray as xr

    from planetherm import load_case
    from planetherm.geometry import mesh_geometry

    case = load_case()
    with xr.open_dataset(quick_run / "data" / "thermal_speed.nc", engine="h5netcdf") as ds:
        assert np.allclose(ds["sun_speed_rpm"].values, [1000.0, 5000.0, 20000.0], rtol=1e-12)
        assert np.allclose(ds["sun_speed_rad_per_s"].values, np.array([1000.0, 5000.0, 20000.0]) * np.pi / 30, rtol=1e-12)
        assert np.all(ds["sun_torque_n_m"].values == case.sweeps.speed_torque_n_m)
        assert ds["sun_speed_rad_per_s"].attrs["units"] == "rad/s" and ds["sun_max_temperature_k"].attrs["units"] == "K"
        assert ds["sun_planet_backlash_change_m"].attrs["units"] == "m"
        assert ds["sun_planet_stiffness_coupled_n_per_m"].attrs["units"] == "N/m"
        for mesh in ("sun_planet", "planet_ring"):
            g = mesh_geometry(case.gearset, mesh)
            s = ds[f"s_{mesh}"]
            assert s.attrs["units"] == "m" and s.size == 41
            assert s.values[0] == pytest.approx(g.s_a_m, rel=1e-12) and s.values[-1] == pytest.approx(g.s_e_m, rel=1e-12)
    with xr.open_dataset(quick_run / "data" / "thermal_torque.nc", engine="h5netcdf") as ds:
        assert np.allclose(ds["sun_torque_n_m"].values, [100.0, 230.0, 360.0], rtol=1e-12)
        assert np.allclose(ds["sun_speed_rad_per_s"].values, case.sweeps.torque_speed_rad_per_s, rtol=1e-12)


def test_dynamics_scales_beside_every_diagram_equal_the_hand_values(quick_run):
    """b_c and ω_n of docs/model.md §9 by hand from the reference case, in every diagram file.

    b_c: the sun–planet half backlash of the cold design. Unshifted gears at the standard centre
    distance: s = p/2 − A_s at the reference circle, and the base-circle backlash
    j_bn = p_b − s_b1 − s_b2 + 2(r_b1 + r_b2) inv α (ISO 21771) reduces to
    j_bn = (A_s,sun + A_s,planet) cos α, so b_c = j_bn / 2 = 0.05 mm · cos 20° = 46.98 µm.
    ω_n = √(k̄/m_e): m_e = m_s m_p/(m_s + m_p), m = I/r_b², I = ½ ρ π b (r⁴ − r_bore⁴) of a disc
    bore → pitch radius (the model's masses, docs/model.md §9), r_b = r cos α; k̄ the cold
    sun–planet cycle-mean mesh stiffness, read from the thermal data file (checked against
    ISO 6336-1 in test_chain_reference_values.py).
    """
    import math

    import xarray as xr

    from planetherm import load_case
    from planetherm.validation.dynamics_stage import SYSTEM_TITLES

    gs, mat = load_case().gearset, load_case().material
    alpha = math.radians(20.0)
    b_c = (0.05e-3 + 0.05e-3) * math.cos(alpha) / 2
    assert b_c == pytest.approx(46.98e-6, rel=1e-3)

    def disc_mass(z, bore_m):
        r = 2.0e-3 * z / 2
        inertia = 0.5 * 7850.0 * math.pi * 30.0e-3 * (r ** 4 - bore_m ** 4)
        return inertia / (r * math.cos(alpha)) ** 2

    m_s, m_p = disc_mass(24, 10.0e-3), disc_mass(36, 14.0e-3)
    m_e = m_s * m_p / (m_s + m_p)
    assert (gs.module_m, gs.face_width_m, mat.density_kg_per_m3) == (2.0e-3, 30.0e-3, 7850.0)  # the values used
    with xr.open_dataset(quick_run / "data" / "thermal_speed.nc", engine="h5netcdf") as ds:
        k_cold = ds["sun_planet_stiffness_cold_n_per_m"].values
    assert np.allclose(k_cold, k_cold[0], rtol=1e-12)  # cold: the same at every operating point
    w_n = math.sqrt(k_cold[0] / m_e)
    maps = [f"operating_map_{m}" for m in ("original", "study", "backlash", "physical")]
    for name in list(SYSTEM_TITLES) + maps:
        stem = name if name.startswith("operating_map") else f"bifurcation_{name}"
        with xr.open_dataset(quick_run / "data" / f"{stem}.nc", engine="h5netcdf") as ds:
            assert float(ds["characteristic_length_m"]) == pytest.approx(b_c, rel=1e-9), name
            assert float(ds["equivalent_mass_kg"]) == pytest.approx(m_e, rel=1e-9), name
            assert float(ds["natural_frequency_rad_per_s"]) == pytest.approx(w_n, rel=1e-9), name
            assert float(ds["force_scale_n"]) == pytest.approx(k_cold[0] * b_c, rel=1e-9)
            if name in maps:  # Ω of each map column from its sun speed: Ω = z_r ω_s/((1 + z_r/z_s) ω_n)
                assert np.allclose(ds["omega"].values, ds["speed"].values * 96 / (1 + 96 / 24) / w_n, rtol=1e-9)
                continue
            assert ds.attrs["characteristic_length_m"] == pytest.approx(b_c, rel=1e-9)
            assert np.allclose(ds["lle_per_s"].values, ds["lle"].values * w_n, rtol=1e-12, equal_nan=True)
            if name.startswith("omega_"):
                # Ω → sun speed: ω_s = Ω ω_n (1 + z_r/z_s)/z_r (model.md §1, §9)
                om = ds["omega"].values
                assert np.allclose(ds["sun_speed_rad_per_s"].values, om * w_n * (1 + 96 / 24) / 96, rtol=1e-9)
            if name.endswith("_original"):  # the original system keeps the cold half backlash b_c
                assert np.allclose(ds["half_backlash_dimensionless"].values[:, 0], 1.0, rtol=1e-9)
            # every system: b / b_c with the hand value of b_c (the thermal readings' b differs from b_c)
            assert np.allclose(ds["half_backlash_dimensionless"].values, ds["half_backlash_m"].values / b_c, rtol=1e-9)


def test_report_states_the_plane_model_against_3d(quick_run):
    # the values of the section are tested in test_plane_vs_3d.py; here: the run hooks it in
    html = (quick_run / "report.html").read_text()
    assert "Plane model against 3D at the reference point" in html
    assert "D1 judged against" in html and "3D sector chain" in html
    # and the printed summary states its largest error, the one of the report's flank table
    import re

    summary = json.loads((quick_run / "data" / "run.json").read_text())["summary"]
    line = next(x for x in summary if "plane stress against 3D" in x)
    stated = float(re.search(r"at most ([0-9.]+) %", line).group(1))
    table = html[html.index('<h2 id="plane-model-against-3d'):]
    table = table[table.index("<tbody>"):table.index("</table>")]
    rows = [re.findall(r"<td[^>]*>([^<]*)</td>", r) for r in re.findall(r"<tr>(.*?)</tr>", table)]
    cells = [r[5] for r in rows]  # column "plane stress max (%)"
    assert cells and stated == pytest.approx(max(float(c.replace("−", "-")) for c in cells), abs=0.006)
