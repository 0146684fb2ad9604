"""Experiment 1 section: held-out validation of the MuJoCo model on the real M100 flights.

Two validation modes (planning: what a planner knows before take-off; replay: the logged timing
and wind), the baselines on the same flights and the issue-16 targets, the calibration, the
shape of the power, the peer models and Choi's Eqs. (3)-(9), what limits the accuracy, and the
sensitivity to the physics variant and the temperature model. Every number is computed here from
``results/exp1/``, ``data/processed/flight_summary.csv`` and the paper's values
(``workflow/resources/paper_values.yaml``); the builders are in :mod:`._exp1_parts`.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.models.peers import peer_notes
from sim.reporting.formatting import Column, fixed, integer, join_words, num, pct, plural
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections import _exp1_parts as parts
from sim.reporting.sections._common import (
    PAPER_VALUES,
    PEER_NAMES,
    read_paper_values,
    results_path,
)

TABLE2_COLUMNS = (
    "payload_g",
    "n",
    "mape_pct",
    "mape_ci_lo",
    "mape_ci_hi",
    "mean_real_wh",
    "mean_sim_wh",
    "paired_p",
    "tost_margin_wh",
    "tost_p",
    "tost_verdict",
)
PEER_COLUMNS = ("model", "kind", "n", "mape_all_pct")
FLIGHT_COLUMNS = (
    "flight",
    "payload_g",
    "fold",
    "energy_real_wh",
    "energy_sim_wh",
    "error_pct",
    "wind_speed_ms",
    "real_cruise_wh",
    "sim_cruise_wh",
)
BASELINE_COLUMNS = ("mode", "baseline", "flight_set", "payload", "n", "mape_pct")
SHAPE_COLUMNS = (
    "phase",
    "payload_g",
    "speed_ms",
    "n",
    "airspeed_median_ms",
    "real_median_w",
    "error_pct",
    "mode",
)
VARIANT_COLUMNS = ("variant", "fit_figure_of_merit", "fit_power_rms_pct", "fit_at_bound")
SENSITIVITY_COLUMNS = ("analysis", "value", "payload", "n", "mape_pct", "mean_error_pct")
SUMMARY_COLUMNS = ("flight", "kind", "payload_g")
#: Rows of Choi's Eqs. (3)-(9) in peer_models.csv (``kind``): as the paper uses them (cruise
#: energy against whole flights), with the replay's simulated non-cruise energy added (the fair
#: comparison with whole flights), and against the measured cruise energy alone.
EQ_KINDS = {
    "paper": "cruise only, against whole flights",
    "paper + simulated non-cruise": "+ simulated non-cruise energy, against whole flights",
    "paper vs measured cruise": "against the measured cruise energy",
}
FIGURES = (
    ("figure1", "figure1"),
    ("parity", "parity"),
    ("residuals", "residuals_vs_wind"),
    ("power_shape", "power_shape"),
)


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    out = {
        "table2": results_path(config, "exp1/table2.csv"),
        "table2_planning": results_path(config, "exp1/table2_planning.csv"),
        "paper_set": results_path(config, "exp1/table2_paper_set.csv"),
        "baselines": results_path(config, "exp1/baselines.csv"),
        "peers": results_path(config, "exp1/peer_models.csv"),
        "fit": results_path(config, "exp1/fit_parameters.csv"),
        "variants": results_path(config, "exp1/physics_variants.csv"),
        "sensitivity": results_path(config, "exp1/sensitivity.csv"),
        "shape": results_path(config, "exp1/cruise_shape.csv"),
        "flights": results_path(config, "exp1/validation_by_flight.csv"),
        "planning": results_path(config, "exp1/validation_planning.csv"),
        "summary": f"{config['paths']['processed']}/flight_summary.csv",
        "paper": PAPER_VALUES,
    }
    for name, stem in FIGURES:
        out.update(figure_inputs(name, results_path(config, f"exp1/figures/{stem}")))
    return out


def _peer_payload_columns(peers: pd.DataFrame) -> list[tuple[str, float]]:
    """``mape_<p>g_pct`` columns present, sorted by payload."""
    found = []
    for c in peers.columns:
        m = re.fullmatch(r"mape_(\d+(?:\.\d+)?)g_pct", c)
        if m:
            found.append((c, float(m.group(1))))
    return sorted(found, key=lambda t: t[1])


def _peer_table(ctx: BuildContext, peers: pd.DataFrame) -> dict[str, Any]:
    """The peer comparison table and the MAPEs the text quotes."""
    pay_cols = _peer_payload_columns(peers)
    peer_rows = []
    for _, r in peers.iterrows():
        kind = str(r["kind"])
        name = PEER_NAMES.get(str(r["model"]), str(r["model"]))
        if kind in EQ_KINDS:
            name, kind = f"Choi 2026 Eqs. (3)–(9), {EQ_KINDS[kind]}", "equations"
        row = {"model": name, "kind": "peer" if kind.startswith("peer") else kind, "n": r["n"]}
        row["all"] = r["mape_all_pct"]
        for col, _p in pay_cols:
            row[col] = r[col]
        peer_rows.append(row)
    peer_table = ctx.table(
        "tab:exp1-peers",
        "MAPE of this work's replay, of Choi's Eqs. (3)–(9) with the M100's values, of five "
        "peer energy models (each fitted on the same training folds and evaluated on the "
        "held-out flights) and of the empirical floor (each flight predicted by the mean of its "
        "repeat flights), against the measured energy of the whole flight.",
        [
            Column("model", "Model", numeric=False),
            Column("kind", "Kind", numeric=False),
            Column("n", "Flights", fmt=integer),
            Column("all", "All", "%", fixed(2), group="MAPE"),
            *(Column(c, f"{num(p, 0)} g", "%", fixed(2), group="MAPE") for c, p in pay_cols),
        ],
        peer_rows,
        notes="Eqs. (3)–(9) give the energy of cruise only (Eq. 9 over the flight's path at the "
        "programmed speed): compared with whole flights as the paper does, with the replay's "
        "simulated non-cruise energy added, and with the measured cruise energy (text). – : no "
        "flight of that payload in the model's evaluation set.",
    )
    kinds = peers["kind"].astype(str)
    peer_only = peers[kinds.str.startswith("peer")]
    peers_fin = peer_only[pd.to_numeric(peer_only["mape_all_pct"], errors="coerce").notna()]
    best_peer = (
        peers_fin.loc[pd.to_numeric(peers_fin["mape_all_pct"]).idxmin()] if len(peers_fin) else None
    )

    def of(kind: str) -> float:
        sel = peers.loc[kinds == kind, "mape_all_pct"]
        return float(sel.iloc[0]) if len(sel) else float("nan")

    mape_ours = of("simulator")
    fair, cruise = of("paper + simulated non-cruise"), of("paper vs measured cruise")
    return {
        "eq_fair": fair if np.isfinite(fair) else None,
        "eq_cruise": cruise if np.isfinite(cruise) else None,
        "peer_table": peer_table,
        "best_peer": best_peer,
        "best_peer_name": PEER_NAMES.get(str(best_peer["model"]), str(best_peer["model"]))
        if best_peer is not None
        else "",
        "n_better": int((pd.to_numeric(peers_fin["mape_all_pct"]) < mape_ours).sum()),
        "n_peers": len(peers_fin),
        "mape_ours": mape_ours,
        "mape_paper_eq": of("paper"),
        "mape_floor": of("floor"),
    }


def peer_sources_table(ctx: BuildContext) -> Any:
    """Table of the peers' provenance (:func:`sim.models.peers.peer_notes`): per model the
    implemented variant, the verdict (weakest status of its equations and constants) and the
    items marked "as read, unconfirmed". Data from the peer modules, not from results."""
    rows = [
        {
            "model": PEER_NAMES.get(str(r["model"]), str(r["model"])),
            "variant": r["variant"],
            "verdict": r["verdict"],
            "note": r["note"],
        }
        for _, r in peer_notes().iterrows()
    ]
    return ctx.table(
        "tab:exp1-peer-sources",
        "Where the peer models' equations and constants were checked. None of the originals "
        "could be read in full offline; 'confirmed from an implementation' means read in public "
        "code that reproduces the publication (sources in sim/models/peers/README.md).",
        [
            Column("model", "Model", numeric=False),
            Column("variant", "Variant", numeric=False),
            Column("verdict", "Verdict", numeric=False),
            Column("note", "Notes", numeric=False),
        ],
        rows,
        css_class="small",
        notes="Verdict: the weakest status among the model's equations and constants.",
    )


def _figures(ctx: BuildContext, n_flights: int, tol: float) -> dict[str, Any]:
    return {
        "power_shape": ctx.figure(
            "fig:exp1-power-shape",
            "power_shape",
            "Measured and model electrical power (W; median and interquartile range over the "
            "bin's samples) per hover bin and cruise bin (programmed speed), one panel per "
            "payload, for the held-out flights in the replay mode (every mode and the "
            f"±{num(tol, 0)} % target: {ctx.ref('tab:exp1-shape')}).",
        ),
        "figure1": ctx.figure(
            "fig:exp1-figure1",
            "figure1",
            f"{ctx.paper_ref('Figure', 1, cap=True)} regenerated: energy per flight (Wh) against "
            "programmed cruise speed (m/s), one panel per payload: each measured flight and its "
            "held-out replay (points), the measured mean ± SD and the simulated mean per speed "
            "(lines).",
        ),
        "parity": ctx.figure(
            "fig:exp1-parity",
            "parity",
            f"Simulated against measured energy per flight (Wh) for the {integer(n_flights)} "
            "held-out replays, by payload; the diagonal is perfect agreement, the band ±5 %.",
        ),
        "residuals": ctx.figure(
            "fig:exp1-residuals",
            "residuals",
            "Percentage error of the replay per flight, (simulated − measured)/measured × 100, "
            "against the flight's mean wind speed (m/s), altitude (m) and programmed speed (m/s).",
        ),
    }


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables, figures and generated sentences of the Experiment 1 section."""
    t2 = ctx.csv("table2", TABLE2_COLUMNS)
    t2p = ctx.csv("table2_planning", (*TABLE2_COLUMNS, "mode"))
    base = ctx.csv("baselines", BASELINE_COLUMNS)
    peers = ctx.csv("peers", PEER_COLUMNS)
    fit = ctx.csv("fit", ("fold", "physics"))
    variants = ctx.csv("variants", VARIANT_COLUMNS)
    sens = ctx.csv("sensitivity", SENSITIVITY_COLUMNS)
    shape = ctx.csv("shape", SHAPE_COLUMNS)
    flights = ctx.csv("flights", FLIGHT_COLUMNS, min_rows=3)
    planning = ctx.csv("planning", (*FLIGHT_COLUMNS, "mode"), min_rows=3)
    summary = ctx.csv("summary", SUMMARY_COLUMNS)
    paper = read_paper_values(ctx.path("paper"), ("table2", "table2_ref"))
    paper_t2 = {float(k): v for k, v in paper["table2"].items()}
    cfg = ctx.config.get("exp1", {})
    try:
        targets = ctx.config["report"]["targets"]
        fit_cfg = cfg["fit"]
    except KeyError as exc:
        raise ReportInputError(
            f"configuration lacks {exc.args[0]!r} (report.targets, exp1.fit)"
        ) from exc

    frames = {"replay": flights}
    for m in ("plan", "plan_calm"):
        frames[m] = planning[planning["mode"].astype(str) == m]
        if frames[m].empty:
            raise ReportInputError(f"{ctx.path('planning')}: no flights of mode {m!r}")

    # --- calibration, accuracy, tests ---------------------------------------------------------
    fit_table, fit_stats = parts.fit_table(
        ctx, fit, variants, fit_cfg, float(targets["strong_correlation"])
    )
    modes = parts.mode_tables(ctx, t2, t2p)
    accuracy = parts.accuracy_table(ctx, modes, paper_t2)
    paper_set_table, paper_set = parts.paper_set_table(
        ctx, ctx.csv("paper_set", ("mode", "flight_set", "payload_g", "n", "mape_pct")), paper_t2
    )
    diffs = {
        m: parts.paired_differences(ctx, "flights" if m == "replay" else "planning", frames[m], m)
        for m in parts.MODES
    }
    tests_table, tests = parts.tests_table(ctx, modes, diffs)
    reading = parts.paper_n_reading(summary, paper_t2)
    overall = {m: modes[m][modes[m]["_label"] == "all"] for m in parts.MODES}
    overall = {m: (o.iloc[0] if len(o) else None) for m, o in overall.items()}
    if overall["replay"] is None or overall["plan"] is None:
        raise ReportInputError(f"{ctx.path('table2')}: no 'all' row")

    # --- baselines and targets ------------------------------------------------------------
    base_table, targets_out = parts.baselines_table(ctx, base, targets)
    shape_table, shape_stats = parts.shape_table(ctx, shape, float(targets["power_shape_pct"]))

    # --- peers and the equations ------------------------------------------------------------
    peer = _peer_table(ctx, peers)
    sources_table = peer_sources_table(ctx)
    share = parts.cruise_share(flights)

    # --- limits and sensitivity --------------------------------------------------------------
    wind_table, wind = parts.wind_residuals(ctx, frames)
    sens_table, sens_stats = parts.sensitivity_table(
        ctx, sens, variants, str(fit_cfg.get("physics", ""))
    )
    figs = _figures(ctx, int(overall["replay"]["n"]), float(targets["power_shape_pct"]))

    err = pd.to_numeric(flights["error_pct"], errors="coerce")
    signed = {
        "mean": float(err.mean()),
        "sd": float(err.std(ddof=1)),
        "abs_max": float(err.abs().max()),
        "n": int(err.notna().sum()),
        "n_over_5": int((err.abs() > 5).sum()),
    }
    signed["over_5_text"] = plural(signed["n_over_5"], "flight misses", "flights miss")
    worst = flights.loc[err.abs().idxmax()]
    paper_mapes = [float(v["mape_pct"]) for v in paper_t2.values()]
    plan_o, calm_o, rep_o = overall["plan"], overall["plan_calm"], overall["replay"]

    ctx.summarise(
        f"On the real M100 flights, held out from the calibration "
        f"({plural(fit_stats['n_folds'], 'fold')}), the MuJoCo model predicts the energy of "
        f"{integer(rep_o['n'])} route flights from what a planner knows (route, programmed speed, "
        f"altitude and payload, mean wind) with a MAPE of {pct(plan_o['mape_pct'], 2)}, and "
        f"from the logged timing with {pct(rep_o['mape_pct'], 2)}, against "
        f"{num(min(paper_mapes), 2)}–{pct(max(paper_mapes), 2)} in "
        f"{ctx.paper_ref('Table', 2)} and an empirical floor of "
        f"{pct(peer['mape_floor'], 2)}; Choi's Eqs. (3)–(9), which give cruise energy only, "
        f"miss these whole flights by {pct(peer['mape_paper_eq'], 1)}"
        + (
            f" ({pct(peer['eq_fair'], 1)} with the simulated non-cruise energy added)."
            if peer["eq_fair"] is not None
            else "."
        )
    )
    return {
        "cfg": cfg,
        "fit_table": fit_table,
        "fit": fit_stats,
        "accuracy": accuracy,
        "tests_table": tests_table,
        "tests": tests,
        "reading": reading,
        "paper_set_table": paper_set_table,
        "paper_set": paper_set,
        "overall": overall,
        "plan_o": plan_o,
        "calm_o": calm_o,
        "rep_o": rep_o,
        "paper_sd_lo": min(float(v["sd_wh"]) for v in paper_t2.values()),
        "paper_sd_hi": max(float(v["sd_wh"]) for v in paper_t2.values()),
        "paper_mape_lo": min(paper_mapes),
        "paper_mape_hi": max(paper_mapes),
        "paper_ref_t2": paper["table2_ref"],
        "base_table": base_table,
        "targets": targets_out,
        "shape_table": shape_table,
        "shape": shape_stats,
        "peer": peer,
        "sources_table": sources_table,
        "share": share,
        "wind_table": wind_table,
        "wind": wind,
        "sens_table": sens_table,
        "sens": sens_stats,
        "signed": signed,
        "worst": worst,
        "figs": figs,
        "margin_pct": cfg.get("stats", {}).get("tost_margin_pct"),
        "mode_words": parts.MODE_WORDS,
        "join_words": join_words,
    }


SECTION = Section(
    key="exp1_validation",
    title="Experiment 1: validation against the real flights",
    order=30,
    template="sections/exp1_validation.html.j2",
    build=build,
    inputs=_inputs,
)
