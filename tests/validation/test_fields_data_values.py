"""Full values of what a run leaves for the user: the FE field files (validation/fields.py), the
flat cache form and attribute paths of a chain result (validation/chain_result.py) and the labelled
netCDF datasets of sweeps and bifurcation diagrams (validation/sweep_data.py).

Every input is a small hand-made stand-in (no FE, no gmsh, no integration); every reference value
is written out by hand from the inputs, a unit conversion (rpm = rad/s · 30/π) or a definition
quoted from the module notes (ω_n = √(k̄/m_e), force scale k̄ b_c, b/b_c, λ_s = λ_τ ω_n).
"""
import json
import math
from types import SimpleNamespace

import meshio
import numpy as np
import pytest
import xarray as xr

import planetherm
from planetherm.case import OperatingPoint
from planetherm.dynamics.sweep import BifurcationResult
from planetherm.validation import chain_result as cr
from planetherm.validation import fields
from planetherm.validation.cache import Cache
from planetherm.validation.fields import FieldSink, load_fields, mid_plane, store_fields, write_run_fields
from planetherm.validation.sweep_data import bifurcation_dataset, sweep_dataset, write_netcdf
from planetherm.validation.thermal_chain import ChainSettings
from planetherm.validation.thermal_sweep import ThermalSweep, field_key

from fake_chain_results import make_point

# rpm → rad/s at π/30 rad/s per rpm
W1000, W3000, W5000, W20000 = 1000 * math.pi / 30, 3000 * math.pi / 30, 5000 * math.pi / 30, 20000 * math.pi / 30

# fields.py module notes: the field names and their units (plane model; the 3D model adds two shears)
UNITS_PLANE = {"temperature_K": "K", "temperature_rise_K": "K", "displacement_m": "m", "stress_xx_Pa": "Pa",
               "stress_yy_Pa": "Pa", "stress_xy_Pa": "Pa", "stress_zz_Pa": "Pa", "von_mises_stress_Pa": "Pa"}
UNITS_3D = {**UNITS_PLANE, "stress_yz_Pa": "Pa", "stress_xz_Pa": "Pa"}


# --- fields.py: stand-ins of the FE solutions ------------------------------------------------------

def _solution(temps, u, stress, p, t, nv, t_ref=293.15):
    """(heat, elastic) stand-ins: nodal values, t_ref and a mesh whose first nv columns of p are vertices."""
    mesh = SimpleNamespace(nvertices=nv, p=np.asarray(p, float), t=np.asarray(t))
    heat = SimpleNamespace(nodal_temperature=np.asarray(temps, float), mesh=mesh)
    elastic = SimpleNamespace(t_ref=t_ref, nodal_displacement=np.asarray(u, float), nodal_stress=lambda: stress)
    return heat, elastic


class DictCache:
    """In-memory stand-in of validation.cache.Cache (enabled, key, load, store); records each store's stage."""

    enabled = True

    def __init__(self):
        self.entries, self.stored = {}, []

    def key(self, stage, inputs, version=0):
        return f"{stage}|{version}|{inputs!r}"

    def load(self, stage, key):
        entry = self.entries.get((stage, key))
        return None if entry is None else dict(entry)

    def store(self, stage, key, result):
        self.stored.append(stage)
        self.entries[(stage, key)] = dict(result)


def test_field_units_are_the_documented_names_and_units():
    assert fields.FIELD_UNITS == UNITS_PLANE
    assert fields.FIELD_UNITS_3D == UNITS_3D
    assert fields.GEARS == ("sun", "planet", "ring")


def test_field_arrays_of_a_3d_width_view_keep_u_z_and_name_all_seven_stresses():
    """A 3D model's width views carry their solution in ``solution``; u is (3, n): u_z is kept (not
    zeroed as in the plane model), every stress takes its documented name, all as float32."""
    stress = {"sxx": [1e6, 2e6], "syy": [3e6, 4e6], "sxy": [5e6, 6e6], "szz": [7e6, 8e6], "syz": [9e6, 1e7],
              "sxz": [1.1e7, 1.2e7], "von_mises": [1.3e7, 1.4e7]}
    heat = SimpleNamespace(solution=SimpleNamespace(nodal_temperature=np.array([300.5, 310.25])))
    u = np.array([[1e-6, 2e-6], [3e-6, 4e-6], [5e-6, 6e-6]])  # rows u_x, u_y, u_z
    elastic = SimpleNamespace(solution=SimpleNamespace(t_ref=293.15, nodal_displacement=u, nodal_stress=lambda: stress))
    f = fields.field_arrays(heat, elastic)
    assert set(f) == set(UNITS_3D)
    assert all(v.dtype == np.float32 for v in f.values())
    np.testing.assert_array_equal(f["temperature_K"], np.float32([300.5, 310.25]))
    # rise above the strain-free temperature t_ref = 293.15 K
    np.testing.assert_allclose(f["temperature_rise_K"], [300.5 - 293.15, 310.25 - 293.15], rtol=1e-6)
    np.testing.assert_array_equal(f["displacement_m"], np.float32([[1e-6, 3e-6, 5e-6], [2e-6, 4e-6, 6e-6]]))
    for short, name in (("sxx", "stress_xx_Pa"), ("syy", "stress_yy_Pa"), ("sxy", "stress_xy_Pa"),
                        ("szz", "stress_zz_Pa"), ("syz", "stress_yz_Pa"), ("sxz", "stress_xz_Pa"),
                        ("von_mises", "von_mises_stress_Pa")):
        np.testing.assert_array_equal(f[name], np.float32(stress[short]))


