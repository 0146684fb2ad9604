"""Many missions at once: a table of missions in, one row of answers per mission out.

A missions table (CSV or Parquet, or any list of mappings) has one row per mission and columns
named like the command-line options (:data:`MISSION_COLUMNS`): ``platform``, ``payload_kg``,
``distance_m`` or ``route`` (a route file, relative to the table's folder), ``speed_ms`` or
``optimal`` (true: fly the energy-optimal speed), ``altitude_m``, ``heading_deg``,
``wind_speed_ms``, ``wind_from_deg``, ``wind_file``, ``temperature_c``, ``humidity_pct``,
``reserve``, ``payload_drag_area_m2``.  An absent column, or an empty cell, takes the
command line's default; an ``id`` column (any text) is copied to the answers.  Any other
column is an error of the whole table (a misspelt column must not fall back silently to its
default).

:func:`estimate_many` answers every row; a row whose input is bad gets its error in its own
answer row (``error``, ``feasible`` false) and the other rows still run.  With the quasi-steady
model the rows are split into chunks flown in worker processes, each chunk in one array call
per platform; results do not depend on the chunking or the number of workers.
"""

from __future__ import annotations

import math
import os
import pathlib
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

from sim.physics.atmosphere import Environment
from sim.planner.base import (
    DEFAULT_ALTITUDE_M,
    DEFAULT_MODEL,
    DEFAULT_RESERVE_FRACTION,
    QUASI_STEADY,
    PlannerError,
    one_line,
    rel_path,
)
from sim.planner.platforms import ResolvedPlatform, resolve_platform
from sim.planner.request import CalibrationLike, Request, check_model, request
from sim.planner.results import Estimate
from sim.planner.routes import Route, load_route
from sim.planner.weather import WindProfile, load_wind_file, weather

__all__ = [
    "ANSWER_COLUMNS",
    "MISSION_COLUMNS",
    "estimate_many",
    "read_missions",
    "write_answers",
]

#: Mission columns and their defaults (the command line's); ``None``: not given.
MISSION_COLUMNS: dict[str, Any] = {
    "platform": None,
    "payload_kg": 0.0,
    "distance_m": None,
    "route": None,
    "speed_ms": 10.0,
    "optimal": False,
    "altitude_m": DEFAULT_ALTITUDE_M,
    "heading_deg": 0.0,
    "wind_speed_ms": 0.0,
    "wind_from_deg": 0.0,
    "wind_file": None,
    "temperature_c": Environment.temperature_c,
    "humidity_pct": Environment.relative_humidity_pct,
    "reserve": DEFAULT_RESERVE_FRACTION,
    "payload_drag_area_m2": None,
}
#: A column copied from the missions to the answers.
ID_COLUMN = "id"
_TEXT = ("platform", "route", "wind_file")
#: Columns of the answers, in order (``id`` first when the missions have one).
ANSWER_COLUMNS: tuple[str, ...] = (
    "row",
    *MISSION_COLUMNS,
    "energy_wh",
    "flight_time_s",
    "soc_landing",
    "peak_current_a",
    "battery_energy_wh",
    "completed",
    "feasible",
    "reason",
    "error",
    "model",
    "parameter_source",
    "payload_drag_source",
)
#: Rows per work item of the process pool (progress granularity; larger chunks share more of
#: an array call).
ROWS_PER_CHUNK = 500
_TRUE = {"true", "1", "yes", "y"}
_FALSE = {"false", "0", "no", "n", ""}


def _blank(v: Any) -> bool:
    return (
        v is None
        or (isinstance(v, float) and math.isnan(v))
        or (isinstance(v, str) and not v.strip())
    )


def _value(col: str, raw: Any) -> Any:
    """A cell parsed for ``col`` (its default when blank)."""
    if _blank(raw):
        return MISSION_COLUMNS[col]
    if col in _TEXT:
        return str(raw).strip()
    if col == "optimal":
        t = str(raw).strip().lower()
        if isinstance(raw, bool) or t in _TRUE | _FALSE:
            return raw if isinstance(raw, bool) else t in _TRUE
        raise PlannerError(f"optimal must be true or false, got {raw!r}")
    try:
        return float(raw)
    except (TypeError, ValueError):
        raise PlannerError(f"{col} must be a number, got {raw!r}") from None


