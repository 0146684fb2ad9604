"""``uav-energy``: mission energy, optimal speed, endurance and range from the command line.

A thin layer on :mod:`sim.planner`: every subcommand parses options, calls one planner
function and prints a readable table (default) or JSON (``--json``).  Bad input ends with a
one-line ``error: ...`` on stderr and exit status 2 (no traceback).  Progress goes to stderr
(tqdm) for work longer than ``PROGRESS_DELAY_S`` when stderr is a terminal, and is
switched off by ``--quiet``.

Wind convention (meteorological): ``--wind-from-deg`` is the direction the wind blows FROM,
in degrees clockwise from north (0 = a north wind, which pushes the vehicle south).
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
import threading
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Annotated, Any

import typer

try:  # typer >= 0.26 vendors click as typer._click; older typer raises click's own exceptions
    from typer._click.exceptions import ClickException, NoArgsIsHelpError
except ImportError:  # pragma: no cover
    from click.exceptions import ClickException, NoArgsIsHelpError
from tqdm import tqdm

from sim import planner
from sim.physics.atmosphere import Environment
from sim.vehicle.spec import available_platforms

#: Exit status for bad input (like click's usage errors).
EXIT_BAD_INPUT = 2
#: Exit status of ``estimate`` when the mission is not feasible with the reserve (the result is
#: still printed), so scripts can branch on it.
EXIT_INFEASIBLE = 1
#: Refresh period (s) of the elapsed-time indicator of a single long simulation.
SPINNER_PERIOD_S = 0.25
#: Progress indicators appear only for work that lasts longer than this (s).
PROGRESS_DELAY_S = 1.0

app = typer.Typer(
    name="uav-energy",
    help=(
        "Energy of multirotor delivery missions from closed-loop simulation: energy of a "
        "mission, energy-optimal cruise speed, hover endurance and range to a battery reserve. "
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
            f"{planner.DEFAULT_CALIBRATION_TEMPLATE} if it exists)."
        ),
    ),
]
NoCalibration = Annotated[
    bool, typer.Option("--no-calibration", help="Use the platform's spec values only.")
]
Payload = Annotated[float, typer.Option("--payload-kg", help="Payload mass (kg).")]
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
Temperature = Annotated[
    float, typer.Option("--temperature-c", help="Air temperature at the site (deg C).")
]
Humidity = Annotated[float, typer.Option("--humidity-pct", help="Relative humidity (%).")]
Turbulence = Annotated[
    float,
    typer.Option("--turbulence-sigma-ms", help="Dryden turbulence intensity (m/s); 0 = none."),
]
Seed = Annotated[int, typer.Option("--seed", help="Turbulence seed (deterministic).")]
Reserve = Annotated[
    float,
    typer.Option("--reserve", help="Battery reserve at landing, fraction of charge (0.2 = 20 %)."),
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
    except (planner.PlannerError, ValueError, OSError) as exc:
        _fail(str(exc))


@contextlib.contextmanager
def _spinner(desc: str, quiet: bool) -> Iterator[None]:
    """Elapsed-time indicator on stderr for one simulation that has no progress hook.

    Shown only once the work has lasted ``PROGRESS_DELAY_S``; nothing for quick runs.
    """
    if quiet:
        yield
        return
    stop = threading.Event()
    bars: list[tqdm] = []

    def tick() -> None:
        if stop.wait(PROGRESS_DELAY_S):
            return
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


def _platform(name: str | None, file: Path | None) -> str | Path:
    if name and file:
        _fail("give either a platform name or --platform-file, not both")
    if not name and not file:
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


def _env(wind_speed: float, wind_from: float, temp: float, rh: float, turb: float) -> Environment:
    return planner.weather(
        wind_speed_ms=wind_speed,
        wind_from_deg=wind_from,
        temperature_c=temp,
        relative_humidity_pct=rh,
        turbulence_sigma_ms=turb,
    )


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
    altitude_m: Altitude = planner.DEFAULT_ALTITUDE_M,
    heading_deg: Heading = 0.0,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    temperature_c: Temperature = Environment.temperature_c,
    humidity_pct: Humidity = Environment.relative_humidity_pct,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = planner.DEFAULT_RESERVE_FRACTION,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Energy, flight time, landing state of charge, peak current and feasibility of a mission.

    Exit status 0 if feasible with the reserve, 1 if not (the result is still printed), 2 on
    bad input.
    """
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        env = _env(wind_speed_ms, wind_from_deg, temperature_c, humidity_pct, turbulence_sigma_ms)
        dist, rt = _mission_source(distance_m, route)
        with _spinner("simulating", quiet):
            e = planner.estimate(
                plat, payload_kg, distance_m=dist, route=rt, speed_ms=speed_ms,
                altitude_m=altitude_m, heading_deg=heading_deg, environment=env, seed=seed,
                reserve_fraction=reserve, calibration=cal,
            )  # fmt: skip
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
    _emit({"command": "estimate", **e.to_dict()}, rows, as_json, e.parameter_source, quiet)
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
        str,
        typer.Option("--speeds", help="Speed grid START:STOP:STEP or comma list (m/s)."),
    ] = "2:16:1",
    tolerance: Annotated[
        float, typer.Option("--tolerance", help="Interval: speeds within this of the minimum.")
    ] = planner.DEFAULT_INTERVAL_TOLERANCE,
    workers: Annotated[
        int | None, typer.Option("--workers", help="Parallel processes (default: all CPUs).")
    ] = None,
    altitude_m: Altitude = planner.DEFAULT_ALTITUDE_M,
    heading_deg: Heading = 0.0,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    temperature_c: Temperature = Environment.temperature_c,
    humidity_pct: Humidity = Environment.relative_humidity_pct,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = planner.DEFAULT_RESERVE_FRACTION,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Energy-optimal cruise speed (cubic-spline optimum over a speed grid) and its interval."""
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        env = _env(wind_speed_ms, wind_from_deg, temperature_c, humidity_pct, turbulence_sigma_ms)
        dist, rt = _mission_source(distance_m, route)
        grid = _parse_grid(speeds)
        if workers is not None and workers < 1:
            _fail(f"--workers must be >= 1, got {workers}")
        bar = (
            None
            if quiet
            else tqdm(
                desc="speeds",
                unit="sim",
                file=sys.stderr,
                leave=False,
                delay=PROGRESS_DELAY_S,
                disable=None,  # tqdm: None = off when stderr is not a terminal (logs, pipes)
            )
        )

        def progress(done: int, total: int) -> None:
            if bar is not None:
                bar.total = total
                bar.n = done
                bar.refresh()

        try:
            o = planner.optimal_speed(
                plat, payload_kg, distance_m=dist, route=rt, speed_ms=speed_ms, speeds_ms=grid,
                altitude_m=altitude_m, heading_deg=heading_deg, environment=env, seed=seed,
                reserve_fraction=reserve, tolerance=tolerance, workers=workers,
                calibration=cal, progress=progress,
            )  # fmt: skip
        finally:
            if bar is not None:
                bar.close()
    lo, hi = o.interval_ms
    rows: list[tuple[str, Any]] = [
        ("platform", o.platform),
        ("payload (kg)", o.payload_kg),
        ("distance (m)", o.distance_m),
        ("optimal speed (m/s)", o.v_opt_ms),
        ("energy at optimum (Wh)", o.e_min_wh),
        (f"interval within {100 * o.tolerance:g} % (m/s)", f"{lo:.2f} - {hi:.2f}"),
        ("optimum inside the grid", o.interior),
        ("your speed (m/s)", o.user_speed_ms),
        ("energy at your speed (Wh)", o.user_energy_wh),
        ("penalty at your speed (%)", 100.0 * o.user_penalty),
        ("feasible at optimum", o.estimate_at_opt.feasible),
        ("grid (m/s : Wh)", ", ".join(f"{v:g}:{_fmt(e)}" for v, e in zip(o.speeds_ms,
                                                                         o.energies_wh,
                                                                         strict=True))),
    ]  # fmt: skip
    if o.failed:
        rows.append(("failed speeds", "; ".join(f"{k} m/s: {v}" for k, v in o.failed.items())))
    if not o.interior:
        rows.append(("warning", "the minimum is at the edge of the feasible grid: widen --speeds"))
    _emit({"command": "optimal-speed", **o.to_dict()}, rows, as_json, o.parameter_source, quiet)


@app.command()
def endurance(
    platform: PlatformArg = None,
    platform_file: PlatformFile = None,
    payload_kg: Payload = 0.0,
    altitude_m: Annotated[float, typer.Option("--altitude-m", help="Hover height (m).")] = 10.0,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    temperature_c: Temperature = Environment.temperature_c,
    humidity_pct: Humidity = Environment.relative_humidity_pct,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = planner.DEFAULT_RESERVE_FRACTION,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Hover endurance until the battery reaches the reserve."""
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        env = _env(wind_speed_ms, wind_from_deg, temperature_c, humidity_pct, turbulence_sigma_ms)
        with _spinner("hovering to depletion", quiet):
            r = planner.endurance(
                plat, payload_kg, altitude_m=altitude_m, environment=env, seed=seed,
                reserve_fraction=reserve, calibration=cal,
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
    ]
    _emit({"command": "endurance", **r.to_dict()}, rows, as_json, r.parameter_source, quiet)


