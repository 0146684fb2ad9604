"""Replays and plans of recorded Rodrigues et al. (2021) route flights for the closed loop.

Both fly the flight's route (:class:`~sim.experiments.exp1.delivery_mission.Route`): the
cruise-phase GPS track (local ENU, ``sim.data``) simplified by 3-D Ramer-Douglas-Peucker
(``tolerance_m``), whose first and last points are replaced by the take-off and landing points,
at the programmed cruise speed. They differ in what they are told:

- **replay** (:func:`build_replay`): the log's timing (phase durations, so the airborne time
  matches the log's), the recorded waypoint heights and the flight's mean measured wind;
- **plan** (:func:`build_plan`): what a planner knows before take-off: the route, the programmed
  altitude (recorded heights only where the programmed altitude varies), the payload, and the
  timing the autopilot is expected to take (:mod:`sim.experiments.exp1.autopilot`, learned on
  the training flights); the flight's mean wind is given or not (``with_wind``).

Environment: a constant wind vector, the site elevation (median GPS altitude on the ground), a
temperature from the flight's date and local time (:class:`sim.experiments.exp1.climate.Climate`;
the data set logs none) and a configured humidity. Ground time (motors idling, motors off) is not
flown; it is charged at the calibrated ground powers (measured durations in a replay, the
autopilot's medians in a plan).
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from sim.experiments.exp1.autopilot import AutopilotProfile, planned_timing
from sim.experiments.exp1.climate import Climate
from sim.experiments.exp1.delivery_mission import (
    DeliveryMission,
    PhaseTiming,
    Route,
    mission_from_timing,
)
from sim.flight.trajectory import simplify_track
from sim.physics.atmosphere import Environment

__all__ = [
    "FlightReplay",
    "ReplayParams",
    "build_plan",
    "build_replay",
    "flight_environment",
    "flight_route",
    "flight_seed",
    "logged_timing",
]

_AIRBORNE = ("takeoff", "hover_start", "cruise", "hover_end", "landing")
_NEED = ["t_s", "east_m", "north_m", "height_m", "alt_m", "phase"]


@dataclass(frozen=True)
class ReplayParams:
    """Settings of the replay/plan construction (``config.yaml: exp1.replay``).

    Attributes:
        tolerance_m: RDP tolerance of the cruise-track simplification (m).
        horizontal_accel_ms2: horizontal acceleration of the legs (m/s^2).
        vertical_accel_ms2: vertical acceleration of climb and descent (m/s^2).
        idle_after_s: motors-off time logged after touchdown (s), so the simulated log has a
            ground tail for the phase segmentation (its energy is not counted).
        cruise_speed_fraction: cruise detection threshold of the data layer (fraction of the
            programmed speed), used to subtract the acceleration time from the hover holds.
        relative_humidity_pct: ambient humidity (not logged in the data set).
        min_altitude_m: lowest waypoint altitude (m).
        climate: the flights' temperature model.
    """

    tolerance_m: float = 5.0
    horizontal_accel_ms2: float = 2.0
    vertical_accel_ms2: float = 3.0
    idle_after_s: float = 2.0
    cruise_speed_fraction: float = 0.8
    relative_humidity_pct: float = 50.0
    min_altitude_m: float = 1.0
    climate: Climate = field(default_factory=Climate)

    @classmethod
    def from_mapping(
        cls, cfg: dict[str, Any], cruise_speed_fraction: float | None = None
    ) -> ReplayParams:
        """From ``exp1.replay`` (with its ``climate`` block); unknown keys raise ``ValueError``.

        ``cruise_speed_fraction`` comes from the data layer's phase settings
        (``data.phases.cruise_speed_fraction``) so that it has one home.
        """
        allowed = set(cls.__dataclass_fields__) - {"cruise_speed_fraction"}
        unknown = set(cfg) - allowed
        if unknown:
            raise ValueError(f"unknown exp1.replay key(s): {sorted(unknown)}")
        kw: dict[str, Any] = {k: float(v) for k, v in cfg.items() if k != "climate"}
        kw["climate"] = Climate.from_mapping(cfg.get("climate") or {})
        if cruise_speed_fraction is not None:
            kw["cruise_speed_fraction"] = float(cruise_speed_fraction)
        return cls(**kw)

    @classmethod
    def from_config(cls, replay: dict[str, Any], phases: dict[str, Any]) -> ReplayParams:
        """From the config sections ``exp1.replay`` and ``data.phases``: the cruise-detection
        threshold is the data layer's (``data.phases.cruise_speed_fraction``)."""
        return cls.from_mapping(replay, phases["cruise_speed_fraction"])