class _Context:
    """Caches of one worker: resolved platforms, routes and wind files by name."""

    def __init__(self, base_dir: pathlib.Path, calibration: CalibrationLike, model: str) -> None:
        self.base = base_dir
        self.calibration = calibration
        self.model = model
        self.platforms: dict[tuple[str, float | None], ResolvedPlatform | PlannerError] = {}
        self.routes: dict[str, Route | PlannerError] = {}
        self.winds: dict[str, WindProfile | PlannerError] = {}

    def _cached(self, cache: dict, key: Any, make: Callable[[], Any]) -> Any:
        if key not in cache:
            try:
                cache[key] = make()
            except PlannerError as exc:
                cache[key] = exc
        out = cache[key]
        if isinstance(out, PlannerError):
            raise out
        return out

    def platform(self, name: str, drag: float | None) -> ResolvedPlatform:
        return self._cached(
            self.platforms, (name, drag),
            lambda: resolve_platform(name, self.calibration, drag),
        )  # fmt: skip

    def path(self, p: str) -> pathlib.Path:
        q = pathlib.Path(p)
        return q if q.is_absolute() else self.base / q

    def route(self, p: str) -> Route:
        return self._cached(self.routes, p, lambda: load_route(self.path(p)))

    def wind(self, p: str) -> WindProfile:
        return self._cached(self.winds, p, lambda: load_wind_file(self.path(p)))

    def request(self, m: Mapping[str, Any]) -> Request:
        if m["platform"] is None:
            raise PlannerError("no platform given")
        if (m["distance_m"] is None) == (m["route"] is None):
            raise PlannerError("give exactly one of distance_m or route")
        rp = self.platform(m["platform"], m["payload_drag_area_m2"])
        env = weather(
            wind_speed_ms=m["wind_speed_ms"], wind_from_deg=m["wind_from_deg"],
            temperature_c=m["temperature_c"], relative_humidity_pct=m["humidity_pct"],
        )  # fmt: skip
        return request(
            rp, m["payload_kg"], distance_m=m["distance_m"],
            route=self.route(m["route"]) if m["route"] is not None else None,
            speed_ms=m["speed_ms"], altitude_m=m["altitude_m"], heading_deg=m["heading_deg"],
            environment=env, wind=self.wind(m["wind_file"]) if m["wind_file"] else None,
            reserve_fraction=m["reserve"], model=self.model,
        )  # fmt: skip


def _parse(row: Mapping[str, Any]) -> dict[str, Any]:
    return {c: _value(c, row.get(c)) for c in MISSION_COLUMNS}


def _answer_row(n: int, row: Mapping[str, Any], m: dict[str, Any] | None,
                out: Estimate | PlannerError) -> dict[str, Any]:  # fmt: skip
    base: dict[str, Any] = {"row": n}
    if ID_COLUMN in row:
        base[ID_COLUMN] = None if _blank(row[ID_COLUMN]) else str(row[ID_COLUMN])
    if m is None:  # the row could not be parsed: echo it as given
        m = {c: (None if _blank(row.get(c)) else row.get(c)) for c in MISSION_COLUMNS}
    base.update(m)
    if isinstance(out, PlannerError):
        return {**base, "energy_wh": math.nan, "flight_time_s": math.nan,
                "soc_landing": math.nan, "peak_current_a": math.nan,
                "battery_energy_wh": math.nan, "completed": False, "feasible": False,
                "reason": "bad input", "error": one_line(out), "model": None,
                "parameter_source": None, "payload_drag_source": None}  # fmt: skip
    base.update(
        speed_ms=out.speed_ms,
        payload_drag_area_m2=out.payload_drag_area_m2,
        energy_wh=out.energy_wh,
        flight_time_s=out.flight_time_s,
        soc_landing=out.soc_landing,
        peak_current_a=out.peak_current_a,
        battery_energy_wh=out.battery_energy_wh,
        completed=out.completed,
        feasible=out.feasible,
        reason=out.reason,
        error="",
        model=out.model,
        parameter_source=out.parameter_source,
        payload_drag_source=out.payload_drag_source,
    )
    return base


