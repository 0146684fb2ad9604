"""Tests of the planning API (sim/planner/)."""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pytest
import yaml

from sim import planner
from sim.physics.atmosphere import Environment
from sim.planner import PlannerError
from sim.planner.optimal import speed_interval
from sim.planner.platforms import max_airspeed_ms
from sim.planner.routes import flight_heights
from sim.vehicle.spec import STANDARD_GRAVITY_MS2, available_platforms, load_platform

PLATFORMS = pathlib.Path(__file__).resolve().parents[1] / "sim" / "vehicle" / "platforms"

# a square-ish loop near Madrid: 0.0018 deg east, then 0.0012 deg north, back to the start
ROUTE_LONLAT = [(-3.7038, 40.4168), (-3.7020, 40.4168), (-3.7020, 40.4180), (-3.7038, 40.4168)]


def _small_battery(tmp_path: pathlib.Path, capacity_ah: float = 0.25) -> pathlib.Path:
    """Calibration overrides giving the M100 a tiny battery, so endurance runs are short."""
    p = tmp_path / "small.yaml"
    p.write_text(
        yaml.safe_dump(
            {
                "platform": "m100",
                "parameters": {
                    "battery.capacity_ah": {"value": capacity_ah, "source": "test"},
                },
            }
        )
    )
    return p


# ----- weather ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("from_deg", "expected"),
    [(0.0, (0.0, -5.0)), (90.0, (-5.0, 0.0)), (180.0, (0.0, 5.0)), (270.0, (5.0, 0.0))],
)
def test_weather_meteorological_convention(from_deg: float, expected: tuple[float, float]) -> None:
    # a wind FROM the north moves the air TOWARDS the south (-y in ENU), etc.
    env = planner.weather(wind_speed_ms=5.0, wind_from_deg=from_deg)
    assert env.wind_enu_ms[0] == pytest.approx(expected[0], abs=1e-12)
    assert env.wind_enu_ms[1] == pytest.approx(expected[1], abs=1e-12)
    assert env.wind_enu_ms[2] == 0.0


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"wind_speed_ms": -1.0}, "wind speed"),
        ({"relative_humidity_pct": 120.0}, "humidity"),
        ({"temperature_c": 300.0}, "temperature"),
        ({"turbulence_sigma_ms": -0.5}, "turbulence"),
        ({"wind_from_deg": math.nan}, "wind direction"),
    ],
)
def test_weather_rejects_bad_values(kwargs: dict[str, float], word: str) -> None:
    with pytest.raises(PlannerError, match=word):
        planner.weather(**kwargs)


# ----- routes ----------------------------------------------------------------------------------


def _check_loop(route: planner.Route) -> None:
    pts = route.points_enu_m
    assert pts[0] == (0.0, 0.0)
    # WGS84 at 40.4168 N: 0.0018 deg of longitude ~ 152.4 m east, 0.0012 deg of latitude
    # ~ 133.3 m north (N cos(lat) and M radii; 111.05 km/deg meridional at this latitude)
    assert pts[1][0] == pytest.approx(152.4, rel=3e-3)
    assert pts[1][1] == pytest.approx(0.0, abs=1e-9)
    assert pts[2][1] == pytest.approx(133.3, rel=3e-3)
    # legs of geodesic length laid end to end: a loop closes up to the Earth's curvature over
    # its 150 m (the west leg, 0.0012 deg further north, is 1.4 mm shorter than the east leg)
    assert pts[3] == pytest.approx((0.0, 0.0), abs=3e-3)
    legs = np.hypot(np.diff([p[0] for p in pts]), np.diff([p[1] for p in pts]))
    assert route.length_m == pytest.approx(float(np.sum(legs)))


