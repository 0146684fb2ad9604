"""The paper's own flight set: Table 2 on route + hover + ground flights.

The paper's Table 2 counts n = 80 flights at 0 g, 62 at 250 g and 66 at 500 g. The dataset has
67 route, 4 hover and 9 ground flights at 0 g (80), 62 route flights at 250 g and 66 at 500 g:
the paper's set reads as every flight except the single 750 g one (:func:`paper_counts` checks
the reading on the data). Our Table 2 uses the eligible route flights only; this module adds the
hover and ground flights so the paper's table can be set beside ours on the paper's set.

- **Route flights**: the closed-loop predictions of each validation mode (held-out folds).
- **Hover flights** (the log starts airborne at the hover height, no climb, no cruise): the
  calibrated model's quasi-steady power on the flight's measured states
  (:func:`sim.experiments.exp1.states.state_model`, the same per-rotor physics as the closed
  loop) times the logged airborne time, plus the ground phases. A steady hover needs no
  controller; the logged duration is used in every mode (a planner knows the commanded hover
  time). The hover flights are in no training fold, so the prediction is held out.
- **Ground flights** (motors idling or off, never airborne): the calibration's ground and idle
  powers times the logged phase durations. Their measured energies are 0-1.3 Wh (some are
  negative: the logger's current offset), so a percentage error on them is dominated by
  sub-watt offsets; the table reports the set with and without them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.experiments.exp1.calibration import Calibration, apply_calibration
from sim.experiments.exp1.states import measured_states, state_model
from sim.logs.rodrigues import from_rodrigues
from sim.physics.atmosphere import Environment
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "PAPER_SET_KINDS",
    "paper_counts",
    "paper_set_frame",
    "predict_ground_flight",
    "predict_hover_flight",
]

#: flight kinds of the paper's set (every payload it tabulates)
PAPER_SET_KINDS: tuple[str, ...] = ("route", "hover", "ground")


def paper_counts(summary: pd.DataFrame, paper_n: Mapping[str, int]) -> pd.DataFrame:
    """Flights per payload and kind beside the paper's n (``payload_g, route, hover, ground,
    total, paper_n, matches``)."""
    s = summary[summary["kind"].isin(PAPER_SET_KINDS)]
    c = s.groupby(["payload_g", "kind"]).size().unstack(fill_value=0)
    rows = []
    for pl, n in paper_n.items():
        r = c.loc[int(pl)] if int(pl) in c.index else pd.Series(dtype=int)
        counts = {k: int(r.get(k, 0)) for k in PAPER_SET_KINDS}
        total = sum(counts.values())
        rows.append(
            {"payload_g": int(pl), **counts, "total": total, "paper_n": int(n),
             "matches": total == int(n)}
        )  # fmt: skip
    return pd.DataFrame(rows)


def _phase_energy(row: Mapping[str, Any], cal: Calibration) -> float:
    """Ground + idle energy (Wh) at the calibration's powers over the logged durations."""
    e = 0.0
    for ph, p in (("ground", cal.ground_power_w), ("idle", cal.idle_power_w)):
        d = float(row.get(f"{ph}_duration_s", 0.0))
        e += p * (d if math.isfinite(d) else 0.0) / 3600.0
    return e


def predict_ground_flight(row: Mapping[str, Any], cal: Calibration) -> float:
    """Energy (Wh) of a flight that never leaves the ground."""
    if str(row.get("kind")) != "ground":
        raise ValueError(f"flight {row.get('flight')}: kind {row.get('kind')!r} is not 'ground'")
    return _phase_energy(row, cal)


def predict_hover_flight(
    samples: pd.DataFrame,
    row: Mapping[str, Any],
    spec: PlatformSpec,
    cal: Calibration,
    environment: Environment,
    grid_s: float,
) -> float:
    """Energy (Wh) of a hover flight: mean model power on its measured states x logged airborne
    time, plus the ground phases (module docstring)."""
    if str(row.get("kind")) != "hover":
        raise ValueError(f"flight {row.get('flight')}: kind {row.get('kind')!r} is not 'hover'")
    airborne_s = float(row["airborne_duration_s"])
    if not (math.isfinite(airborne_s) and airborne_s > 0):
        raise ValueError(f"flight {row.get('flight')}: no airborne time ({airborne_s!r})")
    payload_kg = float(row["payload_g"]) / 1000.0
    st = measured_states(from_rodrigues(samples), payload_kg, environment, grid_s)
    p, _ = state_model(apply_calibration(spec, cal, payload_kg), st, cal.package_drag_area_m2)
    if not np.all(np.isfinite(p)):
        raise ValueError(f"flight {row.get('flight')}: non-finite model power")
    return float(np.mean(p)) * airborne_s / 3600.0 + _phase_energy(row, cal)


def paper_set_frame(
    route_predictions: pd.DataFrame, static_predictions: pd.DataFrame, summary: pd.DataFrame
) -> pd.DataFrame:
    """One mode's flights of the paper's set: its route predictions (``flight, energy_sim_wh``)
    plus the hover and ground predictions, with ``kind, payload_g, energy_real_wh``."""
    cols = ["flight", "energy_sim_wh"]
    pred = pd.concat([route_predictions[cols], static_predictions[cols]], ignore_index=True)
    keep = ["flight", "kind", "payload_g", "speed_ms", "altitude_text", "energy_wh"]
    s = summary.loc[summary["kind"].isin(PAPER_SET_KINDS), keep]
    out = s.merge(pred, on="flight", how="inner").rename(columns={"energy_wh": "energy_real_wh"})
    out["error_pct"] = 100.0 * (out["energy_sim_wh"] / out["energy_real_wh"] - 1.0)
    return out.sort_values("flight").reset_index(drop=True)
