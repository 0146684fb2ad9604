"""The planner's quasi-steady answers: estimates (many at once), hover endurance, range.

Each mission is flown by the quasi-steady mission model (:mod:`sim.planner.qs_mission`): its
pieces' trims are checked against the platform's limits (:func:`check_steady_trim`), the
battery is integrated over its power (:mod:`sim.planner.discharge`), and the flight is read the
way the closed loop's is (:mod:`sim.planner.closed_loop`): energy and time to touchdown or to
the cut-off, the state of charge at the end, the time and distance at the reserve.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from sim.flight.mission import PHASES, Mission
from sim.physics.atmosphere import Environment
from sim.planner.base import QUASI_STEADY, PlannerError
from sim.planner.checks import check_steady_trim
from sim.planner.discharge import Discharge, discharge
from sim.planner.platforms import ResolvedPlatform
from sim.planner.qs_mission import (
    FlightPlan,
    PowerTimeline,
    flight_pieces,
    position_at,
    power_timelines,
    touchdown_s,
)
from sim.planner.request import Request, evidence_of, make_endurance, make_estimate, make_range
from sim.planner.results import Endurance, Estimate, Range, Trace
from sim.planner.weather import WindProfile
from sim.vehicle.spec import PlatformSpec

__all__ = ["CHUNK_MISSIONS", "MODEL", "endurance", "estimates", "max_range", "timelines"]

#: The name this model answers under in every output.
MODEL = QUASI_STEADY
#: Missions per array call of the quasi-steady model (bounds the memory of a bulk run).
CHUNK_MISSIONS = 256


def plan(
    spec: PlatformSpec,
    payload_kg: float,
    mission: Mission,
    env: Environment,
    wind: WindProfile | None,
) -> FlightPlan:
    """The :class:`FlightPlan` of ``mission`` for ``spec`` (with its parcel) and payload."""
    return FlightPlan(
        flight_pieces(mission, touchdown_s(spec)),
        spec.total_mass(payload_kg),
        spec.drag_coefficient * spec.frontal_area_m2,
        env,
        wind,
    )


def timelines(
    specs: Sequence[PlatformSpec],
    plans: Sequence[FlightPlan],
    base: Sequence[object] | None = None,
    progress: Callable[[int], None] | None = None,
) -> list[PowerTimeline]:
    """Power timelines of many plans, one array call per platform and chunk.

    ``base[i]`` groups the plans flown by the same platform (its rotors, motors, limits; the
    drag area comes from each plan); default: the spec objects themselves.  ``progress(n)``
    is called with the number of missions done after each chunk.
    """
    keys = list(base) if base is not None else [id(s) for s in specs]
    groups: dict[object, list[int]] = {}
    for i, k in enumerate(keys):
        groups.setdefault(k, []).append(i)
    out: list[PowerTimeline | None] = [None] * len(plans)
    for idx in groups.values():
        for c in range(0, len(idx), CHUNK_MISSIONS):
            part = idx[c : c + CHUNK_MISSIONS]
            for i, tl in zip(part, power_timelines(specs[part[0]], [plans[i] for i in part]),
                             strict=True):  # fmt: skip
                out[i] = tl
            if progress is not None:
                progress(len(part))
    return out  # type: ignore[return-value]


def trace(d: Discharge) -> Trace:
    """The battery steps of a flight as a :class:`Trace`."""
    return Trace(
        t_s=d.t_s,
        power_w=d.power_w,
        voltage_v=d.voltage_v,
        current_a=d.current_a,
        soc=d.soc_start,
        phase=tuple(PHASES[int(k)] for k in d.phase),
    )


def _depletion(d: Discharge) -> str | None:
    if not d.depleted:
        return None
    return f"battery depleted at t={d.end_s:.1f} s (soc={d.soc_final:.3f})"


def estimate_from(
    req: Request, tl: PowerTimeline, keep_trace: bool, evidence: tuple[str, str] | None = None
) -> Estimate:
    """The estimate of ``req`` from its power timeline (trim checked, battery integrated)."""
    check_steady_trim(req.spec, req.payload_kg, req.env, req.speed_ms, req.max_wind_ms, tl)
    d = discharge(req.spec.battery, req.env.temperature_c, tl)
    return make_estimate(req, MODEL, d.energy_wh, d.end_s, d.soc_final, d.peak_current_a,
                         _depletion(d), trace(d) if keep_trace else None, evidence)  # fmt: skip


def estimates(
    reqs: Sequence[Request],
    keep_trace: bool = False,
    progress: Callable[[int], None] | None = None,
) -> list[Estimate | PlannerError]:
    """The quasi-steady estimate of each request (a PlannerError in its place if its mission
    is beyond the platform)."""
    specs = [r.spec for r in reqs]
    plans = [plan(r.spec, r.payload_kg, r.mission, r.env, r.wind) for r in reqs]
    tls = timelines(specs, plans, [id(r.rp.spec) for r in reqs], progress)
    evidence = evidence_of(reqs)  # one array call per platform
    out: list[Estimate | PlannerError] = []
    for r, tl, ev in zip(reqs, tls, evidence, strict=True):
        try:
            out.append(estimate_from(r, tl, keep_trace, ev))
        except PlannerError as exc:
            out.append(exc)
    return out


def _to_cutoff(
    spec: PlatformSpec,
    payload_kg: float,
    speed_ms: float,
    env: Environment,
    wind: WindProfile | None,
    mission: Mission,
) -> tuple[FlightPlan, Discharge]:
    p = plan(spec, payload_kg, mission, env, wind)
    tl = power_timelines(spec, [p])[0]
    wmax = wind.max_speed_ms if wind is not None else math.hypot(*env.wind_enu_ms[:2])
    check_steady_trim(spec, payload_kg, env, speed_ms, wmax, tl)
    d = discharge(spec.battery, env.temperature_c, tl)
    if not d.depleted:
        raise PlannerError(f"{spec.name}: the flight ended before the battery did")
    return p, d


def _at_reserve(d: Discharge, reserve: float) -> tuple[float, bool]:
    t = d.time_at_soc(reserve)
    if math.isfinite(t) and t < d.end_s:
        return t, True
    return d.end_s, False


def endurance(
    rp: ResolvedPlatform,
    spec: PlatformSpec,
    payload_kg: float,
    altitude_m: float,
    env: Environment,
    wind: WindProfile | None,
    reserve: float,
    mission: Mission,
) -> Endurance:
    """Hover endurance to the reserve (see :func:`sim.planner.endurance`)."""
    _, d = _to_cutoff(spec, payload_kg, 0.0, env, wind, mission)
    t, reached = _at_reserve(d, reserve)
    return make_endurance(rp, spec, MODEL, payload_kg, altitude_m, reserve, t, d.end_s,
                          d.energy_until_wh(t), reached, env, wind)  # fmt: skip


def max_range(
    rp: ResolvedPlatform,
    spec: PlatformSpec,
    payload_kg: float,
    speed_ms: float,
    heading_deg: float,
    altitude_m: float,
    env: Environment,
    wind: WindProfile | None,
    reserve: float,
    mission: Mission,
) -> Range:
    """Straight-line range to the reserve (see :func:`sim.planner.max_range`)."""
    p, d = _to_cutoff(spec, payload_kg, speed_ms, env, wind, mission)
    t, reached = _at_reserve(d, reserve)
    x0, y0, _ = p.pieces[0].p0

    def dist(ts: float) -> float:
        x, y, _ = position_at(p.pieces, ts)
        return float(np.hypot(x - x0, y - y0))

    return make_range(rp, spec, MODEL, payload_kg, speed_ms, heading_deg, altitude_m, reserve,
                      dist(t), dist(d.end_s), t, d.energy_until_wh(t), reached, env,
                      wind)  # fmt: skip
