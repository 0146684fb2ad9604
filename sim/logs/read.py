"""Read any supported flight log into the tidy schema: format detection, the adapter, one time
base (:mod:`sim.logs.assemble`), the schema check."""

from __future__ import annotations

from pathlib import Path

from sim.logs.assemble import assemble, message_rates
from sim.logs.schema import FlightLog, LogError, check_samples

__all__ = ["FORMATS", "detect_format", "read_log"]

FORMATS = ("dataflash", "ulog", "tlog")
_ULOG_MAGIC = b"ULog"
_DF_MAGIC = b"\xa3\x95"


def detect_format(path: str | Path) -> str:
    """``dataflash``, ``ulog`` or ``tlog`` from the file's first bytes and its extension.

    Raises:
        LogError: missing, empty or unrecognised file.
    """
    p = Path(path)
    if not p.is_file():
        raise LogError(f"{p}: no such file")
    with p.open("rb") as fh:
        head = fh.read(64)
    if not head:
        raise LogError(f"{p}: empty file")
    if head.startswith(_ULOG_MAGIC):
        return "ulog"
    if head.startswith(_DF_MAGIC):
        return "dataflash"
    ext = p.suffix.lower()
    if ext == ".log" and head.lstrip().startswith(b"FMT"):
        return "dataflash"
    if ext == ".tlog":
        return "tlog"
    if ext in (".bin", ".log", ".ulg"):
        raise LogError(f"{p}: corrupt or not a {ext} flight log (unexpected first bytes)")
    raise LogError(f"{p}: unknown log format (expected .BIN/.log DataFlash, .ulg ULog or .tlog)")


def read_log(path: str | Path) -> FlightLog:
    """One log in the tidy schema, with the adapter's ``meta`` plus ``message_rates_hz`` and
    ``restart_dropped`` (samples dropped per stream by :func:`sim.logs.assemble.monotone`).

    Raises:
        LogError: one line naming the file and why it cannot be used.
    """
    p = Path(path)
    fmt = detect_format(p)
    if fmt == "dataflash":
        from sim.logs.dataflash import read_dataflash

        streams, meta = read_dataflash(p)
    elif fmt == "ulog":
        from sim.logs.ulog import read_ulog

        streams, meta = read_ulog(p)
    else:
        from sim.logs.tlog import read_tlog

        streams, meta = read_tlog(p)
    rates = message_rates(streams)
    samples, dropped = assemble(streams)
    samples = check_samples(samples, p)
    meta = {**meta, "message_rates_hz": rates, "restart_dropped": dropped}
    return FlightLog(name=p.name, path=str(p), samples=samples, meta=meta)
