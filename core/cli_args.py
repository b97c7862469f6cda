"""argparse value types that refuse bad arguments before any work starts.

Each returns a converter for ``add_argument(type=...)``; a bad value raises
:class:`argparse.ArgumentTypeError`, which argparse turns into ``usage … error: argument
--points: …`` and exit status 2 — the argument named, no traceback. :func:`connect_scheduler` is
the one check that needs the network; it runs before a command creates anything.
"""
from __future__ import annotations

import argparse
import math
import os
import socket
from pathlib import Path
from urllib.parse import urlsplit

__all__ = ["int_in", "float_in", "output_folder", "output_file", "speed_rpm", "torque_n_m", "positive_float",
           "positive_int", "size_factor_list", "mesh_output", "png_output", "connect_scheduler", "SCHEDULER_TIMEOUT_S"]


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


SCHEDULER_TIMEOUT_S = 4.0  # the whole check stays under 5 s
DEFAULT_DASK_PORT = 8786


def positive_float(text: str) -> float:
    """A finite number > 0."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: allowed a finite number > 0")
    return v


def positive_int(text: str) -> int:
    """An integer >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: allowed an integer >= 1")
    return v


def size_factor_list(text: str) -> tuple[float, ...]:
    """Comma-separated size factors, at least two, each a finite number > 0 (``2,1.41,1``)."""
    parts = [p.strip() for p in text.split(",")]
    out = []
    for i, p in enumerate(parts):
        try:
            out.append(positive_float(p))
        except argparse.ArgumentTypeError:
            raise argparse.ArgumentTypeError(
                f"item {i + 1} of {text!r} is {p!r}: allowed comma-separated numbers > 0, "
                "coarse to fine, e.g. 2,1.41,1") from None
    if len(out) < 2:
        raise argparse.ArgumentTypeError(f"{text!r}: allowed at least two size factors, e.g. 2,1.41,1")
    return tuple(out)


def _suffix(allowed: tuple[str, ...]):
    def check(text: str) -> str:
        if Path(text).suffix.lower() not in allowed:
            raise argparse.ArgumentTypeError(f"{text!r}: allowed a file name ending in " + " or ".join(allowed))
        return text

    return check


mesh_output = _suffix((".msh", ".vtu"))
png_output = _suffix((".png",))


def _host_port(address: str):
    url = urlsplit(address if "://" in address else f"tcp://{address}")
    if url.scheme not in ("tcp", "tls"):
        return None  # inproc://, ucx://: no socket to test; the Dask client tests it
    try:
        port = url.port or DEFAULT_DASK_PORT
    except ValueError:
        raise ValueError(f"{address!r} has no valid port") from None
    if not url.hostname:
        raise ValueError(f"{address!r} has no host")
    return url.hostname, port


def connect_scheduler(address: str, timeout_s: float = SCHEDULER_TIMEOUT_S):
    """A :class:`dask.distributed.Client` of the scheduler at ``address``, or ValueError saying
    why not, within about ``timeout_s`` seconds (a refused port fails at once).

    The caller closes the client.
    """
    hp = _host_port(address)
    if hp is not None:
        try:
            with socket.create_connection(hp, timeout=timeout_s / 2):
                pass
        except OSError as exc:
            reason = "timed out" if isinstance(exc, socket.timeout) else (exc.strerror or str(exc))
            raise ValueError(f"cannot reach the Dask scheduler at {address!r} ({reason})") from None
    from dask.distributed import Client

    try:
        return Client(address, timeout=f"{timeout_s / 2:g}s")
    except (Exception, MemoryError) as exc:  # OSError, TimeoutError, distributed's own; garbage from a non-Dask peer
        detail = str(exc)
        detail = detail if len(detail) <= 100 else detail[:97] + "..."
        raise ValueError(f"no Dask scheduler answers at {address!r} ({type(exc).__name__}: {detail})") from None
