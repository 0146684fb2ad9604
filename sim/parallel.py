"""The project's one process pool: map a function over items in worker processes.

Used by :func:`sim.flight.runner.simulate_many`, the planner's speed grid and its bulk missions.
Workers are forked processes (spawned where fork is unavailable); results come back in item
order whatever the number of workers, and ``progress(done, total)`` is called as each item
finishes (``on_result(index, result)`` too, so that a caller can keep what is done).

Workers never outlive the pool's owner:

- they ignore SIGINT, so Ctrl-C (which the terminal sends to the whole process group) reaches
  only the owner, which then kills them (SIGKILL) instead of waiting for the work queued;
- any exception in the owner while it waits (KeyboardInterrupt, a SIGTERM handler's exception,
  a failed item) kills the workers before it propagates;
- on Linux each worker asks the kernel to SIGKILL it when its parent dies
  (``prctl(PR_SET_PDEATHSIG)``), so a SIGKILL of the owner takes the workers with it.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import signal
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any, TypeVar

__all__ = ["map_processes"]

T = TypeVar("T")

_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _die_with_parent(parent: int) -> None:
    """Worker initialiser: ignore Ctrl-C, and be killed when the parent dies (Linux)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not a handler inherited from the owner
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            import ctypes

            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL))
    if os.getppid() != parent:  # the parent died before the request was in place
        os._exit(1)


def _kill(pool: ProcessPoolExecutor) -> None:
    """Kill the pool's workers now and drop the queued work (no waiting for it)."""
    procs = list(getattr(pool, "_processes", {}).values())  # CPython's executor keeps them here
    for p in procs:
        with contextlib.suppress(Exception):
            p.kill()
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(timeout=5)


def map_processes(
    fn: Callable[[Any], T],
    items: Sequence[Any],
    workers: int,
    progress: Callable[[int, int], None] | None = None,
    on_result: Callable[[int, T], None] | None = None,
) -> list[T]:
    """``[fn(item) for item in items]``, in ``workers`` processes (1: in this process).

    ``fn`` must be picklable (a module-level function); exceptions propagate (after the
    workers are killed).  ``on_result(i, result)`` is called as item ``i`` finishes.
    """
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    n = len(items)
    out: list[Any] = [None] * n
    if workers == 1 or n <= 1:
        for i, item in enumerate(items):
            out[i] = fn(item)
            if on_result:
                on_result(i, out[i])
            if progress:
                progress(i + 1, n)
        return out
    method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
    pool = ProcessPoolExecutor(
        min(workers, n), mp_context=mp.get_context(method), initializer=_die_with_parent,
        initargs=(os.getpid(),),
    )  # fmt: skip
    try:
        futs = {pool.submit(fn, item): i for i, item in enumerate(items)}
        for done, f in enumerate(as_completed(futs), 1):
            i = futs[f]
            out[i] = f.result()
            if on_result:
                on_result(i, out[i])
            if progress:
                progress(done, n)
    except BaseException:
        _kill(pool)
        raise
    pool.shutdown(wait=True)
    return out
