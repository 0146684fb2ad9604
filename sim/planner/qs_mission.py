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


def _nodes(plan: FlightPlan) -> tuple[np.ndarray, np.ndarray]:
    """The plan's nodes (velocity, acceleration, wind, rho: ``(N, 10)``) and intervals (start,
    length, first node, 1 for a ramp, phase: ``(M, 5)``, first node relative to the plan)."""
    pcs = plan.pieces
    k = len(pcs)
    d = np.array([pc.duration for pc in pcs])
    t0 = np.array([pc.t0 for pc in pcs])
    p0z = np.array([pc.p0[2] for pc in pcs])
    v0 = np.array([pc.v0 for pc in pcs]).reshape(k, 3)
    acc = np.array([pc.accel for pc in pcs]).reshape(k, 3)
    phase = np.array([pc.phase for pc in pcs], dtype=float)
    ramp = np.any(acc != 0.0, axis=1)
    n = np.where(ramp, np.maximum(1, np.ceil(d / RAMP_STEP_S - 1e-9)), 1).astype(np.int64)
    # each piece meets the air (density, wind) of its mid-time and mid-height
    h_mid = np.maximum(p0z + 0.5 * d * v0[:, 2] + 0.125 * d * d * acc[:, 2], 0.0)
    air = np.array(
        [(*_wind(plan, float(t + 0.5 * dd), float(h)), plan.env.density(float(h)))
         for t, dd, h in zip(t0.tolist(), d.tolist(), h_mid.tolist(), strict=True)]
    ).reshape(k, 4)  # fmt: skip
    # node times within each piece: np.linspace(0, d, n + 1) on a ramp, d / 2 on a steady piece
    nn = np.where(ramp, n + 1, 1)
    piece = np.repeat(np.arange(k), nn)
    i = np.arange(len(piece)) - np.repeat(np.cumsum(nn) - nn, nn)
    step = (d / n)[piece]
    tau = np.where(ramp[piece], i * step, 0.5 * d[piece])
    last = ramp[piece] & (i == n[piece])
    tau[last] = d[piece][last]
    node = np.empty((len(piece), 10))
    for c in range(3):
        node[:, c] = v0[piece, c] + acc[piece, c] * tau
        node[:, 3 + c] = acc[piece, c]
    node[:, 6:10] = air[piece]
    # intervals: between consecutive nodes of a ramp, the whole of a steady piece
    first_node = np.cumsum(nn) - nn
    m = np.where(ramp, n, 1)
    ip = np.repeat(np.arange(k), m)
    j = np.arange(len(ip)) - np.repeat(np.cumsum(m) - m, m)
    node_at = first_node[ip] + j
    r = ramp[ip]
    iv = np.empty((len(ip), 5))
    iv[:, 0] = np.where(r, t0[ip] + tau[node_at], t0[ip])
    iv[:, 1] = np.where(r, tau[np.minimum(node_at + 1, len(tau) - 1)] - tau[node_at], d[ip])
    iv[:, 2] = node_at
    iv[:, 3] = r
    iv[:, 4] = phase[ip]
    return node, iv


def power_timelines(spec: PlatformSpec, plans: Sequence[FlightPlan]) -> list[PowerTimeline]:
    """The :class:`PowerTimeline` of each plan flown by ``spec`` (one array call for all)."""
    per_plan = [_nodes(p) for p in plans]
    allnodes = np.concatenate([nodes for nodes, _ in per_plan])
    m = np.concatenate([np.full(len(nodes), p.mass_kg) for p, (nodes, _) in
                        zip(plans, per_plan, strict=True)])  # fmt: skip
    cda = np.concatenate([np.full(len(nodes), p.drag_area_m2) for p, (nodes, _) in
                          zip(plans, per_plan, strict=True)])  # fmt: skip
    v = allnodes[:, 0:3]
    acc = allnodes[:, 3:6]
    v_air = v - allnodes[:, 6:9]
    rho = allnodes[:, 9]
    drag = np.stack(parasite_drag(v_air[:, 0], v_air[:, 1], v_air[:, 2], rho, cda), axis=-1)
    force = m[:, None] * (acc + np.array([0.0, 0.0, STANDARD_GRAVITY_MS2])) - drag
    nose = np.broadcast_to(np.array([1.0, 0.0]), (len(m), 2))  # yaw 0: nose east
    q = quasi_steady(spec, force, v_air, rho, nose)
    p_node = q.electrical_power_w
    tilt_node = np.arccos(np.clip(q.thrust_axis[:, 2], -1.0, 1.0))
    thrust_node = q.thrust_n / spec.n_rotors
    speed_node = np.sqrt(np.sum(v_air * v_air, axis=-1))
    out = []
    start = 0
    for nodes, iv in per_plan:
        first = start + iv[:, 2].astype(np.int64)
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
        start += len(nodes)
    return out
