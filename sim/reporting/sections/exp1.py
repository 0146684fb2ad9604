"""Results, Experiment 1: held-out accuracy on the real M100 flights, like for like.

One table of every model and baseline on the same flights, folds and metric (the peers and the
paper's equations included), and the power-shape figure.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import pandas as pd

from sim.reporting.formatting import Column, fixed, integer
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._shared import fnum, results_path

PAYLOADS = ("all", "0", "250", "500")
PEERS = ("liu2017", "dorling2017", "stolaroff2018", "kirschstein2020", "dandrea2014")
EQ_KINDS = {
    "paper": "vs whole flights (as the paper)",
    "paper + simulated non-cruise": "+ simulated non-cruise energy",
    "paper vs measured cruise": "vs the measured cruise energy",
}


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table2": results_path(config, "exp1/table2.csv"),
        "table2_planning": results_path(config, "exp1/table2_planning.csv"),
        "baselines": results_path(config, "exp1/baselines.csv"),
        "peers": results_path(config, "exp1/peer_models.csv"),
        **figure_inputs("shape", results_path(config, "exp1/figures/power_shape")),
        **figure_inputs("parity", results_path(config, "exp1/figures/parity")),
    }


def _t2_row(t2: pd.DataFrame) -> dict[str, float]:
    by = t2.set_index(t2["payload_g"].astype(str))
    out = {f"m_{p}": fnum(by.loc[p, "mape_pct"]) if p in by.index else math.nan for p in PAYLOADS}
    out["n"] = fnum(by.loc["all", "n"]) if "all" in by.index else math.nan
    return out


def _base_row(base: pd.DataFrame, mode: str, prefix: str, flight_set: str) -> dict[str, float]:
    sel = base[(base["mode"] == mode) & base["baseline"].astype(str).str.startswith(prefix)
               & (base["flight_set"].astype(str) == flight_set)]  # fmt: skip
    by = sel.set_index(sel["payload"].astype(str))
    out = {f"m_{p}": fnum(by.loc[p, "mape_pct"]) if p in by.index else math.nan for p in PAYLOADS}
    out["n"] = fnum(by.loc["all", "n"]) if "all" in by.index else math.nan
    return out


def _peer_row(peers: pd.DataFrame, mask: pd.Series) -> dict[str, float]:
    r = peers[mask]
    if r.empty:
        return {"n": math.nan, **{f"m_{p}": math.nan for p in PAYLOADS}}
    r = r.iloc[0]
    out = {"m_all": fnum(r["mape_all_pct"]), "n": fnum(r["n"])}
    for p in PAYLOADS[1:]:
        out[f"m_{p}"] = fnum(r.get(f"mape_{p}g_pct"))
    return out


def _accuracy_table(ctx: BuildContext) -> Any:
    t2 = ctx.csv("table2", ("payload_g", "n", "mape_pct"))
    t2p = ctx.csv("table2_planning", ("payload_g", "n", "mape_pct", "mode"))
    base = ctx.csv("baselines", ("mode", "baseline", "flight_set", "payload", "n", "mape_pct"))
    peers = ctx.csv("peers", ("model", "kind", "mape_all_pct"))
    lab = ctx.labels
    rows: list[dict[str, Any]] = []

    def add(model: str, inputs: str, evidence: str, values: Mapping[str, float]) -> None:
        rows.append({"model": model, "inputs": inputs, "evidence": evidence, **values})

    ev_in, ev_ar, ev_d = (lab.name("evidence", k) for k in ("inside", "arithmetic", "data"))
    plan, replay = lab.name("mode", "plan"), lab.name("mode", "replay")
    add(f"{lab.name('baseline', 'this_work')}, {plan}", plan, ev_in,
        _t2_row(t2p[t2p["mode"] == "plan"]))  # fmt: skip
    add(f"{lab.name('baseline', 'this_work')}, {lab.name('mode', 'plan_calm')}", plan, ev_in,
        _t2_row(t2p[t2p["mode"] == "plan_calm"]))  # fmt: skip
    add(lab.name("baseline", "mission_regression"), plan, ev_d,
        _base_row(base, "plan", "mission regression", "all eligible"))  # fmt: skip
    add(f"{lab.name('baseline', 'this_work')}, {replay}", replay, ev_in, _t2_row(t2))
    add(lab.name("baseline", "duration_payload"), replay, ev_d,
        _base_row(base, "replay", "duration x payload", "all eligible"))  # fmt: skip
    for peer in PEERS:
        add(lab.name("peer", peer), replay, ev_in, _peer_row(peers, peers["model"] == peer))
    masses = sorted(pd.to_numeric(peers.get("paper_mass_kg"), errors="coerce").dropna().unique())
    for mass in masses:
        for kind, words in EQ_KINDS.items():
            mask = (peers["kind"] == kind) & (
                pd.to_numeric(peers["paper_mass_kg"], errors="coerce").sub(mass).abs() < 1e-9
            )
            add(f"Eqs. (3)–(9) at {mass:g} kg, {words}", "–", ev_ar, _peer_row(peers, mask))
    fs = "repeat groups"
    add(f"{lab.name('baseline', 'this_work')}, {plan}", plan, ev_in,
        _base_row(base, "plan", "this work: MuJoCo plan (", fs))  # fmt: skip
    add(f"{lab.name('baseline', 'this_work')}, {replay}", replay, ev_in,
        _base_row(base, "replay", "this work", fs))  # fmt: skip
    add(lab.name("baseline", "floor_loo"), "–", ev_d,
        _base_row(base, "plan", "condition mean, leave-one-out", fs))  # fmt: skip
    add(lab.name("baseline", "floor_true"), "–", ev_d,
        _base_row(base, "plan", "condition mean, true-mean", fs))  # fmt: skip
    n_all = len(rows) - 4
    for i, r in enumerate(rows):
        r["block"] = "all eligible" if i < n_all else "repeat groups"
    return ctx.table(
        "tab:exp1-accuracy",
        [
            Column("block", "Flights", numeric=False),
            Column("model", "Model or baseline", numeric=False),
            Column("inputs", "Knows", numeric=False),
            Column("evidence", "Evidence", numeric=False),
            Column("n", "n", fmt=integer),
            *(
                Column(
                    f"m_{p}",
                    "all" if p == "all" else f"{p} g",
                    "%",
                    fixed(2),
                    group="held-out MAPE",
                )
                for p in PAYLOADS
            ),
        ],
        rows,
        css_class="small",
        source="results/exp1/table2.csv, table2_planning.csv, baselines.csv, peer_models.csv",
    ), n_all


def build(ctx: BuildContext) -> dict[str, Any]:
    """The accuracy table and the figures of Experiment 1."""
    table, n_all = _accuracy_table(ctx)
    return {
        "accuracy": table,
        "n_all_rows": n_all,
        "shape_fig": ctx.figure("fig:exp1-shape", "shape"),
        "parity_fig": ctx.figure("fig:exp1-parity", "parity"),
    }


SECTION = Section(
    key="exp1",
    title="Experiment 1: validation against the real flights",
    order=30,
    template="main/exp1.html.j2",
    build=build,
    inputs=_inputs,
)
