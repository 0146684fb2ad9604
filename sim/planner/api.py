"""Energy estimate, hover endurance and straight-line range, by either of the planner's models.

``model="quasi_steady"`` (default) answers from the quasi-steady mission model
(:mod:`sim.planner.qs_mission`, :mod:`sim.planner.discharge`) in milliseconds;
``model="closed_loop"`` flies the mission in MuJoCo (:mod:`sim.planner.closed_loop`).  Both
fly the same mission (:mod:`sim.planner.routes`), with the same platform, parcel drag,
weather and input checks; every result names the model that answered.  Both models are
imported when a question has passed its checks (bad input is answered before numba or MuJoCo
load).
"""

from __future__ import annotations

import os

from sim.physics.atmosphere import Environment
from sim.planner.base import (
    DEFAULT_ALTITUDE_M,
    DEFAULT_MODEL,
    DEFAULT_RESERVE_FRACTION,
    QUASI_STEADY,
    PlannerError,
)
from sim.planner.checks import (
    check_altitude,
    check_heading,
    check_legs,
    check_reserve,
    check_speed,
    check_station,
)
from sim.planner.platforms import ResolvedPlatform
from sim.planner.request import (
    CalibrationLike,
    PlatformLike,
    Request,
    WindLike,
    check_model,
    check_platform,
    check_weather,
    request,
)
from sim.planner.results import Endurance, Estimate, Range
from sim.planner.routes import (
    Route,
    heading_unit,
    hover_mission,
    range_mission,
)
from sim.planner.weather import WindProfile
from sim.vehicle.spec import PlatformSpec


def estimate(
    platform: PlatformLike,
    payload_kg: float = 0.0,
    *,
    distance_m: float | None = None,
    route: Route | str | os.PathLike[str] | None = None,
    speed_ms: float = 10.0,
    altitude_m: float = DEFAULT_ALTITUDE_M,
    heading_deg: float = 0.0,
    environment: Environment | None = None,
    wind: WindLike = None,
    seed: int = 0,
    reserve_fraction: float = DEFAULT_RESERVE_FRACTION,
    calibration: CalibrationLike = None,
    payload_drag_area_m2: float | None = None,
    model: str = DEFAULT_MODEL,
) -> Estimate:
    """Energy of one mission (straight ``distance_m`` or a ``route``) and its feasibility.

    Args:
        platform: name, platform YAML path or spec (see :func:`resolve_platform`).
        payload_kg: payload (kg).
        distance_m: straight-line mission length (m), flown on ``heading_deg``; or
        route: a :class:`Route` or a route file path (:func:`load_route`).
        speed_ms: commanded cruise ground speed (m/s).
        altitude_m: cruise height (m) (route altitudes take precedence).
        heading_deg: compass heading of the straight mission (deg clockwise from north).
        environment: weather (:func:`weather` builds one from a meteorological wind).
        wind: a wind file (:func:`load_wind_file`) or its path: the wind along the flight,
            instead of the environment's constant wind (quasi-steady model only).
        seed: turbulence seed (closed loop; same inputs + seed => identical result).
        reserve_fraction: SoC that must remain at landing for the mission to be feasible.
        calibration: see :func:`resolve_platform`.
        payload_drag_area_m2: drag area of the parcel (m^2) added while a payload is carried;
            ``None``: the calibration's value if it has one, else 0.
        model: ``"quasi_steady"`` (default) or ``"closed_loop"``.

    Raises:
        PlannerError: any bad input (one-line message naming it).
    """
    req = request(
        platform, payload_kg, distance_m=distance_m, route=route, speed_ms=speed_ms,
        altitude_m=altitude_m, heading_deg=heading_deg, environment=environment, wind=wind,
        seed=seed, reserve_fraction=reserve_fraction, calibration=calibration,
        payload_drag_area_m2=payload_drag_area_m2, model=model,
    )  # fmt: skip
    return answer(req)


