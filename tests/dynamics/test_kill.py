"""SIGKILL of the parent in the middle of a sweep: no worker outlives it, and the resumed sweep is
bit-identical to uninterrupted ones with 1 and with 2 workers (the references: the same sweep
computed in one go in this process and in a 2-worker pool)."""
import os
import random
import signal
import subprocess
import sys
import time
import uuid

import numpy as np
import pytest

from planetherm.dynamics import BifurcationResult, PlanetarySweep, bifurcation

from dynamics_helpers import rattling_parameters

HERE = os.path.dirname(os.path.abspath(__file__))
SETTINGS = dict(n_transient=4000, n_record=200, n_dense=8)  # ~0.3 s a point: kills land mid-sweep
VALUES = np.linspace(0.8, 1.6, 12)
SCRIPT = """
import sys, numpy as np
sys.path.insert(0, {here!r})
from dynamics_helpers import rattling_parameters
from planetherm.dynamics import PlanetarySweep, bifurcation
res = bifurcation(PlanetarySweep(rattling_parameters(), "omega"), np.linspace(0.8, 1.6, 12),
                  executor="process", workers=int(sys.argv[1]), chunks=4, checkpoint_dir=sys.argv[2],
                  **{settings!r})
res.save(sys.argv[2], stem="result")
"""


def processes_with(marker: str) -> list[int]:
    """Live processes whose command line holds ``marker`` (forked workers inherit it)."""
    out = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                cmd = fh.read()
            with open(f"/proc/{pid}/stat") as fh:
                state = fh.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if marker.encode() in cmd and state != "Z":
            out.append(int(pid))
    return out


def files_done(folder, suffix=".json"):
    """A progress gauge: the number of finished-point files (``suffix``) under ``folder``."""
    def count():
        n = 0
        for root, _, names in os.walk(folder):
            n += sum(1 for name in names if name.endswith(suffix) and ".tmp" not in name)
        return n
    return count


def run_killed(code: str, args: list, kills: int, window_s: tuple, seed: int, done=None):
    """Start ``python -c code args``, SIGKILL it ``kills`` times at random moments, each time
    asserting that no process of it is left after 5 s; then let it finish. Returns the number
    of kills that hit a running process.

    With ``done`` (a callable counting finished points) each kill comes a random 0–``window_s[1]``
    s after one or two more points have finished since the start of that attempt, so that every
    attempt makes progress and the kills land mid-work whatever the machine's speed; without it,
    at a random moment in ``window_s`` after the start."""
    rng = random.Random(seed)
    hit = 0
    for _ in range(kills):
        marker = f"planetherm-kill-{uuid.uuid4().hex}"
        start = done() if done else 0
        proc = subprocess.Popen([sys.executable, "-c", code, *args, marker],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if done:
            need = start + rng.randint(1, 2)
            deadline = time.monotonic() + 300
            while done() < need and proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.02)
            time.sleep(rng.uniform(0.0, window_s[1]))
        else:
            time.sleep(rng.uniform(*window_s))
        if proc.poll() is not None:  # it finished before the kill: nothing left to interrupt
            break
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        hit += 1
        deadline = time.monotonic() + 5.0
        while processes_with(marker) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert processes_with(marker) == [], "workers outlived their parent by 5 s"
    proc = subprocess.run([sys.executable, "-c", code, *args, "final"], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    return hit


@pytest.mark.slow
def test_sweep_killed_five_times_resumes_bit_identical(tmp_path):
    ck = tmp_path / "ck"
    # 12 points; each attempt is killed within 0.1 s after one or two more points are done
    assert run_killed(SCRIPT.format(here=HERE, settings=SETTINGS), ["2", str(ck)], kills=5,
                      window_s=(0.0, 0.1), seed=13, done=files_done(ck)) == 5
    resumed = BifurcationResult.load(str(ck), stem="result")
    factory = PlanetarySweep(rattling_parameters(), "omega")
    one = bifurcation(factory, VALUES, executor="serial", chunks=4, **SETTINGS)
    two = bifurcation(factory, VALUES, executor="process", workers=2, chunks=4, **SETTINGS)
    for ref in (one, two):
        assert np.array_equal(resumed.strobe, ref.strobe)
        assert np.array_equal(resumed.lle, ref.lle) and resumed.motion == ref.motion
        assert np.array_equal(resumed.impact_code, ref.impact_code)
        assert np.array_equal(resumed.fractions, ref.fractions, equal_nan=True)
    assert not [n for n in os.listdir(ck) if ".tmp" in n]


def test_pool_workers_die_with_their_parent(tmp_path):
    # a parent that starts a pool, then is SIGKILLed while its workers sleep in a task
    marker = f"planetherm-orphan-{uuid.uuid4().hex}"
    code = ("import time, sys\nfrom planetherm.workers import process_pool\n"
            "pool = process_pool(2)\nfuts = [pool.submit(time.sleep, 60) for _ in range(2)]\n"
            "print('ready', flush=True)\ntime.sleep(60)\n")
    proc = subprocess.Popen([sys.executable, "-c", code, marker], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    deadline = time.monotonic() + 20
    while len(processes_with(marker)) < 3 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert len(processes_with(marker)) == 3  # the parent and its two workers
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 5.0
    while processes_with(marker) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert processes_with(marker) == []