@app.command("range")
def range_(
    platform: PlatformArg = None,
    platform_file: PlatformFile = None,
    payload_kg: Payload = 0.0,
    speed_ms: Speed = 10.0,
    heading_deg: Heading = 0.0,
    altitude_m: Altitude = planner.DEFAULT_ALTITUDE_M,
    wind_speed_ms: WindSpeed = 0.0,
    wind_from_deg: WindFrom = 0.0,
    temperature_c: Temperature = Environment.temperature_c,
    humidity_pct: Humidity = Environment.relative_humidity_pct,
    turbulence_sigma_ms: Turbulence = 0.0,
    seed: Seed = 0,
    reserve: Reserve = planner.DEFAULT_RESERVE_FRACTION,
    calibration: Calibration = None,
    no_calibration: NoCalibration = False,
    as_json: AsJson = False,
    quiet: Quiet = False,
) -> None:
    """Maximum straight-line range at a cruise speed until the battery reaches the reserve."""
    with _errors():
        plat = _platform(platform, platform_file)
        cal = _calibration(calibration, no_calibration)
        env = _env(wind_speed_ms, wind_from_deg, temperature_c, humidity_pct, turbulence_sigma_ms)
        with _spinner("flying to depletion", quiet):
            r = planner.max_range(
                plat, payload_kg, speed_ms=speed_ms, heading_deg=heading_deg,
                altitude_m=altitude_m, environment=env, seed=seed, reserve_fraction=reserve,
                calibration=cal,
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
    ]
    _emit({"command": "range", **r.to_dict()}, rows, as_json, r.parameter_source, quiet)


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
