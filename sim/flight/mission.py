"""Missions and the trajectory generator that turns them into set-points.

A mission is compiled (:meth:`Mission.build`) into a :class:`Trajectory`: a sequence of
straight-line segments, each flown rest-to-rest with a trapezoidal speed profile (limited
acceleration, limited speed), plus holds.  ``Trajectory.sample_array(t)`` returns the
position, velocity and acceleration set-points (world ENU, m, m/s, m/s^2) and the phase
indices at an array of times (the runner samples blocks of control steps).

Phases (``PHASES``): ``idle_before`` (on the ground, motors off), ``takeoff`` (vertical to the
take-off height), ``climb`` (vertical to the mission altitude), ``accelerate`` / ``cruise`` /
``decelerate`` (the parts of a horizontal leg's speed profile), ``hover``, ``descend`` (vertical
to the landing-approach height), ``landing`` (final descent at landing speed until the runner's
land detector disarms the motors) and ``idle_after`` (on the ground after landing).

Conventions: ``altitude_m`` is the height of the vehicle's body origin above its resting
height on the ground; ``heading_deg`` is a compass heading (degrees clockwise from north), so
heading 0 flies along +y (north) and 90 along +x (east).  Yaw is held at 0 (nose east) for the
whole flight; the platform models have the same drag in all horizontal directions, so this
costs nothing in energy and avoids a yaw manoeuvre (PX4 would yaw towards the waypoint).

Default speeds and accelerations are PX4 v1.14 multicopter defaults: take-off speed
MPC_TKO_SPEED 1.5 m/s, take-off height MIS_TAKEOFF_ALT 2.5 m, climb MPC_Z_V_AUTO_UP 3 m/s,
descent MPC_Z_V_AUTO_DN 1.5 m/s, landing speed MPC_LAND_SPEED 0.7 m/s below MPC_LAND_ALT2 5 m,
horizontal acceleration MPC_ACC_HOR 3 m/s^2, vertical acceleration MPC_ACC_DOWN_MAX 3 m/s^2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from sim.flight.trajectory import (
    IDLE_AFTER,
    IDLE_BEFORE,
    LAND,
    PHASE_CODE,
    PHASES,
    TAKEOFF,
    FlightProfile,
    Trajectory,
    TrajectoryBuilder,
    positive,
    simplify_track,
)

__all__ = [
    "IDLE_AFTER",
    "IDLE_BEFORE",
    "LAND",
    "PHASES",
    "PHASE_CODE",
    "TAKEOFF",
    "FlightProfile",
    "HoverMission",
    "Mission",
    "StraightMission",
    "Trajectory",
    "TrajectoryBuilder",
    "WaypointMission",
    "simplify_track",
]


class Mission:
    """Base class: a mission compiles to a :class:`Trajectory` for a given ground clearance."""

    idle_after_s: float = 0.0

    def build(self, ground_clearance_m: float) -> Trajectory:  # pragma: no cover - abstract
        """Compile to a trajectory; ``ground_clearance_m`` is the resting body-origin height."""
        raise NotImplementedError


@dataclass(frozen=True)
class StraightMission(Mission):
    """The paper's mission: take off, climb, fly ``distance_m`` in a straight line, land.

    Args:
        distance_m: horizontal distance of the cruise leg (m), > 0 (paper: 5000).
        cruise_speed_ms: commanded ground speed (m/s), > 0.
        altitude_m: cruise height above the resting height (m), > 0.
        heading_deg: compass heading of the leg (degrees clockwise from north).
        idle_before_s, idle_after_s: time on the ground with motors off before/after (s).
        profile: speed/acceleration limits (:class:`FlightProfile`).
    """

    distance_m: float = 5000.0
    cruise_speed_ms: float = 10.0
    altitude_m: float = 50.0
    heading_deg: float = 0.0
    idle_before_s: float = 0.0
    idle_after_s: float = 0.0
    profile: FlightProfile = field(default_factory=FlightProfile)

    def __post_init__(self) -> None:
        positive("distance_m", self.distance_m)
        positive("cruise_speed_ms", self.cruise_speed_ms)
        positive("altitude_m", self.altitude_m)
        positive("idle_before_s", self.idle_before_s, allow_zero=True)
        positive("idle_after_s", self.idle_after_s, allow_zero=True)
        if not math.isfinite(float(self.heading_deg)):
            raise ValueError(f"heading_deg must be finite, got {self.heading_deg!r}")

    def build(self, ground_clearance_m: float) -> Trajectory:
        """Compile (see :class:`Mission`)."""
        z0 = float(ground_clearance_m)
        b = TrajectoryBuilder.start(self.profile, (0.0, 0.0), z0, self.idle_before_s)
        b.takeoff(z0, self.altitude_m)
        h = math.radians(self.heading_deg)
        z = z0 + self.altitude_m
        b.leg(
            (self.distance_m * math.sin(h), self.distance_m * math.cos(h), z),
            self.cruise_speed_ms,
            "cruise_end",
        )
        b.land(z0)
        return b.build(self.profile.land_speed_ms)


@dataclass(frozen=True)
class HoverMission(Mission):
    """Take off, climb to ``altitude_m``, hover for ``hover_s`` seconds, land.

    Args:
        altitude_m: hover height (m), > 0.
        hover_s: hover duration (s), > 0.
        idle_before_s, idle_after_s: ground time with motors off (s).
        profile: :class:`FlightProfile`.
    """

    altitude_m: float = 10.0
    hover_s: float = 30.0
    idle_before_s: float = 0.0
    idle_after_s: float = 0.0
    profile: FlightProfile = field(default_factory=FlightProfile)

    def __post_init__(self) -> None:
        positive("altitude_m", self.altitude_m)
        positive("hover_s", self.hover_s)
        positive("idle_before_s", self.idle_before_s, allow_zero=True)
        positive("idle_after_s", self.idle_after_s, allow_zero=True)

    def build(self, ground_clearance_m: float) -> Trajectory:
        """Compile (see :class:`Mission`)."""
        z0 = float(ground_clearance_m)
        b = TrajectoryBuilder.start(self.profile, (0.0, 0.0), z0, self.idle_before_s)
        b.takeoff(z0, self.altitude_m)
        b.hold(self.hover_s, PHASE_CODE["hover"], "hover")
        b.land(z0)
        return b.build(self.profile.land_speed_ms)


@dataclass(frozen=True)
class WaypointMission(Mission):
    """A route in local ENU metres, flown at a commanded ground speed.

    The vehicle starts on the ground at the first waypoint, takes off vertically to
    ``altitudes_m[0]``, flies straight 3-D legs to each following waypoint at that waypoint's
    altitude (ground speed ``cruise_speed_ms``; the climb rate along a leg is limited to the
    profile's climb/descent speed), stopping at each waypoint, optionally hovers there, then
    descends and lands at the last waypoint.  To return home, repeat the first waypoint last.

    Args:
        waypoints_enu_m: sequence of (east, north) or (east, north, up) points; a third
            coordinate is ignored (altitudes come from ``altitudes_m``).  At least 2 points.
        cruise_speed_ms: commanded ground speed (m/s).
        altitudes_m: one altitude per waypoint (m above the resting height), or one number.
        idle_before_s, idle_after_s: ground time with motors off before/after (s).
        hover_at_waypoints_s: hover time at each intermediate waypoint (s).
        profile: :class:`FlightProfile`.
    """

    waypoints_enu_m: tuple[tuple[float, ...], ...] = ()
    cruise_speed_ms: float = 10.0
    altitudes_m: float | tuple[float, ...] = 50.0
    idle_before_s: float = 0.0
    idle_after_s: float = 0.0
    hover_at_waypoints_s: float = 0.0
    profile: FlightProfile = field(default_factory=FlightProfile)

    def __post_init__(self) -> None:
        wps = tuple(tuple(float(c) for c in w) for w in self.waypoints_enu_m)
        if len(wps) < 2:
            raise ValueError(f"WaypointMission needs at least 2 waypoints, got {len(wps)}")
        for i, w in enumerate(wps):
            if len(w) not in (2, 3) or not all(math.isfinite(c) for c in w):
                raise ValueError(f"waypoint {i} must be 2 or 3 finite numbers, got {w}")
        object.__setattr__(self, "waypoints_enu_m", wps)
        alts = self.altitudes_m
        if isinstance(alts, int | float):
            alts = (float(alts),) * len(wps)
        alts = tuple(float(a) for a in alts)
        if len(alts) != len(wps):
            raise ValueError(
                f"altitudes_m has {len(alts)} entries but there are {len(wps)} waypoints"
            )
        for i, a in enumerate(alts):
            positive(f"altitudes_m[{i}]", a)
        object.__setattr__(self, "altitudes_m", alts)
        positive("cruise_speed_ms", self.cruise_speed_ms)
        positive("idle_before_s", self.idle_before_s, allow_zero=True)
        positive("idle_after_s", self.idle_after_s, allow_zero=True)
        positive("hover_at_waypoints_s", self.hover_at_waypoints_s, allow_zero=True)

    @classmethod
    def from_track(
        cls,
        east_m: Sequence[float],
        north_m: Sequence[float],
        up_m: Sequence[float],
        cruise_speed_ms: float,
        tolerance_m: float = 5.0,
        min_altitude_m: float = 1.0,
        **kwargs: object,
    ) -> WaypointMission:
        """Waypoints that reproduce a recorded track (e.g. a Rodrigues flight in local ENU).

        The airborne track (points at least ``min_altitude_m`` above the first point's
        height) is simplified with the Ramer-Douglas-Peucker algorithm in 3-D, so every track
        point lies within ``tolerance_m`` of the waypoint polyline; the waypoint altitudes
        are the track heights above the first point.  The first and last waypoints are moved
        to the take-off and landing positions.  ``kwargs`` go to the constructor
        (``idle_before_s``, ``idle_after_s``, ``hover_at_waypoints_s``, ``profile``).

        Raises:
            ValueError: arrays of different length, fewer than 2 airborne points, or a
                non-positive tolerance.
        """
        e = np.asarray(east_m, dtype=float)
        n = np.asarray(north_m, dtype=float)
        u = np.asarray(up_m, dtype=float)
        if not (e.shape == n.shape == u.shape) or e.ndim != 1 or len(e) < 2:
            raise ValueError("east_m, north_m and up_m must be 1-D arrays of equal length >= 2")
        if not np.all(np.isfinite(e) & np.isfinite(n) & np.isfinite(u)):
            raise ValueError("track coordinates must be finite")
        positive("tolerance_m", tolerance_m)
        h = u - u[0]
        air = np.flatnonzero(h >= min_altitude_m)
        if len(air) < 2:
            raise ValueError(f"track has fewer than 2 points above {min_altitude_m} m")
        sel = air[0] + simplify_track(np.column_stack([e, n, h])[air[0] : air[-1] + 1], tolerance_m)
        wps = [(float(e[k]), float(n[k])) for k in sel]
        alts = [max(float(h[k]), min_altitude_m) for k in sel]
        wps[0] = (float(e[0]), float(n[0]))
        wps[-1] = (float(e[-1]), float(n[-1]))
        return cls(
            waypoints_enu_m=tuple(wps),
            cruise_speed_ms=cruise_speed_ms,
            altitudes_m=tuple(alts),
            **kwargs,  # type: ignore[arg-type]
        )

    def build(self, ground_clearance_m: float) -> Trajectory:
        """Compile (see :class:`Mission`)."""
        z0 = float(ground_clearance_m)
        wps = self.waypoints_enu_m
        alts = self.altitudes_m
        b = TrajectoryBuilder.start(self.profile, wps[0], z0, self.idle_before_s)
        b.takeoff(z0, alts[0])
        for i in range(1, len(wps)):
            b.leg((wps[i][0], wps[i][1], z0 + alts[i]), self.cruise_speed_ms, f"waypoint {i}")
            if self.hover_at_waypoints_s > 0 and i < len(wps) - 1:
                b.hold(self.hover_at_waypoints_s, PHASE_CODE["hover"], f"hover at waypoint {i}")
        b.land(z0)
        return b.build(self.profile.land_speed_ms)
