"""Tests of the planner's parcel drag (--payload-drag-area-m2) and wind files (--wind-file)."""

from __future__ import annotations

import dataclasses
import pathlib

import pytest
import yaml

from sim import planner
from sim.physics.quasi_steady import trim_power
from sim.planner import PlannerError
from sim.planner.platforms import NO_PACKAGE_DRAG, with_payload_drag
from sim.vehicle.spec import load_platform

KW = {"distance_m": 3000.0, "speed_ms": 8.0, "heading_deg": 90.0}


def _cal(tmp_path: pathlib.Path, **top) -> pathlib.Path:
    p = tmp_path / "m100_cal.yaml"
    p.write_text(yaml.safe_dump({"platform": "m100",
                                 "parameters": {"avionics_power_w": {"value": 30.0,
                                                                     "source": "fit"}},
                                 **top}))  # fmt: skip
    return p


# ----- parcel drag ------------------------------------------------------------------------------


def test_parcel_drag_is_flown_while_a_payload_is_carried() -> None:
    base = planner.estimate("m100", 0.5, calibration=False, **KW)
    assert base.payload_drag_area_m2 == 0.0 and base.payload_drag_source == NO_PACKAGE_DRAG
    boxed = planner.estimate("m100", 0.5, calibration=False, payload_drag_area_m2=0.05, **KW)
    assert boxed.payload_drag_area_m2 == 0.05 and "given" in boxed.payload_drag_source
    assert boxed.energy_wh > base.energy_wh
    # the cruise power is the trim with the parcel's drag area added to the body's
    spec = load_platform("m100")
    boxed_spec = with_payload_drag(spec, 0.5, 0.05)
    assert boxed_spec.drag_coefficient * boxed_spec.frontal_area_m2 == pytest.approx(
        spec.drag_coefficient * spec.frontal_area_m2 + 0.05
    )
    tr = boxed.trace
    assert tr is not None
    cruise = tr.power_w[[p == "cruise" for p in tr.phase]]
    assert cruise[0] == pytest.approx(
        trim_power(boxed_spec, 0.5, 8.0, height_m=50.0).electrical_power_w, rel=1e-9
    )
    # no payload, no parcel: the area does not matter
    empty = planner.estimate("m100", 0.0, calibration=False, payload_drag_area_m2=0.05, **KW)
    assert empty.energy_wh == planner.estimate("m100", 0.0, calibration=False, **KW).energy_wh
    assert with_payload_drag(spec, 0.0, 0.05) is spec


def test_parcel_drag_in_the_closed_loop() -> None:
    kw = {"distance_m": 300.0, "speed_ms": 12.0, "altitude_m": 10.0, "calibration": False,
          "model": "closed_loop"}  # fmt: skip
    a = planner.estimate("m100", 0.5, **kw)
    b = planner.estimate("m100", 0.5, payload_drag_area_m2=0.08, **kw)
    assert b.energy_wh > a.energy_wh and b.payload_drag_area_m2 == 0.08


def test_parcel_drag_default_from_the_calibration(tmp_path: pathlib.Path) -> None:
    cal = _cal(tmp_path, package_drag_area_m2={"value": 0.031, "source": "exp1 fit, 5 folds"})
    rp = planner.resolve_platform("m100", cal)
    assert rp.payload_drag_area_m2 == 0.031
    assert "m100_cal.yaml" in rp.payload_drag_source and "5 folds" in rp.payload_drag_source
    e = planner.estimate("m100", 0.5, calibration=cal, **KW)
    assert e.payload_drag_area_m2 == 0.031 and "exp1 fit" in e.payload_drag_source
    # the user's value wins; switching the calibration off drops its parcel too
    e2 = planner.estimate("m100", 0.5, calibration=cal, payload_drag_area_m2=0.0, **KW)
    assert e2.payload_drag_area_m2 == 0.0 and e2.energy_wh < e.energy_wh
    off = planner.estimate("m100", 0.5, calibration=False, **KW)
    assert off.payload_drag_area_m2 == 0.0 and off.payload_drag_source == NO_PACKAGE_DRAG
    # a calibration without the key (the old per-kg notes) gives none
    old = _cal(tmp_path)
    assert planner.resolve_platform("m100", old).payload_drag_area_m2 == 0.0


@pytest.mark.parametrize("bad", [-0.01, 1.0, float("nan"), float("inf")])
def test_parcel_drag_bad_values(bad: float, tmp_path: pathlib.Path) -> None:
    with pytest.raises(PlannerError, match="payload drag area"):
        planner.estimate("m100", 0.5, calibration=False, payload_drag_area_m2=bad, **KW)
    cal = _cal(tmp_path, package_drag_area_m2={"value": bad, "source": "x"})
    with pytest.raises(PlannerError, match="package_drag_area_m2"):
        planner.resolve_platform("m100", cal)


# ----- wind files -------------------------------------------------------------------------------


