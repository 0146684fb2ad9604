"""Closed-loop behaviour tests of the runner (sim.flight.runner)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sim.flight.mission import HoverMission, StraightMission, WaypointMission
from sim.flight.runner import (
    LOG_COLUMNS,
    InfeasibleError,
    Job,
    SimConfig,
    energy_wh_eq1,
    simulate,
    simulate_many,
)
from sim.flight.status import ExitStatus
from sim.physics.aero import parasite_drag, parasite_drag_force
from sim.physics.atmosphere import Environment
from sim.vehicle.spec import load_platform

SHORT = 300.0  # m, default-suite cruise distance (the paper's 5 km is in the slow tests)


def test_energy_eq1_exact_for_constant_power() -> None:
    t = np.linspace(0.0, 3600.0, 37)
    assert energy_wh_eq1(t, np.full(37, 20.0), np.full(37, 5.0)) == pytest.approx(100.0)
    # linear power: trapezoid exact too
    v = np.full(37, 10.0)
    i = np.linspace(0.0, 10.0, 37)
    assert energy_wh_eq1(t, v, i) == pytest.approx(50.0)
    with pytest.raises(ValueError, match="increasing"):
        energy_wh_eq1([0.0, 0.0], [1.0, 1.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="at least 2"):
        energy_wh_eq1([0.0], [1.0], [1.0])


def test_component_drag_matches_vector_drag() -> None:
    rng = np.random.default_rng(1)
    for _ in range(20):
        v = rng.normal(0, 10, 3)
        rho, cd, a = 1.1 + rng.random() * 0.2, 0.3, 0.09
        np.testing.assert_allclose(
            parasite_drag(*v, rho, cd * a),
            parasite_drag_force(v, rho, cd, a),
            rtol=1e-12,
            atol=1e-15,
        )


@pytest.mark.parametrize("wind", [(0.0, 0.0, 0.0), (3.0, -2.0, 0.0)])
def test_hover_holds_position(wind) -> None:
    res = simulate("m100", HoverMission(altitude_m=10.0, hover_s=30.0),
                   Environment(wind_enu_ms=wind), payload_kg=0.25)  # fmt: skip
    assert res.success, res.reason
    log = res.log
    hov = log[
        (log["phase"] == "hover")
        & (log["t_s"] > log.loc[log["phase"] == "hover", "t_s"].min() + 15)
    ]
    assert len(hov) > 100
    err = np.hypot(hov["x"], hov["y"])
    # in wind the drag on body and rotors is taken up by the position integrator: a transient
    # of ~0.1 m decays to ~1 cm; in calm air it stays at mm level
    assert err.max() < (0.03 if wind == (0.0, 0.0, 0.0) else 0.15)
    assert err.iloc[-20:].max() < 0.03
    assert (hov["z"] - 10.0).abs().max() < 0.03
    assert res.landing_error_m < 0.3  # touchdown in wind, integrators frozen on contact


def test_log_and_energy_bookkeeping() -> None:
    res = simulate("iris", StraightMission(distance_m=SHORT, cruise_speed_ms=10.0,
                                           altitude_m=20.0, idle_before_s=2.0, idle_after_s=2.0),
                   payload_kg=0.3)  # fmt: skip
    assert res.success, res.reason
    log = res.log
    assert list(log.columns) == [*LOG_COLUMNS, "phase"]
    dt = np.diff(log["t_s"])
    np.testing.assert_allclose(dt, 0.1, atol=1e-9)  # 10 Hz like the real data
    assert res.energy_wh == pytest.approx(
        energy_wh_eq1(log["t_s"], log["voltage_v"], log["current_a"]), rel=1e-12
    )
    assert sum(res.phase_energy_wh.values()) == pytest.approx(res.energy_wh, rel=1e-12)
    assert abs(res.energy_sampling_error) < 0.005  # 10 Hz trapezoid vs control-rate integral
    phases = list(dict.fromkeys(log["phase"].astype(str)))
    assert phases[0] == "idle_before" and phases[-1] == "idle_after"
    assert {"takeoff", "climb", "accelerate", "cruise", "decelerate", "descend", "landing"} <= set(
        phases
    )
    # on the ground with motors off only the avionics draw power
    idle = log[log["phase"] == "idle_before"]
    spec = load_platform("iris")
    np.testing.assert_allclose(idle["power_w"], spec.avionics_power_w, rtol=0.02)
    assert log["soc"].is_monotonic_decreasing


@pytest.mark.parametrize("speed", [2.0, 10.0, 16.0])
def test_straight_mission_lands_at_goal(speed: float) -> None:
    dist = 60.0 if speed == 2.0 else SHORT
    m = StraightMission(distance_m=dist, cruise_speed_ms=speed, altitude_m=20.0, heading_deg=30.0)
    res = simulate("m100", m, payload_kg=0.25)
    assert res.success, res.reason
    assert res.landing_error_m < 1.0
    cruise = res.log[res.log["phase"] == "cruise"]
    gs = np.hypot(cruise["vx"], cruise["vy"])
    assert gs.mean() == pytest.approx(speed, rel=0.01)


def _straight(speed=10.0, heading=0.0):
    return StraightMission(distance_m=SHORT, cruise_speed_ms=speed, altitude_m=20.0,
                           heading_deg=heading)  # fmt: skip


def test_headwind_costs_energy_crosswind_still_tracks() -> None:
    calm = simulate("iris", _straight(), payload_kg=0.3)
    head = simulate("iris", _straight(), Environment(wind_enu_ms=(0.0, -5.0, 0.0)), payload_kg=0.3)
    cross = simulate("iris", _straight(), Environment(wind_enu_ms=(6.0, 0.0, 0.0)), payload_kg=0.3)
    for r in (calm, head, cross):
        assert r.success, r.reason
    # take-off/landing dominate a 300 m flight (and hovering in wind is cheaper), so compare
    # the cruise phase too: 15 m/s airspeed instead of 10 m/s at the same ground speed
    assert head.energy_wh > calm.energy_wh
    assert head.phase_energy_wh["cruise"] > 1.1 * calm.phase_energy_wh["cruise"]
    cr = cross.log[cross.log["phase"].isin(["accelerate", "cruise", "decelerate"])]
    assert cr["x"].abs().max() < 1.0  # stays on the line x = 0 despite a 6 m/s crosswind
    assert cross.landing_error_m < 1.0
    # airspeed during cruise reflects the wind
    hc = head.log[head.log["phase"] == "cruise"]
    assert hc["airspeed_ms"].mean() == pytest.approx(15.0, rel=0.02)


def test_waypoint_route_returns_home() -> None:
    wps = ((0.0, 0.0), (80.0, 0.0), (80.0, 60.0), (0.0, 0.0))
    m = WaypointMission(waypoints_enu_m=wps, cruise_speed_ms=8.0,
                        altitudes_m=(15.0, 20.0, 20.0, 15.0),
                        idle_before_s=1.0, idle_after_s=1.0)  # fmt: skip
    res = simulate("m100", m, payload_kg=0.25)
    assert res.success, res.reason
    assert res.landing_error_m < 1.0
    assert res.log["z"].max() == pytest.approx(20.0, abs=0.5)


def test_infeasible_payload_raises_with_max_payload() -> None:
    spec = load_platform("iris")
    with pytest.raises(InfeasibleError) as ei:
        simulate("iris", _straight(), payload_kg=5.0)
    msg = str(ei.value)
    assert "iris" in msg and "5 kg" in msg and f"{spec.max_payload_kg:.3f} kg" in msg
    res = simulate_many([Job("iris", _straight(), payload_kg=5.0)], workers=1, infeasible="result")
    assert not res[0].success and res[0].reason.startswith("infeasible")
    assert math.isnan(res[0].energy_wh)


def test_divergence_reported() -> None:
    bad = simulate("iris", _straight(), payload_kg=0.3, gain_scale=40.0)
    assert not bad.success
    assert any(k in bad.reason for k in ("tilt", "tracking", "NaN", "height"))
    storm = simulate("iris", _straight(), Environment(wind_enu_ms=(0.0, -40.0, 0.0)),
                     payload_kg=0.3)  # fmt: skip
    assert not storm.success and storm.reason != "ok"


def test_waypoint_not_reached_in_time() -> None:
    cfg = SimConfig(waypoint_tolerance_m=0.001, waypoint_grace_s=0.5)
    res = simulate("iris", _straight(), payload_kg=0.3, config=cfg)
    assert not res.success and "did not reach" in res.reason


def test_checkpoint_passed_just_before_its_schedule_counts_as_reached() -> None:
    """A 16 kg octocopter decelerating from 20 m/s passes within the tolerance of the end of
    cruise just before its schedule and overshoots it by ~7 m just after; from then on the
    descent set-point moves away, so a check from the schedule on never saw it (the realistic
    Octocopter's beyond-grid speeds of Experiment 2 were all flagged 'waypoint missed')."""
    from pathlib import Path

    from sim.vehicle.spec import load_platform

    fixture = Path(__file__).parent / "fixtures" / "platforms"
    spec = load_platform(fixture / "octocopter_realistic_advance_ratio.yaml")
    m = StraightMission(distance_m=1000.0, cruise_speed_ms=20.0, altitude_m=50.0)
    res = simulate(spec, m, payload_kg=2.0)
    assert res.success, res.reason
    assert float(res.log["y"].max()) > 1000.0 + SimConfig().waypoint_tolerance_m  # overshoot


def test_battery_depletion() -> None:
    cfg = SimConfig(initial_soc=0.03)
    res = simulate("iris", _straight(speed=5.0), payload_kg=0.3, config=cfg)
    assert not res.success and "battery depleted" in res.reason
    assert res.status is ExitStatus.BATTERY_DEPLETED
    # (endurance and range to cut-off: tests/test_planner.py, the planner owns that API)


def _same(a, b) -> None:
    assert a.energy_wh == b.energy_wh
    assert a.reason == b.reason
    np.testing.assert_array_equal(a.log[list(LOG_COLUMNS)].to_numpy(),
                                  b.log[list(LOG_COLUMNS)].to_numpy())  # fmt: skip
    assert list(a.log["phase"]) == list(b.log["phase"])
    assert a.phase_energy_wh == b.phase_energy_wh


def test_determinism_and_worker_independence() -> None:
    env = Environment(wind_enu_ms=(2.0, 1.0, 0.0), turbulence_sigma_ms=1.0)
    m = StraightMission(distance_m=150.0, cruise_speed_ms=10.0, altitude_m=15.0)
    a = simulate("iris", m, env, seed=7, payload_kg=0.3)
    b = simulate("iris", m, env, seed=7, payload_kg=0.3)
    c = simulate("iris", m, env, seed=8, payload_kg=0.3)
    assert a.success, a.reason
    _same(a, b)
    assert c.energy_wh != a.energy_wh
    jobs = [Job("iris", m, env, seed=s, payload_kg=0.3) for s in (7, 8, 9)]
    r1 = simulate_many(jobs, workers=1)
    as_maps = [{f.name: getattr(j, f.name) for f in dataclasses.fields(j)} for j in jobs]
    r2 = simulate_many(as_maps, workers=2)
    for x, y in zip(r1, r2, strict=True):
        _same(x, y)
    _same(r1[0], a)


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="payload_kg"):
        simulate("iris", _straight(), payload_kg=-1.0)
    with pytest.raises(TypeError, match="mission"):
        simulate("iris", "not a mission")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="integer multiple"):
        SimConfig(physics_dt_s=0.003, control_dt_s=0.02)
    with pytest.raises(ValueError, match="workers"):
        simulate_many([], workers=0)


