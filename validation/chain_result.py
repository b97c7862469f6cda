"""Typed results of the thermal chain at one operating point (SI; the unit ends each field name
or is stated in its metadata).

:class:`ChainResult` holds the scalars of the analytic–FE loop, the reference state
(:class:`ReferenceState`, docs/model.md §8) and two mappings: ``gears`` ("sun", "planet", "ring")
of :class:`GearResult` and ``meshes`` ("sun_planet", "planet_ring") of :class:`MeshResult`; a
gear's loaded flanks are :class:`LoadedFlank` in ``GearResult.loaded_flanks``.

Every field declares its unit (and, for arrays, which axis it runs along) in its dataclass
metadata, read by :func:`field_units` and by the labelled sweep data of
:mod:`planetherm.validation.sweep_data`. The cache keeps a result as a flat mapping of arrays
and scalars (npz + JSON, :mod:`planetherm.validation.cache`): :func:`to_flat` and
:func:`from_flat` are the only code that knows that form; it carries :data:`FLAT_FORMAT`, and
:func:`from_flat` refuses any other (an old entry is recomputed, never misread).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

__all__ = ["ReferenceState", "LoadedFlank", "GearResult", "MeshResult", "ChainResult", "to_flat",
           "from_flat", "field_units", "leaves", "FLAT_FORMAT", "FlatFormatError", "GEAR_NAMES",
           "MESH_NAMES", "MESH_SHORT", "LOADED_FLANK_MESH"]

FLAT_FORMAT = 3  # 3: first typed form (the flat keys of the dict the chain returned before)
GEAR_NAMES = ("sun", "planet", "ring")
MESH_NAMES = ("sun_planet", "planet_ring")
MESH_SHORT = {"sun_planet": "sp", "planet_ring": "pr"}
# the loaded flanks of each gear's FE model and the mesh each works in (model.md §3)
LOADED_FLANK_MESH = {"sun": {"drive_flank": "sun_planet"},
                     "planet": {"drive_flank": "sun_planet", "coast_flank": "planet_ring"},
                     "ring": {"drive_flank": "planet_ring"}}


class FlatFormatError(ValueError):
    """A flat (cached) chain result of another format or with missing entries."""


def _q(units: str, flat: str, axis: str | None = None, doc: str = "", default=dataclasses.MISSING):
    """A result field: ``units`` (UDUNITS-style, "1" dimensionless), its key template in the
    flat cache form (``{g}`` gear, ``{m}`` short mesh name, ``{f}`` flank), the axis an array
    runs along (:mod:`planetherm.validation.sweep_data`), a one-line description."""
    return field(default=default, metadata={"units": units, "flat": flat, "axis": axis, "doc": doc})


@dataclass(frozen=True)
class ReferenceState:
    """Temperatures the thermal strains count from (docs/model.md §8), K."""

    assembly_temperature_k: float = _q("K", "T_assembly_k", doc="strain-free assembly temperature")
    carrier_temperature_k: float = _q("K", "T_carrier_k", doc="carrier temperature")
    housing_temperature_k: float = _q("K", "T_housing_k", doc="housing temperature (holds the ring's outer wall)")
    planet_mean_temperature_k: float = _q("K", "T_planet_mean_k", doc="area-mean FE temperature of the planet")


@dataclass(frozen=True, eq=False)
class LoadedFlank:
    """One loaded flank of a gear: FE and analytic flank-normal thermal displacement along it.

    Arrays run along ``radius_m`` (facet midpoints on the involute, increasing).
    ``analytic_held_normal_displacement_m``: ring only (outer wall held by the housing);
    ``fe_mid_plane_normal_displacement_m``: 3D model only (at z = b/2).
    """

    gear: str
    flank: str
    mesh: str
    heat_rate_w: float = _q("W", "heat_rate_{g}_{mesh}_w",
                            doc="analytic frictional heat into all such flanks of all such bodies")
    radius_m: np.ndarray = _q("m", "flank_r_{g}_{f}", "flank", "radius of the flank samples")
    fe_normal_displacement_m: np.ndarray = _q("m", "fe_dn_{g}_{f}", "flank",
                                              "FE flank-normal thermal displacement toward the mate")
    analytic_normal_displacement_m: np.ndarray = _q(
        "m", "an_dn_{g}_{f}", "flank", "analytic flank-normal displacement (the study's model, ring free)")
    analytic_held_normal_displacement_m: np.ndarray | None = _q(
        "m", "an_held_dn_{g}_{f}", "flank", "analytic flank-normal displacement, ring held by the housing",
        default=None)
    fe_mid_plane_normal_displacement_m: np.ndarray | None = _q(
        "m", "fe_dn_mid_{g}_{f}", "flank", "3D FE flank-normal displacement at mid face width", default=None)


@dataclass(frozen=True, eq=False)
class GearResult:
    """FE temperature and thermal deformation of one gear (K, m, Pa, W/m).

    Named circles on the centre line of tooth 0: pitch and base (sun, planet) or root (ring);
    the bore (sun, planet) or outer-wall (ring) value is the mean over that wall. ``None`` where
    a gear has no such circle. ``profile_*``: azimuthal mean of T − T_assembly in radius bins.
    ``*_flank_temperature_k`` run along ``*_flank_radius_m`` (all facets of that flank of every
    tooth, by radius).
    """

    gear: str
    pitch_temperature_k: float = _q("K", "T_{g}_pitch", doc="T at the pitch circle, tooth centre line")
    max_temperature_k: float = _q("K", "T_{g}_max", doc="FE maximum temperature")
    flank_mean_temperature_k: float = _q("K", "T_{g}_flank_mean", doc="mean FE temperature of the loaded flanks")
    heat_in_w_per_m: float = _q("W/m", "heat_in_{g}_w_per_m", doc="FE heat input per metre of face width")
    heat_imbalance: float = _q("1", "heat_imbalance_{g}", doc="relative FE heat-balance imbalance")
    profile_radius_m: np.ndarray = _q("m", "dT_profile_r_{g}", "radius", "radius of the bins")
    profile_delta_t_k: np.ndarray = _q("K", "dT_profile_{g}", "radius", "azimuthal mean of T - T_assembly")
    drive_flank_radius_m: np.ndarray = _q("m", "flank_T_r_{g}_drive_flank", "drive_sample",
                                          "radius of the drive-flank temperature samples")
    drive_flank_temperature_k: np.ndarray = _q("K", "flank_T_{g}_drive_flank", "drive_sample",
                                               "FE temperature on the drive flank")
    coast_flank_radius_m: np.ndarray = _q("m", "flank_T_r_{g}_coast_flank", "coast_sample",
                                          "radius of the coast-flank temperature samples")
    coast_flank_temperature_k: np.ndarray = _q("K", "flank_T_{g}_coast_flank", "coast_sample",
                                               "FE temperature on the coast flank")
    tip_radial_displacement_m: float = _q("m", "fe_ur_{g}_tip", doc="mean FE radial displacement of the tips")
    von_mises_max_pa: float = _q("Pa", "von_mises_{g}_max_pa", doc="largest nodal von Mises stress")
    loaded_flanks: Mapping[str, LoadedFlank] = field(default_factory=dict)
    base_temperature_k: float | None = _q("K", "T_{g}_base", doc="T at the base circle (sun, planet)", default=None)
    bore_temperature_k: float | None = _q("K", "T_{g}_bore", doc="mean T of the bore (sun, planet)", default=None)
    root_temperature_k: float | None = _q("K", "T_{g}_root", doc="T at the root circle (ring)", default=None)
    outer_temperature_k: float | None = _q("K", "T_{g}_outer", doc="mean T of the outer wall (ring)", default=None)
    fe3d_seconds: float | None = _q("s", "fe3d_seconds_{g}", doc="wall time of the 3D solves (3D model)", default=None)
    fe3d_nodes: int | None = _q("1", "fe3d_nodes_{g}", doc="nodes of the 3D mesh (3D model)", default=None)

    def circle_temperature_k(self, where: str) -> float:
        """T at a named circle: "pitch", "max", "flank_mean", "base", "bore", "root" or "outer" (K)."""
        names = {"pitch": self.pitch_temperature_k, "max": self.max_temperature_k,
                 "flank_mean": self.flank_mean_temperature_k, "base": self.base_temperature_k,
                 "bore": self.bore_temperature_k, "root": self.root_temperature_k,
                 "outer": self.outer_temperature_k}
        value = names.get(where)
        if value is None:
            from planetherm.errors import InputError

            raise InputError("where", where, f"one of the {self.gear}'s circles "
                             + ", ".join(k for k, v in names.items() if v is not None))
        return value

    def flank_temperature(self, flank: str) -> tuple[np.ndarray, np.ndarray]:
        """(radius m, FE temperature K) along ``flank`` ("drive_flank" or "coast_flank")."""
        if flank == "drive_flank":
            return self.drive_flank_radius_m, self.drive_flank_temperature_k
        if flank == "coast_flank":
            return self.coast_flank_radius_m, self.coast_flank_temperature_k
        from planetherm.errors import InputError

        raise InputError("flank", flank, "'drive_flank' or 'coast_flank'")


@dataclass(frozen=True, eq=False)
class MeshResult:
    """Contact, backlash, stiffness and thermal transmission error of one mesh (SI).

    Arrays along the line of action run along ``position_m`` (s from the base-circle tangency
    point of the first gear); ``thermal_displacement_m`` along the stiffness cycle's phase
    (fraction of a mesh period, :attr:`stiffness_phase`), ``te_m`` along ``te_phase``; Fourier
    coefficients by harmonic 1, 2, …
    """

    mesh: str
    position_m: np.ndarray = _q("m", "s_{m}", "loa", "position along the line of action")
    bulk_temperature_k: np.ndarray = _q("K", "bulk_T_{m}", "loa", "mean FE flank temperature of the pair")
    flash_temperature_k: np.ndarray = _q("K", "flash_{m}", "loa", "flash temperature rise")
    contact_temperature_k: np.ndarray = _q("K", "contact_T_{m}", "loa", "bulk plus flash temperature")
    friction_coefficient: np.ndarray = _q("1", "mu_{m}", "loa", "friction coefficient")
    peak_pressure_pa: np.ndarray = _q("Pa", "pressure_{m}", "loa", "peak Hertz pressure")
    backlash_nominal_m: float = _q("m", "backlash_nominal_{m}", doc="cold normal backlash j")
    backlash_change_m: np.ndarray = _q("m", "dj_{m}", "loa", "backlash change, exact")
    backlash_change_linearised_m: np.ndarray = _q("m", "dj_lin_{m}", "loa", "backlash change, linearised")
    backlash_change_preheat_m: np.ndarray = _q("m", "dj_preheat_{m}", "loa",
                                               "part of the change from preheating to the oil temperature")
    backlash_change_operating_m: np.ndarray = _q("m", "dj_operating_{m}", "loa",
                                                 "part of the change from the frictional heating")
    stiffness_cold_n_per_m: float = _q("N/m", "km_cold_{m}", doc="cycle-mean cold mesh stiffness")
    stiffness_hot_n_per_m: float = _q("N/m", "km_hot_{m}", doc="cycle-mean mesh stiffness with E(T)")
    stiffness_coupled_n_per_m: float = _q("N/m", "kc_{m}", doc="cycle-mean coupled stiffness 1/kc = 1/km + 1/kT")
    stiffness_thermal_n_per_m: float = _q("N/m", "kt_{m}", doc="mean thermal 'stiffness' kT = Fn/|delta_T|")
    thermal_displacement_m: np.ndarray = _q("m", "delta_t_{m}", "stiffness_phase",
                                            "thermal displacement delta_T over the mesh cycle")
    stiffness_cold_cos_n_per_m: np.ndarray = _q("N/m", "k_cold_cos_{m}", "stiffness_harmonic", "cold stiffness, cosine terms")
    stiffness_cold_sin_n_per_m: np.ndarray = _q("N/m", "k_cold_sin_{m}", "stiffness_harmonic", "cold stiffness, sine terms")
    stiffness_hot_cos_n_per_m: np.ndarray = _q("N/m", "k_hot_cos_{m}", "stiffness_harmonic", "hot stiffness, cosine terms")
    stiffness_hot_sin_n_per_m: np.ndarray = _q("N/m", "k_hot_sin_{m}", "stiffness_harmonic", "hot stiffness, sine terms")
    half_backlash_cold_m: float = _q("m", "half_backlash_cold_{m}", doc="cold half backlash (dynamics)")
    half_backlash_hot_m: float = _q("m", "half_backlash_hot_{m}", doc="hot half backlash at the pitch point (dynamics)")
    te_phase: np.ndarray = _q("1", "te_phase_{m}", "te_phase", "mesh-cycle phase of the thermal TE samples")
    te_m: np.ndarray = _q("m", "te_{m}", "te_phase", "thermal transmission error, positive = the mesh closes")
    te_mean_m: float = _q("m", "te_mean_{m}", doc="mean thermal TE")
    te_cos_m: np.ndarray = _q("m", "te_cos_{m}", "te_harmonic", "thermal TE, cosine terms")
    te_sin_m: np.ndarray = _q("m", "te_sin_{m}", "te_harmonic", "thermal TE, sine terms")
    te_peak_to_peak_m: float = _q("m", "te_pp_{m}", doc="peak-to-peak thermal TE")
    te_pitch_mismatch_m: float = _q("m", "te_pitch_mismatch_{m}", doc="hot base-pitch mismatch")
    te_separated: bool = _q("1", "te_separated_{m}", doc="a pair in geometric contact carries no load")

    @property
    def stiffness_phase(self) -> np.ndarray:
        """Phase of the stiffness-cycle samples (fractions of a mesh period, [0, 1), uniform)."""
        return np.linspace(0.0, 1.0, len(self.thermal_displacement_m), endpoint=False)


@dataclass(frozen=True, eq=False)
class ChainResult:
    """The thermal chain at one operating point (module notes).

    ``iterations`` of the analytic–FE loop, ``loop_change_k`` its last change of the flank bulk
    temperatures (K), ``oil_temperature_k`` the contact-oil temperature of its last pass (K, the
    mean flank bulk temperature); ``reference`` the reference state; ``gears``, ``meshes``.
    """

    iterations: int = _q("1", "iterations", doc="analytic-FE loop iterations")
    loop_change_k: float = _q("K", "loop_change_k", doc="last change of the flank bulk temperatures")
    oil_temperature_k: float = _q("K", "oil_temperature_k", doc="contact-oil temperature")
    reference: ReferenceState
    gears: Mapping[str, GearResult] = field(default_factory=dict)
    meshes: Mapping[str, MeshResult] = field(default_factory=dict)

    def mesh(self, short: str) -> MeshResult:
        """The mesh of a short name "sp" or "pr"."""
        return self.meshes[{v: k for k, v in MESH_SHORT.items()}[short]]


def _quantities(cls):
    return [f for f in dataclasses.fields(cls) if "units" in f.metadata]


def field_units(cls) -> dict:
    """{field name: unit} of a result class."""
    return {f.name: f.metadata["units"] for f in _quantities(cls)}


def _subst(spec, **names) -> str:
    return spec.metadata["flat"].format(**names)


def _objects(res: ChainResult):
    """(object, template names) of every typed part of ``res``."""
    yield res, {}
    yield res.reference, {}
    for g, gr in res.gears.items():
        yield gr, {"g": g}
        for name, fl in gr.loaded_flanks.items():
            yield fl, {"g": g, "f": name, "mesh": fl.mesh}
    for m, mr in res.meshes.items():
        yield mr, {"m": MESH_SHORT[m]}


def leaves(res: ChainResult):
    """(attribute path, value) of every quantity of ``res`` that is set, e.g.
    ``("gears['sun'].max_temperature_k", 353.2)``."""
    yield from ((p, v) for p, v, _ in _leaves(res))


def _leaves(res):
    for obj, names in _objects(res):
        if isinstance(obj, ChainResult):
            where = ""
        elif isinstance(obj, ReferenceState):
            where = "reference."
        elif isinstance(obj, GearResult):
            where = f"gears[{obj.gear!r}]."
        elif isinstance(obj, LoadedFlank):
            where = f"gears[{obj.gear!r}].loaded_flanks[{obj.flank!r}]."
        else:
            where = f"meshes[{obj.mesh!r}]."
        for f in _quantities(type(obj)):
            v = getattr(obj, f.name)
            if v is not None:
                yield where + f.name, v, _subst(f, **names)


def to_flat(res: ChainResult) -> dict:
    """The cache form: {flat key: numpy array or Python scalar}, with ``chain_result_format``."""
    out = {"chain_result_format": FLAT_FORMAT}
    for _, v, key in _leaves(res):
        out[key] = np.asarray(v) if isinstance(v, np.ndarray) else v
    return out


def _build(cls, flat, names, **fixed):
    kw = dict(fixed)
    for f in _quantities(cls):
        key = _subst(f, **names)
        if key in flat:
            v = flat[key]
            kw[f.name] = np.asarray(v) if isinstance(v, np.ndarray) else v
        elif f.default is dataclasses.MISSING:
            raise FlatFormatError(f"flat chain result lacks {key!r}")
    return cls(**kw)


def from_flat(flat: Mapping, loaded_flanks: Mapping[str, Mapping[str, str]] = LOADED_FLANK_MESH) -> ChainResult:
    """The :class:`ChainResult` of a cache form written by :func:`to_flat`.

    ``loaded_flanks``: {gear: {flank: mesh}} of the chain (:data:`LOADED_FLANK_MESH`). Raises :class:`FlatFormatError` for
    another format or missing entries (the caller recomputes).
    """
    if flat.get("chain_result_format") != FLAT_FORMAT:
        raise FlatFormatError(f"chain result format {flat.get('chain_result_format')!r}, not {FLAT_FORMAT}")
    gears = {}
    for g in GEAR_NAMES:
        fl = {name: _build(LoadedFlank, flat, {"g": g, "f": name, "mesh": mesh}, gear=g, flank=name, mesh=mesh)
              for name, mesh in loaded_flanks[g].items()}
        gears[g] = _build(GearResult, flat, {"g": g}, gear=g, loaded_flanks=fl)
    meshes = {m: _build(MeshResult, flat, {"m": MESH_SHORT[m]}, mesh=m) for m in MESH_NAMES}
    top = _build(ChainResult, flat, {}, reference=_build(ReferenceState, flat, {}), gears=gears, meshes=meshes)
    return dataclasses.replace(top, iterations=int(top.iterations))
