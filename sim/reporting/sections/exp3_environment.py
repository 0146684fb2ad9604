"""Experiment 3 section: environmental penalties (the paper's Table 3, Figure 3) and the
wind-optimal cruise speed, under both parameter sets.

Numbers from ``results/exp3/`` (table3.csv, wind_optimal_speed.csv, scenario_curves.csv) and,
for the minimum-power airspeed that explains the sign of the wind effects, the calm cruise power
of Experiment 2's missions (``results/exp2/sim_points.csv``: cruise energy over cruise time;
``results/exp2/speed_curves.csv`` for the equations). The paper's values travel in
table3.csv's ``paper_*`` columns (written from paper_values.yaml).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.flight.status import ExitStatus
from sim.physics.constants import J_PER_WH
from sim.reporting.formatting import MISSING, Column, change_by, fixed, join_words, num, span
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._common import (
    SET_NAMES,
    as_bool,
    linear_trend,
    magnitude_decimals,
    outside_range,
    paper_range,
    parameter_sets,
    platform_name,
    results_path,
    scenario_name,
    scenario_short,
)
from sim.reporting.sections.exp2_optimal_speed import infeasible_reason

T3_COLUMNS = (
    "platform",
    "payload_kg",
    "scenario",
    "model",
    "parameter_set",
    "v_base_opt_ms",
    "energy_wh",
    "change_pct",
    "v_opt_ms",
    "e_min_wh",
    "change_own_opt_pct",
    "adapt_saving_pct",
    "v_paper_ms",
    "change_at_paper_speed_pct",
    "interior",
    "feasible_at_opt",
    "paper_energy_lo_wh",
    "paper_energy_hi_wh",
    "paper_change_lo_pct",
    "paper_change_hi_pct",
)
WIND_COLUMNS = (
    "platform",
    "payload_kg",
    "model",
    "parameter_set",
    "wind_along_ms",
    "v_opt_ms",
    "airspeed_at_opt_ms",
    "interior",
)
CURVE_COLUMNS = (
    "platform",
    "payload_kg",
    "scenario",
    "model",
    "parameter_set",
    "wind_along_ms",
    "wind_cross_ms",
    "temperature_c",
    "relative_humidity_pct",
    "speed_ms",
    "energy_wh",
    "feasible",
    "infeasible_reason",
    "exit_status",
)
POINT_COLUMNS = (
    "platform",
    "parameter_set",
    "payload_kg",
    "speed_ms",
    "wind_along_ms",
    "wind_cross_ms",
    "turbulence_sigma_ms",
    "draw",
    "exit_status",
    "cruise_energy_wh",
    "cruise_duration_s",
    "mean_cruise_airspeed_ms",
)
SPEED_COLUMNS = (
    "platform",
    "parameter_set",
    "payload_kg",
    "speed_ms",
    "model",
    "energy_wh",
    "flight_time_s",
)
#: (model, parameter set) series in table order and their column-group labels.
SERIES: tuple[tuple[str, str], ...] = (("sim", "paper"), ("sim", "realistic"), ("paper", "paper"))
SERIES_LABEL = {
    ("sim", "paper"): "Simulator, paper set",
    ("sim", "realistic"): "Simulator, realistic set",
    ("paper", "paper"): "Eqs. (3)–(9), cruise only",
}
SHORT_LABEL = {
    ("sim", "paper"): "paper set",
    ("sim", "realistic"): "realistic set",
    ("paper", "paper"): "Eqs. (3)–(9)",
}
GROUP_LABEL = {"sim": "Simulator", "paper": "Equations"}
SERIES_WORDS = {
    ("sim", "paper"): "simulator, paper set",
    ("sim", "realistic"): "simulator, realistic set",
    ("paper", "paper"): "Eqs. (3)–(9)",
}
#: Exit statuses of runs whose cruise power is valid physics (a run that empties the real pack
#: was flown to the end on the enlarged test pack).
POWER_VALID = (ExitStatus.OK.value, ExitStatus.BATTERY_DEPLETED.value)
INFEASIBLE_MARK = "‡"
SIGNED = lambda v: num(v, 1, signed=True)  # noqa: E731


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table3": results_path(config, "exp3/table3.csv"),
        "wind": results_path(config, "exp3/wind_optimal_speed.csv"),
        "curves": results_path(config, "exp3/scenario_curves.csv"),
        "points2": results_path(config, "exp2/sim_points.csv"),
        "speeds2": results_path(config, "exp2/speed_curves.csv"),
        **figure_inputs("figure3", results_path(config, "exp3/figures/figure3")),
        **figure_inputs("wind_fig", results_path(config, "exp3/figures/wind_optimal_speed")),
    }


def _energy(v: Any) -> str:
    return num(v, magnitude_decimals(v))


def _series_present(t3: pd.DataFrame, sets: list[str]) -> list[tuple[str, str]]:
    have = set(zip(t3["model"].astype(str), t3["parameter_set"].astype(str), strict=True))
    return [k for k in SERIES if k in have and k[1] in sets]


def _feasibility(curves: pd.DataFrame) -> dict[tuple, pd.DataFrame]:
    """Flown points per (platform, scenario, model, set), sorted by speed."""
    return {
        k: g.sort_values("speed_ms")
        for k, g in curves.groupby(["platform", "scenario", "model", "parameter_set"], sort=False)
    }


def _at_speed(points: pd.DataFrame | None, v: float) -> tuple[bool, str]:
    """(feasible, cause) of the flown point nearest to speed ``v`` (the runs the value at ``v``
    is interpolated from)."""
    if points is None or points.empty or not np.isfinite(v):
        return True, ""
    r = points.iloc[int(np.argmin(np.abs(points["speed_ms"].to_numpy(float) - v)))]
    ok = bool(as_bool(pd.Series([r["feasible"]])).iloc[0])
    return ok, "" if ok else infeasible_reason(str(r["model"]), r["exit_status"], r["energy_wh"])


def _rows(
    t3: pd.DataFrame, series: list[tuple[str, str]], flown: Mapping[tuple, pd.DataFrame]
) -> tuple[list[dict[str, Any]], set[str]]:
    """One row per platform and scenario with every series' numbers side by side."""
    rows, causes = [], set()
    first = t3[(t3["model"] == series[0][0]) & (t3["parameter_set"] == series[0][1])]
    for _, base in first.iterrows():
        plat, scen = str(base["platform"]), str(base["scenario"])
        row: dict[str, Any] = {
            "_plat": plat,
            "_label": f"{platform_name(plat)}, {num(base['payload_kg'], 1)} kg",
            "_label_v": f"{platform_name(plat)}, {num(base['payload_kg'], 1)} kg, at "
            f"{num(base['v_paper_ms'], 0)} m/s",
            "_scen": scen,
            "scenario": scenario_short(scen),
            "_scenario_long": scenario_name(scen),
            "paper_e": paper_range(base["paper_energy_lo_wh"], base["paper_energy_hi_wh"]),
            "paper_c": paper_range(base["paper_change_lo_pct"], base["paper_change_hi_pct"]),
            "_has_paper": pd.notna(base["paper_change_lo_pct"])
            or pd.notna(base["paper_change_hi_pct"]),
            "_paper_lo": base["paper_change_lo_pct"],
            "_paper_hi": base["paper_change_hi_pct"],
        }
        for model, ps in series:
            sel = t3[
                (t3["platform"] == plat)
                & (t3["scenario"] == scen)
                & (t3["model"] == model)
                & (t3["parameter_set"] == ps)
            ]
            k = f"{model}_{ps}"
            if sel.empty:
                row.update(
                    {
                        f"e_{k}": MISSING,
                        f"c_{k}": float("nan"),
                        f"cp_{k}": float("nan"),
                        f"v_{k}": MISSING,
                        f"s_{k}": float("nan"),
                        f"_c_{k}": float("nan"),
                        f"_s_{k}": float("nan"),
                    }
                )
                continue
            r = sel.iloc[0]
            ok, why = _at_speed(flown.get((plat, scen, model, ps)), float(r["v_base_opt_ms"]))
            ok_own, why_own = _at_speed(flown.get((plat, scen, model, ps)), float(r["v_opt_ms"]))
            e_text = _energy(r["energy_wh"])
            row[f"e_{k}"] = e_text + ("" if ok or e_text == MISSING else INFEASIBLE_MARK)
            if not ok and e_text != MISSING:
                causes.add(why)
            row[f"c_{k}"] = r["change_pct"]
            row[f"_c_{k}"] = float(r["change_pct"])
            row[f"cp_{k}"] = r["change_at_paper_speed_pct"]
            own = num(r["v_opt_ms"], 1)
            if own != MISSING:
                own += "" if as_bool(pd.Series([r["interior"]])).iloc[0] else "*"
                own += "" if ok_own else INFEASIBLE_MARK
                if not ok_own:
                    causes.add(why_own)
            row[f"v_{k}"] = own
            row[f"s_{k}"] = r["adapt_saving_pct"]
            row[f"_s_{k}"] = float(r["adapt_saving_pct"])
            row[f"vb_{k}"] = r["v_base_opt_ms"]
        rows.append(row)
    return rows, causes