def test_load_route_geojson_feature(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "r.geojson"
    coords = [[lon, lat, h] for (lon, lat), h in zip(ROUTE_LONLAT, (0, 30, 30, 0), strict=True)]
    p.write_text(json.dumps({"type": "Feature", "geometry": {"type": "LineString",
                                                             "coordinates": coords}}))  # fmt: skip
    r = planner.load_route(p)
    _check_loop(r)
    assert r.altitudes_m == (0.0, 30.0, 30.0, 0.0)
    assert r.origin_lat_lon == (40.4168, -3.7038)


def test_load_route_geojson_bare_and_collection(tmp_path: pathlib.Path) -> None:
    geom = {"type": "LineString", "coordinates": [list(c) for c in ROUTE_LONLAT]}
    p1 = tmp_path / "bare.json"
    p1.write_text(json.dumps(geom))
    p2 = tmp_path / "fc.geojson"
    p2.write_text(json.dumps({"type": "FeatureCollection",
                              "features": [{"type": "Feature", "geometry": geom}]}))  # fmt: skip
    for p in (p1, p2):
        r = planner.load_route(p)
        _check_loop(r)
        assert r.altitudes_m is None


def test_load_route_csv_with_and_without_header(tmp_path: pathlib.Path) -> None:
    body = "\n".join(f"{lat},{lon}" for lon, lat in ROUTE_LONLAT)
    p1 = tmp_path / "a.csv"
    p1.write_text("lat,lon\n" + body + "\n")
    p2 = tmp_path / "b.csv"
    p2.write_text("# my route\n" + body + "\n\n")
    p3 = tmp_path / "c.csv"
    p3.write_text("lat,lon,alt\n" + "\n".join(
        f"{lat},{lon},{h}" for (lon, lat), h in zip(ROUTE_LONLAT, (0, 40, 40, 0), strict=True)
    ))  # fmt: skip
    for p in (p1, p2, p3):
        _check_loop(planner.load_route(p))
    assert planner.load_route(p3).altitudes_m == (0.0, 40.0, 40.0, 0.0)


@pytest.mark.parametrize(
    ("name", "text", "match"),
    [
        ("empty.csv", "", "is empty"),
        ("blank.csv", "  \n\n", "is empty"),
        ("header.csv", "lat,lon\n", "0 point"),
        ("one.csv", "40.0,-3.0\n", "1 point"),
        ("cols.csv", "40.0\n41.0\n", "lat,lon"),
        ("nan.csv", "40.0,-3.0\n40.1,abc\n", "not a number"),
        ("mixed.csv", "40.0,-3.0,10\n40.1,-3.0\n", "altitude"),
        ("lat.csv", "95.0,-3.0\n40.1,-3.0\n", "latitude"),
        ("same.csv", "40.0,-3.0\n40.0,-3.0\n", "coincide"),
        ("neg.csv", "40.0,-3.0,-5\n40.1,-3.0,10\n", "altitudes"),
        ("bad.geojson", "{not json", "not valid JSON"),
        ("point.geojson", '{"type": "Point", "coordinates": [1, 2]}', "LineString"),
        ("one.geojson", '{"type": "LineString", "coordinates": [[-3, 40]]}', "1 point"),
        ("two.geojson", '{"type": "FeatureCollection", "features": []}', "exactly one"),
    ],
)
def test_load_route_errors(tmp_path: pathlib.Path, name: str, text: str, match: str) -> None:
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(PlannerError, match=match) as ei:
        planner.load_route(p)
    assert "\n" not in str(ei.value)


def test_load_route_unreadable(tmp_path: pathlib.Path) -> None:
    with pytest.raises(PlannerError, match="cannot read route file"):
        planner.load_route(tmp_path / "missing.csv")
    with pytest.raises(PlannerError, match="cannot read route file"):
        planner.load_route(tmp_path)  # a directory


def test_flight_heights_ground_points_take_neighbour_height() -> None:
    assert flight_heights((0.0, 30.0, 40.0, 0.0), 50.0) == (30.0, 30.0, 40.0, 40.0)
    assert flight_heights((0.0, 0.0), 50.0) == (50.0, 50.0)
    assert flight_heights(None, 50.0) is None


# ----- platforms and calibration -----------------------------------------------------------------


def test_list_platforms_matches_specs() -> None:
    infos = {i.name: i for i in planner.list_platforms()}
    assert set(infos) == set(available_platforms())
    assert {"iris", "m100", "octocopter", "typhoon_h480", "m100_rodrigues"} <= set(infos)
    s = load_platform("m100")
    assert infos["m100"].max_payload_kg == pytest.approx(s.max_payload_kg)
    assert infos["m100"].battery_energy_wh == pytest.approx(s.battery.energy_wh)
    assert infos["m100"].sources["mass_kg"] == s.sources["mass_kg"]


def test_max_airspeed_below_the_closed_form_bound() -> None:
    # the closed form (body drag only: no rotor H-force or rotor drag) bounds the trim-based
    # limit from above; the rotor drag of this platform lowers it by about a quarter
    s = load_platform("m100")
    env = Environment()
    rho = env.density(0.0)
    w = s.total_mass(0.5) * STANDARD_GRAVITY_MS2
    theta = min(math.radians(s.max_tilt_deg), math.acos(w / s.max_total_thrust_n))
    v = math.sqrt(2 * w * math.tan(theta) / (rho * s.drag_coefficient * s.frontal_area_m2))
    assert 0.6 * v < max_airspeed_ms(s, 0.5, env) <= v
    # drag balance at that speed equals the tilt-limited horizontal force
    drag = 0.5 * rho * s.drag_coefficient * s.frontal_area_m2 * v**2
    assert drag == pytest.approx(w * math.tan(theta))


def test_resolve_unknown_platform_lists_known() -> None:
    with pytest.raises(PlannerError, match=", ".join(available_platforms())):
        planner.resolve_platform("nope")


def test_resolve_platform_file_missing_and_mistyped_field(tmp_path: pathlib.Path) -> None:
    raw = yaml.safe_load((PLATFORMS / "m100.yaml").read_text())
    missing = dict(raw)
    del missing["drag_coefficient"]
    p1 = tmp_path / "missing.yaml"
    p1.write_text(yaml.safe_dump(missing))
    with pytest.raises(PlannerError, match="drag_coefficient") as ei:
        planner.resolve_platform(p1)
    assert "missing.yaml" in str(ei.value) and "\n" not in str(ei.value)
    typo = dict(raw)
    typo["mass_kg"] = {"value": "heavy", "source": "x"}
    p2 = tmp_path / "typo.yaml"
    p2.write_text(yaml.safe_dump(typo))
    with pytest.raises(PlannerError, match="mass_kg"):
        planner.resolve_platform(p2)
    with pytest.raises(PlannerError, match="does not exist"):
        planner.resolve_platform(tmp_path / "nothere.yaml")
    ok = planner.resolve_platform(PLATFORMS / "m100.yaml")
    assert ok.spec.name == "m100" and not ok.calibrated


def test_calibration_overrides(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "cal.yaml"
    p.write_text(yaml.safe_dump({"platform": "m100", "parameters": {
        "drag_coefficient": {"value": 0.9, "source": "fit"}, "battery.r0_ohm": 0.05}}))  # fmt: skip
    rp = planner.resolve_platform("m100", p)
    assert rp.calibrated and "calibrated" in rp.parameter_source
    assert rp.spec.drag_coefficient == 0.9
    assert rp.spec.battery.r0_ohm == 0.05
    assert rp.spec.battery.capacity_ah == load_platform("m100").battery.capacity_ah
    assert "fit" in rp.spec.sources["drag_coefficient"]
    # spec values when switched off
    off = planner.resolve_platform("m100", False)
    assert (
        not off.calibrated and off.spec.drag_coefficient == load_platform("m100").drag_coefficient
    )


def test_default_calibration_path(tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(planner.CALIBRATION_ENV_VAR, str(tmp_path / "{name}_cal.yaml"))
    rp = planner.resolve_platform("m100")
    assert not rp.calibrated and "spec values" in rp.parameter_source
    (tmp_path / "m100_cal.yaml").write_text(
        yaml.safe_dump({"parameters": {"avionics_power_w": 40.0}})
    )
    rp = planner.resolve_platform("m100")
    assert rp.calibrated and rp.spec.avionics_power_w == 40.0
    assert "m100_cal.yaml" in rp.parameter_source


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ({"parameters": {"nonsense": 1.0}}, "not a platform field"),
        ({"parameters": {"battery.nonsense": 1.0}}, "not a platform field"),
        ({"parameters": {"drag_coefficient": "big"}}, "finite number"),
        ({"parameters": {"name": 3.0}}, "scalar number"),
        ({"parameters": {"n_rotors": 4.5}}, "integer"),
        ({"parameters": {}}, "non-empty"),
        ({"platform": "iris", "parameters": {"mass_kg": 2.0}}, "not 'm100'"),
        ({"parameters": {"mass_kg": 50.0}}, "cannot hover"),
    ],
)
def test_calibration_errors(tmp_path: pathlib.Path, content: dict, match: str) -> None:
    p = tmp_path / "cal.yaml"
    p.write_text(yaml.safe_dump(content))
    with pytest.raises(PlannerError, match=match):
        planner.resolve_platform("m100", p)


# ----- estimate --------------------------------------------------------------------------------


def test_estimate_short_mission_and_determinism() -> None:
    kw = {"distance_m": 200.0, "speed_ms": 8.0, "altitude_m": 20.0}
    e = planner.estimate("m100", 0.25, calibration=False, **kw)
    assert e.completed and e.feasible and e.reason == "ok"
    assert 0.0 < e.energy_wh < e.battery_energy_wh
    assert 0.5 < e.soc_landing < 1.0
    # the flight at least covers the 200 m cruise and a 20 m climb/descent at <= 3 m/s
    assert e.flight_time_s > 200.0 / 8.0 + 2 * 20.0 / 3.0
    # mean power between ideal hover power (momentum theory) and a generous 4x of it
    s = load_platform("m100")
    t = s.total_mass(0.25) * STANDARD_GRAVITY_MS2
    p_ideal = t**1.5 / math.sqrt(2 * 1.184 * s.disc_area_m2)
    mean_p = e.energy_wh * 3600.0 / e.flight_time_s
    assert p_ideal < mean_p < 4 * p_ideal
    assert e.peak_current_a * 20.0 > mean_p  # peak current at >= 20 V exceeds mean power
    again = planner.estimate("m100", 0.25, calibration=False, **kw)
    assert again == e
    json.dumps(e.to_dict(), allow_nan=False)


def test_estimate_reserve_makes_infeasible() -> None:
    e = planner.estimate("m100", 0.0, distance_m=100.0, altitude_m=10.0, reserve_fraction=0.99,
                         calibration=False)  # fmt: skip
    assert e.completed and not e.feasible
    assert "below the 99 % reserve" in e.reason


def test_estimate_route(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "r.csv"
    p.write_text("\n".join(f"{lat},{lon},{h}" for (lon, lat), h in
                           zip(ROUTE_LONLAT, (0, 20, 20, 0), strict=True)))  # fmt: skip
    e = planner.estimate("iris", 0.1, route=p, speed_ms=8.0, calibration=False)
    assert e.completed and e.distance_m == pytest.approx(planner.load_route(p).length_m)
    assert e.altitude_m == 20.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"payload_kg": 5.0}, "maximum is 2.137 kg"),
        ({"payload_kg": -1.0}, "payload"),
        ({"speed_ms": -3.0}, "cruise speed must be a positive"),
        ({"speed_ms": 0.0}, "cruise speed must be a positive"),
        ({"speed_ms": 90.0}, "maximum airspeed"),  # too short a leg to reach it: commanded
        ({"speed_ms": 90.0, "distance_m": 5000.0}, "maximum airspeed"),  # flown
        ({"environment": planner.weather(wind_speed_ms=40.0)}, "faster than m100 can fly"),
        ({"environment": planner.weather(wind_speed_ms=12.0, wind_from_deg=0.0)}, "leg 1 needs"),
        ({"altitude_m": -5.0}, "altitude"),
        ({"distance_m": -5.0}, "distance"),
        ({"reserve_fraction": 1.2}, "reserve"),
    ],
)
def test_estimate_bad_input(kwargs: dict, match: str) -> None:
    args = {"payload_kg": 0.0, "distance_m": 100.0, "speed_ms": 10.0, **kwargs}
    with pytest.raises(PlannerError, match=match):
        planner.estimate("m100", calibration=False, **args)


