"""Experiment 2 section: the optimal cruise speed per platform, payload and parameter set (the
paper's Table 4).

Numbers from ``results/exp2/`` (table4.csv, speed_curves.csv, quasi_steady_check.csv); the
paper's values travel in table4.csv's ``paper_*`` columns (written from paper_values.yaml).
Every row carries its ``parameter_set``: ``paper`` (the platform files, Choi's parameters) and
``realistic`` (the M100-learned efficiencies transferred to each platform). The equations
(``model == paper``) exist in the paper set only. Columns added to table4.csv later are ignored.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.flight.status import ExitStatus
from sim.reporting.formatting import MISSING, Column, fixed, integer, join_words, num, plural, span
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._common import (
    SET_NAMES,
    as_bool,
    interval,
    magnitude_decimals,
    outside_range,
    paper_range,
    parameter_sets,
    platform_name,
    results_path,
)

T4_COLUMNS = (
    "platform",
    "parameter_set",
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
    "v_opt_extended_ms",
    "e_min_extended_wh",
    "extended_interior",
    "v_max_feasible_ms",
    "v_max_limit",
    "v_opt_closed_loop_ms",
    "interior_closed_loop",
    "max_speed_closed_loop_ms",
    "v_opt_form_lo",
    "v_opt_form_hi",
)
CURVE_COLUMNS = (
    "platform",
    "parameter_set",
    "payload_kg",
    "speed_ms",
    "model",
    "energy_wh",
    "feasible",
    "exit_status",
)
QS_COLUMNS = ("platform", "parameter_set", "payload_kg", "speed_ms", "cruise_error_pct")
#: (model, parameter set) series of the tables, in order, and their labels.
SERIES: tuple[tuple[str, str], ...] = (("sim", "paper"), ("paper", "paper"), ("sim", "realistic"))
SERIES_LABEL = {
    ("sim", "paper"): "simulator, paper set",
    ("paper", "paper"): "Eqs. (3)–(9), cruise only",
    ("sim", "realistic"): "simulator, realistic set",
}
#: What bounds the level-flight speed range (table4.csv ``v_max_limit``), in words: the
#: simulator's tilt or thrust limit; the equations' range ends where the paper's linear
#: propeller efficiency reaches zero, or else at the simulator's limit.
LIMIT_WORDS = {
    "tilt": "tilt limit",
    "thrust": "thrust limit",
    "closed-loop platform limit": "simulator's limit",
    "paper propeller-efficiency line reaches 0": "propeller efficiency 0",
    "search bound": "search bound",
}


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


def _flag(value: Any, ok: Any, mark: str) -> str:
    """``"15.5"``, or ``"16.0*"`` when ``ok`` is false; the dash when the value is missing."""
    text = num(value, 1)
    if text == MISSING:
        return MISSING
    return text if as_bool(pd.Series([ok])).iloc[0] else text + mark


def _series_rows(t4: pd.DataFrame) -> list[tuple[str, float, tuple[str, str], pd.Series]]:
    """(platform, payload, series, row) in table order; one row per series present."""
    out = []
    for plat in dict.fromkeys(t4["platform"].astype(str)):
        sub = t4[t4["platform"].astype(str) == plat]
        for payload in sorted(sub["payload_kg"].unique()):
            for model, ps in SERIES:
                sel = sub[
                    (sub["payload_kg"] == payload)
                    & (sub["model"].astype(str) == model)
                    & (sub["parameter_set"].astype(str) == ps)
                ]
                if len(sel) > 1:
                    raise ReportInputError(
                        f"table4.csv: {len(sel)} rows for {plat}, {payload} kg, {model}, {ps}"
                    )
                if len(sel):
                    out.append((plat, float(payload), (model, ps), sel.iloc[0]))
    return out


def _label_cells(rows: list[dict[str, Any]]) -> None:
    for i, r in enumerate(rows):
        r["platform"] = r["_label"] if i == 0 or rows[i - 1]["_label"] != r["_label"] else ""


def _table4(ctx: BuildContext, series: list, n_param: int, grid_max: float) -> tuple[Any, list]:
    rows = []
    for plat, payload, key, r in series:
        v, e = float(r["v_opt_ms"]), float(r["e_min_wh"])
        mc = key[1] == "paper"  # the parameter Monte Carlo covers the paper set
        lo_e, hi_e = r["paper_e_min_lo_wh"], r["paper_e_min_hi_wh"]
        rows.append(
            {
                "_label": f"{platform_name(plat)}, {num(payload, 1)} kg",
                "model": SERIES_LABEL[key],
                "v": (interval(v, r["v_opt_param_lo"], r["v_opt_param_hi"], 1) if mc else num(v, 1))
                + ("" if as_bool(pd.Series([r["interior"]])).iloc[0] else "*"),
                "e": interval(e, r["e_min_param_lo"], r["e_min_param_hi"], magnitude_decimals(e))
                if mc
                else num(e, magnitude_decimals(e)),
                "paper_v": r["paper_v_opt_ms"],
                "paper_e": paper_range(lo_e, hi_e),
                "dv": v - float(r["paper_v_opt_ms"]),
                "de": outside_range(e, lo_e, hi_e),
                "_key": key,
                "_v": v,
                "_e": e,
                "_interior": as_bool(pd.Series([r["interior"]])).iloc[0],
                "_de_ext": outside_range(float(r["e_min_extended_wh"]), lo_e, hi_e)
                if pd.notna(r["e_min_extended_wh"])
                else float("nan"),
                "_v_ext": float(r["v_opt_extended_ms"]),
                "_v_cl": float(r["v_opt_closed_loop_ms"]),
                "_cl_interior": pd.notna(r["v_opt_closed_loop_ms"])
                and bool(as_bool(pd.Series([r["interior_closed_loop"]])).iloc[0]),
            }
        )
    _label_cells(rows)
    signed = lambda x: num(x, 1, signed=True)  # noqa: E731
    table = ctx.table(
        "tab:exp2-table4",
        f"{ctx.paper_ref('Table', 4, cap=True)} regenerated: optimal cruise speed on the "
        "paper's speed grid and the minimum energy of the 5 km mission (calm, 25 °C), per "
        "platform, payload and parameter set, from our simulator (whole mission) and from the "
        "paper's Eqs. (3)–(9) (cruise only), beside the paper's values.",
        [
            Column("platform", "Platform, payload", numeric=False, css_class="nowrap"),
            Column("model", "Model", numeric=False, css_class="nowrap"),
            Column("v", "Speed", "m/s", group="This work"),
            Column("e", "Energy", "Wh", group="This work"),
            Column("paper_v", "Speed", "m/s", fixed(0), group=ctx.paper_ref("Table", 4, cap=True)),
            Column("paper_e", "Energy", "Wh", group=ctx.paper_ref("Table", 4, cap=True)),
            Column("dv", "Δv", "m/s", signed, group="Difference"),
            Column(
                "de",
                "ΔE",
                "Wh",
                lambda x: num(x, magnitude_decimals(x), signed=True),
                group="Difference",
            ),
        ],
        rows,
        css_class="small",
        notes=f"Paper set: 95 % intervals over {integer(n_param)} draws of the uncertain "
        "parameters (the Monte Carlo covers the paper set; the realistic set's model-form "
        "spread is in the next table). "
        + (
            f"* : no interior minimum; the optimum is at the {num(grid_max, 0)} m/s edge of the "
            "speed grid (or where the grid's flyable speeds end). "
            if any(not r["_interior"] for r in rows)
            else ""
        )
        + "ΔE: distance of the minimum energy from the paper's range (0 inside it).",
    )
    return table, rows


def _extended_table(ctx: BuildContext, series: list, grid_max: float) -> Any:
    """The optimum on the grid, over every closed-loop speed flown (beyond the grid too), and on
    the quasi-steady extended range up to the maximum level-flight speed."""
    rows = []
    used = {"*": False, "†": False, "band": False}
    for plat, payload, key, r in series:
        grid = _flag(r["v_opt_ms"], r["interior"], "*")
        cl = _flag(r["v_opt_closed_loop_ms"], r["interior_closed_loop"], "*")
        ext = _flag(r["v_opt_extended_ms"], r["extended_interior"], "†")
        used["*"] |= grid.endswith("*") or cl.endswith("*")
        used["†"] |= ext.endswith("†")
        band = span(r["v_opt_form_lo"], r["v_opt_form_hi"], decimals=1)
        used["band"] |= band != MISSING
        limit = str(r["v_max_limit"]) if pd.notna(r["v_max_limit"]) else ""
        rows.append(
            {
                "_label": f"{platform_name(plat)}, {num(payload, 1)} kg",
                "model": SERIES_LABEL[key],
                "grid": grid,
                "cl": cl,
                "cl_max": r["max_speed_closed_loop_ms"],
                "ext": ext,
                "band": band,
                "e_ext": r["e_min_extended_wh"],
                "v_max": r["v_max_feasible_ms"],
                "limit": LIMIT_WORDS.get(limit, limit.replace("_", " ") or MISSING),
            }
        )
    _label_cells(rows)
    energy = lambda x: num(x, magnitude_decimals(x))  # noqa: E731
    marks = []
    if used["*"]:
        marks.append("* : at the edge of the speeds flown (no interior minimum)")
    if used["†"]:
        marks.append("† : at the end of the extended range")
    notes = (
        "Closed loop: the optimum over every speed flown closed loop, the grid and the speeds "
        "flown beyond it (up to the speed given). Quasi-steady: the trim power of the same "
        "physics with closed-loop fits of the non-cruise energy, up to the maximum level-flight "
        "speed. Max. level speed and its limit: for the simulator the speed at which the trim "
        "needs the platform's maximum tilt or rotor thrust; for Eqs. (3)–(9) the speed at which "
        "the paper's linear propeller efficiency reaches zero, or the simulator's limit if that "
        "comes first. "
        + (
            "Band: the optimum's spread over the physics variants (realistic set). "
            if used["band"]
            else ""
        )
        + "; ".join(marks)
        + ("." if marks else "")
        + " – : not flown (the equations have no closed loop) or not computed."
    )
    return ctx.table(
        "tab:exp2-extended",
        f"Optimal cruise speed on the paper's grid (up to {num(grid_max, 0)} m/s), over every "
        "closed-loop speed flown, and on the range extended to the maximum level-flight speed.",
        [
            Column("platform", "Platform, payload", numeric=False),
            Column("model", "Model", numeric=False),
            Column("grid", "Grid", "m/s"),
            Column("cl", "Optimum", "m/s", group="Closed loop"),
            Column("cl_max", "Flown to", "m/s", fixed(0), group="Closed loop"),
            Column("ext", "Optimum", "m/s", group="Quasi-steady, extended"),
            Column("band", "Band", "m/s", group="Quasi-steady, extended"),
            Column("e_ext", "Energy", "Wh", energy, group="Quasi-steady, extended"),
            Column("v_max", "Speed", "m/s", fixed(1), group="Max. level speed"),
            Column("limit", "Limit", numeric=False, group="Max. level speed"),
        ],
        rows,
        css_class="small",
        notes=notes,
    )


def _infeasible(ctx: BuildContext, curves: pd.DataFrame, sets: Sequence[str]) -> tuple[Any, dict]:
    """Table of the speeds at which a mission is infeasible, per set, and their causes."""
    curves = curves.copy()
    curves["_feasible"] = as_bool(curves["feasible"])
    bad = curves[~curves["_feasible"]].copy()
    bad["_reason"] = [
        infeasible_reason(str(m), st, e)
        for m, st, e in zip(bad["model"], bad["exit_status"], bad["energy_wh"], strict=True)
    ]
    irows: list[dict[str, Any]] = []
    keys = [k for k in SERIES if k[1] in sets]
    for plat, payload in (
        curves[["platform", "payload_kg"]].drop_duplicates().itertuples(index=False)
    ):
        row: dict[str, Any] = {"_label": f"{platform_name(plat)}, {num(payload, 1)} kg"}
        b = bad[(bad["platform"] == plat) & (bad["payload_kg"] == payload)]
        any_bad = False
        for model, ps in keys:
            sel = b[(b["model"].astype(str) == model) & (b["parameter_set"].astype(str) == ps)]
            row[f"s_{model}_{ps}"] = _speeds(sel["speed_ms"])
            any_bad |= len(sel) > 0
        if any_bad:
            irows.append(row)
    _label_cells(irows)
    reasons = {
        SERIES_LABEL[(m, ps)]: join_words(
            sorted(set(bad.loc[(bad["model"] == m) & (bad["parameter_set"] == ps), "_reason"]))
        )
        for m, ps in keys
        if ((bad["model"] == m) & (bad["parameter_set"] == ps)).any()
    }
    table = None
    if irows:
        table = ctx.table(
            "tab:exp2-infeasible",
            "Speeds at which the 5 km mission is infeasible with the platform's real battery, "
            "or cannot be flown.",
            [
                Column("platform", "Platform, payload", numeric=False, css_class="nowrap"),
                *(
                    Column(
                        f"s_{m}_{ps}",
                        SERIES_LABEL[(m, ps)],
                        "m/s",
                        numeric=False,
                        css_class="nowrap",
                        group="Infeasible speeds",
                    )
                    for m, ps in keys
                ),
            ],
            irows,
            notes="Why: " + "; ".join(f"{m}: {r}" for m, r in reasons.items()) + ". – : none.",
        )
    info = {
        "n": len(bad),
        "n_total": len(curves),
        "v_max": float(bad["speed_ms"].max()) if len(bad) else float("nan"),
        "reasons": sorted(set(bad["_reason"])),
    }
    return table, info


def _set_stats(rows: list[dict[str, Any]], key: tuple[str, str]) -> dict[str, Any]:
    rs = [r for r in rows if r["_key"] == key]
    if not rs:
        return {"n": 0}
    vs = [r["_v"] for r in rs]
    ext = [r["_v_ext"] for r in rs if np.isfinite(r["_v_ext"])]
    cl = [r["_v_cl"] for r in rs if np.isfinite(r["_v_cl"])]
    return {
        "n": len(rs),
        "label": SERIES_LABEL[key],
        "v": span(min(vs), max(vs), decimals=1),
        "v_lo": min(vs),
        "v_hi": max(vs),
        "n_edge": sum(not r["_interior"] for r in rs),
        "in_range": sum(r["de"] == 0.0 for r in rs),
        "below": sum(r["de"] < 0 for r in rs),
        "above": sum(r["de"] > 0 for r in rs),
        "in_range_ext": sum(r["_de_ext"] == 0.0 for r in rs),
        "n_ext": sum(np.isfinite(r["_de_ext"]) for r in rs),
        "v_ext": span(min(ext), max(ext), decimals=1) if ext else MISSING,
        "v_ext_lo": min(ext) if ext else float("nan"),
        "v_cl": span(min(cl), max(cl), decimals=1) if cl else MISSING,
        "n_cl": len(cl),
        "n_cl_interior": sum(r.get("_cl_interior", False) for r in rs),
    }


def _interior_words(st: Mapping[str, Any]) -> str:
    """'every optimum an interior minimum' or 'k of n optima interior' of the closed loop."""
    k, n = st.get("n_cl_interior", 0), st.get("n", 0)
    if n and k == n:
        return "every optimum an interior minimum of the closed loop"
    optima = plural(n, "optimum", "optima")
    return f"{integer(k)} of {optima} an interior minimum of the closed loop"


def _relation(lo: float, hi: float, paper_lo: float, paper_hi: float) -> str:
    """Whether optima lie above, below or overlap the paper's speeds."""
    if lo > paper_hi:
        return "all above"
    if hi < paper_lo:
        return "all below"
    return "overlapping"


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables, figure and generated sentences of the Experiment 2 section."""
    t4 = ctx.csv("table4", T4_COLUMNS)
    curves = ctx.csv("curves", CURVE_COLUMNS)
    qs = ctx.csv("qs", QS_COLUMNS)
    sets = parameter_sets(t4, ctx.path("table4"))
    on_grid = curves[~as_bool(curves.get("beyond_grid", pd.Series(False, index=curves.index)))]
    grid_max = float(on_grid["speed_ms"].max())
    grid_min = float(on_grid["speed_ms"].min())
    series = _series_rows(t4)
    n_param = int(pd.to_numeric(t4.get("n_param", pd.Series([np.nan])), errors="coerce").max())
    table4, rows = _table4(ctx, series, n_param, grid_max)
    ext_table = _extended_table(ctx, series, grid_max)
    infeasible_table, infeasible = _infeasible(ctx, on_grid, sets)
    by_series = {k: _set_stats(rows, k) for k in SERIES if k[1] in sets}
    paper_v = (float(t4["paper_v_opt_ms"].min()), float(t4["paper_v_opt_ms"].max()))
    qerr = pd.to_numeric(qs["cruise_error_pct"], errors="coerce").abs()
    qcheck = {"max": float(qerr.max()), "n": int(qerr.notna().sum())}
    n_opt_infeasible = {
        ps: int((~as_bool(t4.loc[t4["parameter_set"] == ps, "feasible_at_opt"])).sum())
        for ps in sets
        if "feasible_at_opt" in t4.columns
    }
    fig = ctx.figure(
        "fig:exp2-figure2",
        "figure2",
        f"{ctx.paper_ref('Figure', 2, cap=True)} regenerated: energy of the 5 km mission (Wh, "
        "logarithmic axis) against cruise speed (m/s), one row per parameter set, one panel per "
        "platform, every payload: closed-loop simulator (solid; points at the speeds flown, on "
        f"the paper's {num(grid_min, 0)}–{num(grid_max, 0)} m/s grid and beyond it) and "
        "Eqs. (3)–(9) (dashed, cruise only, paper set); bands: 95 % interval of the parameter "
        "Monte Carlo; hollow circles: the real battery runs out before the end of the mission; "
        "stars: optima.",
    )
    sim_p = by_series.get(("sim", "paper"), {"n": 0})
    sim_r = by_series.get(("sim", "realistic"), {"n": 0})
    parts = []
    if sim_p["n"]:
        parts.append(
            f"with the paper's parameters our simulator puts the optimal cruise speed at "
            f"{sim_p['v']} m/s on the paper's {num(grid_min, 0)}–{num(grid_max, 0)} m/s grid "
            f"({_relation(sim_p['v_lo'], sim_p['v_hi'], *paper_v)} the paper's "
            f"{span(*paper_v, decimals=0)} m/s; {integer(sim_p['n_edge'])} of "
            f"{plural(sim_p['n'], 'case')} at the grid's edge) and at {sim_p['v_cl']} m/s with "
            f"closed-loop speeds flown beyond the grid ({_interior_words(sim_p)})"
        )
    if sim_r["n"]:
        parts.append(
            f"with the M100-learned efficiencies (realistic set) at {sim_r['v']} m/s on the "
            f"grid and {sim_r['v_cl']} m/s beyond it ({_interior_words(sim_r)})"
        )
    if parts:
        text = "; ".join(parts) + "."
        ctx.summarise(text[0].upper() + text[1:])
    return {
        "sets": sets,
        "set_names": SET_NAMES,
        "table4": table4,
        "ext_table": ext_table,
        "by_series": by_series,
        "paper_v": paper_v,
        "paper_v_text": span(*paper_v, decimals=0),
        "grid_min": grid_min,
        "grid_max": grid_max,
        "infeasible_table": infeasible_table,
        "infeasible": infeasible,
        "n_opt_infeasible": n_opt_infeasible,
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
