"""Builders of the Experiment 1 section (not a section: the leading underscore keeps it out of
discovery). Each function turns one result file of ``results/exp1/`` into a numbered table and
the numbers its sentences quote; :mod:`sim.reporting.sections.exp1_validation` calls them.

Nothing here computes physics: the statistics are of the result files (MAPE comparisons,
least-squares slopes of residuals, the power of the paired t-test that was run).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.experiments.exp1.calibration import PHYSICS_VARIANTS
from sim.experiments.exp1.tables import _MODE_LABEL as MODE_LABEL
from sim.reporting.formatting import MISSING, Column, fixed, integer, num, plural
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext
from sim.reporting.sections._common import as_bool, interval, linear_trend, p_value

#: Validation modes in the order the report shows them (config ``exp1.modes``).
MODES: tuple[str, ...] = ("plan", "plan_calm", "replay")
MODE_WORDS: dict[str, str] = {
    "plan": "plan (mean wind)",
    "plan_calm": "plan (calm)",
    "replay": "replay",
}
ALPHA = 0.05  # the conventional significance level the paper uses for its t-test (sec. 3.1.2)
POWER = 0.80  # the power at which the detectable bias is stated
MIN_N_TESTS = 3  # rows with fewer flights have no tests (sim.analysis.stats.table2)
#: Phases whose mean power is compared per flight (``real_<phase>_wh`` / ``_s`` columns of the
#: validation files); the two hover phases are pooled.
POWER_PHASES: dict[str, tuple[str, ...]] = {
    "take-off": ("takeoff",),
    "hover": ("hover_start", "hover_end"),
    "cruise": ("cruise",),
    "landing": ("landing",),
}
#: Baselines of baselines.csv other than the simulator's rows (whose labels are
#: sim.experiments.exp1.tables' mode labels): label prefix -> short name.
BASELINE_PREFIXES: dict[str, str] = {
    "duration x payload regression": "duration × payload regression",
    "mission regression": "mission regression",
    "condition mean, leave-one-out": "condition-mean floor (leave-one-out)",
    "condition mean, true-mean estimate": "condition-mean floor (true-mean estimate)",
    "Choi 2026 Table 2": "the paper's Table 2 (its flights and simulator)",
}
FLOOR_LOO = "condition-mean floor (leave-one-out)"
REGRESSION = "duration × payload regression"


def payload_key(value: Any) -> float | None:
    """A payload cell as grams (``"all"`` and blanks: None)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def payload_label(value: Any) -> str:
    p = payload_key(value)
    return "all" if p is None else num(p, 0)


def _payload_order(values: Sequence[Any]) -> list[str]:
    keys = {payload_label(v) for v in values}
    grams = sorted((k for k in keys if k != "all"), key=float)
    return grams + (["all"] if "all" in keys else [])


# --- accuracy per payload and mode ----------------------------------------------------------


def mode_tables(
    ctx: BuildContext, replay: pd.DataFrame, planning: pd.DataFrame
) -> dict[str, pd.DataFrame]:
    """Table 2 of every validation mode, keyed by mode, with a ``_label`` payload column."""
    out = {"replay": replay.assign(mode="replay")}
    for mode, g in planning.groupby(planning["mode"].astype(str), sort=False):
        out[mode] = g
    missing = [m for m in MODES if m not in out]
    if missing:
        raise ReportInputError(
            f"{ctx.path('table2_planning')}: no rows of validation mode(s) {missing}"
        )
    return {m: out[m].assign(_label=out[m]["payload_g"].map(payload_label)) for m in MODES}


def accuracy_table(
    ctx: BuildContext, modes: Mapping[str, pd.DataFrame], paper_t2: Mapping[float, Any]
) -> Any:
    """MAPE per payload in every mode beside the paper's Table 2."""
    labels = _payload_order(modes["replay"]["payload_g"])
    rows = []
    for lab in labels:
        row: dict[str, Any] = {"payload": lab}
        for m in MODES:
            r = modes[m][modes[m]["_label"] == lab]
            r = r.iloc[0] if len(r) else None
            row[f"mape_{m}"] = (
                interval(r["mape_pct"], r["mape_ci_lo"], r["mape_ci_hi"], 2)
                if r is not None
                else MISSING
            )
            if m == "replay":
                row["n"] = r["n"] if r is not None else float("nan")
        pv = paper_t2.get(payload_key(lab)) if lab != "all" else None
        row["paper_n"] = pv["n"] if pv else float("nan")
        row["paper_mape"] = pv["mape_pct"] if pv else float("nan")
        rows.append(row)
    ours = "This work, held-out: MAPE (95 % CI)"
    return ctx.table(
        "tab:exp1-table2",
        f"{ctx.paper_ref('Table', 2, cap=True)} done on held-out predictions: mean absolute "
        "percentage error (MAPE, Eq. 2) of the energy per route flight in the three validation "
        "modes, with 95 % bootstrap intervals, beside the paper's values.",
        [
            Column("payload", "Payload", "g", numeric=False),
            Column("n", "n", fmt=integer, group=ours),
            *(Column(f"mape_{m}", MODE_WORDS[m], "%", group=ours) for m in MODES),
            Column("paper_n", "n", fmt=integer, group=ctx.paper_ref("Table", 2, cap=True)),
            Column("paper_mape", "MAPE", "%", fixed(2), group=ctx.paper_ref("Table", 2, cap=True)),
        ],
        rows,
        notes="plan: programmed route, speed, altitude and payload, the autopilot's timing "
        "learned on the training folds, the flight's mean wind; plan (calm): the same in calm "
        "air; replay: the logged timing and mean wind. – : not given.",
    )


