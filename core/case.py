"""Case data: materials, lubricant, operating points, sweeps — frozen, validated, SI inside.

A case file is TOML in engineering units (mm, deg, rpm, N·m, °C, cSt, GPa, µm); every key may
also be given in SI under the dataclass field name (``module_m = 0.002``). :func:`load_case`
(:mod:`planetherm.case_file`, the table of keys and units) converts at this edge; nothing below
this module sees anything but SI (kelvin for temperatures). Every dataclass checks all its
fields and reports every problem at once (plausibility bounds, not just physical ones).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
import math

from planetherm.errors import InputError, Problems, suggest
from planetherm.geometry.gearset import GearSet

__all__ = ["Material", "Lubricant", "OperatingPoint", "Sweeps", "DynamicsSettings", "ThermalState",
           "ModelOptions", "Case", "load_case",
           "reference_case_path", "case_to_toml", "rpm_to_rad_per_s", "rad_per_s_to_rpm"]

ZERO_CELSIUS_K = 273.15


def rpm_to_rad_per_s(rpm):
    """Convert rev/min to rad/s."""
    return rpm * (2.0 * math.pi / 60.0)


def rad_per_s_to_rpm(omega):
    """Convert rad/s to rev/min."""
    return omega * (60.0 / (2.0 * math.pi))


@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic, thermally conducting gear material (SI).

    ``youngs_modulus_at`` follows model.md §3: E(T) = E_0 [1 − k_E (T − T_0)].
    """

    name: str = "20CrMnTi"
    youngs_modulus_pa: float = 207e9
    poisson_ratio: float = 0.3
    thermal_expansion_per_k: float = 11.5e-6
    conductivity_w_per_m_k: float = 46.0
    density_kg_per_m3: float = 7850.0
    specific_heat_j_per_kg_k: float = 470.0
    youngs_modulus_temp_coef_per_k: float = 3.0e-4
    reference_temperature_k: float = 293.15
    surface_roughness_ra_m: float = 0.4e-6

    def __post_init__(self):
        f = "material."
        p = Problems()
        _check_name(p, f + "name", self.name)
        # plausible gear materials: polymers (E ~ 1 GPa, λ ~ 0.2) to cemented carbide
        p.range(f + "youngs_modulus_pa", self.youngs_modulus_pa, lo=1e8, hi=1.2e12)
        p.range(f + "poisson_ratio", self.poisson_ratio, lo=0.0, hi=0.5, hi_open=True)
        p.range(f + "thermal_expansion_per_k", self.thermal_expansion_per_k, lo=0.0, hi=1e-3)
        p.range(f + "conductivity_w_per_m_k", self.conductivity_w_per_m_k, lo=0.01, hi=1e3)
        p.range(f + "density_kg_per_m3", self.density_kg_per_m3, lo=100, hi=3e4)
        p.range(f + "specific_heat_j_per_kg_k", self.specific_heat_j_per_kg_k, lo=50, hi=1e4)
        p.range(f + "youngs_modulus_temp_coef_per_k", self.youngs_modulus_temp_coef_per_k, lo=0, hi=2e-3)
        p.range(f + "reference_temperature_k", self.reference_temperature_k, lo=173.15, hi=773.15)
        p.range(f + "surface_roughness_ra_m", self.surface_roughness_ra_m, lo=0, hi=1e-4)
        p.raise_if_any()

    def youngs_modulus_at(self, temperature_k):
        """Young's modulus (Pa) at ``temperature_k`` (K), model.md §3 linear law."""
        return self.youngs_modulus_pa * (
            1.0 - self.youngs_modulus_temp_coef_per_k * (temperature_k - self.reference_temperature_k))

    @property
    def thermal_effusivity(self) -> float:
        """B = √(λ ρ c) (W s^½ m⁻² K⁻¹), Blok's thermal contact coefficient."""
        return math.sqrt(self.conductivity_w_per_m_k * self.density_kg_per_m3 * self.specific_heat_j_per_kg_k)

    @property
    def thermal_diffusivity_m2_per_s(self) -> float:
        """κ = λ/(ρ c) (m²/s)."""
        return self.conductivity_w_per_m_k / (self.density_kg_per_m3 * self.specific_heat_j_per_kg_k)


