"""Closed-loop mission runner: MuJoCo rigid body + controller + aerodynamics + power chain.

Public API: :func:`simulate` (one flight), :func:`simulate_batch` (many flights in lockstep,
in this process), :func:`simulate_many` (batches in worker processes), :class:`Job`; the result
types (:class:`Result`, :class:`SimConfig`, :class:`InfeasibleError`, :func:`energy_wh_eq1`)
live in :mod:`sim.flight.result` and are re-exported here; how a flight ended is a
:class:`sim.flight.status.ExitStatus`. Endurance and range to cut-off or to a reserve are the
planner's (:func:`sim.planner.endurance`, :func:`sim.planner.max_range`).

There is one loop, :func:`sim.flight.lockstep.fly` (its docstring has the per-step sequence):
:func:`simulate_batch` checks the jobs, partitions them into groups that can share a lockstep
batch (same time steps, same rotor and motor model: :func:`sim.flight.lockstep.batch_key`),
flies each group, and returns the results in job order; :func:`simulate` is a batch of one.
A flight's result is bit-identical whatever batch it is flown in (and at whatever position),
so results never depend on the batch size or the number of worker processes.

Time steps (measured on the 2-core development machine, 5 km at 10 m/s and 50 m, payloads
m100 0.25 / iris 0.3 / typhoon_h480 1.0 / octocopter 2.0 kg):

- physics ``implicitfast`` at 10 ms vs 5 ms (control 50 Hz in both): mission energy differs by
  0.000-0.015 %, landing error identical (0.0-2.5 cm), maximum tracking error identical within
  3 cm; on 500 m missions at 2, 10 and 16 m/s the difference is at most 0.16 % (octocopter at
  10 m/s), against 0.006 % between 5 ms and 2 ms.  The ground contact (default solref
  0.02 s = 2 steps) stays stable at 10 ms.  Chosen: 10 ms.
- control at 50 Hz vs 100 Hz (gains re-derived for each): energy differs by <= 0.035 %,
  landing error by < 1 cm, tracking error 1.2 vs 1.0 m (m100); 100 Hz doubles the wall time.
  25 Hz still lands within 6 cm but doubles the tracking error.  Chosen: 50 Hz (also PX4's
  historical position-controller rate).  The rotor lag (19-60 ms) dominates the 10 ms hold.
- the 10 Hz Eq. (1) energy differs from the control-rate integral by < 1.3e-4 (relative).

``python -m sim.bench`` measures the loop (serial and batched throughput, per-vehicle cost
against bare ``mj_step``); ``--dt-study`` reproduces the accuracy comparison above.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from sim.flight.control import ControllerConfig
from sim.flight.lockstep import batch_key, fly, prepare
from sim.flight.mission import Mission
from sim.flight.result import (
    LOG_COLUMNS,
    InfeasibleError,
    Result,
    SimConfig,
    check_feasible,
    energy_wh_eq1,
    failed_result,
    resolve_platform,
)
from sim.flight.status import ExitStatus
from sim.parallel import map_processes
from sim.physics.atmosphere import Environment
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "LOG_COLUMNS",
    "ExitStatus",
    "InfeasibleError",
    "Job",
    "Result",
    "SimConfig",
    "check_feasible",
    "energy_wh_eq1",
    "simulate",
    "simulate_batch",
    "simulate_many",
]


def simulate(
    platform: str | PlatformSpec,
    mission: Mission,
    environment: Environment | None = None,
    seed: int = 0,
    payload_kg: float = 0.0,
    *,
    config: SimConfig | None = None,
    controller: ControllerConfig | None = None,
    gain_scale: float = 1.0,
) -> Result:
    """Fly ``mission`` with ``platform`` carrying ``payload_kg`` and return the :class:`Result`.

    Args:
        platform: platform name (``sim.vehicle.spec.available_platforms()``) or a ``PlatformSpec``.
        mission: a :class:`sim.flight.mission.Mission` (Straight-, Waypoint-, HoverMission).
        environment: atmosphere and wind (default: ``Environment()``).
        seed: seed of the turbulence (the only random element).
        payload_kg: payload mass (kg), >= 0.
        config: :class:`SimConfig` (time steps, divergence limits).
        controller: :class:`sim.flight.control.ControllerConfig`.
        gain_scale: multiplies every controller gain (1 = derived gains; for robustness tests).

    Raises:
        InfeasibleError: hover would need more than ``spec.max_hover_thrust_share`` of maximum
            thrust (the message names the platform, the payload and the largest feasible one).
        ValueError / PlatformError: bad inputs.
    """
    job = Job(platform, mission, environment, seed, payload_kg, config, controller, gain_scale)
    return simulate_batch([job])[0]


@dataclass(frozen=True)
class Job:
    """One flight for :func:`simulate_batch` / :func:`simulate_many` (fields = the arguments of
    :func:`simulate`)."""

    platform: str | PlatformSpec
    mission: Mission
    environment: Environment | None = None
    seed: int = 0
    payload_kg: float = 0.0
    config: SimConfig | None = None
    controller: ControllerConfig | None = None
    gain_scale: float = 1.0


def _checked(job: Job) -> tuple[PlatformSpec, Job]:
    """The job's platform spec and the job with defaults filled in; bad input raises."""
    spec = resolve_platform(job.platform)
    if not isinstance(job.mission, Mission):
        raise TypeError(
            f"mission must be a sim.flight.mission.Mission, got {type(job.mission).__name__}"
        )
    p = job.payload_kg
    if not (isinstance(p, int | float) and math.isfinite(p) and p >= 0):
        raise ValueError(f"payload_kg must be a finite number >= 0, got {p!r}")
    if not (math.isfinite(job.gain_scale) and job.gain_scale > 0):
        raise ValueError(f"gain_scale must be > 0, got {job.gain_scale!r}")
    return spec, Job(
        spec,
        job.mission,
        job.environment if job.environment is not None else Environment(),
        int(job.seed),
        float(p),
        job.config if job.config is not None else SimConfig(),
        job.controller if job.controller is not None else ControllerConfig(),
        float(job.gain_scale),
    )