def paired_differences(
    ctx: BuildContext, name: str, frame: pd.DataFrame, mode: str
) -> pd.DataFrame:
    """Per flight of ``mode``: payload label and the paired difference simulated − measured."""
    sim = pd.to_numeric(frame["energy_sim_wh"], errors="coerce")
    real = pd.to_numeric(frame["energy_real_wh"], errors="coerce")
    ok = np.isfinite(sim) & np.isfinite(real)
    if not ok.any():
        raise ReportInputError(f"{ctx.path(name)}: no finite simulated energy in mode {mode!r}")
    return pd.DataFrame(
        {
            "payload": frame.loc[ok, "payload_g"].map(payload_label),
            "diff": (sim - real)[ok],
            "real": real[ok],
        }
    )


def detectable_bias(sd_diff: float, n: int, alpha: float = ALPHA, power: float = POWER) -> float:
    """Smallest mean difference (units of ``sd_diff``) that the two-sided paired t-test on ``n``
    pairs detects with probability ``power`` at level ``alpha`` (noncentral t, statsmodels)."""
    if n < 2 or not math.isfinite(sd_diff) or sd_diff <= 0.0:
        return float("nan")
    from statsmodels.stats.power import TTestPower

    d = TTestPower().solve_power(
        effect_size=None, nobs=n, alpha=alpha, power=power, alternative="two-sided"
    )
    return float(d) * sd_diff


def tests_table(
    ctx: BuildContext,
    modes: Mapping[str, pd.DataFrame],
    diffs: Mapping[str, pd.DataFrame],
) -> tuple[Any, dict[str, Any]]:
    """The paired t-test, its power and the TOST, per mode and payload (the tests actually run)."""
    rows, power_rows = [], []
    for m in MODES:
        t2, d = modes[m], diffs[m]
        for _, r in t2.iterrows():
            lab = r["_label"]
            sub = d if lab == "all" else d[d["payload"] == lab]
            n = len(sub)
            if n < MIN_N_TESTS:
                continue
            sd = float(sub["diff"].std(ddof=1))
            bias = detectable_bias(sd, n)
            row = {
                "mode": MODE_WORDS[m] if not rows or rows[-1]["_mode"] != m else "",
                "_mode": m,
                "payload": lab,
                "n": n,
                "mean_diff": float(sub["diff"].mean()),
                "sd_diff": sd,
                "p_t": p_value(r["paired_p"]),
                "bias": bias,
                "bias_pct": 100.0 * bias / float(sub["real"].mean()),
                "margin": r["tost_margin_wh"],
                "p_tost": p_value(r["tost_p"]),
                "equiv": "yes" if str(r["tost_verdict"]) == "equivalent" else "no",
                "_equiv": str(r["tost_verdict"]) == "equivalent",
                "_p_t": float(r["paired_p"]),
            }
            rows.append(row)
            power_rows.append(row)
    if not rows:
        raise ReportInputError(
            f"{ctx.path('table2')}: no payload with {MIN_N_TESTS}+ flights to test"
        )
    signed2 = lambda v: num(v, 2, signed=True)  # noqa: E731
    table = ctx.table(
        "tab:exp1-tests",
        "The tests behind the MAPEs: paired t-test of simulated against measured energy per "
        f"flight, the bias it would detect with {num(100 * POWER, 0)} % power, and the paired "
        "equivalence test (TOST), per validation mode and payload.",
        [
            Column("mode", "Mode", numeric=False, css_class="nowrap"),
            Column("payload", "Payload", "g", numeric=False),
            Column("n", "n", fmt=integer),
            Column("mean_diff", "Mean diff.", "Wh", signed2, group="Paired differences"),
            Column("sd_diff", "SD", "Wh", fixed(2), group="Paired differences"),
            Column("p_t", "p (t)", group="Paired t-test"),
            Column("bias", "Detectable bias", "Wh", fixed(2), group="Paired t-test"),
            Column("bias_pct", "", "%", fixed(1), group="Paired t-test"),
            Column("margin", "Margin", "Wh", fixed(2), group="TOST"),
            Column("p_tost", "p", group="TOST"),
            Column("equiv", "Equivalent", numeric=False, group="TOST"),
        ],
        rows,
        css_class="small",
        notes="Mean diff.: simulated − measured energy, mean over the flights; SD: sample "
        "standard deviation of these paired differences. Detectable bias: the mean difference "
        f"the two-sided paired t-test at α = {num(ALPHA, 2)} detects with "
        f"{num(100 * POWER, 0)} % power (noncentral t with n − 1 degrees of freedom), in Wh and "
        "in % of the mean measured energy. TOST: two one-sided tests against the margin "
        "(± the configured percentage of the mean measured energy); equivalent when p < "
        f"{num(ALPHA, 2)}.",
    )
    per_payload = [r for r in rows if r["payload"] != "all"]
    stats = {
        "sd_lo": min(r["sd_diff"] for r in per_payload) if per_payload else float("nan"),
        "sd_hi": max(r["sd_diff"] for r in per_payload) if per_payload else float("nan"),
        "bias_lo": min(r["bias"] for r in per_payload) if per_payload else float("nan"),
        "bias_hi": max(r["bias"] for r in per_payload) if per_payload else float("nan"),
        "bias_pct_lo": min(r["bias_pct"] for r in per_payload) if per_payload else float("nan"),
        "bias_pct_hi": max(r["bias_pct"] for r in per_payload) if per_payload else float("nan"),
        "n_rows": len(per_payload),
        "n_equiv": sum(r["_equiv"] for r in per_payload),
        "n_t_sig": sum(r["_p_t"] < ALPHA for r in per_payload),
        "miss_pct": 100.0 * (1.0 - POWER),
        "power_pct": 100.0 * POWER,
        "alpha": ALPHA,
        "by_mode": {
            m: {
                "n": sum(r["_mode"] == m for r in per_payload),
                "n_equiv": sum(r["_equiv"] for r in per_payload if r["_mode"] == m),
            }
            for m in MODES
        },
    }
    return table, stats