MEDIA = ("oil", "air", "mist")
MAX_NAME_CHARS = 500
# plausibility bounds shared by the operating point and the sweeps: 1 to 100 000 rpm, 0.01 N·m to 1 MN·m
SPEED_RANGE = dict(lo=rpm_to_rad_per_s(1.0), hi=rpm_to_rad_per_s(1e5))
TORQUE_RANGE = dict(lo=0.01, hi=1e6)
MAX_SWEEP_POINTS = 200  # per operating condition; every point is a full FE chain
OMEGA_MAX = 20.0


def _check_name(p: Problems, field: str, value) -> None:
    if not isinstance(value, str) or len(value) > MAX_NAME_CHARS:
        p.add(field, value, f"a string of at most {MAX_NAME_CHARS} characters")


@dataclass(frozen=True)
class Lubricant:
    """Gear oil and the medium the gears run in (SI).

    Viscosity–temperature law from the two ISO 3104 kinematic viscosities (Walther/ASTM D341 by
    default, in :mod:`planetherm.analytic`). ``medium`` is what wets flanks and end faces for
    convection: pure ``"oil"``, ``"air"``, or an oil–air ``"mist"`` with ``oil_volume_fraction``
    (model.md §4).
    """

    name: str = "ISO VG 68 mineral"
    kinematic_viscosity_40_m2_per_s: float = 68e-6
    kinematic_viscosity_100_m2_per_s: float = 8.7e-6
    density_15_kg_per_m3: float = 880.0
    specific_heat_j_per_kg_k: float = 1950.0
    conductivity_w_per_m_k: float = 0.13
    inlet_temperature_k: float = 343.15
    medium: str = "mist"
    oil_volume_fraction: float = 0.01

    def __post_init__(self):
        f = "lubricant."
        p = Problems()
        _check_name(p, f + "name", self.name)
        # ISO VG 2 (2 mm²/s at 40 °C) to VG 10000
        ok40 = p.range(f + "kinematic_viscosity_40_m2_per_s", self.kinematic_viscosity_40_m2_per_s,
                       lo=1e-6, hi=1e-2)
        p.range(f + "kinematic_viscosity_100_m2_per_s", self.kinematic_viscosity_100_m2_per_s,
                lo=1e-7, hi=self.kinematic_viscosity_40_m2_per_s if ok40 else 1e-2, hi_open=ok40)
        p.range(f + "density_15_kg_per_m3", self.density_15_kg_per_m3, lo=500, hi=2000)
        p.range(f + "specific_heat_j_per_kg_k", self.specific_heat_j_per_kg_k, lo=500, hi=1e4)
        p.range(f + "conductivity_w_per_m_k", self.conductivity_w_per_m_k, lo=0.01, hi=10)
        p.range(f + "inlet_temperature_k", self.inlet_temperature_k, lo=230, hi=450)
        if not isinstance(self.medium, str) or self.medium not in MEDIA:
            p.add(f + "medium", self.medium, "one of " + ", ".join(map(repr, MEDIA)),
                  suggest(str(self.medium), MEDIA))
        p.range(f + "oil_volume_fraction", self.oil_volume_fraction, lo=0, hi=1)
        p.raise_if_any()


@dataclass(frozen=True)
class OperatingPoint:
    """Sun input speed (rad/s, absolute frame) and sun input torque (N·m); ring fixed."""

    sun_speed_rad_per_s: float = rpm_to_rad_per_s(5000.0)
    sun_torque_n_m: float = 100.0

    def __post_init__(self):
        p = Problems()
        p.range("operating_point.sun_speed_rad_per_s", self.sun_speed_rad_per_s, **SPEED_RANGE)
        p.range("operating_point.sun_torque_n_m", self.sun_torque_n_m, **TORQUE_RANGE)
        p.raise_if_any()

    @property
    def speed_rpm(self) -> float:
        return rad_per_s_to_rpm(self.sun_speed_rad_per_s)