@pytest.mark.slow
@pytest.mark.parametrize("speed", [2.0, 10.0, 16.0])
def test_paper_5km_mission_lands_at_goal(speed: float) -> None:
    spec = load_platform("m100")
    if speed == 2.0:
        # 5 km at 2 m/s takes ~45 min, beyond the M100's ~27 min hover endurance (the run
        # without this reports "battery depleted"); a triple battery isolates the flight control
        spec = dataclasses.replace(
            spec,
            battery=dataclasses.replace(spec.battery, capacity_ah=3 * spec.battery.capacity_ah),
        )
    m = StraightMission(distance_m=5000.0, cruise_speed_ms=speed, altitude_m=50.0)
    res = simulate(spec, m, payload_kg=0.25)
    assert res.success, res.reason
    assert res.landing_error_m < 1.0


@pytest.mark.slow
def test_m100_cannot_fly_5km_at_2ms_on_its_battery() -> None:
    m = StraightMission(distance_m=5000.0, cruise_speed_ms=2.0, altitude_m=50.0)
    res = simulate("m100", m, payload_kg=0.25)
    assert not res.success and "battery depleted" in res.reason


def test_underpowered_vehicle_reports_ground_contact() -> None:
    """Hover needing 98 % of max thrust passes a relaxed feasibility limit but cannot climb."""
    spec = load_platform("iris")
    spec = dataclasses.replace(spec, max_hover_thrust_share=0.999)
    payload = 0.98 * spec.max_total_thrust_n / 9.80665 - spec.mass_kg
    res = simulate(spec, _straight(), payload_kg=payload)
    assert not res.success
    assert "ground contact" in res.reason or "did not reach" in res.reason


