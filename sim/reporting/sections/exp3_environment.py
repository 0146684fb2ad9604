"""Experiment 3 section: environmental penalties (the paper's Table 3, Figure 3) and the
wind-optimal cruise speed.

Numbers from ``results/exp3/`` (table3.csv, wind_optimal_speed.csv); the paper's values travel in
table3.csv's ``paper_*`` columns (written from paper_values.yaml).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from sim.reporting.formatting import MISSING, Column, fixed, num
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._common import (
    MODEL_NAMES,
    as_bool,
    linear_trend,
    magnitude_decimals,
    outside_range,
    paper_range,
    platform_name,
    results_path,
    scenario_name,
    scenario_short,
    value_span,
)

T3_COLUMNS = (
    "platform",
    "payload_kg",
    "scenario",
    "model",
    "v_base_opt_ms",
    "energy_wh",
    "change_pct",
    "v_opt_ms",
    "e_min_wh",
    "change_own_opt_pct",
    "adapt_saving_pct",
    "interior",
    "paper_energy_lo_wh",
    "paper_energy_hi_wh",
    "paper_change_lo_pct",
    "paper_change_hi_pct",
)
WIND_COLUMNS = ("platform", "payload_kg", "model", "wind_along_ms", "v_opt_ms", "interior")
SIGNED = lambda v: num(v, 1, signed=True)  # noqa: E731
ENERGY = lambda v: num(v, magnitude_decimals(v))  # noqa: E731


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table3": results_path(config, "exp3/table3.csv"),
        "wind": results_path(config, "exp3/wind_optimal_speed.csv"),
        **figure_inputs("figure3", results_path(config, "exp3/figures/figure3")),
        **figure_inputs("wind_fig", results_path(config, "exp3/figures/wind_optimal_speed")),
    }


def _pick(df: pd.DataFrame, model: str) -> pd.DataFrame:
    return df[df["model"].astype(str) == model]


def _scenario_rows(
    sim: pd.DataFrame, eq_idx: pd.DataFrame | None
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Rows of Table 3 and of the re-optimisation table, one per platform and scenario."""
    rows, prows = [], []
    for _, r in sim.iterrows():
        e = (
            eq_idx.loc[(r["platform"], r["scenario"])]
            if eq_idx is not None
            and (
                r["platform"],
                r["scenario"],
            )
            in eq_idx.index
            else None
        )
        has_paper = pd.notna(r["paper_change_lo_pct"]) or pd.notna(r["paper_change_hi_pct"])
        first = not rows or rows[-1]["_plat"] != str(r["platform"])
        base = {
            "platform": f"{platform_name(r['platform'])}, {num(r['payload_kg'], 1)} kg"
            if first
            else "",
            "scenario": scenario_short(r["scenario"]),
            "_scenario_long": scenario_name(r["scenario"]),
        }
        rows.append(
            {
                **base,
                "sim_e": r["energy_wh"],
                "sim_c": r["change_pct"],
                "eq_e": e["energy_wh"] if e is not None else float("nan"),
                "eq_c": e["change_pct"] if e is not None else float("nan"),
                "paper_e": paper_range(r["paper_energy_lo_wh"], r["paper_energy_hi_wh"]),
                "paper_c": paper_range(r["paper_change_lo_pct"], r["paper_change_hi_pct"]),
                "diff": outside_range(
                    float(r["change_pct"]), r["paper_change_lo_pct"], r["paper_change_hi_pct"]
                )
                if has_paper
                else float("nan"),
                "_scen": str(r["scenario"]),
                "_has_paper": has_paper,
                "_plat": str(r["platform"]),
            }
        )
        prows.append(
            {
                **base,
                "v_base": r["v_base_opt_ms"],
                "v_own": num(r["v_opt_ms"], 1) + ("" if r["_interior"] else "*"),
                "c_base": r["change_pct"],
                "c_own": r["change_own_opt_pct"],
                "saving": r["adapt_saving_pct"],
                "eq_v_own": (num(e["v_opt_ms"], 1) + ("" if e["_interior"] else "*"))
                if e is not None
                else MISSING,
                "eq_saving": e["adapt_saving_pct"] if e is not None else float("nan"),
                "_saving": float(r["adapt_saving_pct"]),
                "_plat_name": platform_name(r["platform"]),
            }
        )
    return rows, prows


