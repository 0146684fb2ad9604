"""Per-flight quality-control flags. Flights are flagged, never dropped.

Flag names (joined with ``;`` in ``flight_summary.csv``):

- ``sample_gap``: a gap in ``t_s`` longer than ``max_sample_gap_s``.
- ``time_not_increasing``: a repeated or decreasing time stamp.
- ``missing_values``: a NaN in any logged column.
- ``negative_current``: current below ``-negative_current_tolerance_a`` (sensor offset/sign).
- ``voltage_out_of_range`` / ``voltage_jump``: voltage outside ``voltage_range_v`` or a step
  between consecutive samples larger than ``max_voltage_step_v``.
- ``current_out_of_range``: current above ``max_current_a``.
- ``gps_jump``: a horizontal GPS step longer than ``max_gps_step_m`` between consecutive samples.
- ``gps_static``: the GPS position never changes (no usable track).
- ``altitude_varies``: the programmed altitude changes during cruise (e.g. ``25-50-100-25``).
- ``start_time_mislogged``: flights whose start time in parameters.csv is known to be wrong.
- ``log_starts_airborne`` / ``log_ends_airborne``: the log misses the take-off / landing.
- ``no_cruise``: a route flight in which the cruise speed was never reached.
- ``motors_never_on``: the power never exceeds the motors-on threshold (nothing but the logger).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from sim.data.flights import RAW_RENAME, RAW_COLUMNS
from sim.data.phases import Segmentation


@dataclass(frozen=True)
class QCParams:
    """Thresholds of the QC checks (config ``data.qc``)."""

    max_sample_gap_s: float
    negative_current_tolerance_a: float
    voltage_range_v: tuple[float, float]
    max_voltage_step_v: float
    max_current_a: float
    max_gps_step_m: float
    mislogged_start_flights: tuple[int, ...]

    @classmethod
    def from_mapping(cls, cfg: Mapping[str, Any]) -> QCParams:
        """Build from the ``data.qc`` mapping."""
        lo, hi = (float(v) for v in cfg["voltage_range_v"])
        if not lo < hi:
            raise ValueError(f"data.qc.voltage_range_v must be increasing, got {[lo, hi]}")
        return cls(
            max_sample_gap_s=float(cfg["max_sample_gap_s"]),
            negative_current_tolerance_a=float(cfg["negative_current_tolerance_a"]),
            voltage_range_v=(lo, hi),
            max_voltage_step_v=float(cfg["max_voltage_step_v"]),
            max_current_a=float(cfg["max_current_a"]),
            max_gps_step_m=float(cfg["max_gps_step_m"]),
            mislogged_start_flights=tuple(int(f) for f in cfg["mislogged_start_flights"]),
        )


def qc_flags(
    df: pd.DataFrame,
    seg: Segmentation,
    params: QCParams,
    *,
    kind: str,
    altitude_varies: bool,
) -> list[str]:
    """QC flag names for one flight (``df`` with kinematics added), in a fixed order."""
    flags: list[str] = []
    t = df["t_s"].to_numpy(dtype=float)
    dt = np.diff(t)
    if dt.size and np.nanmax(dt) > params.max_sample_gap_s:
        flags.append("sample_gap")
    if dt.size and np.any(dt <= 0):
        flags.append("time_not_increasing")
    logged = [RAW_RENAME[c] for c in RAW_COLUMNS]
    if df[logged].isna().to_numpy().any():
        flags.append("missing_values")
    v = df["voltage_v"].to_numpy(dtype=float)
    i = df["current_a"].to_numpy(dtype=float)
    if np.nanmin(i) < -params.negative_current_tolerance_a:
        flags.append("negative_current")
    lo, hi = params.voltage_range_v
    if np.nanmin(v) < lo or np.nanmax(v) > hi:
        flags.append("voltage_out_of_range")
    if v.size > 1 and np.nanmax(np.abs(np.diff(v))) > params.max_voltage_step_v:
        flags.append("voltage_jump")
    if np.nanmax(i) > params.max_current_a:
        flags.append("current_out_of_range")
    step = np.hypot(np.diff(df["east_m"].to_numpy()), np.diff(df["north_m"].to_numpy()))
    if step.size and np.nanmax(step) > params.max_gps_step_m:
        flags.append("gps_jump")
    if step.size and np.nanmax(step) == 0.0:
        flags.append("gps_static")
    if altitude_varies:
        flags.append("altitude_varies")
    if int(df["flight"].iloc[0]) in params.mislogged_start_flights:
        flags.append("start_time_mislogged")
    if seg.airborne is not None:
        if seg.airborne[0] == 0:
            flags.append("log_starts_airborne")
        if seg.airborne[1] == len(t) - 1:
            flags.append("log_ends_airborne")
    if kind == "route" and seg.cruise is None:
        flags.append("no_cruise")
    if np.all(seg.phase == "idle"):
        flags.append("motors_never_on")
    return flags