@dataclass(frozen=True)
class Sweeps:
    """The study's two operating conditions (SI): speed sweep at fixed torque, torque sweep at fixed speed."""

    speed_torque_n_m: float = 100.0
    speed_rad_per_s: tuple = tuple(rpm_to_rad_per_s(n) for n in
                                   (1000., 2000., 3000., 5000., 7500., 10000., 12500., 15000., 17500., 20000.))
    torque_speed_rad_per_s: float = rpm_to_rad_per_s(5000.0)
    torque_n_m: tuple = (100., 140., 180., 220., 260., 300., 360.)

    def __post_init__(self):
        p = Problems()
        for name, bounds in (("speed_rad_per_s", SPEED_RANGE), ("torque_n_m", TORQUE_RANGE)):
            raw = getattr(self, name)
            if isinstance(raw, (str, bytes)) or not hasattr(raw, "__len__"):
                p.add(f"sweeps.{name}", raw, "a list of numbers")
                continue
            if not 2 <= len(raw) <= MAX_SWEEP_POINTS:
                p.add(f"sweeps.{name}", raw, f"from 2 to {MAX_SWEEP_POINTS} values")
                continue
            good = [p.range(f"sweeps.{name}[{i}]", v, **bounds) for i, v in enumerate(raw)]
            if not all(good):
                continue
            vals = tuple(float(v) for v in raw)
            object.__setattr__(self, name, vals)
            if any(b <= a for a, b in zip(vals, vals[1:])):
                p.add(f"sweeps.{name}", raw, "strictly increasing values")
        p.range("sweeps.speed_torque_n_m", self.speed_torque_n_m, **TORQUE_RANGE)
        p.range("sweeps.torque_speed_rad_per_s", self.torque_speed_rad_per_s, **SPEED_RANGE)
        p.raise_if_any()

    def speed_points(self) -> list[OperatingPoint]:
        return [OperatingPoint(w, self.speed_torque_n_m) for w in self.speed_rad_per_s]

    def torque_points(self) -> list[OperatingPoint]:
        return [OperatingPoint(self.torque_speed_rad_per_s, t) for t in self.torque_n_m]


THERMAL_OMEGA = ("extend", "restrict")


@dataclass(frozen=True)
class DynamicsSettings:
    """Parameters of the nonlinear dynamic model that the study does not give (SI).

    ``damping_ratio`` ζ of both meshes; ``transmission_error_m`` amplitude of the first harmonic
    of the static transmission error of each mesh (manufacturing error, the same in the original
    and the thermal system; 5 µm is about ISO 1328-1 grade 6–7 for m = 2 mm);
    ``friction_coefficient`` μ of the tooth friction forces; the Ω range of the bifurcation
    diagrams, Ω = ω_m/ω_n. ``thermal_omega``: how the thermal diagrams cover that range —
    ``"extend"`` (the default) computes thermal operating points at sun speeds up to the one of
    ``omega_max`` at the speed sweep's torque, so that every Ω has thermal data of its own
    operating point; ``"restrict"`` draws the thermal diagrams only over the Ω range of the
    case's speed sweep. Thermal data are never held constant beyond the computed speeds.
    """

    damping_ratio: float = 0.05
    transmission_error_m: float = 5e-6
    friction_coefficient: float = 0.05
    omega_min: float = 0.05
    omega_max: float = 2.0
    thermal_omega: str = "extend"

    def __post_init__(self):
        f = "dynamics."
        p = Problems()
        if not isinstance(self.thermal_omega, str) or self.thermal_omega not in THERMAL_OMEGA:
            p.add(f + "thermal_omega", self.thermal_omega, "one of " + ", ".join(map(repr, THERMAL_OMEGA)),
                  suggest(str(self.thermal_omega), THERMAL_OMEGA))
        p.range(f + "damping_ratio", self.damping_ratio, lo=0, hi=1)
        p.range(f + "transmission_error_m", self.transmission_error_m, lo=0, hi=1e-3)
        p.range(f + "friction_coefficient", self.friction_coefficient, lo=0, hi=0.5)
        # Ω = ω_m/ω_n: below 1e-3 the transient alone needs > 1e3 natural periods per mesh period
        lo_ok = p.range(f + "omega_min", self.omega_min, lo=1e-3, hi=OMEGA_MAX)
        p.range(f + "omega_max", self.omega_max, lo=self.omega_min if lo_ok else 1e-3, hi=OMEGA_MAX,
                lo_open=True)
        p.raise_if_any()


