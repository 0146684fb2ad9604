"""The mission of an M100 delivery flight, built from a route and its phase timing.

:class:`DeliveryMission` flies what the Rodrigues et al. (2021) flights flew: a vertical climb,
a hover, rest-to-rest legs through the route's waypoints with a stop at each corner, a hover, a
vertical descent and the landing. :func:`mission_from_timing` sizes its climb and descent speeds
and its holds from phase durations, the logged ones (replay mode,
:func:`sim.experiments.exp1.replay.build_replay`) or the ones the autopilot is expected to take
(planning mode, :func:`sim.experiments.exp1.replay.build_plan` with
:mod:`sim.experiments.exp1.autopilot`):

- climb and descent speeds: those for which a rest-to-rest vertical profile covers the height
  change of the take-off (landing) phase in its duration;
- corner holds: given (planning), or sized so the legs take the real cruise time (replay);
- hover holds: the rest of the time from the start of take-off to the start of cruise that the
  climb and the acceleration to the cruise-detection speed do not account for (and likewise
  after cruise, less the runner's land detection time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim.flight.mission import FlightProfile, Mission
from sim.flight.runner import SimConfig
from sim.flight.trajectory import LAND, PHASE_CODE, TAKEOFF, Trajectory, TrajectoryBuilder

__all__ = ["DeliveryMission", "PhaseTiming", "Route", "mission_from_timing"]


@dataclass(frozen=True)
class DeliveryMission(Mission):
    """Climb, hover, rest-to-rest legs through waypoints, hover, descend, land.

    Args:
        waypoints_enu_m: (east, north) points; the first is the take-off, the last the landing
            point.
        altitudes_m: one height per waypoint (m above the resting height).
        cruise_speed_ms: commanded ground speed of the legs.
        climb_speed_ms, descent_speed_ms: vertical speeds of the take-off climb and of the
            descent, flown as one rest-to-rest segment each (the M100 lands at one speed).
        hover_start_s, hover_end_s: holds at the top of the climb and before the descent.
        corner_hold_s: hold at each intermediate waypoint (stop and turn).
        horizontal_accel_ms2, vertical_accel_ms2: profile limits.
    """

    waypoints_enu_m: tuple[tuple[float, float], ...] = ()
    altitudes_m: tuple[float, ...] = ()
    cruise_speed_ms: float = 10.0
    climb_speed_ms: float = 3.0
    descent_speed_ms: float = 1.5
    hover_start_s: float = 0.0
    hover_end_s: float = 0.0
    corner_hold_s: float = 0.0
    horizontal_accel_ms2: float = 3.0
    vertical_accel_ms2: float = 3.0
    idle_before_s: float = 0.0
    idle_after_s: float = 0.0

    def __post_init__(self) -> None:
        if len(self.waypoints_enu_m) < 2 or len(self.altitudes_m) != len(self.waypoints_enu_m):
            raise ValueError(
                "DeliveryMission needs >= 2 waypoints and one altitude per waypoint, got "
                f"{len(self.waypoints_enu_m)} waypoints and {len(self.altitudes_m)} altitudes"
            )
        for name in (
            "cruise_speed_ms",
            "climb_speed_ms",
            "descent_speed_ms",
            "horizontal_accel_ms2",
            "vertical_accel_ms2",
        ):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"DeliveryMission.{name} must be finite and > 0, got {v!r}")
        holds = ("hover_start_s", "hover_end_s", "corner_hold_s", "idle_before_s", "idle_after_s")
        for name in holds:
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"DeliveryMission.{name} must be finite and >= 0, got {v!r}")
        if any(not (math.isfinite(a) and a > 0) for a in self.altitudes_m):
            raise ValueError(f"DeliveryMission altitudes must be > 0, got {self.altitudes_m}")

    @property
    def profile(self) -> FlightProfile:
        """The equivalent :class:`FlightProfile` (used by the trajectory builder)."""
        return FlightProfile(
            takeoff_speed_ms=self.climb_speed_ms,
            takeoff_height_m=self.altitudes_m[0],
            climb_speed_ms=self.climb_speed_ms,
            descent_speed_ms=self.descent_speed_ms,
            land_speed_ms=self.descent_speed_ms,
            land_height_m=self.altitudes_m[-1],
            horizontal_accel_ms2=self.horizontal_accel_ms2,
            vertical_accel_ms2=self.vertical_accel_ms2,
        )

    def build(self, ground_clearance_m: float) -> Trajectory:
        """Compile to a trajectory (see :class:`sim.flight.mission.Mission`)."""
        z0 = float(ground_clearance_m)
        wps, alts = self.waypoints_enu_m, self.altitudes_m
        b = TrajectoryBuilder.start(self.profile, wps[0], z0, self.idle_before_s)
        b.add(
            (wps[0][0], wps[0][1], z0 + alts[0]),
            self.climb_speed_ms,
            self.vertical_accel_ms2,
            TAKEOFF,
            "takeoff",
        )
        if self.hover_start_s > 0:
            b.hold(self.hover_start_s, PHASE_CODE["hover"], "hover_start")
        for i in range(1, len(wps)):
            b.leg((wps[i][0], wps[i][1], z0 + alts[i]), self.cruise_speed_ms, f"waypoint {i}")
            if self.corner_hold_s > 0 and i < len(wps) - 1:
                b.hold(self.corner_hold_s, PHASE_CODE["hover"], f"corner {i}")
        if self.hover_end_s > 0:
            b.hold(self.hover_end_s, PHASE_CODE["hover"], "hover_end")
        x, y, _ = b.p
        b.add((x, y, z0), self.descent_speed_ms, self.vertical_accel_ms2, LAND, "land")
        return b.build(self.descent_speed_ms)


@dataclass(frozen=True)
class Route:
    """Waypoints (east, north) in m and one height above take-off ground per waypoint; the first
    is the take-off point, the last the landing point."""

    waypoints_enu_m: tuple[tuple[float, float], ...]
    altitudes_m: tuple[float, ...]

    def leg_lengths_m(self) -> list[float]:
        """3-D length of each leg."""
        w, a = self.waypoints_enu_m, self.altitudes_m
        return [math.dist((*w[i], a[i]), (*w[i + 1], a[i + 1])) for i in range(len(w) - 1)]


@dataclass(frozen=True)
class PhaseTiming:
    """Phase durations (s) and heights (m) a mission is sized to (module docstring).

    ``cruise_s`` (the real cruise duration) sizes the corner holds when ``corner_hold_s`` is
    None; ``ground_s`` / ``idle_s`` are the motors-idling / motors-off times on the ground.
    """

    takeoff_s: float
    landing_s: float
    takeoff_height_m: float
    landing_height_m: float
    pre_cruise_s: float
    post_cruise_s: float
    ground_s: float
    idle_s: float
    cruise_s: float | None = None
    corner_hold_s: float | None = None


def _trapezoid_time(dist: float, vmax: float, amax: float) -> float:
    """Rest-to-rest time over ``dist`` with speed/acceleration limits (the builder's profile)."""
    if dist <= 0.0:
        return 0.0
    if dist >= vmax * vmax / amax:
        return dist / vmax + vmax / amax
    return 2.0 * math.sqrt(dist / amax)


def _speed_for_time(dist: float, duration: float, amax: float) -> float:
    """Speed limit for which the rest-to-rest profile covers ``dist`` in ``duration``.

    Solves ``dist / v + v / amax = duration`` (smaller root); if no trapezoid fits, the
    triangular profile's peak ``amax duration / 2`` is returned.
    """
    if dist <= 0.0 or duration <= 0.0:
        return math.nan
    disc = (amax * duration) ** 2 - 4.0 * amax * dist
    if disc < 0.0:
        return 0.5 * amax * duration
    return 0.5 * (amax * duration - math.sqrt(disc))


def mission_from_timing(
    route: Route,
    speed_ms: float,
    timing: PhaseTiming,
    horizontal_accel_ms2: float,
    vertical_accel_ms2: float,
    cruise_speed_fraction: float,
    idle_after_s: float,
) -> tuple[DeliveryMission, dict[str, float]]:
    """The mission sized to ``timing`` (module docstring) and its diagnostics.

    Raises:
        ValueError: a climb or descent speed cannot be found (zero height change or duration).
    """
    alts = route.altitudes_m
    va = vertical_accel_ms2
    climb = _speed_for_time(timing.takeoff_height_m, timing.takeoff_s, va)
    descent = _speed_for_time(timing.landing_height_m, timing.landing_s, va)
    if not (climb > 0 and descent > 0):
        raise ValueError(f"cannot size the climb/descent speeds ({climb}, {descent})")
    accel = horizontal_accel_ms2
    t_acc = cruise_speed_fraction * speed_ms / accel
    n_corners = len(route.waypoints_enu_m) - 2
    legs_s = sum(_trapezoid_time(d, speed_ms, accel) for d in route.leg_lengths_m())
    slack = math.nan
    if timing.corner_hold_s is not None:
        corner_hold = float(timing.corner_hold_s)
    else:
        slack = float(timing.cruise_s) + 2.0 * t_acc - legs_s
        corner_hold = max(0.0, slack / n_corners) if n_corners > 0 else 0.0
    # hover holds (when the time is shorter than the climb or descent at the phase speed, that
    # speed is raised so the whole time fits and the hold is 0)
    avail = timing.pre_cruise_s - t_acc
    t_climb = _trapezoid_time(alts[0], climb, va)
    if 0.0 < avail < t_climb:
        climb = max(climb, _speed_for_time(alts[0], avail, va))
        t_climb = _trapezoid_time(alts[0], climb, va)
    hover_start = max(0.0, avail - t_climb)
    avail = timing.post_cruise_s - t_acc - SimConfig().land_detect_s
    t_desc = _trapezoid_time(alts[-1], descent, va)
    if 0.0 < avail < t_desc:
        descent = max(descent, _speed_for_time(alts[-1], avail, va))
        t_desc = _trapezoid_time(alts[-1], descent, va)
    hover_end = max(0.0, avail - t_desc)
    mission = DeliveryMission(
        waypoints_enu_m=route.waypoints_enu_m,
        altitudes_m=alts,
        cruise_speed_ms=speed_ms,
        climb_speed_ms=climb,
        descent_speed_ms=descent,
        hover_start_s=hover_start,
        hover_end_s=hover_end,
        corner_hold_s=corner_hold,
        horizontal_accel_ms2=accel,
        vertical_accel_ms2=va,
        idle_after_s=idle_after_s,
    )
    diag = {
        "climb_speed_ms": climb,
        "descent_speed_ms": descent,
        "corner_hold_s": corner_hold,
        "hover_start_s": hover_start,
        "hover_end_s": hover_end,
        "cruise_time_slack_s": slack,
        "n_waypoints": float(len(route.waypoints_enu_m)),
    }
    return mission, diag
