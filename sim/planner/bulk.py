"""Many missions at once: a table of missions in, one row of answers per mission out.

A missions table (CSV or Parquet, or any list of mappings) has one row per mission and columns
named like the command-line options (:data:`MISSION_COLUMNS`): ``platform``, ``payload_kg``,
``distance_m`` or ``route`` (a route file), ``speed_ms`` or
``optimal`` (true: fly the energy-optimal speed), ``altitude_m``, ``heading_deg``,
``wind_speed_ms``, ``wind_from_deg``, ``wind_file``, ``temperature_c``, ``humidity_pct``,
``reserve``, ``payload_drag_area_m2``.  An absent column, or an empty cell, takes the
command line's default; an ``id`` column (any text) is copied to the answers.  Any other
column is an error of the whole table (a misspelt column must not fall back silently to its
default).

Files named in the table (``route``, ``wind_file``, and a ``platform`` that is a path, not a
name) are relative to the table's folder (``base_dir``), and by default
(``restrict_paths=True``) must lie in that folder or below, symbolic links resolved: a table
from someone else cannot make the planner read files elsewhere on the machine.  They are read
as bounded regular files (:mod:`sim.infiles`), and their errors never quote their content.

:func:`estimate_many` answers every row; a row whose input is bad gets its error in its own
answer row (``error``, ``feasible`` false) and the other rows still run.  With the quasi-steady
model the rows are split into chunks flown in worker processes, each chunk in one array call
per platform; results do not depend on the chunking or the number of workers.

An interrupt (Ctrl-C, or the :class:`Terminated` a SIGTERM handler raises) stops the work at
once (the workers are killed, :func:`sim.parallel.map_processes`) and raises
:class:`Interrupted` carrying the rows answered so far.  In the answers CSV, a text cell that
a spreadsheet would run as a formula is escaped (:func:`escape_formula`).
"""

from __future__ import annotations

import math
import os
import pathlib
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

from sim.infiles import InputFileError, check_regular_file, resolve_within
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
    "Interrupted",
    "Terminated",
    "escape_formula",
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
    "evidence",
    "evidence_detail",
)
#: Rows per work item of the process pool (progress granularity; larger chunks share more of
#: an array call).
ROWS_PER_CHUNK = 500
_TRUE = {"true", "1", "yes", "y"}
_FALSE = {"false", "0", "no", "n", ""}
#: Largest missions file read (bytes): 2 GiB, some 20 million missions.
MAX_MISSIONS_BYTES = 2 * 1024**3
#: Longest cell text repeated in an error (characters); the rest is cut.
ECHO_CHARS = 40
#: First characters with which a spreadsheet reads a cell as a formula (OWASP, "CSV
#: Injection": = + - @, tab, carriage return; OWASP ASVS 1.2.10 adds the NUL character).
FORMULA_TRIGGERS = ("=", "+", "-", "@", "\t", "\r", "\0")


class Terminated(KeyboardInterrupt):
    """Raised by a SIGTERM handler to stop a batch like Ctrl-C does."""


class Interrupted(Exception):
    """A batch stopped by Ctrl-C or SIGTERM: the rows answered so far.

    Attributes:
        answers: the answer rows finished before the interrupt, in row order.
        total: the number of missions of the table.
        how: ``"Ctrl-C"`` or ``"SIGTERM"``.
    """

    def __init__(self, answers: list[dict[str, Any]], total: int, how: str) -> None:
        super().__init__(f"interrupted ({how}) after {len(answers)} of {total} missions")
        self.answers, self.total, self.how = answers, total, how


def _echo(raw: Any) -> str:
    """A cell for an error message: printable, at most :data:`ECHO_CHARS` characters."""
    t = "".join(c if c.isprintable() else "?" for c in str(raw))
    return repr(t if len(t) <= ECHO_CHARS else t[:ECHO_CHARS] + "...")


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
        raise PlannerError(f"optimal must be true or false, got {_echo(raw)}")
    if isinstance(raw, bool) or type(raw).__name__ == "bool_":  # True is not 1 m/s
        raise PlannerError(f"{col} must be a number, got a boolean ({raw})")
    try:
        return float(raw)
    except (TypeError, ValueError):
        raise PlannerError(f"{col} must be a number, got {_echo(raw)}") from None