def test_estimate_needs_exactly_one_of_distance_or_route(tmp_path: pathlib.Path) -> None:
    with pytest.raises(PlannerError, match="exactly one"):
        planner.estimate("m100", 0.0, calibration=False)


# ----- optimal speed ---------------------------------------------------------------------------


def test_interval_of_a_parabola() -> None:
    # E = 10 (1 + (v - 8)^2 / 100): within 1 % of the minimum for |v - 8| <= 1
    v = np.arange(2.0, 15.0)
    e = 10.0 * (1.0 + (v - 8.0) ** 2 / 100.0)
    lo, hi = speed_interval(v, e, 8.0, 10.0, 0.01, "not-a-knot")
    assert lo == pytest.approx(7.0, abs=0.01)
    assert hi == pytest.approx(9.0, abs=0.01)


def test_optimal_speed_small_grid_closed_loop() -> None:
    calls: list[tuple[int, int]] = []
    o = planner.optimal_speed(
        "m100", 0.0, distance_m=300.0, altitude_m=10.0, speed_ms=5.0,
        speeds_ms=[3.0, 6.0, 9.0, 12.0, 15.0], workers=1, calibration=False,
        progress=lambda d, n: calls.append((d, n)), model="closed_loop",
    )  # fmt: skip
    assert calls[-1] == (6, 6)  # 5 grid speeds + the user's speed
    assert o.model == "closed_loop" and "spline" in o.method
    assert o.speeds_ms == (3.0, 6.0, 9.0, 12.0, 15.0)
    assert 3.0 <= o.v_opt_ms <= 15.0
    assert o.e_min_wh <= min(o.energies_wh) + 1e-9
    lo, hi = o.interval_ms
    assert lo <= o.v_opt_ms <= hi
    assert o.user_energy_wh >= o.e_min_wh and o.user_penalty >= 0.0
    assert o.estimate_at_opt.speed_ms == pytest.approx(o.v_opt_ms)
    assert o.estimate_at_opt.model == "closed_loop"
    json.dumps(o.to_dict(), allow_nan=False)


