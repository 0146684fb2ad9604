"""``uav-energy``: mission energy, optimal speed, endurance, range and bulk missions.

A thin layer on :mod:`sim.planner`: every subcommand parses options, calls one planner
function and prints a readable table (default) or JSON (``--json``).  Bad input ends with a
one-line ``error: ...`` on stderr and exit status 2 (no traceback, nothing written).  Progress
goes to stderr (tqdm) for work longer than ``PROGRESS_DELAY_S`` when stderr is a terminal, and
is switched off by ``--quiet``.

Answers come from the quasi-steady mission model by default (milliseconds); ``--closed-loop``
flies MuJoCo instead; every output names the model.  Only typer and the planner's constants
are imported at start-up (numpy, numba, MuJoCo, pandas and matplotlib load inside the commands
that need them), so ``--help`` and argument errors are immediate.

Wind convention (meteorological): ``--wind-from-deg`` is the direction the wind blows FROM,
in degrees clockwise from north (0 = a north wind, which pushes the vehicle south).
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Annotated, Any

import typer

try:  # typer >= 0.26 vendors click as typer._click; older typer raises click's own exceptions
    from typer._click.exceptions import ClickException, NoArgsIsHelpError
except ImportError:  # pragma: no cover
    from click.exceptions import ClickException, NoArgsIsHelpError

from sim import planner
from sim.logs.cli import register as _register_calibrate
from sim.planner.base import (
    CLOSED_LOOP,
    DEFAULT_ALTITUDE_M,
    DEFAULT_CALIBRATION_TEMPLATE,
    DEFAULT_INTERVAL_TOLERANCE,
    DEFAULT_RESERVE_FRACTION,
    QUASI_STEADY,
    PlannerError,
)

#: Exit status for bad input (like click's usage errors).
EXIT_BAD_INPUT = 2
#: Exit status of ``estimate`` when the mission is not feasible with the reserve (the result is
#: still printed), so scripts can branch on it.
EXIT_INFEASIBLE = 1
#: Refresh period (s) of the elapsed-time indicator of a single long simulation.
SPINNER_PERIOD_S = 0.25
#: Progress indicators appear only for work that lasts longer than this (s).
PROGRESS_DELAY_S = 1.0
#: Picture formats of ``--plot`` (by the file's extension).
PLOT_FORMATS = (".png", ".svg", ".pdf")

app = typer.Typer(
    name="uav-energy",
    help=(
        "Energy of multirotor delivery missions: energy of a mission, energy-optimal cruise "
        "speed, hover endurance and range to a battery reserve, thousands of missions from a "
        "table. Answers come from the quasi-steady mission model (the closed loop's physics on "
        "the closed loop's set-points, milliseconds); --closed-loop flies the mission in MuJoCo. "
        "Wind direction is meteorological: the direction the wind blows FROM, degrees "
        "clockwise from north."
    ),
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)

# ----- shared options ----------------------------------------------------------------------------
PlatformArg = Annotated[
    str | None,
    typer.Argument(help="Platform name (see `uav-energy platforms`); or use --platform-file."),
]
PlatformFile = Annotated[
    Path | None,
    typer.Option(
        "--platform-file",
        help="Platform YAML file (schema: sim/vehicle/platforms/platform.schema.json).",
    ),
]
Calibration = Annotated[
    Path | None,
    typer.Option(
        "--calibration",
        help=(
            "Calibrated-parameters YAML applied on top of the platform (default: "
            f"{DEFAULT_CALIBRATION_TEMPLATE} if it exists)."
        ),
    ),
]
NoCalibration = Annotated[
    bool, typer.Option("--no-calibration", help="Use the platform's spec values only.")
]
Payload = Annotated[float, typer.Option("--payload-kg", help="Payload mass (kg).")]
PayloadDrag = Annotated[
    float | None,
    typer.Option(
        "--payload-drag-area-m2",
        help=(
            "Drag area of the parcel (m^2), added to the body's while a payload is carried "
            "(default: the calibration's package_drag_area_m2 if the calibration file has one, "
            "else 0: the platform files have none)."
        ),
    ),
]
Speed = Annotated[float, typer.Option("--speed-ms", help="Cruise ground speed (m/s).")]
Altitude = Annotated[
    float, typer.Option("--altitude-m", help="Cruise height above the take-off ground (m).")
]
Heading = Annotated[
    float,
    typer.Option("--heading-deg", help="Compass heading of a straight mission (deg from north)."),
]
Distance = Annotated[
    float | None, typer.Option("--distance-m", help="Straight-line mission distance (m).")
]
RouteFile = Annotated[
    Path | None,
    typer.Option("--route", help="Route file: GeoJSON LineString or CSV lat,lon[,alt]."),
]
WindSpeed = Annotated[float, typer.Option("--wind-speed-ms", help="Mean wind speed (m/s).")]
WindFrom = Annotated[
    float,
    typer.Option(
        "--wind-from-deg",
        help="Direction the wind blows FROM, degrees clockwise from north (meteorological).",
    ),
]
WindFile = Annotated[
    Path | None,
    typer.Option(
        "--wind-file",
        help=(
            "Wind along the flight instead of one constant wind: CSV with a header and columns "
            "wind_speed_ms, wind_from_deg (FROM, deg clockwise from north) and optionally "
            "time_s (after take-off) and height_m (above the take-off ground); interpolated "
            "linearly in height, then in time, the nearest value beyond the table. Each piece "
            "of the flight (climb, each leg's acceleration, cruise and deceleration, descent) "
            "meets the wind at its middle. Quasi-steady model only."
        ),
    ),
]
Temperature = Annotated[
    float | None,
    typer.Option(
        "--temperature-c",
        help="Air temperature at the site (deg C); default: the standard atmosphere's.",
    ),
]
Humidity = Annotated[
    float | None,
    typer.Option(
        "--humidity-pct", help="Relative humidity (%); default: the standard atmosphere's."
    ),
]
Turbulence = Annotated[
    float,
    typer.Option(
        "--turbulence-sigma-ms",
        help="Dryden turbulence intensity (m/s); 0 = none. Closed loop only.",
    ),
]
Seed = Annotated[int, typer.Option("--seed", help="Turbulence seed (deterministic).")]
Reserve = Annotated[
    float,
    typer.Option("--reserve", help="Battery reserve at landing, fraction of charge (0.2 = 20 %)."),
]
ClosedLoop = Annotated[
    bool,
    typer.Option(
        "--closed-loop",
        help="Fly the mission closed loop in MuJoCo (seconds) instead of the quasi-steady model.",
    ),
]
PlotFile = Annotated[
    Path | None,
    typer.Option("--plot", help="Also draw the answer as a picture (.png, .svg or .pdf)."),
]
AsJson = Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]
Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bars or notes.")]


def _fail(msg: str) -> None:
    typer.echo(f"error: {' '.join(str(msg).split())}", err=True)
    raise typer.Exit(code=EXIT_BAD_INPUT)


@contextlib.contextmanager
def _errors() -> Iterator[None]:
    """Turn planner/platform/validation errors into one line on stderr + exit status 2."""
    try:
        yield
    except (PlannerError, ValueError, OSError) as exc:
        _fail(str(exc))


@contextlib.contextmanager
def _spinner(desc: str, quiet: bool) -> Iterator[None]:
    """Elapsed-time indicator on stderr for one computation that has no progress hook.

    Shown only once the work has lasted ``PROGRESS_DELAY_S``; nothing for quick runs.
    """
    if quiet:
        yield
        return
    stop = threading.Event()
    bars: list[Any] = []

    def tick() -> None:
        if stop.wait(PROGRESS_DELAY_S):
            return
        from tqdm import tqdm

        bar = tqdm(desc=desc, total=None, file=sys.stderr, leave=False,
                   bar_format="{desc}: {elapsed} elapsed", disable=None)  # fmt: skip
        bars.append(bar)
        while not stop.wait(SPINNER_PERIOD_S):
            bar.refresh()

    th = threading.Thread(target=tick, daemon=True)
    th.start()
    try:
        yield
    finally:
        stop.set()
        th.join()
        for bar in bars:
            bar.close()


def _bar(desc: str, unit: str, quiet: bool) -> Any:
    """A tqdm bar on stderr (None with --quiet; tqdm hides it when stderr is no terminal)."""
    if quiet:
        return None
    from tqdm import tqdm

    # disable=None: off when stderr is not a terminal (logs, pipes)
    return tqdm(desc=desc, unit=unit, file=sys.stderr, leave=False, delay=PROGRESS_DELAY_S,
                disable=None)  # fmt: skip


def _progress(bar: Any) -> Callable[[int, int], None]:
    """The ``progress(done, total)`` callback that moves ``bar`` (a no-op without a bar)."""

    def progress(done: int, total: int) -> None:
        if bar is not None:
            bar.total = total
            bar.n = done
            bar.refresh()

    return progress


def _platform(name: str | None, file: Path | None) -> str | Path:
    if name and file:
        _fail("give either a platform name or --platform-file, not both")
    if not name and not file:
        from sim.vehicle.spec import available_platforms

        _fail("no platform given; known platforms: " + ", ".join(available_platforms()))
    if file is not None:
        if not file.is_file():
            _fail(f"platform file {str(file)!r} does not exist")
        return file  # a Path: always read as a file, never looked up as a name
    assert name is not None
    return name


def _calibration(path: Path | None, off: bool) -> Path | bool | None:
    if path is not None and off:
        _fail("give either --calibration or --no-calibration, not both")
    return False if off else path


def _model(closed_loop: bool) -> str:
    return CLOSED_LOOP if closed_loop else QUASI_STEADY


def _env(wind_speed: float, wind_from: float, wind_file: Path | None, temp: float | None,
         rh: float | None, turb: float) -> Any:  # fmt: skip
    if wind_file is not None and (wind_speed != 0.0 or wind_from != 0.0):
        _fail("give either --wind-file or --wind-speed-ms/--wind-from-deg, not both")
    return planner.weather(
        wind_speed_ms=wind_speed,
        wind_from_deg=wind_from,
        temperature_c=temp,
        relative_humidity_pct=rh,
        turbulence_sigma_ms=turb,
    )


def _plot_path(path: Path | None) -> Path | None:
    if path is not None and path.suffix.lower() not in PLOT_FORMATS:
        _fail(f"--plot must end in {', '.join(PLOT_FORMATS)}, got {str(path)!r}")
    return path


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "n/a"
        return f"{v:.4g}" if abs(v) < 1e4 else f"{v:.0f}"
    return str(v)


def _table(rows: Sequence[tuple[str, Any]]) -> str:
    w = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{w}}  {_fmt(v)}" for k, v in rows)


def _answer_rows(r: Any) -> list[tuple[str, Any]]:
    """The rows every answer ends with: the model, the parcel drag flown, the evidence class."""
    from sim.planner.evidence import text

    return [("model", r.model), ("payload drag area (m2)", r.payload_drag_area_m2),
            ("evidence", text(r.evidence, r.evidence_detail))]  # fmt: skip


def _note(r: Any) -> str:
    return f"{r.parameter_source}; payload drag area: {r.payload_drag_source}"


def _emit(obj: dict[str, Any], rows: Sequence[tuple[str, Any]], as_json: bool,
          note: str | None, quiet: bool) -> None:  # fmt: skip
    if as_json:
        typer.echo(json.dumps(obj, indent=2, sort_keys=True, allow_nan=False))
        return
    typer.echo(_table(rows))
    if note and not quiet:
        typer.echo(f"parameters: {note}")


def _mission_source(distance: float | None, route: Path | None) -> tuple[float | None, Any]:
    if (distance is None) == (route is None):
        _fail("give exactly one of --distance-m or --route")
    if route is not None:
        return None, planner.load_route(route)
    return distance, None


# ----- commands ---------------------------------------------------------------------------


@app.command()
def estimate(
    platform: PlatformArg = None,
    platform_file: PlatformFile = None,
    payload_kg: Payload = 0.0,
    distance_m: Distance = None,
    route: RouteFile = None,
    speed_ms: Speed = 10.0,
    altitude_m: Altitude = DEFAULT_ALTITUDE_M,
    heading_deg: Heading = 0.0,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    wind_file: WindFile = None,
    temperature_c: Temperature = None,
    humidity_pct: Humidity = None,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = DEFAULT_RESERVE_FRACTION,
    payload_drag_area_m2: PayloadDrag = None,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    closed_loop: ClosedLoop = False,
    plot: PlotFile = None,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Energy, flight time, landing state of charge, peak current and feasibility of a mission.

    Exit status 0 if feasible with the reserve, 1 if not (the result is still printed), 2 on
    bad input. --plot draws power, state of charge and voltage over the flight, phases shaded.
    """
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        plot = _plot_path(plot)
        env = _env(wind_speed_ms, wind_from_deg, wind_file, temperature_c, humidity_pct,
                   turbulence_sigma_ms)  # fmt: skip
        dist, rt = _mission_source(distance_m, route)
        with _spinner("simulating", quiet):
            e = planner.estimate(
                plat, payload_kg, distance_m=dist, route=rt, speed_ms=speed_ms,
                altitude_m=altitude_m, heading_deg=heading_deg, environment=env,
                wind=wind_file, seed=seed, reserve_fraction=reserve, calibration=cal,
                payload_drag_area_m2=payload_drag_area_m2, model=_model(closed_loop),
            )  # fmt: skip
        if plot is not None:
            planner.plot_mission(e, plot)
    rows = [
        ("platform", e.platform),
        ("payload (kg)", e.payload_kg),
        ("distance (m)", e.distance_m),
        ("cruise speed (m/s)", e.speed_ms),
        ("altitude (m)", e.altitude_m),
        ("energy (Wh)", e.energy_wh),
        ("flight time (s)", e.flight_time_s),
        ("SoC at landing (%)", 100.0 * e.soc_landing),
        ("peak current (A)", e.peak_current_a),
        ("battery energy (Wh)", e.battery_energy_wh),
        ("reserve (%)", 100.0 * e.reserve_fraction),
        ("feasible", e.feasible),
    ]
    if not e.feasible:
        rows.append(("why not", e.reason))
    rows += _answer_rows(e)
    _emit({"command": "estimate", **e.to_dict()}, rows, as_json, _note(e), quiet)
    if not e.feasible:
        raise typer.Exit(code=EXIT_INFEASIBLE)