def test_field_sink_keeps_only_the_vertices_and_names_the_cells_by_type():
    """Plane mesh with 3 vertices and 2 further (higher-order) nodes in p: points_m holds the
    vertices only; triangles as int64 (n, 3); a tetra mesh is stored under "tetra"; no copies: as is."""
    sink = FieldSink()
    p = [[0.02, 0.03, 0.025, 0.9, 0.8], [0.0, 0.0, 0.005, 0.9, 0.8]]  # 2 × 5, last two not vertices
    stress = {k: np.array([1.0, 2.0, 3.0]) * (j + 1) for j, k in enumerate(("sxx", "syy", "sxy", "szz", "von_mises"))}
    heat, elastic = _solution([350.0, 351.0, 352.0], [[1e-6, 2e-6, 3e-6], [4e-6, 5e-6, 6e-6]], stress, p,
                              [[0], [1], [2]], nv=3)
    sink("sun", heat, elastic, None)
    m = sink.meshes["sun"]
    assert set(m) == {"points_m", "triangles"}
    np.testing.assert_array_equal(m["points_m"], [[0.02, 0.0], [0.03, 0.0], [0.025, 0.005]])
    np.testing.assert_array_equal(m["triangles"], [[0, 1, 2]])
    assert m["triangles"].dtype == np.int64
    assert set(sink.arrays) == {f"sun.{name}" for name in UNITS_PLANE}
    np.testing.assert_array_equal(sink.arrays["sun.temperature_K"], [350.0, 351.0, 352.0])
    np.testing.assert_array_equal(sink.arrays["sun.stress_xy_Pa"], [3.0, 6.0, 9.0])
    # 3D: 4 vertices, one tetrahedron
    p3 = [[0.0, 0.01, 0.0, 0.0], [0.0, 0.0, 0.01, 0.0], [0.0, 0.0, 0.0, 0.01]]
    stress3 = {k: np.zeros(4) for k in ("sxx", "syy", "sxy", "szz", "syz", "sxz", "von_mises")}
    heat, elastic = _solution([300.0] * 4, np.zeros((3, 4)), stress3, p3, [[0], [1], [2], [3]], nv=4)
    sink("ring", heat, elastic, None)
    assert set(sink.meshes["ring"]) == {"points_m", "tetra"}
    np.testing.assert_array_equal(sink.meshes["ring"]["points_m"], np.transpose(p3))
    np.testing.assert_array_equal(sink.meshes["ring"]["tetra"], [[0, 1, 2, 3]])


def test_field_sink_turns_round_only_the_gears_with_sector_copies():
    """copies = {"planet": 2}: the planet's sector and its copy turned by π (x, y → −x, −y; the
    displacement likewise, T repeated, the triangles of copy 1 offset by 3 nodes); the sun (no
    entry: one copy) as given."""
    sink = FieldSink(copies={"planet": 2})
    p = [[0.02, 0.03, 0.025], [0.0, 0.0, 0.005]]
    u = [[1e-6, 2e-6, 3e-6], [4e-6, 5e-6, 6e-6]]
    stress = {k: np.array([1e6, 2e6, 3e6]) for k in ("sxx", "syy", "sxy", "szz", "von_mises")}
    for gear in ("sun", "planet"):
        heat, elastic = _solution([350.0, 351.0, 352.0], u, stress, p, [[0], [1], [2]], nv=3)
        sink(gear, heat, elastic, None)
    np.testing.assert_array_equal(sink.meshes["sun"]["points_m"], np.transpose(p))
    np.testing.assert_array_equal(sink.meshes["sun"]["triangles"], [[0, 1, 2]])
    assert sink.arrays["sun.temperature_K"].shape == (3,)
    pts = sink.meshes["planet"]["points_m"]
    np.testing.assert_allclose(pts, [[0.02, 0.0], [0.03, 0.0], [0.025, 0.005],
                                     [-0.02, 0.0], [-0.03, 0.0], [-0.025, -0.005]], rtol=0, atol=1e-17)
    np.testing.assert_array_equal(sink.meshes["planet"]["triangles"], [[0, 1, 2], [3, 4, 5]])
    np.testing.assert_array_equal(sink.arrays["planet.temperature_K"], [350.0, 351.0, 352.0] * 2)
    np.testing.assert_allclose(sink.arrays["planet.displacement_m"],
                               [[1e-6, 4e-6, 0], [2e-6, 5e-6, 0], [3e-6, 6e-6, 0],
                                [-1e-6, -4e-6, 0], [-2e-6, -5e-6, 0], [-3e-6, -6e-6, 0]], rtol=1e-6, atol=1e-20)


def test_mesh_inputs_key_the_mesh_by_gear_set_size_order_sector_and_3d_extrusion():
    case = SimpleNamespace(gearset="G")
    # settings without ``sector`` or ``model`` (older settings): a sector model, plane
    assert fields._mesh_inputs(case, SimpleNamespace(size_factor=2.0, order=1)) == {
        "gearset": "G", "size_factor": 2.0, "order": 1, "sector": True}
    assert fields._mesh_inputs(case, SimpleNamespace(size_factor=2.0, order=2, sector=False, model="plane",
                                                     layers=6)) == {
        "gearset": "G", "size_factor": 2.0, "order": 2, "sector": False}
    assert fields._mesh_inputs(case, SimpleNamespace(size_factor=2.0, order=1, sector=True, model="3d",
                                                     layers=6)) == {
        "gearset": "G", "size_factor": 2.0, "order": 1, "sector": True, "model": "3d", "layers": 6}


def _plane_sink(offset):
    """Sink of the three gears on a plane mesh of 3 vertices (values offset per sink)."""
    sink = FieldSink()
    for i, g in enumerate(("sun", "planet", "ring")):
        temps = [offset + 10 * i, offset + 10 * i + 1, offset + 10 * i + 2]
        stress = {k: np.array([1e6, 2e6, 3e6]) * (j + 1)
                  for j, k in enumerate(("sxx", "syy", "sxy", "szz", "von_mises"))}
        p = [[0.02 * (i + 1), 0.03 * (i + 1), 0.025 * (i + 1)], [0.0, 0.0, 0.005]]
        heat, elastic = _solution(temps, [[1e-6, 2e-6, 3e-6], [4e-6, 5e-6, 6e-6]], stress, p, [[0], [1], [2]], nv=3)
        sink(g, heat, elastic, None)
    return sink