def _at_label(g: pd.DataFrame, label: str, column: str) -> float:
    """``column`` of the row of payload label ``label`` in ``g`` (NaN without one)."""
    v = g.loc[g["_label"] == label, column]
    return float(v.iloc[0]) if len(v) else float("nan")


def paper_n_reading(summary: pd.DataFrame, paper_t2: Mapping[float, Any]) -> dict[str, Any]:
    """How the paper's n per payload reads on the data set: flights of each kind per payload."""
    kinds = ("route", "hover", "ground")
    rows = []
    for p_g, pv in sorted(paper_t2.items()):
        sub = summary[pd.to_numeric(summary["payload_g"], errors="coerce") == p_g]
        counts = {k: int((sub["kind"].astype(str) == k).sum()) for k in kinds}
        total = sum(counts.values())
        rows.append(
            {
                "payload": p_g,
                **counts,
                "total": total,
                "paper_n": int(pv["n"]),
                "match": total == int(pv["n"]),
            }
        )
    tabulated = {float(p) for p in paper_t2}
    pay = pd.to_numeric(summary["payload_g"], errors="coerce")
    left_out = summary[~pay.isin(tabulated)]
    return {
        "rows": rows,
        "all_match": all(r["match"] for r in rows),
        "paper_total": sum(r["paper_n"] for r in rows),
        "n_flights": len(summary),
        "left_out": [
            f"{plural(len(g), 'flight')} at {num(p, 0)} g"
            for p, g in left_out.groupby(pay[~pay.isin(tabulated)])
        ],
    }


