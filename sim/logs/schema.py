"""One tidy flight-log schema for every autopilot format (PX4 ULog, ArduPilot DataFlash, MAVLink
telemetry, the Rodrigues CSVs).

A :class:`FlightLog` is one flight's samples on one time base plus what the adapter learned
about the log. ``samples`` columns (SI units; optional ones may be all-NaN):

- ``t_s`` (s): time since the first sample of the log, strictly increasing;
- ``voltage_v``, ``current_a`` (V, A): battery voltage and current (positive = discharge);
  ``power_w`` (W) = ``voltage_v * current_a``;
- ``lat_deg``, ``lon_deg``, ``alt_m``: position (GPS or the autopilot's estimate; altitude
  above sea level); ``east_m``, ``north_m``, ``up_m`` (m): local tangent plane (ENU) about the
  first valid position (``up_m`` from the autopilot's local estimate where logged);
- ``vel_east_ms``, ``vel_north_ms``, ``vel_up_ms`` (m/s): ground velocity, ENU;
- ``qx``, ``qy``, ``qz``, ``qw``: attitude, scalar-last unit quaternion, body FLU (x forward =
  nose, y left, z up = thrust axis) -> ENU world;
- ``wind_east_ms``, ``wind_north_ms`` (m/s): the air's velocity (anemometer-derived or the
  autopilot's wind estimate); NaN when not logged;
- ``mode``: flight-mode name or number as text (``""`` when not logged); ``armed``: 1.0
  armed, 0.0 disarmed, NaN unknown.

Per-motor outputs, where logged, are ``motor_<i>`` (normalised 0..1 command) columns.
``meta`` holds the adapter's facts: ``format``, ``vehicle_type`` (``multirotor``,
``fixed_wing``, ``rover``, ``other``, ``unknown``), ``firmware``, ``current_scope``
(``battery``: the whole vehicle's current; ``esc``: the sum of the ESCs' currents, i.e. without
the avionics), ``message_rates_hz`` and the autopilot parameters that matter
(``battery_capacity_ah``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

__all__ = [
    "COLUMNS",
    "REQUIRED",
    "VEHICLE_TYPES",
    "FlightLog",
    "LogError",
    "check_samples",
]

COLUMNS: tuple[str, ...] = (
    "t_s",
    "voltage_v",
    "current_a",
    "power_w",
    "lat_deg",
    "lon_deg",
    "alt_m",
    "east_m",
    "north_m",
    "up_m",
    "vel_east_ms",
    "vel_north_ms",
    "vel_up_ms",
    "qx",
    "qy",
    "qz",
    "qw",
    "wind_east_ms",
    "wind_north_ms",
    "mode",
    "armed",
)
#: Columns that must hold finite values somewhere for a log to be calibrated on.
REQUIRED: tuple[str, ...] = (
    "t_s",
    "voltage_v",
    "current_a",
    "up_m",
    "vel_east_ms",
    "vel_north_ms",
    "vel_up_ms",
    "qx",
    "qy",
    "qz",
    "qw",
)
VEHICLE_TYPES: tuple[str, ...] = ("multirotor", "fixed_wing", "rover", "other", "unknown")


class LogError(ValueError):
    """A flight log cannot be used; the message is one line naming the file and the reason."""


@dataclass
class FlightLog:
    """One flight in the tidy schema (module docstring)."""

    name: str
    path: str
    samples: pd.DataFrame
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def duration_s(self) -> float:
        """Time covered by the samples (s)."""
        t = self.samples["t_s"].to_numpy(float)
        return float(t[-1] - t[0]) if len(t) > 1 else 0.0


def check_samples(df: pd.DataFrame, path: str | Path) -> pd.DataFrame:
    """``df`` with every schema column present (absent optional ones NaN / ``""``) and in
    schema order, extra columns (``motor_<i>``) after them.

    Raises:
        LogError: a required column missing or without any finite value, fewer than 2 samples,
            or time stamps that do not increase.
    """
    out = df.copy()
    for c in COLUMNS:
        if c not in out.columns:
            out[c] = "" if c == "mode" else np.nan
    if len(out) < 2:
        raise LogError(f"{path}: fewer than 2 samples")
    empty = [c for c in REQUIRED if not np.isfinite(out[c].to_numpy(float)).any()]
    if "current_a" in empty:
        raise LogError(f"{path}: no battery current in the log (every sample is missing)")
    if empty:
        raise LogError(f"{path}: no usable {', '.join(empty)} in the log")
    t = out["t_s"].to_numpy(float)
    if not np.all(np.diff(t) > 0):
        raise LogError(f"{path}: time stamps do not increase")
    out["power_w"] = out["voltage_v"].to_numpy(float) * out["current_a"].to_numpy(float)
    out["mode"] = out["mode"].fillna("").astype(str)
    extra = [c for c in out.columns if c not in COLUMNS]
    return out[[*COLUMNS, *extra]].reset_index(drop=True)


def meta_value(meta: Mapping[str, Any], key: str, default: Any = None) -> Any:
    """``meta[key]`` or ``default``."""
    return meta.get(key, default)