def _label_cells(rows: list[dict[str, Any]], key: str = "_label") -> None:
    for i, r in enumerate(rows):
        r["platform"] = r[key] if i == 0 or rows[i - 1]["_plat"] != r["_plat"] else ""


def _tables(
    ctx: BuildContext, rows: list[dict[str, Any]], series: list[tuple[str, str]], causes: set[str]
) -> dict[str, Any]:
    """Table 3 at the calm-air optimum and the changes at the paper's own speeds."""
    flag_note = (
        f" {INFEASIBLE_MARK} : the run nearest to this speed is infeasible (as in Experiment 2: "
        + join_words(sorted(causes))
        + ")."
        if causes
        else ""
    )
    _label_cells(rows)
    cols = [
        Column("platform", "Platform, payload", numeric=False, css_class="nowrap"),
        Column("scenario", "Scenario", "wind in m/s", numeric=False, css_class="nowrap"),
    ]
    for model, ps in series:
        k, g = f"{model}_{ps}", SERIES_LABEL[(model, ps)]
        cols += [Column(f"e_{k}", "E", "Wh", group=g), Column(f"c_{k}", "Δ", "%", SIGNED, group=g)]
    cols += [
        Column("paper_e", "E", "Wh", group=ctx.paper_ref("Table", 3, cap=True)),
        Column("paper_c", "Δ", "%", group=ctx.paper_ref("Table", 3, cap=True)),
    ]
    table3 = ctx.table(
        "tab:exp3-table3",
        f"{ctx.paper_ref('Table', 3, cap=True)} regenerated: energy of the 5 km mission flown "
        "at the calm-air optimal speed of each series, and its change from the baseline, in each "
        "scenario, from our simulator under both parameter sets (whole mission) and from "
        "Eqs. (3)–(9) (cruise only; their wind cases are our extension), beside the paper's "
        "values.",
        cols,
        rows,
        css_class="small",
        notes="Δ: change from the baseline at the same speed. The paper has no 10 m/s "
        "scenarios. – : not available (no calm-air optimum, or the speed cannot be flown in the "
        "scenario)." + (flag_note if _marked(rows, "e_", INFEASIBLE_MARK) else ""),
    )
    prows = [dict(r, platform="") for r in rows]
    _label_cells(prows, "_label_v")
    pcols = [
        Column("platform", "Platform, payload, paper's speed", numeric=False, css_class="nowrap"),
        Column("scenario", "Scenario", "wind in m/s", numeric=False, css_class="nowrap"),
        *(
            Column(f"cp_{m}_{ps}", SHORT_LABEL[(m, ps)], "%", SIGNED, group=GROUP_LABEL[m])
            for m, ps in series
        ),
        Column("paper_c", "Paper", "%", group=ctx.paper_ref("Table", 3, cap=True)),
    ]
    at_paper = ctx.table(
        "tab:exp3-paper-speed",
        "Change of the mission energy from the baseline (%) when each platform flies at the "
        f"optimal speed the paper reports for it ({ctx.paper_ref('Table', 4)}) instead of ours, "
        "per series, beside the paper's change.",
        pcols,
        prows,
        css_class="small",
        notes="– : the speed cannot be flown in the scenario, or too few speeds to interpolate.",
    )
    return {"table3": table3, "at_paper": at_paper, "flag_note": flag_note}


