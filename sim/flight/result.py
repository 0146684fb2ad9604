"""What a closed-loop run takes and gives: settings, the result, the log, Eq. (1) energy."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from sim.flight.status import ExitStatus
from sim.physics.constants import J_PER_WH
from sim.vehicle.spec import PlatformSpec, load_platform

__all__ = [
    "LOG_COLUMNS",
    "InfeasibleError",
    "Result",
    "SimConfig",
    "check_feasible",
    "energy_wh_eq1",
    "failed_result",
    "resolve_platform",
]

LOG_COLUMNS: tuple[str, ...] = (
    "t_s",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "roll",
    "pitch",
    "yaw",
    "airspeed_ms",
    "voltage_v",
    "current_a",
    "power_w",
    "soc",
    "x_ref",
    "y_ref",
    "z_ref",
    "thrust_n",
    "shaft_power_w",
    "rho_kgm3",
    "wind_e_ms",
    "wind_n_ms",
    "wind_u_ms",
)
N_LOG_COLUMNS = len(LOG_COLUMNS)


class InfeasibleError(ValueError):
    """The platform cannot hover with the payload within its thrust-share limit."""


@dataclass(frozen=True)
class SimConfig:
    """Numerical and safety settings of a run.

    Attributes:
        physics_dt_s: MuJoCo time step (implicitfast); 10 ms, see the module docstring.
        control_dt_s: controller/aero/power-chain period (50 Hz); a multiple of
            ``physics_dt_s``.
        log_dt_s: logging period (10 Hz like the Rodrigues data); a multiple of
            ``control_dt_s``.
        power_dt_s: period of the power chain (rotor power, motor, ESC, battery), held over
            the period like the actuator commands; ``None`` = every control step. A multiple of
            ``control_dt_s`` that divides ``log_dt_s``, so every logged V, I is freshly solved
            and Eq. (1) over the 10 Hz log is unchanged; only the battery state integrates at
            the coarser step (see the module docstring for the measured effect).
        divergence_tilt_margin_deg: a tilt beyond ``spec.max_tilt_deg`` plus this is divergence.
        max_altitude_excess_m: height above the highest set-point that counts as divergence.
        max_tracking_error_m: distance from the set-point that counts as divergence.
        waypoint_tolerance_m: a checkpoint (end of a mission segment) counts as reached
            when the vehicle passes within this distance of it, from ``waypoint_grace_s``
            before its schedule on (checkpoints in order): a heavy vehicle decelerating from a
            fast cruise is within it just before the schedule and overshoots just after.
        waypoint_grace_s: a checkpoint must be reached within this time after its schedule.
        landing_timeout_s: touchdown must be detected within this time after the landing
            set-point has reached the ground.
        land_detect_s: ground contact with |vz| below ``land_detect_speed_ms`` for this long
            is a touchdown (PX4 LNDMC_TRIG_TIME-like).
        land_detect_speed_ms: vertical speed threshold of the land detector.
        payload_offset_m: payload point mass below the body origin (see ``sim.vehicle.model``).
        initial_soc: battery state of charge at the start, in (0, 1].
        max_duration_s: hard limit of simulated time (None: derived from the mission).
    """

    physics_dt_s: float = 0.01
    control_dt_s: float = 0.02
    log_dt_s: float = 0.1
    power_dt_s: float | None = None
    divergence_tilt_margin_deg: float = 25.0
    max_altitude_excess_m: float = 100.0
    max_tracking_error_m: float = 25.0
    waypoint_tolerance_m: float = 5.0
    waypoint_grace_s: float = 30.0
    landing_timeout_s: float = 60.0
    land_detect_s: float = 0.5
    land_detect_speed_ms: float = 0.2
    payload_offset_m: float = 0.0
    initial_soc: float = 1.0
    max_duration_s: float | None = None

    def __post_init__(self) -> None:
        for k, v in self.__dict__.items():
            if k in ("max_duration_s", "power_dt_s") and v is None:
                continue
            ok = isinstance(v, int | float) and math.isfinite(v)
            ok = ok and (v >= 0.0 if k == "payload_offset_m" else v > 0.0)
            if not ok or (k == "initial_soc" and v > 1.0):
                raise ValueError(f"SimConfig.{k} must be a finite positive number, got {v!r}")
        k = self.control_dt_s / self.physics_dt_s
        if abs(k - round(k)) > 1e-9 or round(k) < 1:
            raise ValueError(
                f"SimConfig.control_dt_s ({self.control_dt_s}) must be an integer multiple of "
                f"physics_dt_s ({self.physics_dt_s})"
            )
        k = self.log_dt_s / self.control_dt_s
        if abs(k - round(k)) > 1e-9 or round(k) < 1:
            raise ValueError(
                f"SimConfig.log_dt_s ({self.log_dt_s}) must be an integer multiple of "
                f"control_dt_s ({self.control_dt_s})"
            )
        if self.power_dt_s is not None:
            k = self.power_dt_s / self.control_dt_s
            n = self.log_dt_s / self.power_dt_s
            if min(abs(k - round(k)), abs(n - round(n))) > 1e-9 or min(round(k), round(n)) < 1:
                raise ValueError(
                    f"SimConfig.power_dt_s ({self.power_dt_s}) must be an integer multiple of "
                    f"control_dt_s ({self.control_dt_s}) that divides log_dt_s ({self.log_dt_s})"
                )


@dataclass
class Result:
    """Outcome of one simulated flight.

    Attributes:
        success: True when the mission completed (landed, idle done) without divergence.
        reason: "ok" or why the run failed / stopped.
        energy_wh: Eq. (1), trapezoid of V*I over the 10 Hz log (NaN if there is no log).
        duration_s: simulated time covered by the log.
        log: 10 Hz DataFrame with ``LOG_COLUMNS`` + ``phase`` (z is the height of the body
            origin above its resting height, i.e. 0 on the ground; angles in radians, ZYX
            Euler, yaw from east counter-clockwise).
        phase_energy_wh: Eq. (1) energy per phase (intervals attributed to the phase at their
            start); sums to ``energy_wh``.
        energy_control_rate_wh: the same integral at the control rate.
        energy_sampling_error: ``energy_wh / energy_control_rate_wh - 1``.
        landing_error_m: horizontal distance between touchdown and the mission goal (NaN if no
            touchdown).
        max_tracking_error_m: largest distance from the position set-point while airborne
            (landing tail excluded).
        flight_time_s: time between leaving idle_before and touchdown (or the end).
        platform, payload_kg, seed: inputs.
        wall_s: wall-clock time of the run, the flight's share of its lockstep batch's (each step
            split equally among the vehicles flying in it); not deterministic, excluded from
            comparisons.
        extra: control/physics step counts, touchdown time, horizontal distance flown.
        status: :class:`sim.flight.status.ExitStatus`, how the flight ended (``reason`` has
            the details in words).
    """

    success: bool
    reason: str
    energy_wh: float
    duration_s: float
    log: pd.DataFrame
    phase_energy_wh: dict[str, float]
    energy_control_rate_wh: float
    energy_sampling_error: float
    landing_error_m: float
    max_tracking_error_m: float
    flight_time_s: float
    platform: str
    payload_kg: float
    seed: int
    wall_s: float = 0.0
    extra: dict[str, float] = field(default_factory=dict)
    status: ExitStatus = ExitStatus.OK


def energy_wh_eq1(t_s: Any, voltage_v: Any, current_a: Any) -> float:
    """Eq. (1): E = integral V(t) I(t) dt by the trapezoidal rule, in Wh.

    Raises:
        ValueError: on arrays of different length, fewer than 2 samples, or non-increasing time.
    """
    t = np.asarray(t_s, dtype=float)
    p = np.asarray(voltage_v, dtype=float) * np.asarray(current_a, dtype=float)
    if t.shape != p.shape or t.ndim != 1:
        raise ValueError("t_s, voltage_v and current_a must be 1-D arrays of equal length")
    if len(t) < 2:
        raise ValueError("energy_wh_eq1 needs at least 2 samples")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t_s must be strictly increasing")
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)) / J_PER_WH)


def resolve_platform(platform: str | PlatformSpec) -> PlatformSpec:
    """A spec as is, or the platform of that name."""
    if isinstance(platform, PlatformSpec):
        return platform
    return load_platform(platform)


def check_feasible(spec: PlatformSpec, payload_kg: float) -> None:
    """Raise :class:`InfeasibleError` if hover needs more than the allowed thrust share."""
    share = spec.hover_thrust_share(payload_kg)
    if share > spec.max_hover_thrust_share + 1e-12:
        raise InfeasibleError(
            f"platform {spec.name!r} cannot carry a payload of {payload_kg:g} kg: hover needs "
            f"{100 * share:.0f} % of maximum thrust, above the limit of "
            f"{100 * spec.max_hover_thrust_share:.0f} %; the largest feasible payload is "
            f"{spec.max_payload_kg:.3f} kg"
        )


def failed_result(
    spec: PlatformSpec,
    payload_kg: float,
    seed: int,
    status: ExitStatus,
    reason: str,
    wall: float = 0.0,
) -> Result:
    """A :class:`Result` of a flight that was not flown (or produced no log)."""
    return Result(
        success=False,
        reason=reason,
        energy_wh=math.nan,
        duration_s=0.0,
        log=pd.DataFrame(columns=[*LOG_COLUMNS, "phase"]),
        phase_energy_wh={},
        energy_control_rate_wh=math.nan,
        energy_sampling_error=math.nan,
        landing_error_m=math.nan,
        max_tracking_error_m=math.nan,
        flight_time_s=0.0,
        platform=spec.name,
        payload_kg=payload_kg,
        seed=seed,
        wall_s=wall,
        status=status,
    )