@dataclass(frozen=True)
class FlightReplay:
    """Everything the simulator needs to fly one flight, plus what it was built from.

    Attributes:
        flight: flight id; ``payload_kg``; ``mission`` (:class:`DeliveryMission`);
        environment: constant wind, site elevation, temperature/humidity;
        seed: deterministic seed from the flight id (:func:`flight_seed`);
        ground_s, idle_s: time with motors idling / off on the ground (s), charged at the
            calibrated ground powers;
        timing: the phase timing the mission was sized to, and its diagnostics;
        mode: ``"replay"`` or ``"plan"``.
    """

    flight: int
    payload_kg: float
    mission: DeliveryMission
    environment: Environment
    seed: int
    ground_s: float
    idle_s: float
    timing: dict[str, float] = field(default_factory=dict)
    mode: str = "replay"


def flight_seed(flight: int, base_seed: int = 0) -> int:
    """Seed derived from the flight id (CRC32 of ``"exp1:<base>:<flight>"``), not run order."""
    return zlib.crc32(f"exp1:{int(base_seed)}:{int(flight)}".encode())


def _check(samples: pd.DataFrame, flight: int) -> np.ndarray:
    missing = [c for c in _NEED if c not in samples.columns]
    if missing:
        raise ValueError(f"flight {flight}: samples lack column(s) {missing}")
    ph = samples["phase"].astype(str).to_numpy()
    absent = [name for name in ("takeoff", "cruise", "landing") if not np.any(ph == name)]
    if absent:
        raise ValueError(f"flight {flight}: no {', '.join(absent)} phase; cannot replay it")
    return ph


def flight_route(samples: pd.DataFrame, flight: int, tolerance_m: float, min_alt_m: float) -> Route:
    """The flight's route: take-off point, simplified cruise track, landing point (recorded
    heights above the take-off ground, floored at ``min_alt_m``)."""
    ph = _check(samples, flight)
    e = samples["east_m"].to_numpy(float)
    n = samples["north_m"].to_numpy(float)
    h = samples["height_m"].to_numpy(float)
    i_air = np.flatnonzero(np.isin(ph, _AIRBORNE))
    i0, i1 = int(i_air[0]), int(i_air[-1])
    cr = np.flatnonzero(ph == "cruise")
    c0, c1 = int(cr[0]), int(cr[-1])
    pts = np.column_stack([e[c0 : c1 + 1], n[c0 : c1 + 1], h[c0 : c1 + 1]])
    keep = simplify_track(pts, tolerance_m)
    # the first and last kept points (where the vehicle reaches / leaves cruise speed) are
    # replaced by the take-off and landing points: the legs start and end there
    wps = [(float(e[i0]), float(n[i0]))]
    wps += [(float(pts[k, 0]), float(pts[k, 1])) for k in keep[1:-1]]
    wps.append((float(e[i1]), float(n[i1])))
    alts = [max(float(pts[k, 2]), min_alt_m) for k in keep]
    return Route(tuple(wps), tuple(alts))


def logged_timing(samples: pd.DataFrame, row: dict[str, Any]) -> PhaseTiming:
    """The phase timing the log records (durations and height changes)."""
    flight = int(row["flight"])
    ph = _check(samples, flight)
    t = samples["t_s"].to_numpy(float)
    h = samples["height_m"].to_numpy(float)
    i_air = np.flatnonzero(np.isin(ph, _AIRBORNE))
    i0, i1 = int(i_air[0]), int(i_air[-1])
    cr = np.flatnonzero(ph == "cruise")
    c0, c1 = int(cr[0]), int(cr[-1])
    to, ld = ph == "takeoff", ph == "landing"
    return PhaseTiming(
        takeoff_s=float(t[to][-1] - t[to][0]),
        landing_s=float(t[ld][-1] - t[ld][0]),
        takeoff_height_m=float(h[to][-1] - h[to][0]),
        landing_height_m=float(h[ld][0] - h[ld][-1]),
        pre_cruise_s=float(t[c0] - t[i0]),
        post_cruise_s=float(t[i1] - t[c1]),
        ground_s=_dur(row, "ground_duration_s"),
        idle_s=_dur(row, "idle_duration_s"),
        cruise_s=float(t[c1] - t[c0]),
    )


def _dur(row: dict[str, Any], col: str) -> float:
    v = float(row.get(col, 0.0))
    return v if math.isfinite(v) else 0.0


def flight_environment(
    samples: pd.DataFrame, row: Mapping[str, Any], p: ReplayParams, wind: bool
) -> Environment:
    """The flight's environment: climatological temperature at its date and local time, the
    mean measured wind (calm if not ``wind``) and the site elevation of its ground phases."""
    ph = samples["phase"].astype(str).to_numpy()
    site = samples["alt_m"].to_numpy(float)[(ph == "ground") | (ph == "idle")]
    w = (float(row["wind_east_ms"]), float(row["wind_north_ms"]), 0.0) if wind else (0.0,) * 3
    if not all(math.isfinite(x) for x in w):
        raise ValueError(f"flight {int(row['flight'])}: ambient wind is missing in the summary")
    return Environment(
        temperature_c=p.climate.temperature(row.get("date", ""), row.get("local_time", "12:00")),
        relative_humidity_pct=p.relative_humidity_pct,
        wind_enu_ms=w,
        site_elevation_m=float(np.median(site)) if len(site) else 0.0,
    )


