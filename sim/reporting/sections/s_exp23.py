"""Supplement: Experiments 2 and 3 in detail.

Every optimum with every band and search (grid, flown beyond it, the quasi-steady extended
search, turbulence, parameter and model-form bands), the runs that could not complete, the
quasi-steady check; the full penalty table with the re-optimised speeds; the optimum against
along-track wind.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sim.reporting.formatting import MISSING, Column, fixed, integer, num
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._shared import fnum, is_true, range_cell, results_path


def _inputs2(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table4": results_path(config, "exp2/table4.csv"),
        "curves": results_path(config, "exp2/speed_curves.csv"),
        "qs": results_path(config, "exp2/quasi_steady_check.csv"),
    }


def _inputs3(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table3": results_path(config, "exp3/table3.csv"),
        "wind": results_path(config, "exp3/wind_optimal_speed.csv"),
        **figure_inputs("wind", results_path(config, "exp3/figures/wind_optimal_speed")),
    }


def _band(r: Mapping[str, Any], tag: str) -> str:
    return range_cell(fnum(r.get(f"v_opt_{tag}_lo")), fnum(r.get(f"v_opt_{tag}_hi")), 1)


def build2(ctx: BuildContext) -> dict[str, Any]:
    """Experiment 2's detailed tables."""
    t4 = ctx.csv("table4", ("platform", "parameter_set", "payload_kg", "model", "v_opt_ms"))
    sim = t4[t4["model"] == "sim"]
    rows = []
    for r in sim.to_dict("records"):
        rows.append(
            {
                "platform": ctx.labels.name("platform", r["platform"]),
                "set": ctx.labels.short("parameter_set", r["parameter_set"]),
                "payload": r["payload_kg"],
                "grid": num(r["v_opt_ms"], 1)
                + ("" if is_true(r["interior"]) else ctx.labels.mark("not_bracketed")),
                "flown": num(r.get("v_opt_closed_loop_ms"), 1)
                + (
                    ""
                    if is_true(r.get("interior_closed_loop"))
                    else ctx.labels.mark("not_bracketed")
                ),
                "top": r.get("max_speed_closed_loop_ms"),
                "ext": r.get("v_opt_extended_ms"),
                "vmax": r.get("v_max_feasible_ms"),
                "turb": _band(r, "turb"),
                "param": _band(r, "param"),
                "cal": _band(r, "cal"),
                "form": _band(r, "form"),
                "evidence": str(r.get("evidence_short") or r.get("evidence_detail") or ""),
            }
        )
    detail = ctx.table(
        "tab:s-exp2-optima",
        [
            Column("platform", "Platform", numeric=False),
            Column("set", "Set", numeric=False),
            Column("payload", "Payload", "kg", fixed(2)),
            Column("grid", "grid", "m/s", str, group="v* closed loop"),
            Column("flown", "+ beyond", "m/s", str, group="v* closed loop"),
            Column("top", "fastest flown", "m/s", fixed(0)),
            Column("ext", "v* quasi-steady", "m/s", fixed(1)),
            Column("vmax", "v max", "m/s", fixed(1)),
            Column("turb", "turbulence", "m/s", str, group="bands"),
            Column("param", "assumed spreads", "m/s", str, group="bands"),
            Column("cal", "calibration", "m/s", str, group="bands"),
            Column("form", "model form", "m/s", str, group="bands"),
            Column("evidence", "evidence", numeric=False),
        ],
        rows,
        css_class="tiny",
        source="results/exp2/table4.csv",
    )
    curves = ctx.csv(
        "curves", ("platform", "parameter_set", "payload_kg", "speed_ms", "model", "feasible")
    )
    bad = curves[(curves["model"] == "sim") & ~curves["feasible"].map(is_true)]
    failed = ctx.table(
        "tab:s-exp2-infeasible",
        [
            Column("platform", "Platform", numeric=False),
            Column("set", "Set", numeric=False),
            Column("payload", "Payload", "kg", fixed(2)),
            Column("speed", "Speed", "m/s", fixed(0)),
            Column("reason", "Why", numeric=False),
        ],
        [
            {
                "platform": ctx.labels.name("platform", r["platform"]),
                "set": ctx.labels.short("parameter_set", r["parameter_set"]),
                "payload": r["payload_kg"],
                "speed": r["speed_ms"],
                "reason": str(r.get("infeasible_reason") or r.get("exit_status") or MISSING),
            }
            for r in bad.to_dict("records")
        ],
        css_class="small",
        source="results/exp2/speed_curves.csv",
    )
    qs = ctx.csv("qs", ("platform", "parameter_set", "payload_kg", "cruise_error_pct"))
    qrows = []
    for (p, ps), g in qs.groupby(["platform", "parameter_set"], sort=True):
        e = g["cruise_error_pct"].astype(float).abs()
        qrows.append(
            {
                "platform": ctx.labels.name("platform", p),
                "set": ctx.labels.short("parameter_set", ps),
                "n": len(g),
                "max": e.max(),
            }
        )
    qs_table = ctx.table(
        "tab:s-qs-check",
        [
            Column("platform", "Platform", numeric=False),
            Column("set", "Set", numeric=False),
            Column("n", "points", fmt=integer),
            Column("max", "largest |error|", "%", fixed(2)),
        ],
        qrows,
        source="results/exp2/quasi_steady_check.csv",
    )
    return {"detail": detail, "failed": failed, "qs_table": qs_table}


