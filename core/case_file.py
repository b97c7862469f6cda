"""The TOML edge of a case: one table of keys, quantities and units, read defensively.

Every accepted key of every section comes from :data:`SECTIONS`: a :class:`Key` names the
dataclass field (SI), the quantity (which fixes the units the key may carry) and the value's
kind. The same table generates the unit conversion, the type check, the "known keys" hint and
the restatement of every error in the key, unit and value the user wrote. Temperature offsets
apply only to the ``temperature`` quantity; per-degree units (``_per_c``, ``_w_per_m_c``) are
the same number as per kelvin.

Adding a section is a few lines: a dataclass that validates itself with
:class:`planetherm.errors.Problems`, and an entry in :data:`SECTIONS`, e.g.::

    "thermal_state": Section(ThermalState, (
        Key("assembly_temperature_k", "temperature", kind="number_or_keyword",
            keywords=("assembly", "oil", "planet_mean")),
        Key("carrier_temperature_k", "temperature", stem="carrier_temperature",
            kind="number_or_keyword", keywords=(...), units=CELSIUS_BARE + QUANTITIES["temperature"]),
    )),
"""
from __future__ import annotations

import math
import os
import stat
from dataclasses import dataclass
from pathlib import Path

try:  # Python ≥ 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover
    import tomli as tomllib

from planetherm.case import (Case, DynamicsSettings, Lubricant, Material, ModelOptions, OperatingPoint,
                             Sweeps, TEMPERATURE_KEYWORDS, ThermalState, ZERO_CELSIUS_K, MAX_SWEEP_POINTS)
from planetherm.errors import InputError, Problem, Problems, restate, suggest
from planetherm.geometry.gearset import GearSet

__all__ = ["Unit", "Key", "Section", "QUANTITIES", "SECTIONS", "load_case", "reference_case_path",
           "known_keys", "MAX_CASE_BYTES"]

MAX_CASE_BYTES = 1_000_000  # a case file is a few kB; anything larger is not one


@dataclass(frozen=True)
class Unit:
    """An edge unit: key suffix, label, and SI = value·scale + offset."""

    suffix: str
    label: str
    scale: float = 1.0
    offset: float = 0.0

    def to_si(self, v):
        return v * self.scale + self.offset

    def from_si(self, v):
        return (v - self.offset) / self.scale


# first unit of each quantity: the one the reference file uses and hints show
QUANTITIES: dict[str, tuple[Unit, ...]] = {
    "length": (Unit("_mm", "mm", 1e-3), Unit("_um", "µm", 1e-6), Unit("_m", "m")),
    "small_length": (Unit("_um", "µm", 1e-6), Unit("_mm", "mm", 1e-3), Unit("_m", "m")),
    "angle": (Unit("_deg", "deg", math.pi / 180.0), Unit("_rad", "rad")),
    "modulus": (Unit("_gpa", "GPa", 1e9), Unit("_pa", "Pa")),
    "temperature": (Unit("_c", "°C", 1.0, ZERO_CELSIUS_K), Unit("_k", "K")),
    "per_degree": (Unit("_per_k", "1/K"), Unit("_per_c", "1/°C")),
    "conductivity": (Unit("_w_per_m_k", "W/(m·K)"), Unit("_w_per_m_c", "W/(m·°C)")),
    "specific_heat": (Unit("_j_per_kg_k", "J/(kg·K)"), Unit("_j_per_kg_c", "J/(kg·°C)")),
    "density": (Unit("_kg_per_m3", "kg/m³"),),
    "viscosity": (Unit("_cst", "mm²/s", 1e-6), Unit("_m2_per_s", "m²/s")),
    "speed": (Unit("_rpm", "rpm", 2.0 * math.pi / 60.0), Unit("_rad_per_s", "rad/s")),
    "torque": (Unit("_n_m", "N·m"),),
    "number": (Unit("", ""),),
}
CELSIUS_BARE = (Unit("", "°C", 1.0, ZERO_CELSIUS_K),)  # for keys without a unit suffix, in °C
KINDS = ("float", "int", "str", "floats", "number_or_keyword")


