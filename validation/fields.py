"""FE fields of a run for ParaView and meshio: temperature, displacement and stress per gear.

What a run leaves in ``fields/`` (units in every field name and in ``fields/fields.json``):

* ``<gear>_<n>rpm_<T>Nm.vtu`` — the fields of each gear at the points of interest: the report's
  reference point (condition 1 at condition 2's speed, the study's Fig. 7 point) and the hottest
  point of each condition (highest speed, highest torque);
* ``<gear>_speed_sweep.xdmf`` / ``<gear>_torque_sweep.xdmf`` (+ ``.h5``) — one XDMF time series
  per gear and operating condition over all its points; the "time" value is the sun speed in rpm
  (condition 1) or the sun torque in N·m (condition 2), listed in ``fields.json``.

Fields at the mesh vertices (plane model, z = 0; the planet is the one modelled planet):
``temperature_K``, ``temperature_rise_K`` (T − the strain-free assembly temperature),
``displacement_m`` (3 components, u_z = 0), ``stress_xx_Pa``, ``stress_yy_Pa``, ``stress_xy_Pa``,
``stress_zz_Pa``, ``von_mises_stress_Pa`` (vertex averages, :meth:`ThermoelasticSolution.nodal_stress`);
coordinates in m. With the pipeline's one-pitch sector models (cyclic symmetry) the sector's
fields are turned round to the whole gear (vectors and the stress tensor rotated with it); the
nodes on the cuts then appear twice. With ``--model 3d`` (the gears extruded over the face width,
:mod:`planetherm.validation.model3d`; 3D sectors turned round the same way) the files hold the 3D
fields on tetrahedra:
the same names, ``displacement_m`` with its u_z, and the two further shear stresses
``stress_yz_Pa`` and ``stress_xz_Pa`` (:data:`FIELD_UNITS_3D`). Values are stored as float32 (7 significant digits: 2e-5 K at 350 K), enough
for pictures and probes and a quarter of the size of float64 over a sweep.

The thermal chain runs in worker processes and is cached; :class:`FieldSink` is the hook it calls
with each gear's FE solutions (``thermal_chain(..., fields=sink)``), and the nodal values are
stored in the run's cache beside the chain result (stage :data:`FIELDS_STAGE`), the mesh once
(stage :data:`MESH_STAGE`). :func:`write_run_fields` then writes the files above from the cache.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

__all__ = ["mid_plane", "FIELD_UNITS", "FIELD_UNITS_3D", "FIELDS_STAGE", "MESH_STAGE", "FieldSink", "field_arrays", "store_fields",
           "load_fields", "write_run_fields", "points_of_interest", "GEARS"]

GEARS = ("sun", "planet", "ring")
FIELDS_STAGE = "fe_fields"
MESH_STAGE = "fe_mesh"
FIELD_UNITS = {
    "temperature_K": "K", "temperature_rise_K": "K", "displacement_m": "m",
    "stress_xx_Pa": "Pa", "stress_yy_Pa": "Pa", "stress_xy_Pa": "Pa", "stress_zz_Pa": "Pa",
    "von_mises_stress_Pa": "Pa",
}
# the 3D model (--model 3d) adds the two out-of-plane shear stresses
FIELD_UNITS_3D = {**FIELD_UNITS, "stress_yz_Pa": "Pa", "stress_xz_Pa": "Pa"}
_STRESS_NAMES = {"sxx": "stress_xx_Pa", "syy": "stress_yy_Pa", "sxy": "stress_xy_Pa",
                 "szz": "stress_zz_Pa", "syz": "stress_yz_Pa", "sxz": "stress_xz_Pa",
                 "von_mises": "von_mises_stress_Pa"}
_CELLS = {3: "triangle", 4: "tetra"}  # vertices per cell -> meshio cell type


def _solutions(heat, elastic):
    """The FE solutions themselves: the 3D model's width views
    (:mod:`planetherm.validation.model3d`) carry theirs in ``solution``."""
    return getattr(heat, "solution", heat), getattr(elastic, "solution", elastic)


def field_arrays(heat, elastic) -> dict:
    """Nodal fields of one gear (names of :data:`FIELD_UNITS`, or :data:`FIELD_UNITS_3D` for a 3D
    solution; float32, shape (n,) or (n, 3)); ``temperature_rise_K`` is above the strain-free
    temperature of ``elastic`` (its ``t_ref``)."""
    heat, elastic = _solutions(heat, elastic)
    t = np.asarray(heat.nodal_temperature, dtype=float)
    reference_temperature_k = elastic.t_ref
    u = np.asarray(elastic.nodal_displacement, dtype=float)
    disp = u.T if u.shape[0] == 3 else np.column_stack([u[0], u[1], np.zeros_like(u[0])])  # plane: u_z = 0
    out = {"temperature_K": t, "temperature_rise_K": t - float(reference_temperature_k), "displacement_m": disp}
    for name, value in elastic.nodal_stress().items():
        out[_STRESS_NAMES[name]] = np.asarray(value)
    return {k: v.astype(np.float32) for k, v in out.items()}


class FieldSink:
    """The ``fields`` hook of :func:`planetherm.validation.thermal_chain.thermal_chain`.

    Called as ``sink(gear, heat_solution, elastic_solution, material)`` once per gear; keeps the
    nodal fields (``arrays``, keys ``"<gear>.<field>"``) and the vertices and cells of each mesh
    (``meshes``: triangles of a plane model, tetrahedra of the 3D one).
    """

    def __init__(self, copies: dict | None = None):
        self.arrays: dict[str, np.ndarray] = {}
        self.meshes: dict[str, dict] = {}
        self.copies = copies or {}  # gear -> number of sector copies that make the whole gear

    def __call__(self, gear, heat, elastic, material) -> None:
        data = field_arrays(heat, elastic)
        mesh = _solutions(heat, elastic)[0].mesh
        nv = mesh.nvertices
        p, t = mesh.p[:, :nv].T, mesh.t.T.astype(np.int64)
        n = int(self.copies.get(gear, 1))
        if n > 1:  # a one-pitch sector (cyclic symmetry): rotate it round to the whole gear
            p, t, data = _whole_gear(p, t, data, n)
        for name, value in data.items():
            self.arrays[f"{gear}.{name}"] = value
        cells = "triangles" if t.shape[1] == 3 else "tetra"
        self.meshes[gear] = {"points_m": np.ascontiguousarray(p), cells: np.ascontiguousarray(t)}


def _whole_gear(p, t, data, n):
    """Copies k = 0..n−1 of a sector turned by 2πk/n about the z axis: vectors and the stress
    tensor turn with it (σ' = R σ Rᵀ: the in-plane block, and (σ_xz, σ_yz) as a vector), z, σ_zz and
    von Mises are invariant. Nodes on the cuts appear twice. Plane (n, 2) or 3D (n, 3) points."""
    pts, tris, out = [], [], {k: [] for k in data}
    for k in range(n):
        a = 2 * np.pi * k / n
        c, s = np.cos(a), np.sin(a)
        pts.append(np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1], *p[:, 2:].T]))
        tris.append(t + k * len(p))
        for name, v in data.items():
            if name == "displacement_m":
                v = np.column_stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1], v[:, 2]])
            elif name in ("stress_xx_Pa", "stress_yy_Pa", "stress_xy_Pa"):
                sxx, syy, sxy = (data[f"stress_{q}_Pa"].astype(float) for q in ("xx", "yy", "xy"))
                v = {"stress_xx_Pa": c * c * sxx - 2 * c * s * sxy + s * s * syy,
                     "stress_yy_Pa": s * s * sxx + 2 * c * s * sxy + c * c * syy,
                     "stress_xy_Pa": c * s * (sxx - syy) + (c * c - s * s) * sxy}[name]
            elif name in ("stress_xz_Pa", "stress_yz_Pa"):
                sxz, syz = (data[f"stress_{q}_Pa"].astype(float) for q in ("xz", "yz"))
                v = c * sxz - s * syz if name == "stress_xz_Pa" else s * sxz + c * syz
            out[name].append(np.asarray(v, dtype=np.float32))
    return np.vstack(pts), np.vstack(tris), {k: np.concatenate(v) for k, v in out.items()}


def _mesh_inputs(case, settings) -> dict:
    # a sector turned round has its cut nodes twice, the whole gear once: not the same vertices
    out = {"gearset": case.gearset, "size_factor": settings.size_factor, "order": settings.order,
           "sector": bool(getattr(settings, "sector", True))}
    if getattr(settings, "model", "plane") == "3d":  # the extruded mesh
        out.update(model="3d", layers=settings.layers)
    return out


def store_fields(cache, key: str, case, settings, sink: FieldSink) -> None:
    """Write the sink's fields under ``key`` and its meshes once per (gear set, mesh size)."""
    if not cache.enabled or not sink.arrays:
        return
    mkey = cache.key(MESH_STAGE, _mesh_inputs(case, settings))
    if cache.load(MESH_STAGE, mkey) is None:
        cache.store(MESH_STAGE, mkey, {f"{g}.{k}": v for g, m in sink.meshes.items() for k, v in m.items()})
    cache.store(FIELDS_STAGE, key, sink.arrays)


def load_fields(cache, key: str, case, settings) -> dict | None:
    """``{gear: (points (n, 3) m, cells (m, 3) triangles or (m, 4) tetrahedra, {field: values})}``
    from the cache, or None."""
    data = cache.load(FIELDS_STAGE, key)
    mesh = cache.load(MESH_STAGE, cache.key(MESH_STAGE, _mesh_inputs(case, settings)))
    if data is None or mesh is None:
        return None
    out = {}
    for g in GEARS:
        p = mesh[f"{g}.points_m"]
        points = np.column_stack([p, np.zeros(len(p))]) if p.shape[1] == 2 else p
        cells = mesh[f"{g}.triangles"] if f"{g}.triangles" in mesh else mesh[f"{g}.tetra"]
        out[g] = (points, cells, {name: data[f"{g}.{name}"] for name in FIELD_UNITS_3D if f"{g}.{name}" in data})
    return out


def mid_plane(fields: dict) -> dict:
    """Fields of :func:`load_fields` on a plane: unchanged for a plane model; for the 3D model the
    node layer nearest mid face width (z = b/2 exactly with an even number of layers; the
    extruded mesh holds its nodes layer by layer, :func:`planetherm.geometry.mesh3d.extrude`),
    with the triangles of that layer (the tetrahedra's faces in it, counter-clockwise seen from +z)
    and its nodes' values."""
    out = {}
    for g, (points, cells, data) in fields.items():
        if cells.shape[1] == 3:
            out[g] = (points, cells, data)
            continue
        z = points[:, 2]
        layers = np.unique(z)
        zk = layers[np.argmin(np.abs(layers - 0.5 * (layers[0] + layers[-1])))]
        on = z == zk
        faces = np.vstack([cells[:, [0, 1, 2]], cells[:, [0, 1, 3]], cells[:, [0, 2, 3]], cells[:, [1, 2, 3]]])
        tri = np.unique(np.sort(faces[np.all(on[faces], axis=1)], axis=1), axis=0)
        # counter-clockwise in the xy plane, as the plane model's triangles: the sort above (which
        # finds each face once) loses the winding (signed areas, normals)
        a, b, c = (points[tri[:, k], :2] for k in range(3))
        cw = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]) < 0
        tri[cw] = tri[cw][:, [0, 2, 1]]
        index = np.full(len(z), -1, dtype=np.int64)
        index[on] = np.arange(int(on.sum()))
        out[g] = (points[on], index[tri], {k: v[on] for k, v in data.items()})
    return out


