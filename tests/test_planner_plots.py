"""Tests of the planner's pictures (sim/planner/plots.py)."""

from __future__ import annotations

import pathlib

import pytest

from sim import planner
from sim.planner import PlannerError


@pytest.fixture(scope="module")
def est() -> planner.Estimate:
    return planner.estimate("m100", 0.5, distance_m=2000.0, speed_ms=10.0, calibration=False)


@pytest.mark.parametrize("ext", ["png", "svg", "pdf"])
def test_mission_picture(est: planner.Estimate, tmp_path: pathlib.Path, ext: str) -> None:
    p = planner.plot_mission(est, tmp_path / f"m.{ext}")
    head = p.read_bytes()[:8]
    assert head.startswith({"png": b"\x89PNG", "svg": b"<?xml", "pdf": b"%PDF"}[ext])
    assert [q.name for q in tmp_path.iterdir()] == [f"m.{ext}"]  # no temporary file left
    if ext == "svg":
        text = p.read_text()
        for word in ("battery power", "state of charge", "terminal voltage", "cruise", "climb"):
            assert word in text
        assert "quasi-steady model" in text


def test_speed_curve_picture(tmp_path: pathlib.Path) -> None:
    o = planner.optimal_speed("iris", 0.5, distance_m=9000.0, speed_ms=14.0, calibration=False)
    text = planner.plot_speed_curve(o, tmp_path / "c.svg").read_text()
    for word in ("optimum", "within 1 % of the minimum", "does not complete", "your speed"):
        assert word in text


def test_closed_loop_mission_picture(tmp_path: pathlib.Path) -> None:
    e = planner.estimate("iris", 0.1, distance_m=150.0, altitude_m=10.0, calibration=False,
                         model="closed_loop")  # fmt: skip
    assert e.trace is not None and len(e.trace.t_s) > 100
    assert "closed-loop model" in planner.plot_mission(e, tmp_path / "c.svg").read_text()


def test_bad_picture_file(est: planner.Estimate, tmp_path: pathlib.Path) -> None:
    with pytest.raises(PlannerError, match=r"\.png, \.svg or \.pdf"):
        planner.plot_mission(est, tmp_path / "m.jpg")
    assert list(tmp_path.iterdir()) == []
