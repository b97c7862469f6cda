"""``planetherm init``: a case-file template with every key, its unit and its reference value.

The template is the shipped reference case (``data/reference.toml``, which sets every key) with
the unit of each key written beside it, and any key of the case dataclasses that the reference
file does not list appended under its SI field name, so a new field can never be missing.
"""
from __future__ import annotations

import dataclasses
import re

__all__ = ["case_template", "unit_of"]

HEADER = """\
# planetherm case file (TOML). Written by `planetherm init`: every key, set to the reference case.
# Edit what you need and delete the rest; a key that is not given takes the reference value.
# Units at this edge: mm, degrees, rpm, N·m, °C, mm²/s (cSt), GPa, µm; every key may instead be
# given in SI under its field name (module_m = 0.002). Run: planetherm run THIS_FILE
# Reference of every key: docs/case-file.md.

"""
# key suffix -> unit shown in the template (longest suffix first)
_UNITS = (("_w_per_m_k", "W/(m·K)"), ("_j_per_kg_k", "J/(kg·K)"), ("_kg_per_m3", "kg/m³"), ("_per_k", "1/K"),
          ("_cst", "mm²/s"), ("_gpa", "GPa"), ("_mm", "mm"), ("_um", "µm"), ("_deg", "degrees"),
          ("_rpm", "rpm"), ("_n_m", "N·m"), ("_c", "°C"), ("_coef", "– (times the module)"),
          ("_fraction", "– (0 to 1)"), ("_ratio", "–"), ("_coefficient", "–"))
_SPECIAL = {"z_sun": "teeth", "z_planet": "teeth", "z_ring": "teeth (internal, counted positive)",
            "n_planets": "equally spaced planets", "x_sun": "profile shift coefficient, –",
            "x_planet": "profile shift coefficient, –", "x_ring": "profile shift coefficient, –",
            "omega_min": "Ω = ω_m/ω_n, –", "omega_max": "Ω = ω_m/ω_n, –", "medium": "'oil', 'air' or 'mist'",
            "name": "text", "title": "text"}
_COMMENTED = re.compile(r"^#\s*(?P<key>[a-z_][a-z0-9_]*)\s*=")
_LINE = re.compile(r"^(?P<key>[A-Za-z_][A-Za-z0-9_]*)\s*=\s*(?P<value>[^#]*?)\s*(?P<comment>#.*)?$")


def unit_of(key: str) -> str:
    """The unit of a case-file key, from its name (empty if it has none)."""
    if key in _SPECIAL:
        return _SPECIAL[key]
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return unit
    return ""


def case_template() -> str:
    """The template text (loads to the reference case)."""
    from planetherm.case import Case, reference_case_path
    from planetherm.case_file import SECTIONS

    lines, section, seen = [], None, {}
    for raw in reference_case_path().read_text(encoding="utf-8").splitlines():
        stripped = raw.strip()
        if stripped.startswith("[") and "]" in stripped:
            section = stripped[1:stripped.index("]")]
            seen.setdefault(section, set())
        commented = _COMMENTED.match(stripped)
        if commented and section is not None:  # an optional key the reference leaves unset, documented
            seen[section].add(commented["key"])
        m = _LINE.match(stripped)
        if m and not raw.startswith("#"):
            key = m["key"]
            if section is not None:
                seen[section].add(key)
            unit = unit_of(key)
            comment = m["comment"] or ""
            note = f"# {unit}" + (f"; {comment.lstrip('# ')}" if comment else "") if unit else comment
            raw = f"{key} = {m['value']}" + (f"    {note}" if note else "")
        lines.append(raw)
    # fields the reference file does not list (a section added to Case later): SI names, defaults
    case = Case()
    for f in dataclasses.fields(Case):
        obj = getattr(case, f.name)
        if not dataclasses.is_dataclass(obj):
            continue
        known = {k for k in seen.get(f.name, set())}
        keys = {k: key.field for k, (key, _) in SECTIONS[f.name].lookup().items()} if f.name in SECTIONS else {}
        given = {keys[k] for k in known if k in keys}
        missing = [g for g in dataclasses.fields(obj) if g.name not in given and f.name in SECTIONS]
        if not missing:
            continue
        if f.name not in seen:
            lines += ["", f"[{f.name}]"]
        else:
            lines += ["", f"# [{f.name}] (more keys; move them into the section above)"]
        for g in missing:
            v = getattr(obj, g.name)
            if v is None:
                lines.append(f"# {g.name} =    # optional, not set in the reference case")
                continue
            from planetherm.case_toml import dumps

            text = dumps({g.name: list(v) if isinstance(v, tuple) else v}).strip()
            unit = unit_of(g.name) or "SI"
            lines.append(f"{text}    # {unit}")
    return HEADER + "\n".join(lines).rstrip() + "\n"