def _wind(tmp_path: pathlib.Path, text: str, name: str = "wind.csv") -> pathlib.Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_constant_wind_file_equals_the_constant_wind(tmp_path: pathlib.Path) -> None:
    p = _wind(tmp_path, "# a steady north wind\nwind_speed_ms,wind_from_deg\n6,0\n")
    w = planner.load_wind_file(p)
    assert w.velocity_enu(123.0, 40.0) == pytest.approx((0.0, -6.0, 0.0))
    a = planner.estimate("m100", 0.3, wind=p, calibration=False, **KW)
    b = planner.estimate("m100", 0.3, environment=planner.weather(6.0, 0.0), calibration=False,
                         **KW)  # fmt: skip
    assert a.energy_wh == b.energy_wh and a.flight_time_s == b.flight_time_s
    assert a.wind_file == "wind.csv" or a.wind_file.endswith("wind.csv")
    assert a.wind_enu_ms is None and b.wind_file is None


def test_wind_file_interpolates_in_height_then_time(tmp_path: pathlib.Path) -> None:
    p = _wind(tmp_path, "time_s,height_m,wind_speed_ms,wind_from_deg\n"
                        "0,0,2,270\n0,100,6,270\n600,0,4,270\n600,100,8,270\n")  # fmt: skip
    w = planner.load_wind_file(p)  # from the west: air moves east (+x)
    assert w.velocity_enu(0.0, 50.0) == pytest.approx((4.0, 0.0, 0.0))
    assert w.velocity_enu(300.0, 50.0) == pytest.approx((5.0, 0.0, 0.0))
    assert w.velocity_enu(300.0, 0.0) == pytest.approx((3.0, 0.0, 0.0))
    assert w.velocity_enu(-5.0, 500.0) == pytest.approx((6.0, 0.0, 0.0))  # nearest beyond
    assert w.velocity_enu(9999.0, 100.0) == pytest.approx((8.0, 0.0, 0.0))
    assert w.max_speed_ms == pytest.approx(8.0)
    # a wind that grows with height costs more at 90 m than at 20 m on an upwind leg
    kw = {"distance_m": 3000.0, "speed_ms": 8.0, "heading_deg": 270.0, "calibration": False}
    high = planner.estimate("m100", 0.3, wind=p, altitude_m=90.0, **kw)
    low = planner.estimate("m100", 0.3, wind=p, altitude_m=20.0, **kw)
    assert high.energy_wh > low.energy_wh


def test_wind_file_directions_do_not_wrap(tmp_path: pathlib.Path) -> None:
    # 350 and 10 deg: the mean is a north wind, not a south one
    p = _wind(tmp_path, "height_m,wind_speed_ms,wind_from_deg\n0,5,350\n100,5,10\n")
    e, n, _ = planner.load_wind_file(p).velocity_enu(0.0, 50.0)
    assert e == pytest.approx(0.0, abs=1e-12) and n < -4.9


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "is empty"),
        ("wind_speed_ms,wind_from_deg\n", "no data rows"),
        ("speed,wind_from_deg\n3,0\n", "header must name"),
        ("wind_speed_ms\n3\n", "wind_from_deg is missing"),
        ("wind_speed_ms,wind_from_deg\n3\n", "has 1 values"),
        ("wind_speed_ms,wind_from_deg\nfast,0\n", "non-number"),
        ("wind_speed_ms,wind_from_deg\nnan,0\n", "non-finite"),
        ("wind_speed_ms,wind_from_deg\n-3,0\n", ">= 0"),
        ("height_m,wind_speed_ms,wind_from_deg\n10,3,0\n10,4,0\n", "repeats"),
    ],
)
def test_wind_file_errors(tmp_path: pathlib.Path, text: str, match: str) -> None:
    p = _wind(tmp_path, text)
    with pytest.raises(PlannerError, match=match) as ei:
        planner.load_wind_file(p)
    assert "\n" not in str(ei.value)


def test_wind_file_unreadable_and_closed_loop(tmp_path: pathlib.Path) -> None:
    with pytest.raises(PlannerError, match="cannot read wind file"):
        planner.load_wind_file(tmp_path / "none.csv")
    p = _wind(tmp_path, "wind_speed_ms,wind_from_deg\n3,0\n")
    with pytest.raises(PlannerError, match="quasi-steady model only"):
        planner.estimate("m100", 0.3, wind=p, model="closed_loop", calibration=False, **KW)


def test_wind_file_beyond_the_platform(tmp_path: pathlib.Path) -> None:
    p = _wind(tmp_path, "time_s,wind_speed_ms,wind_from_deg\n0,2,0\n100,45,0\n")
    with pytest.raises(PlannerError, match="faster than m100 can fly"):
        planner.estimate("m100", 0.3, wind=p, calibration=False, **KW)


def test_wind_file_for_endurance_and_range(tmp_path: pathlib.Path) -> None:
    spec = load_platform("m100")
    small = dataclasses.replace(spec, battery=dataclasses.replace(spec.battery, capacity_ah=1.0))
    calm = _wind(tmp_path, "wind_speed_ms,wind_from_deg\n0,0\n", "calm.csv")
    head = _wind(tmp_path, "time_s,wind_speed_ms,wind_from_deg\n0,0,0\n200,6,0\n", "head.csv")
    assert planner.max_range(small, speed_ms=12.0, wind=calm).range_m == pytest.approx(
        planner.max_range(small, speed_ms=12.0).range_m
    )
    assert (planner.max_range(small, speed_ms=12.0, wind=head).range_m
            < planner.max_range(small, speed_ms=12.0).range_m)  # fmt: skip
    assert planner.endurance(small, wind=calm).endurance_s == pytest.approx(
        planner.endurance(small).endurance_s
    )
