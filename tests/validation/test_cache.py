"""validation/cache.py: keys, hit/miss, corrupt entries, atomic writes, no pickle."""
import hashlib
import json
import logging
import enum
import os
from dataclasses import dataclass
from pathlib import PurePosixPath

import numpy as np
import pytest

from planetherm.errors import InputError
from planetherm.validation import cache as cache_mod
from planetherm.validation.cache import Cache, canonical, canonical_json, input_key


@dataclass(frozen=True)
class Op:
    speed_rad_per_s: float
    torque_n_m: float


@dataclass(frozen=True)
class Other:
    speed_rad_per_s: float
    torque_n_m: float


class Counter:
    def __init__(self, result):
        self.calls = 0
        self.result = result

    def __call__(self):
        self.calls += 1
        return self.result


def result():
    return {"T": np.linspace(300.0, 360.0, 7), "ids": np.arange(4, dtype=np.int32),
            "max_k": np.float64(360.0), "n": 7, "label": "bore", "ok": True, "none": None,
            "nan": float("nan")}


# ---------- keys ----------

def test_key_is_canonical_and_type_tagged():
    a = input_key("s", {"op": Op(1.0, 2.0), "x": np.arange(3.0)})
    assert a == input_key("s", {"x": np.arange(3.0), "op": Op(1.0, 2.0)})  # key order irrelevant
    assert a != input_key("s", {"op": Op(1.0, 2.0), "x": np.arange(3.0, dtype=np.float32)})
    assert a != input_key("s", {"op": Op(1.0, 2.0), "x": np.arange(3.0).reshape(3, 1)})
    assert a != input_key("s", {"op": Other(1.0, 2.0), "x": np.arange(3.0)})  # class matters
    assert a != input_key("s", {"op": Op(1.0, 2.0 + 2e-16 * 2), "x": np.arange(3.0)})  # repr-exact
    assert a != input_key("t", {"op": Op(1.0, 2.0), "x": np.arange(3.0)})
    assert a != input_key("s", {"op": Op(1.0, 2.0), "x": np.arange(3.0)}, version=2)
    assert input_key("s", 1) != input_key("s", 1.0)
    assert input_key("s", 0.0) != input_key("s", -0.0)
    assert input_key("s", (1, 2)) == input_key("s", [1, 2])
    json.loads(canonical_json({"nan": float("nan")}))  # valid JSON even with NaN


def test_key_tags_paths_enums_complex_and_bytes():
    """Each of these inputs keys by its type and its exact value: a path is not its string, the
    enum member is named (not only its value), complex parts are repr-exact, bytes are hashed."""
    class Mount(enum.Enum):
        CLAMPED = 1
        RADIAL = 2

    class Other(enum.Enum):
        CLAMPED = 1

    assert canonical(PurePosixPath("cases/a.toml")) == {"__path__": "cases/a.toml"}
    assert canonical(Mount.RADIAL) == {"__enum__": f"{Mount.__qualname__}.RADIAL", "value": 2}
    assert canonical(1 + 0.1j) == {"__complex__": ["1.0", "0.1"]}
    assert canonical(b"abc") == {"__bytes__": hashlib.sha256(b"abc").hexdigest()}
    assert canonical(bytearray(b"abc")) == canonical(b"abc")
    assert input_key("s", PurePosixPath("a")) != input_key("s", "a")
    assert input_key("s", Mount.CLAMPED) != input_key("s", Other.CLAMPED)
    assert input_key("s", complex(1.0, 2.0)) != input_key("s", complex(1.0, 2.0 + 4e-16))


def test_key_refuses_unknown_objects():
    with pytest.raises(InputError):
        input_key("s", {"f": object()})
    with pytest.raises(InputError):
        input_key("s", np.array([object()], dtype=object))
    with pytest.raises(InputError):
        input_key("s", {1: "non-str key"})


# ---------- hit / miss ----------

def test_miss_then_hit(tmp_path):
    c = Cache(tmp_path)
    f = Counter(result())
    first = c.get_or_compute("fe_temp", {"op": Op(100.0, 50.0)}, f)
    second = c.get_or_compute("fe_temp", {"op": Op(100.0, 50.0)}, f)
    assert f.calls == 1 and (c.misses, c.hits) == (1, 1)
    assert set(first) == set(second) == set(result())
    np.testing.assert_array_equal(second["T"], result()["T"])
    assert second["ids"].dtype == np.int32
    assert second["max_k"] == 360.0 and type(second["max_k"]) is float
    assert first["max_k"] == second["max_k"] and type(first["max_k"]) is float  # same on miss
    assert second["n"] == 7 and second["label"] == "bore" and second["ok"] is True
    assert second["none"] is None and np.isnan(second["nan"])
    c.get_or_compute("fe_temp", {"op": Op(100.0, 51.0)}, f)  # other inputs: miss
    assert f.calls == 2
    files = sorted(p.suffix for p in (tmp_path / "fe_temp").iterdir())
    assert files == [".json", ".json", ".npz", ".npz"]


