"""The thermal chain at one operating point: analytic heat data → FE temperature → FE and
analytic thermal deformation → backlash change → coupled mesh stiffness.

This is where ``analytic`` and ``fem`` meet (they never import each other). The boundary data
of each gear's plane FE model (model.md §3–4):

* loaded flanks of every tooth: the time-averaged frictional flux q̄(r) of
  :func:`planetherm.analytic.flank_heat_fluxes` — sun ``drive_flank``; planet ``drive_flank``
  (sun side) and ``coast_flank`` (ring side); ring ``drive_flank``;
* all tooth surfaces (flanks, tips, roots): convection to the medium at the oil inlet temperature
  with the Handschuh flank coefficient h(r);
* end faces: the volumetric sink 2 h_face(r)(T − T_oil)/b with the rotating-disc coefficient;
* bores and the ring's outer wall: adiabatic (the shaft and the housing are not modelled).

Where temperature changes the friction coefficient (oil viscosity at the mean flank temperature)
and E (Hertz contact), the analytic–FE loop is iterated until the flank bulk temperatures move
less than ``ChainSettings.tolerance_k``.

Reference state (the case's ``[thermal_state]``, docs/model.md §8): every thermal strain counts
from the assembly temperature; the carrier and the housing that holds the ring's outer wall are
at their own temperatures (by default the oil's). Mechanical boundary conditions: sun and planet
free (rigid modes removed by zero mean motion); the ring's ``outer`` wall held by the housing, so
it moves with the housing's free growth α_h ΔT_h x (fixed when the housing stays at the assembly
temperature, as the study's ANSYS "fixed support"). Backlash, thermal transmission error and
stiffness use the same held ring (analytic annulus with that outer wall); the study's free-ring
analytic model is kept for the FE comparison (claim D1), labelled as the study's. Each Δj is
split into its preheat part (every gear uniformly at the oil temperature, carrier and housing in
their reference state for that temperature) and its operating part (the frictional heating).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planetherm import analytic as an
from planetherm import fem
from planetherm.errors import InputError
from planetherm.geometry import gear_radii, mesh_geometry
from planetherm.validation.chain_result import (LOADED_FLANK_MESH, ChainResult, GearResult, LoadedFlank, MeshResult,
                                                ReferenceState)

__all__ = ["ChainSettings", "thermal_chain", "flank_samples", "radial_profile", "GEARS"]

GEARS = ("sun", "planet", "ring")
# the loaded flanks of each gear's FE model: boundary name -> (gear, mesh) key of the analytic flux
LOADED_FLANKS = {g: {name: (g, mesh) for name, mesh in flanks.items()} for g, flanks in LOADED_FLANK_MESH.items()}
# which flank of which gear works in which mesh (for sampling along the meshing line)
MESH_FLANKS = {"sun_planet": (("sun", "drive_flank"), ("planet", "drive_flank")),
               "planet_ring": (("planet", "coast_flank"), ("ring", "drive_flank"))}


@dataclass(frozen=True)
class ChainSettings:
    """Settings of the thermal chain (SI).

    size_factor : scales every element size of the gmsh meshes.
    order : Lagrange order of the FE fields (1 or 2).
    friction, conversion : friction model and heat-conversion coefficient γ (analytic options).
    tolerance_k, max_iterations : analytic–FE loop on the flank bulk temperatures (K).
    n_loa : contact positions along each line of action.
    te_harmonics : Fourier terms of the thermal transmission error handed to the dynamics.
    sector : FE on one tooth pitch with rotational periodicity (the flank loads are the same on
        every tooth), the whole-gear answer at 1/z of the cost; False meshes the whole gears.
        :func:`thermal_chain` follows the meshes it is given (sector meshes have ``cut_start``).
    model : "plane" (plane heat with the end-face sink, plane stress) or "3d" (the meshes extruded
        over the face width, :mod:`planetherm.validation.model3d`), with ``layers`` layers and the
        ring's outer wall ``ring_mounting`` "clamped" (all components) or "radial" (u_r only).
    """

    size_factor: float = 1.0
    order: int = 1
    friction: str = "iso_ts_6336_20"
    conversion: float = 0.95
    tolerance_k: float = 0.01
    max_iterations: int = 10
    n_loa: int = 41
    te_harmonics: int = 10
    sector: bool = True
    model: str = "plane"
    layers: int = 6
    ring_mounting: str = "clamped"

    def __post_init__(self):
        if self.model not in ("plane", "3d"):
            raise InputError("settings.model", self.model, "'plane' or '3d'")
        if self.ring_mounting not in ("clamped", "radial"):
            raise InputError("settings.ring_mounting", self.ring_mounting, "'clamped' or 'radial'")
        if not (isinstance(self.layers, int) and 1 <= self.layers <= 1000):
            raise InputError("settings.layers", self.layers, "an integer from 1 to 1000")
        if not self.size_factor > 0:
            raise InputError("settings.size_factor", self.size_factor, "> 0")
        if self.order not in (1, 2):
            raise InputError("settings.order", self.order, "1 or 2")
        if not self.tolerance_k > 0:
            raise InputError("settings.tolerance_k", self.tolerance_k, "> 0")


def _radius(x):
    return np.hypot(x[0], x[1])


def flank_samples(mesh, boundary: str):
    """Midpoints (2, n), outward unit normals (2, n) and radii (n,) of the facets of ``boundary``,
    ordered by radius."""
    facets = mesh.boundaries[boundary]
    nodes = mesh.facets[:, facets]
    a, b = mesh.p[:, nodes[0]], mesh.p[:, nodes[1]]
    mid = 0.5 * (a + b)
    t = b - a
    n = np.vstack([t[1], -t[0]]) / np.linalg.norm(t, axis=0)
    elem = mesh.f2t[0, facets]
    centroid = mesh.p[:, mesh.t[:, elem]].mean(axis=1)
    flip = np.sum((mid - centroid) * n, axis=0) < 0
    n[:, flip] *= -1
    r = _radius(mid)
    order = np.argsort(r)
    return mid[:, order], n[:, order], r[order]


def _own_nodes(mesh):
    """Mask of the nodes a sector owns: all but its ``cut_end`` nodes (copies of ``cut_start``'s),
    so that node means over a sector equal those over the whole gear."""
    own = np.ones(mesh.p.shape[1], dtype=bool)
    if "cut_end" in mesh.boundaries:
        own[np.unique(mesh.facets[:, mesh.boundaries["cut_end"]])] = False
    return own


def _periodicity(gs, gear, mesh):
    """Rotational periodicity of a sector mesh (one tooth pitch), None for a whole gear."""
    if "cut_start" not in mesh.boundaries:
        return None
    return fem.Periodicity(2 * np.pi / gs.teeth(gear), "cut_start", "cut_end")


def radial_profile(mesh, nodal_values, n_bins: int = 80):
    """Azimuthal mean of nodal values in radius bins: (bin-centre radii, means), radii increasing."""
    own = _own_nodes(mesh)
    # radii to 1 pm: nodes on a circle that falls on a bin edge (root land, bore) then land in the
    # same bin on every tooth, whose rotated copies differ by round-off
    r, nodal_values = np.round(_radius(mesh.p[:, own]), 12), np.asarray(nodal_values)[own]
    edges = np.linspace(r.min(), r.max(), n_bins + 1)
    idx = np.clip(np.digitize(r, edges) - 1, 0, n_bins - 1)
    cnt = np.bincount(idx, minlength=n_bins)
    tot = np.bincount(idx, weights=nodal_values, minlength=n_bins)
    rad = np.bincount(idx, weights=r, minlength=n_bins)
    keep = cnt > 0
    return rad[keep] / cnt[keep], tot[keep] / cnt[keep]


def _tooth_axis_angle(mesh) -> float:
    """Polar angle of the centre line of tooth 0 (rad): circular mean over its tip facets."""
    nodes = np.unique(mesh.facets[:, mesh.boundaries["tip_0"]])
    ang = np.arctan2(mesh.p[1, nodes], mesh.p[0, nodes])
    return float(np.angle(np.mean(np.exp(1j * ang))))


class FacetMeanFlux:
    """q(x) constant on each facet of a flank, so that the FE heat input is exact (W/m²).

    The time-averaged flank flux jumps at the start of active profile and where the load share
    jumps, and FE quadrature of such a q converges slowly and unevenly with the mesh. Here each
    facet between flank nodes of radii r_a, r_b carries the mean flux
    [Q(ℓ(r_b)) − Q(ℓ(r_a))]/L_facet, with ℓ(r) = (r² − r_b²)/(2 r_b) the involute arc length and
    Q(ℓ) = ∫ q dℓ the cumulative heat of :class:`planetherm.analytic.FlankHeatFlux` (trapezoidal
    on its samples, as its ``heat_rate_w``). The sum telescopes: the heat entering the FE model
    equals the analytic heat rate whatever the element size (a conservative load mapping).
    The flank nodes lie on the involute (to ~10 nm, geometry/mesh.py), which this relies on.
    Heat that the analytic flux puts below the lowest meshed flank node (contact on the root
    fillet, flagged by :func:`planetherm.geometry.geometry_checks`) is added to the lowest facet.
    """

    def __init__(self, mesh, boundary: str, flux):
        from scipy.spatial import cKDTree

        rb = flux.base_radius_m
        ell_s = flux.arc_length_m()
        q_s = flux.flux_w_per_m2
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (q_s[1:] + q_s[:-1]) * np.diff(ell_s))])

        def heat(r):
            ell = (np.maximum(r, rb) ** 2 - rb ** 2) / (2 * rb)
            return np.interp(ell, ell_s, cum, left=0.0, right=cum[-1])

        a_all, b_all, mean_all = [], [], []
        tooth = 0
        while f"{boundary}_{tooth}" in mesh.boundaries:  # one flank per tooth
            nodes = mesh.facets[:, mesh.boundaries[f"{boundary}_{tooth}"]]
            a, b = mesh.p[:, nodes[0]], mesh.p[:, nodes[1]]
            ra, rb_ = np.hypot(*a), np.hypot(*b)
            part = np.abs(heat(rb_) - heat(ra))
            # heat the analytic flux puts below the meshed involute (contact on the root fillet,
            # see the form-radius check of geometry.checks) goes to the lowest facet
            lowest = int(np.argmin(np.minimum(ra, rb_)))
            part[lowest] += heat(min(ra[lowest], rb_[lowest]))
            a_all.append(a)
            b_all.append(b)
            mean_all.append(part / np.linalg.norm(b - a, axis=0))
            tooth += 1
        if not tooth:
            raise InputError("boundary", boundary, f"a flank with per-tooth parts '{boundary}_<i>'")
        self.a, self.b, self.mean = np.hstack(a_all), np.hstack(b_all), np.concatenate(mean_all)
        self.tree = cKDTree((0.5 * (self.a + self.b)).T)

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        flat = x.reshape(2, -1)
        k = min(4, len(self.mean))
        _, idx = self.tree.query(flat.T, k=k)
        idx = idx.reshape(flat.shape[1], k)
        a, b = self.a[:, idx], self.b[:, idx]  # (2, n, k)
        ab = b - a
        t = np.clip(np.sum((flat[:, :, None] - a) * ab, axis=0) / np.sum(ab * ab, axis=0), 0.0, 1.0)
        d = np.linalg.norm(a + ab * t - flat[:, :, None], axis=0)
        best = idx[np.arange(flat.shape[1]), np.argmin(d, axis=1)]
        return self.mean[best].reshape(x.shape[1:])


def _heat_problem(case, gear, mesh, fluxes, w_s, t_oil):
    gs = case.gearset
    flank_h = lambda x: an.case_flank_htc(case, gear, _radius(x), w_s)  # noqa: E731
    bcs = [fem.Convection(name, flank_h, t_oil) for name in ("drive_flank", "coast_flank", "tip", "root")]
    for name, key in LOADED_FLANKS[gear].items():
        bcs.append(fem.HeatFlux(name, FacetMeanFlux(mesh, name, fluxes[key])))
    end = fem.EndFaces(gs.face_width_m, lambda x: an.case_end_face_htc(case, gear, _radius(x), w_s), t_oil)
    return bcs, end


def _circle_temperatures(gear, gs, heat, mesh, axis):
    """T at the pitch and base (ring: root) circles on the tooth centre line and the bore/outer mean
    (K), as keyword arguments of :class:`GearResult`."""
    rad = gear_radii(gs, gear)
    ring = gear == "ring"
    radii = {"pitch_temperature_k": rad.pitch_m, ("root_temperature_k" if ring else "base_temperature_k"):
             (rad.root_m if ring else rad.base_m)}
    out = {name: float(heat.temperature(np.array([[r * np.cos(axis)], [r * np.sin(axis)]]))[0])
           for name, r in radii.items()}
    wall = "outer" if ring else "bore"
    nodes = np.unique(mesh.facets[:, mesh.boundaries[wall]])
    nodes = nodes[_own_nodes(mesh)[nodes]]
    out["outer_temperature_k" if ring else "bore_temperature_k"] = float(np.mean(heat.temperature(mesh.p[:, nodes])))
    return out


def thermal_chain(case, op, meshes: dict, settings: ChainSettings = ChainSettings(), fe=None,
                  fields=None) -> ChainResult:
    """Run the chain at operating point ``op`` on the gear ``meshes`` {"sun", "planet", "ring"}.

    ``fields``, if given, is called as ``fields(gear, heat_solution, elastic_solution, material)``
    for every gear once the FE solutions are final (:class:`planetherm.validation.fields.FieldSink`).

    Returns a :class:`planetherm.validation.chain_result.ChainResult` (SI; the cache keeps it as
    :func:`~planetherm.validation.chain_result.to_flat` gives).
    ``fe``: the FE model (``solve_heat``, ``solve_thermoelastic``); default :mod:`planetherm.fem`,
    or the 3D model for ``settings.model == "3d"``.
    """
    if fe is None and settings.model == "3d":
        from planetherm.validation.model3d import thermal_chain_3d
        return thermal_chain_3d(case, op, meshes, settings, fields=fields)
    fe = fem if fe is None else fe
    gs = case.gearset
    mats = an.case_materials(case)
    lub = case.lubricant
    w_s, torque = op.sun_speed_rad_per_s, op.sun_torque_n_m
    t_oil = lub.inlet_temperature_k
    bulk = {g: t_oil for g in GEARS}
    flanks = {g: {name: flank_samples(meshes[g], name) for name in ("drive_flank", "coast_flank")}
              for g in GEARS}
    per = {g: _periodicity(gs, g, meshes[g]) for g in GEARS}
    history = []
    for iteration in range(1, settings.max_iterations + 1):
        t_contact_oil = float(np.mean(list(bulk.values())))
        options = dict(friction=settings.friction, conversion=settings.conversion,
                       oil_temperature_k=t_contact_oil, body_temperature_k=dict(bulk),
                       friction_factor=case.model.friction_factor)
        fluxes = an.flank_heat_fluxes(gs, mats, lub, w_s, torque, n_per_segment=200, **options)
        heat = {}
        for g in GEARS:
            bcs, end = _heat_problem(case, g, meshes[g], fluxes, w_s, t_oil)
            heat[g] = fe.solve_heat(meshes[g], mats[g].conductivity_w_per_m_k, bcs, end_faces=end,
                                    order=settings.order, periodicity=per[g])
        new_bulk = {}
        for g in GEARS:
            pts = [flanks[g][name][0] for name in LOADED_FLANKS[g]]
            new_bulk[g] = float(np.mean(heat[g].temperature(np.hstack(pts))))
        change = max(abs(new_bulk[g] - bulk[g]) for g in GEARS)
        history.append(change)
        bulk = new_bulk
        if change < settings.tolerance_k:
            break
    else:
        raise RuntimeError(f"analytic–FE loop did not converge in {settings.max_iterations} iterations "
                           f"(last change {history[-1]:.3g} K > {settings.tolerance_k} K)")

    # --- the reference state: assembly, carrier and housing temperatures (K)
    state = case.thermal_state
    t_asm = state.assembly_temperature_k
    t_planet = _area_mean(meshes["planet"], heat["planet"])
    t_carrier = state.resolve("carrier", t_oil, t_planet)
    t_housing = state.resolve("housing", t_oil, t_planet)
    reference = ReferenceState(t_asm, t_carrier, t_housing, t_planet)
    alpha_c = state.expansion_per_k("carrier", mats["planet"].thermal_expansion_per_k)
    alpha_h = state.expansion_per_k("housing", mats["ring"].thermal_expansion_per_k)
    # --- temperatures (the study's Figs 4–5) and heat balance
    profiles, gear_kw = {}, {}
    for g in GEARS:
        h = heat[g]
        axis = _tooth_axis_angle(meshes[g])
        kw = _circle_temperatures(g, gs, h, meshes[g], axis)
        copies = per[g].n_sectors if per[g] is not None else 1  # whole gear
        nodal = h.temperature(meshes[g].p)
        profiles[g] = radial_profile(meshes[g], nodal - t_asm)
        kw.update(max_temperature_k=float(h.max_temperature), flank_mean_temperature_k=bulk[g],
                  heat_in_w_per_m=float(h.balance.heat_in) * copies,
                  heat_imbalance=float(h.balance.relative_imbalance),
                  profile_radius_m=profiles[g][0], profile_delta_t_k=profiles[g][1])
        (drive, _, r_drive), (coast, _, r_coast) = flanks[g]["drive_flank"], flanks[g]["coast_flank"]
        kw.update(drive_flank_radius_m=r_drive, drive_flank_temperature_k=h.temperature(drive),
                  coast_flank_radius_m=r_coast, coast_flank_temperature_k=h.temperature(coast))
        gear_kw[g] = kw

    # --- FE thermoelastic deformation and the analytic models along the loaded flanks
    eps_housing = alpha_h * (t_housing - t_asm)
    held = dict(ring_boundary="outer_fixed", housing_delta_t_k=t_housing - t_asm, housing_expansion_per_k=alpha_h)
    elastic = {}
    for g in GEARS:
        fixed = (_housing_wall(eps_housing),) if g == "ring" else ()
        elastic[g] = fe.solve_thermoelastic(meshes[g], heat[g], mats[g], fixed=fixed, plane="stress", t_ref=t_asm,
                                            periodicity=per[g])
        if fields is not None:
            fields(g, heat[g], elastic[g], mats[g])
    gears = {}
    for g in GEARS:
        rb = gear_radii(gs, g).base_m
        loaded = {}
        for name, key in LOADED_FLANKS[g].items():
            pts, normals, r = flanks[g][name]
            on_involute = r > rb * (1 + 1e-9)
            pts, normals, r = pts[:, on_involute], normals[:, on_involute], r[on_involute]
            m = mats[g]
            # the study's analytic model (ring outer face free) and, for the ring, the held ring
            d = an.tooth_thermal_deformation(gs, g, r, profiles[g], m.thermal_expansion_per_k, m.poisson_ratio)
            held_dn = None
            if g == "ring":
                d2 = an.tooth_thermal_deformation(gs, g, r, profiles[g], m.thermal_expansion_per_k,
                                                  m.poisson_ratio, **held)
                held_dn = an.flank_normal_displacement(d2, rb, True)
            loaded[name] = LoadedFlank(g, name, key[1], heat_rate_w=fluxes[key].heat_rate_w(), radius_m=r,
                                       fe_normal_displacement_m=elastic[g].normal_displacement(pts, normals),
                                       analytic_normal_displacement_m=an.flank_normal_displacement(d, rb, g == "ring"),
                                       analytic_held_normal_displacement_m=held_dn)
        tip = np.unique(meshes[g].facets[:, meshes[g].boundaries["tip"]])
        gears[g] = GearResult(g, **gear_kw[g], loaded_flanks=loaded,
                              tip_radial_displacement_m=float(np.mean(elastic[g].radial_displacement(meshes[g].p[:, tip]))),
                              von_mises_max_pa=float(np.max(elastic[g].nodal_stress()["von_mises"])))

    # --- flash and contact temperatures, backlash change, stiffness and thermal TE (analytic, FE ΔT(r))
    delta_t = {g: profiles[g] for g in GEARS}
    carrier = dict(carrier_delta_t_k=t_carrier - t_asm, carrier_expansion_per_k=alpha_c)
    # preheat: every gear uniformly at the oil temperature, carrier and housing in their state for it
    pre_dt = t_oil - t_asm
    pre_carrier = dict(carrier_delta_t_k=state.resolve("carrier", t_oil, t_oil) - t_asm, carrier_expansion_per_k=alpha_c)
    pre_held = dict(held, housing_delta_t_k=state.resolve("housing", t_oil, t_oil) - t_asm)
    results = {}
    for mesh in ("sun_planet", "planet_ring"):
        geo = mesh_geometry(gs, mesh)
        s = geo.positions(settings.n_loa)
        st = an.mesh_contact_state(gs, mesh, mats, lub, w_s, torque, s_m=s, **options)
        fl = an.mesh_flash_temperature(st, mats)
        (g1, f1), (g2, f2) = MESH_FLANKS[mesh]
        t1 = np.interp(geo.radius_1(s), *gears[g1].flank_temperature(f1))
        t2 = np.interp(geo.radius_2(s), *gears[g2].flank_temperature(f2))
        bl = an.backlash_change(gs, mesh, mats, delta_t, s_m=s, **carrier, **held)
        pre = an.backlash_change(gs, mesh, mats, {g: pre_dt for g in GEARS}, s_m=s, **pre_carrier, **pre_held)
        cs = an.coupled_mesh_stiffness(gs, mesh, mats, delta_t, torque, bulk_temperature_k=dict(bulk),
                                       **carrier, **held)
        cold = an.mesh_stiffness_cycle(gs, mesh, mats)
        hot = an.mesh_stiffness_cycle(gs, mesh, mats, temperature_k=dict(bulk))
        te = an.thermal_transmission_error(gs, mesh, mats, delta_t, torque, bulk_temperature_k=dict(bulk),
                                           harmonics=settings.te_harmonics, **carrier, **held)
        results[mesh] = MeshResult(
            mesh, position_m=s, bulk_temperature_k=0.5 * (t1 + t2), flash_temperature_k=np.asarray(fl.flash_k),
            contact_temperature_k=0.5 * (t1 + t2) + np.asarray(fl.flash_k),
            friction_coefficient=np.asarray(st.friction_coefficient), peak_pressure_pa=np.asarray(st.peak_pressure_pa),
            backlash_nominal_m=float(bl.nominal_m), backlash_change_m=np.asarray(bl.exact_m),
            backlash_change_linearised_m=np.asarray(bl.linearised_m), backlash_change_preheat_m=np.asarray(pre.exact_m),
            backlash_change_operating_m=np.asarray(bl.exact_m) - np.asarray(pre.exact_m),
            stiffness_cold_n_per_m=cold.mean_n_per_m, stiffness_hot_n_per_m=hot.mean_n_per_m,
            stiffness_coupled_n_per_m=cs.coupled_mean_n_per_m,
            stiffness_thermal_n_per_m=float(np.mean(cs.thermal_stiffness_n_per_m)),
            thermal_displacement_m=np.asarray(cs.thermal_displacement_m),
            stiffness_cold_cos_n_per_m=cold.cosine_n_per_m, stiffness_cold_sin_n_per_m=cold.sine_n_per_m,
            stiffness_hot_cos_n_per_m=hot.cosine_n_per_m, stiffness_hot_sin_n_per_m=hot.sine_n_per_m,
            half_backlash_cold_m=cs.nominal_half_backlash_m, half_backlash_hot_m=cs.hot_half_backlash_m,
            te_phase=te.phase, te_m=te.transmission_error_m, te_mean_m=te.mean_m, te_cos_m=te.cosine_m,
            te_sin_m=te.sine_m, te_peak_to_peak_m=te.peak_to_peak_m, te_pitch_mismatch_m=te.base_pitch_mismatch_m,
            te_separated=bool(np.any(te.separated)))
    return ChainResult(iteration, history[-1], t_contact_oil, reference, gears, results)


def _area_mean(mesh, heat) -> float:
    """Area-weighted mean temperature of a body (K), one-point rule on every triangle."""
    x = mesh.p[:, mesh.t]
    area = 0.5 * np.abs((x[0, 1] - x[0, 0]) * (x[1, 2] - x[1, 0]) - (x[0, 2] - x[0, 0]) * (x[1, 1] - x[1, 0]))
    t = heat.temperature(x.mean(axis=1))
    return float(np.sum(area * t) / np.sum(area))


def _housing_wall(strain: float):
    """The ring's outer wall held by a housing grown freely by ``strain`` (u = ε x on the wall)."""
    return fem.FixedDisplacement("outer", ux=lambda x: strain * x[0], uy=lambda x: strain * x[1])