def test_optimal_speed_quasi_steady_is_the_minimum_of_the_model() -> None:
    from sim.planner.optimal import scan_speeds

    kw = {"distance_m": 4000.0, "calibration": False, "environment": planner.weather(4.0, 0.0)}
    grid = [3.0, 6.0, 9.0, 12.0, 15.0]
    o = planner.optimal_speed("m100", 0.5, speed_ms=7.0, speeds_ms=grid, **kw)
    assert o.model == "quasi_steady" and o.speeds_ms == tuple(scan_speeds(grid))
    assert o.speeds_ms[0] == 3.0 and o.speeds_ms[-1] == 15.0 and 9.0 in o.speeds_ms
    assert o.interior and 3.0 < o.v_opt_ms < 15.0

    def energy(v: float) -> float:
        return planner.estimate("m100", 0.5, speed_ms=v, **kw).energy_wh

    # a true minimum of the model's energy (bounded minimisation to 1 mm/s)
    assert energy(o.v_opt_ms) == pytest.approx(o.e_min_wh, rel=1e-12)
    assert energy(o.v_opt_ms - 0.05) > o.e_min_wh < energy(o.v_opt_ms + 0.05)
    assert o.e_min_wh <= np.nanmin(o.energies_wh)
    # an interval end inside the range sits on the tolerance (root finding on the same
    # energy); here the upper end is the range's edge, still within the tolerance
    lo, hi = o.interval_ms
    assert 3.0 < lo < o.v_opt_ms < hi == 15.0
    assert energy(lo) == pytest.approx(o.e_min_wh * (1 + o.tolerance), rel=1e-5)
    assert energy(hi) < o.e_min_wh * (1 + o.tolerance)
    assert o.user_energy_wh == pytest.approx(energy(7.0))
    assert o.estimate_at_opt.speed_ms == pytest.approx(o.v_opt_ms)