def test_entry_is_npz_and_json_not_pickle(tmp_path):
    c = Cache(tmp_path)
    c.get_or_compute("s", {"a": 1}, lambda: {"x": np.ones(3)})
    key = c.key("s", {"a": 1})
    npz, meta = c.paths("s", key)
    assert npz.read_bytes()[:2] == b"PK"  # a zip (npz), not a pickle stream
    m = json.loads(meta.read_text())
    assert m["arrays"]["x"] == {"dtype": "<f8", "shape": [3]} and len(m["npz_sha256"]) == 64
    assert m["inputs"] == {"a": 1}
    with np.load(npz, allow_pickle=False) as z:
        assert z.files == ["x"]


def test_disabled_cache_always_computes(tmp_path):
    c = Cache(None)
    f = Counter({"x": np.zeros(2)})
    c.get_or_compute("s", 1, f)
    c.get_or_compute("s", 1, f)
    assert f.calls == 2 and not c.enabled


def test_bad_results_and_stage_names(tmp_path):
    c = Cache(tmp_path)
    with pytest.raises(InputError):
        c.get_or_compute("s", 1, lambda: {"x": [1, 2, 3]})  # lists: use arrays
    with pytest.raises(InputError):
        c.get_or_compute("s", 1, lambda: {"x": np.array([{}], dtype=object)})
    with pytest.raises(InputError):
        c.get_or_compute("s", 1, lambda: {"allow_pickle": np.zeros(1)})
    with pytest.raises(InputError):
        c.get_or_compute("../evil", 1, lambda: {})
    assert not any(tmp_path.rglob("*.npz"))


# ---------- corruption ----------

def _resigned(meta):
    """The metadata with a checksum that matches its body: SHA-256 of the compact, key-sorted JSON
    of every field but ``checksum``, as a forger who knows the format would write it."""
    body = {k: v for k, v in meta.items() if k != "checksum"}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return {**body, "checksum": hashlib.sha256(text.encode("utf-8")).hexdigest()}


@pytest.mark.parametrize("damage", ["truncate_npz", "flip_npz_byte", "delete_npz", "garble_json",
                                    "wrong_shape_in_json", "json_list", "json_null", "json_number",
                                    "edited_scalar", "edited_scalar_type", "swapped_npz", "non_utf8_json",
                                    "resigned_shape", "resigned_dtype", "resigned_array_names",
                                    "copied_from_other_key", "older_format"])