def _tables(ctx: BuildContext, rows: list[dict[str, Any]], prows: list[dict[str, Any]]) -> tuple:
    """Table 3 regenerated and the re-optimisation table."""
    table3 = ctx.table(
        "tab:exp3-table3",
        "Table 3 regenerated: energy of the 5 km mission flown at the platform's calm-air optimal "
        "speed, and its change from the baseline, in each scenario, from our simulator and from "
        "Eqs. (3)–(9), beside the paper's Table 3.",
        [
            Column("platform", "Platform, payload", numeric=False),
            Column("scenario", "Scenario", "wind in m/s", numeric=False, css_class="nowrap"),
            Column("sim_e", "E", "Wh", ENERGY, group="Simulator"),
            Column("sim_c", "Δ", "%", SIGNED, group="Simulator"),
            Column("eq_e", "E", "Wh", ENERGY, group="Eqs. (3)–(9)"),
            Column("eq_c", "Δ", "%", SIGNED, group="Eqs. (3)–(9)"),
            Column("paper_e", "E", "Wh", group="Paper"),
            Column("paper_c", "Δ", "%", group="Paper"),
            Column("diff", "Δ vs paper", "pp", SIGNED),
        ],
        rows,
        notes="Δ vs paper: distance of the simulator's change from the paper's range, in "
        "percentage points (0 inside it). The paper has no 10 m/s scenarios (– ).",
    )
    planner = ctx.table(
        "tab:exp3-planner",
        "Flying each scenario at its own optimal speed instead of the calm-air optimum: the "
        "speeds, the change from the baseline at each, and the energy saved (simulator; last "
        "column: the saving by Eqs. (3)–(9)).",
        [
            Column("platform", "Platform, payload", numeric=False, css_class="nowrap"),
            Column("scenario", "Scenario", "wind in m/s", numeric=False, css_class="nowrap"),
            Column("v_base", "Calm-air opt.", "m/s", fixed(1), group="Simulator"),
            Column("c_base", "Δ at it", "%", SIGNED, group="Simulator"),
            Column("v_own", "Own opt.", "m/s", group="Simulator"),
            Column("c_own", "Δ at it", "%", SIGNED, group="Simulator"),
            Column("saving", "Saving", "%", fixed(1), group="Simulator"),
            Column("eq_saving", "Saving, Eqs.", "%", fixed(1)),
        ],
        prows,
        notes="Δ: change of the mission energy from the baseline at the calm-air optimal speed. "
        "Saving: energy saved by the scenario's own optimum, % of the energy at the calm-air "
        "optimum. * : optimum at the edge of the speed grid.",
    )

    return table3, planner


def _summary(rows: list[dict[str, Any]], prows: list[dict[str, Any]]) -> dict[str, Any]:
    """Headline numbers: changes per wind direction, agreement with the paper, best saving."""
    compared = [r for r in rows if r["_has_paper"] and r["_scen"] != "baseline"]
    n_in = sum(r["diff"] == 0.0 for r in compared)
    best = max(prows, key=lambda r: r["_saving"])
    head = [r for r in rows if r["_scen"] == "head_5"]
    tail = [r for r in rows if r["_scen"] == "tail_5"]
    cross = [r for r in rows if r["_scen"] == "cross_5"]

    def rng(rs: list[dict[str, Any]], k: str) -> tuple[float, float]:
        vals = [float(r[k]) for r in rs if pd.notna(r[k])]
        return (min(vals), max(vals)) if vals else (float("nan"), float("nan"))

    return {
        "spans": {
            k: value_span(*rng(rs, col), signed=True)
            for k, rs, col in (
                ("head", head, "sim_c"),
                ("tail", tail, "sim_c"),
                ("cross", cross, "sim_c"),
                ("head_eq", head, "eq_c"),
                ("tail_eq", tail, "eq_c"),
                ("cross_eq", cross, "eq_c"),
            )
        },
        "n_compared": len(compared),
        "n_in": n_in,
        "head": rng(head, "sim_c"),
        "tail": rng(tail, "sim_c"),
        "cross": rng(cross, "sim_c"),
        "head_eq": rng(head, "eq_c"),
        "tail_eq": rng(tail, "eq_c"),
        "tail_positive": [platform_name(r["_plat"]) for r in tail if float(r["sim_c"]) > 0],
        "head_negative": [platform_name(r["_plat"]) for r in head if float(r["sim_c"]) < 0],
        "best": best,
        "n_saving_gt_1": sum(r["_saving"] > 1.0 for r in prows),
        "n_rows": len(prows),
    }


