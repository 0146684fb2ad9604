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

from sim.experiments.exp23 import calibration_band, extended, mc
from sim.experiments.exp23.aggregate import (
    band,
    curve_optimum,
    nominal_curve,
    paper_verdict,
)
from sim.experiments.exp23.points import (
    case_sets,
    cases,
    cases_for_set,
    parameter_sets,
    speed_grid,
)
from sim.models.paper import PAPER_RHO, paper_breakdown
from sim.physics.atmosphere import Environment

__all__ = [
    "EXTENDED_KEYS",
    "exp2_tables",
    "extended_table",
    "model_form_table",
    "parameter_mc_curves",
    "set_platform",
    "turbulence_curves",
]

_NAN = float("nan")
#: Columns of the Monte Carlo draws table (long format).
MC_COLUMNS = ["platform", "parameter_set", "payload_kg", "model", "draw", "speed_ms", "energy_wh"]


def _env(cfg: Mapping[str, Any]) -> tuple[Environment, float, float]:
    mission = cfg["mission"]
    env = Environment(
        temperature_c=float(cfg["environment"]["temperature_c"]),
        relative_humidity_pct=float(cfg["environment"]["relative_humidity_pct"]),
    )
    return env, float(mission["distance_m"]), float(mission["altitude_m"])


def parameter_mc_curves(
    sim: pd.DataFrame, cfg: Mapping[str, Any], parameter_set: str = "paper"
) -> pd.DataFrame:
    """Energy draws of the parameter Monte Carlo: one row per case, model, draw and speed,
    labelled with the ``parameter_set`` whose closed-loop rows ``sim`` holds (the Monte Carlo
    covers the paper set; the realistic set's uncertainty is its model-form spread)."""
    env, dist, height = _env(cfg)
    pmc = cfg["parameter_mc"]
    n_mc, seed = int(pmc["draws"]), int(pmc["seed"])
    speeds = speed_grid(cfg["speeds"])
    rows = []
    for platform, m in cases_for_set(cfg, parameter_set):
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
                rows += [
                    [platform, parameter_set, m, model, d, v, e]
                    for v, e in zip(speeds, curve, strict=True)
                ]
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


def model_form_table(
    sim: pd.DataFrame, cfg: Mapping[str, Any], variants: Sequence[str]
) -> pd.DataFrame:
    """Model-form spread of the realistic set: per case and physics variant, the quasi-steady
    optimum (:func:`sim.experiments.exp23.extended.extended_optimum`) with that variant's
    transferred platform and the realistic closed loop's non-cruise energy and cruise distance.

    The spread between the variants is the uncertainty from the choice of physics (all fitted
    to the same M100 flights), beside the parameter draws of the paper set.
    """
    env, _, height = _env(cfg)
    speeds = speed_grid(cfg["speeds"])
    real = sim[sim["parameter_set"] == "realistic"] if "parameter_set" in sim else sim
    rows = []
    for platform, m in cases_for_set(cfg, "realistic"):
        nom = nominal_curve(real, platform, m, speeds)
        for v in variants:
            recs = [r | {"platform": set_platform(platform, "realistic", v)}
                    for r in nom.to_dict("records")]  # fmt: skip
            ext = _extended(extended.extended_optimum, recs, env, height, cfg["extended"])
            rows.append({"platform": platform, "payload_kg": m, "variant": v, **ext})
    return pd.DataFrame(rows, columns=["platform", "payload_kg", "variant", *EXTENDED_KEYS])


def _form_band(form: pd.DataFrame | None, platform: str, m: float) -> dict[str, Any]:
    """Range over the physics variants of the realistic-set optimum (Table 4)."""
    keys = ("v_opt_form_lo", "v_opt_form_hi", "e_min_form_lo", "e_min_form_hi")
    if form is None or form.empty:
        return dict.fromkeys(keys, _NAN)
    sel = form[(form["platform"] == platform) & (form["payload_kg"] == m)]
    v, e = sel["v_opt_extended_ms"].to_numpy(float), sel["e_min_extended_wh"].to_numpy(float)
    if not np.isfinite(v).any():
        return dict.fromkeys(keys, _NAN)
    return dict(zip(keys, (np.nanmin(v), np.nanmax(v), np.nanmin(e), np.nanmax(e)), strict=True))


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


