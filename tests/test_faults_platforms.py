"""Fault matrix, cases 6-7: platform and calibration files with impossible or unreadable values
give one clear error naming the file and the field; absurd batteries stop the planner at once.
"""

from __future__ import annotations

import dataclasses
import math
import re
import time
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from sim import planner
from sim.cli import app
from sim.planner.base import PlannerError
from sim.planner.checks import MAX_SIMULATED_TIME_S
from sim.vehicle.spec import (
    DISC_OVERLAP_TOLERANCE,
    PLATFORM_DIR,
    PlatformError,
    available_platforms,
    load_platform,
)
from sim.yamlio import read_yaml

IRIS = PLATFORM_DIR / "iris.yaml"


def _variant(tmp_path: Path, text: str, name: str = "custom") -> Path:
    """A platform file extending iris with ``text`` (YAML) on top."""
    p = tmp_path / f"{name}.yaml"
    p.write_text(f"extends: iris\nname: {name}\n{text}\n")
    return p


def _cli(*args: str):
    return CliRunner().invoke(app, list(args))


def _one_error_line(res) -> str:
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), res.output
    return lines[0]


@pytest.mark.parametrize("name", available_platforms())
def test_shipped_platforms_pass_every_check(name):
    load_platform(name)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("mass_kg: {value: .nan, source: test}", r"field mass_kg: nan is not a finite number"),
        ("battery:\n  r0_ohm: {value: .inf, source: test}",
         r"field battery\.r0_ohm: inf is not a finite number"),
        ("battery:\n  ocv_soc: {value: [0.0, .nan, 1.0], source: test}",
         r"field battery\.ocv_soc\[1\]: nan is not a finite number"),
        ("n_rotors: {value: 100, source: test}",
         r"field n_rotors: 100 is greater than the maximum of 16"),
        ("n_rotors: {value: 2, source: test}", r"field n_rotors: 2 is less than the minimum of 3"),
        ("battery:\n  capacity_ah: {value: 1.0e9, source: test}",
         r"field battery\.capacity_ah: 1000000000\.0 is greater than the maximum of 200"),
        ("battery:\n  cutoff_v_per_cell: {value: 33.0, source: test}",
         r"field battery\.cutoff_v_per_cell: 33\.0 is greater than the maximum of 4\.4"),
        ("battery:\n  cells_series: {value: 60, source: test}",
         r"field battery\.cells_series: 60 is greater than the maximum of 24"),
        ("rotor_radius_m: {value: 0.2, source: test}",
         r"adjacent hubs are 0\.354 m apart, so the 0\.400 m discs overlap by 0\.046 m \(12 % of "
         r"a diameter\), beyond the tolerance of 5 %"),
        ("rotor:\n  rotor_drag_coefficient: {value: 3.5, source: test}",
         r"field rotor\.rotor_drag_coefficient: 3\.5 is greater than the maximum of 3"),
        ("battery:\n  mass_kg: {value: 1.5, source: test}",
         r"field battery\.mass_kg=1\.5 must be below mass_kg=1\.4"),
    ],
)  # fmt: skip
def test_impossible_platform_values_name_file_and_field(tmp_path, text, message):
    path = _variant(tmp_path, text)
    with pytest.raises(PlatformError, match=message) as err:
        load_platform(path)
    assert str(path) in str(err.value)


def test_fitted_rotor_drag_within_the_literature_range_loads(tmp_path):
    """Measured rotor-drag coefficients reach c = 0.7-2.1 (SOURCES.md); the M100 fit gives ~1.0,
    so a transferred platform with c = 1.04 must load (the bound is the fit's, 3)."""
    spec = load_platform(
        _variant(tmp_path, "rotor:\n  rotor_drag_coefficient: {value: 1.04, source: fit}")
    )
    assert spec.rotor.rotor_drag_coefficient == 1.04


def test_nan_mass_is_blamed_on_the_mass_not_the_payload(tmp_path):
    path = _variant(tmp_path, "mass_kg: {value: .nan, source: test}")
    line = _one_error_line(_cli("estimate", "--platform-file", str(path), "--distance-m", "500"))
    assert "field mass_kg: nan is not a finite number" in line and "payload" not in line


def test_hundred_rotors_on_short_arms_are_rejected_not_flown(tmp_path):
    path = _variant(tmp_path, "n_rotors: {value: 100, source: test}")
    line = _one_error_line(_cli("endurance", "--platform-file", str(path)))
    assert "n_rotors: 100 is greater than the maximum of 16" in line
    # within the rotor-count bound the geometry check speaks: 16 rotors of 0.127 m on 0.25 m arms
    path = _variant(tmp_path, "n_rotors: {value: 16, source: test}")
    with pytest.raises(PlatformError, match=r"discs overlap by 0\.157 m \(62 % of a diameter\)"):
        load_platform(path)


