"""The electrical power chain of a multirotor: rotors -> motors -> ESCs -> battery.

:class:`PowerChain` is the per-step facade used by the runner: all rotors of the vehicle in one
array call of :func:`rotor_shaft_power` (warm-started inflow solve per rotor), and the rotors'
in-plane force (:func:`inplane_force_body`) that the runner applies to the body. The
quasi-steady path (:mod:`sim.physics.quasi_steady`: trim, calibration states) is built from the
same functions.

Per rotor i with thrust T_i, and the vehicle's air-relative velocity in the body frame
(v_x, v_y, v_z) (z = thrust axis; body rotation is neglected, all rotors see the same velocity):

- v_h = sqrt(T / (2 rho A)); v_i from Glauert's equation with the vortex-ring treatment
  (:mod:`sim.physics.aero`) for axial velocity v_z and in-plane speed hypot(v_x, v_y);
- wake interference: a rotor downstream of others meets extra inflow dv from their skewed wakes
  (:func:`sim.physics.aero.wake_interference_velocity`, strength ``rotor.wake_interference``);
- induced power kappa T (v_i + dv) (kappa (1 + a mu) in the model-form alternative,
  ``rotor.induced_mu_slope``); climb/parasite term T v_z, so the work of every drag force
  applied to the vehicle (body drag, profile H-force, rotor drag) appears through the tilt;
- tip speed Omega R = sqrt(T / (C_T rho A)); profile torque power sigma Cd0/8 rho A (Omega R)^3
  (1 + (K - 2) mu^2) with mu = V_inplane / (Omega R): the remaining 2 mu^2 of Leishman's K is the
  H-force's work, which the runner applies as a force (:data:`sim.physics.aero.H_FORCE_PROFILE_K`);
- shaft power = induced + T v_z + profile (clipped at 0 for the motor: no regeneration);
- motor input (Kv, R, I0 at Omega) -> / ESC efficiency; battery power = sum + avionics;
- Thevenin battery solves the current for that power (:mod:`sim.physics.battery`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from sim.physics.aero import (
    H_FORCE_PROFILE_K,
    hover_induced_velocity,
    induced_velocity_ratio,
    inplane_force_coefficient,
    profile_power,
    rotor_inplane_force,
    tip_speed_from_thrust,
    wake_alignment,
    wake_interference_velocity,
    wake_skew_sin2,
)
from sim.physics.atmosphere import Environment
from sim.physics.battery import TheveninBattery
from sim.physics.powertrain import esc_input_power, motor_input
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "PowerChain",
    "PowerSample",
    "inplane_force_body",
    "rotor_shaft_power",
]


class PowerSample(NamedTuple):
    """One step of the power chain (totals over all rotors; battery terminal values)."""

    voltage_v: float
    current_a: float
    electrical_power_w: float
    shaft_power_w: float
    induced_power_w: float
    profile_power_w: float
    soc: float
    depleted: bool


def rotor_shaft_power(
    spec: PlatformSpec, thrust_n, v_inplane_ms, v_axial_ms, rho, guess=0.0, flow_dir=None
):
    """Shaft power of rotors: (shaft_w, induced_w, profile_w, omega_rad_s, inflow_ratio).

    ``shaft_w = kappa T (v_i + dv) + T v_axial + P_profile`` (may be negative when windmilling;
    module docstring). All arguments may be arrays that broadcast together (e.g. every rotor of a
    vehicle, or every measured state); a rotor with ``T <= 0`` gives zeros and keeps its
    ``guess`` as inflow ratio. With wake interference (``spec.rotor.wake_interference > 0``) the
    last axis of ``thrust_n`` must be the vehicle's rotors (in ``spec.rotor_xy`` order) and
    ``flow_dir`` (shape ``(..., 2)``, default body +x) the unit direction of the in-plane
    air-relative velocity in body axes; the other arguments then broadcast as ``(..., 1)``.
    """
    rot = spec.rotor
    a = spec.disc_area_per_rotor_m2
    t = np.asarray(thrust_n, dtype=float)
    spinning = t > 0.0
    all_spinning = bool(spinning.all())
    if not all_spinning:
        t = np.where(spinning, t, 1.0)  # finite arithmetic below; zeroed at the end
    vh = hover_induced_velocity(t, rho, a)
    x = v_axial_ms / vh
    m = v_inplane_ms / vh
    r = induced_velocity_ratio(x, m, guess)
    omega_r = tip_speed_from_thrust(t, rho, a, rot.thrust_coefficient)
    mu = v_inplane_ms / omega_r
    kappa = rot.induced_power_factor
    if rot.induced_mu_slope != 0.0:
        kappa = kappa * (1.0 + rot.induced_mu_slope * mu)
    if rot.wake_interference > 0.0:
        vi = r * vh
        if not all_spinning:
            vi = np.where(spinning, vi, 0.0)
        d = flow_dir if flow_dir is not None else (1.0, 0.0)
        align = wake_alignment(spec.rotor_xy, d, spec.rotor_radius_m)
        s2 = wake_skew_sin2(v_inplane_ms, vi, v_axial_ms)
        dv = wake_interference_velocity(vi, s2, align, rot.wake_interference)
        p_ind = kappa * t * (vi + dv)
    else:
        p_ind = kappa * t * r * vh
    k_torque = rot.profile_k - H_FORCE_PROFILE_K
    p_pro = profile_power(rho, a, omega_r, rot.solidity, rot.blade_cd0, mu, k_torque)
    shaft = p_ind + t * v_axial_ms + p_pro
    omega = omega_r * (1.0 / spec.rotor_radius_m)
    if not all_spinning:
        out = [np.where(spinning, q, 0.0) for q in (shaft, p_ind, p_pro, omega)]
        return (*(q[()] for q in out), np.where(spinning, r, guess)[()])
    return shaft[()], p_ind[()], p_pro[()], omega[()], r[()]


def inplane_force_body(spec: PlatformSpec, thrust_n, v_air_body, rho):
    """Total in-plane rotor force (N, body axes): profile H-force plus rotor drag.

    ``thrust_n`` per rotor (last axis summed); ``v_air_body`` the vehicle's air-relative velocity
    in body axes (its x and y components set the force, which opposes them).
    """
    rot = spec.rotor
    t = np.asarray(thrust_n, dtype=float)
    tip = tip_speed_from_thrust(t, rho, spec.disc_area_per_rotor_m2, rot.thrust_coefficient)
    c = inplane_force_coefficient(
        rot.solidity, rot.blade_cd0, rot.thrust_coefficient, rot.rotor_drag_coefficient
    )
    hx, hy = rotor_inplane_force(t, tip, v_air_body[0], v_air_body[1], c)
    return np.sum(hx, axis=-1)[()], np.sum(hy, axis=-1)[()]


class PowerChain:
    """Stateful rotors -> motors -> ESC -> battery chain, stepped by the runner."""

    def __init__(self, spec: PlatformSpec, env: Environment, soc0: float = 1.0) -> None:
        self.spec = spec
        self.env = env
        self.battery = TheveninBattery(spec.battery, env.temperature_c, soc0)
        self._n = spec.n_rotors
        self._guess = np.ones(self._n)
        m = spec.motor
        self._motor = (m.kv_si, m.resistance_ohm, m.no_load_current_a)
        self._esc = m.esc_efficiency
        self._avionics = spec.avionics_power_w
        self.depleted = False

    def reset(self, soc0: float = 1.0) -> None:
        """Restore a fresh battery at ``soc0`` and clear the inflow warm starts."""
        self.battery = TheveninBattery(self.spec.battery, self.env.temperature_c, soc0)
        self._guess = np.ones(self._n)
        self.depleted = False

    def step(
        self,
        thrusts_n: Sequence[float] | np.ndarray,
        v_air_body: tuple[float, float, float],
        rho: float,
        dt: float,
    ) -> PowerSample:
        """Advance the chain by ``dt`` seconds at the given rotor thrusts and airspeed.

        ``v_air_body`` is the vehicle's velocity relative to the air in the body frame
        (z = thrust axis; body rotation is neglected, all rotors see the same velocity).
        Returns battery terminal V, I and power, and the summed shaft, induced and profile
        power of the rotors. The inflow solve of a rotor is warm-started from its previous
        root in climb and level flight.
        """
        vx, vy, vz = v_air_body
        t = np.asarray(thrusts_n, dtype=float)
        vxy = math.sqrt(vx * vx + vy * vy)
        flow = (vx / vxy, vy / vxy) if vxy > 0.0 else (1.0, 0.0)
        shaft, p_ind, p_pro, omega, r = rotor_shaft_power(
            self.spec, t, vxy, vz, rho, self._guess, flow
        )
        if vz >= 0.0:
            self._guess = r
        p_motor = motor_input(shaft, omega, *self._motor)[0]
        p_batt = esc_input_power(sum(p_motor.tolist()), self._esc) + self._avionics
        bs = self.battery.step_power(p_batt, dt)
        if bs.depleted:
            self.depleted = True
        return PowerSample(
            bs.voltage_v,
            bs.current_a,
            bs.voltage_v * bs.current_a,
            sum(shaft.tolist()),
            sum(p_ind.tolist()),
            sum(p_pro.tolist()),
            bs.soc,
            self.depleted,
        )

    def inplane_force_body(
        self,
        thrusts_n: Sequence[float] | np.ndarray,
        v_air_body: tuple[float, float, float],
        rho: float,
    ) -> tuple[float, float, float]:
        """Total in-plane rotor force (N, body frame): :func:`inplane_force_body`."""
        hx, hy = inplane_force_body(self.spec, thrusts_n, v_air_body, rho)
        return float(hx), float(hy), 0.0