def _planner(
    ctx: BuildContext, rows: list[dict[str, Any]], series: list[tuple[str, str]], flag_note: str
) -> Any:
    """The re-optimisation table: each scenario's own optimum and the energy it saves."""
    rcols = [
        Column("platform", "Platform, payload", numeric=False, css_class="nowrap"),
        Column("scenario", "Scenario", "wind in m/s", numeric=False, css_class="nowrap"),
    ]
    for model, ps in series:
        k, g = f"{model}_{ps}", SERIES_LABEL[(model, ps)]
        rcols += [
            Column(f"v_{k}", "Own opt.", "m/s", group=g),
            Column(f"s_{k}", "Saving", "%", fixed(1), group=g),
        ]
    planner = ctx.table(
        "tab:exp3-planner",
        "Flying each scenario at its own optimal speed instead of the calm-air optimum: the "
        "scenario's optimum and the energy it saves, per series.",
        rcols,
        rows,
        css_class="small",
        notes="Saving: % of the energy at the calm-air optimum."
        + (" * : optimum at the edge of the speeds flown." if _marked(rows, "v_", "*") else "")
        + (flag_note if _marked(rows, "v_", INFEASIBLE_MARK) else "")
        + " – : no optimum.",
    )
    return planner


def _marked(rows: list[dict[str, Any]], prefix: str, mark: str) -> bool:
    """Whether any cell of the columns starting with ``prefix`` carries ``mark``."""
    return any(mark in str(v) for r in rows for k, v in r.items() if k.startswith(prefix))


