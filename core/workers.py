"""Local worker pools whose workers die with their parent, and folder locks.

:func:`process_pool` is a :class:`concurrent.futures.ProcessPoolExecutor` whose workers end
when the process that started them dies, even by SIGKILL (no orphan keeps computing or holds
memory): on Linux the kernel sends them SIGKILL (``prctl(PR_SET_PDEATHSIG)``); elsewhere a
watchdog thread polls the parent id. :func:`folder_lock` keeps two runs out of one folder with an
advisory ``flock`` that the kernel releases when its holder dies (no stale locks).
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor

from planetherm.errors import InputError

__all__ = ["process_pool", "run_tasks", "folder_lock", "die_with_parent"]

_PR_SET_PDEATHSIG = 1


def die_with_parent(parent_pid: int) -> None:
    """Worker initialiser: end this process when ``parent_pid`` dies."""
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - exotic libc
            pass
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)

    def watch():  # the portable fallback; needs the GIL, so it is the second line of defence
        while True:
            time.sleep(0.5)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="planetherm-parent-watch", daemon=True).start()


def process_pool(max_workers: int) -> ProcessPoolExecutor:
    """A process pool of ``max_workers`` whose workers exit when this process dies."""
    if isinstance(max_workers, bool) or not isinstance(max_workers, int) or max_workers < 1:
        raise InputError("workers", max_workers, "an integer >= 1")
    return ProcessPoolExecutor(max_workers=max_workers, initializer=die_with_parent,
                               initargs=(os.getpid(),))


def run_tasks(fn, tasks, *, executor: str, workers: int, scheduler=None, report=None) -> list:
    """``[fn(*t) for t in tasks]``, serially, on ``workers`` local processes or on a Dask cluster.

    ``executor`` is "serial", "process" (a :func:`process_pool`) or "dask" (``scheduler`` is an
    address or a ``dask.distributed.Client``; a client made here is closed here). ``report()``,
    if given, is called after every serial task and about once a second while workers run, so
    that progress read from checkpoints on disk stays current.
    """
    report = report or (lambda: None)
    if executor == "serial":
        results = []
        for t in tasks:
            results.append(fn(*t))
            report()
        return results
    if executor == "process":
        from concurrent.futures import wait

        with process_pool(min(workers, len(tasks))) as pool:
            futs = [pool.submit(fn, *t) for t in tasks]
            pending = set(futs)
            while pending:
                _, pending = wait(pending, timeout=1.0)
                report()
            return [f.result() for f in futs]
    if executor == "dask":
        from dask.distributed import Client, wait as dask_wait

        client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
        try:
            futs = [client.submit(fn, *t, pure=False) for t in tasks]
            while not all(f.done() for f in futs):
                try:
                    dask_wait(futs, timeout=1.0)
                except Exception:  # distributed raises its TimeoutError while waiting
                    pass
                report()
            return client.gather(futs)
        finally:
            if not isinstance(scheduler, Client):
                client.close()
    raise InputError("executor", executor, "'process', 'dask' or 'serial'")


@contextlib.contextmanager
def folder_lock(folder, what: str = "folder"):
    """Hold ``folder/.lock`` exclusively for the block; another holder → :class:`InputError`.

    The lock file records the holder's pid (for the message); the lock itself is the kernel's
    ``flock``, released when the holder exits or dies, so a crashed run never blocks the folder.
    """
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, ".lock")
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows: no advisory lock, run unguarded
            fcntl = None
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                try:
                    holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "?"
                except OSError:
                    holder = "?"
                raise InputError(what, str(folder), "a folder no other run is using",
                                 f"Process {holder} holds {path}; wait for it or use another folder.") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode("ascii"), 0)
        yield path
    finally:
        os.close(fd)
