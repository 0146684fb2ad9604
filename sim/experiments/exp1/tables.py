"""Result tables of Experiment 1 (all modes), the baselines on the same flights, the paper's set.

:func:`aggregate` turns the per-batch closed-loop flights (one row per flight and mode) and the
per-fold fits into every result table of the experiment:

- ``validation`` (replay mode) and ``validation_planning`` (plan modes): real vs simulated energy
  per flight and phase (:func:`sim.experiments.exp1.experiment.validation_table`);
- ``table2`` / ``table2_planning``: the paper's Table 2 done properly per mode
  (:func:`sim.analysis.stats.table2`), plus the bias a paired t-test would detect with 80 % power;
- ``baselines``: on the same flights and folds, per mode, the simplest predictor that knows the
  same inputs (:mod:`sim.experiments.exp1.baselines`) beside the simulator, and the repeat-flight
  floor (condition means, leave-one-out and the true-mean estimate) on its own flight set;
- ``cruise_shape``: real vs model cruise power per (payload, speed) bin and hover power per
  payload (:mod:`sim.experiments.exp1.shape`), per mode;
- ``fit_parameters``, ``peer_models``, ``peer_parameters``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis import stats
from sim.experiments.exp1.baselines import (
    condition_mean,
    duration_regression,
    mission_regression,
    true_mean_mape,
)
from sim.experiments.exp1.experiment import (
    GROUP_COLS,
    condition_group,
    fit_summary,
    peer_comparison,
    validation_table,
)
from sim.experiments.exp1.shape import cruise_shape
from sim.models.paper import paper_params
from sim.models.peers import Vehicle
from sim.vehicle.spec import load_platform

__all__ = ["CONDITION", "aggregate", "baselines_table", "mode_table2"]

# a flight condition of the repeat-flight floor: route, programmed speed, payload, altitude
CONDITION: tuple[str, ...] = ("route", "speed_ms", "payload_g", "altitude_m")
_MODE_LABEL = {
    "replay": "this work: MuJoCo replay (logged timing and wind)",
    "plan": "this work: MuJoCo plan (route, speed, altitude, payload, mean wind)",
    "plan_calm": "this work: MuJoCo plan without wind",
}


def mode_table2(v: pd.DataFrame, stats_cfg: Mapping[str, Any]) -> pd.DataFrame:
    """Table 2 of one mode: per payload and over all (``payload_g == "all"``).

    The MAPE intervals resample whole flight conditions (:func:`condition_group`, the groups
    of the folds): repeat flights of one condition share its wind, route and vehicle state
    and are not independent (cluster bootstrap); the i.i.d. interval is kept beside it."""
    st = stats_cfg
    ok = v[np.isfinite(v["energy_sim_wh"])]
    ok = ok.assign(condition=condition_group(ok))
    kw = {
        "margin": float(st["tost_margin_pct"]),
        "margin_unit": "pct",
        "n_boot": int(st["n_boot"]),
        "seed": int(st["seed"]),
        "cluster_col": "condition",
        "cluster_label": "flight conditions (" + ", ".join(GROUP_COLS) + ": the fold groups)",
    }
    t2 = stats.table2(ok, **kw)
    t2.insert(
        2,
        "n_failed",
        [
            int((~np.isfinite(v.loc[v["payload_g"] == p, "energy_sim_wh"])).sum())
            for p in t2["payload_g"]
        ],
    )
    allrow = stats.table2(ok.assign(payload_g="all"), **kw)
    allrow.insert(2, "n_failed", int((~np.isfinite(v["energy_sim_wh"])).sum()))
    t2 = pd.concat([t2.astype({"payload_g": str}), allrow], ignore_index=True)
    t2["tost_margin_pct"] = float(st["tost_margin_pct"])
    return t2


def _mape_rows(
    real: np.ndarray, pred: np.ndarray, payload: np.ndarray, **key: Any
) -> list[dict[str, Any]]:
    rows = []
    for pl in (*sorted(set(payload.tolist())), "all"):
        m = np.isfinite(pred) & (payload == pl if pl != "all" else np.ones(len(real), bool))
        mape = stats.mape(real[m], pred[m]) if m.any() else math.nan
        rows.append({**key, "payload": str(pl), "n": int(m.sum()), "mape_pct": mape})
    return rows


def baselines_table(
    frame: pd.DataFrame, sims: Mapping[str, np.ndarray], paper_table2: Mapping[str, float]
) -> pd.DataFrame:
    """``mode, baseline, flight_set, payload, n, mape_pct`` on the same flights and folds.

    ``frame``: the eligible flights (summary columns + ``fold``), ``sims``: the simulator's
    energy per mode in ``frame`` order; ``paper_table2``: the paper's own MAPE per payload.
    """
    real = frame["energy_wh"].to_numpy(float)
    pay = frame["payload_g"].astype(int).astype(str).to_numpy()
    rows: list[dict[str, Any]] = []
    plan = frame.assign(altitude_m=frame["altitude_m"].fillna(frame["cruise_mean_height_m"]))
    base = {
        "replay": [
            ("duration x payload regression (logged airborne time)", duration_regression(frame))
        ],
        "plan": [
            (
                "mission regression (route length / speed, altitude, payload)",
                mission_regression(plan),
            )
        ],
    }
    cm = condition_mean(frame, list(CONDITION))
    in_floor = np.isfinite(cm["pred"].to_numpy())
    for mode, pred in sims.items():
        fam = "replay" if mode == "replay" else "plan"
        for name, p in [(_MODE_LABEL[mode], pred), *base.get(mode, [])]:
            for fs, m in (("all eligible", np.ones(len(frame), bool)), ("repeat groups", in_floor)):
                rows += _mape_rows(
                    real[m], np.asarray(p)[m], pay[m], mode=fam, baseline=name, flight_set=fs
                )
    loo = cm["pred"].to_numpy()
    rows += _mape_rows(
        real[in_floor],
        loo[in_floor],
        pay[in_floor],
        mode="plan",
        baseline="condition mean, leave-one-out",
        flight_set="repeat groups",
    )
    for pl in (*sorted(set(pay[in_floor].tolist())), "all"):
        m = in_floor & ((pay == pl) if pl != "all" else True)
        rows.append(
            {
                "mode": "plan",
                "baseline": "condition mean, true-mean estimate",
                "flight_set": "repeat groups",
                "payload": pl,
                "n": int(m.sum()),
                "mape_pct": true_mean_mape(real[m], loo[m], cm["n_group"].to_numpy()[m]),
            }
        )
    for pl, val in paper_table2.items():
        rows.append(
            {
                "mode": "plan",
                "baseline": "Choi 2026 Table 2 (its own flights)",
                "flight_set": "the paper's",
                "payload": str(pl),
                "n": math.nan,
                "mape_pct": float(val),
            }
        )
    out = pd.DataFrame(rows)
    # keep the plan-mode rows of the replay's duration regression out: it knows the timing
    return out.drop_duplicates(["mode", "baseline", "flight_set", "payload"]).reset_index(drop=True)


def aggregate(
    summary: pd.DataFrame,
    folds: pd.DataFrame,
    sims: pd.DataFrame,
    fits: pd.DataFrame,
    floor: Mapping[str, Any],
    cfg: Mapping[str, Any],
    vehicle: Vehicle,
    paper_table2: Mapping[str, float],
    modes: Sequence[str] = ("replay", "plan", "plan_calm"),
) -> dict[str, pd.DataFrame]:
    """All result tables of Experiment 1 (module docstring).

    ``sims``: one row per flight and ``mode`` (the per-batch outputs concatenated).

    Raises:
        ValueError: a flight of the fold table has no simulation row in some mode, or a mode
            is missing.
    """
    per_mode: dict[str, pd.DataFrame] = {}
    for mode in modes:
        s = sims[sims["mode"] == mode].drop(columns=["mode", "fold"], errors="ignore")
        missing = sorted(set(folds["flight"]) - set(s["flight"]))
        if missing:
            raise ValueError(f"no {mode} simulation for flight(s) {missing}")
        per_mode[mode] = validation_table(summary, folds, s)
    if "replay" not in per_mode:
        raise ValueError("the replay mode is required (the peer comparison uses it)")
    st = cfg["stats"]
    v = per_mode["replay"]
    plans = [per_mode[m].assign(mode=m) for m in modes if m != "replay"]
    t2p = [mode_table2(per_mode[m], st).assign(mode=m) for m in modes if m != "replay"]
    shape = pd.concat([cruise_shape(per_mode[m]).assign(mode=m) for m in modes], ignore_index=True)
    frame = folds[["flight", "fold"]].merge(summary, on="flight").sort_values("flight")
    frame = frame.reset_index(drop=True)
    sim_e = {
        m: per_mode[m].set_index("flight").loc[frame["flight"], "energy_sim_wh"].to_numpy(float)
        for m in modes
    }
    paper = paper_params(cfg["platform"])  # the paper: block of the platform file
    flown = load_platform(cfg["platform"]).mass_kg  # the instrumented vehicle that flew
    peers, peer_params = peer_comparison(summary, folds, v, paper, vehicle, floor, flown)
    return {
        "validation": v,
        "validation_planning": pd.concat(plans, ignore_index=True) if plans else v.iloc[:0],
        "table2": mode_table2(v, st),
        "table2_planning": pd.concat(t2p, ignore_index=True) if t2p else pd.DataFrame(),
        "baselines": baselines_table(frame, sim_e, paper_table2),
        "cruise_shape": shape,
        "fit_parameters": fit_summary(fits),
        "peer_models": peers,
        "peer_parameters": peer_params,
    }
