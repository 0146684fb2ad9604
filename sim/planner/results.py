"""Result types of the planner (frozen dataclasses with ``to_dict()`` for JSON).

Every result says which model answered (``model``: ``"quasi_steady"`` or ``"closed_loop"``),
which parcel drag was flown (``payload_drag_area_m2``, ``payload_drag_source``) and the evidence
class of the answer (``evidence``: ``inside`` the calibrated envelope, ``extrapolated`` or
``uncalibrated``; ``evidence_detail``: what lies outside and by how much, or why there is no
envelope; :mod:`sim.planner.evidence`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from sim.planner.base import jsonable

if TYPE_CHECKING:
    import numpy as np


def _plain(obj: Any, drop: tuple[str, ...] = ()) -> dict[str, Any]:
    """``obj``'s fields as plain JSON (NaN -> None), without ``drop``."""
    out = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj) if f.name not in drop}
    return jsonable({k: (v.to_dict() if hasattr(v, "to_dict") else v) for k, v in out.items()})


@dataclass(frozen=True)
class Trace:
    """A flight over time, for pictures: battery power, voltage, current and charge by phase.

    Attributes:
        t_s: sample times (s); the values hold from each sample to the next (quasi-steady
            model) or are the 10 Hz log samples (closed loop).
        power_w, voltage_v, current_a, soc: battery terminal values and state of charge.
        phase: phase name of each sample (:data:`sim.flight.mission.PHASES`).
    """

    t_s: np.ndarray
    power_w: np.ndarray
    voltage_v: np.ndarray
    current_a: np.ndarray
    soc: np.ndarray
    phase: tuple[str, ...]


