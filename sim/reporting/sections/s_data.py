"""Supplement: the data set, its segmentation and quality control, the floor's groups."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sim.reporting.formatting import Column, fixed, integer, mean_sd
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._shared import results_path

FIGURES = (
    ("energy_vs_speed", "data/figures/flight_energy_vs_speed", "fig:energy-speed"),
    ("example_flights", "data/figures/example_flights", "fig:example-flights"),
    ("route_map", "data/figures/route_map", "fig:route-map"),
    ("wind_convention", "data/wind_convention", "fig:wind-convention"),
)


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    out = {
        "kinds": results_path(config, "data/flight_kinds.csv"),
        "qc": results_path(config, "data/qc_flags.csv"),
        "groups": results_path(config, "data/energy_groups.csv"),
    }
    for name, stem, _ in FIGURES:
        out.update(figure_inputs(name, results_path(config, stem)))
    return out


def build(ctx: BuildContext) -> dict[str, Any]:
    """The data tables and figures."""
    kinds = ctx.csv("kinds", ("kind", "flights"))
    kinds_table = ctx.table(
        "tab:s-flight-kinds",
        [
            Column("kind", "Kind", numeric=False),
            Column("flights", "Flights", fmt=integer),
            Column("routes", "Routes", numeric=False),
            Column("payloads_g", "Payloads", "g", numeric=False),
            Column("speeds_ms", "Programmed speeds", "m/s", numeric=False),
            Column("median_duration_min", "Duration", "min", fixed(1)),
            Column("median_energy_wh", "Energy", "Wh", fixed(1)),
            Column("qc_flagged", "QC-flagged", fmt=integer),
        ],
        kinds.fillna("").to_dict("records"),
        source="results/data/flight_kinds.csv",
    )
    qc = ctx.csv("qc", ("flag", "flights"), min_rows=0)
    qc_table = ctx.table(
        "tab:s-qc-flags",
        [
            Column("flag", "Flag", numeric=False, css_class="code"),
            Column("flights", "Flights", fmt=integer),
        ],
        qc.to_dict("records"),
        source="results/data/qc_flags.csv",
    )
    groups = ctx.csv("groups", ("payload_g", "speed_ms", "altitude_m", "n"), min_rows=0)
    rows = [
        {**r, "energy": (r["energy_mean_wh"], r["energy_sd_wh"])} for r in groups.to_dict("records")
    ]
    groups_table = ctx.table(
        "tab:s-energy-groups",
        [
            Column("payload_g", "Payload", "g", fixed(0)),
            Column("speed_ms", "Speed", "m/s", fixed(0)),
            Column("altitude_m", "Altitude", "m", fixed(0)),
            Column("n", "n", fmt=integer),
            Column("energy", "Energy", "Wh", mean_sd(1)),
        ],
        rows,
        css_class="small",
        source="results/data/energy_groups.csv",
    )
    figs = {name: ctx.figure(label, name) for name, _, label in FIGURES}
    return {
        "kinds_table": kinds_table,
        "qc_table": qc_table,
        "groups_table": groups_table,
        "figs": figs,
        "main_route": str(groups["route"].iloc[0]) if len(groups) else "",
    }


SECTION = Section(
    key="s_data",
    title="The flights",
    order=10,
    template="supplement/data.html.j2",
    build=build,
    inputs=_inputs,
    document="supplement",
)
