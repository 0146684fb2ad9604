"""Routes (GeoJSON LineString or CSV) and the missions the planner flies."""

from __future__ import annotations

import csv
import dataclasses
import itertools
import json
import math
import os
import pathlib
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sim.flight.mission import HoverMission, Mission, StraightMission, WaypointMission
from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH, STANDARD_GRAVITY_MS2
from sim.planner.base import ENDURANCE_TIME_BOUND_FACTOR, PlannerError, one_line, rel_path
from sim.planner.checks import check_heading, check_simulated_time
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


#: Highest route height above the take-off ground (m): the planner's altitude limit
#: (:func:`sim.planner.checks.check_altitude`), so a route cannot ask for what
#: ``--altitude-m`` may not.
MAX_ROUTE_HEIGHT_M = 500.0


def geodesic_legs(lat: Sequence[float], lon: Sequence[float]) -> list[tuple[float, float]]:
    """(length m, azimuth deg) of each leg between consecutive points on the WGS84 ellipsoid.

    The geodesic (Karney 2013, ``geographiclib``): exact across the date line (179.999 E to
    179.999 W is 223 m, not 40,000 km) and near the poles, where a flat projection about the
    first point fails.  The azimuth (degrees clockwise from north) is the geodesic's at the
    middle of the leg, the direction it is flown in relative to the local north (and wind).
    """
    from geographiclib.geodesic import Geodesic  # pure Python; only when a route is read

    g = Geodesic.WGS84
    out = []
    for k in range(len(lat) - 1):
        line = g.InverseLine(lat[k], lon[k], lat[k + 1], lon[k + 1])
        s = float(line.s13)
        out.append((s, float(line.Position(0.5 * s)["azi2"]) if s > 0.0 else 0.0))
    return out


def route_from_points(
    path: pathlib.Path, pts: list[tuple[float, ...]], name: str | None = None
) -> Route:
    """The route through ``pts`` (lat, lon(, height)): legs of geodesic length, laid end to end.

    The waypoints in local metres (east, north) are the legs' geodesic lengths along their
    azimuths (:func:`geodesic_legs`), laid end to end from the first point: every leg keeps its
    true length and its direction relative to the local north.  On the curved Earth a route
    that returns to its start closes in this chain only up to the curvature over its extent
    (about 3 mm on a 150 m box at 40 deg N).
    """
    name = name if name is not None else rel_path(path)
    if len(pts) < 2:
        raise PlannerError(f"route {name} has {len(pts)} point(s); at least 2 are needed")
    has_alt = {len(p) for p in pts}
    if has_alt == {3}:
        alts: tuple[float, ...] | None = tuple(float(p[2]) for p in pts)
    elif has_alt == {2}:
        alts = None
    else:
        raise PlannerError(f"route {name}: either every point or none must have an altitude")
    lat = [float(p[0]) for p in pts]
    lon = [float(p[1]) for p in pts]
    if not all(math.isfinite(v) for v in (*lat, *lon)):
        raise PlannerError(f"route {name}: coordinates must be finite numbers")
    if any(abs(v) > 90.0 for v in lat) or any(abs(v) > 180.0 for v in lon):
        raise PlannerError(f"route {name}: latitude must be within +-90 and longitude +-180 deg")
    if alts is not None and any(
        not math.isfinite(a) or not 0.0 <= a <= MAX_ROUTE_HEIGHT_M for a in alts
    ):
        k = next(i for i, a in enumerate(alts)
                 if not (math.isfinite(a) and 0.0 <= a <= MAX_ROUTE_HEIGHT_M))  # fmt: skip
        raise PlannerError(
            f"route {name}: altitudes must be heights within [0, {MAX_ROUTE_HEIGHT_M:g}] m above "
            f"the take-off ground (point {k + 1} is not)"
        )
    legs = geodesic_legs(lat, lon)
    xy = [(0.0, 0.0)]
    for k, (s, az) in enumerate(legs):
        if s < 1e-6:
            raise PlannerError(f"route {name}: points {k + 1} and {k + 2} coincide")
        a = math.radians(az)
        x, y = xy[-1]
        xy.append((x + s * math.sin(a), y + s * math.cos(a)))
    return Route(name, (lat[0], lon[0]), tuple(xy), alts, float(sum(s for s, _ in legs)))


