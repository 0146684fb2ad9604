"""Resuming the pipeline after an interrupt: stale Snakemake locks.

Snakemake locks the files of a run in ``.snakemake/locks/``; a run killed with SIGKILL (or a
machine that lost power) leaves them behind, and the next plain ``snakemake`` stops with a
``LockException`` until ``--unlock`` is given. :func:`clear_stale_locks`, called when the
workflow loads (``workflow/rules/common.smk``, before Snakemake takes its own locks), removes
them when no other Snakemake process works in the same directory: then no run can own them.
Any process whose command line mentions ``snakemake`` and whose working directory is this one
counts as alive (the main process of another run and its jobs, which run from
``.snakemake/scripts``); a process whose directory cannot be read counts as alive too. Without
``/proc`` (not Linux) nothing is removed.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["clear_stale_locks", "other_snakemake_processes"]


def other_snakemake_processes(workdir: str | os.PathLike[str], proc: str = "/proc") -> list[int]:
    """PIDs of processes other than this one that run Snakemake in ``workdir``."""
    here = os.path.realpath(workdir)
    me = os.getpid()
    out = []
    for entry in Path(proc).iterdir():
        if not entry.name.isdigit() or int(entry.name) == me:
            continue
        try:
            cmd = (entry / "cmdline").read_bytes().replace(b"\x00", b" ")
        except OSError:
            continue
        if b"snakemake" not in cmd:
            continue
        try:
            cwd = os.readlink(entry / "cwd")
        except OSError:
            out.append(int(entry.name))  # cannot tell: assume it works here
            continue
        if os.path.realpath(cwd) == here:
            out.append(int(entry.name))
    return out


def clear_stale_locks(workdir: str | os.PathLike[str] = ".", proc: str = "/proc") -> list[Path]:
    """Remove ``<workdir>/.snakemake/locks/*.lock`` when no other Snakemake process works in
    ``workdir``; return the files removed (none when another run is alive or there is no
    ``/proc``)."""
    locks = sorted((Path(workdir) / ".snakemake" / "locks").glob("*.lock"))
    if not locks or not Path(proc).is_dir() or other_snakemake_processes(workdir, proc):
        return []
    for lock in locks:
        lock.unlink(missing_ok=True)
    return locks
