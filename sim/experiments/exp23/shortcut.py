"""A long steady cruise flown in part: the steady-cruise window (Experiments 2-3).

A point of Experiments 2-3 is a straight mission (5 km): take-off, climb, acceleration, a cruise
at constant ground speed, deceleration, descent and landing. In calm air or a constant wind (no
turbulence) the closed loop settles during the cruise to a steady state (the velocity
integrals, the loop's slowest mode, decay with a time constant of 6-10 s on these platforms),
after which every control step repeats the previous one: thrust, attitude, power. Flying the
rest of a 2500-s cruise buys nothing, so such a point is flown with its cruise cut to
``settle_s + window_s`` (:func:`shortened`), and the result is extended (:func:`extend`):

- the short mission is the full one with the cruise ``delta_s`` shorter (``delta_s`` a multiple
  of the 10 Hz log period), so it flies the full mission's set-points, bit for bit, until its
  deceleration starts; deceleration, descent and landing then start from the same steady
  state, ``delta_s`` later in the full mission; a short flight that fails after that point
  (where it no longer is the full flight) is flown again in full
  (:func:`sim.experiments.exp23.run.run_batch`);
- the log gets, after the last cruise sample, ``delta_s`` of samples at the log rate holding
  the means of the last ``window_s`` of cruise (positions advanced along the track at the ground
  speed), and every later sample moves ``delta_s`` later and ``v delta_s`` along the track. The
  Eq. (1) energy is then exactly the short flight's plus the window's mean power times
  ``delta_s``; phase energies, durations, the mean cruise airspeed and the real-pack replay are
  computed from the extended log as for a full flight; a window that is not steady
  (:func:`steady`: the power or the distance to the set-point still moving) is not extended,
  the point is flown again in full;
- the flown pack (the scaled one of Experiments 2-3) is replayed on the extended power, step for
  step as the loop steps it at the log rate: its voltage, current and state of charge fill the
  added and later samples, and where it reaches its cut-off (a cold pack under load can, long
  before it is empty) the full flight would have stopped, and so does the result.

The error against the full flight is measured on every platform, parameter set, speed and wind
of the sweep (``python -m sim.experiments.exp23.shortcut``, README) and by ``tests/test_shortcut``
(slow: the full flights are the reference); ``exact: true`` in the configuration flies every
mission in full.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from sim.flight.lockstep import assemble
from sim.flight.mission import PHASE_CODE, StraightMission
from sim.flight.result import LOG_COLUMNS, Result, SimConfig
from sim.flight.status import ExitStatus
from sim.physics.battery import TheveninBattery
from sim.physics.constants import J_PER_WH
from sim.vehicle.spec import PlatformSpec

__all__ = ["CruiseWindow", "compare", "cruise_end_s", "extend", "shortened", "steady"]

_CRUISE = PHASE_CODE["cruise"]
_T, _X, _Y = (LOG_COLUMNS.index(c) for c in ("t_s", "x", "y"))
_XR, _YR = (LOG_COLUMNS.index(c) for c in ("x_ref", "y_ref"))
_P, _V, _I, _SOC = (LOG_COLUMNS.index(c) for c in ("power_w", "voltage_v", "current_a", "soc"))


@dataclasses.dataclass(frozen=True)
class CruiseWindow:
    """The part of a cruise that is flown: ``settle_s`` for the transient of the acceleration
    to decay, then ``window_s`` over which the steady power is measured (s); ``log_dt_s`` the
    log period (the cut is a multiple of it); at least ``min_cut_s`` must be saved."""

    settle_s: float = 120.0
    window_s: float = 30.0
    log_dt_s: float = 0.1
    min_cut_s: float = 10.0
    #: steady when, between the first and the last third of the window, the mean power moves
    #: by at most this fraction and the mean distance to the set-point by at most max_lag_m
    max_power_drift: float = 2e-6
    max_lag_m: float = 1e-3

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any] | None) -> CruiseWindow | None:
        """From the mission's ``steady_cruise`` mapping; ``None`` (or absent) = fly in full."""
        if not cfg:
            return None
        return cls(settle_s=float(cfg["settle_s"]), window_s=float(cfg["window_s"]))


def _cruise_s(mission: StraightMission) -> float:
    pieces = mission.build(0.0).pieces()
    return sum(p.duration for p in pieces if p.phase == _CRUISE)


def cruise_end_s(mission: Any) -> float:
    """When the cruise set-point of ``mission`` ends (its deceleration starts), s: a shortened
    mission flies the full one, bit for bit, until then."""
    pieces = mission.build(0.0).pieces()
    return max(p.t0 + p.duration for p in pieces if p.phase == _CRUISE)


