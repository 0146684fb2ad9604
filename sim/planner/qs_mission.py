"""The planner's quasi-steady mission model: the closed loop's set-points and physics, no dynamics.

A mission (:mod:`sim.flight.mission`) compiles to the trajectory the closed loop tracks; its
set-points are constant-acceleration pieces (:meth:`sim.flight.trajectory.Trajectory.pieces`):
take-off, climb, the acceleration, cruise and deceleration of every leg (rest to rest at each
waypoint, like the closed loop), holds, descent and landing, with the speeds and accelerations
of the mission's :class:`~sim.flight.mission.FlightProfile`.  On each piece the rotors must
produce

    F = m (a + g e_z) - D(v - w),   D = body drag of the air-relative velocity

(``m`` with the payload, the drag area with the parcel's, ``a`` the piece's set-point
acceleration, ``w`` the wind), and :func:`sim.physics.quasi_steady.quasi_steady` solves thrust
and attitude for it with the rotors' in-plane force, then the per-rotor, motor, ESC and avionics
power: the functions the closed loop's power chain evaluates every control step.  The nose
points east on every piece because the closed loop holds yaw 0 (:mod:`sim.flight.mission`), which
orients the rotor layout for the wake interference the same way.

Sampling: a piece at constant velocity is evaluated once (at its mid-time height for the air
density and the wind); a piece that accelerates at nodes ``RAMP_STEP_S`` apart, and its energy is
the trapezoid rule over them, like Eq. (1) over the closed loop's 10 Hz log.  Each piece meets
the wind at its mid-time and mid-height (:class:`sim.planner.weather.WindProfile`) or the
environment's constant wind.

Touchdown: after the landing set-point reaches the ground the closed loop's land detector needs
ground contact at rest before it disarms the motors; the vehicle settles with its controller,
whose gains all scale with the inverse of the motor lag (``ControllerGains.from_platform``).
Measured on straight 2 km missions flown closed loop, that tail lasts 0.7-1.4 s after the
set-point's end and costs 0.26-0.36 s of hover power on the Iris and Typhoon H480 (motor lag
19 ms), 0.70-0.77 s on the M100 (40 ms) and 0.95-1.0 s on the octocopter (60 ms): 16-18 motor
lags.  The model flies it as a hover of ``TOUCHDOWN_MOTOR_LAGS`` motor lags at the landing
point (:func:`touchdown_s`).

All missions of one call are evaluated in one array call per platform (elementwise: a mission's
result does not depend on the others), so thousands of missions take seconds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sim.flight.mission import PHASE_CODE, Mission
from sim.flight.trajectory import Piece
from sim.physics.aero import parasite_drag
from sim.physics.atmosphere import Environment
from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.physics.quasi_steady import quasi_steady
from sim.planner.weather import WindProfile
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "RAMP_STEP_S",
    "TOUCHDOWN_MOTOR_LAGS",
    "FlightPlan",
    "PowerTimeline",
    "flight_pieces",
    "position_at",
    "power_timelines",
    "touchdown_s",
]

#: Node spacing (s) on accelerating pieces: the closed loop's 10 Hz log, over which Eq. (1)
#: integrates its energy.
RAMP_STEP_S = 0.1
#: Length of the touchdown hover in motor lags (module docstring: the closed loop's touchdown
#: tail measured at 16-18 motor lags of hover power).
TOUCHDOWN_MOTOR_LAGS = 18.0


def touchdown_s(spec: PlatformSpec) -> float:
    """The touchdown hover (s) of ``spec``: ``TOUCHDOWN_MOTOR_LAGS`` motor lags."""
    return TOUCHDOWN_MOTOR_LAGS * spec.motor_time_constant_s


def flight_pieces(mission: Mission, touchdown: float) -> tuple[Piece, ...]:
    """The mission's set-point pieces from the ground (body origin at rest = height 0), then
    the touchdown hover of ``touchdown`` seconds at the landing point (:func:`touchdown_s`)."""
    traj = mission.build(0.0)
    pieces = traj.pieces()
    goal = (float(traj.goal[0]), float(traj.goal[1]), 0.0)
    hover = Piece(traj.end_time, touchdown, goal, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                  PHASE_CODE["landing"])  # fmt: skip
    return (*pieces, hover)


def position_at(pieces: Sequence[Piece], t_s: float) -> tuple[float, float, float]:
    """Set-point position (ENU, m) at time ``t_s`` (clamped to the pieces' span)."""
    k = 0
    while k < len(pieces) - 1 and t_s >= pieces[k + 1].t0:
        k += 1
    pc = pieces[k]
    tau = min(max(t_s - pc.t0, 0.0), pc.duration)
    return tuple(  # type: ignore[return-value]
        pc.p0[i] + pc.v0[i] * tau + 0.5 * pc.accel[i] * tau * tau for i in range(3)
    )


@dataclass(frozen=True)
class FlightPlan:
    """One mission for the quasi-steady model.

    Attributes:
        pieces: :func:`flight_pieces` of the mission.
        mass_kg: take-off mass with the payload.
        drag_area_m2: body drag area C_d A with the parcel's (m^2).
        env: temperature, humidity, pressure (density by height) and the constant wind.
        wind: wind along the flight; ``None`` = ``env.wind_enu_ms`` everywhere.
    """

    pieces: tuple[Piece, ...]
    mass_kg: float
    drag_area_m2: float
    env: Environment
    wind: WindProfile | None = None


@dataclass(frozen=True)
class PowerTimeline:
    """Electrical power at the battery terminals over a flight, interval by interval.

    Attributes:
        t0_s, dt_s: start and length of each interval (s); contiguous from 0.
        power_w: mean electrical power over the interval (W).
        phase: phase index (:data:`sim.flight.mission.PHASES`) of each interval.
        steady: the interval is a constant-velocity piece (its trim is checked against the
            platform's limits).
        airspeed_ms, tilt_rad, thrust_per_rotor_n: the state at the interval's first node.
    """

    t0_s: np.ndarray
    dt_s: np.ndarray
    power_w: np.ndarray
    phase: np.ndarray
    steady: np.ndarray
    airspeed_ms: np.ndarray
    tilt_rad: np.ndarray
    thrust_per_rotor_n: np.ndarray

    @property
    def duration_s(self) -> float:
        """End of the last interval (s)."""
        return float(self.t0_s[-1] + self.dt_s[-1])


def _wind(plan: FlightPlan, t_s: float, h_m: float) -> tuple[float, float, float]:
    if plan.wind is None:
        return plan.env.wind_enu_ms
    return plan.wind.velocity_enu(t_s, h_m)


def _nodes(plan: FlightPlan) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Per piece: node arrays (velocity, acceleration, wind, rho) and interval arrays."""
    nodes: list[np.ndarray] = []
    ivals: list[np.ndarray] = []
    for pc in plan.pieces:
        d = pc.duration
        ramp = pc.accel != (0.0, 0.0, 0.0)
        n = max(1, math.ceil(d / RAMP_STEP_S - 1e-9)) if ramp else 1
        tau = np.linspace(0.0, d, n + 1) if ramp else np.array([0.5 * d])
        t_mid = pc.t0 + 0.5 * d
        h_mid = pc.p0[2] + 0.5 * d * pc.v0[2] + 0.125 * d * d * pc.accel[2]
        rho = plan.env.density(max(h_mid, 0.0))
        w = _wind(plan, t_mid, max(h_mid, 0.0))
        node = np.empty((len(tau), 10))
        for k in range(3):
            node[:, k] = pc.v0[k] + pc.accel[k] * tau
            node[:, 3 + k] = pc.accel[k]
            node[:, 6 + k] = w[k]
        node[:, 9] = rho
        nodes.append(node)
        if ramp:
            iv = np.empty((n, 5))
            iv[:, 0] = pc.t0 + tau[:-1]
            iv[:, 1] = np.diff(tau)
            iv[:, 2] = np.arange(n)  # first node (relative); the second is the next one
            iv[:, 3] = 1.0
        else:
            iv = np.array([[pc.t0, d, 0.0, 0.0, 0.0]])
        iv[:, 4] = pc.phase
        ivals.append(iv)
    return nodes, ivals


def power_timelines(spec: PlatformSpec, plans: Sequence[FlightPlan]) -> list[PowerTimeline]:
    """The :class:`PowerTimeline` of each plan flown by ``spec`` (one array call for all)."""
    per_plan = [_nodes(p) for p in plans]
    blocks: list[np.ndarray] = []
    mass: list[np.ndarray] = []
    cda: list[np.ndarray] = []
    for plan, (nodes, _) in zip(plans, per_plan, strict=True):
        k = sum(len(x) for x in nodes)
        blocks.extend(nodes)
        mass.append(np.full(k, plan.mass_kg))
        cda.append(np.full(k, plan.drag_area_m2))
    allnodes = np.concatenate(blocks)
    m = np.concatenate(mass)
    v = allnodes[:, 0:3]
    acc = allnodes[:, 3:6]
    v_air = v - allnodes[:, 6:9]
    rho = allnodes[:, 9]
    drag = np.stack(
        parasite_drag(v_air[:, 0], v_air[:, 1], v_air[:, 2], rho, np.concatenate(cda)), axis=-1
    )
    force = m[:, None] * (acc + np.array([0.0, 0.0, STANDARD_GRAVITY_MS2])) - drag
    nose = np.broadcast_to(np.array([1.0, 0.0]), (len(m), 2))  # yaw 0: nose east
    q = quasi_steady(spec, force, v_air, rho, nose)
    p_node = q.electrical_power_w
    tilt_node = np.arccos(np.clip(q.thrust_axis[:, 2], -1.0, 1.0))
    thrust_node = q.thrust_n / spec.n_rotors
    speed_node = np.sqrt(np.sum(v_air * v_air, axis=-1))
    out = []
    start = 0
    for nodes, ivals in per_plan:
        offs = np.cumsum([0, *(len(x) for x in nodes[:-1])]) + start
        iv = np.concatenate(ivals)
        first = np.concatenate(
            [o + x[:, 2].astype(np.int64) for o, x in zip(offs, ivals, strict=True)]
        )
        second = first + iv[:, 3].astype(np.int64)
        out.append(
            PowerTimeline(
                t0_s=iv[:, 0],
                dt_s=iv[:, 1],
                power_w=0.5 * (p_node[first] + p_node[second]),
                phase=iv[:, 4].astype(np.int8),
                steady=iv[:, 3] == 0.0,
                airspeed_ms=speed_node[first],
                tilt_rad=tilt_node[first],
                thrust_per_rotor_n=thrust_node[first],
            )
        )
        start += sum(len(x) for x in nodes)
    return out