def answer(req: Request, keep_trace: bool = True) -> Estimate:
    """The :class:`Estimate` of a checked request, by its model."""
    if req.model == QUASI_STEADY:
        from sim.planner import qs_flight

        out = qs_flight.estimates([req], keep_trace)[0]
        if isinstance(out, PlannerError):
            raise out
        return out
    from sim.planner import closed_loop  # MuJoCo and pandas only when asked for

    check_legs(req.spec, req.payload_kg, req.env, req.speed_ms, req.units)
    res = closed_loop.run(req.spec, req.mission, req.env, req.seed, req.payload_kg)
    return closed_loop.summarise(req, res, keep_trace)


def _hover_or_range_request(
    platform: PlatformLike,
    payload_kg: float,
    environment: Environment | None,
    wind: WindLike,
    reserve_fraction: float,
    calibration: CalibrationLike,
    payload_drag_area_m2: float | None,
    model: str,
) -> tuple[ResolvedPlatform, float, PlatformSpec, float, Environment, WindProfile | None]:
    model = check_model(model)
    rp, payload, spec = check_platform(platform, payload_kg, calibration, payload_drag_area_m2)
    reserve = check_reserve(reserve_fraction)
    env, wind_profile = check_weather(model, environment, wind)
    return rp, payload, spec, reserve, env, wind_profile


def endurance(
    platform: PlatformLike,
    payload_kg: float = 0.0,
    *,
    altitude_m: float = 10.0,
    environment: Environment | None = None,
    wind: WindLike = None,
    seed: int = 0,
    reserve_fraction: float = DEFAULT_RESERVE_FRACTION,
    calibration: CalibrationLike = None,
    payload_drag_area_m2: float | None = None,
    model: str = DEFAULT_MODEL,
) -> Endurance:
    """Hover endurance to the reserve: take off, hover at ``altitude_m`` until cut-off.

    Raises:
        PlannerError: bad inputs, wind the platform cannot hold station in, or a flight that
            ends for another reason than the battery.
    """
    rp, payload, spec, reserve, env, wind_p = _hover_or_range_request(
        platform, payload_kg, environment, wind, reserve_fraction, calibration,
        payload_drag_area_m2, model,
    )  # fmt: skip
    alt = check_altitude(altitude_m)
    mission = hover_mission(alt, spec, payload, env)
    if model == QUASI_STEADY:
        from sim.planner import qs_flight

        return qs_flight.endurance(rp, spec, payload, alt, env, wind_p, reserve, mission)
    from sim.planner import closed_loop

    check_station(spec, payload, env)
    return closed_loop.endurance(rp, spec, payload, alt, env, seed, reserve, mission)


def max_range(
    platform: PlatformLike,
    payload_kg: float = 0.0,
    *,
    speed_ms: float = 10.0,
    heading_deg: float = 0.0,
    altitude_m: float = DEFAULT_ALTITUDE_M,
    environment: Environment | None = None,
    wind: WindLike = None,
    seed: int = 0,
    reserve_fraction: float = DEFAULT_RESERVE_FRACTION,
    calibration: CalibrationLike = None,
    payload_drag_area_m2: float | None = None,
    model: str = DEFAULT_MODEL,
) -> Range:
    """Straight-line range to the reserve at ``speed_ms`` on ``heading_deg`` in the wind.

    Flies a straight mission far longer than the battery allows and reads the horizontal
    distance when the state of charge reaches the reserve.

    Raises:
        PlannerError: bad inputs (speed, wind beyond capability, ...) or a flight that ends
            for another reason than the battery.
    """
    rp, payload, spec, reserve, env, wind_p = _hover_or_range_request(
        platform, payload_kg, environment, wind, reserve_fraction, calibration,
        payload_drag_area_m2, model,
    )  # fmt: skip
    alt = check_altitude(altitude_m)
    check_heading(heading_deg)
    check_speed(speed_ms)
    mission = range_mission(speed_ms, heading_deg, alt, spec, payload, env)
    if model == QUASI_STEADY:
        from sim.planner import qs_flight

        return qs_flight.max_range(rp, spec, payload, float(speed_ms), float(heading_deg), alt,
                                   env, wind_p, reserve, mission)  # fmt: skip
    from sim.planner import closed_loop

    check_legs(spec, payload, env, speed_ms, [heading_unit(heading_deg)])
    return closed_loop.max_range(rp, spec, payload, float(speed_ms), float(heading_deg), alt,
                                 env, seed, reserve, mission)  # fmt: skip