@dataclass(frozen=True)
class Key:
    """One field of a section at the edge.

    ``field``: dataclass field (SI). ``quantity``: a key of :data:`QUANTITIES`. ``kind``: "float",
    "int", "str", "floats" (a list) or "number_or_keyword" (a number or one of ``keywords``).
    ``stem``: edge keys are stem + unit suffix (default: ``field`` without its SI suffix);
    ``aliases``: further stems, the first one shown in hints; ``units``: replaces the quantity's
    units; ``shown``: index of the unit shown in hints.
    """

    field: str
    quantity: str = "number"
    kind: str = "float"
    stem: str = ""
    aliases: tuple = ()
    keywords: tuple = ()
    units: tuple = ()
    shown: int = 0

    def unit_list(self) -> tuple[Unit, ...]:
        return self.units or QUANTITIES[self.quantity]

    def stems(self) -> tuple[str, ...]:
        stem = self.stem
        if not stem:
            si = [u.suffix for u in QUANTITIES[self.quantity] if u.scale == 1 and u.offset == 0
                  and self.field.endswith(u.suffix)]
            stem = self.field[: len(self.field) - len(si[0])] if si and si[0] else self.field
        return tuple(self.aliases) + (stem,)

    def edge_keys(self) -> dict[str, Unit]:
        return {s + u.suffix: u for s in self.stems() for u in self.unit_list()}

    def shown_key(self) -> str:
        return self.stems()[0] + self.unit_list()[self.shown].suffix


@dataclass(frozen=True)
class Section:
    """A case section: the dataclass built from it and its keys."""

    cls: type
    keys: tuple

    def lookup(self) -> dict[str, tuple[Key, Unit]]:
        return {k: (key, u) for key in self.keys for k, u in key.edge_keys().items()}


def _gear_keys():
    L, N = "length", "number"
    keys = [Key("module_m", L), Key("z_sun", N, "int"), Key("z_planet", N, "int"), Key("z_ring", N, "int"),
            Key("n_planets", N, "int"), Key("pressure_angle_rad", "angle"), Key("face_width_m", L)]
    keys += [Key(f"x_{g}", N) for g in ("sun", "planet", "ring")]
    keys += [Key(n, N) for n in ("addendum_coef", "dedendum_coef", "root_fillet_coef")]
    keys += [Key(n, L) for n in ("bore_radius_sun_m", "bore_radius_planet_m", "ring_outer_radius_m")]
    keys += [Key(f"thickness_allowance_{g}_m", L) for g in ("sun", "planet", "ring")]
    return tuple(keys)


SECTIONS: dict[str, Section] = {
    "gearset": Section(GearSet, _gear_keys()),
    "material": Section(Material, (
        Key("name", kind="str"), Key("youngs_modulus_pa", "modulus"), Key("poisson_ratio"),
        Key("thermal_expansion_per_k", "per_degree"), Key("conductivity_w_per_m_k", "conductivity"),
        Key("density_kg_per_m3", "density"), Key("specific_heat_j_per_kg_k", "specific_heat"),
        Key("youngs_modulus_temp_coef_per_k", "per_degree"), Key("reference_temperature_k", "temperature"),
        Key("surface_roughness_ra_m", "small_length"))),
    "lubricant": Section(Lubricant, (
        Key("name", kind="str"), Key("kinematic_viscosity_40_m2_per_s", "viscosity"),
        Key("kinematic_viscosity_100_m2_per_s", "viscosity"), Key("density_15_kg_per_m3", "density"),
        Key("specific_heat_j_per_kg_k", "specific_heat"), Key("conductivity_w_per_m_k", "conductivity"),
        Key("inlet_temperature_k", "temperature"), Key("medium", kind="str"), Key("oil_volume_fraction"))),
    "operating_point": Section(OperatingPoint, (
        Key("sun_speed_rad_per_s", "speed", aliases=("speed",)),
        Key("sun_torque_n_m", "torque", aliases=("torque",)))),
    "sweeps": Section(Sweeps, (
        Key("speed_torque_n_m", "torque"), Key("speed_rad_per_s", "speed", "floats"),
        Key("torque_speed_rad_per_s", "speed"), Key("torque_n_m", "torque", "floats"))),
    "dynamics": Section(DynamicsSettings, (
        Key("damping_ratio"), Key("transmission_error_m", "small_length"), Key("friction_coefficient"),
        Key("omega_min"), Key("omega_max"), Key("thermal_omega", kind="str"))),
    "thermal_state": Section(ThermalState, (
        Key("assembly_temperature_k", "temperature"),
        Key("carrier_temperature_k", "temperature", "number_or_keyword", keywords=TEMPERATURE_KEYWORDS),
        Key("housing_temperature_k", "temperature", "number_or_keyword", keywords=TEMPERATURE_KEYWORDS),
        Key("carrier_expansion_per_k", "per_degree"), Key("housing_expansion_per_k", "per_degree"))),
    "model": Section(ModelOptions, (
        Key("mist_property_rule", kind="str"), Key("flank_length_scale", kind="str"),
        Key("convection_factor"), Key("friction_factor"))),
}
TOP_LEVEL = ("title",)


