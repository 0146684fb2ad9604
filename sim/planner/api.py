"""Energy estimate, hover endurance and straight-line range, each from closed-loop simulations."""

from __future__ import annotations

import math
import os

import numpy as np

from sim.flight.mission import HoverMission, Mission, StraightMission
from sim.flight.runner import InfeasibleError, Result, SimConfig, simulate
from sim.flight.status import ExitStatus
from sim.physics.aero import ideal_hover_power
from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH
from sim.planner.base import (
    DEFAULT_ALTITUDE_M,
    DEFAULT_RESERVE_FRACTION,
    ENDURANCE_TIME_BOUND_FACTOR,
    PlannerError,
    one_line,
)
from sim.planner.checks import (
    check_altitude,
    check_legs,
    check_payload,
    check_reserve,
    check_simulated_time,
    check_speed,
)
from sim.planner.platforms import ResolvedPlatform, max_airspeed_ms, resolve_platform
from sim.planner.results import Endurance, Estimate, Range
from sim.planner.routes import Route, build_mission, flight_heights, heading_unit, load_route
from sim.vehicle.spec import (
    STANDARD_GRAVITY_MS2,
    PlatformError,
    PlatformSpec,
)


def _summarise(
    res: Result,
    rp: ResolvedPlatform,
    payload_kg: float,
    speed_ms: float,
    altitude_m: float,
    distance_m: float,
    reserve: float,
    env: Environment,
) -> Estimate:
    log = res.log
    soc = float(log["soc"].iloc[-1]) if len(log) else math.nan
    peak = float(log["current_a"].max()) if len(log) else math.nan
    if not res.success:
        reason = f"mission failed: {res.reason}"
    elif not soc >= reserve:
        reason = (
            f"lands with {100 * soc:.1f} % state of charge, below the {100 * reserve:.0f} % reserve"
        )
    else:
        reason = "ok"
    return Estimate(
        platform=rp.spec.name,
        parameter_source=rp.parameter_source,
        payload_kg=payload_kg,
        speed_ms=speed_ms,
        altitude_m=altitude_m,
        distance_m=distance_m,
        energy_wh=float(res.energy_wh),
        flight_time_s=float(res.flight_time_s),
        soc_landing=soc,
        peak_current_a=peak,
        battery_energy_wh=rp.spec.battery.energy_wh,
        reserve_fraction=reserve,
        completed=bool(res.success),
        feasible=reason == "ok",
        reason=reason,
        wind_enu_ms=tuple(float(v) for v in env.wind_enu_ms),  # type: ignore[arg-type]
    )


def prepare(
    platform: str | os.PathLike[str] | PlatformSpec,
    payload_kg: float,
    environment: Environment | None,
    reserve_fraction: float,
    calibration: str | os.PathLike[str] | bool | None,
) -> tuple[ResolvedPlatform, float, Environment, float]:
    rp = resolve_platform(platform, calibration)
    payload = check_payload(rp.spec, payload_kg)
    env = environment if environment is not None else Environment()
    return rp, payload, env, check_reserve(reserve_fraction)


