"""The lockstep runner: a flight's result does not depend on the batch it is flown in.

One mixed batch (payloads, speeds, winds, turbulence, a diverging flight, a battery that runs
out, a missed waypoint, an infeasible payload, a second platform) is flown as one
``simulate_batch`` call, in reverse order, and every flight alone (K = 1); every logged
number must be identical, as must the worker-process split of ``simulate_many``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sim.flight.lockstep import batch_key
from sim.flight.mission import StraightMission, WaypointMission
from sim.flight.runner import (
    LOG_COLUMNS,
    ExitStatus,
    Job,
    SimConfig,
    simulate,
    simulate_batch,
    simulate_many,
)
from sim.physics.atmosphere import Environment
from sim.vehicle.spec import load_platform


def _mission(distance: float = 120.0, speed: float = 8.0) -> StraightMission:
    return StraightMission(distance_m=distance, cruise_speed_ms=speed, altitude_m=12.0)


def _jobs() -> list[Job]:
    m100 = load_platform("m100")
    small = dataclasses.replace(
        m100, battery=dataclasses.replace(m100.battery, capacity_ah=m100.battery.capacity_ah * 0.01)
    )
    route = WaypointMission(
        waypoints_enu_m=((0.0, 0.0), (60.0, 40.0), (0.0, 80.0)),
        cruise_speed_ms=6.0,
        altitudes_m=(10.0, 15.0, 10.0),
        hover_at_waypoints_s=2.0,
    )
    gusty = Environment(wind_enu_ms=(4.0, 0.0, 0.0), turbulence_sigma_ms=1.0)
    strict = SimConfig(waypoint_tolerance_m=0.001, waypoint_grace_s=0.5)
    return [
        Job("m100", _mission(), payload_kg=0.0),
        Job("m100", _mission(speed=12.0), Environment(wind_enu_ms=(0.0, -5.0, 0.0)), 0, 0.5),
        Job("m100", _mission(speed=5.0), gusty, seed=3, payload_kg=0.25),
        Job("m100", _mission(), payload_kg=0.25, gain_scale=40.0),  # diverges
        Job(small, _mission(distance=400.0, speed=4.0), payload_kg=0.5),  # battery runs out
        Job("m100", _mission(), payload_kg=0.25, config=strict),  # misses its waypoint
        Job("m100", _mission(), payload_kg=50.0),  # infeasible
        Job("m100", route, Environment(temperature_c=5.0, relative_humidity_pct=90.0), 0, 1.0),
        Job("iris", _mission(speed=10.0), Environment(wind_enu_ms=(1.0, 2.0, 0.0)), 0, 0.3),
        Job("m100", _mission(), payload_kg=0.0, config=SimConfig(power_dt_s=0.1)),
    ]


def _assert_same(a, b) -> None:
    assert a.status is b.status
    assert a.reason == b.reason
    for f in ("energy_wh", "energy_control_rate_wh", "landing_error_m", "max_tracking_error_m",
              "flight_time_s", "duration_s"):  # fmt: skip
        x, y = getattr(a, f), getattr(b, f)
        assert x == y or (math.isnan(x) and math.isnan(y)), f
    assert a.extra == b.extra or all(
        a.extra[k] == b.extra[k] or (math.isnan(a.extra[k]) and math.isnan(b.extra[k]))
        for k in a.extra
    )
    assert a.phase_energy_wh == b.phase_energy_wh
    np.testing.assert_array_equal(a.log[list(LOG_COLUMNS)].to_numpy(),
                                  b.log[list(LOG_COLUMNS)].to_numpy())  # fmt: skip
    assert list(a.log["phase"]) == list(b.log["phase"])


@pytest.fixture(scope="module")
def flown():
    jobs = _jobs()
    batch = simulate_batch(jobs, infeasible="result")
    alone = simulate_many(jobs, workers=len(jobs), infeasible="result")  # one flight each
    return jobs, batch, alone


def test_mixed_batch_has_the_outcomes_it_is_meant_to_have(flown) -> None:
    jobs, batch, _ = flown
    st = [r.status for r in batch]
    assert st[0] is st[1] is st[2] is st[7] is st[8] is st[9] is ExitStatus.OK
    assert st[3] in (ExitStatus.TILT_LIMIT, ExitStatus.TRACKING_ERROR, ExitStatus.DIVERGED,
                     ExitStatus.ALTITUDE_LIMIT)  # fmt: skip
    assert st[4] is ExitStatus.BATTERY_DEPLETED
    assert st[5] is ExitStatus.WAYPOINT_MISSED
    assert st[6] is ExitStatus.INFEASIBLE
    # all but the iris flight (and the infeasible one) share one lockstep group
    keys = {batch_key(load_platform("m100"), j.config or SimConfig()) for j in jobs[:6]}
    assert len(keys) == 1


def test_batch_results_bit_identical_to_flying_alone(flown) -> None:
    _, batch, alone = flown
    for a, b in zip(batch, alone, strict=True):
        _assert_same(a, b)


def test_batch_order_does_not_matter(flown) -> None:
    jobs, batch, _ = flown
    rev = simulate_batch(jobs[::-1], infeasible="result")[::-1]
    for a, b in zip(batch, rev, strict=True):
        _assert_same(a, b)


def test_simulate_is_a_batch_of_one(flown) -> None:
    jobs, batch, _ = flown
    j = jobs[2]
    one = simulate(j.platform, j.mission, j.environment, j.seed, j.payload_kg)
    _assert_same(one, batch[2])


def test_infeasible_raises_before_flying() -> None:
    with pytest.raises(ValueError, match="infeasible"):
        simulate_batch(_jobs(), infeasible="nope")
    with pytest.raises(Exception, match="cannot carry"):
        simulate_batch([Job("m100", _mission(), payload_kg=50.0)])