def _parse_grid(text: str) -> list[float]:
    t = text.strip()
    try:
        if ":" in t:
            parts = [float(x) for x in t.split(":")]
            if len(parts) != 3 or parts[2] <= 0 or parts[1] < parts[0]:
                raise ValueError
            lo, hi, step = parts
            n = math.floor((hi - lo) / step + 1e-9)
            return [lo + i * step for i in range(n + 1)]
        return [float(x) for x in t.split(",") if x.strip()]
    except ValueError:
        _fail(f"--speeds must be START:STOP:STEP (e.g. 2:16:1) or a comma list, got {text!r}")
    return []


@app.command("optimal-speed")
def optimal_speed(
    platform: PlatformArg = None,
    platform_file: PlatformFile = None,
    payload_kg: Payload = 0.0,
    distance_m: Distance = None,
    route: RouteFile = None,
    speed_ms: Annotated[
        float, typer.Option("--speed-ms", help="Your cruise speed, compared with the optimum.")
    ] = 10.0,
    speeds: Annotated[
        str | None,
        typer.Option(
            "--speeds",
            help=(
                "Speed range START:STOP:STEP or comma list (m/s): the quasi-steady model scans "
                "it densely, the closed loop flies these speeds. Default: every 1 m/s from 2 "
                "m/s to the vehicle's maximum level airspeed (see `uav-energy platforms`)."
            ),
        ),
    ] = None,
    tolerance: Annotated[
        float, typer.Option("--tolerance", help="Interval: speeds within this of the minimum.")
    ] = DEFAULT_INTERVAL_TOLERANCE,
    workers: Annotated[
        int | None,
        typer.Option(
            "--workers", help="Parallel processes of the closed loop (default: all CPUs)."
        ),
    ] = None,
    altitude_m: Altitude = DEFAULT_ALTITUDE_M,
    heading_deg: Heading = 0.0,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    wind_file: WindFile = None,
    temperature_c: Temperature = None,
    humidity_pct: Humidity = None,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = DEFAULT_RESERVE_FRACTION,
    payload_drag_area_m2: PayloadDrag = None,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    closed_loop: ClosedLoop = False,
    plot: PlotFile = None,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Energy-optimal cruise speed and the speeds within the tolerance of it.

    Quasi-steady model: a dense scan plus a bounded minimisation of the model's energy.
    Closed loop: the cubic-spline optimum over the flown grid. --plot draws energy against
    speed with the optimum, the interval and the infeasible speeds.
    """
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        plot = _plot_path(plot)
        env = _env(wind_speed_ms, wind_from_deg, wind_file, temperature_c, humidity_pct,
                   turbulence_sigma_ms)  # fmt: skip
        dist, rt = _mission_source(distance_m, route)
        grid = _parse_grid(speeds) if speeds is not None else None
        if workers is not None and workers < 1:
            _fail(f"--workers must be >= 1, got {workers}")
        bar = _bar("speeds", "flight", quiet)
        progress = _progress(bar)

        try:
            o = planner.optimal_speed(
                plat, payload_kg, distance_m=dist, route=rt, speed_ms=speed_ms, speeds_ms=grid,
                altitude_m=altitude_m, heading_deg=heading_deg, environment=env,
                wind=wind_file, seed=seed, reserve_fraction=reserve, tolerance=tolerance,
                workers=workers, calibration=cal, payload_drag_area_m2=payload_drag_area_m2,
                model=_model(closed_loop), progress=progress,
            )  # fmt: skip
        finally:
            if bar is not None:
                bar.close()
        if plot is not None:
            planner.plot_speed_curve(o, plot)
    lo, hi = o.interval_ms
    ok = [(v, e) for v, e in zip(o.speeds_ms, o.energies_wh, strict=True) if math.isfinite(e)]
    rows: list[tuple[str, Any]] = [
        ("platform", o.platform),
        ("payload (kg)", o.payload_kg),
        ("distance (m)", o.distance_m),
        ("optimal speed (m/s)", o.v_opt_ms),
        ("energy at optimum (Wh)", o.e_min_wh),
        (f"interval within {100 * o.tolerance:g} % (m/s)", f"{lo:.2f} - {hi:.2f}"),
        ("optimum inside the range", o.interior),
        ("speeds searched up to (m/s)", f"{o.scan_limit_ms:.2f} ({o.scan_limit})"),
        ("your speed (m/s)", o.user_speed_ms),
        ("energy at your speed (Wh)", o.user_energy_wh),
        ("penalty at your speed (%)", 100.0 * o.user_penalty),
        ("feasible at optimum", o.estimate_at_opt.feasible),
        ("speeds completing (m/s)", f"{ok[0][0]:g} - {ok[-1][0]:g} ({len(ok)} of "
                                    f"{len(o.speeds_ms)})" if ok else "none"),
        ("method", o.method),
    ]  # fmt: skip
    if len(o.speeds_ms) <= 20:
        pairs = zip(o.speeds_ms, o.energies_wh, strict=True)
        rows.append(("energies (m/s : Wh)", ", ".join(f"{v:g}:{_fmt(e)}" for v, e in pairs)))
    if o.failed:
        first = next(iter(o.failed.items()))
        rows.append(("failed speeds", f"{len(o.failed)} ({', '.join(o.failed)} m/s); "
                                      f"e.g. {first[0]} m/s: {first[1]}"))  # fmt: skip
    if not o.interior:
        hint = ("widen --speeds" if o.scan_limit == "the speed grid given"
                else "the vehicle cannot fly faster with this payload")  # fmt: skip
        rows.append(("warning", f"the minimum is at the edge of the feasible range: {hint}"))
    rows += _answer_rows(o)
    _emit({"command": "optimal-speed", **o.to_dict()}, rows, as_json, _note(o), quiet)


@app.command()
def endurance(
    platform: PlatformArg = None,
    platform_file: PlatformFile = None,
    payload_kg: Payload = 0.0,
    altitude_m: Annotated[float, typer.Option("--altitude-m", help="Hover height (m).")] = 10.0,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    wind_file: WindFile = None,
    temperature_c: Temperature = None,
    humidity_pct: Humidity = None,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = DEFAULT_RESERVE_FRACTION,
    payload_drag_area_m2: PayloadDrag = None,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    closed_loop: ClosedLoop = False,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Hover endurance until the battery reaches the reserve."""
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        env = _env(wind_speed_ms, wind_from_deg, wind_file, temperature_c, humidity_pct,
                   turbulence_sigma_ms)  # fmt: skip
        with _spinner("hovering to depletion", quiet):
            r = planner.endurance(
                plat, payload_kg, altitude_m=altitude_m, environment=env, wind=wind_file,
                seed=seed, reserve_fraction=reserve, calibration=cal,
                payload_drag_area_m2=payload_drag_area_m2, model=_model(closed_loop),
            )  # fmt: skip
    rows = [
        ("platform", r.platform),
        ("payload (kg)", r.payload_kg),
        ("reserve (%)", 100.0 * r.reserve_fraction),
        ("endurance to reserve (min)", r.endurance_s / 60.0),
        ("endurance to cut-off (min)", r.to_cutoff_s / 60.0),
        ("energy to reserve (Wh)", r.energy_to_reserve_wh),
        ("mean hover power (W)", r.mean_power_w),
        ("reserve reached before cut-off", r.reserve_reached),
        *_answer_rows(r),
    ]
    _emit({"command": "endurance", **r.to_dict()}, rows, as_json, _note(r), quiet)


@app.command("range")
def range_(
    platform: PlatformArg = None,
    platform_file: PlatformFile = None,
    payload_kg: Payload = 0.0,
    speed_ms: Speed = 10.0,
    heading_deg: Heading = 0.0,
    altitude_m: Altitude = DEFAULT_ALTITUDE_M,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    wind_file: WindFile = None,
    temperature_c: Temperature = None,
    humidity_pct: Humidity = None,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = DEFAULT_RESERVE_FRACTION,
    payload_drag_area_m2: PayloadDrag = None,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    closed_loop: ClosedLoop = False,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Maximum straight-line range at a cruise speed until the battery reaches the reserve."""
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        env = _env(wind_speed_ms, wind_from_deg, wind_file, temperature_c, humidity_pct,
                   turbulence_sigma_ms)  # fmt: skip
        with _spinner("flying to depletion", quiet):
            r = planner.max_range(
                plat, payload_kg, speed_ms=speed_ms, heading_deg=heading_deg,
                altitude_m=altitude_m, environment=env, wind=wind_file, seed=seed,
                reserve_fraction=reserve, calibration=cal,
                payload_drag_area_m2=payload_drag_area_m2, model=_model(closed_loop),
            )  # fmt: skip
    rows = [
        ("platform", r.platform),
        ("payload (kg)", r.payload_kg),
        ("cruise speed (m/s)", r.speed_ms),
        ("heading (deg)", r.heading_deg),
        ("reserve (%)", 100.0 * r.reserve_fraction),
        ("range to reserve (km)", r.range_m / 1000.0),
        ("range to cut-off (km)", r.to_cutoff_m / 1000.0),
        ("flight time to reserve (min)", r.flight_time_s / 60.0),
        ("energy to reserve (Wh)", r.energy_to_reserve_wh),
        ("reserve reached before cut-off", r.reserve_reached),
        *_answer_rows(r),
    ]
    _emit({"command": "range", **r.to_dict()}, rows, as_json, _note(r), quiet)


@app.command()
def batch(
    missions: Annotated[
        Path,
        typer.Argument(
            help=(
                "Missions table (.csv or .parquet), one mission per row; columns named like "
                "the options: platform, payload_kg, distance_m or route, speed_ms or optimal, "
                "altitude_m, heading_deg, wind_speed_ms, wind_from_deg, wind_file, "
                "temperature_c, humidity_pct, reserve, payload_drag_area_m2, and an optional "
                "id copied to the answers. Absent columns and empty cells take the defaults; "
                "route and wind_file paths (and a platform given as a file) are relative to "
                "the table's folder and must lie in it or below (see --any-path)."
            ),
        ),
    ],
    output: Annotated[
        Path, typer.Option("--output", "-o", help="Answers table (.csv or .parquet).")
    ],
    workers: Annotated[
        int | None, typer.Option("--workers", help="Parallel processes (default: all CPUs).")
    ] = None,
    partial: Annotated[
        bool,
        typer.Option(
            "--partial",
            help=(
                "If interrupted (Ctrl-C, SIGTERM), write the rows answered so far to --output "
                "itself (default: to <output>.partial.<ext>, leaving --output untouched)."
            ),
        ),
    ] = False,
    any_path: Annotated[
        bool,
        typer.Option(
            "--any-path",
            help=(
                "Let route, wind_file and platform cells name files outside the missions "
                "file's folder (default: refused, so that a table cannot read other files)."
            ),
        ),
    ] = False,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    closed_loop: ClosedLoop = False,
    quiet: Quiet = False,
) -> None:
    """Answer a table of missions: one row per mission with energy, time, SoC at landing,
    feasibility and the reason. A bad row gets its error in its own row; the others still run.
    Ctrl-C or SIGTERM stops at once and keeps the rows answered (exit 130 / 143).
    """
    t0 = time.perf_counter()
    with _errors():
        cal = _calibration(calibration, no_calibration)
        if workers is not None and workers < 1:
            _fail(f"--workers must be >= 1, got {workers}")
        from sim.planner import bulk

        bulk.check_output(output, missions)
        table = bulk.read_missions(missions)
        bar = _bar("missions", "mission", quiet)
        progress = _progress(bar)

        try:
            with _sigterm_stops():
                answers = bulk.estimate_many(
                    table, base_dir=missions.parent, calibration=cal,
                    model=_model(closed_loop), workers=workers, progress=progress,
                    restrict_paths=not any_path,
                )  # fmt: skip
        except bulk.Interrupted as stop:
            if bar is not None:
                bar.close()
            _keep_partial(bulk, stop, output, partial)
        finally:
            if bar is not None:
                bar.close()
        bulk.write_answers(answers, output)
    wall = time.perf_counter() - t0
    n = len(answers)
    bad = sum(1 for a in answers if a["error"])
    ok = sum(1 for a in answers if a["feasible"])
    if not quiet:
        typer.echo(
            f"{n} missions -> {output}: {ok} feasible, {n - ok - bad} not feasible, {bad} with "
            f"bad input; {wall:.1f} s ({60.0 * n / wall:,.0f} missions/min)"
        )


@contextlib.contextmanager
def _sigterm_stops() -> Iterator[None]:
    """SIGTERM raises :class:`sim.planner.bulk.Terminated` (a KeyboardInterrupt) meanwhile."""
    import signal

    from sim.planner.bulk import Terminated

    def stop(_sig: int, _frame: Any) -> None:
        raise Terminated()

    try:
        old = signal.signal(signal.SIGTERM, stop)
    except ValueError:  # not the main thread: no handler can be set
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


#: Exit status of an interrupted batch: 128 + the signal's number, as a shell reports it.
EXIT_INTERRUPTED = {"Ctrl-C": 130, "SIGTERM": 143}


def _keep_partial(bulk: Any, stop: Any, output: Path, partial: bool) -> None:
    """Write the rows an interrupted batch answered, say where, exit 130 (143 for SIGTERM)."""
    n, total = len(stop.answers), stop.total
    head = f"interrupted ({stop.how}) after {n} of {total} missions"
    if n == 0:
        msg = f"{head}: no row was answered; nothing written"
    else:
        target = output if partial else bulk.partial_path(output)
        bulk.write_answers(stop.answers, target)
        msg = f"{head}: the {n} answered rows are in {target} (the others are missing"
        msg += "; --output holds a partial table)" if partial else f"; {output} not written)"
    typer.echo(f"uav-energy batch: {msg}", err=True)
    raise typer.Exit(code=EXIT_INTERRUPTED[stop.how])


@app.command()
def platforms(as_json: AsJson = False, quiet: Quiet = False) -> None:
    """List the platforms with key parameters (add one: a YAML in sim/vehicle/platforms)."""
    with _errors():
        infos = planner.list_platforms()
    if as_json:
        typer.echo(json.dumps({"command": "platforms", "platforms": [i.to_dict() for i in infos]},
                              indent=2, sort_keys=True))  # fmt: skip
        return
    head = ["name", "rotors", "mass kg", "max payload kg", "battery Wh", "CdA m2",
            "disc m2", "max airspeed m/s"]  # fmt: skip
    body = [
        [i.name, str(i.n_rotors), f"{i.mass_kg:.3f}", f"{i.max_payload_kg:.2f}",
         f"{i.battery_energy_wh:.1f}", f"{i.drag_area_m2:.4f}", f"{i.disc_area_m2:.3f}",
         f"{i.max_airspeed_ms:.1f}"]
        for i in infos
    ]  # fmt: skip
    widths = [max(len(r[c]) for r in [head, *body]) for c in range(len(head))]
    for r in [head, *body]:
        typer.echo("  ".join(x.ljust(w) for x, w in zip(r, widths, strict=True)).rstrip())
    if not quiet:
        typer.echo("")
        for i in infos:
            typer.echo(f"{i.name}: {i.description}")
            for key in ("mass_kg", "max_thrust_per_rotor_n", "drag_coefficient",
                        "battery.capacity_ah"):  # fmt: skip
                if key in i.sources:
                    typer.echo(f"  {key}: {i.sources[key]}")


_register_calibrate(app)  # uav-energy calibrate (sim/logs/cli.py)


def main(argv: list[str] | None = None) -> None:
    """Console-script entry point: usage errors become one line on stderr, exit status 2."""
    try:
        rc = app(args=argv, standalone_mode=False, prog_name="uav-energy")
    except NoArgsIsHelpError as exc:
        exc.show()  # prints the help text
        sys.exit(exc.exit_code)
    except ClickException as exc:
        hint = ""
        ctx = getattr(exc, "ctx", None)
        if ctx is not None:
            hint = f" (see '{ctx.command_path} --help')"
        _print_err(f"error: {' '.join(exc.format_message().split())}{hint}")
        sys.exit(EXIT_BAD_INPUT)
    except typer.Abort:
        _print_err("error: aborted")
        sys.exit(1)
    sys.exit(rc if isinstance(rc, int) else 0)


def _print_err(msg: str) -> None:
    print(msg, file=sys.stderr)
