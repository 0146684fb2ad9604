"""Synthetic flight logs for the tests of ``sim.logs``: simulated flights written as ArduPilot
DataFlash *text* logs (the format pymavlink's DFReader_text reads), and damaged variants."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

WGS84_A = 6378137.0
_FMTS = {
    "FMT": (128, "BBnNZ", "Type,Length,Name,Format,Columns"),
    "PARM": (129, "QNf", "TimeUS,Name,Value"),
    "MSG": (130, "QZ", "TimeUS,Message"),
    "BAT": (131, "QBff", "TimeUS,Inst,Volt,Curr"),
    "POS": (132, "Qddf", "TimeUS,Lat,Lng,Alt"),
    "XKF1": (133, "QBffff", "TimeUS,C,VN,VE,VD,PD"),
    "ATT": (134, "Qfff", "TimeUS,Roll,Pitch,Yaw"),
    "MODE": (135, "QB", "TimeUS,ModeNum"),
}


def sim_log_frame(
    log: pd.DataFrame, lat0: float = 40.0, lon0: float = -80.0, alt0: float = 300.0
) -> pd.DataFrame:
    """A simulated 10 Hz log (``sim.flight``: ENU x east, y north, z up; ZYX Euler of the FLU
    body in ENU, yaw from east counter-clockwise, radians) as DataFlash quantities."""
    lat = lat0 + np.degrees(log["y"].to_numpy(float) / WGS84_A)
    lon = lon0 + np.degrees(log["x"].to_numpy(float) / (WGS84_A * math.cos(math.radians(lat0))))
    return pd.DataFrame(
        {
            "TimeUS": np.round(log["t_s"].to_numpy(float) * 1e6).astype(np.int64) + 5_000_000,
            "Volt": log["voltage_v"].to_numpy(float),
            "Curr": log["current_a"].to_numpy(float),
            "Lat": lat,
            "Lng": lon,
            "Alt": alt0 + log["z"].to_numpy(float),
            "VN": log["vy"].to_numpy(float),
            "VE": log["vx"].to_numpy(float),
            "VD": -log["vz"].to_numpy(float),
            "PD": -log["z"].to_numpy(float),
            "Roll": np.degrees(log["roll"].to_numpy(float)),
            "Pitch": -np.degrees(log["pitch"].to_numpy(float)),
            "Yaw": (90.0 - np.degrees(log["yaw"].to_numpy(float))) % 360.0,
        }
    )


def write_dataflash_text(
    frame: pd.DataFrame,
    path: Path,
    firmware: str = "ArduCopter V4.5.7",
    params: dict[str, float] | None = None,
    bat: bool = True,
) -> Path:
    """Write ``frame`` (:func:`sim_log_frame`) as a DataFlash text log."""
    lines = []
    for name, (typ, fmt, cols) in _FMTS.items():
        if name == "BAT" and not bat:
            continue
        lines.append(f"FMT, {typ}, 0, {name}, {fmt}, {cols}")
    t0 = int(frame["TimeUS"].iloc[0]) - 1000
    lines.append(f"MSG, {t0}, {firmware}")
    for k, v in {"BATT_MONITOR": 4, "FRAME_CLASS": 1, **(params or {})}.items():
        lines.append(f"PARM, {t0}, {k}, {v}")
    lines.append(f"MODE, {t0}, 5")
    for r in frame.itertuples(index=False):
        t = int(r.TimeUS)
        if bat:
            lines.append(f"BAT, {t}, 0, {r.Volt:.4f}, {r.Curr:.4f}")
        lines.append(f"POS, {t + 100}, {r.Lat:.9f}, {r.Lng:.9f}, {r.Alt:.3f}")
        lines.append(f"XKF1, {t + 200}, 0, {r.VN:.4f}, {r.VE:.4f}, {r.VD:.4f}, {r.PD:.4f}")
        lines.append(f"ATT, {t + 300}, {r.Roll:.4f}, {r.Pitch:.4f}, {r.Yaw:.4f}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_tlog(frame: pd.DataFrame, path: Path, mav_type: int = 2) -> Path:
    """Write ``frame`` (:func:`sim_log_frame`) as a MAVLink telemetry log (``.tlog``: each
    message after its 8-byte big-endian microsecond time stamp), ``mav_type`` the HEARTBEAT's
    MAV_TYPE (2 quadrotor, 1 fixed wing, 10 ground rover)."""
    import struct

    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    out = bytearray()
    t0 = 1_700_000_000_000_000
    for r in frame.itertuples(index=False):
        t = t0 + int(r.TimeUS)
        msgs = [
            mav.heartbeat_encode(mav_type, 3, 128 | 1, 5, 4),
            mav.sys_status_encode(
                0, 0, 0, 500, int(r.Volt * 1000), int(r.Curr * 100), -1, 0, 0, 0, 0, 0, 0
            ),
            mav.global_position_int_encode(
                int(r.TimeUS / 1000),
                int(r.Lat * 1e7),
                int(r.Lng * 1e7),
                int(r.Alt * 1000),
                int(-r.PD * 1000),
                int(r.VN * 100),
                int(r.VE * 100),
                int(r.VD * 100),
                0,
            ),
            mav.attitude_encode(
                int(r.TimeUS / 1000),
                math.radians(r.Roll),
                math.radians(r.Pitch),
                math.radians(r.Yaw),
                0,
                0,
                0,
            ),
        ]
        for k, m in enumerate(msgs):
            out += struct.pack(">Q", t + k) + m.pack(mav)
    path.write_bytes(bytes(out))
    return path