def paper_set_table(
    ctx: BuildContext, ps: pd.DataFrame, paper_t2: Mapping[float, Any] | None = None
) -> tuple[Any, dict[str, Any]]:
    """MAPE per validation mode on the paper's flight set (route + hover + ground), without the
    ground tests, and on our route flights (table2_paper_set.csv); with ``paper_t2`` (the paper's
    Table 2 per payload) a note names the payloads whose n falls short of the paper's."""
    ps = ps.copy()
    ps["_label"] = ps["payload_g"].map(payload_label)
    sets = list(dict.fromkeys(ps["flight_set"].astype(str)))
    labels = _payload_order(ps["payload_g"])
    rows = []
    for fs in sets:
        for lab in labels:
            sel = ps[(ps["flight_set"] == fs) & (ps["_label"] == lab)]
            if sel.empty:
                continue
            row: dict[str, Any] = {"set": fs, "payload": lab, "n": sel["n"].iloc[0]}
            for m in MODES:
                r = sel[sel["mode"].astype(str) == m]
                row[f"m_{m}"] = float(r["mape_pct"].iloc[0]) if len(r) else float("nan")
            rows.append(row)
    for i, r in enumerate(rows):
        r["set_cell"] = r["set"] if i == 0 or rows[i - 1]["set"] != r["set"] else ""
    short = []
    first_rows = [r for r in rows if r["set"] == (sets[0] if sets else None)]
    for p_g, pv in sorted((paper_t2 or {}).items()):
        r = [x for x in first_rows if x["payload"] == payload_label(p_g)]
        if r and int(r[0]["n"]) < int(pv["n"]):
            n_paper, n_ours = int(pv["n"]), int(r[0]["n"])
            short.append(f"{n_paper - n_ours} of {n_paper} at {r[0]['payload']} g")
    notes = (
        "Fewer flights than the paper's n: "
        + ", ".join(short)
        + " (route flights whose log misses the take-off or the landing cannot be flown, and a "
        "reduced configuration, exp1.flights, flies a subset; left out of every mode)."
        if short
        else ""
    )
    table = ctx.table(
        "tab:exp1-paper-set",
        f"MAPE on the flight set of {ctx.paper_ref('Table', 2)} (every log at its payloads: "
        "route, hover and ground flights), without the ground tests, and on our route flights, "
        "per validation mode. Hover flights: the calibrated model on their measured states; "
        "ground flights: the calibration's ground and logger powers.",
        [
            Column("set_cell", "Flights", numeric=False),
            Column("payload", "Payload", "g", numeric=False),
            Column("n", "n", fmt=integer),
            *(Column(f"m_{m}", MODE_WORDS[m], "%", fixed(2), group="MAPE") for m in MODES),
        ],
        rows,
        notes,
        css_class="small",
    )
    first, ours = sets[0], sets[-1]

    def val(fs: str, lab: str, m: str = "plan") -> float:
        r = [x for x in rows if x["set"] == fs and x["payload"] == lab]
        return r[0][f"m_{m}"] if r else float("nan")

    return table, {
        "set": first,
        "zero": labels[0] if labels else "",
        "paper_zero": val(first, labels[0]) if labels else float("nan"),
        "second": sets[1] if len(sets) > 2 else None,
        "second_zero": val(sets[1], labels[0]) if len(sets) > 2 and labels else float("nan"),
        "ours_zero": val(ours, labels[0]) if labels else float("nan"),
    }


# --- baselines and targets --------------------------------------------------------------------


def _baseline_name(label: str) -> tuple[str, str]:
    """(short name, mode) of a baselines.csv ``baseline`` label."""
    for mode, text in MODE_LABEL.items():
        if label == text:
            return f"this work, {MODE_WORDS[mode]}", mode
    for prefix, short in BASELINE_PREFIXES.items():
        if label.startswith(prefix):
            return short, ""
    raise ReportInputError(f"baselines.csv: unknown baseline {label!r}")


def baselines_table(
    ctx: BuildContext, base: pd.DataFrame, targets: Mapping[str, float]
) -> tuple[Any, dict[str, Any]]:
    """All baselines on the same flights, and the issue-16 targets checked on them."""
    base = base.copy()
    names = [_baseline_name(str(b)) for b in base["baseline"]]
    base["_name"] = [n for n, _m in names]
    base["_mode"] = [m for _n, m in names]
    base["_label"] = base["payload"].map(payload_label)
    labels = _payload_order(base["payload"])
    rows = []
    for (fam, name, fs), g in base.groupby(["mode", "_name", "flight_set"], sort=False):
        row: dict[str, Any] = {
            "family": "replay" if fam == "replay" else "planning",
            "name": name,
            "set": str(fs),
            "_fam": str(fam),
        }
        row.update({f"p_{lab}": _at_label(g, lab, "mape_pct") for lab in labels})
        row["n"] = _at_label(g, "all", "n")
        rows.append(row)
    for i, r in enumerate(rows):
        r["family_cell"] = r["family"] if i == 0 or rows[i - 1]["family"] != r["family"] else ""
    table = ctx.table(
        "tab:exp1-baselines",
        "MAPE of the simulator and of the simplest predictors that know the same inputs, on "
        "the same flights and folds; the condition-mean floor predicts each flight by the other "
        "flights of its condition (route, programmed speed, payload, altitude).",
        [
            Column("family_cell", "Mode", numeric=False),
            Column("name", "Predictor", numeric=False),
            Column("set", "Flights", numeric=False, css_class="nowrap"),
            Column("n", "n", fmt=integer),
            *(
                Column(
                    f"p_{lab}",
                    f"{lab} g" if lab != "all" else "all",
                    "%",
                    fixed(2),
                    group="MAPE by payload",
                )
                for lab in labels
            ),
        ],
        rows,
        css_class="small",
        notes="all eligible: every route flight of the experiment; repeat groups: the flights "
        "whose condition was flown more than once (the floor needs them). The regressions are "
        "fitted on the training folds. The true-mean estimate removes the leave-one-out "
        "inflation of the floor (an estimate of the MAPE against the condition's true mean). "
        "– : not available.",
    )

    def mape_of(name: str, fs: str, lab: str) -> float:
        sel = base[(base["_name"] == name) & (base["flight_set"] == fs) & (base["_label"] == lab)]
        return float(sel["mape_pct"].iloc[0]) if len(sel) else float("nan")

    # replay: at least replay_below_regression_pct below the duration regression
    cut = float(targets["replay_below_regression_pct"])
    replay = []
    for lab in labels:
        ours = mape_of(f"this work, {MODE_WORDS['replay']}", "all eligible", lab)
        reg = mape_of(REGRESSION, "all eligible", lab)
        if np.isfinite(ours) and np.isfinite(reg) and reg > 0:
            below = 100.0 * (1.0 - ours / reg)
            replay.append(
                {"payload": lab, "ours": ours, "reg": reg, "below": below, "met": below >= cut}
            )
    # planning: at most planning_floor_factor x the condition-mean floor, per payload
    factor = float(targets["planning_floor_factor"])
    planning: dict[str, list[dict[str, Any]]] = {}
    for m in ("plan", "plan_calm"):
        planning[m] = []
        for lab in labels:
            ours = mape_of(f"this work, {MODE_WORDS[m]}", "repeat groups", lab)
            floor = mape_of(FLOOR_LOO, "repeat groups", lab)
            if np.isfinite(ours) and np.isfinite(floor) and floor > 0:
                planning[m].append(
                    {
                        "payload": lab,
                        "ours": ours,
                        "floor": floor,
                        "ratio": ours / floor,
                        "met": ours <= factor * floor,
                    }
                )
    return table, {
        "replay": replay,
        "replay_cut": cut,
        "replay_met": bool(replay) and all(r["met"] for r in replay),
        "planning": planning,
        "floor_factor": factor,
        "plan_met": bool(planning["plan"]) and all(r["met"] for r in planning["plan"]),
    }