def test_stored_plane_fields_load_back_with_z_zero_and_the_mesh_stored_once():
    case, settings, cache = SimpleNamespace(gearset="G"), SimpleNamespace(size_factor=4.0, order=1), DictCache()
    store_fields(cache, "key-1", case, settings, _plane_sink(350.0))
    store_fields(cache, "key-2", case, settings, _plane_sink(400.0))
    assert cache.stored == [fields.MESH_STAGE, fields.FIELDS_STAGE, fields.FIELDS_STAGE]  # the mesh once
    out = load_fields(cache, "key-2", case, settings)
    assert list(out) == ["sun", "planet", "ring"]
    points, cells, data = out["planet"]
    # the planet's 3 vertices (x scaled by 2) with z = 0 appended
    np.testing.assert_array_equal(points, [[0.04, 0.0, 0.0], [0.06, 0.0, 0.0], [0.05, 0.005, 0.0]])
    np.testing.assert_array_equal(cells, [[0, 1, 2]])
    assert list(data) == list(UNITS_PLANE)  # the stored fields, in the documented order
    np.testing.assert_array_equal(data["temperature_K"], [410.0, 411.0, 412.0])  # key-2's values, planet + 10
    np.testing.assert_allclose(data["temperature_rise_K"], [410.0 - 293.15, 411.0 - 293.15, 412.0 - 293.15], rtol=1e-6)
    np.testing.assert_array_equal(data["stress_zz_Pa"], [4e6, 8e6, 1.2e7])  # szz: 4th name, × 4
    np.testing.assert_array_equal(data["von_mises_stress_Pa"], [5e6, 1e7, 1.5e7])
    assert load_fields(cache, "key-1", case, settings)["sun"][2]["temperature_K"][0] == 350.0


def test_stored_3d_fields_load_back_as_tetrahedra_with_their_points_unchanged():
    case, cache = SimpleNamespace(gearset="G"), DictCache()
    settings = SimpleNamespace(size_factor=4.0, order=1, sector=True, model="3d", layers=2)
    sink = FieldSink()
    p3 = [[0.0, 0.01, 0.0, 0.0], [0.0, 0.0, 0.01, 0.0], [0.0, 0.0, 0.0, 0.01]]
    stress = {k: np.full(4, 1e6 * (j + 1))
              for j, k in enumerate(("sxx", "syy", "sxy", "szz", "syz", "sxz", "von_mises"))}
    for g in ("sun", "planet", "ring"):
        heat, elastic = _solution([300.0, 301.0, 302.0, 303.0], np.full((3, 4), 1e-6), stress, p3,
                                  [[0], [1], [2], [3]], nv=4)
        sink(g, heat, elastic, None)
    store_fields(cache, "k", case, settings, sink)
    points, cells, data = load_fields(cache, "k", case, settings)["ring"]
    np.testing.assert_array_equal(points, np.transpose(p3))
    np.testing.assert_array_equal(cells, [[0, 1, 2, 3]])
    assert list(data) == list(UNITS_3D)
    np.testing.assert_array_equal(data["stress_yz_Pa"], [5e6] * 4)
    np.testing.assert_array_equal(data["stress_xz_Pa"], [6e6] * 4)
    # the same fields under plane settings: another mesh key, no mesh stored under it
    assert load_fields(cache, "k", case, SimpleNamespace(size_factor=4.0, order=1, sector=True)) is None


def test_load_fields_is_none_when_the_fields_or_the_mesh_are_missing():
    case, settings, cache = SimpleNamespace(gearset="G"), SimpleNamespace(size_factor=4.0, order=1), DictCache()
    store_fields(cache, "key-1", case, settings, _plane_sink(350.0))
    assert load_fields(cache, "key-1", case, settings) is not None
    assert load_fields(cache, "other-key", case, settings) is None  # the mesh is there, the fields are not
    # the fields are there, the mesh (of another size factor) is not
    assert load_fields(cache, "key-1", case, SimpleNamespace(size_factor=2.0, order=1)) is None


def test_mid_plane_leaves_plane_fields_as_they_are():
    pts, tri, data = np.zeros((3, 3)), np.array([[0, 1, 2]]), {"temperature_K": np.ones(3)}
    out = mid_plane({"sun": (pts, tri, data)})
    assert out["sun"][0] is pts and out["sun"][1] is tri and out["sun"][2] is data


def test_mid_plane_picks_the_layer_nearest_half_width_and_every_triangle_in_it():
    """Layers z = 0, 4, 5.5, 6, 10 mm (unequal): half width 5 mm, nearest layer 5.5 mm (0.5 mm away;
    4 mm is 1 mm away). Six nodes per layer, node j of layer L at index 6 L + j; the mid layer's
    nodes 12..17 become 0..5. Four tetrahedra each have a face in that layer, the off-layer node at
    local position 3, 2, 1, 0 in turn; a fifth touches the layer along an edge only, a sixth lies
    in layer 0. The triangles come out once each, rows sorted, counter-clockwise seen from +z:
    (1, 2, 3) and (3, 4, 5) run clockwise in xy (signed area −0.5e-4 m² by hand) and are turned."""
    z_layers = [0.0, 0.004, 0.0055, 0.006, 0.010]
    xy = [(0.0, 0.0), (0.01, 0.0), (0.0, 0.01), (0.01, 0.01), (0.0, 0.02), (0.01, 0.02)]
    pts = np.array([[x, y, z] for z in z_layers for x, y in xy])
    tets = np.array([[14, 12, 13, 6],     # face (14, 12, 13) = local (2, 0, 1)
                     [13, 15, 20, 14],    # face (13, 15, 14) = local (1, 3, 2)
                     [16, 26, 14, 15],    # face (16, 14, 15) = local (4, 2, 3)
                     [8, 17, 15, 16],     # face (17, 15, 16) = local (5, 3, 4)
                     [12, 17, 6, 24],     # two nodes on the layer: no face there
                     [0, 1, 2, 3]])       # layer 0
    temps = 300.0 + np.arange(30.0)
    disp = np.column_stack([np.arange(30.0), 2 * np.arange(30.0), 3 * np.arange(30.0)]) * 1e-6
    p2, tri, d2 = mid_plane({"sun": (pts, tets, {"temperature_K": temps, "displacement_m": disp})})["sun"]
    np.testing.assert_array_equal(p2, [[x, y, 0.0055] for x, y in xy])
    np.testing.assert_array_equal(tri, [[0, 1, 2], [1, 3, 2], [2, 3, 4], [3, 5, 4]])
    np.testing.assert_array_equal(d2["temperature_K"], 300.0 + np.arange(12.0, 18.0))
    np.testing.assert_array_equal(d2["displacement_m"], disp[12:18])


