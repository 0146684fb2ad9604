"""Speed benchmark of the simulator: ``python -m sim.bench`` prints ONE JSON object.

Keys:
    (all timings best of ``BEST_OF`` repetitions)
    bare_steps_per_s: ``mj_step`` throughput of the platform model alone (vehicle airborne at
        hover thrust, ``mj_step(m, d, nstep=N)`` in one call, same physics step as the loop);
    loop_steps_per_s: physics steps per second of wall time in the full closed loop
        (trajectory, controller, wind, aerodynamics, power chain, divergence checks, logging)
        while flying the benchmark mission;
    ratio: loop / bare;
    realtime_factor: simulated seconds per wall second of that mission;
    mission_wall_s: wall time of one mission (default: 5 km at 10 m/s, one worker);
    missions_per_s: {"1": ..., "2": ...} missions per second through ``simulate_many`` with 1
        and 2 worker processes (``--missions`` missions each, one lockstep batch per worker);
    missions_per_s_serial / missions_per_s_batched: {"1", "8", "32", "128"} missions per second
        on one worker for the batch mission (``--batch-distance``, default 500 m) flown one
        after another (separate ``simulate`` calls; measured on 4 missions, which are also
        the K = 1 entry) and as one lockstep batch of K (``simulate_batch``);
    batched_steps_per_s / batched_ratio: {K: ...} physics steps per second of wall time per
        vehicle in the batch of K, and that against bare ``mj_step`` (the per-vehicle loop
        cost; target >= 0.5 at K >= 32);
    plus the settings and a few outcomes of the mission (energy, landing error, success).

Targets (``targets``: each figure beside its target and whether it is met): batched_ratio >= 0.5
at K >= 32 (issues 15 and 22); with ``--vs DIR`` (another checkout, e.g. of the code before a
change) the benchmark mission is flown by both in turn and ``vs`` gives both wall times and
their ratio (issue 22: at most 1/3). ``--power-dt 0.1`` measures with the power chain at the log
rate, as Experiments 2-3 run.

``python -m sim.bench --pipeline-cost DIR [--vs-cost DIR2]`` sums the job-seconds (wall, ``s``)
and CPU seconds of every rule from the Snakemake benchmark files under ``DIR`` (a run's
``logs/benchmarks``), per rule and in total, and against ``DIR2`` the ratio (issue 22: at most
1/3).

``python -m sim.bench --planner`` instead times the planner's command line as a user meets it,
each command a fresh process (:func:`planner_bench`), and prints ONE JSON object with, per
command, the best / median / worst wall time of ``--repeats`` runs (s), plus the bulk
throughput of ``uav-energy batch`` (missions per minute).  ``--source DIR`` times the code in
another checkout (prepended to ``PYTHONPATH``), e.g. the code before a change; a command that
fails there is reported with its exit status instead of times. The targets (issue 22):
``estimate``, ``endurance`` and ``range`` at most 0.35 s, ``optimal-speed`` at most 0.7 s,
``estimate`` at most 3 x ``--help``, and at least 100,000 bulk missions per minute on 2 workers.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import mujoco

from sim.flight.control import GRAVITY_MS2
from sim.flight.mission import StraightMission
from sim.flight.runner import Job, SimConfig, simulate, simulate_batch, simulate_many
from sim.physics.atmosphere import Environment
from sim.vehicle.model import build_model
from sim.vehicle.spec import load_platform

BEST_OF = 3
"""Timings are the best of this many repetitions (the machine is shared; the minimum is the
least disturbed measurement); the median mission wall time is reported too."""


def bare_steps_per_s(platform: str, payload_kg: float, physics_dt_s: float, n: int) -> float:
    """``mj_step`` throughput of the platform model, airborne at hover thrust."""
    spec = load_platform(platform)
    vm = build_model(spec, payload_kg, physics_dt_s)
    d = vm.make_data()
    d.qpos[2] = 100.0
    d.act[:] = vm.mass_kg * GRAVITY_MS2 / spec.n_rotors
    d.ctrl[:] = d.act
    mujoco.mj_forward(vm.model, d)
    mujoco.mj_step(vm.model, d, nstep=min(n, 1000))  # warm-up
    best = 0.0
    for _ in range(BEST_OF):
        t0 = time.perf_counter()
        mujoco.mj_step(vm.model, d, nstep=n)
        best = max(best, n / (time.perf_counter() - t0))
    return best


BATCH_SIZES = (1, 8, 32, 128)
"""Batch sizes K of the lockstep measurement."""
SERIAL_MISSIONS = 4
"""Missions flown one after another for the serial rate (and K = 1)."""


def batched(
    platform: str,
    payload_kg: float,
    mission: StraightMission,
    config: SimConfig,
    bare: float,
    sizes: Sequence[int] = BATCH_SIZES,
    bare_steps: int = 200_000,
) -> dict[str, dict[str, float]]:
    """Missions per second serial vs lockstep, and the per-vehicle loop cost, per batch size.

    The K missions differ in their turbulence seed only (with turbulence off they fly the same
    trajectory; the cost per step is the same for any mission). Each ratio is against a bare
    ``mj_step`` rate measured just before that batch (a shared machine's speed drifts).
    """
    serial: dict[str, float] = {}
    per_s: dict[str, float] = {}
    steps: dict[str, float] = {}
    one = Job(platform, mission, Environment(), 0, payload_kg, config)
    t0 = time.perf_counter()
    alone = [simulate_batch([one])[0] for _ in range(SERIAL_MISSIONS)]
    wall = time.perf_counter() - t0
    serial_rate = SERIAL_MISSIONS / wall
    serial_steps = sum(r.extra["physics_steps"] for r in alone) / wall
    bares: dict[str, float] = {}
    for k in sizes:
        serial[str(k)] = serial_rate
        if k == 1:  # a batch of one is the serial run
            per_s["1"], steps["1"], bares["1"] = serial_rate, serial_steps, bare
            continue
        bares[str(k)] = bare_steps_per_s(platform, payload_kg, config.physics_dt_s, bare_steps)
        jobs = [Job(platform, mission, Environment(), s, payload_kg, config) for s in range(k)]
        t0 = time.perf_counter()
        res = simulate_batch(jobs)
        wall = time.perf_counter() - t0
        per_s[str(k)] = k / wall
        steps[str(k)] = sum(r.extra["physics_steps"] for r in res) / wall
    return {
        "missions_per_s_serial": serial,
        "missions_per_s_batched": per_s,
        "batched_steps_per_s": steps,
        "batched_ratio": {k: v / bares[k] for k, v in steps.items()},
        "bare_steps_per_s_before": bares,
    }


def run(
    platform: str = "m100",
    payload_kg: float = 0.25,
    distance_m: float = 5000.0,
    speed_ms: float = 10.0,
    missions: int = 2,
    bare_steps: int = 200_000,
    config: SimConfig | None = None,
    batch_distance_m: float = 500.0,
    batch_sizes: Sequence[int] = BATCH_SIZES,
    vs: str | None = None,
) -> dict[str, object]:
    """Run the benchmark and return the JSON-able dict (see module docstring)."""
    cfg = config or SimConfig()
    env = Environment()
    mission = StraightMission(distance_m=distance_m, cruise_speed_ms=speed_ms, altitude_m=50.0)
    bare = bare_steps_per_s(platform, payload_kg, cfg.physics_dt_s, bare_steps)
    short = StraightMission(distance_m=batch_distance_m, cruise_speed_ms=speed_ms, altitude_m=50.0)
    simulate(platform, short, env, 0, payload_kg, config=cfg)  # warm caches / imports
    runs = [simulate(platform, mission, env, 0, payload_kg, config=cfg) for _ in range(BEST_OF)]
    res = min(runs, key=lambda r: r.wall_s)
    walls = sorted(r.wall_s for r in runs)
    loop = res.extra["physics_steps"] / res.wall_s
    per_s: dict[str, float] = {}
    jobs = [Job(platform, mission, env, seed, payload_kg, cfg) for seed in range(missions)]
    for workers in (1, 2):
        t0 = time.perf_counter()
        simulate_many(jobs, workers=workers)
        per_s[str(workers)] = missions / (time.perf_counter() - t0)
    lock = batched(platform, payload_kg, short, cfg, bare, batch_sizes, bare_steps)
    ratios = lock["batched_ratio"]
    big = {k: v for k, v in ratios.items() if int(k) >= 32}
    targets: dict[str, dict[str, object]] = {
        "batched_ratio_at_k_ge_32": {
            "value": min(big.values()) if big else None, "target": ">= 0.5",
            "met": bool(big) and min(big.values()) >= 0.5,
        },
    }  # fmt: skip
    out_vs = None
    if vs is not None:
        args = (platform, payload_kg, distance_m, speed_ms, cfg.power_dt_s)
        out_vs = versus(vs, *args)
        targets["mission_wall_vs_other"] = {
            "value": out_vs["ratio"], "target": "<= 1/3", "met": out_vs["ratio"] <= 1.0 / 3.0,
        }  # fmt: skip
    return {
        "bare_steps_per_s": bare,
        "loop_steps_per_s": loop,
        "ratio": loop / bare,
        "realtime_factor": res.duration_s / res.wall_s,
        "mission_wall_s": res.wall_s,
        "mission_wall_s_median": walls[len(walls) // 2],
        "missions_per_s": per_s,
        **lock,
        "batch_distance_m": batch_distance_m,
        "control_step_us": 1e6 * res.wall_s / res.extra["control_steps"],
        "platform": platform,
        "payload_kg": payload_kg,
        "distance_m": distance_m,
        "speed_ms": speed_ms,
        "physics_dt_s": cfg.physics_dt_s,
        "control_dt_s": cfg.control_dt_s,
        "mission_sim_s": res.duration_s,
        "mission_success": res.success,
        "mission_energy_wh": res.energy_wh,
        "landing_error_m": res.landing_error_m,
        "cpu_count": os.cpu_count(),
        "load_avg_1min": os.getloadavg()[0],
        "vs": out_vs,
        "targets": targets,
    }


_FLY = """
import json, sys, time
from sim.flight.mission import StraightMission
from sim.flight.runner import SimConfig, simulate
from sim.physics.atmosphere import Environment
plat, pay, dist, speed, pdt = json.loads(sys.argv[1])
cfg = SimConfig(power_dt_s=pdt)
simulate(plat, StraightMission(distance_m=50.0, cruise_speed_ms=speed, altitude_m=50.0),
         Environment(), 0, pay, config=cfg)
m = StraightMission(distance_m=dist, cruise_speed_ms=speed, altitude_m=50.0)
t0 = time.perf_counter()
r = simulate(plat, m, Environment(), 0, pay, config=cfg)
print(json.dumps({"wall_s": time.perf_counter() - t0, "energy_wh": r.energy_wh}))
"""


def _fly_in(source: str | None, args: tuple) -> dict[str, float]:
    env = dict(os.environ)
    if source is not None:
        env["PYTHONPATH"] = os.pathsep.join([source, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    out = subprocess.run(
        [sys.executable, "-c", _FLY, json.dumps(list(args))], env=env, capture_output=True,
        text=True, check=True, cwd=source or None,
    )  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


def versus(other: str, *args: object) -> dict[str, object]:
    """The benchmark mission flown by this checkout and by ``other`` (a directory holding
    another version of ``sim``), each in a fresh process, in turn ``BEST_OF`` times: the best
    wall time of each (the mission only, after a warm-up flight) and their ratio."""
    here = str(Path(__file__).resolve().parents[1])
    mine, theirs = [], []
    for _ in range(BEST_OF):
        mine.append(_fly_in(here, args))
        theirs.append(_fly_in(other, args))
    a, b = min(r["wall_s"] for r in mine), min(r["wall_s"] for r in theirs)
    return {"other": other, "mission_wall_s": a, "other_mission_wall_s": b, "ratio": a / b,
            "energy_wh": mine[0]["energy_wh"],
            "other_energy_wh": theirs[0]["energy_wh"]}  # fmt: skip


def pipeline_cost(folder: str | os.PathLike[str]) -> dict[str, object]:
    """Job-seconds (the ``s`` column: wall time of each job) and CPU seconds (``cpu_time``) of
    every Snakemake benchmark file under ``folder``, per rule and in total."""
    rules: dict[str, dict[str, float]] = {}
    root = Path(folder)
    files = sorted(root.rglob("*.tsv"))
    if not files:
        raise FileNotFoundError(f"no Snakemake benchmark files (*.tsv) under {root}")
    for f in files:
        rel = f.relative_to(root)
        rule = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        lines = [ln.split("\t") for ln in f.read_text().splitlines() if ln.strip()]
        head, last = lines[0], lines[-1]  # a rerun appends a row: the last one counts
        rec = dict(zip(head, last, strict=False))
        r = rules.setdefault(rule, {"jobs": 0, "job_s": 0.0, "cpu_s": 0.0})
        r["jobs"] += 1
        r["job_s"] += float(rec["s"])
        r["cpu_s"] += float(rec.get("cpu_time", "nan"))
    total = {
        "jobs": sum(r["jobs"] for r in rules.values()),
        "job_s": sum(r["job_s"] for r in rules.values()),
        "cpu_s": sum(r["cpu_s"] for r in rules.values()),
    }
    return {"folder": str(root), "total": total,
            "rules": dict(sorted(rules.items(), key=lambda kv: -kv[1]["job_s"]))}  # fmt: skip


STUDY_PAYLOADS_KG = {"m100": 0.25, "iris": 0.3, "typhoon_h480": 1.0, "octocopter": 2.0}
"""Payloads of the time-step study: the Rodrigues middle payload for the M100 and the middle
paper payload (Choi 2026 sec 2.2) for the other platforms."""


def dt_study(
    distance_m: float = 5000.0,
    speed_ms: float = 10.0,
    steps: Sequence[tuple[float, float]] = ((0.005, 0.01), (0.005, 0.02), (0.01, 0.02)),
) -> dict[str, object]:
    """Energy, landing error, tracking error and wall time per (physics_dt, control_dt).

    The evidence behind the default ``SimConfig`` (see ``sim.flight.runner``); each platform flies
    the straight mission with its ``STUDY_PAYLOADS_KG`` payload.
    """
    mission = StraightMission(distance_m=distance_m, cruise_speed_ms=speed_ms, altitude_m=50.0)
    out: dict[str, object] = {}
    for name, payload in STUDY_PAYLOADS_KG.items():
        rows = []
        for pdt, cdt in steps:
            cfg = SimConfig(physics_dt_s=pdt, control_dt_s=cdt)
            r = simulate(name, mission, Environment(), 0, payload, config=cfg)
            rows.append(
                {
                    "physics_dt_s": pdt,
                    "control_dt_s": cdt,
                    "success": r.success,
                    "energy_wh": r.energy_wh,
                    "energy_control_rate_wh": r.energy_control_rate_wh,
                    "landing_error_m": r.landing_error_m,
                    "max_tracking_error_m": r.max_tracking_error_m,
                    "wall_s": r.wall_s,
                }
            )
        e_ref = rows[0]["energy_wh"]
        for row in rows:
            row["energy_vs_first_pct"] = 100.0 * (row["energy_wh"] / e_ref - 1.0)
        out[name] = {"payload_kg": payload, "runs": rows}
    return out


#: The planner commands timed by ``--planner`` (name -> arguments of ``uav-energy``); the
#: targets of issue 12 are < 0.3 s for help and argument errors, < 0.5 s for estimate,
#: endurance and range, < 1 s for optimal-speed.
PLANNER_COMMANDS: dict[str, list[str]] = {
    "help": ["--help"],
    "argument_error": ["estimate", "m100", "--distance-m", "5000", "--speed-ms", "fast"],
    "estimate": ["estimate", "m100", "--payload-kg", "0.5", "--distance-m", "5000",
                 "--speed-ms", "10", "--no-calibration", "--quiet"],
    "endurance": ["endurance", "m100", "--payload-kg", "0.5", "--no-calibration", "--quiet"],
    "range": ["range", "m100", "--payload-kg", "0.5", "--speed-ms", "12", "--no-calibration",
              "--quiet"],
    "optimal_speed": ["optimal-speed", "iris", "--payload-kg", "0.3", "--distance-m", "5000",
                      "--no-calibration", "--quiet"],
}  # fmt: skip
PLANNER_TARGETS_S = {"help": 0.3, "argument_error": 0.3, "estimate": 0.35, "endurance": 0.35,
                     "range": 0.35, "optimal_speed": 0.7}  # fmt: skip
#: ``estimate`` at most this many times ``--help`` (issue 22).
ESTIMATE_OVER_HELP = 3.0
#: Bulk quasi-steady missions per minute on 2 workers (issue 22).
BULK_TARGET_PER_MIN = 100_000
_CLI = "import sys; from sim.cli import main; sys.argv[0] = 'uav-energy'; main()"


def _time_process(args: list[str], env: dict[str, str], cwd: str) -> tuple[float, int]:
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", _CLI, *args], env=env, cwd=cwd,
                       capture_output=True, check=False)  # fmt: skip
    return time.perf_counter() - t0, r.returncode


def bulk_missions(n: int) -> list[dict[str, object]]:
    """``n`` deterministic delivery missions for the throughput test: platforms, payloads,
    distances 1-10 km, speeds 4-16 m/s, winds 0-8 m/s from anywhere, -5..35 C."""
    import numpy as np

    rng = np.random.default_rng(12)
    plats = [("m100", 1.0), ("iris", 0.5), ("typhoon_h480", 1.5), ("octocopter", 5.0)]
    rows = []
    for i in range(n):
        name, pmax = plats[i % len(plats)]
        rows.append({
            "id": f"order-{i:05d}", "platform": name,
            "payload_kg": round(float(rng.uniform(0.0, pmax)), 3),
            "distance_m": round(float(rng.uniform(1000.0, 10000.0)), 1),
            "speed_ms": round(float(rng.uniform(4.0, 16.0)), 2),
            "wind_speed_ms": round(float(rng.uniform(0.0, 8.0)), 2),
            "wind_from_deg": round(float(rng.uniform(0.0, 360.0)), 1),
            "temperature_c": round(float(rng.uniform(-5.0, 35.0)), 1),
        })  # fmt: skip
    return rows


def planner_bench(
    repeats: int = BEST_OF, bulk: int = 10_000, workers: int = 2, source: str | None = None
) -> dict[str, object]:
    """Wall times of the planner's commands as fresh processes, and the bulk throughput."""
    env = dict(os.environ)
    if source is not None:
        env["PYTHONPATH"] = os.pathsep.join([source, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    out: dict[str, object] = {
        "source": source or "this checkout",
        "repeats": repeats,
        "cpu_count": os.cpu_count(),
        "load_avg_1min": os.getloadavg()[0],
    }
    with tempfile.TemporaryDirectory() as tmp:
        _time_process(PLANNER_COMMANDS["estimate"], env, tmp)  # warm the numba cache
        for name, args in PLANNER_COMMANDS.items():
            runs = [_time_process(args, env, tmp) for _ in range(repeats)]
            codes = sorted({c for _, c in runs})
            t = sorted(w for w, _ in runs)
            out[name] = {"best_s": t[0], "median_s": statistics.median(t), "worst_s": t[-1],
                         "exit_status": codes, "target_s": PLANNER_TARGETS_S[name],
                         "target_met": t[0] <= PLANNER_TARGETS_S[name]}  # fmt: skip
        if bulk > 0:
            import pandas as pd

            missions = Path(tmp) / "missions.csv"
            pd.DataFrame(bulk_missions(bulk)).to_csv(missions, index=False)
            args = ["batch", str(missions), "-o", str(Path(tmp) / "answers.csv"), "--workers",
                    str(workers), "--no-calibration", "--quiet"]  # fmt: skip
            wall, code = _time_process(args, env, tmp)
            out["batch"] = {"missions": bulk, "workers": workers, "wall_s": wall,
                            "exit_status": [code],
                            "missions_per_min": 60.0 * bulk / wall if code == 0 else None,
                            "target_missions_per_min": BULK_TARGET_PER_MIN,
                            "target_met": code == 0
                            and 60.0 * bulk / wall >= BULK_TARGET_PER_MIN}  # fmt: skip
    est, hlp = out["estimate"]["best_s"], out["help"]["best_s"]  # type: ignore[index]
    out["estimate_over_help"] = {"value": est / hlp, "target": ESTIMATE_OVER_HELP,
                                 "target_met": est / hlp <= ESTIMATE_OVER_HELP}  # fmt: skip
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; prints one JSON object on stdout."""
    ap = argparse.ArgumentParser(prog="python -m sim.bench", description=__doc__.split("\n")[0])
    ap.add_argument("--platform", default="m100")
    ap.add_argument("--payload", type=float, default=0.25, help="payload (kg)")
    ap.add_argument("--distance", type=float, default=5000.0, help="mission distance (m)")
    ap.add_argument("--speed", type=float, default=10.0, help="cruise speed (m/s)")
    ap.add_argument("--missions", type=int, default=2, help="missions per worker-count run")
    ap.add_argument("--bare-steps", type=int, default=200_000)
    ap.add_argument(
        "--batch-distance", type=float, default=500.0, help="mission of the batch runs (m)"
    )
    ap.add_argument(
        "--batch-sizes", default=",".join(map(str, BATCH_SIZES)), help="K values, e.g. 1,8,32"
    )
    ap.add_argument("--power-dt", type=float, default=None, help="power-chain period (s)")
    d = SimConfig()
    ap.add_argument("--physics-dt", type=float, default=d.physics_dt_s, help="physics step (s)")
    ap.add_argument("--control-dt", type=float, default=d.control_dt_s, help="control period (s)")
    ap.add_argument(
        "--dt-study",
        action="store_true",
        help="instead: compare physics/control steps on every platform (slow, ~15 s)",
    )
    ap.add_argument(
        "--planner",
        action="store_true",
        help="instead: time the planner's commands as fresh processes and bulk missions",
    )
    ap.add_argument("--repeats", type=int, default=BEST_OF, help="--planner: runs per command")
    ap.add_argument("--bulk", type=int, default=10_000, help="--planner: missions of the batch")
    ap.add_argument("--workers", type=int, default=2, help="--planner: batch workers")
    ap.add_argument("--source", default=None, help="--planner: time the code in this checkout")
    ap.add_argument(
        "--vs", default=None, help="also fly the mission with the code in this checkout"
    )
    ap.add_argument(
        "--pipeline-cost", default=None, metavar="DIR",
        help="instead: sum the job-seconds of the Snakemake benchmark files under DIR",
    )  # fmt: skip
    ap.add_argument("--vs-cost", default=None, metavar="DIR", help="--pipeline-cost: against DIR")
    a = ap.parse_args(argv)
    if a.pipeline_cost is not None:
        try:
            cost = pipeline_cost(a.pipeline_cost)
            if a.vs_cost is not None:
                other = pipeline_cost(a.vs_cost)
                r = cost["total"]["job_s"] / other["total"]["job_s"]  # type: ignore[index]
                rc = cost["total"]["cpu_s"] / other["total"]["cpu_s"]  # type: ignore[index]
                cost["vs"] = {"other": other, "job_s_ratio": r, "cpu_s_ratio": rc,
                              "target": "<= 1/3", "target_met": r <= 1.0 / 3.0}  # fmt: skip
        except (OSError, KeyError, ValueError) as exc:
            ap.error(f"--pipeline-cost: {exc}")
        print(json.dumps(cost))
        return 0
    if a.planner:
        if a.repeats < 1 or a.bulk < 0 or a.workers < 1:
            ap.error("--repeats and --workers must be >= 1, --bulk >= 0")
        print(json.dumps(planner_bench(a.repeats, a.bulk, a.workers, a.source)))
        return 0
    if a.dt_study:
        print(json.dumps(dt_study(a.distance, a.speed)))
        return 0
    if a.missions < 1 or a.bare_steps < 1:
        ap.error("--missions and --bare-steps must be >= 1")
    try:
        sizes = tuple(int(v) for v in a.batch_sizes.split(","))
    except ValueError:
        ap.error(f"--batch-sizes must be integers separated by commas, got {a.batch_sizes!r}")
    if not sizes or min(sizes) < 1:
        ap.error("--batch-sizes must be >= 1")
    try:
        cfg = SimConfig(physics_dt_s=a.physics_dt, control_dt_s=a.control_dt, power_dt_s=a.power_dt)
    except ValueError as exc:
        ap.error(str(exc))
    out = run(
        a.platform, a.payload, a.distance, a.speed, a.missions, a.bare_steps, cfg,
        a.batch_distance, sizes, a.vs,
    )  # fmt: skip
    out["power_dt_s"] = cfg.power_dt_s
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
