"""Cosmic Ray work-db filter: keep a seeded random sample of the pending mutants, skip the rest.

Running the tests on every one of the ~10⁴ mutants of the physics modules is out of reach on two
cores, so a campaign runs on a simple random sample and reports the score with its binomial
confidence interval (Wilson 1927). The sample is drawn from the pending work items *sorted by
(module, operator, occurrence)*: cosmic-ray's job ids are fresh UUIDs at every ``init``, so
sorting makes the same seed give the same mutants in a new session of the same source.

It is a filter in Cosmic Ray's own sense (``cosmic_ray.tools.filters.filter_app.FilterApp``,
like ``cr-filter-operators``): it marks the unsampled work items ``SKIPPED`` in the session and
leaves the mutation and test execution to ``cosmic-ray exec``. Run it after ``cosmic-ray init``
and the other filters::

    python tools/cr_sample_filter.py SESSION.sqlite CONFIG.toml

with ``[cosmic-ray.filters.sample]`` in the config holding ``size`` (mutants kept) and ``seed``.
"""
from __future__ import annotations

import random
import sys
from argparse import ArgumentParser, Namespace

from cosmic_ray.config import load_config
from cosmic_ray.tools.filters.filter_app import FilterApp
from cosmic_ray.work_db import WorkDB
from cosmic_ray.work_item import WorkerOutcome, WorkResult


def sample_keys(items, size: int, seed: int) -> set[str]:
    """Job ids of a seeded simple random sample of ``size`` work items (all when fewer)."""
    def key(item):
        m = item.mutations[0]
        return (m.module_path, m.operator_name, m.occurrence)
    ordered = sorted(items, key=key)
    if size >= len(ordered):
        return {i.job_id for i in ordered}
    return {i.job_id for i in random.Random(seed).sample(ordered, size)}


class SampleFilter(FilterApp):
    """Mark all but a seeded random sample of the pending work items as skipped."""

    def description(self):
        return __doc__.split("\n\n")[0]

    def add_args(self, parser: ArgumentParser):
        parser.add_argument("config", help="cosmic-ray config with [cosmic-ray.filters.sample] size, seed")

    def filter(self, work_db: WorkDB, args: Namespace):
        cfg = load_config(args.config).sub("filters", "sample")
        pending = list(work_db.pending_work_items)
        keep = sample_keys(pending, int(cfg.get("size", 50)), int(cfg.get("seed", 15)))
        # one transaction: a commit per item takes minutes on 10⁴ items
        work_db.set_multiple_results([i.job_id for i in pending if i.job_id not in keep],
                                     WorkResult(output="not in the sample", worker_outcome=WorkerOutcome.SKIPPED))
        print(f"{args.session}: {len(keep)} of {len(pending)} pending mutants sampled "
              f"(seed {int(cfg.get('seed', 15))})")


def main(argv=None):
    return SampleFilter().main(argv)


if __name__ == "__main__":
    sys.exit(main())