def _speed(row: dict[str, Any]) -> float:
    speed = float(row["speed_ms"])
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(
            f"flight {int(row['flight'])}: programmed speed must be > 0, got {speed!r}"
        )
    return speed


def _make(samples, row, p, route, timing, base_seed, mode, wind) -> FlightReplay:
    speed = _speed(row)
    mission, diag = mission_from_timing(
        route, speed, timing, p.horizontal_accel_ms2, p.vertical_accel_ms2,
        p.cruise_speed_fraction, p.idle_after_s,
    )  # fmt: skip
    info = {
        "takeoff_s": timing.takeoff_s,
        "landing_s": timing.landing_s,
        "pre_cruise_s": timing.pre_cruise_s,
        "post_cruise_s": timing.post_cruise_s,
        **diag,
    }
    flight = int(row["flight"])
    return FlightReplay(
        flight=flight,
        payload_kg=float(row["payload_g"]) / 1000.0,
        mission=mission,
        environment=flight_environment(samples, row, p, wind),
        seed=flight_seed(flight, base_seed),
        ground_s=timing.ground_s,
        idle_s=timing.idle_s,
        timing=info,
        mode=mode,
    )


def build_replay(
    samples: pd.DataFrame,
    summary_row: pd.Series | dict[str, Any],
    params: ReplayParams | None = None,
    base_seed: int = 0,
) -> FlightReplay:
    """The replay of one route flight: its route, its logged timing and its mean wind.

    Args:
        samples: the flight's rows of ``flights.parquet`` (columns ``t_s, east_m, north_m,
            height_m, alt_m, phase``), in time order.
        summary_row: its row of ``flight_summary.csv`` (``flight, speed_ms, payload_g,
            wind_east_ms, wind_north_ms, ground_duration_s, idle_duration_s, date,
            local_time``).
        params: :class:`ReplayParams`.
        base_seed: mixed into :func:`flight_seed`.

    Raises:
        ValueError: the flight lacks a take-off, cruise or landing phase, or a needed column.
    """
    p = params or ReplayParams()
    row = dict(summary_row)
    route = flight_route(samples, int(row["flight"]), p.tolerance_m, p.min_altitude_m)
    timing = logged_timing(samples, row)
    rep = _make(samples, row, p, route, timing, base_seed, "replay", wind=True)
    rep.timing["airborne_real_s"] = (
        timing.pre_cruise_s + float(timing.cruise_s) + timing.post_cruise_s
    )
    rep.timing["cruise_real_s"] = float(timing.cruise_s)
    return rep


def build_plan(
    samples: pd.DataFrame,
    summary_row: pd.Series | dict[str, Any],
    autopilot: AutopilotProfile,
    params: ReplayParams | None = None,
    base_seed: int = 0,
    with_wind: bool = True,
) -> FlightReplay:
    """The plan of one route flight: route, programmed altitude and speed, payload, and the
    autopilot's expected timing; the mean measured wind only if ``with_wind``.

    The samples are read only for the route (the waypoints a planner is given) and the site
    elevation, never for timing.
    """
    p = params or ReplayParams()
    row = dict(summary_row)
    route = flight_route(samples, int(row["flight"]), p.tolerance_m, p.min_altitude_m)
    alt = float(row.get("altitude_m", math.nan))
    if math.isfinite(alt) and alt > 0:
        route = Route(route.waypoints_enu_m, (alt,) * len(route.waypoints_enu_m))
    speed = _speed(row)
    pt = planned_timing(autopilot, max(route.altitudes_m[0], p.min_altitude_m), speed)
    h0, h1 = route.altitudes_m[0], route.altitudes_m[-1]
    pt_land = planned_timing(autopilot, max(h1, p.min_altitude_m), speed)
    timing = PhaseTiming(
        takeoff_s=pt["takeoff_s"],
        landing_s=pt_land["landing_s"],
        takeoff_height_m=h0,
        landing_height_m=h1,
        pre_cruise_s=pt["takeoff_s"] + pt["hover_start_s"],
        post_cruise_s=pt_land["hover_end_s"] + pt_land["landing_s"],
        ground_s=pt["ground_s"],
        idle_s=pt["idle_s"],
        corner_hold_s=pt["corner_hold_s"],
    )
    return _make(samples, row, p, route, timing, base_seed, "plan", wind=with_wind)
