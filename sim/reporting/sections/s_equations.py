"""Supplement: the paper's Eqs. (3)-(9) against the paper's own numbers (arithmetic only)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sim.reporting.formatting import Column, fixed, num
from sim.reporting.registry import BuildContext, Section
from sim.reporting.sections._shared import PAPER_PLATFORMS, range_cell, results_path

SCENARIOS = ("head_5", "tail_5", "cross_5", "cold_dry_head_5", "hot_humid_head_5")


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table4": results_path(config, "exp2/table4.csv"),
        "table3": results_path(config, "exp3/table3.csv"),
    }


def build(ctx: BuildContext) -> dict[str, Any]:
    """Eqs. (3)-(9) beside the paper's Tables 3 and 4."""
    t4 = ctx.csv("table4", ("platform", "payload_kg", "model", "v_opt_ms", "e_min_wh"))
    eq = t4[(t4["model"] == "paper") & t4["platform"].isin(PAPER_PLATFORMS)]
    rows4 = [
        {
            "platform": ctx.labels.name("platform", r["platform"]),
            "payload": r["payload_kg"],
            "v": r["v_opt_ms"],
            "e": r["e_min_wh"],
            "paper_v": r["paper_v_opt_ms"],
            "paper_e": range_cell(r["paper_e_min_lo_wh"], r["paper_e_min_hi_wh"], 0),
        }
        for r in eq.to_dict("records")
    ]
    table4 = ctx.table(
        "tab:s-eq-table4",
        [
            Column("platform", "Platform", numeric=False),
            Column("payload", "Payload", "kg", fixed(2)),
            Column("v", "v*", "m/s", fixed(1), group="Eqs. (3)–(9)"),
            Column("e", "E*", "Wh", fixed(1), group="Eqs. (3)–(9)"),
            Column("paper_v", "v*", "m/s", fixed(0), group="paper's Table 4"),
            Column("paper_e", "E*", "Wh", str, group="paper's Table 4"),
        ],
        rows4,
        source="results/exp2/table4.csv (model paper); workflow/resources/paper_values.yaml",
    )
    t3 = ctx.csv("table3", ("platform", "scenario", "model", "change_pct"))
    e3 = t3[(t3["model"] == "paper") & t3["platform"].isin(PAPER_PLATFORMS)]
    rows3 = []
    for p in PAPER_PLATFORMS:
        g = e3[e3["platform"] == p].set_index("scenario")
        if g.empty:
            continue
        row: dict[str, Any] = {"platform": ctx.labels.name("platform", p)}
        for sc in SCENARIOS:
            if sc in g.index:
                r = g.loc[sc]
                row[sc] = (
                    f"{num(r['change_pct'], 1, signed=True)} "
                    f"({range_cell(r['paper_change_lo_pct'], r['paper_change_hi_pct'], 0)})"
                )
            else:
                row[sc] = "–"
        rows3.append(row)
    table3 = ctx.table(
        "tab:s-eq-table3",
        [
            Column("platform", "Platform", numeric=False),
            *(Column(sc, ctx.labels.short("scenario", sc), "%", str) for sc in SCENARIOS),
        ],
        rows3,
        css_class="small",
        source="results/exp3/table3.csv (model paper); workflow/resources/paper_values.yaml",
    )
    return {"eq_table4": table4, "eq_table3": table3}


SECTION = Section(
    key="s_equations",
    title="The paper's equations against the paper's numbers",
    order=30,
    template="supplement/equations.html.j2",
    build=build,
    inputs=_inputs,
    document="supplement",
)
