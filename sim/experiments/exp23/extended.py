"""Unconstrained energy-optimal cruise speed beyond the paper's 2-16 m/s grid (Experiment 2).

For Typhoon H480 and Octocopter the closed-loop optimum on the paper's grid sits at 16 m/s, the
grid edge, so Table 4's ``v_opt_ms`` there is only a bound. This module extends each curve with
the quasi-steady mission energy of the *same* physics as the closed loop (the trim power of
:func:`sim.physics.quasi_steady.trim_power`, which the closed loop's power chain evaluates
every control step; checked against the closed-loop cruise energy in ``quasi_steady_check.csv``):

    E_ext(v) = P_trim(v) * d_cruise(v) / v / 3600 + E_nc(v)

where the cruise distance ``d_cruise(v) = a0 + a1 v^2`` (a rest-to-rest trapezoidal profile
spends ``v^2 / (2 a)`` on each of acceleration and deceleration) and the non-cruise energy
``E_nc(v) = b0 + b1 v`` (take-off, climb, descent and landing do not depend on v; acceleration
and deceleration last ``v / a`` each) are least-squares fits to the closed-loop runs on the
grid. The fit's worst relative error against the closed-loop mission energy on the grid is
reported (``extended_fit_max_err_pct``).

The search runs from the grid's lowest speed to the platform's maximum feasible airspeed in
level flight: the largest ``v`` whose trim needs a tilt of at most ``spec.max_tilt_deg`` and a
rotor thrust of at most ``spec.max_thrust_per_rotor_n`` (bounded by ``max_speed_ms`` of the
config, a search bound), found by bisection (both are monotone in ``v``). The minimum is
located on a fine grid (``step_ms``) and refined by bounded Brent minimisation.

The paper's Eqs. (3)-(9) are extended the same way on the same range (they need no fit), cut
where the paper's propeller efficiency, linear in speed through its 8 and 16 m/s values,
reaches zero (``v_max_limit`` says so).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from sim.models.paper import paper_breakdown
from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH
from sim.physics.quasi_steady import max_level_airspeed, trim_power
from sim.vehicle.spec import load_platform

__all__ = ["MissionTerms", "extended_optimum", "paper_extended_optimum"]

_BISECT_TOL_MS = 1e-3  # m/s, resolution of the paper model's speed limit


def _minimise(
    fn: Callable[[float], float], lo: float, hi: float, step: float
) -> tuple[float, float, bool]:
    """(v, E(v), interior) of the minimum of ``fn`` on [lo, hi]: fine grid, then Brent."""
    grid = np.unique(np.append(np.arange(lo, hi, step), hi))
    e = np.array([fn(float(v)) for v in grid])
    k = int(np.nanargmin(e))
    if k == 0 or k == len(grid) - 1:
        return float(grid[k]), float(e[k]), False
    res = minimize_scalar(
        fn, bounds=(float(grid[k - 1]), float(grid[k + 1])), method="bounded",
        options={"xatol": 1e-6},
    )  # fmt: skip
    return float(res.x), float(res.fun), True


def _columns(
    v_opt: float,
    e_min: float,
    interior: bool,
    v_max: float,
    limit: str,
    fit_err_pct: float,
    method: str,
) -> dict[str, Any]:
    """The extended-optimum columns of Table 4."""
    return {
        "v_opt_extended_ms": v_opt,
        "e_min_extended_wh": e_min,
        "extended_interior": interior,
        "v_max_feasible_ms": v_max,
        "v_max_limit": limit,
        "extended_fit_max_err_pct": fit_err_pct,
        "extended_method": method,
    }


@dataclass(frozen=True)
class MissionTerms:
    """The closed-loop fits of the extension (module docstring): cruise distance
    ``a0 + a1 v^2`` and non-cruise energy ``b0 + b1 v`` of one curve, from its flown rows."""

    a0: float
    a1: float
    b0: float
    b1: float
    rows: tuple[Mapping[str, Any], ...]

    @classmethod
    def fit(cls, rows: Sequence[Mapping[str, Any]]) -> MissionTerms:
        """Least-squares fits to the finite closed-loop rows (``speed_ms``, ``energy_wh``,
        ``cruise_energy_wh``, ``cruise_duration_s``) of one case.

        Raises:
            ValueError: fewer than 3 finite rows.
        """
        ok = [r for r in rows if np.isfinite(r["energy_wh"]) and r["cruise_duration_s"] > 0]
        if len(ok) < 3:
            raise ValueError(
                f"extended optimum needs >= 3 finite closed-loop points, got {len(ok)}"
            )
        v = np.array([r["speed_ms"] for r in ok], float)
        d_c = np.array([r["cruise_duration_s"] for r in ok], float) * v
        a1, a0 = np.polyfit(v**2, d_c, 1)
        e_nc = np.array([r["energy_wh"] - r["cruise_energy_wh"] for r in ok], float)
        b1, b0 = np.polyfit(v, e_nc, 1)
        return cls(float(a0), float(a1), float(b0), float(b1), tuple(ok))

    def cruise_s(self, v):
        """Cruise time (s) at speed ``v`` (array-first)."""
        v = np.asarray(v, dtype=float)
        return (self.a0 + self.a1 * v * v) / v

    def noncruise_wh(self, v):
        """Non-cruise energy (Wh) at speed ``v`` (array-first)."""
        return self.b0 + self.b1 * np.asarray(v, dtype=float)

    def energy_wh(self, cruise_power_w, v, noncruise_scale=1.0):
        """Mission energy (Wh): cruise power x cruise time + non-cruise energy x
        ``noncruise_scale`` (array-first)."""
        return (
            np.asarray(cruise_power_w, dtype=float) * self.cruise_s(v) / J_PER_WH
            + self.noncruise_wh(v) * noncruise_scale
        )


def extended_optimum(
    rows: Sequence[Mapping[str, Any]],
    env: Environment,
    height_m: float,
    ext_cfg: Mapping[str, Any],
) -> dict[str, Any]:
    """Quasi-steady extended optimum of one closed-loop curve (module docstring).

    ``rows`` are the nominal closed-loop rows of one (platform, payload), with ``speed_ms``,
    ``energy_wh``, ``cruise_energy_wh`` and ``cruise_duration_s``; ``ext_cfg`` has
    ``max_speed_ms`` and ``step_ms``.
    """
    terms = MissionTerms.fit(rows)
    ok = terms.rows
    platform, payload = ok[0]["platform"], float(ok[0]["payload_kg"])
    spec = load_platform(platform)
    v = np.array([r["speed_ms"] for r in ok], float)

    def energy(s: float) -> float:
        p = trim_power(spec, payload, s, env=env, height_m=height_m).electrical_power_w
        return float(terms.energy_wh(p, s))

    fit_err = max(abs(energy(float(s)) / r["energy_wh"] - 1.0) for s, r in zip(v, ok, strict=True))
    v_max, limit = max_level_airspeed(spec, payload, env, height_m, float(ext_cfg["max_speed_ms"]))
    v_opt, e_min, interior = _minimise(energy, float(v.min()), v_max, float(ext_cfg["step_ms"]))
    method = (
        "quasi-steady: trim power of the same physics + closed-loop fits of cruise "
        "distance and non-cruise energy, searched up to the tilt/thrust limit"
    )
    return _columns(v_opt, e_min, interior, v_max, limit, 100.0 * fit_err, method)


def paper_extended_optimum(
    platform: str,
    payload_kg: float,
    v_lo: float,
    v_max: float,
    distance_m: float,
    rho: float,
    step_ms: float,
) -> dict[str, Any]:
    """The paper's Eqs. (3)-(9) minimised on ``[v_lo, v_max]`` (same range as the closed loop)."""

    def energy(s: float) -> float:
        return paper_breakdown(platform, payload_kg, s, distance_m=distance_m, rho=rho).energy_wh

    def defined(s: float) -> bool:
        try:
            energy(s)
        except ValueError:  # the paper's linear propeller efficiency has reached zero
            return False
        return True

    limit = "closed-loop platform limit"
    if not defined(v_max):
        lo, hi = v_lo, v_max
        while hi - lo > _BISECT_TOL_MS:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if defined(mid) else (lo, mid)
        v_max, limit = lo, "paper propeller-efficiency line reaches 0"
    v_opt, e_min, interior = _minimise(energy, v_lo, v_max, step_ms)
    method = "paper Eqs. (3)-(9) on the extended range"
    return _columns(v_opt, e_min, interior, v_max, limit, math.nan, method)