# --- fields.py: write_run_fields -----------------------------------------------------------------

def _mesh(model, scale):
    if model == "plane":  # a square in two triangles
        return {"points_m": scale * np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]),
                "triangles": np.array([[0, 1, 2], [0, 2, 3]])}
    return {"points_m": scale * np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0],
                                          [1.0, 1.0, 1.0]]),
            "tetra": np.array([[0, 1, 2, 3], [1, 2, 3, 4]])}


GEAR_OFFSET = {"sun": 0.0, "planet": 0.25, "ring": 0.5}


def _tagged_sink(model, tag):
    """Fields of one operating point: T = tag + gear offset + node index (K), u = tag·1e-8 m in x."""
    sink = FieldSink()
    for i, g in enumerate(("sun", "planet", "ring")):
        mesh = _mesh(model, 0.01 * (i + 1))
        n = len(mesh["points_m"])
        sink.meshes[g] = mesh
        sink.arrays[f"{g}.temperature_K"] = np.float32(tag + GEAR_OFFSET[g] + np.arange(n))
        sink.arrays[f"{g}.displacement_m"] = np.float32(np.column_stack([np.full(n, tag * 1e-8), np.zeros(n),
                                                                          np.zeros(n)]))
        if model == "3d":
            sink.arrays[f"{g}.stress_yz_Pa"] = np.float32(np.full(n, tag * 1e3))
    return sink


@pytest.mark.parametrize("model", ["plane", "3d"])
def test_run_fields_files_index_and_series_hold_each_points_values(tmp_path, model):
    """Speed sweep 1000, 5000, 20000 rpm at the case's 100 N·m; torque sweep 180, 360 N·m at the
    case's 5000 rpm; cached: the speed points (T tags 310, 320, 330 K) and 360 N·m (340 K), not 180 N·m.
    Points of interest: reference 5000 rpm 100 N·m, highest speed 20000 rpm, highest torque 360 N·m."""
    case = planetherm.load_case()
    sw = case.sweeps
    assert (sw.speed_torque_n_m, sw.torque_speed_rad_per_s) == (100.0, pytest.approx(W5000, rel=1e-15))
    settings = ChainSettings(size_factor=4.0, model=model, layers=2)
    cache = Cache(tmp_path / "cache")
    ops = {310.0: OperatingPoint(W1000, 100.0), 320.0: OperatingPoint(W5000, 100.0),
           330.0: OperatingPoint(W20000, 100.0), 340.0: OperatingPoint(sw.torque_speed_rad_per_s, 360.0)}
    for tag, op in ops.items():
        store_fields(cache, field_key(case, op, settings, cache), case, settings, _tagged_sink(model, tag))
    speed_sweep = ThermalSweep("speed", np.array([W1000, W5000, W20000]), ())
    torque_sweep = ThermalSweep("torque", np.array([180.0, 360.0]), ())
    out = write_run_fields(case, settings, cache, speed_sweep, torque_sweep, tmp_path)
    assert out["missing"] == ["5000rpm_180Nm"]
    labels = ("5000rpm_100Nm", "20000rpm_100Nm", "5000rpm_360Nm")
    vtu = [f"{g}_{lab}.vtu" for lab in labels for g in ("sun", "planet", "ring")]
    xdmf = [f"{g}_{v}_sweep.xdmf" for v in ("speed", "torque") for g in ("sun", "planet", "ring")]
    assert [p.name for p in out["files"]] == vtu + xdmf
    assert all(p.is_file() for p in out["files"])

    # the reference point's fields: the 320 K tag, points with z = 0 in the plane model
    points, cells, data = out["reference"]["sun"]
    mesh = _mesh(model, 0.01)
    want_points = np.column_stack([mesh["points_m"], np.zeros(4)]) if model == "plane" else mesh["points_m"]
    np.testing.assert_array_equal(points, want_points)
    np.testing.assert_array_equal(cells, mesh["triangles" if model == "plane" else "tetra"])
    np.testing.assert_array_equal(data["temperature_K"], 320.0 + np.arange(len(want_points)))

    index = json.loads((tmp_path / "fields" / "fields.json").read_text())
    assert index["units"] == (UNITS_PLANE if model == "plane" else UNITS_3D)
    assert index["coordinates"] == "m" and index["model"] == model
    assert list(index["points"]) == ["reference", "highest speed", "highest torque"]
    for name, lab, rpm, torque in (("reference", labels[0], 5000.0, 100.0),
                                   ("highest speed", labels[1], 20000.0, 100.0),
                                   ("highest torque", labels[2], 5000.0, 360.0)):
        entry = index["points"][name]
        assert entry["speed_rpm"] == pytest.approx(rpm, rel=1e-12) and entry["torque_n_m"] == torque
        assert entry["files"] == {g: f"{g}_{lab}.vtu" for g in ("sun", "planet", "ring")}
    series = index["series"]
    assert list(series) == ["speed", "torque"]
    assert series["speed"]["time"] == "sun speed (rpm)"
    assert series["speed"]["values"] == pytest.approx([1000.0, 5000.0, 20000.0], rel=1e-12)
    assert series["torque"] == {"time": "sun torque (N·m)", "values": [360.0],
                                "files": {g: f"{g}_torque_sweep.xdmf" for g in ("sun", "planet", "ring")}}
    assert series["speed"]["files"] == {g: f"{g}_speed_sweep.xdmf" for g in ("sun", "planet", "ring")}

    # the VTU of the highest speed, planet: the 330 K tag + the planet's 0.25 K
    cell_type = "triangle" if model == "plane" else "tetra"
    m = meshio.read(tmp_path / "fields" / "planet_20000rpm_100Nm.vtu")
    pm = _mesh(model, 0.02)
    np.testing.assert_allclose(m.points[:, :pm["points_m"].shape[1]], pm["points_m"], rtol=1e-15)
    np.testing.assert_array_equal(m.cells_dict[cell_type], pm["triangles" if model == "plane" else "tetra"])
    n = len(pm["points_m"])
    np.testing.assert_array_equal(m.point_data["temperature_K"], 330.25 + np.arange(n))
    np.testing.assert_allclose(m.point_data["displacement_m"][:, 0], [330e-8] * n, rtol=1e-6)
    assert set(m.point_data) == ({"temperature_K", "displacement_m"} | ({"stress_yz_Pa"} if model == "3d" else set()))

    # the time series of the ring over speed: times in rpm, one step per cached point
    with meshio.xdmf.TimeSeriesReader(tmp_path / "fields" / "ring_speed_sweep.xdmf") as reader:
        _, cells = reader.read_points_cells()
        assert cells[0].type == cell_type
        steps = [reader.read_data(k) for k in range(reader.num_steps)]
    assert [t for t, _, _ in steps] == pytest.approx([1000.0, 5000.0, 20000.0], rel=1e-12)
    for (_, pd, _), tag in zip(steps, (310.0, 320.0, 330.0)):
        np.testing.assert_array_equal(pd["temperature_K"], tag + 0.5 + np.arange(n))
    with meshio.xdmf.TimeSeriesReader(tmp_path / "fields" / "sun_torque_sweep.xdmf") as reader:
        reader.read_points_cells()
        assert reader.num_steps == 1
        t, pd, _ = reader.read_data(0)
    assert t == 360.0
    np.testing.assert_array_equal(pd["temperature_K"], 340.0 + np.arange(n))


