"""The M100 autopilot's mission timing, learned from training flights (planning mode).

A planner knows the route, the programmed speed and altitude and the payload, but not how long
a particular flight will hover or climb. What it can know is how this autopilot flies: its climb
and descent behaviour and the holds it makes, learned from earlier flights. :func:`fit_autopilot`
learns that from the training flights' phase durations (``flight_summary.csv``):

- take-off (climb) time: ``a + h / v_climb`` (least squares on the programmed altitude h);
- landing (descent) time: ``a + h / v_descent``;
- hover before cruise and after cruise: medians (s), the former per programmed speed (the data
  layer counts the acceleration up to the cruise-detection speed as hover, so it grows with speed);
- corner hold: the median of the training replays' corner holds;
- ground time with motors idling and motors-off idle time: medians.

:func:`planned_timing` turns it into the phase durations of one planned flight, which the replay
builder uses in place of the logged ones (``sim.experiments.exp1.replay``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pandas as pd

__all__ = ["AutopilotProfile", "fit_autopilot", "planned_timing"]


@dataclass(frozen=True)
class AutopilotProfile:
    """Timing behaviour of the autopilot (see the module docstring)."""

    climb_offset_s: float
    climb_speed_ms: float
    descent_offset_s: float
    descent_speed_ms: float
    hover_start_s_by_speed: tuple[tuple[float, float], ...]
    hover_end_s: float
    corner_hold_s: float
    ground_s: float
    idle_s: float
    n_flights: int

    def hover_start_s(self, speed_ms: float) -> float:
        """Hold before cruise at a programmed speed (nearest trained speed; linear between)."""
        xs = np.array([s for s, _ in self.hover_start_s_by_speed])
        ys = np.array([h for _, h in self.hover_start_s_by_speed])
        return float(np.interp(speed_ms, xs, ys))

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready dict (``hover_start_s_by_speed`` as ``{speed: seconds}``)."""
        d: dict[str, Any] = asdict(self)
        d["hover_start_s_by_speed"] = {f"{s:g}": h for s, h in self.hover_start_s_by_speed}
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> AutopilotProfile:
        """Inverse of :meth:`as_dict`; a missing or unknown key raises ``ValueError``."""
        if set(d) != set(cls.__dataclass_fields__):
            raise ValueError(
                f"autopilot profile: expected keys {sorted(cls.__dataclass_fields__)}, got "
                f"{sorted(d)}"
            )
        kw = dict(d)
        kw["hover_start_s_by_speed"] = tuple(
            sorted((float(k), float(v)) for k, v in d["hover_start_s_by_speed"].items())
        )
        kw["n_flights"] = int(d["n_flights"])
        return cls(**kw)


def _line(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(intercept, slope) of y on x; with a single distinct x the line goes through the origin
    (one altitude cannot separate the overhead from the climb speed)."""
    if np.unique(x).size < 2:
        return 0.0, float(np.median(y) / np.median(x))
    slope, icpt = np.polyfit(x, y, 1)
    return float(icpt), float(slope)


def fit_autopilot(summary: pd.DataFrame, corner_holds: pd.Series | None = None) -> AutopilotProfile:
    """Learn the timing from training flights (rows of ``flight_summary.csv``).

    Flights whose altitude varies in cruise are used for the holds but not for the climb and
    descent lines. ``corner_holds``: per-flight corner holds of the training replays (s).
    """
    need = [
        "altitude_m",
        "speed_ms",
        "takeoff_duration_s",
        "landing_duration_s",
        "hover_start_duration_s",
        "hover_end_duration_s",
        "ground_duration_s",
        "idle_duration_s",
    ]
    missing = [c for c in need if c not in summary.columns]
    if missing:
        raise ValueError(f"fit_autopilot: summary lacks column(s) {missing}")
    if len(summary) < 3:
        raise ValueError(f"fit_autopilot needs >= 3 training flights, got {len(summary)}")
    fixed = summary[np.isfinite(summary["altitude_m"].to_numpy(float))]
    h = fixed["altitude_m"].to_numpy(float)
    a_c, s_c = _line(h, fixed["takeoff_duration_s"].to_numpy(float))
    a_d, s_d = _line(h, fixed["landing_duration_s"].to_numpy(float))
    if not (s_c > 0 and s_d > 0):
        raise ValueError("fit_autopilot: climb/descent time does not grow with altitude")
    hs = summary.groupby("speed_ms")["hover_start_duration_s"].median()
    corner = (
        float(np.median(corner_holds)) if corner_holds is not None and len(corner_holds) else 0.0
    )
    return AutopilotProfile(
        climb_offset_s=a_c,
        climb_speed_ms=1.0 / s_c,
        descent_offset_s=a_d,
        descent_speed_ms=1.0 / s_d,
        hover_start_s_by_speed=tuple((float(k), float(v)) for k, v in hs.items()),
        hover_end_s=float(summary["hover_end_duration_s"].median()),
        corner_hold_s=corner,
        ground_s=float(summary["ground_duration_s"].median()),
        idle_s=float(summary["idle_duration_s"].median()),
        n_flights=len(summary),
    )


def planned_timing(
    profile: AutopilotProfile, altitude_m: float, speed_ms: float
) -> dict[str, float]:
    """Phase durations (s) the autopilot is expected to take for a mission."""
    if not (
        math.isfinite(altitude_m) and altitude_m > 0 and math.isfinite(speed_ms) and speed_ms > 0
    ):
        raise ValueError(
            f"planned_timing: altitude {altitude_m!r} and speed {speed_ms!r} must be > 0"
        )
    return {
        "takeoff_s": profile.climb_offset_s + altitude_m / profile.climb_speed_ms,
        "hover_start_s": profile.hover_start_s(speed_ms),
        "hover_end_s": profile.hover_end_s,
        "landing_s": profile.descent_offset_s + altitude_m / profile.descent_speed_ms,
        "corner_hold_s": profile.corner_hold_s,
        "ground_s": profile.ground_s,
        "idle_s": profile.idle_s,
    }
