"""Experiment 3 tables: scenario curves, Table 3, the optimum vs wind, densities."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis.stats import penalty_pct, spline_value
from sim.experiments.exp23.aggregate import (
    curve_optimum,
    paper_energy_wind_wh,
    paper_verdict,
)
from sim.experiments.exp23.calibration_band import merge_exp3
from sim.experiments.exp23.points import (
    Point,
    Scenario,
    baseline_scenario,
    cases,
    cases_for_set,
    named_scenarios,
    parameter_sets,
    scan_scenarios,
    speed_grid,
    unnamed,
)
from sim.flight.status import ExitStatus
from sim.physics.atmosphere import moist_air_density

__all__ = ["exp3_tables"]

_NAN = float("nan")


def exp3_tables(
    sim: pd.DataFrame,
    cfg: Mapping[str, Any],
    paper_values: Mapping[str, Any],
    cal: pd.DataFrame | None = None,
    cal_source: str = "",
) -> dict[str, pd.DataFrame]:
    """Experiment 3: ``scenario_curves``, ``table3``, ``wind_optimal_speed``, ``densities``.

    ``cal``: the penalty band of the realistic set (rule ``exp3_calibration_band``) with its
    ``cal_source`` text: Table 3's ``*_cal_*`` columns
    (:func:`sim.experiments.exp23.calibration_band.merge_exp3`)."""
    dist = float(cfg["mission"]["distance_m"])
    speeds = speed_grid(cfg["speeds"])
    scan_speeds = speed_grid(cfg["wind_scan"]["speeds"])
    named, scan = named_scenarios(cfg), scan_scenarios(cfg)
    base = baseline_scenario(cfg)
    by_key = sim.set_index("key")
    rho_base = moist_air_density(base.temperature_c, base.relative_humidity_pct)
    dens = [
        {
            "scenario": s.name,
            "temperature_c": s.temperature_c,
            "relative_humidity_pct": s.relative_humidity_pct,
            "rho_kgm3": moist_air_density(s.temperature_c, s.relative_humidity_pct),
            "rho_dry_kgm3": moist_air_density(s.temperature_c, 0.0),
        }
        for s in named
    ]
    for d in dens:
        d["change_pct"] = penalty_pct(d["rho_kgm3"], rho_base)
        d["change_dry_formula_pct"] = penalty_pct(
            d["rho_dry_kgm3"], moist_air_density(base.temperature_c, 0.0)
        )
        d["paper_change_pct"] = paper_values["densities"].get(d["scenario"], _NAN)
    curves, wind = [], []
    extra = _beyond_index(sim, max(speeds))
    paper_extra = _paper_extension(cfg, max(speeds))

    def grid_for(platform: str, m: float, s: Scenario, base_grid: list[float], model: str, ps: str):
        if model == "paper":
            return sorted(set(base_grid) | set(paper_extra))
        return base_grid + extra.get((platform, ps, m, unnamed(s).physics_key()), [])

    series = [("sim", ps) for ps in parameter_sets(cfg)] + [("paper", "paper")]
    for platform, m in cases(cfg):
        for model, ps in series:
            if model == "sim" and (platform, m) not in cases_for_set(cfg, ps):
                continue
            cv = {
                s.name: _scenario_curve(
                    by_key, platform, m, s, grid_for(platform, m, s, speeds, model, ps), model,
                    dist, ps,
                )
                for s in named
            }  # fmt: skip
            for s in named:
                c = cv[s.name]
                for r in c.to_dict("records"):
                    curves.append(
                        {
                            "platform": platform,
                            "payload_kg": m,
                            "scenario": s.name,
                            "model": model,
                            "parameter_set": ps,
                            "wind_along_ms": s.wind_along_ms,
                            "wind_cross_ms": s.wind_cross_ms,
                            "temperature_c": s.temperature_c,
                            "relative_humidity_pct": s.relative_humidity_pct,
                            **r,
                        }
                    )
            for s in scan:
                g = grid_for(platform, m, s, scan_speeds, model, ps)
                c = _scenario_curve(by_key, platform, m, s, g, model, dist, ps)
                o = curve_optimum(c["speed_ms"], c["energy_wh"])
                wind.append(
                    {
                        "platform": platform,
                        "payload_kg": m,
                        "model": model,
                        "parameter_set": ps,
                        "wind_along_ms": s.wind_along_ms,
                        "v_opt_ms": o["v_opt_ms"],
                        "airspeed_at_opt_ms": abs(o["v_opt_ms"] - s.wind_along_ms),
                        "e_min_wh": o["e_min_wh"],
                        "interior": o["interior"],
                        "note": o["note"],
                    }
                )
    ev = pd.DataFrame(curves)
    table = merge_exp3(_table3(ev, named, base, paper_values), cal, cal_source)
    return {
        "scenario_curves": ev,
        "table3": table,
        "wind_optimal_speed": pd.DataFrame(wind),
        "densities": pd.DataFrame(dens),
    }


def _beyond_index(sim: pd.DataFrame, top: float) -> dict[tuple, list[float]]:
    """Speeds flown above the grid per curve: ``(platform, set, payload, physics key)`` ->
    sorted speeds (nominal runs only)."""
    out: dict[tuple, list[float]] = {}
    above = sim[(sim["speed_ms"] > top + 1e-9) & (sim["draw"] == 0)]
    for r in above.itertuples():
        scn = Scenario("", float(r.temperature_c), float(r.relative_humidity_pct),
                       float(r.wind_along_ms), float(r.wind_cross_ms),
                       float(r.turbulence_sigma_ms))  # fmt: skip
        key = (str(r.platform), str(r.parameter_set), float(r.payload_kg), scn.physics_key())
        out.setdefault(key, []).append(float(r.speed_ms))
    return {k: sorted(v) for k, v in out.items()}


def _paper_extension(cfg: Mapping[str, Any], top: float) -> list[float]:
    """Speeds above the grid at which the paper's equations are evaluated too (they cost
    nothing): every 1 m/s up to ``speeds_beyond.max_ms``, so their optima are bracketed."""
    b = cfg.get("speeds_beyond")
    if not b:
        return []
    cap = float(b["max_ms"])
    n = math.floor(cap - top + 1e-9)
    return [round(top + i, 9) for i in range(1, n + 1)]


def _scenario_curve(
    by_key: pd.DataFrame,
    platform: str,
    m: float,
    s: Scenario,
    grid: Sequence[float],
    model: str,
    dist: float,
    parameter_set: str = "paper",
) -> pd.DataFrame:
    """One energy-speed curve of a scenario, closed loop (looked up by key) or paper model."""
    rows = []
    for v in grid:
        if model == "sim":
            r = by_key.loc[Point(platform, m, v, unnamed(s), 0, parameter_set).key]
            rows.append(
                {
                    "energy_wh": r["energy_wh"],
                    "feasible": bool(r["feasible"]),
                    "infeasible_reason": r["infeasible_reason"],
                    "exit_status": r["exit_status"],
                    "battery": r["battery"],
                    "rho_kgm3": r["rho_kgm3"],
                }
            )
        else:
            try:
                e, rho = paper_energy_wind_wh(platform, m, v, s, dist)
                ok, why, status = paper_verdict(platform, m, e)
            except ValueError as exc:  # e.g. eta_prop extrapolated to <= 0 at a high airspeed
                rho = moist_air_density(s.temperature_c, s.relative_humidity_pct)
                e, ok, status = _NAN, False, ExitStatus.INFEASIBLE
                why = f"the paper's equations are undefined here: {exc}"
            rows.append(
                {
                    "energy_wh": e,
                    "feasible": ok,
                    "infeasible_reason": why,
                    "exit_status": status.value,
                    "battery": "ignored",
                    "rho_kgm3": rho,
                }
            )
    df = pd.DataFrame(rows)
    df.insert(0, "speed_ms", list(grid))
    return df


def _feasible_at(c: pd.DataFrame, v: float) -> bool:
    """Whether the flown points around ground speed ``v`` (the nearest below and above) all
    completed with the real pack."""
    if not np.isfinite(v) or c.empty:
        return False
    sp = c["speed_ms"].to_numpy(float)
    near = c[
        (sp == sp[sp <= v + 1e-9].max(initial=-np.inf))
        | (sp == sp[sp >= v - 1e-9].min(initial=np.inf))
    ]
    return bool(len(near)) and bool(near["feasible"].astype(bool).all())


def _penalty_status(base_opt: Mapping[str, Any], e_at_base: float, feasible: bool) -> str:
    """Whether a penalty at the calm optimum's ground speed is a number to quote: ``ok``, or
    why not (the calm optimum not bracketed by flown speeds, no valid run at that speed, or the
    real pack cannot fly it: then the energies are not comparable)."""
    if not base_opt["interior"]:
        return f"calm-air optimum not bracketed ({base_opt['limit'] or 'no optimum'})"
    if not np.isfinite(e_at_base):
        return "not comparable: no valid run around the calm-air optimum speed"
    if not feasible:
        return "not comparable: the real pack cannot complete the mission"
    return "ok"


def _table3(
    ev: pd.DataFrame, named: list[Scenario], base: Scenario, paper_values: Mapping[str, Any]
) -> pd.DataFrame:
    rows = []
    keys = ["platform", "payload_kg", "model", "parameter_set"]
    for (platform, m, model, ps), g in ev.groupby(keys, sort=False):
        b = g[g["scenario"] == base.name].sort_values("speed_ms")
        ob = curve_optimum(b["speed_ms"], b["energy_wh"])
        v_paper = float(paper_values["table4"].get(platform, {}).get("v_opt_ms", _NAN))
        e_base_at_paper = spline_value(b["speed_ms"], b["energy_wh"], v_paper)
        for s in named:
            c = g[g["scenario"] == s.name].sort_values("speed_ms")
            sp, en = c["speed_ms"].to_numpy(), c["energy_wh"].to_numpy()
            o = curve_optimum(sp, en)
            e_at_base = energy_at_calm_optimum(ob, sp, en, is_base=s.name == base.name)
            e_at_paper = spline_value(sp, en, v_paper)
            feas_base = _feasible_at(c, ob["v_opt_ms"])
            status = _penalty_status(ob, e_at_base, feas_base)
            # re-optimising can only keep or lower the energy of the fixed speed: the saving is
            # read on one flown run and is never negative (a negative value is a defect)
            saving = _NAN
            if np.isfinite(e_at_base) and np.isfinite(o["e_min_wh"]):
                saving = 100.0 * (e_at_base - min(o["e_min_wh"], e_at_base)) / e_at_base
            pv = paper_values["table3"].get(s.name, {}).get(platform, {})
            e_p, c_p = pv.get("energy_wh", [None, None]), pv.get("change_pct", [None, None])
            rows.append(
                {
                    "platform": platform,
                    "payload_kg": m,
                    "scenario": s.name,
                    "model": model,
                    "parameter_set": ps,
                    "wind_along_ms": s.wind_along_ms,
                    "wind_cross_ms": s.wind_cross_ms,
                    "rho_kgm3": float(c["rho_kgm3"].iloc[0]),
                    "v_base_opt_ms": ob["v_opt_ms"],
                    "base_interior": bool(ob["interior"]),
                    "energy_wh": e_at_base,
                    "change_pct": pct(e_at_base, ob["e_min_wh"]),
                    "change_status": status,
                    "feasible_at_base_speed": feas_base,
                    "v_opt_ms": o["v_opt_ms"],
                    "e_min_wh": o["e_min_wh"],
                    "change_own_opt_pct": pct(o["e_min_wh"], ob["e_min_wh"]),
                    "adapt_saving_pct": saving,
                    "v_paper_ms": v_paper,
                    "energy_at_paper_speed_wh": e_at_paper,
                    "change_at_paper_speed_pct": pct(e_at_paper, e_base_at_paper),
                    "interior": o["interior"],
                    "limit": o["limit"],
                    "feasible_at_opt": _feasible_at(c, o["v_opt_ms"]),
                    "note": o["note"],
                    "paper_energy_lo_wh": _num(e_p[0]),
                    "paper_energy_hi_wh": _num(e_p[1]),
                    "paper_change_lo_pct": _num(c_p[0]),
                    "paper_change_hi_pct": _num(c_p[1]),
                    "paper_ref": paper_values["table3_ref"] if pv else "",
                }
            )
    return pd.DataFrame(rows)


def energy_at_calm_optimum(
    base_opt: Mapping[str, Any], speeds: Sequence[float], energy: Sequence[float], *, is_base: bool
) -> float:
    """A scenario curve's energy at the calm-air optimum's ground speed: the calm curve's own
    minimum for the calm curve (a zero change by definition: its spline value there differs
    from the minimum by rounding), else the curve's spline value at that speed (NaN where no
    valid run holds it)."""
    if is_base:
        return float(base_opt["e_min_wh"])
    return spline_value(speeds, energy, base_opt["v_opt_ms"])


def pct(e: float, e_base: float) -> float:
    """:func:`sim.analysis.stats.penalty_pct`, NaN when either energy is missing."""
    if not (np.isfinite(e) and np.isfinite(e_base) and e_base > 0):
        return _NAN
    return float(penalty_pct(e, e_base))


def _num(x: Any) -> float:
    return _NAN if x is None else float(x)
