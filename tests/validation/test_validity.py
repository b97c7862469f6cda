"""Model-validity warnings once per case; logging levels of -q/-v; one line per stage (issue 11)."""
import io
import logging
import pickle
import warnings

from planetherm import logs
from planetherm.analytic.tooth_compliance import SainsotRangeWarning
from planetherm.errors import ModelValidityWarning
from planetherm.validation.validity import ModelWarnings, reissue


class _Records(logging.Handler):
    def __init__(self):
        super().__init__()
        self.records = []

    def emit(self, record):
        self.records.append(record)


def test_same_warning_from_many_workers_is_reported_once():
    found_in_workers = []
    for _ in range(4):  # four "workers", each raising the same warning on two stages
        with ModelWarnings() as w:
            for _ in range(2):
                warnings.warn("fit used outside its domain: h_f = 1.1", SainsotRangeWarning)
        found_in_workers.append(pickle.loads(pickle.dumps(w.found)))  # as a worker returns it
    assert all(len(f) == 1 for f in found_in_workers)
    handler = _Records()
    logging.getLogger("planetherm").addHandler(handler)
    try:
        with ModelWarnings(emit=True) as parent:
            for f in found_in_workers:
                reissue(f)
            warnings.warn("another fit out of range", ModelValidityWarning)
    finally:
        logging.getLogger("planetherm").removeHandler(handler)
    assert parent.messages() == ["SainsotRangeWarning: fit used outside its domain: h_f = 1.1",
                                 "ModelValidityWarning: another fit out of range"]
    assert sum("h_f = 1.1" in r.getMessage() for r in handler.records) == 1


def test_other_warnings_pass_through():
    with warnings.catch_warnings(record=True) as outer:
        warnings.simplefilter("always")
        with ModelWarnings() as w:
            warnings.warn("numerical", RuntimeWarning)
    assert w.found == [] and [x.category for x in outer] == [RuntimeWarning]


def test_quiet_and_verbose_levels():
    buf = io.StringIO()
    log = logs.configure(-1, stream=buf)
    with logs.stage("thermal chain"):
        pass
    log.warning("kept")
    assert "thermal chain" not in buf.getvalue() and "planetherm: warning: kept" in buf.getvalue()
    buf = io.StringIO()
    logs.configure(0, stream=buf)
    with logs.stage("thermal chain"):
        pass
    logging.getLogger("planetherm.validation.cache").debug("cache hit")
    line = buf.getvalue().strip()
    assert line.startswith("thermal chain") and line.endswith(" s") and "cache hit" not in line
    buf = io.StringIO()
    logs.configure(1, stream=buf)
    logging.getLogger("planetherm.validation.cache").debug("cache hit")
    assert "cache hit" in buf.getvalue()
    logs.configure(0)


def test_a_reissued_warning_points_at_the_code_that_reissued_it():
    """reissue raises each collected warning with stacklevel 2: attributed to its caller's line
    (where the parent process handles the worker's results), not to validity.py itself, so that
    Python's once-per-location filter and the printed location name the caller."""
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        reissue([(ModelValidityWarning, "fit used outside its domain")])
    assert len(got) == 1 and got[0].filename == __file__
