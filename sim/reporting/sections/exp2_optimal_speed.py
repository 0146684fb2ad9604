"""Experiment 2 section: the optimal cruise speed per platform and payload (the paper's Table 4).

Numbers from ``results/exp2/`` (table4.csv, speed_curves.csv, quasi_steady_check.csv); the
paper's values travel in table4.csv's ``paper_*`` columns (written from paper_values.yaml).
Columns added to table4.csv later are ignored, except ``v_opt_extended_ms`` (and its energy
``e_min_extended_wh``), which is reported when present.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.flight.status import ExitStatus
from sim.reporting.formatting import MISSING, Column, fixed, integer, join_words, num, plural
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._common import (
    MODEL_NAMES,
    as_bool,
    interval,
    magnitude_decimals,
    outside_range,
    paper_range,
    platform_name,
    results_path,
)

T4_COLUMNS = (
    "platform",
    "payload_kg",
    "model",
    "v_opt_ms",
    "e_min_wh",
    "interior",
    "v_opt_param_lo",
    "v_opt_param_hi",
    "e_min_param_lo",
    "e_min_param_hi",
    "paper_v_opt_ms",
    "paper_e_min_lo_wh",
    "paper_e_min_hi_wh",
)
CURVE_COLUMNS = (
    "platform",
    "payload_kg",
    "speed_ms",
    "model",
    "energy_wh",
    "feasible",
    "exit_status",
)
QS_COLUMNS = ("platform", "payload_kg", "speed_ms", "cruise_error_pct")
EXTENDED = "v_opt_extended_ms"
EXTENDED_E = "e_min_extended_wh"


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table4": results_path(config, "exp2/table4.csv"),
        "curves": results_path(config, "exp2/speed_curves.csv"),
        "qs": results_path(config, "exp2/quasi_steady_check.csv"),
        **figure_inputs("figure2", results_path(config, "exp2/figures/figure2")),
    }


#: Causes of infeasibility by :class:`sim.flight.status.ExitStatus` (the ``exit_status``
#: column written by sim.experiments), in the report's words.
STATUS_WORDS: dict[ExitStatus, str] = {
    ExitStatus.INFEASIBLE: "hover would exceed the platform's thrust-share limit",
    ExitStatus.DIVERGED: "the closed loop diverged",
    ExitStatus.TILT_LIMIT: "the vehicle tilted beyond the divergence limit",
    ExitStatus.ALTITUDE_LIMIT: "the vehicle climbed beyond the altitude limit",
    ExitStatus.TRACKING_ERROR: "the tracking error exceeded its limit",
    ExitStatus.WAYPOINT_MISSED: "a waypoint was not reached in time",
    ExitStatus.GROUND_CONTACT: "ground contact in flight",
    ExitStatus.NO_TOUCHDOWN: "no touchdown in time",
    ExitStatus.TIME_LIMIT: "the simulated-time limit was reached",
}


def infeasible_reason(model: str, status: Any, energy_wh: Any) -> str:
    """The cause of an infeasible point in words, from its model, exit status and energy."""
    try:
        st = ExitStatus(str(status))
    except ValueError:
        return "not stated"
    if st is ExitStatus.BATTERY_DEPLETED:
        if model == "paper":
            return "the mission energy exceeds the pack's nominal capacity"
        if pd.notna(energy_wh):  # flown to the end on the enlarged pack, replayed on the real one
            return "the real pack is depleted before the end (replayed on the simulated power)"
        return "battery depleted even with the enlarged test pack"
    return STATUS_WORDS.get(st, str(st))


def _speeds(values: pd.Series) -> str:
    v = sorted(float(x) for x in values)
    if not v:
        return MISSING
    if len(v) > 2 and np.allclose(np.diff(v), v[1] - v[0]):
        return f"{num(v[0], 0)}–{num(v[-1], 0)}"
    return ", ".join(num(x, 0) for x in v)


def _relation(stats: Mapping[str, float]) -> str:
    """Whether the simulator's optima lie above, below or overlap the paper's speeds."""
    if stats["sim_v_lo"] > stats["paper_v_hi"]:
        return "all above"
    if stats["sim_v_hi"] < stats["paper_v_lo"]:
        return "all below"
    return "overlapping"


def _extended_table(ctx: BuildContext, t4: pd.DataFrame, grid_max: float) -> tuple[Any, Any]:
    """The optimum on the grid and on the extended range (table), and the edge cases' range."""
    ext = None
    ext_rows: list[dict[str, Any]] = []
    for _, r in t4.iterrows():
        label = f"{platform_name(r['platform'])}, {num(r['payload_kg'], 1)} kg"
        v_ext = pd.to_numeric(pd.Series([r.get(EXTENDED)]), errors="coerce").iloc[0]
        interior_ext = str(r.get("extended_interior", True)).strip().lower() in ("true", "1")
        ext_rows.append(
            {
                "platform": "" if ext_rows and ext_rows[-1]["_label"] == label else label,
                "_label": label,
                "model": MODEL_NAMES.get(str(r["model"]), str(r["model"])),
                "v_grid": num(r["v_opt_ms"], 1)
                + ("" if as_bool(pd.Series([r["interior"]])).iloc[0] else "*"),
                "v_ext": num(v_ext, 1) + ("" if interior_ext or pd.isna(v_ext) else "†"),
                "e_ext": r.get(EXTENDED_E, float("nan")),
                "v_max": r.get("v_max_feasible_ms", float("nan")),
                "_edge": not as_bool(pd.Series([r["interior"]])).iloc[0],
                "_v_ext": v_ext,
                "_model": str(r["model"]),
            }
        )
    ext_table = ctx.table(
        "tab:exp2-extended",
        f"Optimal cruise speed on the paper's grid (up to {num(grid_max, 0)} m/s) and on a "
        "range extended to the platform's maximum level-flight speed (quasi-steady mission "
        "energy of the same physics beyond the grid).",
        [
            Column("platform", "Platform, payload", numeric=False, css_class="nowrap"),
            Column("model", "Model", numeric=False, css_class="nowrap"),
            Column("v_grid", "Speed, grid", "m/s"),
            Column("v_ext", "Speed, extended", "m/s"),
            Column("e_ext", "Energy, extended", "Wh", fixed(1)),
            Column("v_max", "Max. level speed", "m/s", fixed(1)),
        ],
        ext_rows,
        notes="* : at the grid edge. † : at the end of the extended range. – : not computed.",
    )
    edge_ext = [
        r["_v_ext"]
        for r in ext_rows
        if r["_edge"] and r["_model"] == "sim" and pd.notna(r["_v_ext"])
    ]
    if edge_ext:
        ext = {"n": len(edge_ext), "lo": float(min(edge_ext)), "hi": float(max(edge_ext))}

    return ext_table, ext