def shortened(
    mission: StraightMission, window: CruiseWindow
) -> tuple[StraightMission, float] | None:
    """(the mission with its cruise ``delta_s`` shorter, ``delta_s``), or ``None`` when the
    cruise is too short to save ``window.min_cut_s``."""
    keep = window.settle_s + window.window_s
    n = math.floor((_cruise_s(mission) - keep) / window.log_dt_s)
    delta = n * window.log_dt_s
    if delta < window.min_cut_s:
        return None
    short = dataclasses.replace(
        mission, distance_m=mission.distance_m - mission.cruise_speed_ms * delta
    )
    return short, delta


def steady(rows: np.ndarray, window: CruiseWindow) -> bool:
    """Whether the log ``rows`` of a window are a steady cruise: between the window's first and
    last third the mean power moves by at most ``max_power_drift`` (relative) and the mean
    distance to the set-point by at most ``max_lag_m``. A cruise still settling, or a vehicle at
    its tilt limit falling further behind its set-point (a heavy one into a strong headwind),
    is not: its rest is not the window's."""
    n = len(rows) // 3
    if n < 2:
        return False
    p0, p1 = float(np.mean(rows[:n, _P])), float(np.mean(rows[-n:, _P]))
    lag = np.hypot(rows[:, _X] - rows[:, _XR], rows[:, _Y] - rows[:, _YR])
    drift = abs(p1 - p0) / max(abs(p0), 1e-12)
    return (
        drift <= window.max_power_drift
        and abs(lag[-n:].mean() - lag[:n].mean()) <= window.max_lag_m
    )


def extend(
    res: Result,
    spec: PlatformSpec,
    mission: StraightMission,
    delta_s: float,
    window: CruiseWindow,
    temperature_c: float,
    cfg: SimConfig,
) -> Result | None:
    """The result of the full ``mission`` from that of its :func:`shortened` form (module
    docstring); a failed or cruise-less flight is returned as it is, and ``None`` when the
    window is not steady (:func:`steady`): then only the full flight tells.

    ``spec`` is the flown platform (its pack), ``temperature_c`` the flight's, ``cfg`` its
    settings (the power chain at the log rate, ``power_dt_s == log_dt_s``). The flown pack is
    replayed on the extended power, step for step as the closed loop steps it: where it reaches
    its cut-off in the added or a later part, the full flight would have ended there, and so
    does the result (``BATTERY_DEPLETED``, the log cut at that step).
    """
    if cfg.power_dt_s is None or abs(cfg.power_dt_s - cfg.log_dt_s) > 1e-12:
        raise ValueError("extend needs the power chain at the log rate (power_dt_s = log_dt_s)")
    log = res.log
    phase = log["phase"].cat.codes.to_numpy(np.int64) if len(log) else np.empty(0, np.int64)
    cruise = np.flatnonzero(phase == _CRUISE)
    if not res.success or len(cruise) < 2:
        return res
    arr = log[list(LOG_COLUMNS)].to_numpy(dtype=float)
    e = int(cruise[-1])  # the last cruise sample
    t = arr[:, _T]
    win = cruise[t[cruise] >= t[e] - window.window_s - 1e-9]
    if len(win) < 2:
        return res
    if not steady(arr[win], window):
        return None
    tw, pw = t[win], arr[win, _P]
    p_mean = float(np.sum(0.5 * (pw[1:] + pw[:-1]) * np.diff(tw)) / (tw[-1] - tw[0]))
    n_add = round(delta_s / window.log_dt_s)
    h = math.radians(mission.heading_deg)
    ux, uy = math.sin(h), math.cos(h)
    v = mission.cruise_speed_ms
    add = np.repeat(arr[win].mean(axis=0)[None, :], n_add, axis=0)
    steps = np.arange(1, n_add + 1) * window.log_dt_s
    add[:, _T] = t[e] + steps
    add[:, _P] = p_mean
    for c, u in ((_X, ux), (_Y, uy), (_XR, ux), (_YR, uy)):
        add[:, c] = arr[e, c] + u * v * steps
    later = arr[e + 1 :].copy()
    later[:, _T] += n_add * window.log_dt_s
    for c, u in ((_X, ux), (_Y, uy), (_XR, ux), (_YR, uy)):
        later[:, c] += u * v * delta_s
    ext = np.concatenate([arr[: e + 1], add, later])
    phases = np.concatenate([phase[: e + 1], np.full(n_add, _CRUISE), phase[e + 1 :]])
    extra = {**res.extra, "cruise_cut_s": float(delta_s), "cruise_window_power_w": p_mean}
    # the flown pack on the extended power, one step per power step (the log rate) as in the loop
    pdt = round(cfg.power_dt_s / cfg.control_dt_s) * cfg.control_dt_s
    bat = TheveninBattery(spec.battery, temperature_c, cfg.initial_soc)
    steps, depleted, _ = bat.step_power_series(ext[:, _P], np.full(len(ext), pdt))
    k = len(steps) - 1
    ext[e + 1 : k + 1, _V] = steps[e + 1 :, 0]
    ext[e + 1 : k + 1, _I] = steps[e + 1 :, 1]
    ext[e + 1 : k + 1, _SOC] = steps[e + 1 :, 4]
    armed = res.extra.get("touchdown_t_s", math.nan) - res.flight_time_s
    if depleted and k > e:  # the full flight stops at that step (the pack's cut-off)
        ext, phases = ext[: k + 1], phases[: k + 1]
        t_k = float(ext[k, _T])
        extra["touchdown_t_s"] = math.nan
        extra["distance_m"] = math.hypot(ext[k, _X] - ext[0, _X], ext[k, _Y] - ext[0, _Y])
        pw = ext[:, _P]
        e_ctrl = float(np.sum(0.5 * (pw[1:] + pw[:-1])) * pdt) / J_PER_WH
        return assemble(
            spec, res.payload_kg, res.seed, ExitStatus.BATTERY_DEPLETED,
            f"battery depleted at t={t_k:.1f} s (soc={float(steps[k, 4]):.3f})", ext, phases,
            e_ctrl, math.nan, res.max_tracking_error_m, t_k - armed, res.wall_s, extra,
        )  # fmt: skip
    extra["touchdown_t_s"] = res.extra.get("touchdown_t_s", math.nan) + delta_s
    extra["distance_m"] = res.extra.get("distance_m", math.nan) + v * delta_s
    return assemble(
        spec, res.payload_kg, res.seed, res.status, res.reason, ext, phases,
        res.energy_control_rate_wh + p_mean * delta_s / J_PER_WH, res.landing_error_m,
        res.max_tracking_error_m, res.flight_time_s + delta_s, res.wall_s, extra,
    )  # fmt: skip


