"""Adapter: ArduPilot DataFlash logs (binary ``.BIN`` and older binary ``.log``; text ``.log``)
-> per-message streams (:class:`~sim.logs.assemble.Streams`), read with pymavlink's DFReader
(LGPL-3, imported here only).

Messages used: ``BAT`` (instance 0: ``Volt``, ``Curr``), ``POS`` (the EKF's ``Lat``, ``Lng``,
``Alt``; ``GPS`` when there is no POS), ``XKF1`` / ``NKF1`` (core 0: ``VN``, ``VE``, ``VD``,
``PD``: local velocity and height), ``ATT`` (``Roll``, ``Pitch``, ``Yaw``, degrees, FRD in
NED), ``XKF2`` / ``NKF2`` (core 0: ``VWN``, ``VWE``, the EKF wind; all zero means the EKF did
not estimate wind and is treated as absent), ``MODE``, ``ARM`` (or ``EV`` ids 10/11),
``RCOU`` (motor PWM), ``PARM`` (``BATT_CAPACITY``, ``BATT_MONITOR``, ``FRAME_CLASS``,
``MOT_PWM_MIN/MAX``) and ``MSG`` (the firmware string names the vehicle type).

``BATT_MONITOR = 9`` means the battery current is the sum of the ESCs' telemetry currents
(ArduPilot ``AP_BattMonitor_ESC``): the avionics' draw is not in it (``current_scope: esc``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sim.logs.assemble import Streams, quaternion_from_ned_euler
from sim.logs.schema import LogError

__all__ = ["COPTER_MODES", "DATAFLASH_MAGIC", "read_dataflash"]

#: First two bytes of every binary DataFlash message.
DATAFLASH_MAGIC = b"\xa3\x95"
#: ArduCopter flight-mode numbers (ArduCopter mode.h).
COPTER_MODES = {
    0: "STABILIZE",
    1: "ACRO",
    2: "ALT_HOLD",
    3: "AUTO",
    4: "GUIDED",
    5: "LOITER",
    6: "RTL",
    7: "CIRCLE",
    9: "LAND",
    11: "DRIFT",
    13: "SPORT",
    14: "FLIP",
    15: "AUTOTUNE",
    16: "POSHOLD",
    17: "BRAKE",
    18: "THROW",
    21: "SMART_RTL",
    27: "AUTO_RTL",
}
_TYPES = [
    "BAT",
    "POS",
    "GPS",
    "XKF1",
    "NKF1",
    "XKF2",
    "NKF2",
    "ATT",
    "MODE",
    "ARM",
    "EV",
    "RCOU",
    "PARM",
    "MSG",
]
# FRAME_CLASS -> number of motors (ArduCopter AP_Motors: quad, hexa, octa, octaquad, Y6, ...)
_FRAME_MOTORS = {1: 4, 2: 6, 3: 8, 4: 8, 5: 6, 7: 3, 10: 12, 12: 4, 14: 10}


def _vehicle_type(firmware: str, params: dict[str, float]) -> str:
    f = firmware.lower()
    if "copter" in f or "heli" in f:
        return "multirotor"
    if "plane" in f:
        return "other" if params.get("Q_ENABLE", 0) else "fixed_wing"
    if "rover" in f or "boat" in f:
        return "rover"
    if "sub" in f or "tracker" in f or "blimp" in f:
        return "other"
    return "unknown"


def _reader(path: Path):
    from pymavlink import DFReader

    with path.open("rb") as fh:
        head = fh.read(2)
    if head == DATAFLASH_MAGIC:
        return DFReader.DFReader_binary(str(path), zero_time_base=False)
    return DFReader.DFReader_text(str(path), zero_time_base=False)


def read_dataflash(path: str | Path) -> tuple[Streams, dict[str, Any]]:
    """(streams, meta) of one DataFlash log.

    Raises:
        LogError: unreadable, truncated before any battery sample, or not a DataFlash log.
    """
    path = Path(path)
    rows: dict[str, list[tuple]] = {k: [] for k in _TYPES}
    params: dict[str, float] = {}
    firmware = ""
    frame = ""
    try:
        r = _reader(path)
        while True:
            m = r.recv_match(type=_TYPES)
            if m is None:
                break
            typ = m.get_type()
            if typ == "PARM":
                params[str(m.Name)] = float(m.Value)
                continue
            if typ == "MSG":
                text = str(m.Message)
                if not firmware and text.startswith(("Ardu", "APM:", "Rover", "Blimp")):
                    firmware = text
                if text.startswith("Frame:"):
                    frame = text.removeprefix("Frame:").strip()
                continue
            d = m.to_dict()
            t = float(d.get("TimeUS", math.nan)) * 1e-6
            if typ == "BAT":
                if int(d.get("Inst", d.get("Instance", 0))) == 0:
                    rows[typ].append((t, d.get("Volt", math.nan), d.get("Curr", math.nan)))
            elif typ in ("POS",):
                rows[typ].append((t, d["Lat"], d["Lng"], d["Alt"]))
            elif typ == "GPS":
                if int(d.get("I", 0)) == 0 and int(d.get("Status", 0)) >= 3:
                    rows[typ].append((t, d["Lat"], d["Lng"], d["Alt"]))
            elif typ in ("XKF1", "NKF1"):
                if int(d.get("C", 0)) == 0:
                    rows[typ].append((t, d["VN"], d["VE"], d["VD"], d["PD"]))
            elif typ in ("XKF2", "NKF2"):
                if int(d.get("C", 0)) == 0:
                    rows[typ].append((t, d.get("VWN", math.nan), d.get("VWE", math.nan)))
            elif typ == "ATT":
                rows[typ].append((t, d["Roll"], d["Pitch"], d["Yaw"]))
            elif typ == "MODE":
                num = int(d.get("ModeNum", d.get("Mode", -1)))
                rows[typ].append((t, num))
            elif typ == "ARM":
                rows[typ].append((t, float(d.get("ArmState", math.nan))))
            elif typ == "EV":
                ev = int(d.get("Id", -1))
                if ev in (10, 11):
                    rows[typ].append((t, 1.0 if ev == 10 else 0.0))
            elif typ == "RCOU":
                rows[typ].append((t, *[float(d.get(f"C{i}", math.nan)) for i in range(1, 13)]))
    except LogError:
        raise
    except Exception as exc:  # pymavlink raises many kinds on damaged files
        raise LogError(
            f"{path}: not a readable DataFlash log ({type(exc).__name__}: "
            f"{' '.join(str(exc).split())[:120]})"
        ) from None
    if not rows["BAT"]:
        if not (rows["ATT"] or rows["POS"] or params or firmware):
            raise LogError(f"{path}: not a DataFlash log (no messages could be read)")
        raise LogError(f"{path}: no battery messages (BAT): the log has no voltage or current")
    bat = pd.DataFrame(rows["BAT"], columns=["t_s", "voltage_v", "current_a"], dtype=float)
    pos_rows = rows["POS"] or rows["GPS"]
    position = (
        pd.DataFrame(pos_rows, columns=["t_s", "lat_deg", "lon_deg", "alt_m"], dtype=float)
        if pos_rows
        else None
    )
    kf = rows["XKF1"] or rows["NKF1"]
    local = None
    if kf:
        k = np.array(kf, dtype=float)
        local = pd.DataFrame(
            {
                "t_s": k[:, 0],
                "vel_east_ms": k[:, 2],
                "vel_north_ms": k[:, 1],
                "vel_up_ms": -k[:, 3],
                "up_m": -k[:, 4],
            }
        )
    attitude = None
    if rows["ATT"]:
        a = np.array(rows["ATT"], dtype=float)
        q = quaternion_from_ned_euler(a[:, 1], a[:, 2], a[:, 3])
        attitude = pd.DataFrame(
            {"t_s": a[:, 0], "qx": q[:, 0], "qy": q[:, 1], "qz": q[:, 2], "qw": q[:, 3]}
        )
    wind = None
    kw = rows["XKF2"] or rows["NKF2"]
    if kw:
        w = np.array(kw, dtype=float)
        if np.nanmax(np.abs(w[:, 1:])) > 0:
            wind = pd.DataFrame({"t_s": w[:, 0], "wind_east_ms": w[:, 2], "wind_north_ms": w[:, 1]})
    mode = None
    if rows["MODE"]:
        md = [(t, COPTER_MODES.get(n, str(n))) for t, n in rows["MODE"]]
        mode = pd.DataFrame(md, columns=["t_s", "mode"])
    arm_rows = rows["ARM"] or rows["EV"]
    armed = pd.DataFrame(arm_rows, columns=["t_s", "armed"]) if arm_rows else None
    motors = None
    n_mot = _FRAME_MOTORS.get(int(params.get("FRAME_CLASS", 0)), 0)
    if rows["RCOU"] and n_mot:
        rc = np.array(rows["RCOU"], dtype=float)
        lo = params.get("MOT_PWM_MIN", 1000.0) or 1000.0
        hi = params.get("MOT_PWM_MAX", 2000.0) or 2000.0
        motors = pd.DataFrame({"t_s": rc[:, 0]})
        for i in range(n_mot):
            motors[f"motor_{i}"] = np.clip((rc[:, 1 + i] - lo) / (hi - lo), 0.0, 1.0)
    t0 = float(bat["t_s"].iloc[0])
    streams = Streams(bat, position, attitude, local, None, wind, mode, armed, motors)
    for _, df in streams.items():
        df["t_s"] = df["t_s"] - t0
    cap = params.get("BATT_CAPACITY")
    meta = {
        "format": "dataflash",
        "firmware": firmware,
        "frame": frame,
        "vehicle_type": _vehicle_type(firmware, params),
        "current_scope": "esc" if int(params.get("BATT_MONITOR", 0)) == 9 else "battery",
        "battery_capacity_ah": float(cap) / 1000.0 if cap else None,
        "wind_source": "EKF wind estimate (XKF2)" if wind is not None else "",
        "params": {
            k: params[k] for k in sorted(params) if k.startswith(("BATT_", "MOT_", "FRAME_"))
        },
    }
    return streams, meta