def _infeasible(ctx: BuildContext, curves: pd.DataFrame) -> tuple[Any, dict[str, Any]]:
    """Table of the speeds at which a mission is infeasible, and their causes."""
    curves = curves.copy()
    curves["_feasible"] = as_bool(curves["feasible"])
    bad = curves[~curves["_feasible"]].copy()
    bad["_reason"] = [
        infeasible_reason(str(m), st, e)
        for m, st, e in zip(bad["model"], bad["exit_status"], bad["energy_wh"], strict=True)
    ]
    irows: list[dict[str, Any]] = []
    models = list(dict.fromkeys(curves["model"].astype(str)))
    for (plat, payload), g in bad.groupby(["platform", "payload_kg"], sort=False):
        row: dict[str, Any] = {"platform": platform_name(plat), "payload": payload}
        for model in models:
            row[f"speeds_{model}"] = _speeds(g.loc[g["model"].astype(str) == model, "speed_ms"])
        irows.append(row)
    reasons_by_model = {
        MODEL_NAMES.get(m, m): join_words(
            sorted(set(bad.loc[bad["model"].astype(str) == m, "_reason"]))
        )
        for m in models
        if (bad["model"].astype(str) == m).any()
    }
    infeasible_table = None
    if irows:
        infeasible_table = ctx.table(
            "tab:exp2-infeasible",
            "Speeds at which the 5 km mission is infeasible with the platform's real battery.",
            [
                Column("platform", "Platform", numeric=False, css_class="nowrap"),
                Column("payload", "Payload", "kg", fixed(1)),
                *(
                    Column(
                        f"speeds_{m}",
                        MODEL_NAMES.get(m, m),
                        "m/s",
                        numeric=False,
                        css_class="nowrap",
                        group="Infeasible speeds",
                    )
                    for m in models
                ),
            ],
            irows,
            notes="Why: "
            + "; ".join(f"{m}: {r}" for m, r in reasons_by_model.items())
            + ". – : none.",
        )
    infeasible = {
        "n": len(bad),
        "n_total": len(curves),
        "v_max": float(bad["speed_ms"].max()) if len(bad) else float("nan"),
        "reasons": sorted(set(bad["_reason"])),
        "battery": str(curves["battery"].dropna().iloc[0])
        if "battery" in curves.columns and curves["battery"].notna().any()
        else "",
    }
    return infeasible_table, infeasible


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables, figure and generated sentences of the Experiment 2 section."""
    t4 = ctx.csv("table4", T4_COLUMNS)
    curves = ctx.csv("curves", CURVE_COLUMNS)
    qs = ctx.csv("qs", QS_COLUMNS)
    grid_max = float(curves["speed_ms"].max())
    grid_min = float(curves["speed_ms"].min())
    has_ext = EXTENDED in t4.columns and pd.to_numeric(t4[EXTENDED], errors="coerce").notna().any()

    rows = []
    for _, r in t4.iterrows():
        interior = str(r["interior"]).strip().lower() in ("true", "1")
        v = float(r["v_opt_ms"])
        e = float(r["e_min_wh"])
        label = f"{platform_name(r['platform'])}, {num(r['payload_kg'], 1)} kg"
        row = {
            "platform": "" if rows and rows[-1]["_label"] == label else label,
            "_label": label,
            "model": MODEL_NAMES.get(str(r["model"]), str(r["model"])),
            "v": interval(v, r["v_opt_param_lo"], r["v_opt_param_hi"], 1)
            + ("" if interior else "*"),
            "e": interval(e, r["e_min_param_lo"], r["e_min_param_hi"], magnitude_decimals(e)),
            "paper_v": r["paper_v_opt_ms"],
            "paper_e": paper_range(r["paper_e_min_lo_wh"], r["paper_e_min_hi_wh"]),
            "dv": v - float(r["paper_v_opt_ms"]),
            "de": outside_range(e, r["paper_e_min_lo_wh"], r["paper_e_min_hi_wh"]),
            "_de_dec": magnitude_decimals(
                outside_range(e, r["paper_e_min_lo_wh"], r["paper_e_min_hi_wh"])
            ),
            "_interior": interior,
            "_model": str(r["model"]),
            "_v": v,
            "_e": e,
        }
        rows.append(row)
    signed = lambda x: num(x, 1, signed=True)  # noqa: E731
    cols = [
        Column("platform", "Platform, payload", numeric=False, css_class="nowrap"),
        Column("model", "Model", numeric=False, css_class="nowrap"),
        Column("v", "Speed", "m/s", group="This work"),
        Column("e", "Energy", "Wh", group="This work"),
        Column("paper_v", "Speed", "m/s", fixed(0), group="Paper"),
        Column("paper_e", "Energy", "Wh", group="Paper"),
        Column("dv", "Δv", "m/s", signed, group="Difference"),
        Column(
            "de",
            "ΔE",
            "Wh",
            lambda x: num(x, magnitude_decimals(x), signed=True),
            group="Difference",
        ),
    ]
    n_param = int(pd.to_numeric(t4.get("n_param", pd.Series([np.nan])), errors="coerce").max())
    table4 = ctx.table(
        "tab:exp2-table4",
        "Table 4 regenerated: optimal cruise speed and minimum energy of the 5 km "
        "mission (calm, 25 °C) per platform and payload, from our simulator and from the paper's "
        "Eqs. (3)–(9), with 95 % intervals over "
        f"{integer(n_param)} draws of the uncertain parameters, beside the paper's Table 4.",
        cols,
        rows,
        notes=f"* : no interior minimum; the optimum is at the {num(grid_max, 0)} m/s edge of the "
        "speed grid. ΔE: distance of the minimum energy from the paper's range (0 inside it). ",
    )
    sim_rows = [r for r in rows if r["_model"] == "sim"]
    eq_rows = [r for r in rows if r["_model"] == "paper"]
    stats = {
        "n_edge_sim": sum(not r["_interior"] for r in sim_rows),
        "n_sim": len(sim_rows),
        "n_edge_eq": sum(not r["_interior"] for r in eq_rows),
        "n_eq": len(eq_rows),
        "sim_v_lo": min((r["_v"] for r in sim_rows), default=float("nan")),
        "sim_v_hi": max((r["_v"] for r in sim_rows), default=float("nan")),
        "eq_v_lo": min((r["_v"] for r in eq_rows), default=float("nan")),
        "eq_v_hi": max((r["_v"] for r in eq_rows), default=float("nan")),
        "paper_v_lo": float(t4["paper_v_opt_ms"].min()),
        "paper_v_hi": float(t4["paper_v_opt_ms"].max()),
        "sim_in_range": sum(r["de"] == 0.0 for r in sim_rows),
        "sim_below": sum(r["de"] < 0 for r in sim_rows),
        "sim_above": sum(r["de"] > 0 for r in sim_rows),
        "n_opt_infeasible": int((~as_bool(t4["feasible_at_opt"])).sum())
        if "feasible_at_opt" in t4.columns
        else None,
        "grid_min": grid_min,
        "grid_max": grid_max,
    }
    ext_table, ext = _extended_table(ctx, t4, grid_max) if has_ext else (None, None)
    infeasible_table, infeasible = _infeasible(ctx, curves)
    # --- quasi-steady check ---------------------------------------------------------------
    qerr = pd.to_numeric(qs["cruise_error_pct"], errors="coerce").abs()
    qcheck = {"max": float(qerr.max()), "n": int(qerr.notna().sum())}

    fig = ctx.figure(
        "fig:exp2-figure2",
        "figure2",
        "Figure 2 regenerated: energy of the 5 km mission (Wh, logarithmic axis) against cruise "
        f"speed ({num(grid_min, 0)}–{num(grid_max, 0)} m/s), per platform and payload, from the "
        "simulator (solid) and from Eqs. (3)–(9) (dashed); bands: 95 % interval over the "
        "uncertain parameters; circles: speeds at which the real battery runs out; stars: optima.",
    )
    ctx.summarise(
        f"Our simulator puts the optimal cruise speed at {num(stats['sim_v_lo'], 1)}–"
        f"{num(stats['sim_v_hi'], 1)} m/s ({_relation(stats)} the paper's "
        f"{num(stats['paper_v_lo'], 0)}–"
        f"{num(stats['paper_v_hi'], 0)} m/s); for {plural(stats['n_edge_sim'], 'case')} of "
        f"{integer(stats['n_sim'])} the energy still falls at the grid's upper edge of "
        f"{num(grid_max, 0)} m/s."
    )
    return {
        "table4": table4,
        "stats": stats,
        "ext": ext,
        "ext_table": ext_table,
        "infeasible_table": infeasible_table,
        "infeasible": infeasible,
        "qcheck": qcheck,
        "fig": fig,
    }


SECTION = Section(
    key="exp2_optimal_speed",
    title="Experiment 2: optimal cruise speed",
    order=50,
    template="sections/exp2_optimal_speed.html.j2",
    build=build,
    inputs=_inputs,
)