def test_the_overlap_exception_is_per_file_and_documented():
    assert DISC_OVERLAP_TOLERANCE == 0.05
    typhoon = yaml.safe_load((PLATFORM_DIR / "typhoon_h480.yaml").read_text())
    assert typhoon["disc_overlap_allowance"]["value"] == 0.20
    assert "57 mm" in typhoon["disc_overlap_allowance"]["source"]
    others = [n for n in available_platforms() if n != "typhoon_h480"]
    for n in others:
        assert "disc_overlap_allowance" not in (PLATFORM_DIR / f"{n}.yaml").read_text()


def test_yaml12_exponent_floats_are_numbers(tmp_path):
    p = tmp_path / "x.yaml"
    p.write_text("a: 1.0e9\nb: 1e-3\nc: 2.5\nd: 3\ne: '1.0e9'\n")
    assert read_yaml(p) == {"a": 1.0e9, "b": 1e-3, "c": 2.5, "d": 3, "e": "1.0e9"}
    # within the bounds an exponent capacity is accepted as the number it is
    ok = _variant(tmp_path, "battery:\n  capacity_ah: {value: 5.1e0, source: test}", "ok")
    assert load_platform(ok).battery.capacity_ah == 5.1


@pytest.mark.parametrize("suffix", [".bin", ".yaml"])
def test_binary_platform_file_is_named_and_read_as_a_file(tmp_path, suffix):
    path = tmp_path / f"x{suffix}"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe")
    line = _one_error_line(_cli("estimate", "--platform-file", str(path), "--distance-m", "500"))
    assert f"platform file {path}: is a binary file, not YAML text" in line
    assert "unknown platform" not in line


def test_platform_file_in_the_working_directory_is_not_a_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("x.bin").write_bytes(b"\xff\xfe\xfd")
    line = _one_error_line(_cli("range", "--platform-file", "x.bin"))
    assert "platform file x.bin: is not UTF-8 text" in line
    # a file named like a platform is still the file, not the shipped platform
    Path("iris").write_text("name: iris\n")
    line = _one_error_line(_cli("endurance", "--platform-file", "iris"))
    assert "iris" in line and "field" in line


def test_binary_calibration_file_is_named(tmp_path):
    cal = tmp_path / "cal.yaml"
    cal.write_bytes(b"\x00\x01\x02binary")
    line = _one_error_line(
        _cli("estimate", "iris", "--distance-m", "500", "--calibration", str(cal))
    )
    assert f"calibration file {cal}: is a binary file" in line


def test_calibration_exponent_floats_are_numbers(tmp_path):
    cal = tmp_path / "cal.yaml"
    cal.write_text("platform: iris\nparameters:\n  drag_coefficient: {value: 1.2e0, source: t}\n")
    rp = planner.resolve_platform("iris", cal)
    assert rp.spec.drag_coefficient == 1.2


@pytest.mark.parametrize("capacity_ah", [1e9, 500.0])
@pytest.mark.parametrize("command", ["endurance", "range"])
def test_absurd_battery_stops_the_planner_at_once(capacity_ah, command):
    iris = load_platform("iris")
    spec = dataclasses.replace(
        iris, battery=dataclasses.replace(iris.battery, capacity_ah=capacity_ah)
    )
    fn = planner.endurance if command == "endurance" else planner.max_range
    t0 = time.perf_counter()
    ah = re.escape(f"{capacity_ah:g}")
    msg = rf"iris: a {ah} Ah .* beyond the 6 h the planner simulates \(battery\.capacity_ah too"
    with pytest.raises(PlannerError, match=msg):
        fn(spec, 0.0)
    assert time.perf_counter() - t0 < 5.0  # before: 2.92 PiB allocation / no answer in 90 s


def test_absurd_battery_through_a_calibration_file_is_one_error_line(tmp_path):
    cal = tmp_path / "cal.yaml"
    cal.write_text("platform: iris\nparameters:\n  battery.capacity_ah: 1.0e9\n")
    line = _one_error_line(_cli("endurance", "iris", "--calibration", str(cal)))
    assert "beyond the 6 h the planner simulates" in line


def test_time_bound_of_shipped_platforms_is_within_the_limit():
    from sim.physics.atmosphere import Environment
    from sim.planner.routes import time_bound_s

    for name in available_platforms():
        bound = time_bound_s(load_platform(name), 0.0, Environment())
        assert math.isfinite(bound) and bound < MAX_SIMULATED_TIME_S, name
