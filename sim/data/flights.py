"""Parse parameters.csv and the per-flight CSVs of flights.zip into tidy DataFrames.

Column conventions (all SI; see sim/data/README.md for the evidence behind the frames):

- raw ``velocity_x/y/z`` are BODY-frame components (x right, y forward/nose, z up: the frame the
  ENU quaternion rotates to the world); they are kept as ``vel_body_*`` and rotated to ENU
  ``vel_east/north/up_ms`` with the orientation quaternion (scalar-last ``x, y, z, w``,
  body -> ENU world).
- positions are converted to local east/north/up metres about the flight's first sample.
"""

from __future__ import annotations

import io
import os
import zipfile
from collections.abc import Iterator
from typing import IO, Any

import numpy as np
import pandas as pd

from sim.data.download import MEMBER_PATTERN, flight_members
from sim.data.errors import FlightFormatError
from sim.physics.constants import J_PER_WH

#: Columns of every flight CSV, in order (Rodrigues et al. 2021, README.txt of the dataset).
RAW_COLUMNS: tuple[str, ...] = (
    "time",
    "wind_speed",
    "wind_angle",
    "battery_voltage",
    "battery_current",
    "position_x",
    "position_y",
    "position_z",
    "orientation_x",
    "orientation_y",
    "orientation_z",
    "orientation_w",
    "velocity_x",
    "velocity_y",
    "velocity_z",
    "angular_x",
    "angular_y",
    "angular_z",
    "linear_acceleration_x",
    "linear_acceleration_y",
    "linear_acceleration_z",
)
RAW_RENAME = {
    "time": "t_s",
    "wind_speed": "anemometer_speed_ms",
    "wind_angle": "anemometer_angle_deg",
    "battery_voltage": "voltage_v",
    "battery_current": "current_a",
    "position_x": "lon_deg",
    "position_y": "lat_deg",
    "position_z": "alt_m",
    "orientation_x": "qx",
    "orientation_y": "qy",
    "orientation_z": "qz",
    "orientation_w": "qw",
    "velocity_x": "vel_body_x_ms",
    "velocity_y": "vel_body_y_ms",
    "velocity_z": "vel_body_z_ms",
    "angular_x": "rate_x_rads",
    "angular_y": "rate_y_rads",
    "angular_z": "rate_z_rads",
    "linear_acceleration_x": "acc_x_ms2",
    "linear_acceleration_y": "acc_y_ms2",
    "linear_acceleration_z": "acc_z_ms2",
}
PARAMETER_COLUMNS = ("flight", "speed", "payload", "altitude", "date", "local_time", "route")

# WGS84 ellipsoid (NIMA TR8350.2, 3rd ed., 2000): semi-major axis and first eccentricity squared.
WGS84_A_M = 6378137.0
WGS84_E2 = 6.69437999014e-3


def route_kind(route: str) -> str:
    """``route`` for R1-R7, ``hover`` for H, ``ground`` for A1-A3 (dataset README)."""
    r = route.strip().upper()
    if r.startswith("R"):
        return "route"
    if r.startswith("H"):
        return "hover"
    if r.startswith("A"):
        return "ground"
    raise FlightFormatError(f"unknown route code {route!r} (expected R*, H or A*)")