def test_power_chain_at_log_rate_keeps_eq1_energy() -> None:
    """power_dt_s = log period: every logged V, I is freshly solved, so Eq. (1) is unchanged
    (the electrical power does not depend on the battery state); only the battery state
    integrates at the coarser step."""
    mission = StraightMission(distance_m=400.0, cruise_speed_ms=8.0, altitude_m=15.0)
    env = Environment(wind_enu_ms=(2.0, -3.0, 0.0))
    fine = simulate("iris", mission, env, 3, 0.3)
    coarse = simulate("iris", mission, env, 3, 0.3, config=SimConfig(power_dt_s=0.1))
    assert fine.success and coarse.success
    assert coarse.energy_wh == pytest.approx(fine.energy_wh, rel=1e-9)
    assert coarse.log["soc"].iloc[-1] == pytest.approx(fine.log["soc"].iloc[-1], abs=1e-3)
    # the voltage sag follows the (slightly coarser) battery state: a few mV at most
    dv = np.abs(coarse.log["voltage_v"].to_numpy() - fine.log["voltage_v"].to_numpy())
    assert dv.max() < 0.05
    assert coarse.energy_control_rate_wh == pytest.approx(coarse.energy_wh, rel=1e-3)


@pytest.mark.parametrize("power_dt", [0.03, 0.2, 0.0])
def test_power_dt_must_fit_control_and_log_periods(power_dt: float) -> None:
    with pytest.raises(ValueError, match="power_dt_s"):
        SimConfig(power_dt_s=power_dt)


