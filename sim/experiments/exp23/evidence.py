"""The evidence class of every Experiment 2-3 number (issue 20: a claim lives inside its evidence).

Each row of the curves and tables is one operating condition: a platform of a parameter set, a
payload, a ground speed and a wind. Against the validated envelope of the calibration
(``results/exp1/envelope.csv``, :mod:`sim.analysis.envelope`) it is:

- ``arithmetic``: the paper's Eqs. (3)-(9) evaluated as written (model ``paper``): exact
  arithmetic of the paper's own model, no claim about a vehicle;
- ``inside``: our model, on the calibrated vehicle, inside the envelope (tested on real flights);
- ``extrapolated``: our model outside it: ``evidence_detail`` says which quantity lies outside
  and by how much (a transfer to another vehicle is always an extrapolation: it depends on the
  transfer rules of :mod:`sim.experiments.exp23.transfer`);
- ``n/a``: no number to classify (no optimum, a failed run).

The operating point of a row is the level flight at its airspeed (ground speed against the
wind; :func:`airspeed_ms`) with its payload, at the scenario's density.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import pandas as pd

from sim.analysis.envelope import Envelope, classify, operating_point
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "ARITHMETIC",
    "EVIDENCE_COLUMNS",
    "NOT_APPLICABLE",
    "add_evidence",
    "airspeed_ms",
    "exp2_evidence",
    "exp3_evidence",
    "headline_speed",
    "row_evidence",
    "spec_resolver",
]

ARITHMETIC = "arithmetic"
NOT_APPLICABLE = "n/a"
EVIDENCE_COLUMNS = ("evidence", "evidence_detail", "evidence_outside", "evidence_short")
_PAPER_DETAIL = "the paper's Eqs. (3)-(9) as written (exact arithmetic)"


def airspeed_ms(ground_speed_ms: float, wind_along_ms: float = 0.0, wind_cross_ms: float = 0.0):
    """Airspeed of a flight at ``ground_speed_ms`` with the wind's along-track component
    (+ tail) and cross component: ``hypot(v - w_along, w_cross)``."""
    return math.hypot(ground_speed_ms - wind_along_ms, wind_cross_ms)


def row_evidence(
    envelope: Envelope,
    spec_of: Callable[[str, str], PlatformSpec],
    platform: str,
    parameter_set: str,
    model: str,
    payload_kg: float,
    speed_ms: float,
    wind_along_ms: float = 0.0,
    wind_cross_ms: float = 0.0,
    rho: float = 1.18,
    why_missing: str = "no number",
) -> dict[str, str]:
    """``{evidence, evidence_detail, evidence_outside}`` of one row (module docstring;
    ``evidence_outside``: the quantities outside the envelope, ``;``-separated, ``vehicle`` for a
    transfer).

    ``spec_of(platform, parameter_set)`` gives the flown platform spec (the realistic file or
    the paper set's); ``platform`` is the base name (the vehicle the row is about).
    """
    if model == "paper":
        return {"evidence": ARITHMETIC, "evidence_detail": _PAPER_DETAIL, "evidence_outside": "",
                "evidence_short": "Eqs. (3)-(9)"}  # fmt: skip
    if not (math.isfinite(speed_ms) and math.isfinite(payload_kg)):
        return {"evidence": NOT_APPLICABLE, "evidence_detail": why_missing, "evidence_outside": "",
                "evidence_short": ""}  # fmt: skip
    spec = spec_of(platform, parameter_set)
    v_air = airspeed_ms(speed_ms, wind_along_ms, wind_cross_ms)
    wind = math.hypot(wind_along_ms, wind_cross_ms)
    point = operating_point(spec, payload_kg, v_air, wind, rho if math.isfinite(rho) else 1.18)
    ev = classify(envelope, point, vehicle=platform)
    return {
        **ev.as_columns(),
        "evidence_outside": ";".join(ev.outside),
        "evidence_short": ev.short(),
    }


def add_evidence(
    frame: pd.DataFrame,
    envelope: Envelope,
    spec_of: Callable[[str, str], PlatformSpec],
    speed_col: str,
    *,
    wind_cols: tuple[str, str] | None = None,
    rho_col: str | None = None,
    defaults: Mapping[str, Any] | None = None,
) -> pd.DataFrame:
    """``frame`` with :data:`EVIDENCE_COLUMNS` for every row (columns ``platform``,
    ``parameter_set``, ``model``, ``payload_kg`` and ``speed_col``; the wind components and the
    density from ``wind_cols`` / ``rho_col`` when given, else calm / 1.18 kg/m^3)."""
    d = {"parameter_set": "paper", "model": "sim", **(defaults or {})}
    cache: dict[tuple, dict[str, str]] = {}
    cols: dict[str, list[str]] = {k: [] for k in EVIDENCE_COLUMNS}
    for r in frame.to_dict("records"):
        wa = float(r[wind_cols[0]]) if wind_cols else 0.0
        wc = float(r[wind_cols[1]]) if wind_cols else 0.0
        key = (
            r["platform"], r.get("parameter_set", d["parameter_set"]), r.get("model", d["model"]),
            float(r["payload_kg"]), float(r[speed_col]), wa, wc,
            float(r[rho_col]) if rho_col else 1.18,
        )  # fmt: skip
        if key not in cache:
            cache[key] = row_evidence(envelope, spec_of, *key)
        for k in EVIDENCE_COLUMNS:
            cols[k].append(cache[key][k])
    return frame.assign(**cols)


def spec_resolver(variant: str) -> Callable[[str, str], PlatformSpec]:
    """``spec_of(platform, parameter_set)``: the paper set's file or the realistic set's
    transferred file (:func:`sim.experiments.exp23.exp2.set_platform`; its folder must be on
    the platform search path), loaded once each."""
    from sim.experiments.exp23.exp2 import set_platform
    from sim.vehicle.spec import load_platform

    cache: dict[tuple[str, str], PlatformSpec] = {}

    def spec_of(platform: str, parameter_set: str) -> PlatformSpec:
        key = (platform, parameter_set)
        if key not in cache:
            cache[key] = load_platform(set_platform(platform, parameter_set, variant))
        return cache[key]

    return spec_of


def headline_speed(table4: pd.DataFrame) -> pd.Series:
    """The optimum each Table 4 row reports: the closed loop over the grid and the speeds
    flown beyond it where there are some, else the grid's."""
    grid = pd.to_numeric(table4["v_opt_ms"], errors="coerce")
    if "v_opt_closed_loop_ms" not in table4:
        return grid
    return pd.to_numeric(table4["v_opt_closed_loop_ms"], errors="coerce").fillna(grid)


def exp2_evidence(
    tables: Mapping[str, pd.DataFrame],
    envelope: Envelope,
    spec_of: Callable[[str, str], PlatformSpec],
) -> dict[str, pd.DataFrame]:
    """Experiment 2's ``speed_curves`` and ``table4`` with the evidence of every row (calm air,
    at each row's speed; Table 4 at its headline optimum, :func:`headline_speed`)."""
    out = dict(tables)
    out["speed_curves"] = add_evidence(
        tables["speed_curves"], envelope, spec_of, "speed_ms", rho_col="rho_kgm3"
    )
    t4 = tables["table4"].assign(v_evidence_ms=headline_speed(tables["table4"]))
    out["table4"] = add_evidence(t4, envelope, spec_of, "v_evidence_ms").drop(
        columns="v_evidence_ms"
    )
    return out


def exp3_evidence(
    tables: Mapping[str, pd.DataFrame],
    envelope: Envelope,
    spec_of: Callable[[str, str], PlatformSpec],
) -> dict[str, pd.DataFrame]:
    """Experiment 3's ``scenario_curves`` and ``table3`` with the evidence of every row: each
    curve point at its speed in its wind; each Table 3 row at the ground speed its penalty is
    read at (the calm-air optimum's) in the scenario's wind."""
    out = dict(tables)
    wind = ("wind_along_ms", "wind_cross_ms")
    out["scenario_curves"] = add_evidence(
        tables["scenario_curves"], envelope, spec_of, "speed_ms", wind_cols=wind,
        rho_col="rho_kgm3",
    )  # fmt: skip
    out["table3"] = add_evidence(
        tables["table3"], envelope, spec_of, "v_base_opt_ms", wind_cols=wind, rho_col="rho_kgm3"
    )
    return out
