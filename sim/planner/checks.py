"""Input checks shared by the planner's entry points (one-line PlannerError messages)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from sim.physics.atmosphere import Environment
from sim.planner.base import PlannerError
from sim.planner.platforms import max_airspeed_ms
from sim.vehicle.spec import (
    PlatformSpec,
)

#: Longest flight an endurance or range run may simulate (s): 6 h, above the bound of every
#: shipped platform (at most 3.9 h: three times the ideal-hover endurance, planner.base) and far
#: beyond any multirotor's real endurance. The log is preallocated for the whole bound at 10 Hz
#: (216,000 rows here); without this limit a 1e9 Ah pack asked for petabytes.
MAX_SIMULATED_TIME_S = 6 * 3600.0


def check_payload(spec: PlatformSpec, payload_kg: float) -> float:
    if not math.isfinite(payload_kg) or payload_kg < 0.0:
        raise PlannerError(f"payload must be a finite number >= 0 kg, got {payload_kg:g}")
    if not spec.is_feasible(payload_kg):
        raise PlannerError(
            f"payload {payload_kg:g} kg is beyond {spec.name}'s capability: the maximum is "
            f"{spec.max_payload_kg:.3f} kg (hover within {100 * spec.max_hover_thrust_share:.0f} "
            f"% of maximum thrust)"
        )
    return float(payload_kg)


def check_reserve(reserve_fraction: float) -> float:
    if not math.isfinite(reserve_fraction) or not 0.0 <= reserve_fraction < 1.0:
        raise PlannerError(f"reserve fraction must be in [0, 1), got {reserve_fraction:g}")
    return float(reserve_fraction)


def check_altitude(altitude_m: float) -> float:
    # 500 m: well above the 120 m (400 ft) ceiling of open-category drone rules (EU 2019/947,
    # FAA Part 107); a larger number is almost certainly a unit mistake
    if not math.isfinite(altitude_m) or not 0.0 < altitude_m <= 500.0:
        raise PlannerError(f"altitude must be within (0, 500] m, got {altitude_m:g}")
    return float(altitude_m)


def check_speed(speed_ms: float) -> None:
    if not math.isfinite(speed_ms) or speed_ms <= 0.0:
        raise PlannerError(f"cruise speed must be a positive number of m/s, got {speed_ms:g}")


def check_legs(
    spec: PlatformSpec,
    payload_kg: float,
    env: Environment,
    speed_ms: float,
    directions: Sequence[tuple[float, float]],
) -> None:
    """Speed sane and the airspeed needed on each leg within the platform's capability."""
    vmax = max_airspeed_ms(spec, payload_kg, env)
    check_speed(speed_ms)
    if speed_ms > vmax:
        raise PlannerError(
            f"cruise speed {speed_ms:g} m/s is beyond {spec.name}'s maximum airspeed of about "
            f"{vmax:.1f} m/s"
        )
    wx, wy, _ = env.wind_enu_ms
    w = math.hypot(wx, wy)
    if w >= vmax:
        raise PlannerError(
            f"wind {w:g} m/s is faster than {spec.name} can fly against (maximum airspeed about "
            f"{vmax:.1f} m/s)"
        )
    for k, (ux, uy) in enumerate(directions):
        air = math.hypot(speed_ms * ux - wx, speed_ms * uy - wy)
        if air > vmax:
            raise PlannerError(
                f"leg {k + 1} needs {air:.1f} m/s airspeed against the wind at {speed_ms:g} m/s "
                f"ground speed, beyond {spec.name}'s maximum of about {vmax:.1f} m/s"
            )


def check_simulated_time(spec: PlatformSpec, bound_s: float) -> float:
    """``bound_s`` (the simulated-time bound of an endurance/range run) when within
    :data:`MAX_SIMULATED_TIME_S`; otherwise one clear error naming the battery."""
    if not (math.isfinite(bound_s) and 0.0 < bound_s <= MAX_SIMULATED_TIME_S):
        b = spec.battery
        raise PlannerError(
            f"{spec.name}: a {b.capacity_ah:g} Ah ({b.energy_wh:.4g} Wh) battery could last up "
            f"to {bound_s / 3600:.3g} h of flight, beyond the {MAX_SIMULATED_TIME_S / 3600:g} h "
            "the planner simulates (battery.capacity_ah too large?)"
        )
    return bound_s