def build3(ctx: BuildContext) -> dict[str, Any]:
    """Experiment 3's detailed tables and figure."""
    t3 = ctx.csv("table3", ("platform", "scenario", "model", "parameter_set", "change_pct"))
    rows = []
    for r in t3[t3["scenario"] != "baseline"].to_dict("records"):
        rows.append(
            {
                "platform": ctx.labels.name("platform", r["platform"]),
                "what": (
                    ctx.labels.short("parameter_set", r["parameter_set"])
                    if r["model"] == "sim"
                    else ctx.labels.name("model", "paper")
                ),
                "scenario": ctx.labels.short("scenario", r["scenario"]),
                "v": r["v_base_opt_ms"],
                "change": r["change_pct"],
                "status": str(r.get("change_status", "")),
                "v_own": r["v_opt_ms"],
                "own": r["change_own_opt_pct"],
                "saving": r["adapt_saving_pct"],
                "paper_speed": r["change_at_paper_speed_pct"],
            }
        )
    signed = lambda v: num(v, 1, signed=True)  # noqa: E731
    full = ctx.table(
        "tab:s-exp3-full",
        [
            Column("platform", "Platform", numeric=False),
            Column("what", "Model", numeric=False),
            Column("scenario", "Scenario", numeric=False),
            Column("v", "ground speed", "m/s", fixed(1), group="at the calm optimum"),
            Column("change", "change", "%", signed, group="at the calm optimum"),
            Column("status", "status", numeric=False, group="at the calm optimum"),
            Column("v_own", "v*", "m/s", fixed(1), group="re-optimised"),
            Column("own", "change", "%", signed, group="re-optimised"),
            Column("saving", "saving", "%", fixed(1), group="re-optimised"),
            Column("paper_speed", "at the paper's v*", "%", signed),
        ],
        rows,
        css_class="small",
        source="results/exp3/table3.csv",
    )
    wind = ctx.csv("wind", ("platform", "model", "parameter_set", "wind_along_ms", "v_opt_ms"))
    wrows = [
        {
            "platform": ctx.labels.name("platform", r["platform"]),
            "what": (
                ctx.labels.short("parameter_set", r["parameter_set"])
                if r["model"] == "sim"
                else ctx.labels.name("model", "paper")
            ),
            "wind": r["wind_along_ms"],
            "v": num(r["v_opt_ms"], 1)
            + ("" if is_true(r["interior"]) else ctx.labels.mark("not_bracketed")),
            "air": r["airspeed_at_opt_ms"],
            "e": r["e_min_wh"],
        }
        for r in wind.to_dict("records")
    ]
    wind_table = ctx.table(
        "tab:s-exp3-wind",
        [
            Column("platform", "Platform", numeric=False),
            Column("what", "Model", numeric=False),
            Column("wind", "along-track wind", "m/s", lambda v: num(v, 0, signed=True)),
            Column("v", "v* (ground)", "m/s", str),
            Column("air", "airspeed at v*", "m/s", fixed(1)),
            Column("e", "E*", "Wh", fixed(1)),
        ],
        wrows,
        css_class="small",
        source="results/exp3/wind_optimal_speed.csv",
    )
    return {
        "full": full,
        "wind_table": wind_table,
        "wind_fig": ctx.figure("fig:s-exp3-wind", "wind"),
    }


SECTIONS = [
    Section(
        key="s_exp2",
        title="Experiment 2 in detail",
        order=40,
        template="supplement/exp2.html.j2",
        build=build2,
        inputs=_inputs2,
        document="supplement",
    ),
    Section(
        key="s_exp3",
        title="Experiment 3 in detail",
        order=50,
        template="supplement/exp3.html.j2",
        build=build3,
        inputs=_inputs3,
        document="supplement",
    ),
]
