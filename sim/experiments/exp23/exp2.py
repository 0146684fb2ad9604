"""Experiment 2 tables: energy-speed curves, Table 4, the quasi-steady check.

Three steps, each its own pipeline rule so that changing one reruns only what depends on it:

- :func:`parameter_mc_curves` (rule ``exp2_parameter_mc``): the platform-parameter Monte Carlo,
  energy draws on the speed grid per case and model (:mod:`sim.experiments.exp23.mc`);
- :func:`extended_table` (rule ``exp2_extended``): the optimum beyond the grid
  (:mod:`sim.experiments.exp23.extended`);
- :func:`exp2_tables` (rule ``exp2_aggregate``): curves, optima, bands and Table 4 from the
  closed-loop batches and those two tables.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.experiments.exp23 import extended, mc
from sim.experiments.exp23.aggregate import (
    band,
    curve_optimum,
    nominal_curve,
    paper_verdict,
)
from sim.experiments.exp23.points import cases, speed_grid
from sim.models.paper import PAPER_RHO, paper_breakdown
from sim.physics.atmosphere import Environment

__all__ = [
    "EXTENDED_KEYS",
    "exp2_tables",
    "extended_table",
    "parameter_mc_curves",
    "turbulence_curves",
]

_NAN = float("nan")
#: Columns of the Monte Carlo draws table (long format).
MC_COLUMNS = ["platform", "payload_kg", "model", "draw", "speed_ms", "energy_wh"]


def _env(cfg: Mapping[str, Any]) -> tuple[Environment, float, float]:
    mission = cfg["mission"]
    env = Environment(
        temperature_c=float(cfg["environment"]["temperature_c"]),
        relative_humidity_pct=float(cfg["environment"]["relative_humidity_pct"]),
    )
    return env, float(mission["distance_m"]), float(mission["altitude_m"])


def parameter_mc_curves(sim: pd.DataFrame, cfg: Mapping[str, Any]) -> pd.DataFrame:
    """Energy draws of the parameter Monte Carlo: one row per case, model, draw and speed."""
    env, dist, height = _env(cfg)
    pmc = cfg["parameter_mc"]
    n_mc, seed = int(pmc["draws"]), int(pmc["seed"])
    speeds = speed_grid(cfg["speeds"])
    rows = []
    for platform, m in cases(cfg):
        nom = nominal_curve(sim, platform, m, speeds)
        sim_c = mc.sim_param_curves(
            nom.to_dict("records"), pmc["relative_sigma"]["sim"], n_mc, seed, env, height
        )
        paper_c = (
            mc.paper_param_curves(
                platform, m, speeds, pmc["relative_sigma"]["paper"], n_mc, seed, dist, PAPER_RHO
            )
            if n_mc
            else np.empty((0, len(speeds)))
        )
        for model, curves in (("sim", sim_c), ("paper", paper_c)):
            for d, curve in enumerate(curves):
                rows += [[platform, m, model, d, v, e] for v, e in zip(speeds, curve, strict=True)]
    return pd.DataFrame(rows, columns=MC_COLUMNS)


def _mc_curves(mc_draws: pd.DataFrame, platform: str, m: float, model: str, n: int) -> np.ndarray:
    sel = mc_draws[
        (mc_draws["platform"] == platform)
        & (mc_draws["payload_kg"] == m)
        & (mc_draws["model"] == model)
    ].sort_values(["draw", "speed_ms"])
    return sel["energy_wh"].to_numpy(float).reshape(-1, n)


EXTENDED_KEYS = (
    "v_opt_extended_ms",
    "e_min_extended_wh",
    "extended_interior",
    "v_max_feasible_ms",
    "v_max_limit",
    "extended_fit_max_err_pct",
    "extended_method",
)


def _extended(fn: Any, *args: Any) -> dict[str, Any]:
    """Extended-range optimum columns (:mod:`sim.experiments.exp23.extended`), NaN with the reason
    in ``extended_method`` when it cannot be computed."""
    try:
        return fn(*args)
    except ValueError as exc:
        out: dict[str, Any] = dict.fromkeys(EXTENDED_KEYS, _NAN)
        out.update(extended_interior=False, v_max_limit="", extended_method=f"not computed: {exc}")
        return out


def extended_table(sim: pd.DataFrame, cfg: Mapping[str, Any]) -> pd.DataFrame:
    """Extended-range optimum (closed-loop physics and paper) per case: one row per model."""
    env, dist, height = _env(cfg)
    speeds = speed_grid(cfg["speeds"])
    rows = []
    for platform, m in cases(cfg):
        nom = nominal_curve(sim, platform, m, speeds)
        ext = _extended(
            extended.extended_optimum, nom.to_dict("records"), env, height, cfg["extended"]
        )
        ext_p = _extended(
            extended.paper_extended_optimum, platform, m, min(speeds),
            ext["v_max_feasible_ms"], dist, PAPER_RHO, float(cfg["extended"]["step_ms"]),
        )  # fmt: skip
        rows.append({"platform": platform, "payload_kg": m, "model": "sim", **ext})
        rows.append({"platform": platform, "payload_kg": m, "model": "paper", **ext_p})
    return pd.DataFrame(rows, columns=["platform", "payload_kg", "model", *EXTENDED_KEYS])


def _ext_row(ext: pd.DataFrame, platform: str, m: float, model: str) -> dict[str, Any]:
    sel = ext[(ext["platform"] == platform) & (ext["payload_kg"] == m) & (ext["model"] == model)]
    row = sel.iloc[0]
    return {k: row[k] for k in EXTENDED_KEYS}


def _opt_draws(speeds: Sequence[float], curves: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    v, e = [], []
    for c in curves:
        o = curve_optimum(speeds, c)
        v.append(o["v_opt_ms"])
        e.append(o["e_min_wh"])
    return np.asarray(v), np.asarray(e)


def turbulence_curves(nominal: pd.DataFrame, turb: pd.DataFrame) -> np.ndarray:
    """Turbulent draws mapped onto the full nominal grid.

    For each draw, the ratio turbulent/nominal energy at the draw's speeds is interpolated
    linearly in speed (held constant outside them) and applied to the nominal curve, so the
    turbulent optimum is found on the same grid as the nominal one.
    """
    speeds = nominal["speed_ms"].to_numpy()
    e0 = nominal["energy_wh"].to_numpy()
    base = dict(zip(speeds, e0, strict=True))
    out = []
    for _, g in turb.groupby("draw", sort=True):
        g = g.sort_values("speed_ms")
        ratio = g["energy_wh"].to_numpy() / np.array([base.get(v, np.nan) for v in g["speed_ms"]])
        ok = np.isfinite(ratio)
        if ok.sum() < 2:
            out.append(np.full_like(e0, np.nan))
            continue
        out.append(e0 * np.interp(speeds, g["speed_ms"].to_numpy()[ok], ratio[ok]))
    return np.asarray(out).reshape(-1, len(speeds))


def _sim_curve_rows(
    platform: str, m: float, nom: pd.DataFrame, turb: pd.DataFrame, p_curves: np.ndarray
) -> list[dict[str, Any]]:
    rows = []
    n_mc = len(p_curves)
    for j, r in enumerate(nom.to_dict("records")):
        t_at = turb[turb["speed_ms"] == r["speed_ms"]]["energy_wh"].to_numpy()
        rows.append(
            {
                "platform": platform,
                "payload_kg": m,
                "speed_ms": r["speed_ms"],
                "model": "sim",
                "energy_wh": r["energy_wh"],
                "feasible": r["feasible"],
                "infeasible_reason": r["infeasible_reason"],
                "exit_status": r["exit_status"],
                "battery": r["battery"],
                "energy_real_battery_wh": r["energy_real_battery_wh"],
                "flight_time_s": r["flight_time_s"],
                "rho_kgm3": r["rho_kgm3"],
                "energy_turb_mean_wh": float(np.mean(t_at)) if len(t_at) else _NAN,
                "n_turb": len(t_at),
                "energy_param_lo_wh": band(p_curves[:, j])[0] if n_mc else _NAN,
                "energy_param_hi_wh": band(p_curves[:, j])[1] if n_mc else _NAN,
            }
        )
    return rows


def _paper_curve_rows(
    platform: str, m: float, speeds: list[float], e_paper: list[float], pp: np.ndarray, dist: float
) -> tuple[list[dict[str, Any]], list[bool]]:
    rows, feas = [], []
    n_mc = len(pp)
    for j, (v, e) in enumerate(zip(speeds, e_paper, strict=True)):
        ok, why, status = paper_verdict(platform, m, e)
        feas.append(ok)
        rows.append(
            {
                "platform": platform,
                "payload_kg": m,
                "speed_ms": v,
                "model": "paper",
                "energy_wh": e,
                "feasible": ok,
                "infeasible_reason": why,
                "exit_status": status.value,
                "battery": "ignored",
                "energy_real_battery_wh": _NAN,
                "flight_time_s": dist / v,
                "rho_kgm3": PAPER_RHO,
                "energy_turb_mean_wh": _NAN,
                "n_turb": 0,
                "energy_param_lo_wh": band(pp[:, j])[0] if n_mc else _NAN,
                "energy_param_hi_wh": band(pp[:, j])[1] if n_mc else _NAN,
            }
        )
    return rows, feas


def exp2_tables(
    sim: pd.DataFrame,
    cfg: Mapping[str, Any],
    paper_values: Mapping[str, Any],
    mc_draws: pd.DataFrame | None = None,
    ext: pd.DataFrame | None = None,
) -> dict[str, pd.DataFrame]:
    """Experiment 2: ``speed_curves``, ``table4`` and ``quasi_steady_check`` frames.

    ``mc_draws`` and ``ext`` are the outputs of :func:`parameter_mc_curves` and
    :func:`extended_table` (computed here when not given).
    """
    env, dist, height = _env(cfg)
    mc_draws = parameter_mc_curves(sim, cfg) if mc_draws is None else mc_draws
    ext = extended_table(sim, cfg) if ext is None else ext
    speeds = speed_grid(cfg["speeds"])
    curves, table, checks = [], [], []
    for platform, m in cases(cfg):
        nom = nominal_curve(sim, platform, m, speeds)
        sel = sim[(sim["platform"] == platform) & (sim["payload_kg"] == m)]
        turb = sel[sel["draw"] > 0]
        # --- closed loop ---
        t_curves = turbulence_curves(nom, turb) if len(turb) else np.empty((0, len(speeds)))
        p_curves = _mc_curves(mc_draws, platform, m, "sim", len(speeds))
        curves += _sim_curve_rows(platform, m, nom, turb, p_curves)
        checks += [
            {
                "platform": platform,
                "payload_kg": m,
                "speed_ms": r["speed_ms"],
                "feasible": r["feasible"],
                **mc.quasi_steady_check(r, env, height),
            }
            for r in nom.to_dict("records")
            if np.isfinite(r["energy_wh"])
        ]
        opt = curve_optimum(nom["speed_ms"], nom["energy_wh"])
        table.append(
            _t4_row(
                platform,
                m,
                "sim",
                opt,
                nom["speed_ms"].to_numpy(),
                nom["feasible"].to_numpy(),
                t_curves,
                p_curves,
                speeds,
                paper_values,
            )
            | _ext_row(ext, platform, m, "sim")
        )
        # --- paper equations ---
        e_paper = [
            paper_breakdown(platform, m, v, distance_m=dist, rho=PAPER_RHO).energy_wh
            for v in speeds
        ]
        pp_curves = _mc_curves(mc_draws, platform, m, "paper", len(speeds))
        rows, feas = _paper_curve_rows(platform, m, speeds, e_paper, pp_curves, dist)
        curves += rows
        table.append(
            _t4_row(
                platform,
                m,
                "paper",
                curve_optimum(speeds, e_paper),
                np.asarray(speeds),
                np.asarray(feas),
                np.empty((0, len(speeds))),
                pp_curves,
                speeds,
                paper_values,
            )
            | _ext_row(ext, platform, m, "paper")
        )
    return {
        "speed_curves": pd.DataFrame(curves),
        "table4": pd.DataFrame(table),
        "quasi_steady_check": pd.DataFrame(checks),
    }


def _t4_row(
    platform: str,
    m: float,
    model: str,
    opt: Mapping[str, Any],
    speeds: np.ndarray,
    feasible: np.ndarray,
    t_curves: np.ndarray,
    p_curves: np.ndarray,
    grid: Sequence[float],
    paper_values: Mapping[str, Any],
) -> dict[str, Any]:
    near = int(np.argmin(np.abs(speeds - opt["v_opt_ms"]))) if np.isfinite(opt["v_opt_ms"]) else 0
    row: dict[str, Any] = {
        "platform": platform,
        "payload_kg": m,
        "model": model,
        "v_opt_ms": opt["v_opt_ms"],
        "e_min_wh": opt["e_min_wh"],
        "interior": opt["interior"],
        "feasible_at_opt": bool(feasible[near]),
        "note": opt["note"],
    }
    for tag, curves in (("turb", t_curves), ("param", p_curves)):
        v, e = _opt_draws(grid, curves) if len(curves) else (np.array([]), np.array([]))
        fin = np.isfinite(v)
        row[f"n_{tag}"] = int(fin.sum())
        if fin.any():
            row[f"v_opt_{tag}_lo"], row[f"v_opt_{tag}_hi"] = band(v)
            row[f"e_min_{tag}_lo"], row[f"e_min_{tag}_hi"] = band(e)
        else:
            for k in ("v_opt", "e_min"):
                row[f"{k}_{tag}_lo"] = row[f"{k}_{tag}_hi"] = _NAN
    pv = paper_values["table4"][platform]
    row.update(
        paper_v_opt_ms=pv["v_opt_ms"],
        paper_e_min_lo_wh=pv["e_min_wh"][0],
        paper_e_min_hi_wh=pv["e_min_wh"][1],
        paper_ref=paper_values["table4_ref"],
    )
    return row
