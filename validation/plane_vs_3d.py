"""The run report's statement of the plane model's error against 3D at the reference point.

The thermal chain of ``planetherm run`` is plane: 2.5D heat (end-face sink) and plane stress. The
study's FE was 3D. At the reference operating point the chain is run three times on the same
one-tooth sector meshes (:func:`planetherm.validation.compare.model_results`): plane stress,
plane strain and 3D (the sector extruded over the face width, end faces convecting, the ring's
outer wall clamped in all three directions like ANSYS's fixed support), each with its own
analytic–FE loop. Stated per loaded flank: the flank-normal thermal displacement along the
meshing line, the largest and the RMS difference of each plane model from the 3D width mean in %
of the largest 3D magnitude on that flank; per gear the bulk (loaded-flank mean) temperature rise
above the oil inlet and its plane − 3D difference in % of the 3D rise; claim D1 judged against
the plane-stress FE (the run's verdict) and against the 3D FE; and the backlash change and the
coupled stiffness of the plane and the 3D chain, which depend on the FE model only through the
FE temperatures (their thermal deformation is analytic, fed by the FE radial temperature
profile), so that the report can say which conclusions depend on plane against 3D.

Resolution: size factor :data:`SIZE_FACTOR` with :data:`LAYERS` graded layers. Checked against
size factor 0.5 with 10 layers at the reference point (docs/fe-3d.md): the stated errors are
within 0.1 percentage point of those there; each gear's 3D sector chain takes a few seconds.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planetherm.validation.compare import MODEL_TITLES, _flanks, d1_results, largest_magnitude, model_results
from planetherm.validation.reference_point import reference_operating_point

__all__ = ["FlankError", "GearTemperature", "MeshDifference", "PlaneVs3D", "plane_vs_3d_statement",
           "add_section", "reference_operating_point", "statement_from_results", "SIZE_FACTOR", "LAYERS"]

#: resolution of the statement's three models (module notes)
SIZE_FACTOR = 1.0
LAYERS = 8


@dataclass(frozen=True)
class FlankError:
    """One loaded flank: extreme flank-normal displacements (m) and the plane errors (%)."""

    gear: str
    flank: str
    title: str
    stress_m: float
    strain_m: float
    solid_mean_m: float
    solid_mid_m: float
    stress_max_pct: float
    stress_rms_pct: float
    strain_max_pct: float
    strain_rms_pct: float


@dataclass(frozen=True)
class GearTemperature:
    """Bulk (loaded-flank mean) temperature rise above the oil inlet (K), plane and 3D."""

    gear: str
    plane_rise_k: float
    solid_rise_k: float

    @property
    def difference_pct(self) -> float:
        """(plane − 3D) in % of the 3D rise."""
        return 100.0 * (self.plane_rise_k - self.solid_rise_k) / self.solid_rise_k


@dataclass(frozen=True)
class MeshDifference:
    """One mesh: the plane chain's difference from the 3D chain, in % of the 3D value — the largest
    |Δj(plane) − Δj(3D)| along the mesh cycle in % of the largest 3D |Δj|, and |Δk_c| in % of k_c(3D)."""

    mesh: str
    backlash_change_pct: float
    coupled_stiffness_pct: float


@dataclass(frozen=True)
class PlaneVs3D:
    """The statement (module notes). Speeds in rad/s, torques in N·m, times in s."""

    speed_rad_per_s: float
    torque_n_m: float
    size_factor: float
    layers: int
    ring_mounting: str
    flanks: tuple
    temperatures: tuple
    d1_plane: object
    d1_3d: object
    seconds_3d: dict
    nodes_3d: dict
    chain_differences: tuple    # of MeshDifference, sun–planet then planet–ring

    @property
    def d1_depends_on_model(self) -> bool:
        """True if D1's verdict differs between the plane-stress and the 3D FE."""
        return self.d1_plane.verdict != self.d1_3d.verdict


def _rel(a, ref):
    scale = float(np.max(np.abs(ref)))
    d = np.asarray(a) - np.asarray(ref)
    return 100 * float(np.max(np.abs(d))) / scale, 100 * float(np.sqrt(np.mean(d ** 2))) / scale


def _chain_differences(stress, solid):
    """:class:`MeshDifference` of each mesh between the plane-stress and the 3D chain."""
    out = []
    for mesh in ("sun_planet", "planet_ring"):
        a, b = stress.meshes[mesh], solid.meshes[mesh]
        dj_a, dj_b = np.asarray(a.backlash_change_m), np.asarray(b.backlash_change_m)
        out.append(MeshDifference(
            mesh, 100 * float(np.max(np.abs(dj_a - dj_b)) / np.max(np.abs(dj_b))),
            100 * abs(a.stiffness_coupled_n_per_m - b.stiffness_coupled_n_per_m) / abs(b.stiffness_coupled_n_per_m)))
    return tuple(out)


