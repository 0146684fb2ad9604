"""Resuming the pipeline after an interrupt: stale Snakemake locks.

Snakemake locks the files of a run in ``.snakemake/locks/``; a run killed with SIGKILL (or a
machine that lost power) leaves them behind, and the next plain ``snakemake`` stops with a
``LockException`` until ``--unlock`` is given. :func:`clear_stale_locks`, called when the
workflow loads (``workflow/rules/common.smk``, before Snakemake takes its own locks), removes
them when no other Snakemake process works in the same directory: then no run can own them.

Snakemake's lock files list the locked paths, not their owner, so the owners are found among
the processes: a process counts as a possible owner when it works in this directory and *is*
Snakemake (:func:`is_snakemake`), not merely when its command line mentions the word:

- the ``snakemake`` command itself (its console script, run by a Python interpreter or
  directly), or ``python -m snakemake``;
- a job of a run: a Python process running one of the run's scripts from
  ``.snakemake/scripts/``.

``tail -f .snakemake/log/...``, an editor on the Snakefile, or a wrapper such as
``timeout 100 .venv/bin/snakemake ...`` (whose own program is ``timeout``; the Snakemake it
starts is a process of its own and counts) are not owners. A process whose directory cannot be
read counts as alive when it is Snakemake. Without ``/proc`` (not Linux) nothing is removed.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

__all__ = ["clear_stale_locks", "is_snakemake", "other_snakemake_processes"]

# interpreter options that take a value (python -X opt, -W arg, ...), so the value is skipped
_PY_OPTS_WITH_VALUE = {"-X", "-W", "-Q"}


def _is_python(prog: str) -> bool:
    name = os.path.basename(prog)
    return name.startswith(("python", "pypy"))


def _snakemake_program(path: str) -> bool:
    name = os.path.basename(path)
    return name == "snakemake" or name.startswith("snakemake-script") or name == "snakemake.exe"


def is_snakemake(argv: Sequence[str]) -> bool:
    """True when the command line ``argv`` runs Snakemake or one of a run's job scripts."""
    if not argv:
        return False
    if _snakemake_program(argv[0]):
        return True
    if not _is_python(argv[0]):
        return False
    args = list(argv[1:])
    while args and args[0].startswith("-") and args[0] != "-m":
        opt = args.pop(0)
        if opt in _PY_OPTS_WITH_VALUE and args:
            args.pop(0)
    if not args:
        return False
    if args[0] == "-m":
        return len(args) > 1 and (args[1] == "snakemake" or args[1].startswith("snakemake."))
    script = args[0]
    return _snakemake_program(script) or f"{os.sep}.snakemake{os.sep}scripts{os.sep}" in script


def other_snakemake_processes(workdir: str | os.PathLike[str], proc: str = "/proc") -> list[int]:
    """PIDs of processes other than this one that run Snakemake in ``workdir``."""
    here = os.path.realpath(workdir)
    me = os.getpid()
    out = []
    for entry in Path(proc).iterdir():
        if not entry.name.isdigit() or int(entry.name) == me:
            continue
        try:
            raw = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        argv = [a.decode("utf-8", "replace") for a in raw.split(b"\x00") if a]
        if not is_snakemake(argv):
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