def read_parameters(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Read parameters.csv into one row per flight.

    Columns: ``flight`` (int), ``route``, ``kind``, ``date``, ``local_time``, ``speed_ms``,
    ``payload_g``, ``altitude_m`` (float; NaN when the text is not a number), ``altitude_text``,
    ``altitude_varies`` (bool: the programmed altitude is a sequence such as ``25-50-100-25``).
    """
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    df.columns = [c.strip() for c in df.columns]
    missing = [c for c in PARAMETER_COLUMNS if c not in df.columns]
    if missing:
        raise FlightFormatError(f"{path}: missing columns {missing} (has {list(df.columns)})")
    df = df.apply(lambda s: s.str.strip())
    out = pd.DataFrame({"flight": pd.to_numeric(df["flight"], errors="raise").astype("int64")})
    if out["flight"].duplicated().any():
        dup = out.loc[out["flight"].duplicated(), "flight"].tolist()
        raise FlightFormatError(f"{path}: duplicate flight ids {dup}")
    out["route"] = df["route"]
    out["kind"] = [route_kind(r) for r in df["route"]]
    out["date"] = df["date"]
    out["local_time"] = df["local_time"]
    for src, dst in (("speed", "speed_ms"), ("payload", "payload_g")):
        vals = pd.to_numeric(df[src], errors="coerce")
        if vals.isna().any():
            bad = df.loc[vals.isna(), "flight"].tolist()
            raise FlightFormatError(f"{path}: non-numeric {src} for flights {bad}")
        out[dst] = vals.astype(float)
    out["altitude_m"] = pd.to_numeric(df["altitude"], errors="coerce").astype(float)
    out["altitude_text"] = df["altitude"]
    out["altitude_varies"] = out["altitude_m"].isna()
    return out.sort_values("flight", kind="stable").reset_index(drop=True)


def read_flight_csv(source: str | os.PathLike[str] | IO[bytes], flight: int) -> pd.DataFrame:
    """Read one flight CSV and return it with renamed columns plus ``flight``.

    Raises :class:`FlightFormatError` if columns are missing or a value is not numeric.
    """
    try:
        df = pd.read_csv(source, dtype=float)
    except ValueError as exc:
        raise FlightFormatError(f"flight {flight}: non-numeric value ({exc})") from exc
    missing = [c for c in RAW_COLUMNS if c not in df.columns]
    if missing:
        raise FlightFormatError(f"flight {flight}: missing columns {missing}")
    if len(df) < 2:
        raise FlightFormatError(f"flight {flight}: fewer than two samples")
    df = df.loc[:, list(RAW_COLUMNS)].rename(columns=RAW_RENAME)
    df.insert(0, "flight", np.int64(flight))
    return df


def iter_zip_flights(
    zip_path: str | os.PathLike[str], flights: list[int] | None = None
) -> Iterator[tuple[int, pd.DataFrame]]:
    """Yield ``(flight, raw DataFrame)`` for the members of flights.zip, in flight order."""
    members = flight_members(zip_path)
    wanted = sorted(members) if flights is None else list(flights)
    with zipfile.ZipFile(zip_path) as zf:
        for fid in wanted:
            if fid not in members:
                raise FlightFormatError(f"{zip_path}: no member for flight {fid}")
            with zf.open(members[fid]) as fh:
                yield fid, read_flight_csv(io.BytesIO(fh.read()), fid)


def flight_id_from_name(name: str) -> int:
    """Flight id from a member/file name ``.../<digits>.csv``."""
    m = MEMBER_PATTERN.search(str(name).replace(os.sep, "/"))
    if m is None:
        raise FlightFormatError(f"{name!r} is not a flight file name '<digits>.csv'")
    return int(m.group(1))


def local_enu(
    lon_deg: np.ndarray, lat_deg: np.ndarray, alt_m: np.ndarray, origin: tuple[float, float, float]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local east/north/up metres about ``origin = (lon0, lat0, alt0)``.

    Equirectangular projection on the WGS84 ellipsoid with the meridional radius M and the
    prime-vertical radius N evaluated at the origin: ``east = (N + h0) cos(lat0) dlon``,
    ``north = (M + h0) dlat``, ``up = alt - alt0``. Against the exact tangent-plane conversion
    the horizontal error is of order d^2 tan(lat0) / (2 R): below 1 cm for the sub-kilometre
    extents of this dataset (d = 500 m, lat0 = 40.5 deg: 1.7 cm at most; ~0.02 %).
    """
    lon0, lat0, alt0 = origin
    phi0 = np.radians(lat0)
    s2 = np.sin(phi0) ** 2
    w = np.sqrt(1.0 - WGS84_E2 * s2)
    n_radius = WGS84_A_M / w
    m_radius = WGS84_A_M * (1.0 - WGS84_E2) / w**3
    east = (n_radius + alt0) * np.cos(phi0) * np.radians(np.asarray(lon_deg) - lon0)
    north = (m_radius + alt0) * np.radians(np.asarray(lat_deg) - lat0)
    up = np.asarray(alt_m, dtype=float) - alt0
    return east, north, up


def energy_wh(t_s: np.ndarray, voltage_v: np.ndarray, current_a: np.ndarray) -> float:
    """Eq. (1) of Choi (2026): trapezoidal integral of V*I over time, in watt-hours."""
    t = np.asarray(t_s, dtype=float)
    p = np.asarray(voltage_v, dtype=float) * np.asarray(current_a, dtype=float)
    if t.shape != p.shape or t.ndim != 1:
        raise ValueError("t_s, voltage_v and current_a must be 1-D arrays of equal length")
    if t.size < 2:
        return 0.0
    return float(np.trapezoid(p, t) / J_PER_WH)


def quaternion_rotation(df: pd.DataFrame) -> Any:
    """Body -> ENU rotation from the scalar-last quaternion columns ``qx, qy, qz, qw``."""
    q = np.array(df[["qx", "qy", "qz", "qw"]], dtype=float)
    norm = np.linalg.norm(q, axis=1)
    if np.any(~np.isfinite(norm)) or np.any(norm < 0.5):
        raise FlightFormatError(
            f"flight {int(df['flight'].iloc[0])}: orientation quaternion missing or not unit"
        )
    from scipy.spatial.transform import Rotation  # ~0.2 s to import: only for the attitudes

    return Rotation.from_quat(q / norm[:, None])


def add_kinematics(df: pd.DataFrame) -> pd.DataFrame:
    """Add power, local ENU position, ENU velocity, ground speed and attitude angles.

    ``power_w = voltage_v * current_a``; ``east/north/up_m`` about the first sample;
    ``vel_east/north/up_ms`` = R(q) * body velocity; ``ground_speed_ms`` its horizontal norm;
    ``roll/pitch/yaw_deg`` (intrinsic Z-Y-X of the ENU quaternion); ``heading_deg`` = compass
    direction (clockwise from north) of the body +y (nose) axis.
    """
    out = df.copy()
    out["power_w"] = out["voltage_v"] * out["current_a"]
    first = out.iloc[0]
    e, n, u = local_enu(
        out["lon_deg"].to_numpy(),
        out["lat_deg"].to_numpy(),
        out["alt_m"].to_numpy(),
        (float(first["lon_deg"]), float(first["lat_deg"]), float(first["alt_m"])),
    )
    out["east_m"], out["north_m"], out["up_m"] = e, n, u
    rot = quaternion_rotation(out)
    v_body = np.array(out[["vel_body_x_ms", "vel_body_y_ms", "vel_body_z_ms"]], dtype=float)
    v_enu = rot.apply(v_body)
    out["vel_east_ms"], out["vel_north_ms"], out["vel_up_ms"] = v_enu.T
    out["ground_speed_ms"] = np.hypot(v_enu[:, 0], v_enu[:, 1])
    yaw, pitch, roll = rot.as_euler("ZYX", degrees=True).T
    out["roll_deg"], out["pitch_deg"], out["yaw_deg"] = roll, pitch, yaw
    nose = rot.apply(np.array([0.0, 1.0, 0.0]))
    out["heading_deg"] = np.degrees(np.arctan2(nose[:, 0], nose[:, 1])) % 360.0
    return out
