"""Results, Experiment 3: wind, temperature and humidity at a fixed ground speed.

One table of the penalties at the calm-air optimum's ground speed per platform, parameter set and
scenario (a penalty that is not a number to quote is marked with its cause), beside Eqs. (3)-(9)
and the paper's Table 3; the scenario figure.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sim.reporting.formatting import MISSING, Column, num
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._shared import PAPER_PLATFORMS, fnum, marked, range_cell, results_path

SCENARIOS = ("head_5", "tail_5", "cross_5", "head_10", "cold_dry_head_5", "hot_humid_head_5")
#: the cause of a penalty that is not a number to quote (exp3 change_status) -> footnote cause
STATUS_CAUSE = {
    "calm-air optimum not bracketed": "not_bracketed",
    "not comparable: no valid run": "failed_run",
    "not comparable: the real pack": "infeasible_pack",
}


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table3": results_path(config, "exp3/table3.csv"),
        **figure_inputs("figure3", results_path(config, "exp3/figures/figure3")),
    }


def _cell(ctx: BuildContext, r: Mapping[str, Any] | None) -> str:
    if r is None:
        return MISSING
    status = str(r.get("change_status", "ok"))
    if status == "ok":
        return num(fnum(r["change_pct"]), 1, signed=True)
    cause = next((c for k, c in STATUS_CAUSE.items() if status.startswith(k)), "failed_run")
    return marked("n.c.", ctx.labels.mark(cause))


def build(ctx: BuildContext) -> dict[str, Any]:
    """Table 3 of both sets and Figure 3."""
    t3 = ctx.csv("table3", ("platform", "scenario", "model", "parameter_set", "change_pct"))
    scen = [s for s in SCENARIOS if s in set(t3["scenario"])]
    rows = []
    for p in PAPER_PLATFORMS:
        g = t3[t3["platform"] == p]
        if g.empty:
            continue
        series = [("sim", "realistic"), ("sim", "paper"), ("paper", "paper")]
        for model, ps in series:
            s = g[(g["model"] == model) & (g["parameter_set"] == ps)]
            if s.empty:
                continue
            by = {str(r["scenario"]): r for r in s.to_dict("records")}
            what = (ctx.labels.short("parameter_set", ps) if model == "sim"
                    else ctx.labels.name("model", "paper"))  # fmt: skip
            base = by.get("head_5") or next(iter(by.values()))
            row = {
                "platform": ctx.labels.name("platform", p),
                "what": what,
                "v": fnum(base.get("v_base_opt_ms")),
                "evidence": str(base.get("evidence_short") or base.get("evidence", "")),
            }
            for sc in scen:
                row[sc] = _cell(ctx, by.get(sc))
            rows.append(row)
        first = g.iloc[0]
        row = {
            "platform": ctx.labels.name("platform", p),
            "what": "paper's Table 3",
            "v": fnum(first.get("v_paper_ms")),
            "evidence": MISSING,
        }
        for sc in scen:
            pr = g[(g["scenario"] == sc) & (g["model"] == "sim")]
            if len(pr):
                lo, hi = pr["paper_change_lo_pct"].iloc[0], pr["paper_change_hi_pct"].iloc[0]
                row[sc] = range_cell(lo, hi, 0)
            else:
                row[sc] = MISSING
        rows.append(row)
    table = ctx.table(
        "tab:exp3-penalties",
        [
            Column("platform", "Platform", numeric=False),
            Column("what", "Model", numeric=False),
            Column("v", "ground speed", "m/s", lambda v: num(v, 1)),
            *(
                Column(sc, ctx.labels.short("scenario", sc), "%", str, group="energy change")
                for sc in scen
            ),
            Column("evidence", "evidence", numeric=False),
        ],
        rows,
        css_class="small",
        source="results/exp3/table3.csv",
    )
    return {"penalties": table, "figure3": ctx.figure("fig:exp3-scenarios", "figure3")}


SECTION = Section(
    key="exp3",
    title="Experiment 3: wind, temperature and humidity",
    order=50,
    template="main/exp3.html.j2",
    build=build,
    inputs=_inputs,
)
