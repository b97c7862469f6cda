"""Malformed case files from the reference case, for the fuzz tests and the census script.

:func:`mutated_case` takes a :class:`random.Random` (Hypothesis' ``st.randoms()`` or a seeded
one) and returns the file's bytes with a list of what was done. Each mutation is tagged
``"ok"`` (the result is a valid case: an in-range change or a unit alias), ``"bad"`` (a case
that must be refused: wrong type, non-finite, absurd magnitude, a quantity twice, unknown key)
or ``"any"`` (0, -1, 1e-300: valid for some fields; judged by the check of the result).
The expected SI value of every edited key is computed here from the unit definitions, not from
planetherm's table, so that an accepted case can be checked number by number.
"""
from __future__ import annotations

import datetime
import json
import math

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover
    import tomli as tomllib

from planetherm.case_file import reference_case_path

# SI value of an edge value by key suffix (unit definitions; temperatures offset, per-degree not)
PER_DEGREE = ("_per_c", "_w_per_m_c", "_j_per_kg_c", "_per_k", "_w_per_m_k", "_j_per_kg_k")
SCALE = {"_mm": 1e-3, "_um": 1e-6, "_deg": math.pi / 180, "_gpa": 1e9, "_cst": 1e-6,
         "_rpm": 2 * math.pi / 60}
ALIASES = {"_mm": ("_m", 1e-3), "_um": ("_mm", 1e-3), "_deg": ("_rad", math.pi / 180),
           "_gpa": ("_pa", 1e9), "_cst": ("_m2_per_s", 1e-6), "_per_k": ("_per_c", 1.0),
           "_w_per_m_k": ("_w_per_m_c", 1.0), "_j_per_kg_k": ("_j_per_kg_c", 1.0)}
INT_KEYS = {"z_sun", "z_planet", "z_ring", "n_planets"}
# a temperature in °C or a keyword: a number in place of the keyword may be valid
NUMBER_OR_KEYWORD = {"carrier_temperature_c", "housing_temperature_c"}


def expected_si(key: str, value: float) -> float:
    if key.endswith(PER_DEGREE):
        return float(value)
    if key.endswith("temperature_c"):
        return value + 273.15
    for suf, f in SCALE.items():
        if key.endswith(suf):
            return value * f
    return float(value)


def reference_dict() -> dict:
    return tomllib.loads(reference_case_path().read_text(encoding="utf-8"))