def simulate_batch(
    jobs: Sequence[Job | Mapping[str, Any]], infeasible: str = "raise"
) -> list[Result]:
    """Fly ``jobs`` in lockstep batches in this process; results in job order.

    Each result is bit-identical to ``simulate`` of that job alone (module docstring).

    Args:
        jobs: :class:`Job` objects or mappings with the same keys.
        infeasible: "raise" (an :class:`InfeasibleError` of the first infeasible job, before
            anything is flown) or "result" (a failed ``Result`` whose reason starts with
            "infeasible:", status ``INFEASIBLE``).

    Raises:
        InfeasibleError: see ``infeasible``; ValueError / TypeError / PlatformError: bad jobs.
    """
    if infeasible not in ("raise", "result"):
        raise ValueError(f"infeasible must be 'raise' or 'result', got {infeasible!r}")
    checked = [_checked(j if isinstance(j, Job) else Job(**dict(j))) for j in jobs]
    out: list[Result | None] = [None] * len(checked)
    groups: dict[tuple, list[int]] = {}
    for n, (spec, job) in enumerate(checked):
        try:
            check_feasible(spec, job.payload_kg)
        except InfeasibleError as exc:
            if infeasible == "raise":
                raise
            out[n] = failed_result(
                spec, job.payload_kg, job.seed, ExitStatus.INFEASIBLE, f"infeasible: {exc}"
            )
            continue
        groups.setdefault(batch_key(spec, job.config), []).append(n)  # type: ignore[arg-type]
    for members in groups.values():
        flights = [
            prepare(spec, j.mission, j.environment, j.seed, j.payload_kg, j.config,
                    j.controller, j.gain_scale)  # type: ignore[arg-type]
            for spec, j in (checked[n] for n in members)
        ]  # fmt: skip
        for n, res in zip(members, fly(flights), strict=True):
            out[n] = res
    return out  # type: ignore[return-value]


def _run_chunk(args: tuple[list[Job], str]) -> list[Result]:
    return simulate_batch(args[0], args[1])


def simulate_many(
    jobs: Sequence[Job | Mapping[str, Any]],
    workers: int | None = None,
    infeasible: str = "raise",
) -> list[Result]:
    """Run many simulations: one lockstep batch per worker process, results in job order.

    The jobs are split into ``workers`` contiguous chunks, each flown by
    :func:`simulate_batch` in its own process (forked; spawned where fork is unavailable).
    A result does not depend on the batch it is flown in, so the results are bit-identical
    whatever the number of workers.

    Args:
        jobs: :class:`Job` objects or mappings with the same keys.
        workers: number of processes (default: ``os.cpu_count()``); 1 runs in this process.
        infeasible: as for :func:`simulate_batch`.
    """
    if infeasible not in ("raise", "result"):
        raise ValueError(f"infeasible must be 'raise' or 'result', got {infeasible!r}")
    jl = [j if isinstance(j, Job) else Job(**dict(j)) for j in jobs]
    if workers is None:
        workers = os.cpu_count() or 1
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    n = min(workers, max(len(jl), 1))
    bounds = [round(len(jl) * c / n) for c in range(n + 1)]
    chunks = [(jl[bounds[c] : bounds[c + 1]], infeasible) for c in range(n)]
    return [r for part in map_processes(_run_chunk, chunks, n) for r in part]