# --- calibration ------------------------------------------------------------------------------

#: fitted parameter -> (words, unit, decimals, config bound key under exp1.fit.bounds)
FIT_PARAMS: dict[str, tuple[str, str, int, str | None]] = {
    "rotor_factor": ("rotor factor (× induced-power factor κ and blade C_d0)", "–", 3, None),
    "rotor_drag_coefficient": (
        "rotor drag coefficient c (H = c T μ)",
        "–",
        2,
        "rotor_drag_coefficient",
    ),
    "drag_area_m2": ("body drag area C_D A", "m²", 3, "drag_area_m2"),
    "package_drag_area_m2": ("parcel drag area", "m²", 3, "package_drag_area_m2"),
    "avionics_power_w": ("avionics power", "W", 1, "avionics_power_w"),
    "interference": ("", "–", 2, None),  # words and bound depend on the physics variant
}
INTERFERENCE_WORDS = {
    "wake": "wake interference strength",
    "advance_ratio": "advance-ratio slope of κ",
}
GROUND_PARAMS: dict[str, tuple[str, str, int]] = {
    "ground_power_w": ("ground power (motors idling)", "W", 1),
    "idle_power_w": ("logger power (motors off)", "W", 2),
}


def _at_bound(cell: Any) -> set[str]:
    text = "" if pd.isna(cell) else str(cell)
    return {t for t in text.split(";") if t}


