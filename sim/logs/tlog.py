"""Adapter: MAVLink telemetry logs (``.tlog``, as ground stations record them) -> per-message
streams, read with pymavlink (imported here only).

Messages used: ``BATTERY_STATUS`` (id 0: ``voltages`` mV summed over the valid cells,
``current_battery`` cA) or ``SYS_STATUS`` (``voltage_battery`` mV, ``current_battery`` cA; -1
= unknown), ``GLOBAL_POSITION_INT`` (``lat``, ``lon`` 1e-7 deg, ``alt`` mm, ``relative_alt``
mm, ``vx``, ``vy``, ``vz`` cm/s NED), ``ATTITUDE`` (``roll``, ``pitch``, ``yaw`` rad, FRD in
NED), ``HEARTBEAT`` of the vehicle (``type``: the MAV_TYPE; ``base_mode`` bit 128 = armed;
``custom_mode``) and ArduPilot's ``WIND`` (``direction`` the wind comes from, deg; ``speed``
m/s). Time is the recorder's time stamp of each message.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sim.logs.assemble import Streams, quaternion_from_ned_euler
from sim.logs.schema import LogError

__all__ = ["MAV_TYPES", "read_tlog"]

#: MAV_TYPE -> vehicle kind (MAVLink common.xml).
MAV_TYPES = {
    1: "fixed_wing",
    2: "multirotor",
    3: "multirotor",
    4: "multirotor",
    10: "rover",
    11: "rover",
    12: "other",
    13: "multirotor",
    14: "multirotor",
    15: "multirotor",
    19: "other",
    20: "other",
    21: "other",
    22: "other",
    29: "multirotor",
    35: "multirotor",
}
_GCS_TYPES = {6, 18, 26, 27}  # GCS, onboard controller, gimbal, ADS-B: not the vehicle


def read_tlog(path: str | Path) -> tuple[Streams, dict[str, Any]]:
    """(streams, meta) of one telemetry log.

    Raises:
        LogError: unreadable, no MAVLink messages, or no battery voltage and current.
    """
    path = Path(path)
    sys_rows, bs_rows, pos_rows, att_rows, hb_rows, wind_rows = [], [], [], [], [], []
    vtype_num = None
    try:
        from pymavlink import mavutil

        conn = mavutil.mavlink_connection(str(path), dialect="ardupilotmega")
        types = [
            "SYS_STATUS",
            "BATTERY_STATUS",
            "GLOBAL_POSITION_INT",
            "ATTITUDE",
            "HEARTBEAT",
            "WIND",
        ]
        while True:
            m = conn.recv_match(type=types)
            if m is None:
                break
            t = float(getattr(m, "_timestamp", math.nan))
            typ = m.get_type()
            if typ == "SYS_STATUS":
                sys_rows.append(
                    (
                        t,
                        m.voltage_battery * 1e-3,
                        m.current_battery * 1e-2 if m.current_battery >= 0 else math.nan,
                    )
                )
            elif typ == "BATTERY_STATUS" and m.id == 0:
                cells = [v for v in m.voltages if v not in (65535, -1)]
                v = sum(cells) * 1e-3 if cells else math.nan
                cur = m.current_battery * 1e-2 if m.current_battery >= 0 else math.nan
                bs_rows.append((t, v, cur))
            elif typ == "GLOBAL_POSITION_INT":
                pos_rows.append(
                    (
                        t,
                        m.lat * 1e-7,
                        m.lon * 1e-7,
                        m.alt * 1e-3,
                        m.relative_alt * 1e-3,
                        m.vx * 1e-2,
                        m.vy * 1e-2,
                        m.vz * 1e-2,
                    )
                )
            elif typ == "ATTITUDE":
                att_rows.append(
                    (t, math.degrees(m.roll), math.degrees(m.pitch), math.degrees(m.yaw))
                )
            elif typ == "HEARTBEAT" and m.type not in _GCS_TYPES:
                vtype_num = int(m.type)
                hb_rows.append((t, 1.0 if m.base_mode & 128 else 0.0, str(m.custom_mode)))
            elif typ == "WIND":
                rad = math.radians(m.direction)
                # the direction the wind comes FROM: the air moves the other way
                wind_rows.append((t, -m.speed * math.sin(rad), -m.speed * math.cos(rad)))
    except Exception as exc:
        raise LogError(
            f"{path}: not a readable MAVLink telemetry log ({type(exc).__name__}: "
            f"{' '.join(str(exc).split())[:120]})"
        ) from None
    bat_rows = bs_rows or sys_rows
    if not (bat_rows or pos_rows or att_rows or hb_rows):
        raise LogError(f"{path}: not a MAVLink telemetry log (no messages could be read)")
    if not bat_rows:
        raise LogError(f"{path}: no SYS_STATUS or BATTERY_STATUS: the log has no battery data")
    t0 = bat_rows[0][0]
    bat = pd.DataFrame(bat_rows, columns=["t_s", "voltage_v", "current_a"], dtype=float)
    position = local = attitude = wind = mode = armed = None
    if pos_rows:
        p = np.array(pos_rows, dtype=float)
        position = pd.DataFrame(
            {"t_s": p[:, 0], "lat_deg": p[:, 1], "lon_deg": p[:, 2], "alt_m": p[:, 3]}
        )
        local = pd.DataFrame(
            {
                "t_s": p[:, 0],
                "up_m": p[:, 4],
                "vel_east_ms": p[:, 6],
                "vel_north_ms": p[:, 5],
                "vel_up_ms": -p[:, 7],
            }
        )
    if att_rows:
        a = np.array(att_rows, dtype=float)
        q = quaternion_from_ned_euler(a[:, 1], a[:, 2], a[:, 3])
        attitude = pd.DataFrame(
            {"t_s": a[:, 0], "qx": q[:, 0], "qy": q[:, 1], "qz": q[:, 2], "qw": q[:, 3]}
        )
    if wind_rows:
        wind = pd.DataFrame(wind_rows, columns=["t_s", "wind_east_ms", "wind_north_ms"])
    if hb_rows:
        armed = pd.DataFrame([(t, a) for t, a, _ in hb_rows], columns=["t_s", "armed"])
        mode = pd.DataFrame([(t, m) for t, _, m in hb_rows], columns=["t_s", "mode"])
    streams = Streams(bat, position, attitude, local, None, wind, mode, armed, None)
    for _, df in streams.items():
        df["t_s"] = df["t_s"] - t0
    meta = {
        "format": "tlog",
        "vehicle_type": MAV_TYPES.get(vtype_num, "other") if vtype_num is not None else "unknown",
        "current_scope": "battery",
        "battery_capacity_ah": None,
        "wind_source": "autopilot wind estimate (WIND)" if wind is not None else "",
    }
    return streams, meta