#: The row columns compared by :func:`compare` (relative differences).
COMPARED = (
    "energy_wh",
    "cruise_energy_wh",
    "energy_real_battery_wh",
    "real_pack_charge_ah",
    "flight_time_s",
    "mean_cruise_airspeed_ms",
)


def compare(full: Any, short: Any) -> Any:
    """Per class of points (platform, parameter set, wind along and across, temperature): the
    largest relative difference of each :data:`COMPARED` column between the rows of a run with
    the steady-cruise window (``short``) and one flying every mission in full (``full``), over
    the points both have, and how many verdicts (``feasible``, ``exit_status``) differ."""
    import pandas as pd

    keys = ["key"]
    both = full.merge(short, on=keys, suffixes=("_full", "_short"))
    if not len(both):
        raise ValueError("the two runs have no point in common")
    cls = ["platform_full", "parameter_set_full", "wind_along_ms_full", "wind_cross_ms_full",
           "temperature_c_full", "turbulence_sigma_ms_full"]  # fmt: skip
    out = []
    for name, g in both.groupby(cls, dropna=False):
        row: dict[str, Any] = dict(zip([c.removesuffix("_full") for c in cls], name, strict=True))
        row["points"] = len(g)
        for c in COMPARED:
            a, b = g[f"{c}_short"].to_numpy(float), g[f"{c}_full"].to_numpy(float)
            ok = np.isfinite(a) & np.isfinite(b) & (b != 0)
            row[f"max_rel_{c}"] = float(np.max(np.abs(a[ok] / b[ok] - 1.0))) if ok.any() else 0.0
        row["verdicts_differ"] = int(
            ((g["feasible_full"] != g["feasible_short"])
             | (g["exit_status_full"] != g["exit_status_short"])).sum()
        )  # fmt: skip
        out.append(row)
    return pd.DataFrame(out)


def main(argv: list[str] | None = None) -> int:
    """``python -m sim.experiments.exp23.shortcut FULL SHORT``: :func:`compare` the batch CSVs
    (``exp2/batches``, ``exp2/beyond_*``, ``exp3/batches``) under two ``resources`` folders, one
    flown in full (``exact: true``, or a run before the window existed) and one with it."""
    import argparse
    import json
    from pathlib import Path

    import pandas as pd

    ap = argparse.ArgumentParser(prog="python -m sim.experiments.exp23.shortcut")
    ap.add_argument("full", type=Path, help="resources folder of a run flown in full")
    ap.add_argument("short", type=Path, help="resources folder of a run with the window")
    ap.add_argument("-o", "--output", type=Path, help="write the per-class table as CSV")
    a = ap.parse_args(argv)

    def rows(root: Path) -> pd.DataFrame:
        files = sorted(root.glob("exp2/batches/*.csv")) + sorted(root.glob("exp2/beyond_*.csv"))
        files += sorted(root.glob("exp3/batches/*.csv"))
        if not files:
            ap.error(f"no batch CSVs under {root}")
        return pd.concat([pd.read_csv(f) for f in files], ignore_index=True)

    table = compare(rows(a.full), rows(a.short))
    if a.output:
        table.to_csv(a.output, index=False)
    worst = {c: float(table[f"max_rel_{c}"].max()) for c in COMPARED}
    summary = {"classes": len(table), "points": int(table["points"].sum()), "max_rel": worst,
               "verdicts_differ": int(table["verdicts_differ"].sum())}  # fmt: skip
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