def fit_table(
    ctx: BuildContext,
    fit: pd.DataFrame,
    variants: pd.DataFrame,
    fit_cfg: Mapping[str, Any],
    strong: float,
) -> tuple[Any, dict[str, Any]]:
    """Calibrated parameters: the all-flights fit with standard errors, the spread over the
    folds, the physical range, the values at a bound and the strongly correlated pairs."""
    folds = fit[pd.to_numeric(fit["fold"], errors="coerce").notna()]
    if folds.empty:
        raise ReportInputError(f"{ctx.path('fit')}: no per-fold rows")
    physics = str(fit_cfg.get("physics", folds["physics"].iloc[0]))
    primary = variants[variants["variant"].astype(str) == physics]
    if primary.empty:
        raise ReportInputError(
            f"{ctx.path('variants')}: no all-flights fit of the primary physics {physics!r}"
        )
    allf = primary.iloc[0]
    bounds = fit_cfg.get("bounds", {})
    priors = fit_cfg.get("priors") or {}
    fm_lo, fm_hi = (float(x) for x in fit_cfg["figure_of_merit"])
    at_all = _at_bound(allf.get("fit_at_bound"))
    rows = []

    def add(col: str, words: str, unit: str, dec: int, rng: str) -> None:
        v = pd.to_numeric(folds[col], errors="coerce")
        n_at = sum(col in _at_bound(c) for c in folds.get("fit_at_bound", pd.Series(dtype=str)))
        se = allf.get(f"se_{col}", float("nan"))
        est = num(allf.get(col), dec)
        rows.append(
            {
                "name": words,
                "unit": unit,
                "all": est if pd.isna(se) else f"{est} ± {num(se, dec)}",
                "folds": f"{num(v.min(), dec)}–{num(v.max(), dec)}" if len(v) > 1 else MISSING,
                "range": rng,
                "bound": ("all flights" if col in at_all else "")
                + (", " if col in at_all and n_at else "")
                + (f"{n_at} of {len(folds)} folds" if n_at else ""),
            }
        )

    for col, (words, unit, dec, key) in FIT_PARAMS.items():
        if col not in folds.columns:
            continue
        if col == "interference":
            field = PHYSICS_VARIANTS.get(physics)
            if field is None:
                continue
            words, key = INTERFERENCE_WORDS.get(physics, field.replace("_", " ")), field
        if col == "rotor_factor":
            rng = f"FM {num(fm_lo, 2)}–{num(fm_hi, 2)}"
        else:
            lo, hi = bounds[key]
            rng = f"{num(lo, dec)}–{num(hi, dec)}"
            if col in priors:
                mean, sd = priors[col]
                rng += f" (prior {num(mean, dec)} ± {num(sd, dec)})"
        add(col, words, unit, dec, rng)
    if "fit_figure_of_merit" in folds.columns:
        v = pd.to_numeric(folds["fit_figure_of_merit"], errors="coerce")
        rows.insert(
            1,
            {
                "name": "hover figure of merit FM (from the rotor factor)",
                "unit": "–",
                "all": num(allf.get("fit_figure_of_merit"), 3),
                "folds": f"{num(v.min(), 3)}–{num(v.max(), 3)}",
                "range": f"{num(fm_lo, 2)}–{num(fm_hi, 2)}",
                "bound": "",
            },
        )
    for col, (words, unit, dec) in GROUND_PARAMS.items():
        if col in folds.columns:
            v = pd.to_numeric(folds[col], errors="coerce")
            rows.append(
                {
                    "name": words,
                    "unit": unit,
                    "all": num(allf.get(col), dec),
                    "folds": f"{num(v.min(), dec)}–{num(v.max(), dec)}",
                    "range": "measured",
                    "bound": "",
                }
            )
    # strongly correlated pairs (per-fold correlation matrices)
    pairs = []
    for col in folds.columns:
        if not col.startswith("corr_"):
            continue
        r = pd.to_numeric(folds[col], errors="coerce")
        if (r.abs() > strong).any():
            a, b = col.removeprefix("corr_").split("__")
            pairs.append(
                {
                    "a": _param_words(a, physics),
                    "b": _param_words(b, physics),
                    "r": ", ".join(num(x, 2) for x in r),
                    "n_strong": int((r.abs() > strong).sum()),
                }
            )
    table = ctx.table(
        "tab:exp1-fit",
        f"Calibrated parameters (physics variant {physics.replace('_', ' ')}): the fit on all "
        f"flights with its standard error, the range over the {plural(len(folds), 'fold')} "
        "(each fitted on the flights of the other folds only), the physical range the fit is "
        "bounded to, and where a value sits on a bound.",
        [
            Column("name", "Parameter", numeric=False),
            Column("unit", "Unit", numeric=False),
            Column("all", "All flights ± SE"),
            Column("folds", "Range over folds"),
            Column("range", "Physical range", numeric=False),
            Column("bound", "At a bound", numeric=False),
        ],
        rows,
        css_class="small",
        notes="SE: from the Jacobian at the optimum (residuals in units of their scatter). "
        "The rotor factor is bounded through the hover figure of merit it implies. Ground and "
        "logger powers are the training flights' phase energy over phase time (no SE).",
    )
    at_bound_words = [_param_words(p, physics) for p in sorted(at_all)]
    return table, {
        "physics": physics.replace("_", " "),
        "n_folds": len(folds),
        "pairs": pairs,
        "strong": strong,
        "at_bound_all": at_bound_words,
        "n_train": pd.to_numeric(folds.get("n_train_flights"), errors="coerce"),
    }


def _param_words(col: str, physics: str) -> str:
    if col == "interference":
        return INTERFERENCE_WORDS.get(physics, "interference")
    words = FIT_PARAMS.get(col, (col.replace("_", " "),))[0]
    return words.split(" (")[0]


# --- power shape --------------------------------------------------------------------------


