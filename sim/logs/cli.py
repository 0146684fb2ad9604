"""``uav-energy calibrate``: your own vehicle's energy model from its flight logs.

Registered on the main command by :func:`register` (one line in :mod:`sim.cli`); only typer is
imported at start-up, the calibration (numpy, pandas, pymavlink, pyulog) inside the command.
Bad input gives one ``error: ...`` line and exit status 2 and nothing is written; a log that
cannot be used is refused with its reason and the others are processed.
"""

from __future__ import annotations

import re
import tempfile
import time
from pathlib import Path
from typing import Annotated

import typer

__all__ = ["calibrate", "register"]

EXIT_BAD_INPUT = 2
_NAME = re.compile(r"^[a-z0-9_]+$")


def _fail(msg: str) -> None:
    typer.echo(f"error: {' '.join(str(msg).split())}", err=True)
    raise typer.Exit(code=EXIT_BAD_INPUT)


def calibrate(
    logs: Annotated[
        list[Path],
        typer.Argument(
            help="Flight logs: ArduPilot .BIN/.log, PX4 .ulg, MAVLink .tlog (one flight each)."
        ),
    ],
    output: Annotated[
        Path,
        typer.Option(
            "--output",
            "-o",
            help=(
                "Calibrated platform file to write (.yaml; its stem, [a-z0-9_]+, becomes the "
                "platform name). Use it with --platform-file in every planner command."
            ),
        ),
    ],
    mass_kg: Annotated[
        float,
        typer.Option(
            "--mass-kg",
            help=(
                "Mass of the vehicle as flown, without payload, battery included (kg). Given, "
                "never fitted."
            ),
        ),
    ],
    platform: Annotated[
        str | None,
        typer.Option(
            "--platform",
            help=(
                "Base platform name (uav-energy platforms): rotors, motors, battery and the priors."
            ),
        ),
    ] = None,
    platform_file: Annotated[
        Path | None,
        typer.Option(
            "--platform-file",
            help=("Base platform YAML (schema: sim/vehicle/platforms/platform.schema.json)."),
        ),
    ] = None,
    payloads: Annotated[
        Path | None,
        typer.Option(
            "--payloads",
            help=("CSV with columns log, payload_kg: one row per log (default: no payload)."),
        ),
    ] = None,
    report: Annotated[
        Path | None, typer.Option("--report", help=("Write an HTML report (plots embedded)."))
    ] = None,
    temperature_c: Annotated[
        float,
        typer.Option(
            "--temperature-c", help=("Air temperature at the site (C); the logs have none.")
        ),
    ] = 15.0,
    humidity_pct: Annotated[
        float, typer.Option("--humidity-pct", help=("Relative humidity (%)."))
    ] = 50.0,
    physics: Annotated[
        str,
        typer.Option(
            "--physics",
            help=(
                "Speed-shape physics variant: advance_ratio (Experiment 1's primary), wake or none."
            ),
        ),
    ] = "advance_ratio",
    attribution: Annotated[
        str, typer.Option("--attribution", help=("Who made the logs, printed on the report."))
    ] = "",
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Only the summary.")] = False,
) -> None:
    """Calibrate a multirotor from its flight logs and write a platform file the planner uses.

    Cleans each log (named rules, reported), segments it into phases, fits Experiment 1's
    bounded calibration to what the logs can identify (the rest stays at the base file's
    priors, and the output says why), validates it by grouped k-fold by flight, and writes the
    platform file with the fitted values, their sources and the envelope the logs covered.
    """
    t0 = time.perf_counter()
    if (platform is None) == (platform_file is None):
        _fail("give exactly one of --platform NAME or --platform-file FILE")
    if output.suffix.lower() not in (".yaml", ".yml"):
        _fail(f"--output {output}: must be a .yaml file")
    if not _NAME.match(output.stem):
        _fail(
            f"--output {output}: the file's stem becomes the platform name and must be "
            "[a-z0-9_]+ (e.g. my_vehicle.yaml)"
        )
    if report is not None and report.suffix.lower() not in (".html", ".htm"):
        _fail(f"--report {report}: must be an .html file")
    if not logs:
        _fail("no logs given")
    from sim.experiments.exp1.calibration import PHYSICS_VARIANTS

    if physics not in PHYSICS_VARIANTS:
        _fail(f"--physics must be one of {', '.join(sorted(PHYSICS_VARIANTS))}")
    from sim.io import write_atomic
    from sim.logs.calibrate import (
        Options,
        calibrate_logs,
        fitted_parameters,
        hover_fm,
        read_payloads,
    )
    from sim.logs.calibrate import platform_file as make_file
    from sim.logs.schema import LogError
    from sim.vehicle.spec import PlatformError, load_platform, platform_mapping

    try:
        base_ref: str | Path = platform if platform is not None else Path(platform_file)
        spec = load_platform(base_ref)
        raw = platform_mapping(base_ref)
        pay = read_payloads(payloads, logs) if payloads is not None else None
        opts = Options(
            physics=physics, temperature_c=temperature_c, relative_humidity_pct=humidity_pct
        )

        def progress(name: str) -> None:
            if not quiet:
                typer.echo(f"reading {name} ...", err=True)

        run = calibrate_logs(logs, spec, mass_kg, pay, opts, progress)
        mapping = make_file(run, output.stem, raw)
        import yaml

        text = (
            "# Written by uav-energy calibrate; every number is {value, source}.\n"
            + yaml.safe_dump(mapping, sort_keys=False, allow_unicode=True, width=100)
        )
        with tempfile.TemporaryDirectory() as tmp:  # validate before anything is written
            check = Path(tmp) / output.name
            check.write_text(text, encoding="utf-8")
            load_platform(check)
        html = None
        if report is not None:
            from sim.logs.report import render_report

            cmd = [
                "uav-energy",
                "calibrate",
                *(str(x) for x in logs),
                *(
                    ["--platform", platform]
                    if platform
                    else ["--platform-file", str(platform_file)]
                ),
                "--mass-kg",
                f"{mass_kg:g}",
                "-o",
                str(output),
                "--report",
                str(report),
                "--temperature-c",
                f"{temperature_c:g}",
            ]
            html = render_report(run, str(output), cmd, attribution)
    except (LogError, PlatformError, ValueError, OSError) as exc:
        _fail(str(exc))
    write_atomic(output, lambda p: p.write_text(text, encoding="utf-8"))
    if html is not None:
        write_atomic(report, lambda p: p.write_text(html, encoding="utf-8"))
    _print_summary(
        run, fitted_parameters(run), hover_fm(run), output, report, time.perf_counter() - t0, quiet
    )


