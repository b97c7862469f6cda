"""Model-validity warnings of a run: each distinct one raised once per case, logged and reported.

A fit used outside its domain (:class:`planetherm.errors.ModelValidityWarning`, e.g. the Sainsot
fillet-foundation fit) fires in every worker and stage that evaluates it; Python's default
filter shows it once per process and code line, so a parallel run printed the same warning
dozens of times. :class:`ModelWarnings` collects them instead (other warnings pass through
untouched), workers hand theirs to the parent (:func:`reissue`), and the run logs each distinct
message once and lists it in the report's summary (:func:`add_to_report`).
"""
from __future__ import annotations

import logging
import warnings

from planetherm.errors import ModelValidityWarning

__all__ = ["ModelWarnings", "reissue", "probe_case", "add_to_report"]

log = logging.getLogger(__name__)


class ModelWarnings:
    """Context manager collecting distinct :class:`ModelValidityWarning` s.

    ``found`` holds ``(category, message)`` pairs in order of first appearance (picklable, so a
    worker process can return them). With ``emit=True`` each is logged once on exit.
    """

    def __init__(self, emit: bool = False):
        self.emit = emit
        self.found: list[tuple[type, str]] = []
        self._ctx = None

    def __enter__(self):
        self._ctx = warnings.catch_warnings()
        self._ctx.__enter__()
        warnings.simplefilter("always", ModelValidityWarning)  # every occurrence reaches the hook
        previous = warnings.showwarning

        def hook(message, category, filename, lineno, file=None, line=None):
            if issubclass(category, ModelValidityWarning):
                item = (category, str(message))
                if item not in self.found:
                    self.found.append(item)
            else:
                previous(message, category, filename, lineno, file, line)

        warnings.showwarning = hook
        return self

    def __exit__(self, *exc):
        self._ctx.__exit__(*exc)
        if self.emit:
            for category, message in self.found:
                log.warning("%s: %s", category.__name__, message)
        return False

    def messages(self) -> list[str]:
        """``"Category: message"`` strings, for JSON and the report."""
        return [f"{c.__name__}: {m}" for c, m in self.found]


def reissue(found) -> None:
    """Raise again, in this process, the warnings a worker collected (``ModelWarnings.found``)."""
    for category, message in found:
        warnings.warn(message, category, stacklevel=2)


def probe_case(case) -> None:
    """Evaluate, in this process, the case-dependent models whose validity depends on geometry only
    (cold mesh stiffness of both meshes: the Sainsot fit), so that their warnings are reported
    even when every thermal point comes from the cache."""
    from planetherm import analytic as an

    mats = an.case_materials(case)
    for mesh in ("sun_planet", "planet_ring"):
        an.mesh_stiffness_cycle(case.gearset, mesh, mats)


def add_to_report(rep, messages) -> None:
    """A 'Model validity' paragraph for the report's summary (``rep`` a :class:`Report`)."""
    if not messages:
        rep.text("Model validity: every fitted model and correlation was used inside the domain "
                 "its source states.")
        return
    rep.text("Model validity: the following models were used outside the domain their source "
             "states (each reported once for this case); results that depend on them are "
             "extrapolations:")
    rep.table(["warning"], [[m] for m in messages], caption="Models used outside their domain")
