"""Experiment 1 section: held-out validation of the MuJoCo replay on the real M100 flights.

Every number is computed here from ``results/exp1/`` (Table 2, peer models, fitted parameters,
per-flight validation) and the paper's Table 2 from ``workflow/resources/paper_values.yaml``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.models.peers import peer_notes
from sim.reporting.formatting import (
    MISSING,
    Column,
    fixed,
    integer,
    join_words,
    num,
    pct,
    plural,
    qty,
)
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._common import (
    PAPER_VALUES,
    PEER_NAMES,
    as_bool,
    interval,
    linear_trend,
    p_value,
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
    "sd_real_wh",
    "paired_p",
    "tost_margin_wh",
    "tost_p",
    "tost_verdict",
)
PEER_COLUMNS = ("model", "kind", "n", "mape_all_pct")
FLIGHT_COLUMNS = ("flight", "payload_g", "fold", "energy_real_wh", "energy_sim_wh", "error_pct")
#: Fitted parameters of the calibration (fit_parameters.csv column -> (name, unit, decimals)).
FIT_PARAMS: dict[str, tuple[str, str, int]] = {
    "extra_mass_kg": ("extra mass (effective, beyond the platform file)", "kg", 3),
    "rotor_factor": ("rotor factor (× induced-power factor κ and blade Cd0)", "–", 3),
    "cda_factor": ("airframe drag-area factor", "–", 2),
    "payload_cda_m2_per_kg": ("payload drag area per kg of payload", "m²/kg", 4),
    "ground_power_w": ("ground (motors idling) power", "W", 1),
    "idle_power_w": ("motors-off logger power", "W", 2),
    "fit_rmse_w": ("RMS power residual of the fit (training states)", "W", 1),
    "n_train_flights": ("training flights per fold", "–", 1),
}
ALPHA = 0.05  # the conventional significance level the paper uses for its t-test (sec. 3.1.2)
MIN_N_TESTS = 3  # rows with fewer flights have no tests (sim.analysis.stats.table2)
FIGURES = (
    ("figure1", "figure1"),
    ("parity", "parity"),
    ("residuals", "residuals_vs_wind"),
)


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    out = {
        "table2": results_path(config, "exp1/table2.csv"),
        "peers": results_path(config, "exp1/peer_models.csv"),
        "fit": results_path(config, "exp1/fit_parameters.csv"),
        "flights": results_path(config, "exp1/validation_by_flight.csv"),
        "paper": PAPER_VALUES,
    }
    for name, stem in FIGURES:
        out.update(figure_inputs(name, results_path(config, f"exp1/figures/{stem}")))
    return out


def _payload_key(value: Any) -> float | None:
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def _peer_payload_columns(peers: pd.DataFrame) -> list[tuple[str, float]]:
    """``mape_<p>g_pct`` columns present, sorted by payload."""
    found = []
    for c in peers.columns:
        m = re.fullmatch(r"mape_(\d+(?:\.\d+)?)g_pct", c)
        if m:
            found.append((c, float(m.group(1))))
    return sorted(found, key=lambda t: t[1])


def _fit_table(ctx: BuildContext, fit: pd.DataFrame) -> tuple[Any, int]:
    folds = fit[pd.to_numeric(fit["fold"], errors="coerce").notna()]
    if folds.empty:
        raise ReportInputError(f"{ctx.path('fit')}: no per-fold rows")
    rows = []
    for col, (name, unit, dec) in FIT_PARAMS.items():
        if col not in fit.columns:
            continue
        v = pd.to_numeric(folds[col], errors="coerce")
        rows.append(
            {
                "name": name,
                "unit": unit,
                "mean": num(v.mean(), dec),
                "sd": num(v.std(ddof=1), dec) if len(v) > 1 else MISSING,
                "min": num(v.min(), dec),
                "max": num(v.max(), dec),
            }
        )
    if not rows:
        raise ReportInputError(
            f"{ctx.path('fit')}: none of the fitted parameters {list(FIT_PARAMS)}"
        )
    table = ctx.table(
        "tab:exp1-fit",
        f"Calibrated parameters over the {plural(len(folds), 'fold')}: each fold fitted on the "
        "flights of the other folds only (mean, sample standard deviation, range over folds).",
        [
            Column("name", "Parameter", numeric=False),
            Column("unit", "Unit", numeric=False),
            Column("mean", "Mean"),
            Column("sd", "SD"),
            Column("min", "Min"),
            Column("max", "Max"),
        ],
        rows,
    )
    return table, len(folds)


def _peer_table(ctx: BuildContext, peers: pd.DataFrame) -> dict[str, Any]:
    """The peer comparison table and the MAPEs the text quotes."""
    # --- peers ---------------------------------------------------------------------------
    pay_cols = _peer_payload_columns(peers)
    peer_rows = []
    for _, r in peers.iterrows():
        kind = str(r["kind"])
        row = {
            "model": PEER_NAMES.get(str(r["model"]), str(r["model"])),
            "kind": "peer" if kind.startswith("peer") else kind,
            "n": r["n"],
        }
        row["all"] = r["mape_all_pct"]
        for col, _p in pay_cols:
            row[col] = r[col]
        peer_rows.append(row)
    peer_table = ctx.table(
        "tab:exp1-peers",
        "MAPE of this work's replay, of Choi's Eqs. (3)–(9) evaluated with the M100's values, of "
        "five peer energy models (each fitted on the same training folds and evaluated on the "
        "held-out flights) and of the empirical floor (each flight predicted by the mean of its "
        "repeat flights).",
        [
            Column("model", "Model", numeric=False),
            Column("kind", "Kind", numeric=False),
            Column("n", "Flights", fmt=integer),
            Column("all", "All", "%", fixed(2), group="MAPE"),
            *(Column(c, f"{num(p, 0)} g", "%", fixed(2), group="MAPE") for c, p in pay_cols),
        ],
        peer_rows,
        notes="– : no flight of that payload in the model's evaluation set.",
    )
    kinds = peers["kind"].astype(str)
    ours_row = peers[kinds == "simulator"]
    paper_row = peers[kinds == "paper"]
    floor_row = peers[kinds == "floor"]
    peer_only = peers[kinds.str.startswith("peer")]
    peers_fin = peer_only[pd.to_numeric(peer_only["mape_all_pct"], errors="coerce").notna()]
    best_peer = (
        peers_fin.loc[pd.to_numeric(peers_fin["mape_all_pct"]).idxmin()] if len(peers_fin) else None
    )
    mape_ours = float(ours_row["mape_all_pct"].iloc[0]) if len(ours_row) else float("nan")
    mape_paper_eq = float(paper_row["mape_all_pct"].iloc[0]) if len(paper_row) else float("nan")
    mape_floor = float(floor_row["mape_all_pct"].iloc[0]) if len(floor_row) else float("nan")
    n_better = int((pd.to_numeric(peers_fin["mape_all_pct"]) < mape_ours).sum())

    return {
        "peer_table": peer_table,
        "peers_fin": peers_fin,
        "best_peer": best_peer,
        "mape_ours": mape_ours,
        "mape_paper_eq": mape_paper_eq,
        "mape_floor": mape_floor,
        "n_better": n_better,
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
        notes="Verdict: the weakest status among the model's equations and constants.",
    )


def _residual_trends(flights: pd.DataFrame) -> dict[str, Any]:
    """Trends of the held-out error against wind, altitude and speed; the worst flight."""
    # --- limits: residual trends -------------------------------------------------------------
    ok = flights
    if "sim_success" in flights.columns:
        ok = flights[as_bool(flights["sim_success"])]
    err = pd.to_numeric(ok["error_pct"], errors="coerce")
    trends = {}
    for col, what in (
        ("wind_speed_ms", "mean wind speed"),
        ("altitude_m", "altitude"),
        ("speed_ms", "programmed speed"),
    ):
        if col in ok.columns:
            try:
                trends[col] = {"what": what, **linear_trend(ok[col], err)}
                pt = p_value(trends[col]["p"])
                trends[col]["p_text"] = pt if pt.startswith("<") else f"= {pt}"
            except ReportInputError:
                continue
    signed = {
        "mean": float(err.mean()),
        "sd": float(err.std(ddof=1)),
        "abs_max": float(err.abs().max()),
        "n": int(err.notna().sum()),
        "n_over_5": int((err.abs() > 5).sum()),
    }
    signed["over_5_text"] = plural(signed["n_over_5"], "flight misses", "flights miss")
    worst = ok.loc[err.abs().idxmax()]

    return {"trends": trends, "signed": signed, "worst": worst}


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables, figures and generated sentences of the Experiment 1 section."""
    t2 = ctx.csv("table2", TABLE2_COLUMNS)
    peers = ctx.csv("peers", PEER_COLUMNS)
    fit = ctx.csv("fit", ("fold",))
    flights = ctx.csv("flights", FLIGHT_COLUMNS, min_rows=3)
    paper = read_paper_values(ctx.path("paper"), ("table2", "table2_ref"))
    paper_t2 = {float(k): v for k, v in paper["table2"].items()}
    cfg = ctx.config.get("exp1", {})
    folds_cfg = cfg.get("folds", {})
    margin_pct = cfg.get("stats", {}).get("tost_margin_pct")

    fit_table, n_folds = _fit_table(ctx, fit)
    n_train = pd.to_numeric(
        fit.loc[pd.to_numeric(fit["fold"], errors="coerce").notna(), "n_train_flights"]
        if "n_train_flights" in fit.columns
        else pd.Series(dtype=float),
        errors="coerce",
    )

    # --- Table 2 -----------------------------------------------------------------------
    t2 = t2.copy()
    t2["_p"] = t2["payload_g"].map(_payload_key)
    rows = []
    for _, r in t2.iterrows():
        p = None if pd.isna(r["_p"]) else float(r["_p"])
        pv = paper_t2.get(p) if p is not None else None
        rows.append(
            {
                "payload": num(p, 0) if p is not None else "all",
                "n": r["n"],
                "mape": interval(r["mape_pct"], r["mape_ci_lo"], r["mape_ci_hi"], 2),
                "sd": r["sd_real_wh"],
                "p_t": p_value(r["paired_p"]),
                "p_tost": p_value(r["tost_p"]),
                "paper_n": pv["n"] if pv else float("nan"),
                "paper_mape": pv["mape_pct"] if pv else float("nan"),
                "paper_sd": pv["sd_wh"] if pv else float("nan"),
                "paper_p": pv["p_value"] if pv else float("nan"),
                "diff": (r["mape_pct"] - pv["mape_pct"]) if pv else float("nan"),
            }
        )
    ours = "This work (held-out)"
    theirs = f"Choi 2026 ({paper['table2_ref'].split(',')[-1].strip()})"
    table2 = ctx.table(
        "tab:exp1-table2",
        "Table 2 regenerated: mean absolute percentage error (MAPE, Eq. 2) of the held-out "
        "replays per payload, with its 95 % bootstrap interval, beside the paper's values "
        f"({paper['table2_ref']}).",
        [
            Column("payload", "Payload", "g", numeric=False),
            Column("n", "n", fmt=integer, group=ours),
            Column("mape", "MAPE (95 % CI)", "%", group=ours),
            Column("sd", "SD real", "Wh", fixed(1), group=ours),
            Column("p_t", "p (t)", group=ours),
            Column("p_tost", "p (TOST)", group=ours),
            Column("paper_n", "n", fmt=integer, group=theirs),
            Column("paper_mape", "MAPE", "%", fixed(2), group=theirs),
            Column("paper_sd", "SD", "Wh", fixed(1), group=theirs),
            Column("paper_p", "p", fmt=fixed(2), group=theirs),
            Column("diff", "ΔMAPE", "pp", lambda v: num(v, 2, signed=True)),
        ],
        rows,
        notes="SD real: sample standard deviation of the measured energy per flight. p (t): "
        "paired t-test of simulated against measured energy; p (TOST): paired two one-sided "
        f"tests of equivalence within ±{num(margin_pct, 0)} % of the mean measured energy. "
        "ΔMAPE: ours minus the paper's, in percentage points. – : not given / fewer than "
        f"{MIN_N_TESTS} flights.",
    )
    tested = t2[(t2["_p"].notna()) & (pd.to_numeric(t2["n"], errors="coerce") >= MIN_N_TESTS)]
    tested = tested[pd.to_numeric(tested["tost_p"], errors="coerce").notna()]
    overall = t2[t2["_p"].isna()]
    overall_row = overall.iloc[0] if len(overall) else None
    n_equiv = int((tested["tost_verdict"].astype(str) == "equivalent").sum())
    untested = t2[(t2["_p"].notna()) & ~t2.index.isin(tested.index)]
    paper_ps = [v["p_value"] for v in paper_t2.values()]
    stats = {
        "mape_lo": float(tested["mape_pct"].min()) if len(tested) else float("nan"),
        "mape_hi": float(tested["mape_pct"].max()) if len(tested) else float("nan"),
        "paper_mape_lo": min(v["mape_pct"] for v in paper_t2.values()),
        "paper_mape_hi": max(v["mape_pct"] for v in paper_t2.values()),
        "paper_p_lo": min(paper_ps),
        "paper_p_hi": max(paper_ps),
        "paper_n": sum(int(v["n"]) for v in paper_t2.values()),
        "p_t_min": p_value(pd.to_numeric(tested["paired_p"], errors="coerce").min()),
        "p_t_max": p_value(pd.to_numeric(tested["paired_p"], errors="coerce").max()),
        "p_tost_max": p_value(pd.to_numeric(tested["tost_p"], errors="coerce").max()),
        "margin_lo": float(tested["tost_margin_wh"].min()) if len(tested) else float("nan"),
        "margin_hi": float(tested["tost_margin_wh"].max()) if len(tested) else float("nan"),
        "n_tested": len(tested),
        "n_equiv": n_equiv,
        "untested": [
            f"{num(r['_p'], 0)} g ({plural(int(r['n']), 'flight')})" for _, r in untested.iterrows()
        ],
    }
    # the paper's reported SD would make the t-test unable to resolve a real difference:
    # detectable mean difference at 80 % power ~ (z_0.975 + z_0.8) sd / sqrt(n)
    from scipy import stats as sps

    z = float(sps.norm.ppf(1 - ALPHA / 2) + sps.norm.ppf(0.8))
    detect = []
    for p_g, v in sorted(paper_t2.items()):
        sub = t2[t2["_p"] == p_g]
        mean_real = float(sub["mean_real_wh"].iloc[0]) if len(sub) else float("nan")
        d = z * float(v["sd_wh"]) / np.sqrt(float(v["n"]))
        detect.append(
            {"payload": p_g, "d_wh": d, "d_pct": 100 * d / mean_real if mean_real else np.nan}
        )

    _r = _peer_table(ctx, peers)
    peer_table = _r["peer_table"]
    peers_fin = _r["peers_fin"]
    best_peer = _r["best_peer"]
    mape_ours = _r["mape_ours"]
    mape_paper_eq = _r["mape_paper_eq"]
    mape_floor = _r["mape_floor"]
    n_better = _r["n_better"]
    _r = _residual_trends(flights)
    trends = _r["trends"]
    signed = _r["signed"]
    worst = _r["worst"]
    figs = {
        "figure1": ctx.figure(
            "fig:exp1-figure1",
            "figure1",
            "Figure 1 regenerated: energy per flight (Wh) against programmed cruise speed "
            "(m/s), one panel per payload: each measured flight and its held-out replay (points), "
            "the measured mean ± SD and the simulated mean per speed (lines).",
        ),
        "parity": ctx.figure(
            "fig:exp1-parity",
            "parity",
            f"Simulated against measured energy per flight (Wh) for the {integer(signed['n'])} "
            "held-out replays, by payload; the diagonal is perfect agreement, the band ±5 %.",
        ),
        "residuals": ctx.figure(
            "fig:exp1-residuals",
            "residuals",
            "Percentage error of the replay per flight, (simulated − measured)/measured × 100, "
            "against the flight's mean wind speed (m/s), altitude (m) and programmed speed (m/s).",
        ),
    }

    if overall_row is not None:
        ctx.summarise(
            f"Replayed in MuJoCo with parameters calibrated on other flights only "
            f"({plural(n_folds, 'fold')}), the {integer(overall_row['n'])} real M100 flights are "
            f"predicted with a MAPE of {pct(overall_row['mape_pct'], 2)} (95 % interval "
            f"{num(overall_row['mape_ci_lo'], 2)}–{pct(overall_row['mape_ci_hi'], 2)}), against "
            f"{num(stats['paper_mape_lo'], 2)}–{pct(stats['paper_mape_hi'], 2)} in the paper's "
            f"Table 2 and an empirical floor of {pct(mape_floor, 2)}; Choi's Eqs. (3)–(9) with "
            f"M100 values give {pct(mape_paper_eq, 1)}."
        )
    return {
        "n_folds": n_folds,
        "folds_cfg": folds_cfg,
        "n_train": n_train,
        "fit_table": fit_table,
        "table2": table2,
        "overall": overall_row,
        "stats": stats,
        "detect": detect,
        "margin_pct": margin_pct,
        "alpha": ALPHA,
        "peer_table": peer_table,
        "mape_ours": mape_ours,
        "mape_paper_eq": mape_paper_eq,
        "mape_floor": mape_floor,
        "best_peer": best_peer,
        "best_peer_name": PEER_NAMES.get(str(best_peer["model"]), str(best_peer["model"]))
        if best_peer is not None
        else "",
        "n_better": n_better,
        "n_peers": len(peers_fin),
        "trends": trends,
        "signed": signed,
        "worst": worst,
        "figs": figs,
        "paper_ref": paper["table2_ref"],
        "join_words": join_words,
        "qty": qty,
    }


SECTION = Section(
    key="exp1_validation",
    title="Experiment 1: validation against the real flights",
    order=30,
    template="sections/exp1_validation.html.j2",
    build=build,
    inputs=_inputs,
)
