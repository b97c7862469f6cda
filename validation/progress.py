"""Progress bars for long pipeline stages: a thin layer over :mod:`tqdm`.

Bars are shown only on an interactive terminal, and never when tqdm's own switch
``TQDM_DISABLE`` or ``PLANETHERM_NO_PROGRESS`` is set to ``1`` (or ``true``/``yes``), or the CLI
runs with ``-q``: logs and CI output stay clean. Other ``TQDM_*`` variables (``TQDM_MININTERVAL``,
``TQDM_NCOLS``, ...) reach tqdm unchanged.
Messages printed while a bar runs should go through :func:`write` so they do not break it.
"""
from __future__ import annotations

import os
import sys
from typing import Iterable, TextIO, TypeVar

from tqdm.auto import tqdm

__all__ = ["ENV_DISABLE", "ENV_TQDM_DISABLE", "progress_enabled", "progress", "write"]

ENV_DISABLE = "PLANETHERM_NO_PROGRESS"
ENV_TQDM_DISABLE = "TQDM_DISABLE"  # tqdm >= 4.66 reads TQDM_* as defaults; an explicit disable= would override it
T = TypeVar("T")


def progress_enabled(stream: TextIO | None = None) -> bool:
    """Whether bars are shown: ``stream`` (default stderr) is a TTY and not disabled by env."""
    from planetherm.logs import verbosity

    for var in (ENV_DISABLE, ENV_TQDM_DISABLE):
        if os.environ.get(var, "").strip().lower() in ("1", "true", "yes", "on"):
            return False
    if verbosity() < 0:
        return False
    stream = sys.stderr if stream is None else stream
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # closed or not a file
        return False


def progress(iterable: Iterable[T] | None = None, *, desc: str | None = None,
             total: int | None = None, unit: str = "it", leave: bool = False,
             stream: TextIO | None = None, **kwargs) -> "tqdm[T]":
    """A tqdm bar over ``iterable`` (or a manual one with ``total``), disabled off a TTY.

    Parameters
    ----------
    iterable : iterable, optional
        What to iterate; omit it and call ``.update(n)`` for a manual bar (e.g. Dask futures).
    desc : str, optional
        Stage name shown at the left ("FE temperature", "bifurcation, thermal").
    total : int, optional
        Number of steps when ``iterable`` has no length.
    unit : str
        Name of one step ("point", "Omega").
    leave : bool
        Keep the finished bar on screen.
    stream : file, optional
        Where the bar goes (default stderr).
    **kwargs
        Passed to :class:`tqdm.tqdm` (``position``, ``mininterval``, ...).

    Returns
    -------
    tqdm
        Iterable and usable as a context manager; disabled bars cost almost nothing.

    Examples
    --------
    >>> for op in progress(points, desc="FE temperature", unit="point"):  # doctest: +SKIP
    ...     solve(op)
    """
    stream = sys.stderr if stream is None else stream
    return tqdm(iterable, desc=desc, total=total, unit=unit, leave=leave, file=stream,
                disable=not progress_enabled(stream), dynamic_ncols=True, **kwargs)


def write(message: str, stream: TextIO | None = None) -> None:
    """Print a line without breaking running bars (plain print when bars are off)."""
    stream = sys.stderr if stream is None else stream
    tqdm.write(str(message), file=stream)