# --- chain_result.py -----------------------------------------------------------------------------

def test_flat_form_is_format_3_with_every_set_quantity_under_its_template_key():
    """make_point sets every required quantity, the circles of each gear and the ring's held
    displacement: 3 top + 4 reference + 3 × 15 gear + (4 flanks × 4 + 1) flank + 2 × 30 mesh = 129
    quantities, plus chain_result_format = 3 (chain_result.py: 3 = first typed form)."""
    p = make_point(2.0)
    flat = cr.to_flat(p)
    assert flat["chain_result_format"] == 3 and cr.FLAT_FORMAT == 3
    assert len(flat) == 130
    assert flat["iterations"] == 3 and flat["oil_temperature_k"] == 2.0 and flat["T_assembly_k"] == 2.0
    assert flat["T_sun_pitch"] == 2.0 and flat["T_ring_root"] == 2.0 and flat["T_planet_bore"] == 2.0
    assert flat["heat_rate_planet_planet_ring_w"] == 2.0 and flat["km_cold_sp"] == 2.0
    assert flat["te_separated_pr"] is False
    # arrays: base · (1 + linspace(0, 1, k)) with k = 6 flank samples, 9 TE samples
    np.testing.assert_array_equal(flat["an_held_dn_ring_drive_flank"], [2.0, 2.4, 2.8, 3.2, 3.6, 4.0])
    np.testing.assert_array_equal(flat["te_pr"], 2.0 * (1.0 + np.arange(9) / 8))
    for absent in ("T_ring_bore", "T_sun_root", "an_held_dn_sun_drive_flank", "fe_dn_mid_ring_drive_flank",
                   "fe3d_seconds_sun", "fe3d_nodes_planet"):
        assert absent not in flat


def test_from_flat_rebuilds_every_leaf_and_an_integer_iteration_count():
    p = make_point(2.0)
    flat = dict(cr.to_flat(p), iterations=3.0)  # as a JSON scalar comes back from the cache
    back = cr.from_flat(flat)
    assert back.iterations == 3 and type(back.iterations) is int
    want, got = dict(cr.leaves(p)), dict(cr.leaves(back))
    assert got.keys() == want.keys()
    for path, v in want.items():
        assert np.array_equal(got[path], v), path
    assert [(f.gear, f.flank, f.mesh) for f in back.gears["planet"].loaded_flanks.values()] == [
        ("planet", "drive_flank", "sun_planet"), ("planet", "coast_flank", "planet_ring")]
    # another chain's loaded flanks: only those are built
    one = cr.from_flat(flat, {"sun": {}, "planet": {"coast_flank": "planet_ring"}, "ring": {}})
    assert list(one.gears["planet"].loaded_flanks) == ["coast_flank"] and one.gears["sun"].loaded_flanks == {}