def shape_table(ctx: BuildContext, shape: pd.DataFrame, tol: float) -> tuple[Any, dict[str, Any]]:
    """Median measured vs model power per cruise (payload, speed) bin and hover bin, per mode,
    and how many bins meet the ±tol % target."""
    shape = shape.copy()
    shape["_speed"] = pd.to_numeric(shape["speed_ms"], errors="coerce")
    keys = ["phase", "payload_g", "_speed"]
    first = shape[shape["mode"].astype(str) == shape["mode"].astype(str).iloc[0]]
    rows = []
    for _, r in first.sort_values(keys, na_position="first").iterrows():
        sel = shape[
            (shape["phase"] == r["phase"])
            & (shape["payload_g"] == r["payload_g"])
            & ((shape["_speed"] == r["_speed"]) | (shape["_speed"].isna() & pd.isna(r["_speed"])))
        ]
        row = {
            "phase": str(r["phase"]),
            "payload": r["payload_g"],
            "speed": r["_speed"],
            "n": r["n"],
            "air": r["airspeed_median_ms"],
            "real": r["real_median_w"],
        }
        for m in MODES:
            e = sel.loc[sel["mode"].astype(str) == m, "error_pct"]
            row[f"err_{m}"] = float(e.iloc[0]) if len(e) else float("nan")
        rows.append(row)
    signed = lambda v: num(v, 1, signed=True)  # noqa: E731
    table = ctx.table(
        "tab:exp1-shape",
        "Shape of the power: median measured electrical power per cruise bin (payload, "
        "programmed speed) and hover bin (payload) of the held-out flights, and the error of "
        f"the model's median power in each validation mode (target ±{num(tol, 0)} %).",
        [
            Column("phase", "Phase", numeric=False),
            Column("payload", "Payload", "g", fixed(0)),
            Column("speed", "Speed", "m/s", fixed(0)),
            Column("n", "Flights", fmt=integer),
            Column("air", "Airspeed", "m/s", fixed(1)),
            Column("real", "Measured", "W", fixed(0)),
            *(Column(f"err_{m}", MODE_WORDS[m], "%", signed, group="Model error") for m in MODES),
        ],
        rows,
        css_class="small",
        notes="Airspeed: median over the bin's samples (hover: the wind speed). – : hover bins "
        "have no programmed speed.",
    )
    met = {}
    for m in MODES:
        for phase in ("cruise", "hover"):
            errs = [r[f"err_{m}"] for r in rows if r["phase"] == phase]
            met[(m, phase)] = {
                "n": len(errs),
                "met": sum(abs(e) <= tol for e in errs if np.isfinite(e)),
                "worst": max((abs(e) for e in errs if np.isfinite(e)), default=float("nan")),
            }
    return table, {
        "tol": tol,
        "met": {f"{m}_{ph}": v for (m, ph), v in met.items()},
        "all_met": {
            m: all(met[(m, ph)]["met"] == met[(m, ph)]["n"] for ph in ("cruise", "hover"))
            for m in MODES
        },
    }


# --- sensitivity --------------------------------------------------------------------------


def sensitivity_table(
    ctx: BuildContext, sens: pd.DataFrame, variants: pd.DataFrame, physics: str
) -> tuple[Any, dict[str, Any]]:
    """Held-out state-replay MAPE per physics variant and temperature model."""
    sens = sens.copy()
    sens["_label"] = sens["payload"].map(payload_label)
    labels = _payload_order(sens["payload"])
    rows = []
    for (analysis, value), g in sens.groupby(["analysis", "value"], sort=False):
        name = str(value).replace("_", " ")
        primary = analysis == "physics" and str(value) == physics
        row: dict[str, Any] = {
            "analysis": "physics variant" if analysis == "physics" else "temperature",
            "value": name + (" (primary)" if primary else ""),
            "_name": name,
            "_primary": primary,
            "_analysis": str(analysis),
            "_value": str(value),
        }
        row.update({f"p_{lab}": _at_label(g, lab, "mape_pct") for lab in labels})
        row["bias"] = _at_label(g, "all", "mean_error_pct")
        var = (
            variants[variants["variant"].astype(str) == str(value)]
            if analysis == "physics"
            else None
        )
        row["rms"] = (
            float(var["fit_power_rms_pct"].iloc[0])
            if var is not None and len(var) and "fit_power_rms_pct" in var
            else float("nan")
        )
        row["at_bound"] = (
            ", ".join(
                _param_words(p, str(value)) for p in sorted(_at_bound(var["fit_at_bound"].iloc[0]))
            )
            if var is not None and len(var) and "fit_at_bound" in var
            else ""
        ) or ("none" if var is not None and len(var) else MISSING)
        rows.append(row)
    for i, r in enumerate(rows):
        r["analysis_cell"] = (
            r["analysis"] if i == 0 or rows[i - 1]["analysis"] != r["analysis"] else ""
        )
    signed = lambda v: num(v, 2, signed=True)  # noqa: E731
    table = ctx.table(
        "tab:exp1-sensitivity",
        "What the calibration depends on: each physics variant and temperature model calibrated "
        "fold by fold, and the held-out flights' airborne energy predicted on their measured "
        "states (state replay); beside it, each variant's fit on all flights.",
        [
            Column("analysis_cell", "Alternative", numeric=False),
            Column("value", "", numeric=False, css_class="nowrap"),
            *(
                Column(
                    f"p_{lab}",
                    f"{lab} g" if lab != "all" else "all",
                    "%",
                    fixed(2),
                    group="State-replay MAPE",
                )
                for lab in labels
            ),
            Column("bias", "Mean error", "%", signed),
            Column("rms", "Fit RMS", "%", fixed(2), group="All-flights fit"),
            Column("at_bound", "At a bound", numeric=False, group="All-flights fit"),
        ],
        rows,
        css_class="small",
        notes="State replay: the quasi-steady model of the same physics on each flight's "
        "measured states, so the differences between rows matter, not their level. Mean "
        "error: signed, all flights. Fit RMS: RMS power residual of the all-flights fit. "
        "– : not fitted separately.",
    )
    phys = [r for r in rows if r["_analysis"] == "physics"]
    best = min(phys, key=lambda r: r["p_all"]) if phys and "p_all" in phys[0] else None
    prim = next((r for r in phys if r["_primary"]), None)
    clim = [r for r in rows if r["_analysis"] == "climate"]
    return table, {
        "best": best,
        "primary": prim,
        "spread": (
            max(r["p_all"] for r in phys) - min(r["p_all"] for r in phys) if phys else float("nan")
        ),
        "climate": clim,
    }