def estimate(
    platform: str | os.PathLike[str] | PlatformSpec,
    payload_kg: float = 0.0,
    *,
    distance_m: float | None = None,
    route: Route | str | os.PathLike[str] | None = None,
    speed_ms: float = 10.0,
    altitude_m: float = DEFAULT_ALTITUDE_M,
    heading_deg: float = 0.0,
    environment: Environment | None = None,
    seed: int = 0,
    reserve_fraction: float = DEFAULT_RESERVE_FRACTION,
    calibration: str | os.PathLike[str] | bool | None = None,
) -> Estimate:
    """Simulate one mission (straight ``distance_m`` or a ``route``) and summarise its energy.

    Args:
        platform: name, platform YAML path or spec (see :func:`resolve_platform`).
        payload_kg: payload (kg).
        distance_m: straight-line mission length (m), flown on ``heading_deg``; or
        route: a :class:`Route` or a route file path (:func:`load_route`).
        speed_ms: commanded cruise ground speed (m/s).
        altitude_m: cruise height (m) (route altitudes take precedence).
        heading_deg: compass heading of the straight mission (deg clockwise from north).
        environment: weather (:func:`weather` builds one from a meteorological wind).
        seed: turbulence seed (same inputs + seed => identical result).
        reserve_fraction: SoC that must remain at landing for the mission to be feasible.
        calibration: see :func:`resolve_platform`.

    Raises:
        PlannerError: any bad input (one-line message naming it).
    """
    rp, payload, env, reserve = prepare(
        platform, payload_kg, environment, reserve_fraction, calibration
    )
    alt = check_altitude(altitude_m)
    if route is not None and not isinstance(route, Route):
        route = load_route(route)
    check_speed(speed_ms)
    mission, dist, units = build_mission(speed_ms, alt, distance_m, route, heading_deg)
    check_legs(rp.spec, payload, env, speed_ms, units)
    res = simulate_mission(rp.spec, mission, env, seed, payload)
    if route is not None and route.altitudes_m is not None:
        alt = max(flight_heights(route.altitudes_m, alt) or (alt,))  # the route's ceiling
    return _summarise(res, rp, payload, float(speed_ms), alt, dist, reserve, env)


def simulate_mission(
    spec: PlatformSpec,
    mission: Mission,
    env: Environment,
    seed: int,
    payload_kg: float,
    config: SimConfig | None = None,
) -> Result:
    try:
        return simulate(spec, mission, env, seed=seed, payload_kg=payload_kg, config=config)
    except InfeasibleError as exc:
        raise PlannerError(one_line(exc)) from None
    except (ValueError, PlatformError) as exc:
        raise PlannerError(one_line(exc)) from None


def _time_bound_s(spec: PlatformSpec, payload_kg: float, env: Environment) -> float:
    thrust = spec.total_mass(payload_kg) * STANDARD_GRAVITY_MS2
    p_ideal = float(ideal_hover_power(thrust, env.density(0.0), spec.disc_area_m2))
    return ENDURANCE_TIME_BOUND_FACTOR * spec.battery.energy_wh * J_PER_WH / p_ideal


def _until_reserve(
    spec: PlatformSpec, mission: Mission, env: Environment, seed: int, payload: float
) -> Result:
    cfg = SimConfig(max_duration_s=check_simulated_time(spec, _time_bound_s(spec, payload, env)))
    res = simulate_mission(spec, mission, env, seed, payload, cfg)
    if res.status is not ExitStatus.BATTERY_DEPLETED:
        raise PlannerError(f"{spec.name}: the flight ended before the battery did: {res.reason}")
    return res


def _reserve_index(res: Result, reserve: float) -> tuple[int, bool]:
    soc = res.log["soc"].to_numpy()
    below = np.nonzero(soc <= reserve)[0]
    if below.size == 0:
        return len(soc) - 1, False
    return int(below[0]), True


def _energy_to(res: Result, k: int) -> float:
    t = res.log["t_s"].to_numpy()[: k + 1]
    p = res.log["power_w"].to_numpy()[: k + 1]
    return float(np.trapezoid(p, t) / J_PER_WH) if k > 0 else 0.0


