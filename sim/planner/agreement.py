"""How well the quasi-steady model reproduces the closed loop: the agreement grid.

Every platform x two payloads (the lightest and heaviest of its paper payloads) x cruise
speeds 2-16 m/s x calm / head / tail / cross wind, on a delivery route with three legs at
different heights (:data:`ROUTE`), flown by both models (:func:`sim.planner.estimate`); plus
hover endurance (calm and 5 m/s wind) and straight-line range (two speeds, the four winds) with
the heaviest payload.  Each row holds both answers and their relative difference:

- missions that complete in both models: the energy and the flight time; otherwise (the
  battery runs out in both) the time and energy to the cut-off; a mission that completes in
  one model only is a disagreement of its own (``status_agree`` false);
- endurance: the time to the reserve and to the cut-off;
- range: the distance at the reserve and at the cut-off.

A cut-off in the middle of a mission is a threshold on the terminal voltage at the flight's
power peaks.  When the voltage only grazes the cut-off, the closed loop's control transients
(short power peaks while it tilts into and out of each acceleration, which the quasi-steady
pieces do not have) decide at WHICH peak the battery stops, and the time to the cut-off jumps
from one peak to the next.  Such a cut-off is ill-conditioned: raising the cut-off voltage by
:data:`CUTOFF_SENSITIVITY` (0.1 %) moves the quasi-steady cut-off by more than the tolerance.
For those cases the table records the bracket instead: the closed loop's cut-off lies between
the quasi-steady cut-offs with the raised and the nominal cut-off voltage
(``cutoff_bracketed``).

``python -m sim.planner.agreement -o agreement.csv`` writes the table and prints the largest
|difference| per platform and quantity as JSON.  The test suite flies the grid with
``pytest -m slow`` (tests/test_planner_agreement.py) and asserts every difference is below
:data:`TOLERANCE`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

from sim.planner.base import CLOSED_LOOP, QUASI_STEADY

__all__ = [
    "CUTOFF_SENSITIVITY",
    "ROUTE",
    "SPEEDS_MS",
    "TOLERANCE",
    "WINDS",
    "Case",
    "cases",
    "compared",
    "run_case",
    "summary",
]

#: Largest relative difference the issue allows between the two models (1 %).
TOLERANCE = 0.01
#: Relative raise of the cut-off voltage that tells an ill-conditioned mid-mission cut-off
#: (module docstring): 0.1 %, 10-25 mV on these packs, less than the extra sag of the closed
#: loop's transient power peaks; a cut-off that this raise moves by more than the tolerance is
#: decided by a smaller voltage margin than the transients.
CUTOFF_SENSITIVITY = 0.001
#: Cruise speeds of the mission grid (m/s).
SPEEDS_MS: tuple[float, ...] = (2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0)
#: Speeds of the range grid (m/s).
RANGE_SPEEDS_MS: tuple[float, ...] = (6.0, 12.0)
#: Wind speed of the windy cases (m/s).
WIND_MS = 5.0
#: Wind cases: name -> direction it blows FROM (deg), relative to the first leg (north).
WINDS: dict[str, float | None] = {"calm": None, "head": 0.0, "tail": 180.0, "cross": 90.0}
#: The route: (east, north) waypoints (m) and heights above the take-off ground (m): north
#: 500 m climbing to 50 m, east 400 m descending to 30 m, back to the start.
ROUTE: tuple[tuple[tuple[float, float], ...], tuple[float, ...]] = (
    ((0.0, 0.0), (0.0, 500.0), (400.0, 500.0), (0.0, 0.0)),
    (0.0, 50.0, 30.0, 0.0),
)


@dataclass(frozen=True)
class Case:
    """One comparison: ``kind`` is "mission", "endurance" or "range"."""

    kind: str
    platform: str
    payload_kg: float
    speed_ms: float
    wind: str


def _payloads(name: str) -> tuple[float, float]:
    from sim.vehicle.spec import load_platform

    s = load_platform(name)
    p = s.paper.payloads_kg if s.paper is not None else (0.0,)
    return min(p), max(p)


def cases() -> list[Case]:
    """The whole grid (module docstring)."""
    from sim.vehicle.spec import available_platforms

    out = []
    for name in available_platforms():
        lo, hi = _payloads(name)
        for pay in sorted({lo, hi}):
            for v in SPEEDS_MS:
                out.extend(Case("mission", name, pay, v, w) for w in WINDS)
        out.extend(Case("endurance", name, hi, 0.0, w) for w in ("calm", "head"))
        for v in RANGE_SPEEDS_MS:
            out.extend(Case("range", name, hi, v, w) for w in WINDS)
    return out


def _route() -> Any:
    import numpy as np

    from sim.planner.routes import Route

    pts, alts = ROUTE
    xy = np.array(pts)
    length = float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))
    return Route("agreement route", (0.0, 0.0), pts, alts, length)


def _rel(a: float, b: float) -> float:
    return a / b - 1.0 if b and math.isfinite(a) and math.isfinite(b) else math.nan


def run_case(case: Case) -> dict[str, Any]:
    """Both models' answers to ``case`` and their relative differences (one table row).

    A case beyond the platform (the airspeed a leg needs in the wind exceeds its capability)
    has no answers: its row says why (``skipped``)."""
    from sim import planner

    try:
        return _run_case(case)
    except planner.PlannerError as exc:
        return {**asdict(case), "skipped": str(exc), "status_agree": True}


def _run_case(case: Case) -> dict[str, Any]:
    from sim import planner

    wfrom = WINDS[case.wind]
    env = planner.weather(WIND_MS if wfrom is not None else 0.0, wfrom or 0.0)
    kw: dict[str, Any] = {"environment": env, "calibration": False}
    row: dict[str, Any] = {**asdict(case), "skipped": ""}
    if case.kind == "mission":
        a, b = (
            planner.estimate(case.platform, case.payload_kg, route=_route(),
                             speed_ms=case.speed_ms, model=m, **kw)
            for m in (QUASI_STEADY, CLOSED_LOOP)
        )  # fmt: skip
        row.update(
            qs_completed=a.completed, cl_completed=b.completed,
            status_agree=a.completed == b.completed,
            qs_energy_wh=a.energy_wh, cl_energy_wh=b.energy_wh,
            qs_time_s=a.flight_time_s, cl_time_s=b.flight_time_s,
            qs_soc=a.soc_landing, cl_soc=b.soc_landing,
            energy_error=_rel(a.energy_wh, b.energy_wh),
            time_error=_rel(a.flight_time_s, b.flight_time_s),
            soc_difference=a.soc_landing - b.soc_landing,
            cutoff_ill_conditioned=False, cutoff_bracketed=True,
        )  # fmt: skip
        if not a.completed and not b.completed:
            row.update(_cutoff_conditioning(case, kw, a.flight_time_s, b.flight_time_s))
    elif case.kind == "endurance":
        a, b = (
            planner.endurance(case.platform, case.payload_kg, model=m, **kw)
            for m in (QUASI_STEADY, CLOSED_LOOP)
        )
        row.update(
            qs_reserve_s=a.endurance_s, cl_reserve_s=b.endurance_s,
            qs_cutoff_s=a.to_cutoff_s, cl_cutoff_s=b.to_cutoff_s,
            reserve_error=_rel(a.endurance_s, b.endurance_s),
            cutoff_error=_rel(a.to_cutoff_s, b.to_cutoff_s),
            status_agree=a.reserve_reached == b.reserve_reached,
        )  # fmt: skip
    else:
        a, b = (
            planner.max_range(case.platform, case.payload_kg, speed_ms=case.speed_ms,
                              model=m, **kw)
            for m in (QUASI_STEADY, CLOSED_LOOP)
        )  # fmt: skip
        row.update(
            qs_reserve_m=a.range_m, cl_reserve_m=b.range_m,
            qs_cutoff_m=a.to_cutoff_m, cl_cutoff_m=b.to_cutoff_m,
            reserve_error=_rel(a.range_m, b.range_m),
            cutoff_error=_rel(a.to_cutoff_m, b.to_cutoff_m),
            status_agree=a.reserve_reached == b.reserve_reached,
        )  # fmt: skip
    return row


def _cutoff_conditioning(case: Case, kw: dict[str, Any], t_qs: float, t_cl: float) -> dict:
    """Is the quasi-steady cut-off time ill-conditioned, and does it bracket the closed loop's?"""
    import dataclasses

    from sim import planner

    spec = planner.resolve_platform(case.platform, False).spec
    bat = spec.battery
    raised = dataclasses.replace(
        spec,
        battery=dataclasses.replace(
            bat, cutoff_v_per_cell=bat.cutoff_v_per_cell * (1.0 + CUTOFF_SENSITIVITY)
        ),
    )
    t_raised = planner.estimate(raised, case.payload_kg, route=_route(), speed_ms=case.speed_ms,
                                **kw).flight_time_s  # fmt: skip
    slack = TOLERANCE * t_qs
    return {
        "qs_time_raised_cutoff_s": t_raised,
        "cutoff_ill_conditioned": abs(t_raised / t_qs - 1.0) > TOLERANCE,
        "cutoff_bracketed": t_raised - slack <= t_cl <= t_qs + slack,
    }


