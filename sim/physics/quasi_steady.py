"""Quasi-steady flight: thrust, attitude and electrical power for a required force.

The closed loop (:mod:`sim.flight.runner`) integrates the rigid body and lets the controller find
thrust and attitude. The quasi-steady path solves the same balance directly, for the states the
closed loop would settle to: given the force the rotors must produce (``m (a + g e_z)`` minus
the body drag) and the vehicle's velocity relative to the air, find the total thrust ``T`` (equal
on every rotor) and the thrust axis ``z_b`` such that

    T z_b + H(T, v_inplane) = F,   H = -c sum_i (T_i / (Omega R)_i) v_inplane

where ``v_inplane`` is the part of the air-relative velocity in the rotor plane and ``c`` the
in-plane force coefficient (profile H-force + rotor drag,
:func:`sim.physics.aero.inplane_force_coefficient`). The balance is solved by a fixed number of
fixed-point steps (the in-plane force is ~10 % of the thrust, so each step gains about one
decimal; 40 steps reach machine precision), elementwise, so that an element's result never
depends on the other elements of a batch. The power then comes from the same per-rotor physics as
the closed loop's power chain (:func:`sim.physics.power_chain.rotor_shaft_power`, motor, ESC,
avionics) at the battery terminals.

Users: the calibration of Experiment 1 (measured states), :func:`trim_power` (level flight,
power-vs-speed curves, the Monte Carlo of Experiment 2), :func:`level_flight` (the same balance
over arrays of air velocities, with wind: the calibration band of Experiments 2-3) and
:func:`max_level_airspeed` (its limits: :func:`limit_violated`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.physics.aero import inplane_force_coefficient, parasite_drag
from sim.physics.atmosphere import Environment
from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.physics.power_chain import rotor_shaft_power
from sim.physics.powertrain import esc_input_power, motor_input
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "QuasiSteady",
    "TrimPoint",
    "level_flight",
    "limit_violated",
    "max_level_airspeed",
    "quasi_steady",
    "required_rotor_force",
    "solve_thrust_attitude",
    "tilt_rad",
    "trim_power",
]

_FIXED_POINT_STEPS = 40
_BISECT_TOL_MS = 1e-3  # m/s, resolution of the maximum level airspeed


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt(np.sum(v * v, axis=-1))


def solve_thrust_attitude(spec: PlatformSpec, force_n, v_air_world, rho):
    """(total thrust (...), thrust axis (..., 3)) producing ``force_n`` (..., 3) with the rotors'
    in-plane force at air-relative velocity ``v_air_world`` (..., 3) (module docstring)."""
    f = np.asarray(force_n, dtype=float)
    v = np.asarray(v_air_world, dtype=float)
    rho = np.asarray(rho, dtype=float)
    rot = spec.rotor
    n = spec.n_rotors
    c = inplane_force_coefficient(
        rot.solidity, rot.blade_cd0, rot.thrust_coefficient, rot.rotor_drag_coefficient
    )
    # sum_i T_i / (Omega R)_i at equal thrust T/n: n sqrt(C_T rho A T / n)
    k = c * n * np.sqrt(rot.thrust_coefficient * rho * spec.disc_area_per_rotor_m2 / n)
    # by components (elementwise arithmetic is several times faster than sums over a last axis
    # of length 3, and gives the same bits: the sums run in the same order)
    fx, fy, fz = f[..., 0], f[..., 1], f[..., 2]
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    rx, ry, rz = fx, fy, fz
    for _ in range(_FIXED_POINT_STEPS):
        t = np.sqrt(rx * rx + ry * ry + rz * rz)
        zx, zy, zz = rx / t, ry / t, rz / t
        va = vx * zx + vy * zy + vz * zz
        kt = k * np.sqrt(t)  # the rotor force is f - h, h = -k sqrt(T) v_inplane
        rx = fx - -kt * (vx - va * zx)
        ry = fy - -kt * (vy - va * zy)
        rz = fz - -kt * (vz - va * zz)
    t = np.sqrt(rx * rx + ry * ry + rz * rz)
    return t, np.stack([rx / t, ry / t, rz / t], axis=-1)


@dataclass(frozen=True)
class QuasiSteady:
    """Quasi-steady state (arrays over the leading axes; powers in W, totals over rotors)."""

    thrust_n: np.ndarray
    thrust_axis: np.ndarray
    v_axial_ms: np.ndarray
    v_inplane_ms: np.ndarray
    induced_power_w: np.ndarray
    profile_power_w: np.ndarray
    shaft_power_w: np.ndarray
    motor_input_w: np.ndarray
    electrical_power_w: np.ndarray


def quasi_steady(spec: PlatformSpec, force_n, v_air_world, rho, nose_xy=None) -> QuasiSteady:
    """Thrust, attitude and power for the required rotor force ``force_n`` (world, (..., 3)).

    ``v_air_world`` (..., 3): the vehicle's velocity relative to the air; ``rho`` (...);
    ``nose_xy`` (..., 2): the horizontal direction of the nose (body +x), which orients the rotor
    layout against the airflow for the wake interference (default: into the horizontal
    air-relative velocity, i.e. nose first).
    """
    v = np.asarray(v_air_world, dtype=float)
    rho = np.asarray(rho, dtype=float)
    t, z = solve_thrust_attitude(spec, force_n, v, rho)
    v_ax = np.sum(v * z, axis=-1)
    v_in_vec = v - v_ax[..., None] * z
    v_in = _norm(v_in_vec)
    if nose_xy is None:
        hor = np.stack([v[..., 0], v[..., 1]], axis=-1)
        hn = _norm(hor)
        nose = np.where(hn[..., None] > 0, hor / np.where(hn > 0, hn, 1.0)[..., None], [1.0, 0.0])
    else:
        nose = np.asarray(nose_xy, dtype=float)
    # body axes: x = nose projected on the rotor plane, y = z cross x
    nx3 = np.concatenate([nose, np.zeros((*nose.shape[:-1], 1))], axis=-1)
    xb = nx3 - np.sum(nx3 * z, axis=-1)[..., None] * z
    xb = xb / _norm(xb)[..., None]
    yb = np.cross(z, xb)
    fx = np.sum(v_in_vec * xb, axis=-1)
    fy = np.sum(v_in_vec * yb, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        flow = np.where(v_in[..., None] > 0, np.stack([fx, fy], -1) / v_in[..., None], [1.0, 0.0])
    n = spec.n_rotors
    t_rot = np.repeat((t / n)[..., None], n, axis=-1)
    shaft, p_ind, p_pro, omega, _ = rotor_shaft_power(
        spec, t_rot, v_in[..., None], v_ax[..., None], rho[..., None], 0.0, flow
    )
    m = spec.motor
    p_motor = motor_input(shaft, omega, m.kv_si, m.resistance_ohm, m.no_load_current_a)[0]
    p_motor = np.sum(p_motor, axis=-1)
    p_elec = esc_input_power(p_motor, m.esc_efficiency) + spec.avionics_power_w
    return QuasiSteady(
        thrust_n=t,
        thrust_axis=z,
        v_axial_ms=v_ax,
        v_inplane_ms=v_in,
        induced_power_w=np.sum(p_ind, axis=-1),
        profile_power_w=np.sum(p_pro, axis=-1),
        shaft_power_w=np.sum(shaft, axis=-1),
        motor_input_w=p_motor,
        electrical_power_w=p_elec,
    )


def required_rotor_force(
    spec: PlatformSpec, payload_kg, accel, v_air, rho, extra_drag_area_m2=0.0
) -> np.ndarray:
    """The force the rotors must produce (..., 3, in N): m (a + g e_z) - D, with D the body's
    drag force -1/2 rho C_D A |v| v at the air velocity ``v_air`` (..., 3). ``payload_kg`` and
    ``extra_drag_area_m2`` (C_D A added to the body's, e.g. a parcel's) are one value or one
    per condition; ``accel`` (..., 3) or 0."""
    v = np.asarray(v_air, dtype=float)
    pay = np.asarray(payload_kg, dtype=float)
    mass = spec.total_mass(float(pay)) if pay.ndim == 0 else spec.mass_kg + pay
    cda = spec.drag_coefficient * spec.frontal_area_m2 + np.asarray(extra_drag_area_m2, float)
    drag = np.stack(parasite_drag(v[..., 0], v[..., 1], v[..., 2], rho, cda), axis=-1)
    up = np.asarray(accel, dtype=float) + np.array([0.0, 0.0, STANDARD_GRAVITY_MS2])
    return np.asarray(mass)[..., None] * up - drag


def _level(spec: PlatformSpec, payload_kg: float, v_air, rho, nose_xy):
    """(rotor force, :class:`QuasiSteady`) of steady level flight at air velocity ``v_air``."""
    v = np.asarray(v_air, dtype=float)
    force = required_rotor_force(spec, payload_kg, 0.0, v, rho)
    return force, quasi_steady(spec, force, v, rho, nose_xy)


def level_flight(
    spec: PlatformSpec, payload_kg: float, v_air_world, rho, nose_xy=None
) -> QuasiSteady:
    """Steady level flight (no acceleration) at the air-relative velocity ``v_air_world``
    (..., 3): the rotors carry the weight with the payload and balance the body drag of that
    air velocity (:func:`quasi_steady`, elementwise). ``rho`` broadcasts against the leading
    axes; ``nose_xy`` as in :func:`quasi_steady` (default: into the horizontal airflow).
    A zero air velocity is a hover (station keeping in calm air)."""
    return _level(spec, payload_kg, v_air_world, np.asarray(rho, dtype=float), nose_xy)[1]


def tilt_rad(thrust_axis) -> np.ndarray:
    """Tilt of the thrust axis (..., 3) from the vertical (rad)."""
    z = np.asarray(thrust_axis, dtype=float)
    return np.arctan2(np.hypot(z[..., 0], z[..., 1]), z[..., 2])


def limit_violated(spec: PlatformSpec, tilt, thrust_per_rotor_n) -> np.ndarray:
    """Which level-flight limit a trim breaks, elementwise: ``"tilt"`` (more than
    ``spec.max_tilt_deg``), ``"thrust"`` (more than ``spec.max_thrust_per_rotor_n`` per rotor)
    or ``""`` (within both)."""
    over_tilt = np.asarray(tilt, dtype=float) > math.radians(spec.max_tilt_deg)
    over_thrust = np.asarray(thrust_per_rotor_n, dtype=float) > spec.max_thrust_per_rotor_n
    return np.where(over_tilt, "tilt", np.where(over_thrust, "thrust", ""))


@dataclass(frozen=True)
class TrimPoint:
    """Quasi-steady level-flight trim at one airspeed (all powers in W, totals over rotors)."""

    airspeed_ms: float
    tilt_rad: float
    thrust_per_rotor_n: float
    parasite_drag_n: float
    h_force_n: float
    induced_power_w: float
    profile_power_w: float
    axial_power_w: float
    shaft_power_w: float
    motor_input_w: float
    electrical_power_w: float


def trim_power(
    spec: PlatformSpec,
    payload_kg: float,
    airspeed_ms: float,
    env: Environment | None = None,
    height_m: float = 0.0,
    rho: float | None = None,
) -> TrimPoint:
    """Level-flight trim at ``airspeed_ms`` (nose first, no wind, no acceleration).

    :func:`quasi_steady` with the weight and the body drag ``1/2 rho Cd A V^2`` as the force the
    rotors must balance. ``h_force_n`` is the magnitude of the rotors' in-plane force (profile
    H-force and rotor drag, in the rotor plane); ``electrical_power_w`` the power the battery
    must deliver (ESC input + avionics), before the battery's own internal losses.
    """
    if not (math.isfinite(airspeed_ms) and airspeed_ms >= 0.0):
        raise ValueError(f"airspeed_ms must be finite and >= 0, got {airspeed_ms!r}")
    env = env or Environment()
    if rho is None:
        rho = env.density(height_m)
    v = float(airspeed_ms)
    force, q = _level(spec, payload_kg, np.array([v, 0.0, 0.0]), np.asarray(rho), None)
    z = q.thrust_axis
    tilt = float(tilt_rad(z))
    t = float(q.thrust_n)
    inplane = force - t * z  # the rotors' in-plane force, in the rotor plane against the flow
    return TrimPoint(
        airspeed_ms=v,
        tilt_rad=tilt,
        thrust_per_rotor_n=t / spec.n_rotors,
        parasite_drag_n=float(force[0]),
        h_force_n=float(np.sqrt(np.sum(inplane * inplane))),
        induced_power_w=float(q.induced_power_w),
        profile_power_w=float(q.profile_power_w),
        axial_power_w=t * float(q.v_axial_ms),
        shaft_power_w=float(q.shaft_power_w),
        motor_input_w=float(q.motor_input_w),
        electrical_power_w=float(q.electrical_power_w),
    )


def max_level_airspeed(
    spec: PlatformSpec, payload_kg: float, env: Environment, height_m: float, cap_ms: float
) -> tuple[float, str]:
    """(largest level-flight airspeed within the tilt and thrust limits, the limiting one).

    The trim (:func:`trim_power`, in-plane rotor forces included) may need at most
    ``spec.max_tilt_deg`` of tilt and ``spec.max_thrust_per_rotor_n`` per rotor; both are
    monotone in the airspeed, so the limit is found by bisection to 1 mm/s. The limit is
    ``"tilt"``, ``"thrust"`` or ``"search bound"`` (when ``cap_ms`` itself is feasible).

    Raises:
        ValueError: ``cap_ms`` not positive, or the platform cannot hover with the payload.
    """
    if not (math.isfinite(cap_ms) and cap_ms > 0):
        raise ValueError(f"cap_ms must be a positive number, got {cap_ms!r}")

    def violated(v: float) -> str:
        t = trim_power(spec, payload_kg, v, env=env, height_m=height_m)
        return str(limit_violated(spec, t.tilt_rad, t.thrust_per_rotor_n))

    if violated(0.0):
        raise ValueError(f"{spec.name} with {payload_kg:g} kg cannot hover within its limits")
    if not violated(cap_ms):
        return cap_ms, "search bound"
    lo, hi = 0.0, cap_ms
    while hi - lo > _BISECT_TOL_MS:
        mid = 0.5 * (lo + hi)
        if violated(mid):
            hi = mid
        else:
            lo = mid
    return lo, violated(hi)