class _Context:
    """Caches of one worker: resolved platforms, routes and wind files by name."""

    def __init__(self, base_dir: pathlib.Path, calibration: CalibrationLike, model: str,
                 restrict: bool = True) -> None:  # fmt: skip
        self.base = base_dir
        self.calibration = calibration
        self.model = model
        self.restrict = restrict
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
        from sim.vehicle.spec import is_platform_name

        def make() -> ResolvedPlatform:
            if is_platform_name(name):
                return resolve_platform(name, self.calibration, drag)
            return resolve_platform(self.path(name, "platform file"), self.calibration, drag)

        return self._cached(self.platforms, (name, drag), make)

    def path(self, p: str, what: str) -> pathlib.Path:
        """``p`` relative to the table's folder; within it when paths are restricted."""
        q = pathlib.Path(p)
        if not self.restrict:
            return q if q.is_absolute() else self.base / q
        try:
            return resolve_within(q, self.base)
        except InputFileError:
            raise PlannerError(
                f"{what} {_echo(p)} lies outside the missions file's folder; a batch reads "
                "files only from that folder and below (--any-path lifts this)"
            ) from None

    def route(self, p: str) -> Route:
        return self._cached(self.routes, p,
                            lambda: load_route(self.path(p, "route file"), p))  # fmt: skip

    def wind(self, p: str) -> WindProfile:
        return self._cached(self.winds, p,
                            lambda: load_wind_file(self.path(p, "wind file"), p))  # fmt: skip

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
                "parameter_source": None, "payload_drag_source": None, "evidence": None,
                "evidence_detail": None}  # fmt: skip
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
        evidence=out.evidence,
        evidence_detail=out.evidence_detail,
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


def _answer_all(reqs: list[Request], model: str) -> list[Estimate | PlannerError]:
    """The answers of checked requests: one array call; if that fails on an input no check
    caught, each request alone, so that only its own row gets the error."""
    if model == QUASI_STEADY:
        from sim.planner import qs_flight

        def many(rs: list[Request]) -> list[Estimate | PlannerError]:
            return qs_flight.estimates(rs)
    else:
        from sim.planner import closed_loop

        def many(rs: list[Request]) -> list[Estimate | PlannerError]:
            return closed_loop.answer_many(rs, 1)

    try:
        return many(reqs)
    except (ValueError, ArithmeticError):
        pass
    out: list[Estimate | PlannerError] = []
    for r in reqs:
        try:
            out.extend(many([r]))
        except (ValueError, ArithmeticError) as exc:
            out.append(PlannerError(one_line(exc)))
    return out


#: Rows of a chunk from which its worker runs the physics compiled from the start
#: (:func:`sim.physics.jit.expect_work`): numba's start-up (~1 s) against ~0.1 ms per mission.
BULK_COMPILED_ROWS = 500