def test_optimal_speed_marks_speeds_that_do_not_complete() -> None:
    o = planner.optimal_speed("iris", 0.5, distance_m=9000.0, calibration=False)
    e = np.array(o.energies_wh)
    failed = [v for v, x in zip(o.speeds_ms, e, strict=True) if not np.isfinite(x)]
    slow = [v for v in failed if v < o.v_opt_ms]
    assert slow  # the slow speeds run out of battery (as do the fastest: the scan reaches the
    # vehicle's maximum level airspeed, 28 m/s with 0.5 kg, where the 9 km take too much power)
    ok = [v for v, x in zip(o.speeds_ms, e, strict=True) if np.isfinite(x)]
    assert all(not (min(ok) < v < max(ok)) for v in failed)  # failures only at the ends
    assert all("battery depleted" in o.failed[f"{v:g}"] for v in failed)
    assert not any(ok for ok, x in zip(o.reserve_ok, e, strict=True) if not np.isfinite(x))


def test_optimal_speed_bad_grid() -> None:
    with pytest.raises(PlannerError, match="at least 4"):
        planner.optimal_speed("m100", distance_m=100.0, speeds_ms=[5, 6, 7], calibration=False)
    with pytest.raises(PlannerError, match="positive"):
        planner.optimal_speed("m100", distance_m=100.0, speeds_ms=[-1, 5, 6, 7],
                              calibration=False)  # fmt: skip