def test_corrupt_entry_is_detected_and_recomputed(tmp_path, caplog, damage):
    c = Cache(tmp_path)
    f = Counter(result())
    inputs = {"op": Op(1.0, 2.0)}
    c.get_or_compute("stage", inputs, f)
    npz, meta = c.paths("stage", c.key("stage", inputs))
    data = npz.read_bytes()
    if damage == "truncate_npz":
        npz.write_bytes(data[: len(data) // 2])
    elif damage == "flip_npz_byte":
        npz.write_bytes(data[:100] + bytes([data[100] ^ 0xFF]) + data[101:])
    elif damage == "delete_npz":
        npz.unlink()
    elif damage == "garble_json":
        meta.write_text(meta.read_text()[:-20])
    elif damage in ("json_list", "json_null", "json_number"):
        meta.write_text({"json_list": "[]", "json_null": "null", "json_number": "3"}[damage])
    elif damage.startswith("edited_scalar"):  # a plausible edit (T_sun_base = 9999) must not be served
        m = json.loads(meta.read_text())
        m["scalars"]["max_k"] = 9999.0 if damage == "edited_scalar" else "9999"
        meta.write_text(json.dumps(m))
    elif damage == "swapped_npz":  # the arrays of another entry, with its own (valid) bytes
        other = {"op": Op(3.0, 4.0)}
        c.get_or_compute("stage", other, lambda: {**result(), "T": np.zeros(7)})
        npz.write_bytes(c.paths("stage", c.key("stage", other))[0].read_bytes())
    elif damage == "non_utf8_json":
        meta.write_bytes(b"\xff\xfe" + meta.read_bytes())
    elif damage.startswith("resigned_") or damage == "older_format":
        # consistent but wrong: the metadata re-signed after the edit, so only the content checks
        # behind the checksum can refuse it
        m = json.loads(meta.read_text())
        if damage == "resigned_shape":
            m["arrays"]["T"]["shape"] = [8]
        elif damage == "resigned_dtype":
            m["arrays"]["T"]["dtype"] = "<f4"
        elif damage == "resigned_array_names":
            with np.load(npz, allow_pickle=False) as z:
                arrays = {("T_renamed" if k == "T" else k): z[k] for k in z.files}
            np.savez(npz, **arrays)
            m["npz_sha256"], m["npz_size"] = hashlib.sha256(npz.read_bytes()).hexdigest(), npz.stat().st_size
        else:
            m["format"] = m["format"] - 1
        meta.write_text(json.dumps(_resigned(m)))
    elif damage == "copied_from_other_key":  # another entry's two files, each sound, under this key
        other = {"op": Op(3.0, 4.0)}
        c.get_or_compute("stage", other, lambda: {**result(), "T": np.zeros(7)})
        o_npz, o_meta = c.paths("stage", c.key("stage", other))
        npz.write_bytes(o_npz.read_bytes())
        meta.write_bytes(o_meta.read_bytes())
    else:
        m = json.loads(meta.read_text())
        m["arrays"]["T"]["shape"] = [8]
        meta.write_text(json.dumps(m))
    with caplog.at_level(logging.WARNING, logger=cache_mod.__name__):
        again = c.get_or_compute("stage", inputs, f)
    assert f.calls == 2 and c.corrupt == 1
    assert "corrupt" in caplog.text
    reason = {"resigned_shape": "array 'T' dtype/shape differ from the metadata",
              "resigned_dtype": "array 'T' dtype/shape differ from the metadata",
              "resigned_array_names": "array names differ from the metadata",
              "copied_from_other_key": "metadata does not match the entry",
              "older_format": "metadata does not match the entry"}.get(damage)
    assert reason is None or reason in caplog.text      # refused by its own check, not the checksum
    np.testing.assert_array_equal(again["T"], result()["T"])
    assert again["max_k"] == 360.0
    # the recomputed entry is sound and hits next time
    c.get_or_compute("stage", inputs, f)
    assert f.calls == 2 and c.hits == 1


# ---------- atomicity ----------

def test_crash_in_compute_leaves_nothing(tmp_path):
    c = Cache(tmp_path)

    def boom():
        raise KeyboardInterrupt  # an interrupted run

    with pytest.raises(KeyboardInterrupt):
        c.get_or_compute("s", 1, boom)
    assert list(tmp_path.rglob("*")) == [] or all(p.is_dir() for p in tmp_path.rglob("*"))


def test_crash_during_write_leaves_no_visible_partial_entry(tmp_path, monkeypatch):
    c = Cache(tmp_path)
    real_replace = os.replace
    calls = {"n": 0}

    def crash_on_commit(src, dst):
        calls["n"] += 1
        if str(dst).endswith(".json"):
            raise OSError("simulated power cut before the commit record")
        return real_replace(src, dst)

    monkeypatch.setattr(cache_mod.os, "replace", crash_on_commit)
    with pytest.raises(OSError):
        c.get_or_compute("s", {"k": 1}, lambda: {"x": np.arange(5.0)})
    monkeypatch.setattr(cache_mod.os, "replace", real_replace)
    folder = tmp_path / "s"
    assert not list(folder.glob("*.tmp")) and not list(folder.glob(".*.tmp"))  # temp removed
    assert not list(folder.glob("*.json"))  # no commit record: entry invisible
    f = Counter({"x": np.arange(5.0)})
    out = c.get_or_compute("s", {"k": 1}, f)  # resumes: a miss, recomputed, then valid
    assert f.calls == 1 and c.corrupt == 0
    np.testing.assert_array_equal(out["x"], np.arange(5.0))
    assert c.load("s", c.key("s", {"k": 1})) is not None


def test_crash_mid_npz_write_keeps_old_entry(tmp_path, monkeypatch):
    """A failed rewrite never damages the entry already in place (write-to-temp, then replace)."""
    c = Cache(tmp_path)
    key = c.key("s", 1)
    c.store("s", key, {"x": np.ones(3)})

    def bad_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr(cache_mod.os, "fsync", bad_fsync)
    with pytest.raises(OSError):
        c.store("s", key, {"x": np.zeros(3)})
    monkeypatch.undo()
    np.testing.assert_array_equal(c.load("s", key)["x"], np.ones(3))
    assert not [p for p in (tmp_path / "s").iterdir() if p.name.endswith(".tmp")]


def test_clear(tmp_path):
    c = Cache(tmp_path)
    c.get_or_compute("a", 1, lambda: {"x": np.ones(1)})
    c.get_or_compute("b", 1, lambda: {"x": np.ones(1)})
    assert c.clear("a") == 2 and c.clear() == 2


def test_scratch_folder_is_kept_under_the_cache_or_temporary_without_one(tmp_path):
    """An enabled cache names <root>/<folder>/<first 24 characters of the key> (a later run finds
    the same folder and resumes); a disabled one lends a new temporary folder, removed on exit."""
    key = "ab" * 32
    with Cache(tmp_path).scratch("maps", key) as d:
        assert d == tmp_path / "maps" / ("ab" * 12)
    with Cache(None).scratch("maps", key) as d:
        assert d.is_dir() and not any(d.iterdir())
        (d / "point_0.npz").write_bytes(b"x")
    assert not d.exists()
    with pytest.raises(InputError, match="stage"):
        with Cache(None).scratch("../maps", key):
            pass