def _summary(rows: list[dict[str, Any]], series: list[tuple[str, str]]) -> dict[str, Any]:
    """Headline numbers per series: changes per wind direction, agreement with the paper, the
    best saving."""
    out: dict[str, Any] = {}
    for model, ps in series:
        k = f"{model}_{ps}"

        def rng(scen: str, col: str, key: str = k) -> tuple[float, float]:
            vals = [
                float(r[f"{col}_{key}"])
                for r in rows
                if r["_scen"] == scen and np.isfinite(float(r[f"{col}_{key}"]))
            ]
            return (min(vals), max(vals)) if vals else (float("nan"), float("nan"))

        compared = [
            r
            for r in rows
            if r["_has_paper"] and r["_scen"] != "baseline" and np.isfinite(r[f"_c_{k}"])
        ]
        savings = [r for r in rows if np.isfinite(r[f"_s_{k}"])]
        best = max(savings, key=lambda r: r[f"_s_{k}"]) if savings else None
        out[k] = {
            "label": SERIES_LABEL[(model, ps)],
            "words": SERIES_WORDS[(model, ps)],
            "head": change_by(*rng("head_5", "_c")),
            "tail": change_by(*rng("tail_5", "_c")),
            "cross": change_by(*rng("cross_5", "_c")),
            "head_paper_speed": change_by(*rng("head_5", "cp")),
            "n_compared": len(compared),
            "n_in": sum(
                outside_range(r[f"_c_{k}"], r["_paper_lo"], r["_paper_hi"]) == 0.0 for r in compared
            ),
            "best": best,
            "best_saving": best[f"_s_{k}"] if best else float("nan"),
            "n_saving_gt_1": sum(r[f"_s_{k}"] > 1.0 for r in savings),
            "n_rows": len(savings),
        }
    return out


def min_power_airspeed(airspeed: np.ndarray, power: np.ndarray) -> tuple[float, str]:
    """Airspeed of minimum cruise power from sampled (airspeed, power): the vertex of the
    parabola through the lowest sample and its neighbours; ``("", "≥")`` style bound when the
    lowest sample is at an end of the range. Returns (airspeed, relation) with relation
    ``"="``, ``"≥"`` or ``"≤"``."""
    ok = np.isfinite(airspeed) & np.isfinite(power)
    v, p = airspeed[ok], power[ok]
    if len(v) < 3:
        return float("nan"), "="
    order = np.argsort(v)
    v, p = v[order], p[order]
    i = int(np.argmin(p))
    if i == 0:
        return float(v[0]), "≤"
    if i == len(v) - 1:
        return float(v[-1]), "≥"
    a, b, _c = np.polyfit(v[i - 1 : i + 2], p[i - 1 : i + 2], 2)
    return float(-b / (2 * a)) if a > 0 else float(v[i]), "="