def to_toml(data: dict) -> str:
    """A small TOML writer for the value types used here."""
    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, int):
            return str(v)
        if isinstance(v, float):
            return "nan" if v != v else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, (datetime.date, datetime.datetime)):
            return v.isoformat()
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f"{json.dumps(k)} = {val(x)}" for k, x in v.items()) + "}"
        raise TypeError(type(v))

    lines = [f"{json.dumps(k)} = {val(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for k, v in data.items():
        if isinstance(v, dict):
            lines.append(f"\n[{json.dumps(k)}]")
            lines += [f"{json.dumps(kk)} = {val(vv)}" for kk, vv in v.items()]
    return "\n".join(lines) + "\n"


def _weird(r, old):
    """(value, tag) to put where ``old`` stood: "bad" values must be refused; "any" values
    (0, -1, 1e-300: in range for some fields, e.g. a profile shift or a °C temperature) are
    judged by the result check alone."""
    if isinstance(old, str):  # names are free text: only a non-string is wrong
        return r.choice([5, 1.5, True, [old], {"v": old}, datetime.date(2020, 1, 1)]), "bad"
    choices = [(str(old), "bad"), ("", "bad"), ("abc", "bad"), (True, "bad"), (False, "bad"),
               ([old, old], "bad"), ({"v": old}, "bad"), (datetime.date(2020, 1, 1), "bad"),
               (math.nan, "bad"), (math.inf, "bad"), (-math.inf, "bad"), (1e300, "bad"),
               (-1e300, "bad"), (2 ** 63 - 1, "bad"), (-(2 ** 63), "bad"),
               (1e-300, "any"), (-1, "any"), (0, "any")]
    return r.choice(choices)


def _retag(key, value, tag):
    if key in NUMBER_OR_KEYWORD and isinstance(value, (int, float)) and not isinstance(value, bool):
        return "any"  # a number in °C where a keyword stood can be valid
    return tag


def _plausible(r, key, old):
    """An in-range change of ``old`` (may still be refused by cross-field geometry checks)."""
    if key in INT_KEYS:
        return r.choice([int(old), float(old)])
    return float(old) * r.uniform(0.9, 1.1) if old else 0.0


def mutated_case(r) -> tuple[bytes, list]:
    """One mutated reference case: (file bytes, [(tag, description), ...])."""
    kind = r.random()
    if kind < 0.04:  # whole-file damage
        what = r.choice(["empty", "non-utf8", "truncated", "deep", "comment only", "garbage"])
        text = to_toml(reference_dict()).encode()
        data = {"empty": b"", "non-utf8": text[:40] + b"\xff\xfe\xc3" + text[40:],
                "truncated": text[: r.randrange(1, len(text))] + b"[",
                "deep": b"a = " + b"[" * 3000 + b"]" * 3000, "comment only": b"# nothing\n",
                "garbage": bytes(r.randrange(256) for _ in range(200))}[what]
        return data, [("bad", f"file: {what}")]
    data = reference_dict()
    done, touched = [], set()
    for _ in range(r.randint(1, 3)):
        sec = r.choice([s for s in data if isinstance(data[s], dict)] or ["gearset"])
        table = data.setdefault(sec, {}) if isinstance(data.get(sec), dict) else {}
        keys = [k for k in table if (sec, k) not in touched]  # a later edit must not undo an earlier one
        m = r.random()
        if not keys or m < 0.08:
            bad = r.choice(["section not a table", "unknown section", "title not a string"])
            if bad == "section not a table":
                data[sec] = _weird(r, 1.0)[0] if r.random() < 0.5 else [1, 2]
                if isinstance(data[sec], dict):
                    data[sec] = 3
            elif bad == "unknown section":
                data[sec + "x"] = {"a": 1}
            else:
                data["title"] = r.choice([5, 1.5, True, [1], {"a": 1}])
            done.append(("bad", bad))
            break
        k = r.choice(keys)
        touched.add((sec, k))
        old = table[k]
        if m < 0.45:
            table[k], tag = _weird(r, old if not isinstance(old, list) else old[0])
            tag = _retag(k, table[k], tag)
            done.append((tag, f"{sec}.{k} = {table[k]!r}"))
        elif m < 0.55:
            # a near-miss of the key (never the key itself: "omega_max"[:-1] + "x" is "omega_max")
            near = (k[:-1] + ("y" if k.endswith("x") else "x")) if len(k) > 3 else k + "x"
            table[near] = old
            done.append(("bad", f"unknown key near {sec}.{k}"))
        elif m < 0.65:
            suf = next((s for s in ALIASES if k.endswith(s)), None)
            if suf is None or isinstance(old, list):
                table[k], tag = _weird(r, old if not isinstance(old, list) else old[0])
                tag = _retag(k, table[k], tag)
                done.append((tag, f"{sec}.{k} = {table[k]!r}"))
                continue
            alt, f = ALIASES[suf]
            alias = k[: -len(suf)] + alt
            if r.random() < 0.5:  # the same quantity under another unit, alone: fine
                table.pop(k)
                table[alias] = old * f if alt not in ("_per_c", "_w_per_m_c", "_j_per_kg_c") else old
                done.append(("ok", f"{sec}.{alias} = {table[alias]!r} (alias of {k})"))
            else:
                table[alias] = old * f
                done.append(("bad", f"{sec}.{k} and {alias} both given"))
        elif m < 0.75 and isinstance(old, list):
            new = r.choice([[], [old[0]], old[::-1], old + ["x"], [old[0]] * 300, old + [True]])
            table[k] = new
            done.append(("bad", f"{sec}.{k}: list of {len(new)} changed"))
        elif isinstance(old, (int, float)) and not isinstance(old, bool):
            table[k] = _plausible(r, k, old)
            done.append(("ok", f"{sec}.{k} = {table[k]!r}"))
        else:
            table[k], tag = _weird(r, old if not isinstance(old, list) else old[0])
            tag = _retag(k, table[k], tag)
            done.append((tag, f"{sec}.{k} = {table[k]!r}"))
    try:
        return to_toml(data).encode("utf-8", "surrogatepass"), done
    except (TypeError, ValueError):
        return b"", [("bad", "unwritable")]


SI_SUFFIX = {"_mm": "_m", "_um": "_m", "_deg": "_rad", "_gpa": "_pa", "_cst": "_m2_per_s",
             "_rpm": "_rad_per_s", "temperature_c": "temperature_k", "_per_c": "_per_k",
             "_w_per_m_c": "_w_per_m_k", "_j_per_kg_c": "_j_per_kg_k"}
RENAMED = {("operating_point", "speed_rpm"): "sun_speed_rad_per_s",
           ("operating_point", "torque_n_m"): "sun_torque_n_m"}


def expected_field(section: str, key: str) -> str:
    """The dataclass field an edge key must land in (by the unit definitions)."""
    if (section, key) in RENAMED:
        return RENAMED[(section, key)]
    for suf in sorted(SI_SUFFIX, key=len, reverse=True):
        if key.endswith(suf):
            return key[: -len(suf)] + SI_SUFFIX[suf]
    return key


def check_accepted(case, text: bytes) -> list[str]:
    """Problems of an accepted case: wrong stored types, non-finite numbers, or an edited
    value that did not land as the unit definitions say. Empty list: a legitimate case."""
    import dataclasses

    bad = []
    data = tomllib.loads(text.decode("utf-8"))
    for sec in ("gearset", "material", "lubricant", "operating_point", "sweeps", "dynamics", "thermal_state",
                "model"):
        obj = getattr(case, sec)
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            vals = v if isinstance(v, tuple) else (v,)
            for x in vals:
                if x is None and "None" in str(f.type):  # an optional value not given
                    ok = True
                elif f.type == "object":  # a number or a keyword
                    ok = isinstance(x, str) or (type(x) in (int, float) and math.isfinite(x))
                elif f.type in ("str",):
                    ok = isinstance(x, str)
                elif f.type == "int":
                    ok = type(x) is int
                else:
                    ok = type(x) in (int, float) and math.isfinite(x)
                if not ok:
                    bad.append(f"{sec}.{f.name} stored {x!r} ({type(x).__name__})")
        for key, v in (data.get(sec) or {}).items():
            name = expected_field(sec, key)
            got = getattr(obj, name, None)
            if isinstance(v, list):
                want = tuple(expected_si(key, x) for x in v)
                if got is None or len(got) != len(want) or any(
                        not math.isclose(a, b, rel_tol=1e-12) for a, b in zip(got, want)):
                    bad.append(f"{sec}.{key} = {v!r} landed as {got!r}")
            elif isinstance(v, (int, float)) and not isinstance(v, bool):
                want = expected_si(key, v)
                if got is None or not math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-300):
                    bad.append(f"{sec}.{key} = {v!r} landed as {name} = {got!r}, expected {want!r}")
    if not isinstance(case.title, str):
        bad.append(f"title stored {case.title!r}")
    return bad
