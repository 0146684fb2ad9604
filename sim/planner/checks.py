"""Input checks shared by the planner's entry points (one-line PlannerError messages).

The numba-compiled physics (:mod:`sim.physics.quasi_steady`) is imported only where a check
needs a trim, so that a bad input is reported before the physics loads (a second, not 0.2 s).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from sim.flight.mission import PHASE_CODE, PHASES
from sim.physics.atmosphere import Environment
from sim.planner.base import PlannerError
from sim.vehicle.spec import PlatformSpec

if TYPE_CHECKING:
    from sim.planner.qs_mission import PowerTimeline

#: Upper bound of the maximum-airspeed search (m/s), far above any multirotor's speed.
MAX_AIRSPEED_SEARCH_MS = 200.0


def max_airspeed_ms(
    spec: PlatformSpec,
    payload_kg: float = 0.0,
    env: Environment | None = None,
    height_m: float = 0.0,
) -> float:
    """Largest steady level airspeed (m/s) within the tilt and thrust limits at ``height_m``.

    :func:`sim.physics.quasi_steady.max_level_airspeed` (trim with rotor H-force) searched up to
    :data:`MAX_AIRSPEED_SEARCH_MS`; ``env`` defaults to :class:`Environment` (25 C, 50 % RH).
    """
    from sim.physics.quasi_steady import max_level_airspeed

    env = env if env is not None else Environment()
    return max_level_airspeed(spec, payload_kg, env, height_m, MAX_AIRSPEED_SEARCH_MS)[0]


def check_payload_drag(area_m2: float) -> float:
    """The parcel drag area checked: finite, >= 0 and below 1 m^2 (a unit mistake beyond)."""
    if isinstance(area_m2, bool) or not (
        isinstance(area_m2, int | float) and math.isfinite(area_m2) and 0.0 <= area_m2 < 1.0
    ):
        raise PlannerError(f"payload drag area must be within [0, 1) m^2, got {area_m2}")
    return float(area_m2)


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


def check_heading(heading_deg: float) -> float:
    """A compass heading: finite and within one turn either way (a direction is modulo 360)."""
    if not math.isfinite(heading_deg) or abs(heading_deg) > 360.0:
        raise PlannerError(f"heading must be within +-360 deg, got {heading_deg!r}")
    return float(heading_deg)


def check_speed(speed_ms: float) -> None:
    if not math.isfinite(speed_ms) or speed_ms <= 0.0:
        raise PlannerError(f"cruise speed must be a positive number of m/s, got {speed_ms:g}")


def check_station(spec: PlatformSpec, payload_kg: float, env: Environment) -> None:
    """The constant wind is slower than the platform's maximum airspeed (it can hover in it)."""
    vmax = max_airspeed_ms(spec, payload_kg, env)
    w = math.hypot(env.wind_enu_ms[0], env.wind_enu_ms[1])
    if w >= vmax:
        raise PlannerError(
            f"wind {w:g} m/s is faster than {spec.name} can fly against (maximum airspeed "
            f"about {vmax:.1f} m/s)"
        )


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


def check_steady_trim(
    spec: PlatformSpec,
    payload_kg: float,
    env: Environment,
    speed_ms: float,
    max_wind_ms: float,
    timeline: PowerTimeline,
) -> None:
    """Every constant-velocity piece of a quasi-steady flight trims within the platform's tilt
    and thrust limits (the quasi-steady counterpart of :func:`check_legs`: the trim of the
    piece actually flown, in its wind, at its height; so a tailwind may carry the vehicle
    faster over the ground than its maximum airspeed).  A flight whose legs are too short to
    reach the commanded ``speed_ms`` must still command a speed within the platform's
    maximum airspeed.

    The message names what is beyond the limits like :func:`check_legs`: the cruise speed
    itself, the wind, or the airspeed of the first leg that needs too much.
    """
    tilt_max = math.radians(spec.max_tilt_deg)
    ok = (timeline.tilt_rad <= tilt_max) & (
        timeline.thrust_per_rotor_n <= spec.max_thrust_per_rotor_n
    )
    cruise = timeline.steady & (timeline.phase == PHASE_CODE["cruise"])
    bad = np.nonzero(timeline.steady & ~ok)[0]
    if bad.size == 0 and (speed_ms <= 0.0 or np.any(cruise)):
        return
    vmax = max_airspeed_ms(spec, payload_kg, env)
    if speed_ms > vmax and (bad.size > 0 or not np.any(cruise)):
        raise PlannerError(
            f"cruise speed {speed_ms:g} m/s is beyond {spec.name}'s maximum airspeed of about "
            f"{vmax:.1f} m/s"
        )
    if bad.size == 0:
        return
    k = int(bad[0])
    if max_wind_ms >= vmax:
        raise PlannerError(
            f"wind {max_wind_ms:g} m/s is faster than {spec.name} can fly against (maximum "
            f"airspeed about {vmax:.1f} m/s)"
        )
    air = float(timeline.airspeed_ms[k])
    if cruise[k]:
        leg = int(np.sum(cruise[: k + 1]))
        raise PlannerError(
            f"leg {leg} needs {air:.1f} m/s airspeed against the wind at {speed_ms:g} m/s "
            f"ground speed, beyond {spec.name}'s maximum of about {vmax:.1f} m/s"
        )
    raise PlannerError(
        f"the {PHASES[int(timeline.phase[k])]} at {float(timeline.t0_s[k]):.0f} s needs "
        f"{air:.1f} m/s airspeed in the wind, beyond {spec.name}'s limits (maximum level "
        f"airspeed about {vmax:.1f} m/s)"
    )
