"""The exp1 calibration export round-trips through the planner's calibration hook."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from sim.experiments.exp1.calibration import Calibration, apply_calibration, calibration_overrides
from sim.planner import resolve_platform
from sim.vehicle.spec import load_platform

CAL = Calibration(
    rotor_factor=1.1,
    rotor_drag_coefficient=0.9,
    drag_area_m2=0.06,
    package_drag_area_m2=0.004,
    avionics_power_w=28.0,
    interference=0.45,
    ground_power_w=80.0,
)


def test_overrides_reproduce_the_calibrated_stock_spec(tmp_path: Path) -> None:
    spec, flown = load_platform("m100"), load_platform("m100_rodrigues")
    doc = calibration_overrides(spec, CAL, "unit test", flown)
    path = tmp_path / "m100_calibrated.yaml"
    path.write_text(yaml.safe_dump(doc))
    resolved = resolve_platform("m100", calibration=path)
    expected = apply_calibration(spec, CAL, 0.0)
    got = resolved.spec
    assert resolved.calibrated
    assert got.mass_kg == spec.mass_kg  # the stock mass: the efficiencies transfer, not the kit
    assert got.drag_coefficient * got.frontal_area_m2 == pytest.approx(0.06, rel=1e-12)
    assert got.rotor == expected.rotor and got.avionics_power_w == 28.0
    assert "unit test" in got.sources["rotor.rotor_drag_coefficient"]


def test_package_drag_is_carried_not_dropped() -> None:
    doc = calibration_overrides(
        load_platform("m100"), CAL, "unit test", load_platform("m100_rodrigues")
    )
    assert doc["package_drag_area_m2"]["value"] == pytest.approx(0.004)
    assert all(math.isfinite(p["value"]) for p in doc["parameters"].values())
    assert "figure of merit" in doc["notes"]


def test_overrides_refuse_a_platform_with_other_rotors() -> None:
    with pytest.raises(ValueError, match="must share rotors"):
        calibration_overrides(
            load_platform("iris"), CAL, "unit test", load_platform("m100_rodrigues")
        )
