"""Adapter: PX4 ULog (``.ulg``) -> per-message streams, read with pyulog (BSD-3, imported here
only).

Topics used (instance 0): ``battery_status`` (``voltage_v``, ``current_a``; PX4 writes -1 for
an unknown current, read as missing), ``vehicle_global_position`` (``lat``, ``lon``, ``alt``)
or ``vehicle_gps_position`` (``lat``/``lon`` in 1e-7 deg and ``alt`` in mm, or the newer
``latitude_deg``/``longitude_deg``/``altitude_msl_m``), ``vehicle_local_position`` (``z``,
``vx``, ``vy``, ``vz``: NED), ``vehicle_attitude`` (``q[0..3]``: Hamilton w, x, y, z, FRD body
-> NED), ``wind_estimate`` or ``wind`` (``windspeed_north``, ``windspeed_east``),
``vehicle_status`` (``arming_state`` 2 = armed, ``nav_state``, ``vehicle_type`` 1 rotary wing,
2 fixed wing, 3 rover, ``is_vtol``) and ``actuator_motors`` (``control[i]``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sim.logs.assemble import Streams
from sim.logs.schema import LogError

__all__ = ["read_ulog"]

_TOPICS = [
    "battery_status",
    "vehicle_global_position",
    "vehicle_gps_position",
    "vehicle_local_position",
    "vehicle_attitude",
    "wind_estimate",
    "wind",
    "vehicle_status",
    "actuator_motors",
]
_VEHICLE = {1: "multirotor", 2: "fixed_wing", 3: "rover"}


def frd_ned_to_flu_enu(q_wxyz: np.ndarray) -> np.ndarray:
    """FLU -> ENU scalar-last quaternions of FRD -> NED Hamilton (w, x, y, z) ones."""
    from scipy.spatial.transform import Rotation

    r = Rotation.from_quat(q_wxyz[:, [1, 2, 3, 0]]).as_matrix()
    p = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    f = np.diag([1.0, -1.0, -1.0])
    return Rotation.from_matrix(p @ r @ f).as_quat()


def _topic(ulog, name: str) -> dict[str, np.ndarray] | None:
    for d in ulog.data_list:
        if d.name == name and d.multi_id == 0:
            return d.data
    return None


def read_ulog(path: str | Path) -> tuple[Streams, dict[str, Any]]:
    """(streams, meta) of one ULog file.

    Raises:
        LogError: unreadable or corrupt file, or no ``battery_status`` topic.
    """
    path = Path(path)
    try:
        from pyulog import ULog

        ulog = ULog(str(path), _TOPICS, parse_header_only=False)
    except Exception as exc:  # pyulog raises several kinds on damaged files
        raise LogError(
            f"{path}: not a readable ULog file ({type(exc).__name__}: "
            f"{' '.join(str(exc).split())[:120]})"
        ) from None
    t0 = ulog.start_timestamp

    def ts(d: dict[str, np.ndarray]) -> np.ndarray:
        return (d["timestamp"].astype(float) - t0) * 1e-6

    bs = _topic(ulog, "battery_status")
    if bs is None:
        raise LogError(f"{path}: no battery_status topic: the log has no voltage or current")
    cur = bs["current_a"].astype(float)
    cur[cur < 0] = np.nan  # -1: unknown
    bat = pd.DataFrame(
        {"t_s": ts(bs), "voltage_v": bs["voltage_v"].astype(float), "current_a": cur}
    )
    position = None
    gp = _topic(ulog, "vehicle_global_position")
    if gp is not None:
        position = pd.DataFrame(
            {"t_s": ts(gp), "lat_deg": gp["lat"], "lon_deg": gp["lon"], "alt_m": gp["alt"]}
        ).astype(float)
    else:
        gps = _topic(ulog, "vehicle_gps_position")
        if gps is not None:
            if "latitude_deg" in gps:
                lat, lon, alt = gps["latitude_deg"], gps["longitude_deg"], gps["altitude_msl_m"]
            else:
                lat, lon, alt = gps["lat"] * 1e-7, gps["lon"] * 1e-7, gps["alt"] * 1e-3
            fix = gps.get("fix_type", np.full(len(lat), 3))
            ok = fix >= 3
            position = pd.DataFrame(
                {"t_s": ts(gps)[ok], "lat_deg": lat[ok], "lon_deg": lon[ok], "alt_m": alt[ok]}
            ).astype(float)
    local = None
    lp = _topic(ulog, "vehicle_local_position")
    if lp is not None:
        local = pd.DataFrame(
            {
                "t_s": ts(lp),
                "up_m": -lp["z"],
                "vel_east_ms": lp["vy"],
                "vel_north_ms": lp["vx"],
                "vel_up_ms": -lp["vz"],
            }
        ).astype(float)
    attitude = None
    va = _topic(ulog, "vehicle_attitude")
    if va is not None:
        q = np.column_stack([va[f"q[{i}]"] for i in range(4)]).astype(float)
        qf = frd_ned_to_flu_enu(q)
        attitude = pd.DataFrame(
            {"t_s": ts(va), "qx": qf[:, 0], "qy": qf[:, 1], "qz": qf[:, 2], "qw": qf[:, 3]}
        )
    wind = None
    for name in ("wind_estimate", "wind"):
        w = _topic(ulog, name)
        if w is not None:
            wind = pd.DataFrame(
                {
                    "t_s": ts(w),
                    "wind_east_ms": w["windspeed_east"],
                    "wind_north_ms": w["windspeed_north"],
                }
            ).astype(float)
            break
    mode = armed = None
    vtype = "unknown"
    st = _topic(ulog, "vehicle_status")
    if st is not None:
        mode = pd.DataFrame({"t_s": ts(st), "mode": st["nav_state"].astype(int).astype(str)})
        armed = pd.DataFrame({"t_s": ts(st), "armed": (st["arming_state"] == 2).astype(float)})
        vt = int(st["vehicle_type"][-1]) if "vehicle_type" in st else 0
        vtype = _VEHICLE.get(vt, "other")
        if "is_vtol" in st and bool(st["is_vtol"][-1]):
            vtype = "other"
    motors = None
    am = _topic(ulog, "actuator_motors")
    if am is not None:
        motors = pd.DataFrame({"t_s": ts(am)})
        for i in range(12):
            c = am.get(f"control[{i}]")
            if c is not None and np.isfinite(c).any():
                motors[f"motor_{i}"] = c.astype(float)
    streams = Streams(bat, position, attitude, local, None, wind, mode, armed, motors)
    params = ulog.initial_parameters
    cap = params.get("BAT1_CAPACITY", params.get("BAT_CAPACITY"))
    meta = {
        "format": "ulog",
        "firmware": str(ulog.msg_info_dict.get("ver_sw", "")),
        "hardware": str(ulog.msg_info_dict.get("ver_hw", "")),
        "vehicle_type": vtype,
        "current_scope": "battery",
        "battery_capacity_ah": float(cap) / 1000.0 if cap and cap > 0 else None,
        "wind_source": "PX4 wind estimate" if wind is not None else "",
    }
    return streams, meta
