"""Routes (GeoJSON LineString or CSV) and the missions the planner flies."""

from __future__ import annotations

import csv
import dataclasses
import itertools
import json
import math
import os
import pathlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from sim.flight.mission import HoverMission, Mission, StraightMission, WaypointMission
from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH, STANDARD_GRAVITY_MS2
from sim.planner.base import ENDURANCE_TIME_BOUND_FACTOR, PlannerError, one_line, rel_path
from sim.planner.checks import check_simulated_time
from sim.vehicle.spec import PlatformSpec


@dataclass(frozen=True)
class Route:
    """Waypoints in local ENU metres about the first point.

    Attributes:
        source: the file it was read from.
        origin_lat_lon: latitude and longitude (deg) of the first waypoint.
        points_enu_m: (east, north) of each waypoint (m).
        altitudes_m: flight height above the take-off ground per waypoint, or None.
        length_m: horizontal path length (m).
    """

    source: str
    origin_lat_lon: tuple[float, float]
    points_enu_m: tuple[tuple[float, float], ...]
    altitudes_m: tuple[float, ...] | None
    length_m: float

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON dictionary."""
        return dataclasses.asdict(self)


def route_from_points(path: pathlib.Path, pts: list[tuple[float, ...]]) -> Route:
    name = rel_path(path)
    if len(pts) < 2:
        raise PlannerError(f"route {name} has {len(pts)} point(s); at least 2 are needed")
    has_alt = {len(p) for p in pts}
    if has_alt == {3}:
        alts: tuple[float, ...] | None = tuple(float(p[2]) for p in pts)
    elif has_alt == {2}:
        alts = None
    else:
        raise PlannerError(f"route {name}: either every point or none must have an altitude")
    lat = np.array([p[0] for p in pts], dtype=float)
    lon = np.array([p[1] for p in pts], dtype=float)
    if not (np.all(np.isfinite(lat)) and np.all(np.isfinite(lon))):
        raise PlannerError(f"route {name}: coordinates must be finite numbers")
    if np.any(np.abs(lat) > 90.0) or np.any(np.abs(lon) > 180.0):
        raise PlannerError(f"route {name}: latitude must be within +-90 and longitude +-180 deg")
    if alts is not None and any(not math.isfinite(a) or a < 0.0 for a in alts):
        raise PlannerError(f"route {name}: altitudes must be finite heights >= 0 m")
    from sim.data.flights import local_enu  # pandas/scipy: only when a route is read

    e, n, _ = local_enu(lon, lat, np.zeros_like(lat), (float(lon[0]), float(lat[0]), 0.0))
    xy = tuple((float(a), float(b)) for a, b in zip(e, n, strict=True))
    seg = np.hypot(np.diff(e), np.diff(n))
    if np.any(seg < 1e-6):
        k = int(np.argmax(seg < 1e-6))
        raise PlannerError(f"route {name}: points {k + 1} and {k + 2} coincide")
    return Route(name, (float(lat[0]), float(lon[0])), xy, alts, float(np.sum(seg)))


def _num(name: str, where: str, s: Any) -> float:
    try:
        return float(s)
    except (TypeError, ValueError):
        raise PlannerError(f"route {name}: {where} is not a number: {s!r}") from None


def load_route(path: str | os.PathLike[str]) -> Route:
    """Read a route: GeoJSON LineString (``[lon, lat(, alt)]``) or CSV ``lat,lon[,alt]``.

    GeoJSON may be a bare LineString geometry, a Feature or a FeatureCollection with exactly
    one LineString feature.  CSV columns are latitude, longitude and optionally altitude (m
    above the take-off ground); a header row (any non-numeric first row, e.g.
    ``lat,lon,alt``) is skipped, as are blank lines and lines starting with ``#``.
    Coordinates are projected to local ENU about the first point with
    :func:`sim.data.flights.local_enu`.

    Raises:
        PlannerError: unreadable or empty file, malformed content, fewer than 2 points,
            out-of-range coordinates or coinciding consecutive points.
    """
    p = pathlib.Path(path)
    name = rel_path(p)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise PlannerError(f"cannot read route file {name}: {one_line(exc)}") from None
    if not text.strip():
        raise PlannerError(f"route file {name} is empty")
    if p.suffix.lower() in (".geojson", ".json") or text.lstrip().startswith("{"):
        try:
            obj = json.loads(text)
        except json.JSONDecodeError as exc:
            raise PlannerError(
                f"route {name} is not valid JSON: {exc.msg} (line {exc.lineno})"
            ) from None
        geom = obj
        if isinstance(obj, dict) and obj.get("type") == "FeatureCollection":
            lines = [
                f.get("geometry")
                for f in obj.get("features", [])
                if isinstance(f, dict) and (f.get("geometry") or {}).get("type") == "LineString"
            ]
            if len(lines) != 1:
                raise PlannerError(
                    f"route {name}: FeatureCollection must hold exactly one LineString, "
                    f"found {len(lines)}"
                )
            geom = lines[0]
        elif isinstance(obj, dict) and obj.get("type") == "Feature":
            geom = obj.get("geometry")
        if not isinstance(geom, dict) or geom.get("type") != "LineString":
            raise PlannerError(f"route {name}: expected a GeoJSON LineString geometry")
        coords = geom.get("coordinates")
        if not isinstance(coords, list):
            raise PlannerError(f"route {name}: LineString has no coordinate list")
        pts = []
        for i, c in enumerate(coords):
            if not isinstance(c, list) or len(c) not in (2, 3):
                raise PlannerError(f"route {name}: position {i + 1} must be [lon, lat(, alt)]")
            v = [_num(name, f"position {i + 1}", x) for x in c]
            pts.append((v[1], v[0], *v[2:]))  # GeoJSON order is lon, lat
        return route_from_points(p, pts)
    rows = [
        r
        for r in csv.reader(text.splitlines())
        if r and any(x.strip() for x in r) and not r[0].lstrip().startswith("#")
    ]
    if not rows:
        raise PlannerError(f"route file {name} has no data rows")
    try:
        [float(x) for x in rows[0]]
    except ValueError:
        rows = rows[1:]  # header
    pts = []
    for i, r in enumerate(rows):
        cells = [x.strip() for x in r]
        if len(cells) not in (2, 3):
            raise PlannerError(f"route {name}: data row {i + 1} must be lat,lon[,alt]")
        pts.append(tuple(_num(name, f"data row {i + 1}", x) for x in cells))
    return route_from_points(p, pts)


def heading_unit(heading_deg: float) -> tuple[float, float]:
    h = math.radians(heading_deg)
    return (math.sin(h), math.cos(h))


def route_units(route: Route) -> list[tuple[float, float]]:
    out = []
    pts = route.points_enu_m
    for (x0, y0), (x1, y1) in itertools.pairwise(pts):
        d = math.hypot(x1 - x0, y1 - y0)
        out.append(((x1 - x0) / d, (y1 - y0) / d))
    return out


def flight_heights(alts: tuple[float, ...] | None, default_m: float) -> tuple[float, ...] | None:
    """Positive flight height per waypoint.

    A route file usually marks the take-off and landing points with height 0 (on the ground);
    the vehicle takes off and lands vertically there, so a zero height is replaced by the
    nearest non-zero height along the route (``default_m`` if the whole route is at 0).
    """
    if alts is None:
        return None
    pos = [i for i, a in enumerate(alts) if a > 0.0]
    if not pos:
        return tuple(default_m for _ in alts)
    return tuple(
        a if a > 0.0 else alts[min(pos, key=lambda j: abs(j - i))] for i, a in enumerate(alts)
    )


def build_mission(
    speed_ms: float,
    altitude_m: float,
    distance_m: float | None,
    route: Route | None,
    heading_deg: float,
) -> tuple[Mission, float, list[tuple[float, float]]]:
    if (distance_m is None) == (route is None):
        raise PlannerError("give exactly one of a distance or a route")
    if route is not None:
        alts = flight_heights(route.altitudes_m, altitude_m)
        m: Mission = WaypointMission(
            waypoints_enu_m=route.points_enu_m,
            cruise_speed_ms=speed_ms,
            altitudes_m=alts if alts is not None else altitude_m,
        )
        return m, route.length_m, route_units(route)
    assert distance_m is not None
    # 1000 km is far beyond any multirotor's range; larger is a unit mistake
    if not math.isfinite(distance_m) or not 0.0 < distance_m <= 1.0e6:
        raise PlannerError(f"distance must be within (0, 1e6] m, got {distance_m:g}")
    if not math.isfinite(heading_deg):
        raise PlannerError(f"heading must be a finite number, got {heading_deg!r}")
    m = StraightMission(
        distance_m=distance_m,
        cruise_speed_ms=speed_ms,
        altitude_m=altitude_m,
        heading_deg=heading_deg,
    )
    return m, float(distance_m), [heading_unit(heading_deg)]


def time_bound_s(spec: PlatformSpec, payload_kg: float, env: Environment) -> float:
    """Simulated-time bound of an endurance/range flight (:data:`ENDURANCE_TIME_BOUND_FACTOR`)."""
    from sim.physics.aero import ideal_hover_power  # numba: only when a flight is computed

    thrust = spec.total_mass(payload_kg) * STANDARD_GRAVITY_MS2
    p_ideal = float(ideal_hover_power(thrust, env.density(0.0), spec.disc_area_m2))
    bound = ENDURANCE_TIME_BOUND_FACTOR * spec.battery.energy_wh * J_PER_WH / p_ideal
    return check_simulated_time(spec, bound)


def hover_mission(
    altitude_m: float, spec: PlatformSpec, payload_kg: float, env: Environment
) -> HoverMission:
    """The hover flight of an endurance question (longer than the battery lasts)."""
    return HoverMission(altitude_m=altitude_m, hover_s=time_bound_s(spec, payload_kg, env))


def range_mission(
    speed_ms: float,
    heading_deg: float,
    altitude_m: float,
    spec: PlatformSpec,
    payload_kg: float,
    env: Environment,
) -> StraightMission:
    """The straight flight of a range question (longer than the battery lasts)."""
    bound = time_bound_s(spec, payload_kg, env)
    return StraightMission(
        distance_m=speed_ms * bound, cruise_speed_ms=speed_ms, altitude_m=altitude_m,
        heading_deg=heading_deg,
    )  # fmt: skip