def _power_curves(
    ctx: BuildContext, points: pd.DataFrame, speeds: pd.DataFrame, cases: pd.DataFrame
) -> dict[tuple[str, str, str], tuple[float, str]]:
    """Minimum-power airspeed per (platform, model, set) at the Experiment 3 payload, from the
    calm cruise power of Experiment 2 (closed loop: cruise energy / cruise time at the mean
    cruise airspeed; Eqs. (3)-(9): energy / time, their power being the cruise power)."""
    out = {}
    calm = points[
        (pd.to_numeric(points["wind_along_ms"]) == 0)
        & (pd.to_numeric(points["wind_cross_ms"]) == 0)
        & (pd.to_numeric(points["turbulence_sigma_ms"]) == 0)
        & (pd.to_numeric(points["draw"]) == 0)
        & points["exit_status"].astype(str).isin(POWER_VALID)
    ]
    for _, c in cases.iterrows():
        plat, m = c["platform"], c["payload_kg"]
        for ps, g in calm[(calm["platform"] == plat) & (calm["payload_kg"] == m)].groupby(
            "parameter_set"
        ):
            air = pd.to_numeric(g["mean_cruise_airspeed_ms"], errors="coerce").to_numpy(float)
            p = (
                J_PER_WH
                * pd.to_numeric(g["cruise_energy_wh"], errors="coerce").to_numpy(float)
                / pd.to_numeric(g["cruise_duration_s"], errors="coerce").to_numpy(float)
            )
            out[(plat, "sim", str(ps))] = min_power_airspeed(air, p)
        eq = speeds[
            (speeds["platform"] == plat)
            & (speeds["payload_kg"] == m)
            & (speeds["model"].astype(str) == "paper")
        ]
        if len(eq):
            p = J_PER_WH * eq["energy_wh"].to_numpy(float) / eq["flight_time_s"].to_numpy(float)
            out[(plat, "paper", "paper")] = min_power_airspeed(eq["speed_ms"].to_numpy(float), p)
    if not out:
        raise ReportInputError(
            f"{ctx.path('points2')}: no calm cruise power for the platforms of Experiment 3"
        )
    return out


def _headwind(
    ctx: BuildContext,
    curves: pd.DataFrame,
    t3: pd.DataFrame,
    vmp: Mapping[tuple[str, str, str], tuple[float, str]],
    series: list[tuple[str, str]],
) -> tuple[Any, list[dict[str, Any]]]:
    """Where on the grid a pure headwind lowers the energy (at the same ground speed), beside
    the minimum-power airspeed and the calm-air optimum, per platform and series."""
    base = curves[curves["scenario"].astype(str) == "baseline"]
    if base.empty:
        raise ReportInputError(f"{ctx.path('curves')}: no baseline scenario")
    t_b, rh_b = float(base["temperature_c"].iloc[0]), float(base["relative_humidity_pct"].iloc[0])
    heads = curves[
        (curves["wind_along_ms"] < 0)
        & (curves["wind_cross_ms"] == 0)
        & (curves["temperature_c"] == t_b)
        & (curves["relative_humidity_pct"] == rh_b)
    ]
    rows = []
    for plat in dict.fromkeys(curves["platform"].astype(str)):
        for model, ps in series:
            b = base[
                (base["platform"] == plat)
                & (base["model"] == model)
                & (base["parameter_set"] == ps)
            ].set_index("speed_ms")["energy_wh"]
            opt = t3[
                (t3["platform"] == plat)
                & (t3["model"] == model)
                & (t3["parameter_set"] == ps)
                & (t3["scenario"] == "baseline")
            ]
            v_mp, rel = vmp.get((plat, model, ps), (float("nan"), "="))
            for scen, h in heads[
                (heads["platform"] == plat)
                & (heads["model"] == model)
                & (heads["parameter_set"] == ps)
            ].groupby("scenario", sort=False):
                hs = h.set_index("speed_ms")["energy_wh"]
                both = pd.concat([b.rename("b"), hs.rename("h")], axis=1).dropna()
                lower = [float(v) for v in both.index if both.loc[v, "h"] < both.loc[v, "b"]]
                higher = [float(v) for v in both.index if both.loc[v, "h"] >= both.loc[v, "b"]]
                wind = -float(h["wind_along_ms"].iloc[0])
                rows.append(
                    {
                        "_plat": plat,
                        "_label": platform_name(plat),
                        "series": SERIES_LABEL[(model, ps)],
                        "wind": wind,
                        "vmp": ("" if rel == "=" else rel + " ") + num(v_mp, 1),
                        "vopt": opt["v_opt_ms"].iloc[0] if len(opt) else float("nan"),
                        "lower": _speed_list(lower),
                        "higher": _speed_list(higher),
                        "_all_lower": bool(lower) and not higher,
                        "_all_higher": bool(higher) and not lower,
                        "_n": len(both),
                        "_vmp": v_mp,
                        "_rel": rel,
                        "_series": SERIES_WORDS[(model, ps)],
                        "_scen": str(scen),
                        # one mention per platform and series in the text (both headwinds)
                        "_who": f"{plat}|{model}|{ps}",
                    }
                )
    _label_cells(rows)
    table = ctx.table(
        "tab:exp3-headwind",
        "Why a headwind can lower the energy: the missions fly at a fixed ground speed, so the "
        "energy is E = P(v_air) d / v_ground with v_air = v_ground + w, and a headwind lowers it "
        "wherever the cruise power falls with airspeed between v_ground and v_ground + w, below "
        "the minimum-power airspeed. Per platform and series: the minimum-power airspeed (calm "
        "cruise power of Experiment 2), the calm-air optimal ground speed, and the grid speeds at "
        "which the headwind lowers or raises the mission energy.",
        [
            Column("platform", "Platform", numeric=False, css_class="nowrap"),
            Column("series", "Series", numeric=False, css_class="nowrap"),
            Column("wind", "Headwind", "m/s", fixed(0)),
            Column("vmp", "Min.-power airspeed", "m/s"),
            Column("vopt", "Calm-air optimum", "m/s", fixed(1)),
            Column("lower", "Lowers E at", "m/s", numeric=False),
            Column("higher", "Raises E at", "m/s", numeric=False),
        ],
        rows,
        css_class="small",
        notes="Minimum-power airspeed: vertex of a parabola through the lowest calm cruise power "
        "and its neighbours; ≥ : the power still falls at the highest airspeed flown. Grid "
        "speeds where both runs have an energy. – : none.",
    )
    return table, rows