TEMPERATURE_KEYWORDS = ("assembly", "oil", "planet_mean")


def _temperature_choice(p: Problems, field: str, value):
    """A temperature (K, float) or one of :data:`TEMPERATURE_KEYWORDS` (problems go to ``p``)."""
    if isinstance(value, str):
        if value not in TEMPERATURE_KEYWORDS:
            p.add(field, value, "a temperature or one of " + ", ".join(map(repr, TEMPERATURE_KEYWORDS)),
                  suggest(value, TEMPERATURE_KEYWORDS))
        return value
    return float(value) if p.range(field, value, lo=150.0, hi=700.0) else value


@dataclass(frozen=True)
class ThermalState:
    """The thermal reference state of the set (SI, docs/model.md §8 "reference state").

    Every thermal strain counts from ``assembly_temperature_k``, the temperature at which the
    set was cut and assembled (its nominal geometry and backlash). ``carrier_temperature_k`` and
    ``housing_temperature_k`` (the housing holds the ring's outer wall) are each a temperature
    (K) or a keyword: ``"assembly"`` (they stay at the assembly temperature), ``"oil"`` (the oil
    inlet temperature: what a gearbox at steady state has, the default) or ``"planet_mean"``
    (the planets' mean FE temperature). ``carrier_expansion_per_k`` and
    ``housing_expansion_per_k``: their expansion coefficients α (1/K); None (the default) takes
    the gear material's α, so that a uniform rise of everything stays a homothety.
    """

    assembly_temperature_k: float = 293.15
    carrier_temperature_k: object = "oil"
    housing_temperature_k: object = "oil"
    carrier_expansion_per_k: float | None = None
    housing_expansion_per_k: float | None = None

    def __post_init__(self):
        f = "thermal_state."
        p = Problems()
        p.range(f + "assembly_temperature_k", self.assembly_temperature_k, lo=150.0, hi=700.0)
        for name in ("carrier_temperature_k", "housing_temperature_k"):
            object.__setattr__(self, name, _temperature_choice(p, f + name, getattr(self, name)))
        for name in ("carrier_expansion_per_k", "housing_expansion_per_k"):
            if getattr(self, name) is not None:
                p.range(f + name, getattr(self, name), lo=0.0, hi=1e-4)
        p.raise_if_any()

    def expansion_per_k(self, which: str, material_expansion_per_k: float) -> float:
        """α (1/K) of "carrier" or "housing": its own, or the gear material's when not given."""
        v = getattr(self, f"{which}_expansion_per_k")
        return float(material_expansion_per_k if v is None else v)

    def resolve(self, which: str, oil_k: float, planet_mean_k: float | None = None) -> float:
        """The temperature (K) of ``which`` ("carrier" or "housing") for an oil temperature
        ``oil_k`` and the planets' mean temperature ``planet_mean_k`` (K)."""
        v = getattr(self, f"{which}_temperature_k")
        if v == "assembly":
            return float(self.assembly_temperature_k)
        if v == "oil":
            return float(oil_k)
        if v == "planet_mean":
            if planet_mean_k is None:
                raise InputError(f"thermal_state.{which}_temperature_k", v, "a planet temperature to refer to")
            return float(planet_mean_k)
        return float(v)

    def describe(self, material_expansion_per_k: float | None = None) -> str:
        """The reference state in words (for reports)."""
        def say(v):
            if isinstance(v, str):
                return {"assembly": "at the assembly temperature", "oil": "at the oil inlet temperature",
                        "planet_mean": "at the planets' mean temperature"}[v]
            return f"at {v - ZERO_CELSIUS_K:.1f} °C"
        def alpha(v):
            if v is not None:
                return f"α = {v:.3g} 1/K"
            return "α of the gears" if material_expansion_per_k is None else f"α = {material_expansion_per_k:.3g} 1/K"
        return (f"thermal strains count from the assembly temperature "
                f"{self.assembly_temperature_k - ZERO_CELSIUS_K:.1f} °C; carrier "
                f"{say(self.carrier_temperature_k)} ({alpha(self.carrier_expansion_per_k)}); housing holding "
                f"the ring's outer wall {say(self.housing_temperature_k)} ({alpha(self.housing_expansion_per_k)})")