def _octocopter_realistic():
    from pathlib import Path

    fixture = Path(__file__).parent / "fixtures" / "platforms"
    return load_platform(fixture / "octocopter_realistic_advance_ratio.yaml")


def _tilt_deg(log) -> np.ndarray:
    return np.degrees(np.arccos(np.clip(np.cos(log["roll"]) * np.cos(log["pitch"]), -1.0, 1.0)))


@pytest.mark.parametrize(("wind_ms", "from_x_deg"), [(5.0, 0.0), (3.0, 15.0)])
def test_landing_in_wind_does_not_rock_onto_the_downwind_feet(
    wind_ms: float, from_x_deg: float
) -> None:
    """Issue 20: the 19 kg octocopter landing in wind touched down on its upwind feet, rocked
    onto its downwind feet and, still at ~0.8 of hover thrust with its position loop on, tipped
    over them (Experiment 3, 15 and 16 m/s in a 5 m/s crosswind: "tilt 58 deg"). With the ground
    contact handled as PX4 does (thrust to idle, no correction) it stands on its feet: the tilt
    after touching down stays within the tilt it held against the wind in the air (before the fix
    it rose to 13.0 and 7.5 deg here, against at most 5.2 and 3.0 deg in the hover)."""
    a = math.radians(from_x_deg)
    env = Environment(wind_enu_ms=(wind_ms * math.cos(a), wind_ms * math.sin(a), 0.0))
    res = simulate(_octocopter_realistic(), HoverMission(altitude_m=8.0, hover_s=2.0), env,
                   payload_kg=5.0)  # fmt: skip
    assert res.success, res.reason
    tilt = _tilt_deg(res.log)
    phase = res.log["phase"]
    in_air = float(tilt[(phase == "hover").to_numpy()].max())
    on_ground = float(tilt[phase.isin(["landing", "idle_after"]).to_numpy()].max())
    assert in_air > 1.0  # the wind does tilt it
    assert on_ground <= in_air + 0.5


@pytest.mark.slow
@pytest.mark.parametrize("speed", [15.0, 16.0])
def test_octocopter_5km_in_5ms_crosswind_lands(speed: float) -> None:
    """The failing Experiment 3 runs themselves (realistic Octocopter, 5 kg, 5 m/s crosswind,
    15 and 16 m/s): they tipped over at touchdown before the ground-contact fix."""
    m = StraightMission(distance_m=5000.0, cruise_speed_ms=speed, altitude_m=50.0, heading_deg=0.0)
    res = simulate(_octocopter_realistic(), m, Environment(wind_enu_ms=(5.0, 0.0, 0.0)),
                   payload_kg=5.0, config=SimConfig(power_dt_s=0.1))  # fmt: skip
    assert res.success, res.reason
    landed = res.log[res.log["phase"].isin(["landing", "idle_after"])]
    assert float(np.max(_tilt_deg(landed).to_numpy())) < 5.0  # 3.1 deg against the wind
