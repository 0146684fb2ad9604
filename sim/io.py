"""Atomic file output for the whole project: a temporary file beside the target, then rename.

One CSV writer, :func:`write_csv_atomic`. The float format is part of a table's content, so it
is kept per table, named here: the data layer's tables have always been written with 6
significant digits, Experiment 1's with 10 (its per-fold fits are read back by the replays, so
their rounding is part of the experiment), Experiments 2-3 at full round-trip precision.
"""

from __future__ import annotations

import contextlib
import glob
import json
import logging
import os
import socket
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pandas as pd

__all__ = [
    "DATA_FLOAT_FORMAT",
    "EXP1_FLOAT_FORMAT",
    "FULL_PRECISION",
    "atomic_path",
    "clean_stale_temps",
    "log_to_file",
    "write_atomic",
    "write_csv_atomic",
    "write_json_atomic",
]

#: Float format of the data layer's tables (flight_summary.csv, the floor's per-flight table).
DATA_FLOAT_FORMAT = "%.6g"
#: Float format of Experiment 1's tables and intermediate files.
EXP1_FLOAT_FORMAT = "%.10g"
#: Round-trip precision (Python's repr), Experiments 2-3.
FULL_PRECISION: str | None = None


def _temp_prefix(target: Path, pid: int) -> str:
    return f".{target.name}.{pid}-{socket.gethostname()}."


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # e.g. EPERM: it exists, another user's
        return True
    return True


def clean_stale_temps(target: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary files of ``target`` left by writers that died (SIGKILL, power loss).

    :func:`atomic_path` names its temporary file ``.<name>.<pid>-<host>.<random>.tmp``; a file
    of this machine whose process no longer exists is stale (a writer that is alive, or one of
    another machine sharing the folder, is left alone).  Returns the files removed.
    """
    target = Path(target)
    host = socket.gethostname()
    head, removed = f".{target.name}.", []
    with contextlib.suppress(OSError):
        for p in target.parent.glob(f".{glob.escape(target.name)}.*.tmp"):
            tag = p.name[len(head) : -len(".tmp")].rsplit(".", 1)[0]  # "<pid>-<host>"
            pid, _, their_host = tag.partition("-")
            if pid.isdigit() and their_host == host and not _alive(int(pid)):
                with contextlib.suppress(FileNotFoundError):
                    p.unlink()
                    removed.append(p)
    return removed


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; on success move it onto ``target``.

    On any exception the temporary file is removed and ``target`` is left untouched.  The
    temporary files of writers of ``target`` that died are removed first
    (:func:`clean_stale_temps`).
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    clean_stale_temps(target)
    fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(target, os.getpid()), suffix=".tmp",
                               dir=target.parent)  # fmt: skip
    os.close(fd)
    tmp_path = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp_path, 0o666 & ~umask)  # mkstemp creates 0600; give the usual permissions
    try:
        yield tmp_path
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_atomic(target: str | os.PathLike[str], writer: Callable[[Path], Any]) -> None:
    """Call ``writer(tmp_path)`` and atomically move the result onto ``target``."""
    with atomic_path(target) as tmp:
        writer(tmp)


def write_json_atomic(target: str | os.PathLike[str], obj: Any) -> None:
    """Write ``obj`` as indented, key-sorted JSON (deterministic) atomically."""
    text = json.dumps(obj, indent=2, sort_keys=True, allow_nan=False) + "\n"
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_csv_atomic(
    frame: pd.DataFrame, target: str | os.PathLike[str], float_format: str | None = FULL_PRECISION
) -> None:
    """Write ``frame`` (no index, ``\\n`` line ends) atomically with ``float_format``."""
    with atomic_path(target) as tmp:
        frame.to_csv(tmp, index=False, float_format=float_format, lineterminator="\n")


def log_to_file(path: str | os.PathLike[str]) -> None:
    """Send this process's logging (INFO and up, time-stamped) to ``path``: a rule's log file."""
    logging.basicConfig(
        filename=str(path),
        level=logging.INFO,
        force=True,
        format="%(asctime)s %(levelname)s %(message)s",
    )