MIST_RULES = ("volume", "dilute")
FLANK_LENGTHS = ("pitch_radius", "tooth_depth")


@dataclass(frozen=True)
class ModelOptions:
    """The least certain modelling inputs, as named options (docs/model.md §3–4; the
    ranges of ``planetherm sensitivity`` are in :mod:`planetherm.validation.sensitivity`).

    ``mist_property_rule``: ``"volume"`` — every property of the oil–air mist volume-weighted
    (homogeneous mixture; the default) — or ``"dilute"`` — a dilute suspension of droplets in
    air: Einstein's viscosity μ = μ_a(1 + 2.5φ) and Maxwell's conductivity, ρ and ρc_p
    volume-weighted. ``flank_length_scale``: characteristic length L of the Handschuh flank
    correlation, the pitch radius (default) or the tooth depth (h_a + h_f)·m.
    ``convection_factor`` multiplies every convection coefficient (flanks and end faces);
    ``friction_factor`` multiplies the friction coefficient of the friction model.
    """

    mist_property_rule: str = "volume"
    flank_length_scale: str = "pitch_radius"
    convection_factor: float = 1.0
    friction_factor: float = 1.0

    def __post_init__(self):
        f = "model."
        p = Problems()
        for name, allowed in (("mist_property_rule", MIST_RULES), ("flank_length_scale", FLANK_LENGTHS)):
            v = getattr(self, name)
            if not isinstance(v, str) or v not in allowed:
                p.add(f + name, v, "one of " + ", ".join(map(repr, allowed)), suggest(str(v), allowed))
        p.range(f + "convection_factor", self.convection_factor, lo=0.05, hi=20.0)
        p.range(f + "friction_factor", self.friction_factor, lo=0.05, hi=5.0)
        p.raise_if_any()


@dataclass(frozen=True)
class Case:
    """Everything one analysis needs. One material for sun, planets and ring."""

    gearset: GearSet = field(default_factory=GearSet)
    material: Material = field(default_factory=Material)
    lubricant: Lubricant = field(default_factory=Lubricant)
    operating_point: OperatingPoint = field(default_factory=OperatingPoint)
    sweeps: Sweeps = field(default_factory=Sweeps)
    dynamics: DynamicsSettings = field(default_factory=DynamicsSettings)
    thermal_state: ThermalState = field(default_factory=ThermalState)
    model: ModelOptions = field(default_factory=ModelOptions)
    title: str = ""

    def __post_init__(self):
        p = Problems()
        _check_name(p, "title", self.title)
        p.raise_if_any()

    def to_dict(self) -> dict:
        """Plain nested dict in SI (for hashing, JSON and reports)."""
        return asdict(self)


def case_to_toml(case: Case, header: str = "case as used (written by planetherm)") -> str:
    """The case as a TOML document in SI field names, written by :mod:`tomli_w`.

    Every section is the dataclass's fields under their own names (floats exact), which
    :func:`load_case` reads back to an equal case; ``header`` becomes a comment line on top.
    """
    from planetherm.case_toml import case_document, dumps

    return dumps(case_document(case), header)


# the TOML edge (keys, units, defensive reading) lives in its own module; imported last because
# it builds on the dataclasses above
from planetherm.case_file import load_case, reference_case_path  # noqa: E402
