"""The steady-cruise window of Experiments 2-3 (sim.experiments.exp23.shortcut).

Fast tests check the cut and the extension on short missions; the slow test flies 5 km missions
in full (the reference) and with the window, on platforms, speeds and winds of the sweep.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sim.experiments.exp23.points import Point, Scenario
from sim.experiments.exp23.run import run_point
from sim.experiments.exp23.shortcut import CruiseWindow, _cruise_s, extend, shortened, steady
from sim.flight.mission import StraightMission
from sim.flight.result import LOG_COLUMNS
from sim.flight.runner import SimConfig, simulate
from sim.physics.atmosphere import Environment
from sim.vehicle.spec import load_platform

SMALL = CruiseWindow(settle_s=30.0, window_s=10.0, min_cut_s=1.0)
CFG = SimConfig(power_dt_s=0.1)


def test_the_cut_is_a_multiple_of_the_log_period_and_keeps_settle_plus_window() -> None:
    m = StraightMission(distance_m=5000.0, cruise_speed_ms=4.0, altitude_m=50.0)
    w = CruiseWindow()
    short, delta = shortened(m, w)
    assert abs(delta / w.log_dt_s - round(delta / w.log_dt_s)) < 1e-9
    kept = _cruise_s(short)
    assert w.settle_s + w.window_s <= kept + 1e-9 < w.settle_s + w.window_s + w.log_dt_s
    assert _cruise_s(m) - kept == pytest.approx(delta, abs=1e-9)
    assert short.distance_m == pytest.approx(m.distance_m - 4.0 * delta)
    # a cruise that cannot save the minimum is flown as it is
    assert shortened(StraightMission(distance_m=1500.0, cruise_speed_ms=16.0), w) is None


@pytest.fixture(scope="module")
def flown():
    full = StraightMission(distance_m=1200.0, cruise_speed_ms=10.0, altitude_m=20.0)
    short, delta = shortened(full, SMALL)
    spec = load_platform("iris")
    env = Environment(wind_enu_ms=(0.0, -3.0, 0.0))
    res = simulate(spec, short, env, 0, 0.3, config=CFG)
    return spec, full, delta, res, simulate(spec, full, env, 0, 0.3, config=CFG)


def test_extension_adds_the_window_power_over_the_cut(flown) -> None:
    spec, full, delta, res, ref = flown
    ext = extend(res, spec, full, delta, SMALL, 25.0, CFG)
    p = ext.extra["cruise_window_power_w"]
    assert ext.energy_wh == pytest.approx(res.energy_wh + p * delta / 3600.0, rel=1e-12)
    assert ext.phase_energy_wh["cruise"] == pytest.approx(
        res.phase_energy_wh["cruise"] + p * delta / 3600.0, rel=1e-12
    )
    assert ext.flight_time_s == pytest.approx(res.flight_time_s + delta)
    assert ext.duration_s == pytest.approx(res.duration_s + delta)
    t = ext.log["t_s"].to_numpy()
    assert np.all(np.diff(t) > 0) and len(ext.log) == len(res.log) + round(delta / 0.1)
    # the landing point moved along the track (north) by v * delta
    assert float(ext.log["y"].iloc[-1] - res.log["y"].iloc[-1]) == pytest.approx(10.0 * delta)
    # against the full flight
    assert ext.energy_wh == pytest.approx(ref.energy_wh, rel=1e-5)
    assert len(ext.log) == len(ref.log)
    np.testing.assert_allclose(t, ref.log["t_s"].to_numpy(), atol=1e-9)


def test_a_failed_flight_is_not_extended(flown) -> None:
    spec, full, delta, _, _ = flown
    failed = simulate(spec, full, Environment(), 0, 0.3, gain_scale=40.0, config=CFG)
    assert not failed.success
    assert extend(failed, spec, full, delta, SMALL, 25.0, CFG) is failed
    with pytest.raises(ValueError, match="log rate"):
        extend(failed, spec, full, delta, SMALL, 25.0, SimConfig())


MISSION = {"distance_m": 1000.0, "altitude_m": 20.0, "heading_deg": 0.0, "power_dt_s": 0.1}


def test_turbulent_points_and_exact_fly_in_full() -> None:
    gusty = Point("iris", 0.3, 10.0, Scenario("turbulence", turbulence_sigma_ms=0.75), draw=1)
    calm = Point("iris", 0.3, 10.0, Scenario("b"))
    longer = {**MISSION, "distance_m": 2500.0}
    for pt in (gusty, calm):
        exact = run_point(pt, longer, 10.0, window=None)
        with_w = run_point(pt, longer, 10.0, window=CruiseWindow())
        if pt is gusty:
            assert with_w == exact or all(
                with_w[k] == exact[k] or (with_w[k] != with_w[k] and exact[k] != exact[k])
                for k in exact
            )
        else:
            assert with_w["energy_wh"] != exact["energy_wh"]  # the window was used
            assert with_w["energy_wh"] == pytest.approx(exact["energy_wh"], rel=1e-5)


def test_a_window_still_settling_is_not_steady(flown) -> None:
    """The same flight's window after 5 s of cruise (the acceleration's transient still there)
    is not steady, after 30 s it is; a window whose vehicle falls behind its set-point is not."""
    _, _, _, res, _ = flown
    log = res.log
    cruise = log[log["phase"] == "cruise"][list(LOG_COLUMNS)].to_numpy(float)
    early, late = cruise[50:150], cruise[-100:]
    assert steady(late, SMALL) and not steady(early, SMALL)
    behind = late.copy()
    behind[:, LOG_COLUMNS.index("y_ref")] += np.linspace(0.0, 0.05, len(late))  # 5 cm in 10 s
    assert not steady(behind, SMALL)


@pytest.mark.parametrize(
    ("share", "where"), [(0.16, "in the cut cruise"), (0.2, "after it"), (0.11, "short fails")]
)
def test_a_flown_pack_at_its_cut_off_ends_the_flight_where_the_full_one_ends(share, where) -> None:
    """A cold, small pack reaches its cut-off in the part of the cruise that was cut (found by
    replaying the pack on the extended power), after it, or already in the short flight after
    its cut cruise (then the point is flown again in full): the same verdict, time and charge
    as the full flight, to the printed digit."""
    iris = load_platform("iris")
    small = dataclasses.replace(
        iris,
        battery=dataclasses.replace(iris.battery, capacity_ah=iris.battery.capacity_ah * share),
    )
    pt = Point("iris", 0.3, 10.0, Scenario("cold", temperature_c=0.0, wind_along_ms=-5.0))
    full = run_point(pt, MISSION, 1.0, spec=small, window=None)
    short = run_point(pt, MISSION, 1.0, spec=small, window=SMALL)
    assert full["exit_status"] == "battery_depleted" and math.isnan(full["energy_wh"]), where
    assert "capacity_x1: battery depleted at t=" in full["infeasible_reason"]
    for k in ("feasible", "exit_status", "battery", "infeasible_reason"):
        assert short[k] == full[k], (where, k)


# 5 km missions of the sweep: (platform, payload, speed, wind along, wind across)
SWEEP = [
    ("iris", 0.5, 2.0, 0.0, 5.0),
    ("iris", 0.5, 12.0, -5.0, 0.0),
    ("typhoon_h480", 1.0, 6.0, -10.0, 0.0),
    ("octocopter", 5.0, 16.0, 0.0, 10.0),
    ("octocopter", 5.0, 3.0, 10.0, 0.0),
]


@pytest.mark.slow
@pytest.mark.parametrize(("platform", "payload", "speed", "along", "cross"), SWEEP)
def test_window_against_the_full_flight(platform, payload, speed, along, cross) -> None:
    """The full flight is the reference: energy, cruise energy, real-pack charge within 1e-5
    (measured: at most 4e-6 on these points) and the same verdict."""
    mission = {"distance_m": 5000.0, "altitude_m": 50.0, "heading_deg": 0.0, "power_dt_s": 0.1}
    pt = Point(platform, payload, speed, Scenario("w", wind_along_ms=along, wind_cross_ms=cross))
    full = run_point(pt, mission, 10.0, window=None)
    short = run_point(pt, mission, 10.0, window=CruiseWindow())
    assert (short["feasible"], short["exit_status"]) == (full["feasible"], full["exit_status"])
    for k in ("energy_wh", "cruise_energy_wh", "energy_real_battery_wh", "real_pack_charge_ah"):
        if math.isnan(full[k]):
            assert math.isnan(short[k]), k
        else:
            assert short[k] == pytest.approx(full[k], rel=1e-5), k
    assert short["flight_time_s"] == pytest.approx(full["flight_time_s"], rel=1e-4)


def test_fly_beyond_flies_every_round_with_the_window(monkeypatch) -> None:
    """Rules exp2_beyond and exp3_beyond fly their extension rounds through run_batch with the
    window they were given (None under ``exact``): every round, not only the first."""
    import pandas as pd

    from sim.experiments.exp23 import run

    seen: list[tuple[list[float], object]] = []

    def fake(points, mission, factor, realistic=None, window=None):  # energy falls with speed
        seen.append(([p.speed_ms for p in points], window))
        rows = [{c: math.nan for c in run.ROW_COLUMNS} for _ in points]
        for r, p in zip(rows, points, strict=True):
            r.update(key=p.key, speed_ms=p.speed_ms, energy_wh=100.0 - p.speed_ms)
        return pd.DataFrame(rows, columns=run.ROW_COLUMNS)

    monkeypatch.setattr(run, "run_batch", fake)
    cfg = {
        "cases": [{"platform": "iris", "payloads_kg": [0.3]}],
        "speeds": {"min_ms": 2.0, "max_ms": 16.0, "step_ms": 1.0},
        "environment": {"temperature_c": 25.0, "relative_humidity_pct": 50.0},
        "mission": {"altitude_m": 50.0},
        "capacity_factor": 10.0,
        "speeds_beyond": {"step_ms": 2.0, "fraction_of_max": 0.7, "max_ms": 40.0,
                          "extend_step_ms": 2.0, "extend_fraction_of_max": 0.97},
    }  # fmt: skip
    pts = run.beyond_points(cfg, "paper", None)
    for window in (SMALL, None):
        seen.clear()
        df = run.fly_beyond(pts, cfg, None, 16.0, window)
        assert len(seen) > 1 and all(w is window for _, w in seen)  # extended: several rounds
        assert len(df) == sum(len(s) for s, _ in seen)