def known_keys(section: str) -> list[str]:
    """The keys a hint lists for ``section``: one per field, in the unit of the reference file."""
    return sorted(k.shown_key() for k in SECTIONS[section].keys)


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _type_name(v) -> str:
    return {str: "a string", bool: "a boolean", dict: "a table", list: "a list"}.get(type(v), type(v).__name__)


def _convert(p: Problems, where: str, key: Key, unit: Unit, v):
    """The SI value of ``v`` for ``key`` in ``unit``, or None after recording a problem."""
    label = f" ({unit.label})" if unit.label else ""
    if key.kind == "str":
        if isinstance(v, str):
            return v
        p.add(where, v, f"a string (got {_type_name(v)})")
    elif key.kind == "number_or_keyword" and isinstance(v, str):
        if v in key.keywords:
            return v
        p.add(where, v, "a number" + label + " or one of " + ", ".join(map(repr, key.keywords)),
              suggest(v, key.keywords))
    elif key.kind == "floats":
        if not isinstance(v, list):
            p.add(where, v, f"a list of numbers{label} (got {_type_name(v)})")
        elif not 2 <= len(v) <= MAX_SWEEP_POINTS:
            p.add(where, f"a list of {len(v)} values", f"from 2 to {MAX_SWEEP_POINTS} values")
        else:
            bad = [i for i, x in enumerate(v) if not _is_number(x)]
            for i in bad:
                p.add(f"{where}[{i}]", v[i], f"a number{label} (got {_type_name(v[i])})")
            if not bad:
                return tuple(_finite_si(unit, x) for x in v)
    elif not _is_number(v):
        what = "an integer" if key.kind == "int" else "a number"
        extra = " or " + ", ".join(map(repr, key.keywords)) if key.keywords else ""
        p.add(where, v, f"{what}{label}{extra} (got {_type_name(v)})")
    elif key.kind == "int":
        if isinstance(v, float) and not (math.isfinite(v) and v.is_integer()):
            p.add(where, v, "an integer")
        elif abs(v) > 1e9:
            p.add(where, v, "an integer of at most 1e9 in magnitude")
        else:
            return int(v)
    else:
        return _finite_si(unit, v)
    return None


def _finite_si(unit: Unit, v) -> float:
    try:
        return float(unit.to_si(float(v)))
    except OverflowError:  # an integer beyond float range
        return math.inf


def _build(section: str, table, problems: Problems):
    """The section's dataclass from its TOML table, or None; every problem goes to ``problems``."""
    spec = SECTIONS[section]
    if not isinstance(table, dict):
        problems.add(section, table, f"a TOML table [{section}] (got {_type_name(table)})")
        return None
    lookup = spec.lookup()
    kwargs, origin, local = {}, {}, Problems()
    for k, v in table.items():
        where = f"{section}.{k}"
        if k not in lookup:
            local.add(where, v, "one of the known keys: " + ", ".join(known_keys(section)), suggest(k, lookup))
            continue
        key, unit = lookup[k]
        if key.field in origin:
            first = origin[key.field][0]
            local.add(where, v, f"one value for {key.shown_key()} (also given as {first!r})",
                      "Give each quantity once, in one unit.")
            continue
        origin[key.field] = (k, v, unit)
        si = _convert(local, where, key, unit, v)
        if si is not None:
            kwargs[key.field] = si
    try:
        return spec.cls(**kwargs)
    except InputError as exc:  # restate in the user's keys and units
        local.items.extend(_restate(section, spec, p, origin) for p in exc.problems)
        return None
    finally:
        problems.items.extend(local.items)