# ----- endurance and range ---------------------------------------------------------------------


def test_endurance_to_reserve(tmp_path: pathlib.Path) -> None:
    cal = _small_battery(tmp_path)
    a = planner.endurance("m100", 0.0, reserve_fraction=0.2, calibration=cal)
    b = planner.endurance("m100", 0.0, reserve_fraction=0.5, calibration=cal)
    assert a.reserve_reached and b.reserve_reached
    assert b.endurance_s < a.endurance_s < a.to_cutoff_s
    assert a.to_cutoff_s == b.to_cutoff_s
    # hover at constant power: time to the reserve scales with the charge used, (1 - r)
    assert b.endurance_s / a.endurance_s == pytest.approx(0.5 / 0.8, rel=0.08)
    heavier = planner.endurance("m100", 0.5, reserve_fraction=0.2, calibration=cal)
    assert heavier.endurance_s < a.endurance_s and heavier.mean_power_w > a.mean_power_w


def test_range_headwind_shorter_than_tailwind(tmp_path: pathlib.Path) -> None:
    # at 12 m/s ground speed a 5 m/s headwind means 17 m/s airspeed (drag power dominates),
    # a tailwind 7 m/s; the ground speed is commanded, so range ~ 1 / power.
    # (At low ground speed a headwind can *lengthen* the range: the airspeed moves towards
    # the minimum-power speed -- that is physics, not a sign error.)
    cal = _small_battery(tmp_path, 0.4)
    kw = {"speed_ms": 12.0, "heading_deg": 0.0, "altitude_m": 10.0, "calibration": cal}
    calm = planner.max_range("m100", 0.0, **kw)
    head = planner.max_range("m100", 0.0, environment=planner.weather(5.0, 0.0), **kw)
    tail = planner.max_range("m100", 0.0, environment=planner.weather(5.0, 180.0), **kw)
    assert calm.reserve_reached and calm.range_m < calm.to_cutoff_m
    assert head.range_m < calm.range_m < tail.range_m
    # ground speed is commanded: range ~ speed x (time to reserve minus take-off/climb)
    assert calm.range_m == pytest.approx(12.0 * calm.flight_time_s, rel=0.15)
    p = {k: r.energy_to_reserve_wh / r.flight_time_s for k, r in
         (("head", head), ("calm", calm), ("tail", tail))}  # fmt: skip
    assert p["head"] > p["calm"] > p["tail"]


def test_range_and_endurance_bad_input() -> None:
    with pytest.raises(PlannerError, match="faster than m100"):
        planner.endurance("m100", environment=planner.weather(40.0), calibration=False)
    with pytest.raises(PlannerError, match="maximum is"):
        planner.max_range("m100", 9.0, calibration=False)
    with pytest.raises(PlannerError, match="cruise speed"):
        planner.max_range("m100", 0.0, speed_ms=-2.0, calibration=False)


def test_endurance_and_range_grow_with_the_charge_available() -> None:
    # moved from tests/test_runner.py with runner.hover_endurance / range_at_speed (which
    # duplicated these): less usable charge (a higher reserve) -> shorter hover and range
    e1 = planner.endurance("iris", 0.3, reserve_fraction=0.85, calibration=False)
    e2 = planner.endurance("iris", 0.3, reserve_fraction=0.70, calibration=False)
    assert 0 < e1.endurance_s < e2.endurance_s <= e2.to_cutoff_s
    r1 = planner.max_range("iris", 0.3, speed_ms=10.0, reserve_fraction=0.85, calibration=False)
    r2 = planner.max_range("iris", 0.3, speed_ms=10.0, reserve_fraction=0.70, calibration=False)
    assert 0 < r1.range_m < r2.range_m <= r2.to_cutoff_m
    with pytest.raises(PlannerError):
        planner.endurance("iris", 5.0)
