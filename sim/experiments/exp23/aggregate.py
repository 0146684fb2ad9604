"""Aggregation of Experiments 2 and 3: curves, spline optima, bands and tables.

Closed-loop batches (:mod:`sim.experiments.exp23.run`) are concatenated and joined with the paper's
Eqs. (3)-(9) (``sim.models.paper``) evaluated on the same grid. Optima come from
``sim.analysis.stats.spline_optimum`` (cubic spline, scipy) through every point with a finite
energy; infeasible points keep their (capacity-ignored) energy on the curve and are flagged.

Paper model under wind (Experiment 3, our extension: the paper does not state how wind enters
Eqs. (3)-(9)): the power terms are evaluated at the airspeed and the flight time at the ground
speed, ``E = P_total(v_air) * d / v_ground``; air density from the moist-air formula of each
scenario (the baseline too, so that penalties compare like with like).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis.stats import interval_summary, spline_optimum
from sim.experiments.exp23.points import (
    Scenario,
    exp3_shared_batches,
)
from sim.flight.status import ExitStatus
from sim.models.paper import paper_breakdown
from sim.physics.atmosphere import moist_air_density
from sim.physics.constants import J_PER_WH
from sim.tables import read_table
from sim.vehicle.spec import load_platform

__all__ = [
    "band",
    "concat_batches",
    "curve_optimum",
    "exp3_shared_beyond_keys",
    "nominal_curve",
    "paper_energy_wind_wh",
    "paper_feasibility",
    "paper_verdict",
    "shared_rows",
]

# Smallest airspeed handed to Eqs. (3)-(9), which divide by v only in Eq. (9) (not used here):
# at zero airspeed F_d v vanishes and P_total is the hover power (exact to ~1e-12 relative).
_MIN_AIRSPEED_MS = 1e-9
_NAN = float("nan")


def concat_batches(frames: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """Concatenate batch CSVs; every key must appear exactly once; rows sorted by key."""
    df = pd.concat(list(frames), ignore_index=True)
    dup = df["key"][df["key"].duplicated()]
    if len(dup):
        raise ValueError(f"points present in more than one batch: {sorted(set(dup))[:5]}")
    df["feasible"] = df["feasible"].astype(bool)
    df["infeasible_reason"] = ["" if pd.isna(x) else str(x) for x in df["infeasible_reason"]]
    return df.sort_values("key", kind="stable").reset_index(drop=True)


def shared_rows(
    cfg3: Mapping[str, Any], cfg2: Mapping[str, Any], exp2_batch_csvs: Sequence[str]
) -> list[pd.DataFrame]:
    """Rows of the Experiment 2 batch CSVs that Experiment 3 takes instead of flying them
    (:func:`sim.experiments.exp23.points.exp3_shared_batches`); raises if one is missing."""
    want = {p.key for ps in exp3_shared_batches(cfg3, cfg2).values() for p in ps}
    frames = [read_table(p, "exp23_points") for p in exp2_batch_csvs]
    got = [f[f["key"].isin(want)] for f in frames]
    have = set().union(*(set(f["key"]) for f in got)) if got else set()
    if have != want:
        raise ValueError(
            f"exp3: {len(want - have)} shared points missing from the exp2 batches, "
            f"e.g. {sorted(want - have)[:3]}"
        )
    return got


def exp3_shared_beyond_keys(
    cfg3: Mapping[str, Any], cfg2: Mapping[str, Any], exp2_beyond_csv: str
) -> list[str]:
    """Keys of the rows of an ``exp2_beyond`` file that are Experiment 3's calm curves above
    the grid (its cases in its baseline air, when the two fly the same mission)."""
    from sim.experiments.exp23.points import (
        baseline_scenario,
        cases_for_set,
        shares_missions,
        unnamed,
    )

    if not shares_missions(cfg3, cfg2):
        return []
    df = pd.read_csv(exp2_beyond_csv)
    if df.empty:
        return []
    base = unnamed(baseline_scenario(cfg3)).physics_key()
    keep = []
    for r in df.itertuples():
        case = (str(r.platform), float(r.payload_kg))
        if case in cases_for_set(cfg3, str(r.parameter_set)) and f"|{base}|" in str(r.key):
            keep.append(str(r.key))
    return keep


def curve_optimum(speeds: Sequence[float], energies: Sequence[float]) -> dict[str, Any]:
    """Spline optimum of one curve as a dict (:func:`sim.analysis.stats.spline_optimum`: never
    across a failed point; ``interior`` only when bracketed by flown speeds, else ``limit`` and
    ``note`` say where it sits). NaNs when there are too few valid points."""
    try:
        opt = spline_optimum(np.asarray(speeds, float), np.asarray(energies, float))
    except ValueError as exc:
        return {"v_opt_ms": _NAN, "e_min_wh": _NAN, "interior": False, "limit": "none",
                "note": str(exc)}  # fmt: skip
    note = f"not bracketed by flown speeds: {opt.limit}" if not opt.interior else ""
    if opt.gap_inside:
        note = (note + "; " if note else "") + "curve split at a failed point (no spline across it)"
    return {
        "v_opt_ms": opt.v_opt,
        "e_min_wh": opt.e_min,
        "interior": bool(opt.interior),
        "limit": opt.limit,
        "note": note,
    }


def paper_verdict(
    platform: str, payload_kg: float, energy_wh: float
) -> tuple[bool, str, ExitStatus]:
    """(feasible, reason, :class:`ExitStatus`) of a paper-model mission: the platform's thrust
    limit (``infeasible``) and its real pack's nominal energy (``battery_depleted``)."""
    spec = load_platform(platform)
    if payload_kg > spec.max_payload_kg:
        return (
            False,
            (
                f"infeasible: payload {payload_kg:g} kg above the thrust-share limit "
                f"({spec.max_payload_kg:.2f} kg)"
            ),
            ExitStatus.INFEASIBLE,
        )
    pack_wh = spec.battery.capacity_ah * spec.battery.nominal_voltage_v
    if energy_wh > pack_wh:
        why = f"needs {energy_wh:.1f} Wh > pack {pack_wh:.1f} Wh (nominal capacity)"
        return False, why, ExitStatus.BATTERY_DEPLETED
    return True, "", ExitStatus.OK