def test_leaves_name_each_quantity_by_its_attribute_path():
    p = make_point(2.0, overrides={("reference", "housing_temperature_k"): 310.0,
                                   ("planet_ring", "te_mean_m"): -1e-6})
    paths = dict(cr.leaves(p))
    assert len(paths) == 129  # as in the flat form, without its format entry
    assert paths["iterations"] == 3
    assert paths["reference.housing_temperature_k"] == 310.0
    assert paths["gears['sun'].max_temperature_k"] == 2.0
    assert paths["meshes['planet_ring'].te_mean_m"] == -1e-6
    held = "gears['ring'].loaded_flanks['drive_flank'].analytic_held_normal_displacement_m"
    np.testing.assert_array_equal(paths[held], [2.0, 2.4, 2.8, 3.2, 3.6, 4.0])
    assert "gears['sun'].root_temperature_k" not in paths  # None: not a leaf


def test_mesh_short_names_and_circle_temperatures_pick_their_own_values():
    ov = {("sun", "pitch_temperature_k"): 301.0, ("sun", "max_temperature_k"): 302.0,
          ("sun", "flank_mean_temperature_k"): 303.0, ("sun", "base_temperature_k"): 304.0,
          ("sun", "bore_temperature_k"): 305.0, ("ring", "root_temperature_k"): 306.0,
          ("ring", "outer_temperature_k"): 307.0}
    p = make_point(overrides=ov)
    assert p.mesh("sp") is p.meshes["sun_planet"] and p.mesh("pr") is p.meshes["planet_ring"]
    sun, ring = p.gears["sun"], p.gears["ring"]
    assert [sun.circle_temperature_k(w) for w in ("pitch", "max", "flank_mean", "base", "bore")] == [
        301.0, 302.0, 303.0, 304.0, 305.0]
    assert [ring.circle_temperature_k(w) for w in ("root", "outer")] == [306.0, 307.0]
    r, t = sun.flank_temperature("drive_flank")
    assert r is sun.drive_flank_radius_m and t is sun.drive_flank_temperature_k


# --- sweep_data.py: sweep_dataset ----------------------------------------------------------------

def _two_points():
    """Two points of equal samples (base 1) whose values differ where overridden; the second point's
    sun drive-flank samples moved by 0.1 mm (another mesh there)."""
    second = {("top", "oil_temperature_k"): 350.0, ("sun", "profile_delta_t_k"): np.array([5.0, 4.0, 3.0, 2.0, 1.0]),
              ("sun", "drive_flank_radius_m"): np.array([1.0, 4 / 3, 5 / 3, 2.0]) + 1e-4,
              ("ring.drive_flank", "fe_normal_displacement_m"): np.arange(6) * 1e-6,
              ("planet_ring", "te_m"): np.arange(9) * -1e-7, ("sun", "bore_temperature_k"): None}
    return make_point(1.0), make_point(1.0, overrides=second)


def test_speed_sweep_dataset_values_dims_and_labels():
    ds = sweep_dataset(ThermalSweep("speed", np.array([W1000, W3000]), _two_points()), fixed=150.0)
    # the point coordinates: rad/s, rpm = rad/s · 30/π, and the fixed torque
    c = ds.coords
    np.testing.assert_array_equal(c["sun_speed_rad_per_s"].values, [W1000, W3000])
    np.testing.assert_allclose(c["sun_speed_rpm"].values, [1000.0, 3000.0], rtol=1e-14)
    np.testing.assert_array_equal(c["sun_torque_n_m"].values, [150.0, 150.0])
    assert c["sun_speed_rad_per_s"].attrs == {"units": "rad/s", "long_name": "sun speed"}
    assert c["sun_speed_rpm"].attrs == {"units": "rpm", "long_name": "sun speed"}
    assert c["sun_torque_n_m"].attrs == {"units": "N m", "long_name": "sun torque"}
    assert c["sun_speed_rpm"].dims == ("point",)
    # scalars over the point
    v = ds["oil_temperature_k"]
    assert v.dims == ("point",) and v.attrs == {"units": "K", "long_name": "contact-oil temperature"}
    np.testing.assert_array_equal(v.values, [1.0, 350.0])
    np.testing.assert_array_equal(ds["iterations"].values, [3.0, 3.0])
    assert ds["iterations"].attrs == {"units": "1", "long_name": "analytic-FE loop iterations"}
    assert ds["assembly_temperature_k"].attrs == {"units": "K", "long_name": "strain-free assembly temperature"}
    np.testing.assert_array_equal(ds["sun_planet_te_separated"].values, [0.0, 0.0])
    # an optional quantity set at one point only: NaN at the other
    np.testing.assert_array_equal(ds["sun_bore_temperature_k"].values, [1.0, np.nan])
    # arrays over their own dimension, samples equal at both points: dimension coordinates
    v = ds["sun_profile_delta_t_k"]
    assert v.dims == ("point", "radius_sun")
    assert v.attrs == {"units": "K", "long_name": "azimuthal mean of T - T_assembly"}
    np.testing.assert_array_equal(v.values, [[1.0, 1.25, 1.5, 1.75, 2.0], [5.0, 4.0, 3.0, 2.0, 1.0]])
    np.testing.assert_array_equal(c["radius_sun"].values, [1.0, 1.25, 1.5, 1.75, 2.0])
    assert c["radius_sun"].attrs == {"units": "m", "long_name": "radius of the bins"}
    v = ds["ring_drive_flank_fe_normal_displacement_m"]
    assert v.dims == ("point", "flank_radius_ring_drive_flank")
    np.testing.assert_array_equal(v.values, [[1.0, 1.2, 1.4, 1.6, 1.8, 2.0], np.arange(6) * 1e-6])
    np.testing.assert_array_equal(c["flank_radius_ring_drive_flank"].values, [1.0, 1.2, 1.4, 1.6, 1.8, 2.0])
    assert c["flank_radius_ring_drive_flank"].attrs == {"units": "m", "long_name": "radius of the flank samples"}
    v = ds["planet_ring_te_m"]
    assert v.dims == ("point", "te_phase_planet_ring")
    np.testing.assert_array_equal(v.values, [1.0 + np.arange(9) / 8, np.arange(9) * -1e-7])
    assert c["te_phase_planet_ring"].attrs == {"units": "1", "long_name": "mesh-cycle phase of the thermal TE samples"}
    # samples that moved between points: kept per point as <dim>_values, no coordinate
    assert "drive_flank_radius_sun" not in c
    v = ds["drive_flank_radius_sun_values"]
    assert v.dims == ("point", "drive_flank_radius_sun")
    assert v.attrs == {"units": "m", "long_name": "radius of the drive-flank temperature samples"}
    np.testing.assert_allclose(v.values, [[1.0, 4 / 3, 5 / 3, 2.0], [1.0001, 4 / 3 + 1e-4, 5 / 3 + 1e-4, 2.0001]],
                               rtol=1e-15)
    assert ds["sun_drive_flank_temperature_k"].dims == ("point", "drive_flank_radius_sun")
    assert ds["planet_coast_flank_temperature_k"].dims == ("point", "coast_flank_radius_planet")
    # coordinates of no field (MeshResult docs): phase k/K of one period, Fourier orders from 1
    np.testing.assert_array_equal(c["stiffness_phase_sun_planet"].values, np.arange(8) / 8)
    np.testing.assert_array_equal(c["te_harmonic"].values, [1, 2, 3])
    assert c["te_harmonic"].attrs == {"units": "1", "long_name": "Fourier order of the thermal TE series"}
    assert ds["sun_planet_thermal_displacement_m"].dims == ("point", "stiffness_phase_sun_planet")
    assert ds["planet_ring_te_cos_m"].dims == ("point", "te_harmonic")
    assert ds["sun_planet_stiffness_hot_sin_n_per_m"].dims == ("point", "stiffness_harmonic")
    # quantities None at every point are left out; the ring's held displacement is in
    for absent in ("sun_fe3d_seconds", "sun_root_temperature_k", "ring_base_temperature_k",
                   "sun_drive_flank_analytic_held_normal_displacement_m",
                   "ring_drive_flank_fe_mid_plane_normal_displacement_m"):
        assert absent not in ds
    assert "ring_drive_flank_analytic_held_normal_displacement_m" in ds
    # 3 top + 4 reference + 3 × (13 − 3 coordinates + 2 circles) + (4 × 3 + 1) flank + 2 × (30 − 2) mesh
    # + the sun's moved drive-flank samples
    assert len(ds.data_vars) == 3 + 4 + 36 + 13 + 56 + 1
    # 3 point coordinates + 3 per gear (less the sun's moved one) + 1 per flank + 3 per mesh + 2 harmonic orders
    assert len(ds.coords) == 3 + 9 - 1 + 4 + 6 + 2
    assert ds.attrs == {"title": "planetherm thermal chain over speed", "sweep_variable": "speed",
                        "conventions": "units: UDUNITS; variables <gear>_<field>, <gear>_<flank>_<field>, "
                                       "<mesh>_<field> (planetherm.validation.chain_result)"}
    titled = sweep_dataset(ThermalSweep("speed", np.array([W1000, W3000]), _two_points()), 150.0, title="my run")
    assert titled.attrs["title"] == "my run"


