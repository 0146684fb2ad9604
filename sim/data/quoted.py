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
