"""argparse value types that refuse bad arguments before any work starts.

Each returns a converter for ``add_argument(type=...)``; a bad value raises
:class:`argparse.ArgumentTypeError`, which argparse turns into ``usage … error: argument
--points: …`` and exit status 2 — the argument named, no traceback.
"""
from __future__ import annotations

import argparse
import math
import os

__all__ = ["int_in", "float_in", "output_folder", "output_file", "speed_rpm", "torque_n_m"]


def int_in(lo: int, hi: int):
    """An integer from ``lo`` to ``hi``."""
    def conv(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer (allowed {lo} to {hi})") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{v} is out of range: allowed an integer from {lo} to {hi}")
        return v
    return conv


def float_in(lo: float | None = None, hi: float | None = None, *, lo_open: bool = False, unit: str = ""):
    """A finite number within ``[lo, hi]`` (``(lo, hi]`` if ``lo_open``)."""
    parts = []
    if lo is not None:
        parts.append(f"{'>' if lo_open else '>='} {lo:g}")
    if hi is not None:
        parts.append(f"<= {hi:g}")
    allowed = "a finite number" + (" " + " and ".join(parts) if parts else "") + (f" ({unit})" if unit else "")

    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number (allowed {allowed})") from None
        if not math.isfinite(v) or (lo is not None and (v < lo or (lo_open and v == lo))) \
                or (hi is not None and v > hi):
            raise argparse.ArgumentTypeError(f"{text} is out of range: allowed {allowed}")
        return v
    return conv


def output_folder(text: str) -> str:
    """A folder to write into: it may exist (as a folder) or not, but must not be a file."""
    if os.path.exists(text) and not os.path.isdir(text):
        raise argparse.ArgumentTypeError(f"{text!r} exists and is not a folder (allowed a folder or a new path)")
    parent = os.path.dirname(os.path.abspath(text))
    if os.path.exists(parent) and not os.path.isdir(parent):
        raise argparse.ArgumentTypeError(f"{text!r}: its parent {parent!r} is not a folder")
    return text


def output_file(text: str) -> str:
    """A file to write: not an existing folder."""
    if os.path.isdir(text):
        raise argparse.ArgumentTypeError(f"{text!r} is a folder (allowed a file name)")
    return text


def _op_bound(name):
    from planetherm.case import SPEED_RANGE, TORQUE_RANGE, rad_per_s_to_rpm

    if name == "speed":
        return float_in(round(rad_per_s_to_rpm(SPEED_RANGE["lo"]), 9),
                        round(rad_per_s_to_rpm(SPEED_RANGE["hi"]), 6), unit="rpm")
    return float_in(TORQUE_RANGE["lo"], TORQUE_RANGE["hi"], unit="N·m")


def speed_rpm(text: str) -> float:
    """A sun speed in rpm within the case's plausibility range."""
    return _op_bound("speed")(text)


def torque_n_m(text: str) -> float:
    """A sun torque in N·m within the case's plausibility range."""
    return _op_bound("torque")(text)