def set_platform(platform: str, parameter_set: str, variant: str) -> str:
    """The platform name of a parameter set: the file itself (``paper``) or its transferred
    realistic file ``<platform>_realistic_<variant>`` (on the platform search path)."""
    return platform if parameter_set == "paper" else f"{platform}_realistic_{variant}"


def _rename(frame: pd.DataFrame, names: Mapping[str, str]) -> pd.DataFrame:
    out = frame.copy()
    out["platform"] = [names.get(p, p) for p in out["platform"]]
    return out


def per_set(
    sim: pd.DataFrame,
    cfg: Mapping[str, Any],
    variant: str,
    fn: Any,
    extra: Mapping[str, pd.DataFrame | None] | None = None,
    sets: Sequence[str] | None = None,
) -> dict[str, pd.DataFrame]:
    """Run ``fn(sim_of_set, cfg_of_set, with_paper=..., **extra_of_set)`` per parameter set.

    Within a set the cases are named by the set's platform (:func:`set_platform`), so every
    function that loads a platform by name gets the set's file; ``extra`` frames with a
    ``parameter_set`` column are filtered and renamed the same way. Returns ``fn``'s frames (a
    dict) concatenated over the sets, each row with its ``parameter_set`` and base platform.
    """
    out: dict[str, list[pd.DataFrame]] = {}
    for ps in sets or parameter_sets(cfg):
        names = {p: set_platform(p, ps, variant) for p, _ in cases(cfg)}
        back = {v: k for k, v in names.items()}
        sub = sim[sim["parameter_set"] == ps] if "parameter_set" in sim else sim
        flying = [k for k in cfg["cases"] if ps in case_sets(k, cfg)]
        if not flying:
            continue
        c = {**cfg, "cases": [{**k, "platform": names[k["platform"]]} for k in flying]}
        kw = {}
        for key, frame in (extra or {}).items():
            if frame is not None and "parameter_set" in frame:
                frame = frame[frame["parameter_set"] == ps]
            kw[key] = None if frame is None else _rename(frame, names)
        res = fn(_rename(sub, names), c, with_paper=ps == "paper", **kw)
        for key, frame in res.items():
            frame = _rename(frame, back)
            if "parameter_set" in frame:
                frame = frame.drop(columns="parameter_set")
            frame.insert(1, "parameter_set", ps)
            out.setdefault(key, []).append(frame)
    return {k: pd.concat(v, ignore_index=True) for k, v in out.items()}


def exp2_tables(
    sim: pd.DataFrame,
    cfg: Mapping[str, Any],
    paper_values: Mapping[str, Any],
    mc_draws: pd.DataFrame | None = None,
    ext: pd.DataFrame | None = None,
    variant: str = "",
    beyond: pd.DataFrame | None = None,
    form: pd.DataFrame | None = None,
    cal: Mapping[str, pd.DataFrame] | None = None,
    cal_source: str = "",
) -> dict[str, pd.DataFrame]:
    """Experiment 2: ``speed_curves``, ``table4`` and ``quasi_steady_check`` frames, every row
    with its ``parameter_set`` (the closed loop per set; the paper's equations once).

    ``mc_draws`` and ``ext`` are the outputs of :func:`parameter_mc_curves` and
    :func:`extended_table` (computed here when not given); ``variant`` names the realistic
    set's physics variant (its platform files must be on the platform search path);
    ``beyond``: closed-loop rows above the grid (rule ``exp2_beyond``), which give the
    ``*_closed_loop`` optimum columns of Table 4 (grid + beyond); ``form``: the
    :func:`model_form_table` (its range gives the realistic rows' ``*_form_lo/hi`` columns);
    ``cal``: the calibration band (``optima``, ``flown`` of
    :func:`sim.experiments.exp23.calibration_band.exp2_band`, rule ``exp2_calibration_band``)
    with its ``cal_source`` text: the realistic rows' ``*_cal_*`` columns
    (:func:`sim.experiments.exp23.calibration_band.merge_exp2`, which also names the source of
    every band).
    """

    def fn(sub, c, with_paper, mc_draws=None, ext=None, beyond=None):
        return _set_tables(sub, c, paper_values, mc_draws, ext, with_paper, beyond)

    extra = {"mc_draws": mc_draws, "ext": ext, "beyond": beyond}
    out = per_set(sim, cfg, variant, fn, extra)
    t4 = out["table4"]
    band_rows = [
        _form_band(form, r.platform, r.payload_kg)
        if (r.parameter_set == "realistic" and r.model == "sim")
        else _form_band(None, r.platform, r.payload_kg)
        for r in t4.itertuples()
    ]
    out["table4"] = pd.concat([t4, pd.DataFrame(band_rows, index=t4.index)], axis=1)
    return calibration_band.merge_exp2(out, cal, cal_source)


