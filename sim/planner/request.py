"""A planner question checked once for both models: :class:`Request`, and the estimate it gets.

Platform (with the parcel's drag), payload, reserve, weather and the mission are checked and
built here, the same way for the quasi-steady model and the closed loop, and both answers are
assembled into an :class:`~sim.planner.results.Estimate` by :func:`make_estimate`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

from sim.flight.mission import Mission
from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH
from sim.planner.base import (
    CLOSED_LOOP,
    DEFAULT_ALTITUDE_M,
    DEFAULT_MODEL,
    DEFAULT_RESERVE_FRACTION,
    MODELS,
    QUASI_STEADY,
    PlannerError,
)
from sim.planner.checks import check_altitude, check_payload, check_reserve, check_speed
from sim.planner.evidence import classify_flight, classify_many, worst_airspeed_ms
from sim.planner.platforms import ResolvedPlatform, resolve_platform, with_payload_drag
from sim.planner.results import Endurance, Estimate, Range, Trace
from sim.planner.routes import Route, build_mission, flight_heights, heading_unit, load_route
from sim.planner.weather import WindProfile, load_wind_file
from sim.vehicle.spec import PlatformSpec

PlatformLike = str | os.PathLike[str] | PlatformSpec | ResolvedPlatform
CalibrationLike = str | os.PathLike[str] | bool | None
WindLike = WindProfile | str | os.PathLike[str] | None


@dataclass(frozen=True)
class Request:
    """One checked question: the platform with its parcel, the weather and the mission.

    Attributes:
        rp: the resolved platform (values and their sources, the parcel drag).
        spec: the platform carrying this payload's parcel (:func:`with_payload_drag`).
        payload_kg, reserve, env, wind: checked inputs (``wind`` a wind file or None).
        model: :data:`QUASI_STEADY` or :data:`CLOSED_LOOP`.
        seed: turbulence seed (closed loop).
        mission: the mission both models fly; ``speed_ms``, ``altitude_m`` (for a route with
            heights: its ceiling), ``distance_m`` describe it.
        units: horizontal unit direction of each leg (for the closed loop's leg check).
    """

    rp: ResolvedPlatform
    spec: PlatformSpec
    payload_kg: float
    reserve: float
    env: Environment
    wind: WindProfile | None
    model: str
    seed: int
    mission: Mission
    speed_ms: float
    altitude_m: float
    distance_m: float
    units: tuple[tuple[float, float], ...]

    @property
    def max_wind_ms(self) -> float:
        """Strongest mean wind the flight can meet (m/s)."""
        if self.wind is not None:
            return self.wind.max_speed_ms
        return math.hypot(self.env.wind_enu_ms[0], self.env.wind_enu_ms[1])


def check_model(model: str) -> str:
    """``model`` if it is one of :data:`MODELS`."""
    if model not in MODELS:
        raise PlannerError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    return model


def check_weather(
    model: str, environment: Environment | None, wind: WindLike
) -> tuple[Environment, WindProfile | None]:
    env = environment if environment is not None else Environment()
    if wind is not None and not isinstance(wind, WindProfile):
        wind = load_wind_file(wind)
    if model == CLOSED_LOOP and wind is not None:
        raise PlannerError(
            "a wind file is flown by the quasi-steady model only (the closed loop flies one "
            "constant wind): drop the closed loop or give a constant wind"
        )
    if model == QUASI_STEADY and env.turbulence_sigma_ms > 0.0:
        raise PlannerError(
            "turbulence is flown by the closed loop only (the quasi-steady model flies the "
            "mean wind): use the closed loop or drop the turbulence"
        )
    return env, wind


def check_platform(
    platform: PlatformLike,
    payload_kg: float,
    calibration: CalibrationLike,
    payload_drag_area_m2: float | None,
) -> tuple[ResolvedPlatform, float, PlatformSpec]:
    rp = resolve_platform(platform, calibration, payload_drag_area_m2)
    payload = check_payload(rp.spec, payload_kg)
    return rp, payload, with_payload_drag(rp.spec, payload, rp.payload_drag_area_m2)


def request(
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
) -> Request:
    """The checked :class:`Request` of an :func:`estimate` (same arguments).

    Raises:
        PlannerError: any bad input (one-line message naming it).
    """
    model = check_model(model)
    rp, payload, spec = check_platform(platform, payload_kg, calibration, payload_drag_area_m2)
    reserve = check_reserve(reserve_fraction)
    env, wind_profile = check_weather(model, environment, wind)
    alt = check_altitude(altitude_m)
    if route is not None and not isinstance(route, Route):
        route = load_route(route)
    check_speed(speed_ms)
    mission, dist, units = build_mission(speed_ms, alt, distance_m, route, heading_deg)
    if route is not None and route.altitudes_m is not None:
        alt = max(flight_heights(route.altitudes_m, alt) or (alt,))  # the route's ceiling
    return Request(rp, spec, payload, reserve, env, wind_profile, model, int(seed), mission,
                   float(speed_ms), alt, dist, tuple(units))  # fmt: skip


def evidence_of(reqs: Sequence[Request]) -> list[tuple[str, str]]:
    """The evidence class of each request's mission (:mod:`sim.planner.evidence`): its worst
    leg airspeed and wind at its cruise height; one array call per platform."""
    worst = [worst_airspeed_ms(r.speed_ms, r.units, r.env, r.wind) for r in reqs]
    return classify_many(
        [r.rp for r in reqs], [r.payload_kg for r in reqs], [w[0] for w in worst],
        [w[1] for w in worst], [r.env.density(r.altitude_m) for r in reqs],
    )  # fmt: skip


def make_estimate(
    req: Request,
    model: str,
    energy_wh: float,
    flight_time_s: float,
    soc_landing: float,
    peak_current_a: float,
    failure: str | None,
    trace: Trace | None,
    evidence: tuple[str, str] | None = None,
) -> Estimate:
    """The :class:`Estimate` of ``req`` from a model's flight (``failure``: why it did not
    complete, or None); ``evidence``: its :func:`evidence_of` if computed already (many at
    once), else it is computed here."""
    if failure is not None:
        reason = f"mission failed: {failure}"
    elif not soc_landing >= req.reserve:
        reason = (
            f"lands with {100 * soc_landing:.1f} % state of charge, below the "
            f"{100 * req.reserve:.0f} % reserve"
        )
    else:
        reason = "ok"
    rp = req.rp
    evidence, detail = evidence if evidence is not None else evidence_of([req])[0]
    return Estimate(
        platform=req.spec.name,
        parameter_source=rp.parameter_source,
        payload_kg=req.payload_kg,
        speed_ms=req.speed_ms,
        altitude_m=req.altitude_m,
        distance_m=req.distance_m,
        energy_wh=float(energy_wh),
        flight_time_s=float(flight_time_s),
        soc_landing=float(soc_landing),
        peak_current_a=float(peak_current_a),
        battery_energy_wh=req.spec.battery.energy_wh,
        reserve_fraction=req.reserve,
        completed=failure is None,
        feasible=reason == "ok",
        reason=reason,
        wind_enu_ms=None if req.wind is not None else tuple(float(v) for v in req.env.wind_enu_ms),  # type: ignore[arg-type]
        wind_file=req.wind.source if req.wind is not None else None,
        model=model,
        payload_drag_area_m2=rp.payload_drag_area_m2,
        payload_drag_source=rp.payload_drag_source,
        evidence=evidence,
        evidence_detail=detail,
        trace=trace,
    )


def make_endurance(
    rp: ResolvedPlatform,
    spec: PlatformSpec,
    model: str,
    payload_kg: float,
    altitude_m: float,
    reserve: float,
    endurance_s: float,
    to_cutoff_s: float,
    energy_wh: float,
    reached: bool,
    env: Environment,
    wind: WindProfile | None,
) -> Endurance:
    """The :class:`Endurance` of a model's hover to the reserve (its mean power derived) in
    the weather ``env`` / ``wind``."""
    air, w = worst_airspeed_ms(0.0, (), env, wind)
    evidence, detail = classify_flight(rp, payload_kg, air, w, env.density(altitude_m))
    return Endurance(
        platform=spec.name,
        parameter_source=rp.parameter_source,
        payload_kg=payload_kg,
        altitude_m=altitude_m,
        reserve_fraction=reserve,
        endurance_s=float(endurance_s),
        to_cutoff_s=float(to_cutoff_s),
        energy_to_reserve_wh=float(energy_wh),
        mean_power_w=energy_wh * J_PER_WH / endurance_s if endurance_s > 0 else math.nan,
        reserve_reached=bool(reached),
        model=model,
        payload_drag_area_m2=rp.payload_drag_area_m2,
        payload_drag_source=rp.payload_drag_source,
        evidence=evidence,
        evidence_detail=detail,
    )


def make_range(
    rp: ResolvedPlatform,
    spec: PlatformSpec,
    model: str,
    payload_kg: float,
    speed_ms: float,
    heading_deg: float,
    altitude_m: float,
    reserve: float,
    range_m: float,
    to_cutoff_m: float,
    flight_time_s: float,
    energy_wh: float,
    reached: bool,
    env: Environment,
    wind: WindProfile | None,
) -> Range:
    """The :class:`Range` of a model's straight flight to the reserve in ``env`` / ``wind``."""
    air, w = worst_airspeed_ms(speed_ms, (heading_unit(heading_deg),), env, wind)
    evidence, detail = classify_flight(rp, payload_kg, air, w, env.density(altitude_m))
    return Range(
        platform=spec.name,
        parameter_source=rp.parameter_source,
        payload_kg=payload_kg,
        speed_ms=speed_ms,
        heading_deg=heading_deg,
        altitude_m=altitude_m,
        reserve_fraction=reserve,
        range_m=float(range_m),
        to_cutoff_m=float(to_cutoff_m),
        flight_time_s=float(flight_time_s),
        energy_to_reserve_wh=float(energy_wh),
        reserve_reached=bool(reached),
        model=model,
        payload_drag_area_m2=rp.payload_drag_area_m2,
        payload_drag_source=rp.payload_drag_source,
        evidence=evidence,
        evidence_detail=detail,
    )
