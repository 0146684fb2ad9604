"""The planner's closed-loop answers: missions flown in MuJoCo (``model="closed_loop"``).

Every closed-loop flight of the planner goes through :func:`run` (one mission) or
:func:`run_many` (a list of missions in a process pool), so swapping the runner (e.g. for a
batched one) is a change in this file only.  Imported lazily: MuJoCo and pandas load only when
the closed loop is asked for.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from sim.flight.mission import Mission
from sim.flight.runner import Result, SimConfig, simulate
from sim.flight.status import ExitStatus
from sim.parallel import map_processes
from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH
from sim.planner.base import CLOSED_LOOP, PlannerError, one_line
from sim.planner.platforms import ResolvedPlatform
from sim.planner.request import Request, make_endurance, make_estimate, make_range
from sim.planner.results import Endurance, Estimate, Range, Trace
from sim.planner.routes import time_bound_s
from sim.vehicle.spec import PlatformError, PlatformSpec

__all__ = [
    "MODEL",
    "Flown",
    "answer_many",
    "endurance",
    "max_range",
    "run",
    "summarise",
    "to_reserve",
    "trace",
]

#: The name this model answers under in every output.
MODEL = CLOSED_LOOP


def run(
    spec: PlatformSpec,
    mission: Mission,
    env: Environment,
    seed: int,
    payload_kg: float,
    config: SimConfig | None = None,
) -> Result:
    """Fly one mission closed loop; bad input as :class:`PlannerError`."""
    try:
        return simulate(spec, mission, env, seed=seed, payload_kg=payload_kg, config=config)
    except (ValueError, PlatformError) as exc:  # InfeasibleError is a ValueError
        raise PlannerError(one_line(exc)) from None


def _answer(req: Request) -> Estimate | PlannerError:
    try:
        res = run(req.spec, req.mission, req.env, req.seed, req.payload_kg)
    except PlannerError as exc:
        return exc
    return summarise(req, res, keep_trace=False)


def answer_many(
    reqs: Sequence[Request],
    workers: int,
    progress: Callable[[int, int], None] | None = None,
) -> list[Estimate | PlannerError]:
    """The closed-loop estimate of each request (its PlannerError in its place), in
    ``workers`` processes."""
    return map_processes(_answer, list(reqs), workers, progress)


def trace(res: Result) -> Trace:
    """The closed loop's 10 Hz log as a :class:`Trace`."""
    log = res.log
    return Trace(
        t_s=log["t_s"].to_numpy(),
        power_w=log["power_w"].to_numpy(),
        voltage_v=log["voltage_v"].to_numpy(),
        current_a=log["current_a"].to_numpy(),
        soc=log["soc"].to_numpy(),
        phase=tuple(str(p) for p in log["phase"]),
    )


class Flown:
    """A flight to cut-off read at the reserve: times, distances and energies."""

    def __init__(self, res: Result, reserve: float) -> None:
        log = res.log
        self.t = log["t_s"].to_numpy()
        soc = log["soc"].to_numpy()
        below = np.nonzero(soc <= reserve)[0]
        self.reached = below.size > 0
        self.k = int(below[0]) if self.reached else len(soc) - 1
        self.armed = float(self.t[np.argmax(log["phase"].to_numpy() != "idle_before")])
        self.x = log["x"].to_numpy()
        self.y = log["y"].to_numpy()
        self.p = log["power_w"].to_numpy()
        self.res = res

    @property
    def t_reserve_s(self) -> float:
        """Time from take-off to the reserve (s)."""
        return float(self.t[self.k]) - self.armed

    @property
    def energy_to_reserve_wh(self) -> float:
        """Eq. (1) energy until the reserve (Wh)."""
        k = self.k
        return float(np.trapezoid(self.p[: k + 1], self.t[: k + 1]) / J_PER_WH) if k > 0 else 0.0

    @property
    def range_m(self) -> float:
        """Horizontal distance at the reserve (m)."""
        return float(math.hypot(self.x[self.k] - self.x[0], self.y[self.k] - self.y[0]))


def to_reserve(
    spec: PlatformSpec,
    mission: Mission,
    env: Environment,
    seed: int,
    payload_kg: float,
    reserve: float,
) -> Flown:
    """Fly ``mission`` (longer than the battery lasts) to the cut-off; read it at the reserve.

    Raises:
        PlannerError: the flight ended for another reason than the battery.
    """
    cfg = SimConfig(max_duration_s=time_bound_s(spec, payload_kg, env))
    res = run(spec, mission, env, seed, payload_kg, cfg)
    if res.status is not ExitStatus.BATTERY_DEPLETED:
        raise PlannerError(f"{spec.name}: the flight ended before the battery did: {res.reason}")
    return Flown(res, reserve)


def summarise(req: Request, res: Result, keep_trace: bool = True) -> Estimate:
    """The :class:`Estimate` of a closed-loop flight of ``req``."""
    log = res.log
    soc = float(log["soc"].iloc[-1]) if len(log) else math.nan
    peak = float(log["current_a"].max()) if len(log) else math.nan
    return make_estimate(req, MODEL, res.energy_wh, res.flight_time_s, soc, peak,
                         None if res.success else res.reason,
                         trace(res) if keep_trace else None)  # fmt: skip


def endurance(
    rp: ResolvedPlatform,
    spec: PlatformSpec,
    payload_kg: float,
    altitude_m: float,
    env: Environment,
    seed: int,
    reserve: float,
    mission: Mission,
) -> Endurance:
    """Hover endurance to the reserve, closed loop (see :func:`sim.planner.endurance`)."""
    f = to_reserve(spec, mission, env, seed, payload_kg, reserve)
    return make_endurance(rp, spec, MODEL, payload_kg, altitude_m, reserve, f.t_reserve_s,
                          f.res.flight_time_s, f.energy_to_reserve_wh, f.reached, env,
                          None)  # fmt: skip


def max_range(
    rp: ResolvedPlatform,
    spec: PlatformSpec,
    payload_kg: float,
    speed_ms: float,
    heading_deg: float,
    altitude_m: float,
    env: Environment,
    seed: int,
    reserve: float,
    mission: Mission,
) -> Range:
    """Straight-line range to the reserve, closed loop (see :func:`sim.planner.max_range`)."""
    f = to_reserve(spec, mission, env, seed, payload_kg, reserve)
    return make_range(rp, spec, MODEL, payload_kg, speed_ms, heading_deg, altitude_m, reserve,
                      f.range_m, f.res.extra["distance_m"], f.t_reserve_s,
                      f.energy_to_reserve_wh, f.reached, env, None)  # fmt: skip
