"""Platform parameter Monte Carlo for Experiment 2 (quasi-steady mission energy).

Flying every parameter draw closed loop would cost ~20 s of wall time per curve and draw, so the
parameter uncertainty is propagated through the quasi-steady mission energy of the *same*
physics (``sim.physics.quasi_steady.trim_power``, built from the per-rotor physics the closed
loop's power chain evaluates every control step):

    E_qs(v) = P_trim(v) * t_cruise(v) / 3600 + E_nc(v) * P_hover / P_hover,nominal

where ``t_cruise`` and ``E_nc`` (energy of take-off, climb, acceleration, deceleration, descent
and landing) come from the nominal closed-loop run at that speed, and ``P_hover`` is the trim
power at zero airspeed. A draw's energy is the nominal closed-loop energy times
``E_qs,draw / E_qs,nominal``, so the band is centred on the closed loop; how well ``E_qs,nominal``
reproduces the closed loop is recorded per point (:func:`quasi_steady_check`).

Each draw perturbs the parameters named in the config by a relative normal factor
``1 + sigma * z`` (the same factor at every speed: one draw = one realisation of the platform);
``z`` comes from ``np.random.default_rng`` seeded by the SHA-256 of the curve's key and the
configured seed, so curves are independent of each other and of run order.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from sim.experiments.exp23.points import seed_from_key
from sim.models.paper import paper_energy_wh, paper_params
from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH
from sim.physics.quasi_steady import trim_power
from sim.vehicle.spec import PlatformSpec, load_platform

__all__ = ["draw_factors", "perturb", "qs_energy_wh", "quasi_steady_check"]


def perturb(obj: Any, factors: Mapping[str, float]) -> Any:
    """Copy of a (nested) frozen dataclass with fields scaled: ``{"rotor.blade_cd0": 1.1}``."""
    changes: dict[str, Any] = {}
    nested: dict[str, dict[str, float]] = {}
    for path, f in factors.items():
        head, _, rest = path.partition(".")
        if not hasattr(obj, head):
            raise ValueError(f"{type(obj).__name__} has no field {head!r} (from {path!r})")
        if rest:
            nested.setdefault(head, {})[rest] = f
        else:
            value = getattr(obj, head)
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise ValueError(f"{path!r} is not a number in {type(obj).__name__}")
            changes[head] = type(value)(value * f) if isinstance(value, float) else value * f
    for head, sub in nested.items():
        changes[head] = perturb(getattr(obj, head), sub)
    return dataclasses.replace(obj, **changes)


def draw_factors(sigmas: Mapping[str, float], n: int, key: str, seed: int) -> list[dict]:
    """``n`` dicts of relative factors ``1 + sigma z`` (z standard normal, seeded by key)."""
    rng = np.random.default_rng(seed_from_key(f"{seed}|{key}"))
    names = sorted(sigmas)
    z = rng.standard_normal((n, len(names)))
    out = []
    for row in z:
        f = {
            name: 1.0 + float(sigmas[name]) * float(zi) for name, zi in zip(names, row, strict=True)
        }
        if min(f.values()) <= 0:
            raise ValueError(f"a parameter draw is not positive ({f}); reduce relative_sigma")
        out.append(f)
    return out


def qs_energy_wh(
    spec: PlatformSpec,
    payload_kg: float,
    speed_ms: float,
    t_cruise_s: float,
    e_noncruise_wh: float,
    p_hover_nominal_w: float,
    env: Environment,
    height_m: float,
) -> float:
    """Quasi-steady mission energy (module docstring) for one speed."""
    p_cruise = trim_power(spec, payload_kg, speed_ms, env=env, height_m=height_m)
    p_hover = trim_power(spec, payload_kg, 0.0, env=env, height_m=height_m)
    return (
        p_cruise.electrical_power_w * t_cruise_s / J_PER_WH
        + e_noncruise_wh * p_hover.electrical_power_w / p_hover_nominal_w
    )


def quasi_steady_check(row: Mapping[str, Any], env: Environment, height_m: float) -> dict:
    """Nominal quasi-steady vs closed-loop energy of one closed-loop row (cruise and total)."""
    spec = load_platform(row["platform"])
    tp = trim_power(spec, row["payload_kg"], row["speed_ms"], env=env, height_m=height_m)
    e_cruise_qs = tp.electrical_power_w * row["cruise_duration_s"] / J_PER_WH
    return {
        "cruise_energy_sim_wh": row["cruise_energy_wh"],
        "cruise_energy_qs_wh": e_cruise_qs,
        "cruise_error_pct": 100.0 * (e_cruise_qs / row["cruise_energy_wh"] - 1.0),
        "total_energy_sim_wh": row["energy_wh"],
        "total_energy_qs_wh": row["energy_wh"] - row["cruise_energy_wh"] + e_cruise_qs,
    }


def sim_param_curves(
    rows: list[Mapping[str, Any]],
    sigmas: Mapping[str, float],
    n: int,
    seed: int,
    env: Environment,
    height_m: float,
) -> np.ndarray:
    """Energy draws (n x speeds) of one closed-loop curve (rows sorted by speed)."""
    platform, payload = rows[0]["platform"], rows[0]["payload_kg"]
    spec = load_platform(platform)
    p_hover0 = trim_power(spec, payload, 0.0, env=env, height_m=height_m).electrical_power_w
    facs = draw_factors(sigmas, n, f"sim|{platform}|m={payload:g}", seed)
    out = np.full((n, len(rows)), np.nan)
    for j, r in enumerate(rows):
        if not np.isfinite(r["energy_wh"]):
            continue
        e_nc = r["energy_wh"] - r["cruise_energy_wh"]
        e0 = qs_energy_wh(
            spec, payload, r["speed_ms"], r["cruise_duration_s"], e_nc, p_hover0, env, height_m
        )
        for i, f in enumerate(facs):
            e = qs_energy_wh(
                perturb(spec, f),
                payload,
                r["speed_ms"],
                r["cruise_duration_s"],
                e_nc,
                p_hover0,
                env,
                height_m,
            )
            out[i, j] = r["energy_wh"] * e / e0
    return out


def paper_param_curves(
    platform: str,
    payload_kg: float,
    speeds: list[float],
    sigmas: Mapping[str, float],
    n: int,
    seed: int,
    distance_m: float,
    rho: float,
) -> np.ndarray:
    """Energy draws (n x speeds) of the paper's Eq. (9) with perturbed paper parameters."""
    base = paper_params(platform)
    facs = draw_factors(sigmas, n, f"paper|{platform}|m={payload_kg:g}", seed)
    out = np.empty((n, len(speeds)))
    for i, f in enumerate(facs):
        p = perturb(base, f)
        for j, v in enumerate(speeds):
            out[i, j] = paper_energy_wh(p, payload_kg, v, distance_m=distance_m, rho=rho)
    return out
