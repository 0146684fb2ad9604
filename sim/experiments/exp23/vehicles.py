"""The vehicles of Experiments 2-3 under both parameter sets (``results/exp2/vehicles.csv``).

One row per platform, parameter set and payload: what the set gives the vehicle (mass, disc
area and loading, body drag area, rotor efficiency as the hover figure of merit, rotor drag,
the speed-shape parameter) and what follows from it in level flight at the mission's air
(quasi-steady trim of :mod:`sim.physics.quasi_steady`, the closed loop's physics): the maximum
level airspeed, its limit, and the airspeed of minimum electrical power (below it a headwind at
a fixed ground speed raises the airspeed towards the power minimum, above it away from it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

from sim.experiments.exp23.points import cases_for_set, parameter_sets
from sim.physics.atmosphere import Environment
from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.physics.quasi_steady import max_level_airspeed, trim_power
from sim.vehicle.spec import PlatformSpec

__all__ = ["min_power_airspeed", "vehicle_table"]

_SEARCH_CAP_MS = 80.0


def min_power_airspeed(
    spec: PlatformSpec, payload_kg: float, env: Environment, height_m: float, v_max_ms: float
) -> float:
    """Airspeed (m/s) of minimum level-flight electrical power on ``[0, v_max_ms]``: a 0.5 m/s
    scan, then bounded Brent minimisation around the lowest scan point."""

    def p(v: float) -> float:
        return trim_power(spec, payload_kg, v, env=env, height_m=height_m).electrical_power_w

    grid = np.arange(0.0, v_max_ms + 1e-9, 0.5)
    vals = np.array([p(float(v)) for v in grid])
    k = int(np.argmin(vals))
    if k == 0 or k == len(grid) - 1:
        return float(grid[k])
    res = minimize_scalar(p, bounds=(grid[k - 1], grid[k + 1]), method="bounded",
                          options={"xatol": 1e-4})  # fmt: skip
    return float(res.x)


def _figure_of_merit(spec: PlatformSpec, payload_kg: float, env: Environment, h: float) -> float:
    t = trim_power(spec, payload_kg, 0.0, env=env, height_m=h)
    rho = env.density(h)
    thrust = spec.total_mass(payload_kg) * STANDARD_GRAVITY_MS2
    ideal = thrust**1.5 / math.sqrt(2.0 * rho * spec.disc_area_m2)
    return ideal / t.shaft_power_w


def vehicle_table(
    cfg: Mapping[str, Any], spec_of: Callable[[str, str], PlatformSpec]
) -> pd.DataFrame:
    """One row per platform, parameter set and payload of Experiment 2's cases (module
    docstring). ``spec_of(platform, set)`` loads the set's platform."""
    env = Environment(
        temperature_c=float(cfg["environment"]["temperature_c"]),
        relative_humidity_pct=float(cfg["environment"]["relative_humidity_pct"]),
    )
    h = float(cfg["mission"]["altitude_m"])
    rows = []
    for ps in parameter_sets(cfg):
        for platform, m in cases_for_set(cfg, ps):
            spec = spec_of(platform, ps)
            try:
                v_max, limit = max_level_airspeed(spec, m, env, h, _SEARCH_CAP_MS)
                v_mp = min_power_airspeed(spec, m, env, h, v_max)
                fm = _figure_of_merit(spec, m, env, h)
            except ValueError as exc:
                v_max, limit, v_mp, fm = math.nan, f"cannot hover: {exc}", math.nan, math.nan
            weight = spec.total_mass(m) * STANDARD_GRAVITY_MS2
            rows.append({
                "platform": platform,
                "parameter_set": ps,
                "payload_kg": m,
                "mass_kg": spec.mass_kg,
                "n_rotors": spec.n_rotors,
                "rotor_radius_m": spec.rotor_radius_m,
                "disc_area_m2": spec.disc_area_m2,
                "disc_loading_n_m2": weight / spec.disc_area_m2,
                "hover_thrust_share": weight / spec.max_total_thrust_n,
                "drag_area_m2": spec.drag_coefficient * spec.frontal_area_m2,
                "induced_power_factor": spec.rotor.induced_power_factor,
                "blade_cd0": spec.rotor.blade_cd0,
                "rotor_drag_coefficient": spec.rotor.rotor_drag_coefficient,
                "induced_mu_slope": spec.rotor.induced_mu_slope,
                "wake_interference": spec.rotor.wake_interference,
                "figure_of_merit": fm,
                "v_max_ms": v_max,
                "v_max_limit": limit,
                "v_min_power_ms": v_mp,
                "battery_wh": spec.battery.energy_wh,
            })  # fmt: skip
    return pd.DataFrame(rows)
