"""Data section: the real flights (Rodrigues et al. 2021) — provenance, composition, energy.

Every number in the text and tables is computed here from ``data/processed/flight_summary.csv``,
``data/raw/MANIFEST.json`` and ``results/data/empirical_floor.json``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.reporting.formatting import (
    Column,
    fixed,
    integer,
    join_words,
    mean_sd,
    num,
    pct,
    plural,
    qty,
)
from sim.reporting.inputs import ReportInputError
from sim.reporting.provenance import dataset_manifest
from sim.reporting.registry import BuildContext, Section, figure_inputs

SECONDS_PER_MINUTE = 60.0
KIND_ORDER = ("route", "hover", "ground")
KIND_LABEL = {"route": "Route", "hover": "Hover", "ground": "Ground"}
SUMMARY_COLUMNS = (
    "flight",
    "route",
    "kind",
    "speed_ms",
    "payload_g",
    "altitude_m",
    "duration_s",
    "energy_wh",
    "mean_power_w",
    "cruise_distance_m",
    "qc_flags",
)

#: Figures of results/data/ shown in this section: (input name, file stem under results/data/),
#: in the order they appear. Their captions are built in :func:`build` from the input numbers.
FIGURES: tuple[tuple[str, str], ...] = (
    ("energy_vs_speed", "flight_energy_vs_speed"),
    ("example_flights", "example_flights"),
    ("route_map", "route_map"),
)
KEY_WORDS = {
    "route": "route",
    "speed_ms": "programmed speed",
    "payload_g": "payload",
    "altitude_m": "programmed altitude",
}
FLOOR_KEYS = ("definition", "primary", "secondary")
FLOOR_STATS = ("group_by", "mape_pct", "median_ape_pct", "max_ape_pct", "n_used", "n_groups_used")


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    results = config["paths"]["results"]
    out = {
        "summary": f"{config['paths']['processed']}/flight_summary.csv",
        "manifest": f"{config['paths']['raw']}/MANIFEST.json",
        "floor": f"{results}/data/empirical_floor.json",
    }
    for name, stem in FIGURES:
        out.update(figure_inputs(name, f"{results}/data/figures/{stem}"))
    return out


def _values(series: pd.Series, decimals: int = 0) -> str:
    """Sorted distinct finite values of a column, formatted, comma-separated."""
    vals = sorted(v for v in pd.to_numeric(series, errors="coerce").unique() if np.isfinite(v))
    return ", ".join(num(v, decimals) for v in vals) if vals else "–"


def _qc_counts(summary: pd.DataFrame) -> list[dict[str, Any]]:
    flags = summary["qc_flags"].fillna("").astype(str)
    counts: dict[str, int] = {}
    for cell in flags:
        for flag in filter(None, (f.strip() for f in cell.split(";"))):
            counts[flag] = counts.get(flag, 0) + 1
    return [
        {"flag": k, "flights": v} for k, v in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    ]


def _floor_row(name: str, stats: Mapping[str, Any], source: str) -> dict[str, Any]:
    for key in FLOOR_STATS:
        if key not in stats:
            raise ReportInputError(f"{source}: floor variant {name!r} lacks key {key!r}")
    return {
        "variant": name,
        "group_by": ", ".join(stats["group_by"]),
        "n_used": stats["n_used"],
        "n_groups": stats["n_groups_used"],
        "mape": stats["mape_pct"],
        "median": stats["median_ape_pct"],
        "max": stats["max_ape_pct"],
    }


def _describe_keys(keys: list[str]) -> str:
    """Grouping keys in words: ``["speed_ms", "payload_g"] -> "programmed speed and payload"``."""
    return join_words(KEY_WORDS.get(k, k) for k in keys)


def _none_to_nan(value: Any) -> Any:
    return float("nan") if value is None else value


def _energy_groups(ctx: BuildContext, summary: pd.DataFrame) -> dict[str, Any]:
    """Energy per flight of the main route by payload, speed and altitude (table + extremes)."""
    route = summary[summary["kind"] == "route"]
    if route.empty:
        raise ReportInputError(f"{ctx.path('summary')}: no route flights")
    route_counts = route["route"].astype(str).value_counts()
    main_route = str(route_counts.index[0])
    main_all = route[route["route"].astype(str) == main_route]
    varies = main_all["altitude_varies"].astype(str).str.lower().isin(("true", "1"))
    main = main_all[~varies]
    n_varies = int(varies.sum())
    altitudes = sorted(float(a) for a in main["altitude_m"].dropna().unique())
    cells = []  # (payload, speed, altitude) cells
    rows = []
    for (payload, speed), g in main.groupby(["payload_g", "speed_ms"], sort=True):
        row: dict[str, Any] = {"payload_g": payload, "speed_ms": speed, "n": len(g)}
        for alt in altitudes:
            e = g.loc[g["altitude_m"] == alt, "energy_wh"]
            sd = e.std(ddof=1) if len(e) > 1 else float("nan")
            row[f"e_{alt:g}"] = (e.mean() if len(e) else float("nan"), sd)
            row[f"n_{alt:g}"] = len(e)
            if len(e):
                cells.append(
                    {
                        "payload_g": payload,
                        "speed_ms": speed,
                        "alt": alt,
                        "mean": e.mean(),
                        "n": len(e),
                    }
                )
        rows.append(row)
    alt_columns = []
    for alt in altitudes:
        group = f"Programmed altitude {num(alt, 0)} m"
        alt_columns += [
            Column(f"e_{alt:g}", "Energy", "Wh", mean_sd(1), group=group),
            Column(f"n_{alt:g}", "n", fmt=integer, group=group),
        ]
    excluded = (
        f" The {plural(n_varies, 'flight')} whose programmed altitude changes during cruise "
        "are left out."
        if n_varies
        else ""
    )
    groups_table = ctx.table(
        "tab:energy-groups",
        f"Energy per flight on route {main_route} (Eq. 1 over the whole log, including the time "
        "on the ground before take-off and after touch-down), mean ± sample standard deviation "
        f"over the n repeated flights, by payload, programmed cruise speed and altitude.{excluded}",
        [
            Column("payload_g", "Payload", "g", fixed(0)),
            Column("speed_ms", "Speed", "m/s", fixed(0)),
            *alt_columns,
        ],
        rows,
        notes="A single flight has no standard deviation; – : no flight.",
    )
    lo = min(cells, key=lambda r: r["mean"])
    hi = max(cells, key=lambda r: r["mean"])
    other_routes = [(r, int(n)) for r, n in route_counts.items() if r != main_route]

    return {
        "route": route,
        "route_counts": route_counts,
        "main_route": main_route,
        "main": main,
        "n_varies": n_varies,
        "altitudes": altitudes,
        "cells": cells,
        "groups_table": groups_table,
        "lo": lo,
        "hi": hi,
        "other_routes": other_routes,
    }


def _floor_tables(ctx: BuildContext, floor: dict[str, Any]) -> dict[str, Any]:
    """The empirical floor: all groupings, and the primary one per payload."""
    src = str(ctx.path("floor"))
    primary, secondary = floor["primary"], floor["secondary"]
    floor_rows = [_floor_row("primary", primary, src), _floor_row("secondary", secondary, src)]
    for name, stats in (floor.get("variants") or {}).items():
        floor_rows.append(_floor_row(name.replace("_", " "), stats, src))
    floor_table = ctx.table(
        "tab:floor",
        "Empirical floor: mean absolute percentage error (MAPE) of predicting each route "
        "flight's energy by the mean energy of the other flights of its group, for several "
        "groupings.",
        [
            Column("variant", "Variant", numeric=False),
            Column("group_by", "Grouped by", numeric=False, css_class="code"),
            Column("n_used", "Flights", fmt=integer),
            Column("n_groups", "Groups", fmt=integer),
            Column("mape", "MAPE", "%", fixed(1)),
            Column("median", "Median APE", "%", fixed(1)),
            Column("max", "Max APE", "%", fixed(1)),
        ],
        floor_rows,
        css_class="small",
        notes="APE: absolute percentage error of one flight. Groups with a single flight cannot "
        "be predicted and are left out; the primary and secondary groupings also leave out the "
        "flights whose log misses the take-off or the landing.",
    )
    per_payload = []
    for payload, stats in sorted(
        (primary.get("per_payload_g") or {}).items(), key=lambda kv: float(kv[0])
    ):
        per_payload.append(
            {
                "payload_g": float(payload),
                "n_used": stats.get("n_used", 0),
                "n_groups": stats.get("n_groups_used", 0),
                "mape": _none_to_nan(stats.get("mape_pct")),
                "median": _none_to_nan(stats.get("median_ape_pct")),
                "max": _none_to_nan(stats.get("max_ape_pct")),
            }
        )
    floor_payload_table = None
    if per_payload:
        floor_payload_table = ctx.table(
            "tab:floor-payload",
            f"Empirical floor of the primary grouping (by {_describe_keys(primary['group_by'])}) "
            "for each payload.",
            [
                Column("payload_g", "Payload", "g", fixed(0)),
                Column("n_used", "Flights", fmt=integer),
                Column("n_groups", "Groups", fmt=integer),
                Column("mape", "MAPE", "%", fixed(1)),
                Column("median", "Median APE", "%", fixed(1)),
                Column("max", "Max APE", "%", fixed(1)),
            ],
            per_payload,
            notes="– : no group with two or more flights at this payload.",
        )

    return {
        "primary": primary,
        "secondary": secondary,
        "floor_table": floor_table,
        "floor_payload_table": floor_payload_table,
    }


def _qc_table(ctx: BuildContext, summary: pd.DataFrame) -> dict[str, Any]:
    """Counts of the quality-control flags."""
    qc = _qc_counts(summary)
    qc_table = None
    if qc:
        qc_table = ctx.table(
            "tab:qc-flags",
            "Quality-control flags raised (a flight can carry several; flagged flights are kept "
            "and the flags travel with them in flight_summary.csv).",
            [
                Column("flag", "Flag", numeric=False, css_class="code"),
                Column("flights", "Flights", fmt=integer),
            ],
            qc,
        )
    n_flagged = int((summary["qc_flags"] != "").sum())

    return {"qc_table": qc_table, "n_flagged": n_flagged}


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables, figures and sentences of the Data section."""
    summary = ctx.csv("summary", SUMMARY_COLUMNS)
    summary["qc_flags"] = summary["qc_flags"].fillna("").astype(str)
    unknown = sorted(set(summary["kind"].astype(str)) - set(KIND_ORDER))
    if unknown:
        raise ReportInputError(f"{ctx.path('summary')}: unknown flight kind(s) {unknown}")
    manifest = dataset_manifest(ctx.path("manifest"))
    floor = ctx.json("floor", FLOOR_KEYS)
    n_flights = len(summary)
    n_manifest = manifest["extra"].get("n_flights")

    kinds = []
    for kind in KIND_ORDER:
        sub = summary[summary["kind"] == kind]
        if sub.empty:
            continue
        kinds.append(
            {
                "kind": KIND_LABEL[kind],
                "n": len(sub),
                "payloads": _values(sub["payload_g"]),
                "speeds": _values(sub["speed_ms"]) if kind == "route" else "–",
                "routes": ", ".join(sorted(sub["route"].astype(str).unique())),
                "duration_min": sub["duration_s"].median() / SECONDS_PER_MINUTE,
                "energy_wh": sub["energy_wh"].median(),
                "flagged": int((sub["qc_flags"] != "").sum()),
            }
        )
    kind_counts = {k: int((summary["kind"] == k).sum()) for k in KIND_ORDER}
    kinds_table = ctx.table(
        "tab:flight-kinds",
        "Flights of the dataset by kind. Duration and energy (Eq. 1 over the whole log) are "
        "medians per flight; the last column counts flights with at least one quality-control "
        "flag.",
        [
            Column("kind", "Kind", numeric=False),
            Column("n", "Flights", fmt=integer),
            Column("routes", "Routes", numeric=False),
            Column("payloads", "Payloads", "g", numeric=False),
            Column("speeds", "Programmed speeds", "m/s", numeric=False),
            Column("duration_min", "Duration", "min", fixed(1)),
            Column("energy_wh", "Energy", "Wh", fixed(1)),
            Column("flagged", "QC-flagged", fmt=integer),
        ],
        kinds,
    )

    g = _energy_groups(ctx, summary)
    route = g["route"]
    route_counts = g["route_counts"]
    main_route = g["main_route"]
    main = g["main"]
    n_varies = g["n_varies"]
    altitudes = g["altitudes"]
    cells = g["cells"]
    groups_table = g["groups_table"]
    lo = g["lo"]
    hi = g["hi"]
    other_routes = g["other_routes"]
    f = _floor_tables(ctx, floor)
    primary = f["primary"]
    secondary = f["secondary"]
    floor_table = f["floor_table"]
    floor_payload_table = f["floor_payload_table"]
    q = _qc_table(ctx, summary)
    qc_table = q["qc_table"]
    n_flagged = q["n_flagged"]

    n_main = len(main)
    examples = list(ctx.config["data"]["example_flights"])
    # created in the order they appear in the template (figure numbers follow creation order)
    figs = {
        "route_map": ctx.figure(
            "fig:route-map",
            "route_map",
            f"GPS ground tracks of the airborne samples of the {integer(len(route))} route "
            f"flights ({join_words(f'{r}: {n}' for r, n in route_counts.items())}), in metres "
            "east and north of the take-off point.",
        ),
        "energy_vs_speed": ctx.figure(
            "fig:energy-speed",
            "energy_vs_speed",
            f"Energy per flight (Eq. 1) against programmed cruise speed on route {main_route}, "
            f"one panel per programmed altitude ({join_words(num(a, 0) for a in altitudes)} m), "
            f"by payload: mean ± one standard deviation over the {integer(n_main)} flights of "
            f"{ctx.ref('tab:energy-groups')}, with the number of flights printed at each point.",
        ),
        "example_flights": ctx.figure(
            "fig:example-flights",
            "example_flights",
            f"Telemetry of {plural(len(examples), 'example flight')} (flights "
            f"{join_words(str(x) for x in examples)}): height above the take-off point, ground "
            "speed and electrical power V·I against time, shaded by the flight phase found by "
            "the segmentation (Methods).",
        ),
    }

    parts = [plural(kind_counts[k], f"{k} flight") for k in KIND_ORDER if kind_counts[k]]
    ctx.summarise(
        f"The dataset holds {integer(n_flights)} flights ({join_words(parts)}); on route "
        f"{main_route} the mean energy per flight of a payload–speed–altitude group ranges from "
        f"{qty(lo['mean'], 'Wh')} ({num(lo['payload_g'], 0)} g at {num(lo['speed_ms'], 0)} m/s "
        f"and {num(lo['alt'], 0)} m) to {qty(hi['mean'], 'Wh')} ({num(hi['payload_g'], 0)} g at "
        f"{num(hi['speed_ms'], 0)} m/s and {num(hi['alt'], 0)} m)."
    )
    ctx.summarise(
        "Predicting each route flight by the mean of its repeat flights (same "
        f"{_describe_keys(primary['group_by'])}) leaves a mean absolute percentage error of "
        f"{pct(primary['mape_pct'])}, and {pct(secondary['mape_pct'])} when flights are grouped "
        f"by {_describe_keys(secondary['group_by'])} only: the empirical floor against which model "
        "errors on these flights can be judged."
    )
    return {
        "manifest": manifest,
        "n_flights": n_flights,
        "n_manifest": n_manifest,
        "kind_counts": kind_counts,
        "kinds_table": kinds_table,
        "groups_table": groups_table,
        "qc_table": qc_table,
        "n_flagged": n_flagged,
        "lo": lo,
        "hi": hi,
        "n_cells": len(cells),
        "altitudes": altitudes,
        "n_varies": n_varies,
        "describe_keys": _describe_keys,
        "n_route": len(route),
        "main_route": main_route,
        "n_main": n_main,
        "other_routes": other_routes,
        "floor": floor,
        "primary": primary,
        "secondary": secondary,
        "floor_table": floor_table,
        "floor_payload_table": floor_payload_table,
        "figs": figs,
    }


SECTION = Section(
    key="data",
    title="Data",
    order=10,
    template="sections/data.html.j2",
    build=build,
    inputs=_inputs,
)