def test_a_one_point_torque_sweep_has_its_samples_as_dimension_coordinates():
    """One point (base 2): every sample array is the same at all (one) points: coordinates, no
    ``*_values``; the fixed speed 5000 rpm in rad/s."""
    ds = sweep_dataset(ThermalSweep("torque", np.array([200.0]), (make_point(2.0),)), fixed=W5000)
    np.testing.assert_array_equal(ds.coords["sun_torque_n_m"].values, [200.0])
    np.testing.assert_allclose(ds.coords["sun_speed_rpm"].values, [5000.0], rtol=1e-14)
    # s: base · (1 + linspace(0, 1, 7)), 7 positions along the line of action
    np.testing.assert_allclose(ds.coords["s_sun_planet"].values, 2.0 * (1.0 + np.arange(7) / 6), rtol=1e-15)
    assert ds.coords["s_sun_planet"].attrs == {"units": "m", "long_name": "position along the line of action"}
    np.testing.assert_allclose(ds.coords["drive_flank_radius_ring"].values, [2.0, 8 / 3, 10 / 3, 4.0], rtol=1e-15)
    assert not [k for k in ds.data_vars if k.endswith("_values")]
    np.testing.assert_allclose(ds["sun_planet_contact_temperature_k"].values, [2.0 * (1.0 + np.arange(7) / 6)],
                               rtol=1e-15)
    assert ds.attrs["title"] == "planetherm thermal chain over torque" and ds.attrs["sweep_variable"] == "torque"


# --- sweep_data.py: bifurcation_dataset ----------------------------------------------------------

class _Mesh:
    def __init__(self, b):
        self.b = b

    def backlash_per_planet(self, n):
        return tuple(self.b + 1e-6 * i for i in range(n))  # planet 1 has b, the others more


def _thermal_factory():
    """Stand-in thermal factory: base scales b_c = 50 µm, k̄ = 2e8 N/m, m_e = 0.5 kg, ω_n = √(k̄/m_e) =
    2e4 rad/s; at value v: half backlash 40 µm + v·10 nm (sun–planet), 30 µm + v·10 nm (planet–ring)
    for planet 1, sun speed 500 + v rad/s."""
    base = SimpleNamespace(reference_length=50e-6, reference_stiffness=2e8, equivalent_mass_kg=0.5,
                           natural_frequency_rad_per_s=2e4)

    def parameters(v):
        return SimpleNamespace(n_planets=3, sun_planet=_Mesh(40e-6 + v * 1e-8), planet_ring=_Mesh(30e-6 + v * 1e-8),
                               sun_speed_from_omega=lambda: 500.0 + v)

    return SimpleNamespace(base=base, parameters=parameters)