def paper_feasibility(platform: str, payload_kg: float, energy_wh: float) -> tuple[bool, str]:
    """(feasible, reason) of :func:`paper_verdict`."""
    return paper_verdict(platform, payload_kg, energy_wh)[:2]


def paper_energy_wind_wh(
    platform: str, payload_kg: float, speed_ms: float, scenario: Scenario, distance_m: float
) -> tuple[float, float]:
    """(energy Wh, rho) of the paper's equations in a scenario (module docstring)."""
    rho = moist_air_density(scenario.temperature_c, scenario.relative_humidity_pct)
    v_air = math.hypot(speed_ms - scenario.wind_along_ms, scenario.wind_cross_ms)
    b = paper_breakdown(
        platform, payload_kg, max(v_air, _MIN_AIRSPEED_MS), distance_m=distance_m, rho=rho
    )
    return b.p_total_w * distance_m / (speed_ms * J_PER_WH), rho


def band(draws: np.ndarray) -> tuple[float, float]:
    """2.5 and 97.5 % of the finite Monte Carlo draws; (NaN, NaN) when none is finite (the
    point is infeasible: its row says why), so that one such point never stops a table."""
    if not np.isfinite(np.asarray(draws, dtype=float)).any():
        return _NAN, _NAN
    s = interval_summary(draws)
    return s.lo, s.hi


def nominal_curve(sim: pd.DataFrame, platform: str, m: float, speeds: list[float]) -> pd.DataFrame:
    """The nominal (no turbulence, draw 0) closed-loop rows of one case, sorted by speed."""
    sel = sim[(sim["platform"] == platform) & (sim["payload_kg"] == m)]
    nom = sel[(sel["draw"] == 0) & (sel["turbulence_sigma_ms"] == 0)].sort_values("speed_ms")
    if list(nom["speed_ms"]) != speeds:
        raise ValueError(
            f"{platform} {m} kg: closed-loop speeds {list(nom['speed_ms'])} != configured {speeds}"
        )
    return nom