def _set_tables(
    sim: pd.DataFrame,
    cfg: Mapping[str, Any],
    paper_values: Mapping[str, Any],
    mc_draws: pd.DataFrame | None,
    ext: pd.DataFrame | None,
    with_paper: bool,
    beyond: pd.DataFrame | None = None,
) -> dict[str, pd.DataFrame]:
    """:func:`exp2_tables` for one parameter set (cases named by their set's platform)."""
    env, dist, height = _env(cfg)
    speeds = speed_grid(cfg["speeds"])
    if mc_draws is None:
        mc_draws = parameter_mc_curves(sim, cfg) if with_paper else pd.DataFrame(columns=MC_COLUMNS)
    ext = extended_table(sim, cfg) if ext is None else ext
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
        extra = _beyond_rows(beyond, platform, m)
        if len(extra):
            rows_b = _sim_curve_rows(platform, m, extra, extra.iloc[:0], np.empty((0, len(extra))))
            curves += [r | {"beyond_grid": True} for r in rows_b]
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
            | _closed_loop_optimum(nom, extra)
        )
        if not with_paper:
            continue
        # --- paper equations (only with the paper's parameters) ---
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


def _beyond_rows(beyond: pd.DataFrame | None, platform: str, m: float) -> pd.DataFrame:
    """The case's closed-loop rows above the grid (may be empty), sorted by speed."""
    if beyond is None or beyond.empty:
        return pd.DataFrame(columns=["speed_ms", "energy_wh"])
    sel = beyond[(beyond["platform"] == platform) & (beyond["payload_kg"] == m)]
    return sel.sort_values("speed_ms").reset_index(drop=True)


def _closed_loop_optimum(nom: pd.DataFrame, extra: pd.DataFrame) -> dict[str, Any]:
    """Optimum of the closed loop on the grid and the speeds above it (Table 4)."""
    full = pd.concat([nom[["speed_ms", "energy_wh"]], extra[["speed_ms", "energy_wh"]]])
    full = full.sort_values("speed_ms")
    o = curve_optimum(full["speed_ms"], full["energy_wh"])
    return {
        "v_opt_closed_loop_ms": o["v_opt_ms"],
        "e_min_closed_loop_wh": o["e_min_wh"],
        "interior_closed_loop": o["interior"],
        "max_speed_closed_loop_ms": float(full["speed_ms"].max()),
        "n_beyond_grid": len(extra),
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
    pv = paper_values["table4"].get(platform.split("_realistic_")[0])
    row.update(
        paper_v_opt_ms=pv["v_opt_ms"] if pv else _NAN,
        paper_e_min_lo_wh=pv["e_min_wh"][0] if pv else _NAN,
        paper_e_min_hi_wh=pv["e_min_wh"][1] if pv else _NAN,
        paper_ref=paper_values["table4_ref"] if pv else "not in the paper",
    )
    return row