def _result(parameter, values, labels=(), complete=False):
    strobe = np.arange(2 * 2 * 3, dtype=float).reshape(2, 2, 3) * 0.1
    return BifurcationResult(parameter, np.asarray(values, float), "down", strobe, np.array([-0.1, 0.05]),
                             np.array([-0.5, 0.25]), ["period-1", "chaos"], np.array([1, 0]),
                             np.array([[0, 1], [2, 3]]), np.arange(12, dtype=float).reshape(2, 2, 3) / 12,
                             labels, complete=complete)


def test_torque_diagram_dataset_values_scales_and_labels(tmp_path):
    res = _result("torque", [100.0, 200.0], labels=("x_sp", "x_pr", "v_sp"))
    ds = bifurcation_dataset(res, _thermal_factory(), "torque_thermal")
    assert ds["strobe"].dims == ("torque", "record", "state")
    np.testing.assert_array_equal(ds["strobe"].values, res.strobe)
    np.testing.assert_array_equal(ds.coords["torque"].values, [100.0, 200.0])
    assert ds.coords["torque"].attrs == {"units": "N m", "long_name": "sun torque"}
    assert list(ds.coords["state"].values) == ["x_sp", "x_pr", "v_sp"]
    assert list(ds.coords["mesh"].values) == ["sun_planet", "planet_ring"]
    assert list(ds.coords["contact_state"].values) == ["contact", "separation", "back_contact"]
    assert list(ds.coords["impact_state"].values) == ["none", "tangential", "single-sided", "double-sided"]
    # planet 1's half backlash, and in units of b_c = 50 µm
    np.testing.assert_allclose(ds["half_backlash_m"].values, [[41e-6, 31e-6], [42e-6, 32e-6]], rtol=1e-12)
    np.testing.assert_allclose(ds["half_backlash_dimensionless"].values, [[0.82, 0.62], [0.84, 0.64]], rtol=1e-12)
    assert ds["half_backlash_m"].attrs == {"units": "m", "long_name": "half backlash b of the system (planet 1)"}
    np.testing.assert_array_equal(ds["sun_speed_rad_per_s"].values, [600.0, 700.0])
    # λ_s = λ_τ ω_n with ω_n = 2e4 rad/s
    np.testing.assert_allclose(ds["lle_per_s"].values, [-2000.0, 1000.0], rtol=1e-15)
    np.testing.assert_array_equal(ds["lle"].values, [-0.1, 0.05])
    np.testing.assert_array_equal(ds["lle_per_period"].values, [-0.5, 0.25])
    assert ds["period"].dtype == np.int64 and list(ds["period"].values) == [1, 0]
    assert list(ds["motion"].values) == ["period-1", "chaos"]
    np.testing.assert_array_equal(ds["impact_code"].values, [[0, 1], [2, 3]])
    np.testing.assert_array_equal(ds["impact_code"].attrs["flag_values"], [0, 1, 2, 3])
    assert ds["impact_code"].attrs["flag_meanings"] == "none tangential single_sided double_sided"
    np.testing.assert_array_equal(ds["fractions"].values, res.fractions)
    assert ds["fractions"].dims == ("torque", "mesh", "contact_state")
    # scales (docs/model.md §9): b_c, ω_n, k̄, m_e and the force scale k̄ b_c = 2e8 · 50e-6 = 1e4 N
    assert float(ds["characteristic_length_m"]) == 50e-6
    assert float(ds["natural_frequency_rad_per_s"]) == 2e4
    assert float(ds["reference_stiffness_n_per_m"]) == 2e8
    assert float(ds["equivalent_mass_kg"]) == 0.5
    assert float(ds["force_scale_n"]) == pytest.approx(1e4, rel=1e-15)
    assert ds["force_scale_n"].attrs == {"units": "N", "long_name": "force scale k_bar b_c"}
    assert ds.attrs == {"title": "torque_thermal", "system": "torque_thermal", "sweep_parameter": "torque",
                        "direction": "down", "complete": 0, "characteristic_length_m": 50e-6,
                        "natural_frequency_rad_per_s": 2e4, "reference_stiffness_n_per_m": 2e8,
                        "equivalent_mass_kg": 0.5, "time_scale": "tau = omega_n t",
                        "conventions": "units: UDUNITS; docs/model.md section 9"}
    # the file holds the same
    path = write_netcdf(ds, tmp_path / "torque_thermal.nc")
    with xr.open_dataset(path, engine="h5netcdf") as back:
        np.testing.assert_allclose(back["half_backlash_dimensionless"].values, [[0.82, 0.62], [0.84, 0.64]], rtol=1e-12)
        assert list(back["motion"].values) == ["period-1", "chaos"]
        assert back.attrs["complete"] == 0 and back.attrs["sweep_parameter"] == "torque"
        assert back["lle_per_s"].attrs["units"] == "1/s"


def test_omega_diagram_without_labels_numbers_its_states_and_is_dimensionless():
    res = _result("omega", [0.5, 0.8], complete=True)
    ds = bifurcation_dataset(res, _thermal_factory(), "omega_thermal", title="Thermal Ω sweep")
    assert list(ds.coords["state"].values) == ["y0", "y1", "y2"]  # 3 state components, none named
    assert ds.coords["omega"].attrs == {"units": "1",
                                        "long_name": "dimensionless mesh frequency Omega = omega_m/omega_n"}
    assert ds.attrs["title"] == "Thermal Ω sweep" and ds.attrs["system"] == "omega_thermal"
    assert ds.attrs["complete"] == 1 and ds.attrs["sweep_parameter"] == "omega"
    # values 0.5, 0.8: b = 40 µm + 5, 8 nm; 30 µm + 5, 8 nm
    np.testing.assert_allclose(ds["half_backlash_m"].values, [[40.005e-6, 30.005e-6], [40.008e-6, 30.008e-6]],
                               rtol=1e-12)
    np.testing.assert_array_equal(ds["sun_speed_rad_per_s"].values, [500.5, 500.8])
