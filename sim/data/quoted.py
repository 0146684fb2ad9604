"""The numbers of the data layer the report quotes (rule ``data_quoted``): the flights by kind,
the eligible route flights, the QC flags and the empirical floor."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd

from sim.quoting import QuoteSet

__all__ = ["data_quotes"]


def data_quotes(
    summary: pd.DataFrame,
    floor: Mapping[str, Any],
    exclude_flags: Sequence[str],
    wind: Mapping[str, Any] | None = None,
) -> QuoteSet:
    """Quoted numbers of the data set (``data.*``)."""
    qs = QuoteSet("data/processed/flight_summary.csv")
    qs.add("data.n.flights", len(summary), "", 0, "flights in the data set", evidence="data")
    for kind in ("route", "hover", "ground"):
        qs.add(f"data.n.{kind}", int((summary["kind"] == kind).sum()), "", 0,
               f"{kind} flights", evidence="data")  # fmt: skip
    route = summary[summary["kind"] == "route"]
    flags = route["qc_flags"].fillna("").astype(str).str.split(";")
    bad = flags.apply(lambda fl: any(f in exclude_flags for f in fl))
    qs.add("data.n.eligible", int((~bad).sum()), "", 0,
           "route flights whose log holds the whole mission (eligible)", evidence="data")
    qs.add("data.n.excluded", int(bad.sum()), "", 0,
           "route flights whose log misses part of the mission", evidence="data")
    for pl in (0, 250, 500, 750):
        qs.add(f"data.n.route_{pl}g", int((route["payload_g"] == pl).sum()), "", 0,
               f"route flights at {pl} g", evidence="data")  # fmt: skip
    pays = sorted(int(p) for p in pd.to_numeric(route["payload_g"], errors="coerce").dropna().unique()
                  if (route["payload_g"] == p).sum() > 1)  # fmt: skip
    words = [f"{p}" for p in pays]
    text = ", ".join(words[:-1]) + f" and {words[-1]}" if len(words) > 1 else "".join(words)
    qs.add_text("data.payloads", f"{text}\u00a0g", "payloads flown more than once")
    speeds = pd.to_numeric(route["speed_ms"], errors="coerce")
    qs.add("data.speed.min", speeds.min(), "m/s", 0, "lowest programmed speed", evidence="data")
    qs.add("data.speed.max", speeds.max(), "m/s", 0, "highest programmed speed", evidence="data")
    src = "results/data/empirical_floor.json"
    prim = floor.get("primary", {})
    qs.add("data.floor.loo.all", prim.get("mape_pct", math.nan), "%", 2,
           "condition-mean floor, leave-one-out, all repeat-group flights", evidence="data",
           source=src)  # fmt: skip
    qs.add("data.floor.n", prim.get("n_used", math.nan), "", 0,
           "flights in the floor's repeat groups", evidence="data", source=src)  # fmt: skip
    qs.add("data.floor.groups", prim.get("n_groups_used", math.nan), "", 0,
           "repeat groups (conditions flown more than once)", evidence="data", source=src)
    if wind:
        conf = wind.get("configured", {})
        qs.add("data.wind.spread_ms", conf.get("median_spread_ms", math.nan), "m/s", 2,
               "median spread of the per-leg ambient wind (configured convention)",
               evidence="data", source="results/data/wind_convention.json")  # fmt: skip
    return qs


_KINDS = ("route", "hover", "ground")


def _values(series: pd.Series) -> str:
    vals = sorted(v for v in pd.to_numeric(series, errors="coerce").unique() if v == v)
    return ", ".join(f"{v:g}" for v in vals) if vals else ""


def flight_kinds(summary: pd.DataFrame) -> pd.DataFrame:
    """One row per flight kind: count, routes, payloads, programmed speeds, median duration and
    energy, flights with a QC flag (``results/data/flight_kinds.csv``)."""
    rows = []
    flags = summary["qc_flags"].fillna("").astype(str)
    for kind in _KINDS:
        sub = summary[summary["kind"] == kind]
        if sub.empty:
            continue
        rows.append({
            "kind": kind,
            "flights": len(sub),
            "routes": ", ".join(sorted(sub["route"].astype(str).unique())),
            "payloads_g": _values(sub["payload_g"]),
            "speeds_ms": _values(sub["speed_ms"]) if kind == "route" else "",
            "median_duration_min": float(sub["duration_s"].median()) / 60.0,
            "median_energy_wh": float(sub["energy_wh"].median()),
            "qc_flagged": int((flags[sub.index] != "").sum()),
        })  # fmt: skip
    return pd.DataFrame(rows)


def qc_counts(summary: pd.DataFrame) -> pd.DataFrame:
    """Flights per quality-control flag (``results/data/qc_flags.csv``)."""
    counts: dict[str, int] = {}
    for cell in summary["qc_flags"].fillna("").astype(str):
        for flag in filter(None, (f.strip() for f in cell.split(";"))):
            counts[flag] = counts.get(flag, 0) + 1
    rows = sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    return pd.DataFrame(rows, columns=["flag", "flights"])


def energy_groups(summary: pd.DataFrame) -> pd.DataFrame:
    """Energy of the main route's flights at a constant programmed altitude per payload, speed
    and altitude: mean, sample sd and n (``results/data/energy_groups.csv``)."""
    route = summary[summary["kind"] == "route"]
    if route.empty:
        return pd.DataFrame(columns=["route", "payload_g", "speed_ms", "altitude_m", "n",
                                     "energy_mean_wh", "energy_sd_wh"])  # fmt: skip
    main = str(route["route"].astype(str).value_counts().index[0])
    sel = route[route["route"].astype(str) == main]
    sel = sel[~sel["altitude_varies"].astype(str).str.lower().isin(("true", "1"))]
    g = sel.groupby(["payload_g", "speed_ms", "altitude_m"], sort=True)["energy_wh"]
    out = g.agg(n="size", energy_mean_wh="mean", energy_sd_wh="std").reset_index()
    return out.assign(route=main)[
        ["route", "payload_g", "speed_ms", "altitude_m", "n", "energy_mean_wh", "energy_sd_wh"]
    ]
