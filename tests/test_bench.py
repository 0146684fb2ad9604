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
        assert abs(v - d["batched_steps_per_s"][k] / d["bare_steps_per_s_before"][k]) < 1e-12
    assert set(d["targets"]) >= {"batched_ratio_at_k_ge_32"}
    assert all(isinstance(t["met"], bool) for t in d["targets"].values())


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
    assert isinstance(d["estimate_over_help"]["target_met"], bool)


def _tsv(path: Path, seconds: float, cpu: float) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    head = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    path.write_text(head + f"{seconds}\t0:00:01\t1\t1\t1\t1\t0\t0\t50\t{cpu}\n")


def test_pipeline_cost_sums_every_rules_job_seconds(tmp_path) -> None:
    new, old = tmp_path / "new", tmp_path / "old"
    _tsv(new / "exp2_batch" / "paper_b000.tsv", 10.0, 9.0)
    _tsv(new / "exp2_batch" / "paper_b001.tsv", 20.0, 18.0)
    _tsv(new / "report.tsv", 5.0, 4.0)
    _tsv(old / "report.tsv", 105.0, 93.0)
    out = subprocess.run(
        [sys.executable, "-m", "sim.bench", "--pipeline-cost", str(new), "--vs-cost", str(old)],
        cwd=ROOT, capture_output=True, text=True, check=True, timeout=60,
    )  # fmt: skip
    d = json.loads(out.stdout)
    assert d["total"] == {"jobs": 3, "job_s": 35.0, "cpu_s": 31.0}
    assert d["rules"]["exp2_batch"] == {"jobs": 2, "job_s": 30.0, "cpu_s": 27.0}
    assert d["vs"]["job_s_ratio"] == 35.0 / 105.0 and d["vs"]["target_met"] is True  # 1/3
    cmd = [sys.executable, "-m", "sim.bench", "--pipeline-cost", str(tmp_path / "x")]
    bad = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=60, check=False)
    assert bad.returncode == 2 and "no Snakemake benchmark files" in bad.stderr
