"""Tests of the planner's quasi-steady mission model (sim/planner/qs_mission.py, discharge.py,
qs_flight.py) and of its agreement with the closed loop on a few representative cases (the
whole grid: tests/test_planner_agreement.py, ``-m slow``)."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from sim import planner
from sim.flight.mission import PHASES, HoverMission, StraightMission, WaypointMission
from sim.physics.atmosphere import Environment
from sim.physics.battery import TheveninBattery
from sim.physics.constants import J_PER_WH
from sim.physics.quasi_steady import trim_power
from sim.planner.discharge import BATTERY_STEP_S, REFINE_STEPS, discharge
from sim.planner.qs_mission import (
    FlightPlan,
    PowerTimeline,
    flight_pieces,
    position_at,
    power_timelines,
    touchdown_s,
)
from sim.vehicle.spec import load_platform

MISSIONS = [
    StraightMission(distance_m=800.0, cruise_speed_ms=9.0, altitude_m=40.0, heading_deg=30.0),
    WaypointMission(waypoints_enu_m=((0, 0), (300, 0), (300, 200), (0, 0)), cruise_speed_ms=11.0,
                    altitudes_m=(20.0, 45.0, 30.0, 25.0), hover_at_waypoints_s=3.0),
    HoverMission(altitude_m=12.0, hover_s=20.0),
    StraightMission(distance_m=12.0, cruise_speed_ms=10.0, altitude_m=1.5),  # triangular
]  # fmt: skip


@pytest.mark.parametrize("mission", MISSIONS)
def test_pieces_reproduce_the_trajectory_set_points(mission) -> None:
    traj = mission.build(0.0)
    pieces = traj.pieces()
    assert pieces[0].t0 == 0.0
    for a, b in itertools.pairwise(pieces):
        assert b.t0 == pytest.approx(a.t0 + a.duration, abs=1e-9)  # contiguous
    assert pieces[-1].t0 + pieces[-1].duration == pytest.approx(traj.end_time, abs=1e-9)
    rng = np.random.default_rng(3)
    for t in np.sort(rng.uniform(0.0, traj.end_time, 300)):
        ref, ph = traj.sample(float(t))
        k = max(i for i, pc in enumerate(pieces) if pc.t0 <= t)
        pc = pieces[k]
        tau = t - pc.t0
        pos = [pc.p0[i] + pc.v0[i] * tau + 0.5 * pc.accel[i] * tau * tau for i in range(3)]
        vel = [pc.v0[i] + pc.accel[i] * tau for i in range(3)]
        np.testing.assert_allclose(pos, ref[0:3], atol=1e-6)
        np.testing.assert_allclose(vel, ref[3:6], atol=1e-6)
        np.testing.assert_allclose(pc.accel, ref[6:9], atol=1e-9)
        assert ph == pc.phase
        np.testing.assert_allclose(position_at(pieces, float(t)), ref[0:3], atol=1e-6)


def _plan(spec, payload, mission, env=None, wind=None) -> FlightPlan:
    env = env or Environment()
    cda = spec.drag_coefficient * spec.frontal_area_m2
    return FlightPlan(flight_pieces(mission, touchdown_s(spec)), spec.total_mass(payload), cda,
                      env, wind)  # fmt: skip


@pytest.mark.parametrize("name", ["m100", "iris", "octocopter"])
def test_cruise_power_is_the_trim_of_the_same_physics(name: str) -> None:
    # heading east = nose first (the closed loop holds the nose east): the quasi-steady cruise
    # power is exactly sim.physics.quasi_steady.trim_power at the cruise height
    spec = load_platform(name)
    env = Environment(temperature_c=10.0, relative_humidity_pct=70.0)
    m = StraightMission(distance_m=2000.0, cruise_speed_ms=12.0, altitude_m=60.0, heading_deg=90.0)
    tl = power_timelines(spec, [_plan(spec, 0.2, m, env)])[0]
    cruise = tl.power_w[tl.phase == PHASES.index("cruise")]
    assert len(cruise) == 1  # one constant-velocity piece, evaluated once
    trim = trim_power(spec, 0.2, 12.0, env=env, height_m=60.0).electrical_power_w
    assert cruise[0] == pytest.approx(trim, rel=1e-9)
    hover = tl.power_w[tl.phase == PHASES.index("landing")][-1]  # the touchdown hover
    assert hover == pytest.approx(trim_power(spec, 0.2, 0.0, env=env).electrical_power_w)


def test_timeline_covers_the_flight_and_sums_its_energy() -> None:
    spec = load_platform("typhoon_h480")
    m = MISSIONS[1]
    tl = power_timelines(spec, [_plan(spec, 1.0, m)])[0]
    end = m.build(0.0).end_time
    assert tl.duration_s == pytest.approx(end + 18.0 * spec.motor_time_constant_s)
    np.testing.assert_allclose(tl.t0_s[1:], tl.t0_s[:-1] + tl.dt_s[:-1], atol=1e-9)
    assert set(PHASES[k] for k in tl.phase) == {
        "takeoff", "climb", "accelerate", "cruise", "decelerate", "hover", "descend", "landing"
    }  # fmt: skip
    # accelerating takes more power than the cruise it leads to, decelerating less
    acc = tl.power_w[tl.phase == PHASES.index("accelerate")]
    dec = tl.power_w[tl.phase == PHASES.index("decelerate")]
    assert acc.max() > tl.power_w[tl.phase == PHASES.index("cruise")].max() > dec.min()


def test_batched_missions_equal_single_ones() -> None:
    # elementwise: a mission's timeline does not depend on the others in the array call
    spec = load_platform("m100")
    plans = [_plan(spec, p, m) for p in (0.0, 0.5) for m in MISSIONS]
    together = power_timelines(spec, plans)
    for plan, tl in zip(plans, together, strict=True):
        alone = power_timelines(spec, [plan])[0]
        np.testing.assert_array_equal(alone.power_w, tl.power_w)
        np.testing.assert_array_equal(alone.dt_s, tl.dt_s)


def _constant(power_w: float, duration_s: float) -> PowerTimeline:
    n = 1
    one = np.ones(n)
    return PowerTimeline(np.zeros(n), duration_s * one, power_w * one, np.zeros(n, np.int8),
                         one.astype(bool), one, one, one)  # fmt: skip


def test_discharge_matches_the_battery_stepped_finely() -> None:
    spec = load_platform("iris")
    temp, p = 15.0, 150.0
    d = discharge(spec.battery, temp, _constant(p, 5000.0))
    # reference: the closed loop's battery at the closed loop's 20 ms step
    bat = TheveninBattery(spec.battery, temp)
    t, soc_at = 0.0, {}
    while True:
        soc_at[round(t, 2)] = bat.soc
        if bat.step_power(p, 0.02).depleted:
            break
        t += 0.02
    assert d.depleted and d.end_s == pytest.approx(t, abs=0.5)
    assert d.end_s < 5000.0
    assert d.energy_wh == pytest.approx(p * d.end_s / J_PER_WH)
    # the state of charge at the 20 % mark
    t20 = d.time_at_soc(0.2)
    ref = min(k for k, s in soc_at.items() if s <= 0.2)
    assert t20 == pytest.approx(ref, abs=0.5)
    assert d.energy_until_wh(t20) == pytest.approx(p * t20 / J_PER_WH)
    assert math.isnan(d.time_at_soc(-0.1))
    # the cut-off time is resolved by the refined last step
    assert np.min(d.dt_s) == pytest.approx(BATTERY_STEP_S / REFINE_STEPS)


def test_discharge_without_cutoff_ends_with_the_flight() -> None:
    spec = load_platform("m100")
    d = discharge(spec.battery, 25.0, _constant(300.0, 100.0))
    assert not d.depleted and d.end_s == 100.0
    assert d.soc_final == pytest.approx(d.soc_end[-1])
    assert len(d.t_s) == math.ceil(100.0 / BATTERY_STEP_S)


def test_estimate_names_its_model_and_is_deterministic() -> None:
    kw = {"distance_m": 3000.0, "speed_ms": 11.0, "calibration": False,
          "environment": planner.weather(4.0, 45.0)}  # fmt: skip
    a = planner.estimate("m100", 0.3, **kw)
    assert a.model == "quasi_steady" and a.completed and a.feasible
    assert a == planner.estimate("m100", 0.3, **kw)
    assert a.trace is not None and len(a.trace.t_s) == len(a.trace.phase)
    assert a.trace.power_w @ np.diff([*a.trace.t_s, a.flight_time_s]) / J_PER_WH == (
        pytest.approx(a.energy_wh)
    )
    with pytest.raises(planner.PlannerError, match="model must be one of"):
        planner.estimate("m100", 0.3, model="magic", **kw)


def test_turbulence_needs_the_closed_loop() -> None:
    env = planner.weather(3.0, 0.0, turbulence_sigma_ms=1.0)
    with pytest.raises(planner.PlannerError, match="closed loop only"):
        planner.estimate("m100", distance_m=100.0, environment=env, calibration=False)


def test_battery_runs_out_mid_mission() -> None:
    e = planner.estimate("iris", 0.5, distance_m=12000.0, speed_ms=4.0, calibration=False)
    assert not e.completed and not e.feasible
    assert e.reason.startswith("mission failed: battery depleted at t=")
    assert e.flight_time_s < 12000.0 / 4.0


def test_trim_check_messages() -> None:
    # a tailwind makes the airspeed lower than the ground speed: the trim of the flown piece
    # decides, not the ground speed
    from sim.planner.checks import max_airspeed_ms

    vmax = max_airspeed_ms(load_platform("m100"), 0.0)
    fast = math.floor(vmax) + 2.0
    tail = planner.weather(5.0, 180.0)  # from the south, flying north
    e = planner.estimate("m100", distance_m=2000.0, speed_ms=fast, environment=tail,
                         calibration=False)  # fmt: skip
    assert e.completed
    with pytest.raises(planner.PlannerError, match="beyond m100's maximum airspeed"):
        planner.estimate("m100", distance_m=2000.0, speed_ms=fast, calibration=False)
    head = planner.weather(vmax - 8.0, 0.0)
    with pytest.raises(planner.PlannerError, match="leg 1 needs"):
        planner.estimate("m100", distance_m=2000.0, speed_ms=10.0, environment=head,
                         calibration=False)  # fmt: skip


# ----- agreement with the closed loop on a few cases (the grid: -m slow) -----------------------


@pytest.mark.parametrize(
    ("name", "payload", "speed", "wind_from"),
    [("m100", 0.5, 10.0, 0.0), ("typhoon_h480", 2.0, 15.0, 90.0), ("iris", 0.1, 3.0, None)],
)
def test_agrees_with_the_closed_loop(name, payload, speed, wind_from) -> None:
    from sim.planner.agreement import TOLERANCE, _route

    env = planner.weather(5.0, wind_from) if wind_from is not None else None
    kw = {"route": _route(), "speed_ms": speed, "environment": env, "calibration": False}
    qs = planner.estimate(name, payload, **kw)
    cl = planner.estimate(name, payload, model="closed_loop", **kw)
    assert cl.model == "closed_loop" and qs.model == "quasi_steady"
    assert qs.completed == cl.completed
    assert abs(qs.energy_wh / cl.energy_wh - 1.0) < TOLERANCE
    assert abs(qs.flight_time_s / cl.flight_time_s - 1.0) < TOLERANCE
    assert abs(qs.soc_landing - cl.soc_landing) < 0.005


def test_endurance_agrees_with_the_closed_loop() -> None:
    from sim.planner.agreement import TOLERANCE

    # a quarter of the battery keeps the closed loop short; the cut-off and reserve times are
    # then set by the same battery physics
    spec = load_platform("m100")
    small = dataclasses.replace(spec, battery=dataclasses.replace(spec.battery, capacity_ah=1.0))
    qs = planner.endurance(small, 0.25)
    cl = planner.endurance(small, 0.25, model="closed_loop")
    assert abs(qs.endurance_s / cl.endurance_s - 1.0) < TOLERANCE
    assert abs(qs.to_cutoff_s / cl.to_cutoff_s - 1.0) < TOLERANCE
    rq = planner.max_range(small, 0.25, speed_ms=12.0)
    rc = planner.max_range(small, 0.25, speed_ms=12.0, model="closed_loop")
    assert abs(rq.range_m / rc.range_m - 1.0) < TOLERANCE
    assert rq.model == "quasi_steady" and rc.model == "closed_loop"