def _wind_trends(wind: pd.DataFrame) -> tuple[list[dict[str, Any]], float, float]:
    """Slope of the optimal speed (and its airspeed) against the along-track wind."""
    # wind-optimal speed: slope of v_opt against the along-track wind over interior optima
    wtrends = []
    wind = wind.copy()
    wind["_interior"] = as_bool(wind["interior"])
    for (plat, model), g in wind.groupby(["platform", "model"], sort=False):
        gi = g[g["_interior"]]
        try:
            t = linear_trend(gi["wind_along_ms"], gi["v_opt_ms"])
        except ReportInputError:
            continue
        air = None
        if "airspeed_at_opt_ms" in gi.columns:
            try:
                air = linear_trend(gi["wind_along_ms"], gi["airspeed_at_opt_ms"])
            except ReportInputError:
                air = None
        wtrends.append(
            {
                "platform": platform_name(plat),
                "model": MODEL_NAMES.get(str(model), str(model)),
                **t,
                "air_slope": air["slope"] if air else float("nan"),
            }
        )
    wind_lo, wind_hi = float(wind["wind_along_ms"].min()), float(wind["wind_along_ms"].max())

    return wtrends, wind_lo, wind_hi


def _figures(ctx: BuildContext, wind_lo: float, wind_hi: float) -> dict[str, Any]:
    """Figure 3 and the wind-optimal-speed figure."""
    return {
        "figure3": ctx.figure(
            "fig:exp3-figure3",
            "figure3",
            "Figure 3 regenerated: energy of the 5 km mission (Wh, logarithmic axis) against "
            "cruise ground speed (m/s) in each environmental scenario, per platform at its Table 3 "
            "payload, from the closed-loop simulator (Eqs. (3)–(9) at the calm-air optimum: "
            f"{ctx.ref('tab:exp3-table3')}); markers: each scenario's optimum.",
        ),
        "wind": ctx.figure(
            "fig:exp3-wind",
            "wind_fig",
            "Energy-optimal cruise ground speed (left) and the airspeed at that optimum (right), "
            "in m/s, against the along-track wind (m/s; negative: headwind, "
            f"{num(wind_lo, 0)} to {num(wind_hi, 0)} m/s), per platform, simulator (solid) and "
            "Eqs. (3)–(9) (dashed); hollow markers: optimum at the edge of the speed grid.",
        ),
    }


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables, figures and generated sentences of the Experiment 3 section."""
    t3 = ctx.csv("table3", T3_COLUMNS)
    wind = ctx.csv("wind", WIND_COLUMNS)
    t3 = t3.copy()
    t3["_interior"] = as_bool(t3["interior"])
    sim, eq = _pick(t3, "sim"), _pick(t3, "paper")
    if sim.empty:
        raise ReportInputError(f"{ctx.path('table3')}: no simulator (model == sim) rows")
    eq_idx = eq.set_index(["platform", "scenario"]) if len(eq) else None
    rows, prows = _scenario_rows(sim, eq_idx)
    table3, planner = _tables(ctx, rows, prows)
    summary = _summary(rows, prows)
    wtrends, wind_lo, wind_hi = _wind_trends(wind)
    figs = _figures(ctx, wind_lo, wind_hi)
    best, n_in, compared = summary["best"], summary["n_in"], summary["n_compared"]
    ctx.summarise(
        f"A 5 m/s headwind raises the simulated mission energy at the calm-air optimal speed by "
        f"{value_span(*summary['head'], signed=True)} % "
        f"across platforms; the simulated change lies within the paper's published range in "
        f"{n_in} of {compared} platform–scenario cases, and re-optimising the speed for "
        f"the scenario saves up to {num(best['_saving'], 1)} % ({best['_plat_name']}, "
        f"{best['_scenario_long']})."
    )
    air_slopes = [t["air_slope"] for t in wtrends if pd.notna(t["air_slope"])]
    return {
        "air_all_negative": bool(air_slopes) and all(x < 0 for x in air_slopes),
        "table3": table3,
        "planner": planner,
        "summary": summary,
        "wtrends": wtrends,
        "figs": figs,
    }


SECTION = Section(
    key="exp3_environment",
    title="Experiment 3: environmental effects",
    order=60,
    template="sections/exp3_environment.html.j2",
    build=build,
    inputs=_inputs,
)