def _optimal(ctx: _Context, m: Mapping[str, Any], req: Request) -> Estimate:
    from sim.planner.optimal import optimal_speed

    rp = ctx.platform(m["platform"], m["payload_drag_area_m2"])
    o = optimal_speed(
        rp, req.payload_kg, distance_m=m["distance_m"],
        route=ctx.route(m["route"]) if m["route"] is not None else None,
        speed_ms=req.speed_ms, altitude_m=m["altitude_m"], heading_deg=m["heading_deg"],
        environment=req.env, wind=req.wind, reserve_fraction=req.reserve, model=ctx.model,
        workers=1,
    )  # fmt: skip
    return o.estimate_at_opt


#: Rows of a chunk from which its worker runs the physics compiled from the start
#: (:func:`sim.physics.jit.expect_work`): numba's start-up (~1 s) against ~0.1 ms per mission.
BULK_COMPILED_ROWS = 500


def _run_chunk(args: tuple[list[tuple[int, dict[str, Any]]], str, Any, str]) -> list[dict]:
    """Answers of one chunk of ``(row number, row)`` (runs in a worker process)."""
    from sim.physics import jit

    rows, base, calibration, model = args
    if len(rows) >= BULK_COMPILED_ROWS:
        jit.expect_work()  # thousands of missions: the compiled kernels pay for their start-up
    ctx = _Context(pathlib.Path(base), calibration, model)
    parsed: list[dict[str, Any] | None] = []
    outs: list[Estimate | PlannerError | None] = []
    reqs: list[Request] = []
    where: list[int] = []
    for _, row in rows:
        m: dict[str, Any] | None = None
        try:
            m = _parse(row)
            req = ctx.request(m)
            if m["optimal"]:
                outs.append(_optimal(ctx, m, req))
            else:
                outs.append(None)
                reqs.append(req)
                where.append(len(outs) - 1)
        except PlannerError as exc:
            outs.append(exc)
        parsed.append(m)
    if reqs:
        if model == QUASI_STEADY:
            from sim.planner import qs_flight

            answered = qs_flight.estimates(reqs)
        else:
            from sim.planner import closed_loop

            answered = closed_loop.answer_many(reqs, 1)
        for i, a in zip(where, answered, strict=True):
            outs[i] = a
    return [
        _answer_row(n, row, m, o)  # type: ignore[arg-type]
        for (n, row), m, o in zip(rows, parsed, outs, strict=True)
    ]


def check_columns(columns: Iterable[str], source: str = "missions") -> None:
    """The columns are known ones (:data:`MISSION_COLUMNS` or ``id``) and name a mission."""
    cols = list(columns)
    unknown = [c for c in cols if c not in MISSION_COLUMNS and c != ID_COLUMN]
    if unknown:
        raise PlannerError(
            f"{source}: unknown column(s) {', '.join(map(repr, unknown))}; known: "
            f"{', '.join([*MISSION_COLUMNS, ID_COLUMN])}"
        )
    if "platform" not in cols:
        raise PlannerError(f"{source}: column 'platform' is missing")
    if "distance_m" not in cols and "route" not in cols:
        raise PlannerError(f"{source}: give a column 'distance_m' or 'route'")