# --- what limits the accuracy -----------------------------------------------------------------


def phase_power_residuals(frame: pd.DataFrame, phases: Sequence[str]) -> pd.Series:
    """Per flight: 100 (simulated / measured mean power − 1) over the pooled ``phases``."""

    def total(prefix: str, unit: str) -> pd.Series:
        cols = [f"{prefix}_{ph}_{unit}" for ph in phases]
        return frame[cols].apply(pd.to_numeric, errors="coerce").sum(axis=1, min_count=len(cols))

    p_real = total("real", "wh") / total("real", "s")
    p_sim = total("sim", "wh") / total("sim", "s")
    return 100.0 * (p_sim / p_real - 1.0)


def wind_residuals(
    ctx: BuildContext, frames: Mapping[str, pd.DataFrame]
) -> tuple[Any, dict[str, Any]]:
    """Slope of each phase's mean-power residual (and of the flight energy error) against the
    flight's mean wind speed, per validation mode."""
    rows = []
    slopes: dict[str, dict[str, dict[str, float]]] = {}
    for phase, parts in (*POWER_PHASES.items(), ("whole flight (energy)", ())):
        row: dict[str, Any] = {"phase": phase}
        for m in MODES:
            f = frames[m]
            if "sim_success" in f.columns:
                f = f[as_bool(f["sim_success"])]
            needed = [f"{w}_{ph}_{u}" for ph in parts for w in ("real", "sim") for u in ("wh", "s")]
            if any(c not in f.columns for c in needed):
                row[f"s_{m}"] = float("nan")
                continue
            y = phase_power_residuals(f, parts) if parts else pd.to_numeric(f["error_pct"])
            try:
                t = linear_trend(f["wind_speed_ms"], y)
            except ReportInputError:
                row[f"s_{m}"] = float("nan")
                continue
            slopes.setdefault(m, {})[phase] = t
            row[f"s_{m}"] = t["slope"]
            row[f"r_{m}"] = t["r"]
            if m == "replay":
                row["n"] = t["n"]
                row["p"] = p_value(t["p"])
        rows.append(row)
    for r in rows:
        r.setdefault("n", float("nan"))
        r.setdefault("p", MISSING)
    signed = lambda v: num(v, 2, signed=True)  # noqa: E731
    table = ctx.table(
        "tab:exp1-wind",
        "Least-squares slope of the residual against the flight's mean wind speed, in "
        "percentage points per m/s: per phase the residual of the mean electrical power "
        "(simulated / measured − 1), and the error of the flight's energy, per validation mode.",
        [
            Column("phase", "Phase", numeric=False),
            Column("n", "Flights", fmt=integer),
            *(Column(f"s_{m}", MODE_WORDS[m], "pp per m/s", signed, group="Slope") for m in MODES),
            Column("p", "p (replay)"),
        ],
        rows,
        notes="p: two-sided p-value of the replay slope (Pearson r). The hover phases before "
        "and after cruise are pooled.",
    )
    phase_slopes = {
        m: [t["slope"] for ph, t in slopes.get(m, {}).items() if ph in POWER_PHASES] for m in MODES
    }
    return table, {
        "slopes": slopes,
        "replay": slopes.get("replay", {}),
        "all_negative": {m: bool(v) and all(s < 0 for s in v) for m, v in phase_slopes.items()},
        "lo": {m: min(v) if v else float("nan") for m, v in phase_slopes.items()},
        "hi": {m: max(v) if v else float("nan") for m, v in phase_slopes.items()},
        "n_phases": len(POWER_PHASES),
    }


def cruise_share(flights: pd.DataFrame) -> dict[str, float]:
    """Share of the measured energy of each flight spent in cruise (the part Eqs. (3)-(9) model)."""
    share = (
        100.0
        * pd.to_numeric(flights["real_cruise_wh"], errors="coerce")
        / pd.to_numeric(flights["energy_real_wh"], errors="coerce")
    )
    share = share[np.isfinite(share)]
    return {
        "mean": float(share.mean()),
        "lo": float(share.min()),
        "hi": float(share.max()),
        "n": len(share),
    }