@dataclass(frozen=True)
class Estimate:
    """Energy estimate of one mission.

    Attributes:
        platform, parameter_source: the platform and where its values came from.
        payload_kg, speed_ms: inputs.
        altitude_m: cruise height (for a route with heights: its highest waypoint height).
        distance_m: straight-line distance or the route's horizontal length (m).
        energy_wh: Eq. (1) energy of the whole flight (Wh); NaN if the flight failed early.
        flight_time_s: take-off to touchdown (or to the failure) (s).
        soc_landing: battery state of charge at the end of the flight (0-1).
        peak_current_a: largest battery current (A).
        battery_energy_wh: nominal stored energy of the full battery (Wh).
        reserve_fraction: required SoC at landing.
        completed: the simulated mission completed (landed) without failure.
        feasible: completed and ``soc_landing >= reserve_fraction``.
        reason: "ok" or why it is not feasible.
        wind_enu_ms: the constant air velocity used (towards, ENU); None with a wind file.
        wind_file: the wind file flown (per-piece wind along the route), or None.
        model: which model answered (``"quasi_steady"`` or ``"closed_loop"``).
        payload_drag_area_m2, payload_drag_source: the parcel's drag area added to the body's
            while a payload is carried (m^2), and where the value comes from.
        evidence, evidence_detail: the evidence class of the mission's worst operating point
            (:mod:`sim.planner.evidence`).
        trace: the flight over time (not part of ``to_dict``, not compared).
    """

    platform: str
    parameter_source: str
    payload_kg: float
    speed_ms: float
    altitude_m: float
    distance_m: float
    energy_wh: float
    flight_time_s: float
    soc_landing: float
    peak_current_a: float
    battery_energy_wh: float
    reserve_fraction: float
    completed: bool
    feasible: bool
    reason: str
    wind_enu_ms: tuple[float, float, float] | None
    wind_file: str | None
    model: str
    payload_drag_area_m2: float
    payload_drag_source: str
    evidence: str
    evidence_detail: str
    trace: Trace | None = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON dictionary (NaN -> None), without the trace."""
        return _plain(self, ("trace",))


@dataclass(frozen=True)
class OptimalSpeed:
    """Energy-optimal cruise speed over a speed grid.

    Attributes:
        v_opt_ms, e_min_wh: spline optimum (:func:`sim.analysis.stats.spline_optimum`).
        interior: False when the optimum sits at the edge of the feasible grid.
        interval_ms: (low, high) speeds whose spline energy is within ``tolerance`` of the
            minimum (the contiguous range around ``v_opt_ms``).
        tolerance: relative tolerance of the interval (0.01 = 1 %).
        user_speed_ms, user_energy_wh: the user's speed and its simulated energy (NaN if it
            failed).
        user_penalty: ``user_energy_wh / e_min_wh - 1``.
        speeds_ms, energies_wh: the speeds evaluated and their energies (NaN = the flight
            failed or the speed is beyond the platform's capability): the dense scan of the
            quasi-steady model, or the grid the closed loop flew.
        reserve_ok: per speed, the flight lands with the reserve.
        failed: per failed speed, the reason.
        estimate_at_opt: full :class:`Estimate` of a flight at ``v_opt_ms``.
        model: which model answered; method: how the optimum was found.
        payload_drag_area_m2, payload_drag_source: as in :class:`Estimate`.
        evidence, evidence_detail: those of the flight at the optimum (``estimate_at_opt``).
        scan_limit_ms, scan_limit: the top of the speeds evaluated and what set it (the
            vehicle's maximum level airspeed, or the speed grid given).
    """

    platform: str
    parameter_source: str
    payload_kg: float
    distance_m: float
    v_opt_ms: float
    e_min_wh: float
    interior: bool
    interval_ms: tuple[float, float]
    tolerance: float
    user_speed_ms: float
    user_energy_wh: float
    user_penalty: float
    speeds_ms: tuple[float, ...]
    energies_wh: tuple[float, ...]
    reserve_ok: tuple[bool, ...]
    failed: dict[str, str]
    estimate_at_opt: Estimate
    model: str
    method: str
    payload_drag_area_m2: float
    payload_drag_source: str
    evidence: str
    evidence_detail: str
    scan_limit_ms: float
    scan_limit: str

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON dictionary (NaN -> None)."""
        return _plain(self)


@dataclass(frozen=True)
class Endurance:
    """Hover endurance to the reserve.

    Attributes:
        endurance_s: time from take-off until the SoC reaches the reserve (s).
        to_cutoff_s: time from take-off until the battery reached cut-off (s).
        energy_to_reserve_wh: Eq. (1) energy drawn until the reserve is reached (Wh).
        mean_power_w: mean electrical power while hovering to the reserve (W).
        reserve_reached: False when the battery hit cut-off before the SoC reached the
            reserve (``endurance_s`` is then the time to cut-off).
        model, payload_drag_area_m2, payload_drag_source: as in :class:`Estimate`.
        evidence, evidence_detail: of the hover in the wind (as in :class:`Estimate`).
    """

    platform: str
    parameter_source: str
    payload_kg: float
    altitude_m: float
    reserve_fraction: float
    endurance_s: float
    to_cutoff_s: float
    energy_to_reserve_wh: float
    mean_power_w: float
    reserve_reached: bool
    model: str
    payload_drag_area_m2: float
    payload_drag_source: str
    evidence: str
    evidence_detail: str

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON dictionary (NaN -> None)."""
        return _plain(self)


@dataclass(frozen=True)
class Range:
    """Maximum straight-line range to the reserve at one cruise speed.

    Attributes:
        range_m: horizontal distance flown when the SoC reaches the reserve (m).  The
            descent and landing after that are paid from the reserve.
        to_cutoff_m: horizontal distance when the battery reached cut-off (m).
        flight_time_s: time from take-off to the reserve (s).
        energy_to_reserve_wh: energy drawn until the reserve is reached (Wh).
        reserve_reached: as in :class:`Endurance`.
        model, payload_drag_area_m2, payload_drag_source: as in :class:`Estimate`.
        evidence, evidence_detail: of the cruise in the wind (as in :class:`Estimate`).
    """

    platform: str
    parameter_source: str
    payload_kg: float
    speed_ms: float
    heading_deg: float
    altitude_m: float
    reserve_fraction: float
    range_m: float
    to_cutoff_m: float
    flight_time_s: float
    energy_to_reserve_wh: float
    reserve_reached: bool
    model: str
    payload_drag_area_m2: float
    payload_drag_source: str
    evidence: str
    evidence_detail: str

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON dictionary (NaN -> None)."""
        return _plain(self)
