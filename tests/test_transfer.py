"""Realistic parameter sets: the transfer rules and the written platform file."""

from __future__ import annotations

import pathlib

import pytest
import yaml

from sim.experiments.exp1.calibration import Calibration, figure_of_merit
from sim.experiments.exp23.points import Point, Scenario
from sim.experiments.exp23.run import beyond_points, spec_for
from sim.experiments.exp23.transfer import (
    DragAnchor,
    drag_area_m2,
    hover_reynolds,
    model_form_members,
    realistic_document,
    realistic_values,
)
from sim.vehicle.spec import load_platform

ROOT = pathlib.Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
ANCHOR = DragAnchor.from_config(CFG["exp2"]["transfer"]["drag_area"])

REF = load_platform("m100_rodrigues")
CAL = Calibration(rotor_factor=1.04, rotor_drag_coefficient=1.0, drag_area_m2=0.044,
                  package_drag_area_m2=0.002, avionics_power_w=26.0, interference=2.2,
                  physics="advance_ratio")  # fmt: skip


def test_transfer_rules() -> None:
    iris = load_platform("iris")
    v = realistic_values(iris, REF, CAL, 0.2, ANCHOR)
    assert v["rotor.induced_power_factor"] == pytest.approx(REF.rotor.induced_power_factor * 1.04)
    # profile drag scales with the Reynolds number: the Iris's smaller, slower blades get more
    ratio = (hover_reynolds(iris) / hover_reynolds(REF, 0.25)) ** -0.2
    assert v["rotor.blade_cd0"] == pytest.approx(REF.rotor.blade_cd0 * 1.04 * ratio)
    assert ratio > 1.0
    assert v["rotor.rotor_drag_coefficient"] == 1.0
    assert v["rotor.induced_mu_slope"] == 2.2 and v["rotor.wake_interference"] == 0.0
    # drag: the measured anchor scaled by (m / m0)^(2/3)
    want = ANCHOR.measured_cda_m2 * (iris.mass_kg / ANCHOR.measured_mass_kg) ** ANCHOR.exponent
    assert v["drag_coefficient"] * iris.frontal_area_m2 == pytest.approx(want)
    wake = realistic_values(
        iris, REF, Calibration(drag_area_m2=0.05, interference=0.6), 0.2, ANCHOR
    )
    assert wake["rotor.wake_interference"] == 0.6 and wake["rotor.induced_mu_slope"] == 0.0


def test_realistic_file_loads_and_keeps_the_rest(tmp_path: pathlib.Path) -> None:
    doc = realistic_document(
        load_platform("octocopter"),
        REF,
        CAL,
        0.2,
        ANCHOR,
        "unit test",
        "octocopter_realistic_advance_ratio",
    )
    p = tmp_path / "octocopter_realistic_advance_ratio.yaml"
    p.write_text(yaml.safe_dump(doc))
    s, base = load_platform(p), load_platform("octocopter")
    assert s.mass_kg == base.mass_kg and s.battery == base.battery and s.motor == base.motor
    assert s.rotor.induced_mu_slope == 2.2
    assert "unit test" in s.sources["rotor.blade_cd0"] and "Re" in s.sources["rotor.blade_cd0"]
    # the octocopter's larger, faster blades run at a higher Reynolds number than the M100's:
    # its transferred FM stays in the physical range (and near the paper set's 0.68)
    assert 0.45 < figure_of_merit(s, 2.0) < 0.8
    pt = Point("octocopter", 2.0, 10.0, Scenario("b"), 0, "realistic")
    assert spec_for(pt, {"dir": str(tmp_path), "variant": "advance_ratio"}) == s
    with pytest.raises(ValueError, match="needs its platform files"):
        spec_for(pt, None)


def test_beyond_points_stop_below_the_platform_limit() -> None:
    cfg = {
        "cases": [{"platform": "iris", "payloads_kg": [0.3]}],
        "speeds": {"min_ms": 2.0, "max_ms": 16.0, "step_ms": 1.0},
        "environment": {"temperature_c": 25.0, "relative_humidity_pct": 50.0},
        "mission": {"altitude_m": 50.0},
        "speeds_beyond": {"step_ms": 2.0, "fraction_of_max": 0.9, "max_ms": 40.0},
    }
    from sim.physics.atmosphere import Environment
    from sim.physics.quasi_steady import max_level_airspeed

    pts = beyond_points(cfg, "paper", None)
    v_max, _ = max_level_airspeed(load_platform("iris"), 0.3, Environment(), 50.0, 40.0)
    speeds = [p.speed_ms for p in pts]
    assert speeds == [18.0 + 2 * k for k in range(len(speeds))]
    assert max(speeds) <= 0.9 * v_max < max(speeds) + 2.0
    assert all(p.parameter_set == "paper" for p in pts)


def test_drag_area_scaling_closed_forms() -> None:
    """C_d A = A0 (m / m0)^n: the anchor's own mass returns A0, eight times the mass four times
    A0 at n = 2/3, and the m100 anchor starts from the fitted value at the M100's mass."""
    a = DragAnchor("measured", 2.0 / 3.0, 0.02, 1.5, "test")
    same = load_platform("iris")
    from dataclasses import replace

    assert drag_area_m2(replace(same, mass_kg=1.5), REF, CAL, a)[0] == pytest.approx(0.02)
    assert drag_area_m2(replace(same, mass_kg=12.0), REF, CAL, a)[0] == pytest.approx(0.08)
    m = a.other()
    assert m.anchor == "m100" and m.other() == a
    assert drag_area_m2(replace(same, mass_kg=REF.mass_kg), REF, CAL, m)[0] == pytest.approx(0.044)
    _, why = drag_area_m2(same, REF, CAL, a)
    assert "test" in why and "geometric similarity" in why
    with pytest.raises(ValueError, match="anchor must be"):
        DragAnchor.from_config({**CFG["exp2"]["transfer"]["drag_area"], "anchor": "guess"})


def test_model_form_members_add_the_other_anchor() -> None:
    assert model_form_members(["wake", "none"], "wake") == ["wake", "none", "wake_altdrag"]