def compared(row: dict[str, Any]) -> dict[str, float]:
    """The relative differences of a row that must be within :data:`TOLERANCE` (an
    ill-conditioned cut-off has none: its bracket is checked instead)."""
    if row.get("skipped") or row.get("cutoff_ill_conditioned"):
        return {}
    return {q: row[q] for q in QUANTITIES[row["kind"]]}


def group(row: dict[str, Any]) -> str:
    """The summary group of a row: the kind, missions split by whether they complete."""
    if row["kind"] != "mission":
        return row["kind"]
    if row.get("qs_completed") and row.get("cl_completed"):
        return "mission"
    return "mission_cutoff"


#: Per kind: the quantities compared (their ``*_error`` columns).
QUANTITIES: dict[str, tuple[str, ...]] = {
    "mission": ("energy_error", "time_error"),
    "endurance": ("reserve_error", "cutoff_error"),
    "range": ("reserve_error", "cutoff_error"),
}


def summary(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Largest |relative difference| per platform, group and quantity; cut-offs that are
    ill-conditioned (and whether each is bracketed); disagreeing statuses."""
    out: dict[str, Any] = {}
    for r in rows:
        d = out.setdefault(r["platform"], {})
        if r.get("skipped"):
            d["skipped_beyond_platform"] = d.get("skipped_beyond_platform", 0) + 1
            continue
        g = group(r)
        for q, v in compared(r).items():
            key = f"{g}_{q}"
            if math.isfinite(v):
                d[key] = max(d.get(key, 0.0), abs(v))
        if r.get("cutoff_ill_conditioned"):
            d["cutoff_ill_conditioned"] = d.get("cutoff_ill_conditioned", 0) + 1
            if not r["cutoff_bracketed"]:
                d["cutoff_not_bracketed"] = d.get("cutoff_not_bracketed", 0) + 1
        if not r["status_agree"]:
            d["status_disagreements"] = d.get("status_disagreements", 0) + 1
    worst = max((v for d in out.values() for k, v in d.items() if k.endswith("error")),
                default=math.nan)  # fmt: skip
    skipped = sum(1 for r in rows if r.get("skipped"))
    return {"per_platform": out, "max_abs_error": worst, "cases": len(rows),
            "compared": len(rows) - skipped}  # fmt: skip


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m sim.planner.agreement -o table.csv``: fly the grid, print the summary."""
    ap = argparse.ArgumentParser(prog="python -m sim.planner.agreement", description=__doc__)
    ap.add_argument("-o", "--output", required=True, help="CSV table of every case")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--kind", choices=sorted(QUANTITIES), action="append",
                    help="only these kinds (repeatable; default: all)")  # fmt: skip
    ap.add_argument("--platform", action="append", help="only these platforms (repeatable)")
    a = ap.parse_args(argv)
    import pandas as pd

    from sim.io import write_csv_atomic
    from sim.parallel import map_processes

    todo = [
        c for c in cases()
        if (a.kind is None or c.kind in a.kind) and (a.platform is None or c.platform in a.platform)
    ]  # fmt: skip

    def progress(done: int, total: int) -> None:
        print(f"{done}/{total}", file=sys.stderr, flush=True)

    rows = map_processes(run_case, todo, a.workers, progress)
    write_csv_atomic(pd.DataFrame(rows), a.output)
    print(json.dumps(summary(rows)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
