"""Console output of the CLI through :mod:`logging`: ``-q`` warnings only, ``-v`` debug detail.

Every module logs to a child of the ``planetherm`` logger; only the CLI configures handlers
(a library never does), so a script that imports planetherm keeps its own logging set-up.
:func:`stage` writes the one line per pipeline stage with its wall time.
"""
from __future__ import annotations

import logging
import sys
import time
from contextlib import contextmanager

__all__ = ["LOGGER", "configure", "stage", "verbosity"]

LOGGER = "planetherm"
_state = {"verbosity": 0}


class _Format(logging.Formatter):
    """Plain message for INFO and below; ``warning:`` / ``error:`` prefixes above."""

    def format(self, record):
        msg = super().format(record)
        if record.levelno >= logging.WARNING:
            return f"planetherm: {record.levelname.lower()}: {msg}"
        return msg


class _Handler(logging.StreamHandler):
    """A stream handler that, without a fixed stream, writes to the *current* ``sys.stderr``
    (which test runners and notebooks replace after the handler is made)."""

    def __init__(self, stream=None):
        super().__init__(stream if stream is not None else sys.stderr)
        self._follow = stream is None

    def emit(self, record):
        if self._follow:
            self.stream = sys.stderr
        super().emit(record)


def configure(verbosity: int = 0, stream=None) -> logging.Logger:
    """Set up the ``planetherm`` logger for the CLI.

    Parameters
    ----------
    verbosity : int
        −1 (``-q``): warnings and errors only, no progress bars; 0: one line per stage and the
        summary; 1 (``-v``): debug detail (cache hits, solver choices).
    stream : file, optional
        Where messages go (default stderr, so stdout stays the command's data).
    """
    _state["verbosity"] = int(verbosity)
    logger = logging.getLogger(LOGGER)
    for h in list(logger.handlers):
        if getattr(h, "_planetherm", False):
            logger.removeHandler(h)
    handler = _Handler(stream)
    handler._planetherm = True
    handler.setFormatter(_Format("%(message)s"))
    logger.addHandler(handler)
    logger.setLevel(logging.WARNING if verbosity < 0 else logging.DEBUG if verbosity > 0 else logging.INFO)
    return logger


def verbosity() -> int:
    """The verbosity set by :func:`configure` (0 if never called)."""
    return _state["verbosity"]


@contextmanager
def stage(name: str, logger: logging.Logger | None = None):
    """Log ``name`` and its wall time (s) when the block ends (also when it fails)."""
    log = logger or logging.getLogger(LOGGER)
    t0 = time.perf_counter()
    ok = False
    try:
        yield
        ok = True
    finally:
        dt = time.perf_counter() - t0
        if ok:
            log.info("%-34s %8.1f s", name, dt)
        else:
            log.info("%-34s failed after %.1f s", name, dt)