def _speed_list(values: list[float]) -> str:
    if not values:
        return MISSING
    v = sorted(values)
    step = np.diff(v)
    if len(v) > 2 and np.allclose(step, step[0]):
        return f"{num(v[0], 0)}–{num(v[-1], 0)}"
    return ", ".join(num(x, 0) for x in v)


def _wind_trends(wind: pd.DataFrame) -> tuple[list[dict[str, Any]], float, float]:
    """Slope of the optimal speed (and its airspeed) against the along-track wind."""
    wtrends = []
    wind = wind.copy()
    wind["_interior"] = as_bool(wind["interior"])
    for (plat, model, ps), g in wind.groupby(["platform", "model", "parameter_set"], sort=False):
        gi = g[g["_interior"]]
        try:
            t = linear_trend(gi["wind_along_ms"], gi["v_opt_ms"])
            air = linear_trend(gi["wind_along_ms"], gi["airspeed_at_opt_ms"])
        except ReportInputError:
            continue
        wtrends.append(
            {
                "platform": platform_name(plat),
                "series": SERIES_WORDS.get((str(model), str(ps)), f"{model}, {ps}"),
                **t,
                "air_slope": air["slope"],
            }
        )
    return wtrends, float(wind["wind_along_ms"].min()), float(wind["wind_along_ms"].max())


def _figures(ctx: BuildContext, wind_lo: float, wind_hi: float) -> dict[str, Any]:
    """Figure 3 and the wind-optimal-speed figure."""
    return {
        "figure3": ctx.figure(
            "fig:exp3-figure3",
            "figure3",
            f"{ctx.paper_ref('Figure', 3, cap=True)} regenerated: change of the closed-loop "
            "mission energy from the calm baseline (%, at the same ground speed) against the "
            "cruise ground speed (m/s) in each scenario, one panel per platform at the payload of "
            f"{ctx.paper_ref('Table', 3)}, one row per parameter set; dotted vertical "
            "line: the calm-air optimal speed; hollow circles: runs the real battery cannot "
            "complete (infeasible, as in Experiment 2). The equations' values are in "
            f"{ctx.ref('tab:exp3-table3')}.",
        ),
        "wind": ctx.figure(
            "fig:exp3-wind",
            "wind_fig",
            "Energy-optimal cruise ground speed (left) and the airspeed at that optimum (right), "
            "in m/s, against the along-track wind (m/s; negative: headwind, "
            f"{num(wind_lo, 0)} to {num(wind_hi, 0)} m/s), per platform: closed loop with the "
            "realistic set (solid, circles) and the paper set (dotted, squares), and Eqs. (3)–(9) "
            "with wind, our extension (dashed); hollow markers: optimum at the edge of the speed "
            "grid.",
        ),
    }