def _run_chunk(args: tuple[list[tuple[int, dict[str, Any]]], str, Any, str, bool]) -> list[dict]:
    """Answers of one chunk of ``(row number, row)`` (runs in a worker process)."""
    from sim.physics import jit

    rows, base, calibration, model, restrict = args
    if len(rows) >= BULK_COMPILED_ROWS:
        jit.expect_work()  # thousands of missions: the compiled kernels pay for their start-up
    ctx = _Context(pathlib.Path(base), calibration, model, restrict)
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
        except (ValueError, ArithmeticError) as exc:  # PlannerError, or a check's ValueError
            outs.append(exc if isinstance(exc, PlannerError) else PlannerError(one_line(exc)))
        parsed.append(m)
    if reqs:
        for i, a in zip(where, _answer_all(reqs, model), strict=True):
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
    restrict_paths: bool = True,
) -> list[dict[str, Any]]:
    """Answer every mission (one answer dict per mission, in order; see module docstring).

    Args:
        missions: a ``pandas.DataFrame`` or a sequence of mappings (column -> value).
        base_dir: folder that relative ``route``, ``wind_file`` and platform-file paths
            start from (default: the working directory).
        restrict_paths: those files must lie in ``base_dir`` or below (default).
        calibration: as in :func:`sim.planner.estimate`, for every row.
        model: ``"quasi_steady"`` (default) or ``"closed_loop"``.
        workers: processes (default: all CPUs).
        progress: ``progress(rows_done, rows_total)`` after each chunk.

    Raises:
        PlannerError: a bad table (unknown columns, no platform or mission column), a bad
            model or worker count; a bad ROW is answered in its own row instead.
        Interrupted: Ctrl-C (KeyboardInterrupt) or :class:`Terminated`; it carries the rows
            answered so far.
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

    tasks = [(c, base, calibration, model, bool(restrict_paths)) for c in chunks]
    finished: dict[int, list[dict[str, Any]]] = {}
    try:
        answers = map_processes(_run_chunk, tasks, n_workers, step if progress else None,
                                on_result=finished.__setitem__)  # fmt: skip
    except KeyboardInterrupt as exc:
        how = "SIGTERM" if isinstance(exc, Terminated) else "Ctrl-C"
        done = [a for k in sorted(finished) for a in finished[k]]
        raise Interrupted(done, len(numbered), how) from None
    return [a for part in answers for a in part]


def _kind(path: pathlib.Path, what: str) -> str:
    ext = path.suffix.lower()
    if ext in (".csv", ".parquet", ".pq"):
        return "parquet" if ext != ".csv" else "csv"
    raise PlannerError(f"{what} {rel_path(path)} must be .csv or .parquet, not {ext or 'none'}")


def read_missions(path: str | os.PathLike[str]) -> Any:
    """The missions table of a CSV (every cell as text) or Parquet file, columns checked.

    No character starts a comment: every line of a CSV is data (blank lines are skipped).

    Raises:
        PlannerError: missing, unreadable or not a regular file, wrong format, no rows,
            bad columns.
    """
    import pandas as pd

    p = pathlib.Path(path)
    kind = _kind(p, "missions file")
    try:
        check_regular_file(p, "missions file", rel_path(p), MAX_MISSIONS_BYTES)
    except InputFileError as exc:
        raise PlannerError(one_line(exc)) from None
    try:
        if kind == "csv":
            # no comment character: '#' is data here (an id 'm#1', a note in a cell)
            df = pd.read_csv(p, dtype=str, keep_default_na=False, skip_blank_lines=True)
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


def _same_file(a: pathlib.Path, b: pathlib.Path) -> bool:
    if a.resolve() == b.resolve():
        return True
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def partial_path(output: str | os.PathLike[str]) -> pathlib.Path:
    """Where an interrupted batch keeps its answered rows: ``<stem>.partial<suffix>``."""
    p = pathlib.Path(output)
    return p.with_name(f"{p.stem}.partial{p.suffix}")


def check_output(path: str | os.PathLike[str],
                 missions: str | os.PathLike[str] | None = None) -> pathlib.Path:  # fmt: skip
    """The answers' path, checked before any work is done: a known format, not a folder, not
    the missions file itself (nor its partial file); stale temporary files of an earlier
    writer that was killed are removed (:func:`sim.io.clean_stale_temps`)."""
    from sim.io import clean_stale_temps

    p = pathlib.Path(path)
    _kind(p, "output file")
    if p.is_dir():
        raise PlannerError(f"output file {rel_path(p)} is a directory; give a file name")
    if missions is not None:
        m = pathlib.Path(missions)
        for q in (p, partial_path(p)):
            if _same_file(q, m):
                raise PlannerError(
                    f"output file {rel_path(q)} is the missions file itself; answering would "
                    "overwrite the missions: give another -o"
                )
    clean_stale_temps(p)
    clean_stale_temps(partial_path(p))
    return p


def escape_formula(v: Any) -> Any:
    """A text cell a spreadsheet would read as a formula, prefixed with ``'`` (OWASP).

    Only text is escaped (a number such as -3.5 stays a number); the Parquet output keeps the
    text as it is (it is not opened by spreadsheets as CSV is).
    """
    if isinstance(v, str) and v.startswith(FORMULA_TRIGGERS):
        return "'" + v
    return v


def write_answers(answers: Sequence[Mapping[str, Any]], path: str | os.PathLike[str]) -> None:
    """Write the answers atomically as CSV (round-trip precision) or Parquet.

    In the CSV, text cells starting with a formula character are escaped
    (:func:`escape_formula`).
    """
    import pandas as pd

    from sim.io import atomic_path, write_csv_atomic

    p = check_output(path)
    cols = [c for c in (ID_COLUMN, *ANSWER_COLUMNS) if any(c in a for a in answers)]
    df = pd.DataFrame(list(answers), columns=cols)
    if _kind(p, "output file") == "csv":
        for c in cols:
            if df[c].dtype == object or pd.api.types.is_string_dtype(df[c]):
                df[c] = df[c].map(escape_formula)
        write_csv_atomic(df, p)
    else:
        with atomic_path(p) as tmp:
            df.to_parquet(tmp, index=False)