def _label(op) -> str:
    from planetherm.case import rad_per_s_to_rpm

    return f"{rad_per_s_to_rpm(op.sun_speed_rad_per_s):.0f}rpm_{op.sun_torque_n_m:.0f}Nm"


def points_of_interest(case, speed_sweep, torque_sweep) -> dict:
    """``{name: OperatingPoint}``: the reference point and the top of each condition."""
    from planetherm.case import OperatingPoint
    from planetherm.validation.reference_point import reference_operating_point

    sw = case.sweeps
    return {"reference": reference_operating_point(case, speed_sweep),
            "highest speed": OperatingPoint(float(speed_sweep.x[-1]), sw.speed_torque_n_m),
            "highest torque": OperatingPoint(sw.torque_speed_rad_per_s, float(torque_sweep.x[-1]))}


def _sweep_points(case, sweep):
    from planetherm.case import OperatingPoint, rad_per_s_to_rpm

    sw = case.sweeps
    if sweep.variable == "speed":
        return [(float(rad_per_s_to_rpm(x)), OperatingPoint(float(x), sw.speed_torque_n_m)) for x in sweep.x]
    return [(float(x), OperatingPoint(sw.torque_speed_rad_per_s, float(x))) for x in sweep.x]


def write_run_fields(case, settings, cache, speed_sweep, torque_sweep, outdir) -> dict:
    """Write ``outdir``/fields (VTU per point of interest, XDMF time series per gear and condition).

    Returns ``{"reference": fields of the reference point (as :func:`load_fields`), "files":
    [paths], "missing": [labels]}``; points whose fields are not in the cache are listed in
    ``missing`` and skipped.
    """
    import meshio

    from planetherm.validation.thermal_sweep import field_key

    folder = Path(outdir) / "fields"
    folder.mkdir(parents=True, exist_ok=True)
    solid = getattr(settings, "model", "plane") == "3d"
    files, missing, index = [], [], {"units": FIELD_UNITS_3D if solid else FIELD_UNITS, "coordinates": "m",
                                     "model": "3d" if solid else "plane", "points": {}, "series": {}}

    def get(op):
        return load_fields(cache, field_key(case, op, settings, cache), case, settings)

    reference = None
    for name, op in points_of_interest(case, speed_sweep, torque_sweep).items():
        f = get(op)
        if f is None:
            missing.append(_label(op))
            continue
        if name == "reference":
            reference = f
        index["points"][name] = {"speed_rpm": op.speed_rpm, "torque_n_m": op.sun_torque_n_m, "files": {}}
        for g, (points, tri, data) in f.items():
            path = folder / f"{g}_{_label(op)}.vtu"
            meshio.write(path, meshio.Mesh(points, [(_CELLS[tri.shape[1]], tri)], point_data=data), file_format="vtu")
            files.append(path)
            index["points"][name]["files"][g] = path.name
    for sweep, time_name in ((speed_sweep, "sun speed (rpm)"), (torque_sweep, "sun torque (N·m)")):
        pts = [(t, get(op), op) for t, op in _sweep_points(case, sweep)]
        missing += [_label(op) for _, f, op in pts if f is None]
        pts = [(t, f) for t, f, _ in pts if f is not None]
        if not pts:
            continue
        index["series"][sweep.variable] = {"time": time_name, "values": [t for t, _ in pts], "files": {}}
        for g in GEARS:
            path = (folder / f"{g}_{sweep.variable}_sweep.xdmf").resolve()
            points, tri, _ = pts[0][1][g]
            # meshio's TimeSeriesWriter (5.3) creates its .h5 in the working directory while the
            # .xdmf names it relative to itself: write from inside the folder
            cwd = os.getcwd()
            os.chdir(path.parent)
            try:
                with meshio.xdmf.TimeSeriesWriter(path) as writer:
                    writer.write_points_cells(points, [(_CELLS[tri.shape[1]], tri)])
                    for t, f in pts:
                        writer.write_data(t, point_data=f[g][2])
            finally:
                os.chdir(cwd)
            files.append(path)
            index["series"][sweep.variable]["files"][g] = path.name
    (folder / "fields.json").write_text(json.dumps(index, indent=1) + "\n", encoding="utf-8")
    return {"reference": reference, "files": files, "missing": sorted(set(missing))}