def endurance(
    platform: str | os.PathLike[str] | PlatformSpec,
    payload_kg: float = 0.0,
    *,
    altitude_m: float = 10.0,
    environment: Environment | None = None,
    seed: int = 0,
    reserve_fraction: float = DEFAULT_RESERVE_FRACTION,
    calibration: str | os.PathLike[str] | bool | None = None,
) -> Endurance:
    """Hover endurance to the reserve: take off, hover at ``altitude_m`` until cut-off.

    Raises:
        PlannerError: bad inputs, wind the platform cannot hold station in, or a flight that
            ends for another reason than the battery.
    """
    rp, payload, env, reserve = prepare(
        platform, payload_kg, environment, reserve_fraction, calibration
    )
    alt = check_altitude(altitude_m)
    vmax = max_airspeed_ms(rp.spec, payload, env)
    w = math.hypot(env.wind_enu_ms[0], env.wind_enu_ms[1])
    if w >= vmax:
        raise PlannerError(
            f"wind {w:g} m/s is faster than {rp.spec.name} can fly against (maximum airspeed "
            f"about {vmax:.1f} m/s)"
        )
    mission = HoverMission(altitude_m=alt, hover_s=_time_bound_s(rp.spec, payload, env))
    res = _until_reserve(rp.spec, mission, env, seed, payload)
    k, reached = _reserve_index(res, reserve)
    t = res.log["t_s"].to_numpy()
    armed = float(t[np.argmax(res.log["phase"].to_numpy() != "idle_before")])
    e = _energy_to(res, k)
    dur = float(t[k]) - armed
    return Endurance(
        platform=rp.spec.name,
        parameter_source=rp.parameter_source,
        payload_kg=payload,
        altitude_m=alt,
        reserve_fraction=reserve,
        endurance_s=dur,
        to_cutoff_s=float(res.flight_time_s),
        energy_to_reserve_wh=e,
        mean_power_w=e * J_PER_WH / dur if dur > 0 else math.nan,
        reserve_reached=reached,
    )


def max_range(
    platform: str | os.PathLike[str] | PlatformSpec,
    payload_kg: float = 0.0,
    *,
    speed_ms: float = 10.0,
    heading_deg: float = 0.0,
    altitude_m: float = DEFAULT_ALTITUDE_M,
    environment: Environment | None = None,
    seed: int = 0,
    reserve_fraction: float = DEFAULT_RESERVE_FRACTION,
    calibration: str | os.PathLike[str] | bool | None = None,
) -> Range:
    """Straight-line range to the reserve at ``speed_ms`` on ``heading_deg`` in the wind.

    Flies a straight mission far longer than the battery allows and reads the horizontal
    distance at the first log sample whose SoC is at or below the reserve.

    Raises:
        PlannerError: bad inputs (speed, wind beyond capability, ...) or a flight that ends
            for another reason than the battery.
    """
    rp, payload, env, reserve = prepare(
        platform, payload_kg, environment, reserve_fraction, calibration
    )
    alt = check_altitude(altitude_m)
    if not math.isfinite(heading_deg):
        raise PlannerError(f"heading must be a finite number, got {heading_deg!r}")
    check_legs(rp.spec, payload, env, speed_ms, [heading_unit(heading_deg)])
    bound = _time_bound_s(rp.spec, payload, env)
    mission = StraightMission(
        distance_m=speed_ms * bound, cruise_speed_ms=speed_ms, altitude_m=alt,
        heading_deg=heading_deg,
    )  # fmt: skip
    res = _until_reserve(rp.spec, mission, env, seed, payload)
    k, reached = _reserve_index(res, reserve)
    x = res.log["x"].to_numpy()
    y = res.log["y"].to_numpy()
    t = res.log["t_s"].to_numpy()
    armed = float(t[np.argmax(res.log["phase"].to_numpy() != "idle_before")])
    return Range(
        platform=rp.spec.name,
        parameter_source=rp.parameter_source,
        payload_kg=payload,
        speed_ms=float(speed_ms),
        heading_deg=float(heading_deg),
        altitude_m=alt,
        reserve_fraction=reserve,
        range_m=float(math.hypot(x[k] - x[0], y[k] - y[0])),
        to_cutoff_m=float(res.extra["distance_m"]),
        flight_time_s=float(t[k]) - armed,
        energy_to_reserve_wh=_energy_to(res, k),
        reserve_reached=reached,
    )
