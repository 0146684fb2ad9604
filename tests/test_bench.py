"""Shape test of ``python -m sim.bench`` on a tiny run (no timing assertions)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_bench_prints_one_json_object() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "sim.bench", "--distance", "40", "--missions", "2",
         "--bare-steps", "2000", "--platform", "iris", "--payload", "0.1",
         "--batch-distance", "30", "--batch-sizes", "1,3"],
        cwd=ROOT, capture_output=True, text=True, check=True, timeout=120,
    )  # fmt: skip
    lines = [ln for ln in out.stdout.splitlines() if ln.strip()]
    assert len(lines) == 1
    d = json.loads(lines[0])
    for k in ("bare_steps_per_s", "loop_steps_per_s", "ratio", "realtime_factor", "mission_wall_s"):
        assert isinstance(d[k], float) and d[k] > 0, k
    assert set(d["missions_per_s"]) == {"1", "2"}
    assert all(v > 0 for v in d["missions_per_s"].values())
    assert abs(d["ratio"] - d["loop_steps_per_s"] / d["bare_steps_per_s"]) < 1e-12
    assert d["mission_success"] is True
    for k in ("missions_per_s_serial", "missions_per_s_batched", "batched_steps_per_s"):
        assert set(d[k]) == {"1", "3"} and all(v > 0 for v in d[k].values()), k
    for k, v in d["batched_ratio"].items():
        assert abs(v - d["batched_steps_per_s"][k] / d["bare_steps_per_s"]) < 1e-12


def test_planner_bench_prints_one_json_object() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "sim.bench", "--planner", "--repeats", "1", "--bulk", "8",
         "--workers", "1"],
        cwd=ROOT, capture_output=True, text=True, check=True, timeout=300,
    )  # fmt: skip
    lines = [ln for ln in out.stdout.splitlines() if ln.strip()]
    assert len(lines) == 1
    d = json.loads(lines[0])
    for k in ("help", "argument_error", "estimate", "endurance", "range", "optimal_speed"):
        assert 0 < d[k]["best_s"] <= d[k]["median_s"] <= d[k]["worst_s"], k
        assert isinstance(d[k]["target_met"], bool)
    assert d["argument_error"]["exit_status"] == [2]
    assert all(d[k]["exit_status"] == [0] for k in ("help", "estimate", "optimal_speed"))
    assert d["batch"]["missions"] == 8 and d["batch"]["exit_status"] == [0]
    assert d["batch"]["missions_per_min"] > 0