def _print_summary(run, params, fm, output, report, wall, quiet) -> None:
    echo = typer.echo
    echo(f"logs: {len(run.flights)} used, {len(run.refused)} refused")
    for name, why in run.refused:
        echo(f"  refused {name}: {why}")
    echo("cleaning (rules that changed something):")
    for f in run.flights:
        acted = [n for n in f.notes if n.n and n.rule != "sample_rates"]
        if not acted and quiet:
            continue
        echo(
            f"  {f.log.name}: "
            + ("; ".join(f"{n.rule}: {n.action}" for n in acted) if acted else "nothing to clean")
        )
    if run.heldout:
        echo(f"held-out airborne energy per flight (grouped {len(run.fold_fits)}-fold by flight):")
        echo(
            f"  {'log':<16}{'airborne s':>11}{'real Wh':>9}{'model Wh':>10}{'error %':>9}"
            f"{'baseline %':>12}"
        )
        for r in run.heldout:
            echo(
                f"  {r.log:<16}{r.airborne_s:>11.0f}{r.real_wh:>9.1f}{r.model_wh:>10.1f}"
                f"{r.error_pct:>+9.2f}{r.baseline_error_pct:>+12.2f}"
            )
        echo(
            f"  mean absolute error {run.mape_pct:.2f} % (baseline, the training flights' "
            f"mean power x airborne time: {run.baseline_mape_pct:.2f} %)"
        )
    else:
        echo("held-out: one flight only, no held-out validation")
    echo("identified:")
    for r in params.itertuples():
        if r.status.startswith("fitted"):
            extra = f" (hover figure of merit {fm:.3f})" if r.parameter == "rotor_factor" else ""
            echo(
                f"  {r.parameter} = {r.value:.4g} +- {r.se:.2g} (SE){extra}"
                + (" AT ITS BOUND" if "bound" in r.status else "")
            )
    echo("not identifiable from these logs (kept at the base file's priors):")
    for r in params.itertuples():
        if not r.status.startswith("fitted"):
            echo(f"  {r.parameter}: {r.reason}")
    echo(f"wrote {output}" + (f" and {report}" if report else "") + f" in {wall:.1f} s")


def register(app: typer.Typer) -> None:
    """Add ``calibrate`` to the ``uav-energy`` command."""
    app.command("calibrate")(calibrate)
