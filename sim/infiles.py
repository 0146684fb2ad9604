"""Reading the project's small input files safely: regular files only, bounded size, no leaks.

Route files, wind files, platform and calibration YAML are read through :func:`read_text`:

- only a **regular file** is read (a device such as ``/dev/zero``, a FIFO, a socket or a
  directory is refused before anything is read; the type is checked on the opened file, so a
  path swapped between the check and the read cannot slip through);
- its size is checked **before** reading against a limit per kind of file
  (:data:`MAX_TEXT_BYTES`), and at most that many bytes are ever read (a file that grows while
  it is read is refused too);
- a binary file (a NUL byte) or one that is not UTF-8 is refused.

Errors name the file, its role and what is wrong, never its content: a file that fails to
parse must not have its first line copied into an error message (and from there into a
batch's answers file). Parsers of these files follow the same rule: they name the line, row
or field and the expected shape (:func:`hint`), not the text found.

Imports nothing heavy (the command line reads files through it before numpy loads).
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterable
from pathlib import Path

__all__ = ["MAX_TEXT_BYTES", "InputFileError", "check_regular_file", "hint", "read_text"]

#: Largest input text file read (bytes): 16 MiB. A route of 100,000 waypoints is ~5 MB of
#: GeoJSON, a wind file of 100,000 rows ~3 MB, a platform file a few kB; anything larger is
#: not such a file (a 2 GB file would be read whole into memory before any check).
MAX_TEXT_BYTES = 16 * 1024 * 1024


class InputFileError(ValueError):
    """An input file cannot be read (missing, not a regular file, too large, not text)."""


def _size(n: int) -> str:
    for unit, k in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= k:
            return f"{n / k:.3g} {unit}"
    return f"{n} bytes"


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISFIFO(mode):
        return "a pipe (FIFO)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def check_regular_file(path: str | os.PathLike[str], what: str, name: str | None = None,
                       max_bytes: int | None = None) -> int:  # fmt: skip
    """The size of ``path`` if it is an existing regular file (within ``max_bytes``).

    Raises:
        InputFileError: missing, unreadable, not a regular file, or larger than ``max_bytes``.
    """
    label = name if name is not None else str(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputFileError(f"cannot read {what} {label}: no such file") from None
    except OSError as exc:
        raise InputFileError(f"cannot read {what} {label}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputFileError(
            f"cannot read {what} {label}: it is {_kind(st.st_mode)}, not a regular file"
        )
    if max_bytes is not None and st.st_size > max_bytes:
        raise InputFileError(
            f"cannot read {what} {label}: it is {_size(st.st_size)}, above the "
            f"{_size(max_bytes)} limit for such a file"
        )
    return st.st_size


def read_bytes(path: str | os.PathLike[str], what: str, name: str | None = None,
               max_bytes: int = MAX_TEXT_BYTES) -> bytes:  # fmt: skip
    """The bytes of a regular file of at most ``max_bytes`` (module docstring).

    Raises:
        InputFileError: as :func:`check_regular_file`, or the file grew past the limit.
    """
    label = name if name is not None else str(path)
    check_regular_file(path, what, label, max_bytes)
    try:
        # O_NONBLOCK: opening a FIFO swapped in after the check must not block
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise InputFileError(f"cannot read {what} {label}: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise InputFileError(
                f"cannot read {what} {label}: it is {_kind(st.st_mode)}, not a regular file"
            )
        chunks: list[bytes] = []
        left = max_bytes + 1
        while left > 0:
            b = os.read(fd, min(left, 1 << 20))
            if not b:
                break
            chunks.append(b)
            left -= len(b)
    except OSError as exc:
        raise InputFileError(f"cannot read {what} {label}: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > max_bytes:
        raise InputFileError(
            f"cannot read {what} {label}: it grew above the {_size(max_bytes)} limit while read"
        )
    return data


def read_text(path: str | os.PathLike[str], what: str, name: str | None = None,
              max_bytes: int = MAX_TEXT_BYTES) -> str:  # fmt: skip
    """The UTF-8 text of a regular file of at most ``max_bytes``; a binary file is refused.

    Raises:
        InputFileError: as :func:`read_bytes`, or the file is binary / not UTF-8 text.
    """
    label = name if name is not None else str(path)
    data = read_bytes(path, what, label, max_bytes)
    if b"\x00" in data:
        raise InputFileError(f"cannot read {what} {label}: it is a binary file, not text")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputFileError(
            f"cannot read {what} {label}: it is not UTF-8 text (byte {data[exc.start]:#04x} at "
            f"offset {exc.start}); a binary file?"
        ) from None


def hint(found: str, known: Iterable[str]) -> str:
    """`` (did you mean X?)`` when ``found`` is a near miss of one of ``known``, else ``""``.

    The only way an error may point at a text found in a file: it names the known word, not
    the text, so nothing of a file that is not what it should be is repeated.
    """
    import difflib

    close = difflib.get_close_matches(found.strip().lower(), list(known), n=1, cutoff=0.75)
    return f" (did you mean {close[0]}?)" if close else ""


def resolve_within(path: str | os.PathLike[str], base: str | os.PathLike[str]) -> Path:
    """``path`` (relative to ``base`` unless absolute), required to lie in ``base`` or below.

    Symbolic links are resolved before the check, so a link cannot lead outside.

    Raises:
        InputFileError: the path leads outside ``base``.
    """
    b = Path(os.path.realpath(base))
    q = Path(path)
    full = Path(os.path.realpath(q if q.is_absolute() else b / q))
    if full != b and b not in full.parents:
        raise InputFileError(f"{path} lies outside {b}")
    return full