def _calm_optimum_at_edge(ctx: BuildContext, t3: pd.DataFrame) -> dict[str, Any]:
    """The simulator's series whose calm-air optimum is at the edge of Experiment 3's speed
    grid (no interior minimum): there the penalty 'at the calm-air optimum' is the one at the
    grid's edge."""
    base = str(ctx.config.get("exp3", {}).get("baseline", "baseline"))
    sel = t3[(t3["model"] == "sim") & (t3["scenario"].astype(str) == base)]
    sel = sel[~as_bool(sel["interior"])]
    who = [
        f"{platform_name(r.platform)} ({SERIES_WORDS[('sim', r.parameter_set)]})"
        for r in sel.itertuples()
        if ("sim", r.parameter_set) in SERIES_WORDS
    ]
    v = pd.to_numeric(sel["v_base_opt_ms"], errors="coerce")
    return {"who": who, "v": float(v.max()) if len(v) else float("nan")}


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables, figures and generated sentences of the Experiment 3 section."""
    t3 = ctx.csv("table3", T3_COLUMNS)
    wind = ctx.csv("wind", WIND_COLUMNS)
    curves = ctx.csv("curves", CURVE_COLUMNS)
    points = ctx.csv("points2", POINT_COLUMNS)
    speeds = ctx.csv("speeds2", SPEED_COLUMNS)
    sets = parameter_sets(t3, ctx.path("table3"))
    series = _series_present(t3, sets)
    if not series or series[0][0] != "sim":
        raise ReportInputError(f"{ctx.path('table3')}: no simulator (model == sim) rows")
    rows, causes = _rows(t3, series, _feasibility(curves))
    tables = _tables(ctx, rows, series, causes)
    summary = _summary(rows, series)
    cases = t3.drop_duplicates(["platform", "payload_kg"])[["platform", "payload_kg"]]
    vmp = _power_curves(ctx, points, speeds, cases)
    head_table, head_rows = _headwind(ctx, curves, t3, vmp, series)
    planner = _planner(ctx, rows, series, tables.pop("flag_note"))
    wtrends, wind_lo, wind_hi = _wind_trends(wind)
    figs = _figures(ctx, wind_lo, wind_hi)
    primary = summary[f"{series[0][0]}_{series[0][1]}"]
    edge = _calm_optimum_at_edge(ctx, t3)
    set_words = {"paper": "the paper's parameters", "realistic": "the M100-learned efficiencies"}
    phrases = []
    for ps in sets:
        h = summary.get(f"sim_{ps}", {}).get("head")
        if h is not None and h.amount != MISSING:
            obj = "the simulated mission energy" if not phrases else "it"
            phrases.append(f"{h.verb} {obj} by {h.amount} with {set_words[ps]}")
    best = primary["best"]
    head = (
        "A 5 m/s headwind at the calm-air optimal speed " + join_words(phrases) + " across "
        "platforms; the"
        if phrases
        else "The"
    )
    ctx.summarise(
        head + " simulated change (paper set) lies within the paper's published range in "
        f"{primary['n_in']} of {primary['n_compared']} platform–scenario cases"
        + (
            f", and re-optimising the speed for the scenario saves up to "
            f"{num(primary['best_saving'], 1)} % "
            f"({platform_name(best['_plat'])}, {best['_scenario_long']})."
            if best
            else "."
        )
    )
    return {
        **tables,
        "edge": edge,
        "planner": planner,
        "head_table": head_table,
        "head_rows": head_rows,
        "summary": summary,
        "series": series,
        "wtrends": wtrends,
        "figs": figs,
        "set_names": SET_NAMES,
        "span": span,
    }


SECTION = Section(
    key="exp3_environment",
    title="Experiment 3: environmental effects",
    order=60,
    template="sections/exp3_environment.html.j2",
    build=build,
    inputs=_inputs,
)
