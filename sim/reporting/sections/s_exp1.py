"""Supplement: Experiment 1 in detail.

The training-fold fits with their correlations, the statistical tests, the power-shape bins, the
peers' provenance, the paper's own flight set, the sensitivity to the physics variant and the
temperature model, DJI's published flight times, the residuals against the wind.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from sim.reporting.formatting import MISSING, Column, fixed, integer, num
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._shared import fnum, p_cell, results_path
from sim.reporting.sections.methods import PARAMS

MODES = ("replay", "plan", "plan_calm")


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "fits": results_path(config, "exp1/fit_parameters.csv"),
        "table2": results_path(config, "exp1/table2.csv"),
        "table2_planning": results_path(config, "exp1/table2_planning.csv"),
        "shape": results_path(config, "exp1/cruise_shape.csv"),
        "peer_sources": results_path(config, "exp1/peer_sources.csv"),
        "paper_set": results_path(config, "exp1/table2_paper_set.csv"),
        "sensitivity": results_path(config, "exp1/sensitivity.csv"),
        "manufacturer": results_path(config, "exp1/manufacturer_check.csv"),
        **figure_inputs("residuals", results_path(config, "exp1/figures/residuals_vs_wind")),
        **figure_inputs("figure1", results_path(config, "exp1/figures/figure1")),
    }


def _fits_table(ctx: BuildContext) -> Any:
    fits = ctx.csv("fits", ("fold", *PARAMS)).assign(fold=lambda d: d["fold"].astype(str))
    names = list(PARAMS)
    corr_cols = [
        f"corr_{a}__{b}"
        for i, a in enumerate(names)
        for b in names[i + 1 :]
        if f"corr_{a}__{b}" in fits
    ]
    rows = []
    for r in fits.to_dict("records"):
        row = {"fold": r["fold"], "bound": str(r.get("fit_at_bound") or "").replace("nan", "")}
        for k, (_s, _u, dec) in PARAMS.items():
            se = fnum(r.get(f"se_{k}"))
            row[k] = num(r[k], dec) + (f" ± {num(se, dec + 1)}" if se == se else "")
        strong = [(c, fnum(r[c])) for c in corr_cols if abs(fnum(r[c])) >= 0.8]
        row["strong"] = (
            "; ".join(
                f"{c.removeprefix('corr_').replace('__', '/')} {num(v, 2)}" for c, v in strong
            )
            or MISSING
        )
        rows.append(row)
    return ctx.table(
        "tab:s-fits",
        [
            Column("fold", "Fold", numeric=False),
            *(Column(k, PARAMS[k][0], PARAMS[k][1], str) for k in PARAMS),
            Column("bound", "at bound", numeric=False),
            Column("strong", "|r| ≥ 0.8", numeric=False),
        ],
        rows,
        css_class="tiny",
        source="results/exp1/fit_parameters.csv",
    )


def _tests_table(ctx: BuildContext) -> Any:
    t2 = ctx.csv("table2", ("payload_g", "n", "mape_pct", "paired_p", "tost_p"))
    t2p = ctx.csv("table2_planning", ("payload_g", "mode", "n", "mape_pct"))
    both = pd.concat([t2.assign(mode="replay"), t2p], ignore_index=True)
    rows = []
    for mode in MODES:
        for r in both[both["mode"] == mode].to_dict("records"):
            rows.append(
                {
                    "mode": ctx.labels.name("mode", mode),
                    "payload": str(r["payload_g"]),
                    "n": r["n"],
                    "mape": r["mape_pct"],
                    "ci": f"{num(r['mape_ci_lo'], 2)}–{num(r['mape_ci_hi'], 2)}",
                    "diff": r["mean_diff_wh"],
                    "sd": r.get("sd_diff_wh"),
                    "p_t": p_cell(r["paired_p"]),
                    "bias": r.get("detectable_bias_wh"),
                    "tost": p_cell(r["tost_p"]),
                    "verdict": str(r["tost_verdict"]),
                }
            )
    return ctx.table(
        "tab:s-tests",
        [
            Column("mode", "Mode", numeric=False),
            Column("payload", "Payload", "g", str),
            Column("n", "n", fmt=integer),
            Column("mape", "MAPE", "%", fixed(2)),
            Column("ci", "95 % CI", "%", str),
            Column("diff", "mean diff.", "Wh", fixed(2)),
            Column("sd", "sd of diff.", "Wh", fixed(2)),
            Column("p_t", "paired t p", fmt=str),
            Column("bias", "detectable", "Wh", fixed(2)),
            Column("tost", "TOST p", fmt=str),
            Column("verdict", "TOST verdict", numeric=False),
        ],
        rows,
        css_class="small",
        source="results/exp1/table2.csv, table2_planning.csv",
    )


def _shape_table(ctx: BuildContext) -> Any:
    shape = ctx.csv("shape", ("phase", "payload_g", "speed_ms", "n", "real_median_w", "mode"))
    rows = []
    for (ph, pl, sp), g in shape.groupby(
        ["phase", "payload_g", "speed_ms"], sort=True, dropna=False
    ):
        by = {m: r for m, r in zip(g["mode"], g.to_dict("records"), strict=True)}
        rep = by.get("replay") or next(iter(by.values()))
        row = {
            "phase": str(ph),
            "payload": pl,
            "speed": sp,
            "n": rep["n"],
            "airspeed": rep.get("airspeed_median_ms"),
            "real": rep["real_median_w"],
        }
        for m in MODES:
            row[m] = fnum(by[m]["error_pct"]) if m in by else None
        rows.append(row)
    return ctx.table(
        "tab:s-shape",
        [
            Column("phase", "Phase", numeric=False),
            Column("payload", "Payload", "g", fixed(0)),
            Column("speed", "Programmed", "m/s", fixed(0)),
            Column("n", "n", fmt=integer),
            Column("airspeed", "Airspeed", "m/s", fixed(1)),
            Column("real", "Real power", "W", fixed(0)),
            *(
                Column(
                    m,
                    ctx.labels.short("mode", m),
                    "%",
                    lambda v: num(v, 1, signed=True),
                    group="model error",
                )
                for m in MODES
            ),
        ],
        rows,
        css_class="small",
        source="results/exp1/cruise_shape.csv",
    )


def _peer_table(ctx: BuildContext) -> Any:
    peers = ctx.csv("peer_sources", ("model", "verdict", "note"))
    rows = [
        {"model": ctx.labels.name("peer", r["model"]), "verdict": r["verdict"], "note": r["note"]}
        for r in peers.to_dict("records")
    ]
    return ctx.table(
        "tab:s-peer-sources",
        [
            Column("model", "Model", numeric=False),
            Column("verdict", "Checked", numeric=False),
            Column("note", "Items as read", numeric=False),
        ],
        rows,
        css_class="small",
        source="results/exp1/peer_sources.csv (sim/models/peers)",
    )


def _paper_set_table(ctx: BuildContext) -> Any:
    ps = ctx.csv("paper_set", ("mode", "flight_set", "payload_g", "n", "mape_pct"))
    rows = [
        {
            "mode": ctx.labels.name("mode", r["mode"]),
            "set": r["flight_set"],
            "payload": str(r["payload_g"]),
            "n": r["n"],
            "mape": r["mape_pct"],
        }
        for r in ps.to_dict("records")
    ]
    return ctx.table(
        "tab:s-paper-set",
        [
            Column("mode", "Mode", numeric=False),
            Column("set", "Flights", numeric=False),
            Column("payload", "Payload", "g", str),
            Column("n", "n", fmt=integer),
            Column("mape", "MAPE", "%", fixed(2)),
        ],
        rows,
        css_class="small",
        source="results/exp1/table2_paper_set.csv",
    )


def _sensitivity_table(ctx: BuildContext) -> Any:
    sens = ctx.csv("sensitivity", ("analysis", "value", "payload", "mape_pct"))
    rows = []
    for (an, val), g in sens.groupby(["analysis", "value"], sort=False):
        by = dict(zip(g["payload"].astype(str), g["mape_pct"], strict=True))
        label = ctx.labels.name("variant", val) if an == "physics" else str(val)
        rows.append(
            {
                "what": an,
                "value": label,
                **{f"m_{p}": by.get(p) for p in ("all", "0", "250", "500")},
            }
        )
    return ctx.table(
        "tab:s-sensitivity",
        [
            Column("what", "Analysis", numeric=False),
            Column("value", "Choice", numeric=False),
            *(
                Column(f"m_{p}", p if p == "all" else f"{p} g", "%", fixed(2), group="state MAPE")
                for p in ("all", "0", "250", "500")
            ),
        ],
        rows,
        source="results/exp1/sensitivity.csv",
    )


def _manufacturer_table(ctx: BuildContext) -> Any:
    man = ctx.csv("manufacturer", ("platform", "battery", "published_min", "cutoff_min"))
    return ctx.table(
        "tab:s-manufacturer",
        [
            Column("battery", "Pack", numeric=False),
            Column("takeoff_mass_g", "Take-off mass", "g", fixed(0)),
            Column("published_min", "DJI", "min", fixed(0)),
            Column("cutoff_min", "to cut-off", "min", fixed(1), group="predicted"),
            Column("reserve_min", "to reserve", "min", fixed(1), group="predicted"),
            Column("error_cutoff_pct", "error", "%", lambda v: num(v, 1, signed=True)),
            Column("hover_power_w", "hover power", "W", fixed(0)),
        ],
        man.to_dict("records"),
        source="results/exp1/manufacturer_check.csv",
    )


def build(ctx: BuildContext) -> dict[str, Any]:
    """Experiment 1's detailed tables and figures."""
    return {
        "fits_table": _fits_table(ctx),
        "tests_table": _tests_table(ctx),
        "shape_table": _shape_table(ctx),
        "peer_table": _peer_table(ctx),
        "paper_set_table": _paper_set_table(ctx),
        "sensitivity_table": _sensitivity_table(ctx),
        "manufacturer_table": _manufacturer_table(ctx),
        "residuals_fig": ctx.figure("fig:s-residuals", "residuals"),
        "figure1": ctx.figure("fig:s-figure1", "figure1"),
    }


SECTION = Section(
    key="s_exp1",
    title="Experiment 1 in detail",
    order=20,
    template="supplement/exp1.html.j2",
    build=build,
    inputs=_inputs,
    document="supplement",
)
