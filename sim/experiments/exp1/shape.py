"""The speed shape of the power: real cruise and hover power against the held-out model.

Total energies can come out right for the wrong reasons; the *shape* of power against speed is
what the optimal-speed and wind questions depend on. :func:`cruise_shape` compares, per
(payload, programmed speed) bin, the median cruise power of the real flights (cruise energy /
cruise duration of the data layer's phases) with the model's (the same phase of the simulated
log, segmented by the same code), and the hover power per payload (hover_start + hover_end),
with interquartile ranges.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from sim.physics.constants import J_PER_WH

__all__ = ["cruise_shape", "phase_power"]


def phase_power(energy_wh: pd.Series, duration_s: pd.Series) -> pd.Series:
    """Mean power (W) of a phase; NaN where the phase is absent or shorter than 1 s."""
    d = pd.to_numeric(duration_s, errors="coerce")
    e = pd.to_numeric(energy_wh, errors="coerce")
    return (e * J_PER_WH / d).where(d >= 1.0)


def _stats(x: pd.Series, prefix: str) -> dict[str, float]:
    x = x.dropna()
    if x.empty:
        return {f"{prefix}_median_w": np.nan, f"{prefix}_q25_w": np.nan, f"{prefix}_q75_w": np.nan}
    return {
        f"{prefix}_median_w": float(x.median()),
        f"{prefix}_q25_w": float(x.quantile(0.25)),
        f"{prefix}_q75_w": float(x.quantile(0.75)),
    }


def cruise_shape(validation: pd.DataFrame, min_flights: int = 3) -> pd.DataFrame:
    """Real vs model power per bin from ``validation_by_flight`` rows (one mode).

    Needs ``payload_g, speed_ms, real_/sim_{cruise,hover_start,hover_end}_{wh,s}`` and
    ``cruise_mean_airspeed_ms``. Returns rows ``phase`` (cruise | hover), ``payload_g``,
    ``speed_ms`` (NaN for hover), ``n``, ``airspeed_median_ms``, ``real_*`` and ``model_*``
    median / quartiles (W) and ``error_pct`` (model median / real median - 1, %). Bins with
    fewer than ``min_flights`` flights are left out.
    """
    v = validation.copy()
    v["real_cruise_w"] = phase_power(v["real_cruise_wh"], v["real_cruise_s"])
    v["model_cruise_w"] = phase_power(v["sim_cruise_wh"], v["sim_cruise_s"])
    for who, pre in (("real", "real"), ("model", "sim")):
        e = v[f"{pre}_hover_start_wh"].fillna(0) + v[f"{pre}_hover_end_wh"].fillna(0)
        d = v[f"{pre}_hover_start_s"].fillna(0) + v[f"{pre}_hover_end_s"].fillna(0)
        v[f"{who}_hover_w"] = phase_power(e, d)
    rows = []
    for (pl, sp), g in v.groupby(["payload_g", "speed_ms"], sort=True):
        if len(g) < min_flights:
            continue
        row = {"phase": "cruise", "payload_g": int(pl), "speed_ms": float(sp), "n": len(g)}
        row["airspeed_median_ms"] = float(g["cruise_mean_airspeed_ms"].median())
        row.update(_stats(g["real_cruise_w"], "real"))
        row.update(_stats(g["model_cruise_w"], "model"))
        rows.append(row)
    for pl, g in v.groupby("payload_g", sort=True):
        if len(g) < min_flights:
            continue
        row = {"phase": "hover", "payload_g": int(pl), "speed_ms": np.nan, "n": len(g)}
        row["airspeed_median_ms"] = float(g["wind_speed_ms"].median())
        row.update(_stats(g["real_hover_w"], "real"))
        row.update(_stats(g["model_hover_w"], "model"))
        rows.append(row)
    out = pd.DataFrame(rows)
    out["error_pct"] = 100.0 * (out["model_median_w"] / out["real_median_w"] - 1.0)
    return out