def _num(name: str, where: str, s: Any) -> float:
    try:
        v = float(s)
    except (TypeError, ValueError):
        v = math.nan
    if isinstance(s, bool) or not math.isfinite(v):
        # the value itself is never repeated: the file may not be a route at all
        raise PlannerError(f"route {name}: {where} is not a number") from None
    return v


def load_route(path: str | os.PathLike[str], name: str | None = None) -> Route:
    """Read a route: GeoJSON LineString (``[lon, lat(, alt)]``) or CSV ``lat,lon[,alt]``.

    GeoJSON may be a bare LineString geometry, a Feature or a FeatureCollection with exactly
    one LineString feature.  CSV columns are latitude, longitude and optionally altitude (m
    above the take-off ground, at most :data:`MAX_ROUTE_HEIGHT_M`); a header row (any
    non-numeric first row, e.g. ``lat,lon,alt``) is skipped, as are blank lines and lines
    starting with ``#`` (no data row of numbers can).  Legs are geodesics
    (:func:`route_from_points`).  The file is read through :func:`sim.infiles.read_text`
    (a regular file of at most 16 MiB); errors name the line or position, never the file's
    content.  ``name``: how errors name the file (default: its path).

    Raises:
        PlannerError: unreadable, too large, not a regular file or empty, malformed content,
            fewer than 2 points, out-of-range coordinates or heights, coinciding consecutive
            points.
    """
    from sim.infiles import InputFileError, read_text

    p = pathlib.Path(path)
    name = name if name is not None else rel_path(p)
    try:
        text = read_text(p, "route file", name)
    except InputFileError as exc:
        raise PlannerError(one_line(exc)) from None
    if not text.strip():
        raise PlannerError(f"route file {name} is empty")
    if p.suffix.lower() in (".geojson", ".json") or text.lstrip().startswith("{"):
        try:
            obj = json.loads(text)
        except (json.JSONDecodeError, RecursionError) as exc:
            # json's messages are fixed phrases ("Expecting value"), never the document's text
            where = (f": {exc.msg} (line {exc.lineno})" if isinstance(exc, json.JSONDecodeError)
                     else ": nested too deeply")  # fmt: skip
            raise PlannerError(f"route {name} is not valid JSON{where}") from None
        geom = obj
        if isinstance(obj, dict) and obj.get("type") == "FeatureCollection":
            feats = obj.get("features")
            lines = [
                f.get("geometry")
                for f in (feats if isinstance(feats, list) else [])
                if isinstance(f, dict)
                and isinstance(f.get("geometry"), dict)
                and f["geometry"].get("type") == "LineString"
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
        return route_from_points(p, pts, name)
    rows: list[tuple[int, list[str]]] = []
    reader = csv.reader(text.splitlines())
    try:
        for r in reader:
            if r and any(x.strip() for x in r) and not r[0].lstrip().startswith("#"):
                rows.append((reader.line_num, [x.strip() for x in r]))
    except csv.Error:
        raise PlannerError(
            f"route {name}: line {reader.line_num} is not CSV (expected lat,lon[,alt])"
        ) from None
    if not rows:
        raise PlannerError(f"route file {name} has no data rows")
    try:
        [float(x) for x in rows[0][1]]
    except ValueError:
        rows = rows[1:]  # header
    pts = []
    for line, cells in rows:
        if len(cells) not in (2, 3):
            raise PlannerError(f"route {name}: line {line} must be lat,lon[,alt]")
        pts.append(tuple(_num(name, f"line {line}", x) for x in cells))
    return route_from_points(p, pts, name)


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
    check_heading(heading_deg)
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