def estimate_many(
    missions: Sequence[Mapping[str, Any]] | Any,
    *,
    base_dir: str | os.PathLike[str] | None = None,
    calibration: CalibrationLike = None,
    model: str = DEFAULT_MODEL,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """Answer every mission (one answer dict per mission, in order; see module docstring).

    Args:
        missions: a ``pandas.DataFrame`` or a sequence of mappings (column -> value).
        base_dir: folder that relative ``route`` and ``wind_file`` paths start from (default:
            the working directory).
        calibration: as in :func:`sim.planner.estimate`, for every row.
        model: ``"quasi_steady"`` (default) or ``"closed_loop"``.
        workers: processes (default: all CPUs).
        progress: ``progress(rows_done, rows_total)`` after each chunk.

    Raises:
        PlannerError: a bad table (unknown columns, no platform or mission column), a bad
            model or worker count; a bad ROW is answered in its own row instead.
    """
    from sim.parallel import map_processes

    model = check_model(model)
    if hasattr(missions, "to_dict") and hasattr(missions, "columns"):
        check_columns([str(c) for c in missions.columns])
        rows = missions.to_dict(orient="records")
    else:
        rows = [dict(r) for r in missions]
        check_columns(sorted({str(c) for r in rows for c in r}))
    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    if not (isinstance(n_workers, int) and n_workers >= 1):
        raise PlannerError(f"workers must be an integer >= 1, got {n_workers!r}")
    base = str(pathlib.Path(base_dir) if base_dir is not None else pathlib.Path.cwd())
    numbered = list(enumerate(rows, start=1))
    per = max(1, min(ROWS_PER_CHUNK, math.ceil(len(numbered) / n_workers)))
    chunks = [numbered[i : i + per] for i in range(0, len(numbered), per)]
    sizes = [len(c) for c in chunks]

    def step(done: int, _total: int) -> None:
        if progress is not None:
            progress(sum(sizes[:done]), len(numbered))

    tasks = [(c, base, calibration, model) for c in chunks]
    answers = map_processes(_run_chunk, tasks, n_workers, step if progress else None)
    return [a for part in answers for a in part]


def _kind(path: pathlib.Path, what: str) -> str:
    ext = path.suffix.lower()
    if ext in (".csv", ".parquet", ".pq"):
        return "parquet" if ext != ".csv" else "csv"
    raise PlannerError(f"{what} {rel_path(path)} must be .csv or .parquet, not {ext or 'none'}")


def read_missions(path: str | os.PathLike[str]) -> Any:
    """The missions table of a CSV (every cell as text) or Parquet file, columns checked.

    Raises:
        PlannerError: unreadable file, wrong format, no rows, bad columns.
    """
    import pandas as pd

    p = pathlib.Path(path)
    kind = _kind(p, "missions file")
    try:
        if kind == "csv":
            df = pd.read_csv(p, dtype=str, keep_default_na=False, skip_blank_lines=True,
                             comment="#")  # fmt: skip
        else:
            df = pd.read_parquet(p)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise PlannerError(f"cannot read missions file {rel_path(p)}: {one_line(exc)}") from None
    except Exception as exc:  # pyarrow's own errors (ArrowInvalid, ...) are not ValueErrors
        raise PlannerError(f"cannot read missions file {rel_path(p)}: {one_line(exc)}") from None
    df.columns = [str(c).strip() for c in df.columns]
    check_columns(df.columns, rel_path(p))
    if len(df) == 0:
        raise PlannerError(f"missions file {rel_path(p)} has no rows")
    return df


def check_output(path: str | os.PathLike[str]) -> pathlib.Path:
    """The answers' path, if its format is known (checked before any work is done)."""
    p = pathlib.Path(path)
    _kind(p, "output file")
    return p


def write_answers(answers: Sequence[Mapping[str, Any]], path: str | os.PathLike[str]) -> None:
    """Write the answers atomically as CSV (round-trip precision) or Parquet."""
    import pandas as pd

    from sim.io import atomic_path, write_csv_atomic

    p = check_output(path)
    cols = [c for c in (ID_COLUMN, *ANSWER_COLUMNS) if any(c in a for a in answers)]
    df = pd.DataFrame(list(answers), columns=cols)
    if _kind(p, "output file") == "csv":
        write_csv_atomic(df, p)
    else:
        with atomic_path(p) as tmp:
            df.to_parquet(tmp, index=False)
