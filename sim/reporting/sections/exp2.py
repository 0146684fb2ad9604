"""Results, Experiment 2: the energy-optimal cruise speed of the 5 km mission.

One table of the optima per platform and payload under both parameter sets, with the bands and
the evidence class, beside Eqs. (3)-(9) and the paper's Table 4; the energy-speed figure.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from sim.reporting.formatting import MISSING, Column, fixed, num
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._shared import (
    PAPER_PLATFORMS,
    fnum,
    is_true,
    marked,
    range_cell,
    results_path,
)


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table4": results_path(config, "exp2/table4.csv"),
        **figure_inputs("figure2", results_path(config, "exp2/figures/figure2")),
    }


def _headline(r: Mapping[str, Any]) -> tuple[float, float, bool]:
    """(v, E, bracketed) of a Table 4 row: the closed loop over the grid and beyond it."""
    v = fnum(r.get("v_opt_closed_loop_ms"))
    if v == v:  # finite
        return v, fnum(r.get("e_min_closed_loop_wh")), is_true(r.get("interior_closed_loop"))
    return fnum(r["v_opt_ms"]), fnum(r["e_min_wh"]), is_true(r["interior"])


def _band(r: Mapping[str, Any], tag: str) -> str:
    lo, hi = fnum(r.get(f"v_opt_{tag}_lo")), fnum(r.get(f"v_opt_{tag}_hi"))
    return range_cell(lo, hi, 1) if lo == lo and hi == hi else MISSING


def _rows(ctx: BuildContext, t4: pd.DataFrame) -> list[dict[str, Any]]:
    mark_nb = ctx.labels.mark("not_bracketed")
    rows = []
    platforms = [*PAPER_PLATFORMS, *sorted(set(t4["platform"]) - set(PAPER_PLATFORMS))]
    for p in platforms:
        for m in sorted(t4.loc[t4["platform"] == p, "payload_kg"].astype(float).unique()):
            sel = t4[(t4["platform"] == p) & (t4["payload_kg"].astype(float) == m)]
            row: dict[str, Any] = {"platform": ctx.labels.name("platform", p), "payload": m}
            for ps, tag in (("realistic", "r"), ("paper", "p")):
                s = sel[(sel["model"] == "sim") & (sel["parameter_set"] == ps)]
                if s.empty:
                    row.update({f"{tag}_v": MISSING, f"{tag}_band": MISSING, f"{tag}_e": None,
                                f"{tag}_ev": MISSING})  # fmt: skip
                    continue
                r = s.iloc[0].to_dict()
                v, e, br = _headline(r)
                row[f"{tag}_v"] = marked(num(v, 1), "" if br else mark_nb)
                cal = _band(r, "cal")
                row[f"{tag}_band"] = cal if cal != MISSING else _band(r, "param" if ps == "paper"
                                                                       else "form")  # fmt: skip
                row[f"{tag}_e"] = e
                row[f"{tag}_ev"] = str(r.get("evidence_short") or r.get("evidence", ""))
            eq = sel[sel["model"] == "paper"]
            row["eq_v"] = fnum(eq["v_opt_ms"].iloc[0]) if len(eq) else None
            row["eq_e"] = fnum(eq["e_min_wh"].iloc[0]) if len(eq) else None
            first = sel.iloc[0]
            pv = num(first["paper_v_opt_ms"], 0)
            pe = range_cell(first["paper_e_min_lo_wh"], first["paper_e_min_hi_wh"], 0)
            row["paper"] = MISSING if pv == MISSING else f"{pv} / {pe}"
            rows.append(row)
    return rows


def build(ctx: BuildContext) -> dict[str, Any]:
    """Table 4 of both sets and Figure 2."""
    t4 = ctx.csv("table4", ("platform", "parameter_set", "payload_kg", "model", "v_opt_ms"))
    real, paper = (ctx.labels.short("parameter_set", k) for k in ("realistic", "paper"))
    table = ctx.table(
        "tab:exp2-optima",
        [
            Column("platform", "Platform", numeric=False),
            Column("payload", "Payload", "kg", fixed(2)),
            Column("r_v", "v*", "m/s", str, group=real),
            Column("r_band", "band", "m/s", str, group=real),
            Column("r_e", "E*", "Wh", fixed(1), group=real),
            Column("r_ev", "evidence", numeric=False, group=real),
            Column("p_v", "v*", "m/s", str, group=paper),
            Column("p_band", "band", "m/s", str, group=paper),
            Column("p_e", "E*", "Wh", fixed(1), group=paper),
            Column("eq_v", "v*", "m/s", fixed(1), group="Eqs. (3)–(9)"),
            Column("eq_e", "E*", "Wh", fixed(1), group="Eqs. (3)–(9)"),
            Column("paper", "v* / E*", "m/s / Wh", str, group="paper's Table 4"),
        ],
        _rows(ctx, t4),
        css_class="small",
        source="results/exp2/table4.csv",
    )
    return {"optima": table, "figure2": ctx.figure("fig:exp2-curves", "figure2")}


SECTION = Section(
    key="exp2",
    title="Experiment 2: the optimal cruise speed",
    order=40,
    template="main/exp2.html.j2",
    build=build,
    inputs=_inputs,
)
