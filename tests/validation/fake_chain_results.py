"""Small constructed chain results (no FE) for the tests of the validation package.

Every quantity of every result class is set from a simple rule of its name, so that a test can
say exactly which value any output must take. Not a test module (no ``test_`` prefix).
"""
import dataclasses

import numpy as np

from planetherm.validation.chain_result import (LOADED_FLANK_MESH, ChainResult, GearResult, LoadedFlank,
                                                MeshResult, ReferenceState)

#: samples along each array axis of a result (sweep_data's dimensions)
AXIS_LENGTH = {"flank": 6, "radius": 5, "drive_sample": 4, "coast_sample": 4, "loa": 7, "stiffness_phase": 8,
               "stiffness_harmonic": 3, "te_phase": 9, "te_harmonic": 3}
OPTIONAL_BY_GEAR = {"sun": ("base_temperature_k", "bore_temperature_k"),
                    "planet": ("base_temperature_k", "bore_temperature_k"),
                    "ring": ("root_temperature_k", "outer_temperature_k")}


def _value(f, base, n=None):
    axis = f.metadata["axis"]
    if axis is None:
        if f.type in ("bool",):
            return False
        return float(base)
    k = n if n is not None else AXIS_LENGTH[axis]
    return base * (1.0 + np.linspace(0.0, 1.0, k))  # increasing, all > 0 for base > 0


def filled(cls, base=1.0, skip=(), lengths=None, **given):
    """``cls`` with ``given`` fields and every other quantity (without default None) from ``base``."""
    lengths = lengths or {}
    kw = dict(given)
    for f in dataclasses.fields(cls):
        if f.name in kw or f.name in skip or "units" not in f.metadata:
            continue
        if f.default is None:
            continue
        kw[f.name] = _value(f, base, lengths.get(f.metadata["axis"]))
    return cls(**kw)


def make_point(base=1.0, lengths=None, overrides=None):
    """A complete :class:`ChainResult`; ``overrides[(part, field)] = value`` with part a gear name,
    a mesh name, ``"top"`` or ``"reference"``."""
    ov = overrides or {}

    def pick(part, cls, **fixed):
        extra = {k[1]: v for k, v in ov.items() if k[0] == part}
        return filled(cls, base, lengths=lengths, **fixed, **extra)

    gears = {}
    for g, flanks in LOADED_FLANK_MESH.items():
        fl = {}
        for name, mesh in flanks.items():
            extra = {"analytic_held_normal_displacement_m": base * (1.0 + np.linspace(0.0, 1.0, AXIS_LENGTH["flank"]))}
            fl[name] = pick(f"{g}.{name}", LoadedFlank, gear=g, flank=name, mesh=mesh,
                            **(extra if g == "ring" else {}))
        opt = {name: float(base) for name in OPTIONAL_BY_GEAR[g]}
        opt = {k: v for k, v in opt.items() if (g, k) not in ov}
        gears[g] = pick(g, GearResult, gear=g, loaded_flanks=fl, **opt)
    meshes = {m: pick(m, MeshResult, mesh=m, te_separated=False) for m in ("sun_planet", "planet_ring")}
    ref = pick("reference", ReferenceState)
    top = {k[1]: v for k, v in ov.items() if k[0] == "top"}
    top.setdefault("iterations", 3)
    return filled(ChainResult, base, reference=ref, gears=gears, meshes=meshes, **top)