def _restate(section: str, spec: Section, prob: Problem, origin: dict) -> Problem:
    name = prob.field.split(".", 1)[1] if prob.field.startswith(section + ".") else None
    if name is None:
        return prob
    base, _, index = name.partition("[")
    key = next((k for k in spec.keys if k.field == base), None)
    if key is None:
        return prob
    idx = f"[{index}" if index else ""
    if base in origin:
        user_key, user_value, unit = origin[base]
        if idx and isinstance(user_value, list):
            user_value = user_value[int(index.rstrip("]"))]
        return restate(prob, f"{section}.{user_key}{idx}", user_value, unit.from_si, unit.label)
    unit = key.unit_list()[key.shown]
    value = prob.value
    if _is_number(value):
        value = float(f"{unit.from_si(value):.12g}")
    out = restate(prob, f"{section}.{key.shown_key()}{idx}", value, unit.from_si, unit.label)
    from dataclasses import replace

    return replace(out, hint=(out.hint + " " if out.hint else "") + "(the default value; change other keys or set this one)")


def reference_case_path() -> Path:
    """Path of the shipped reference case (model.md §0)."""
    return Path(__file__).with_name("data") / "reference.toml"


def _read_text(p: Path) -> str:
    where = "case file"
    try:
        st = os.stat(p)  # stat first: never open a FIFO or a device
    except (OSError, ValueError) as exc:
        raise InputError(where, str(p), "a readable TOML file", str(exc)) from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(where, str(p), "a regular file (not a folder, pipe or device)")
    if st.st_size > MAX_CASE_BYTES:
        raise InputError(where, str(p), f"a file of at most {MAX_CASE_BYTES} bytes",
                         f"It has {st.st_size} bytes; a case file is a few kB.")
    try:
        with open(p, "rb") as fh:
            raw = fh.read(MAX_CASE_BYTES + 1)
    except OSError as exc:
        raise InputError(where, str(p), "a readable TOML file", str(exc)) from None
    if len(raw) > MAX_CASE_BYTES:
        raise InputError(where, str(p), f"a file of at most {MAX_CASE_BYTES} bytes")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(where, str(p), "UTF-8 text (TOML files are UTF-8)",
                         f"Byte {exc.start} is not UTF-8; save the file as UTF-8.") from None


def load_case(path=None) -> Case:
    """Load a case file (TOML, engineering units) into a validated :class:`Case`.

    ``path=None`` loads the shipped reference case. Sections: ``[gearset]``, ``[material]``,
    ``[lubricant]``, ``[operating_point]``, ``[sweeps]``, ``[dynamics]``, ``[thermal_state]``,
    ``[model]`` (keys: :data:`SECTIONS`); a missing section or key takes the reference default. A file with no
    section and no ``title`` is refused (an empty file is more likely a mistake than a wish for
    the reference case: give no file for that, or a file with only ``title = "..."``).

    Raises
    ------
    InputError
        Listing every problem of the file at once, each in the key, unit and value as written.
    """
    p = reference_case_path() if path is None else Path(path)
    text = _read_text(p)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("case file", str(p), "valid TOML", f"Parse error: {exc}") from None
    except (RecursionError, MemoryError, OverflowError, ValueError) as exc:
        raise InputError("case file", str(p), "valid TOML of ordinary depth and size",
                         f"The parser gave up: {type(exc).__name__}.") from None
    if not data:
        raise InputError("case file", str(p), "at least one section or a title",
                         "The file is empty; to run the reference case give no case file, or write "
                         "only title = \"...\" to take every default on purpose.")
    problems = Problems()
    allowed = TOP_LEVEL + tuple(SECTIONS)
    for k in data:
        if k not in allowed:
            problems.add(k, data[k], "a section among " + ", ".join(sorted(allowed)), suggest(k, allowed))
    title = data.get("title", p.stem)
    if not isinstance(title, str):
        problems.add("title", title, f"a string (got {_type_name(title)})")
        title = p.stem
    kw = {}
    for s in SECTIONS:
        if s in data:
            obj = _build(s, data[s], problems)
            if obj is not None:
                kw[s] = obj
    problems.raise_if_any()
    try:
        return Case(title=title, **kw)
    except InputError as exc:
        raise InputError.from_problems(exc.problems) from None