def statement_from_results(stress, strain, solid, op, t_oil_k, size_factor, layers, ring_mounting):
    """:class:`PlaneVs3D` from the three chain results (:class:`~planetherm.validation.chain_result.ChainResult`)."""
    flanks = []
    for g, name in _flanks():
        a, p, s3 = (r.gears[g].loaded_flanks[name] for r in (stress, strain, solid))
        ref = s3.fe_normal_displacement_m
        s_max, s_rms = _rel(a.fe_normal_displacement_m, ref)
        p_max, p_rms = _rel(p.fe_normal_displacement_m, ref)
        flanks.append(FlankError(g, name, MODEL_TITLES[(g, name)], largest_magnitude(a.fe_normal_displacement_m),
                                 largest_magnitude(p.fe_normal_displacement_m), largest_magnitude(ref),
                                 largest_magnitude(s3.fe_mid_plane_normal_displacement_m), s_max, s_rms, p_max, p_rms))
    gears = ("sun", "planet", "ring")
    temps = tuple(GearTemperature(g, stress.gears[g].flank_mean_temperature_k - t_oil_k,
                                  solid.gears[g].flank_mean_temperature_k - t_oil_k) for g in gears)
    return PlaneVs3D(op.sun_speed_rad_per_s, op.sun_torque_n_m, size_factor, layers, ring_mounting,
                     tuple(flanks), temps, d1_results(stress), d1_results(solid),
                     {g: float(solid.gears[g].fe3d_seconds) for g in gears},
                     {g: int(solid.gears[g].fe3d_nodes) for g in gears}, _chain_differences(stress, solid))


def plane_vs_3d_statement(case, op, cache, size_factor: float = SIZE_FACTOR, layers: int = LAYERS,
                          ring_mounting: str = "clamped") -> PlaneVs3D:
    """Run (or take from ``cache``) the three sector chains at ``op`` and state the errors."""
    stress, strain, solid = model_results(case, op, size_factor, layers, ring_mounting, cache)
    return statement_from_results(stress, strain, solid, op, case.lubricant.inlet_temperature_k,
                                  size_factor, layers, ring_mounting)


def add_section(rep, st: PlaneVs3D) -> None:
    """The report section: what was compared, the two tables and which conclusions depend on it."""
    from planetherm.case import rad_per_s_to_rpm

    rep.section("Plane model against 3D at the reference point")
    worst = max(st.flanks, key=lambda f: f.stress_max_pct)
    dj = max(m.backlash_change_pct for m in st.chain_differences)
    kc = max(m.coupled_stiffness_pct for m in st.chain_differences)
    rep.text(f"At {rad_per_s_to_rpm(st.speed_rad_per_s):.0f} rpm, {st.torque_n_m:.0f} N·m the chain ran on the "
             f"same sector meshes (size factor {st.size_factor:g}) with plane stress (the run's model), plane "
             f"strain and 3D ({st.layers} layers over the face width, end faces convecting, ring outer wall "
             + {"clamped": "clamped in all three directions like the study's ANSYS fixed support",
                "radial": "held radially only"}[st.ring_mounting] + "). Errors are the "
             "largest and the RMS difference from the 3D width mean along each loaded flank, in % of the "
             "largest 3D magnitude there.",
             f"Plane stress is off by at most {worst.stress_max_pct:.2f} % ({worst.title}). D1 judged against the "
             f"plane-stress FE: {st.d1_plane.verdict}; against the 3D FE: {st.d1_3d.verdict} — "
             + ("the verdict depends on plane against 3D." if st.d1_depends_on_model else
                "the verdict does not depend on plane against 3D.")
             + " Only D1 compares FE displacements; the other conclusions (T1–T3, B1–B3, K1–K2, N1–N5) use "
             "the FE temperatures and analytic deformation, so they depend on plane against 3D only through the "
             f"temperatures: the 3D chain changes Δj by at most {dj:.2f} % and the "
             f"coupled stiffness by at most {kc:.3f} % here.")
    rep.table(["flank", ("plane stress", "µm"), ("plane strain", "µm"), ("3D width mean", "µm"),
               ("3D mid-plane", "µm"), ("plane stress max", "%"), ("plane stress RMS", "%"),
               ("plane strain max", "%"), ("plane strain RMS", "%")],
              [[f.title, f.stress_m * 1e6, f.strain_m * 1e6, f.solid_mean_m * 1e6, f.solid_mid_m * 1e6,
                f.stress_max_pct, f.stress_rms_pct, f.strain_max_pct, f.strain_rms_pct] for f in st.flanks],
              caption="Flank-normal thermal displacement of largest magnitude and the plane models' error "
                      "against 3D")
    rep.table(["gear", ("plane rise", "K"), ("3D rise", "K"), ("plane − 3D", "% of the 3D rise"),
               ("3D sector chain", "s"), "3D nodes (sector)"],
              [[t.gear, t.plane_rise_k, t.solid_rise_k, t.difference_pct, st.seconds_3d[t.gear],
                st.nodes_3d[t.gear]] for t in st.temperatures],
              caption="Bulk temperature rise (loaded-flank mean above the oil inlet); time of each gear's 3D "
                      "sector solves (every heat solve of the analytic–FE loop and the thermoelastic one)")
    rep.table(["D1 judged against", "verdict", "detail"],
              [["plane-stress FE (the run's model)", st.d1_plane.verdict, st.d1_plane.evidence],
               ["3D FE (width mean)", st.d1_3d.verdict, st.d1_3d.evidence]],
              caption="Claim D1 against each FE model, the analytic model fed by that model's temperatures")
