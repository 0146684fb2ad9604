"""The electrical power chain of a multirotor: rotors -> motors -> ESCs -> battery.

:class:`PowerChain` is the per-step facade used by the runner: all rotors of a batch of K
vehicles (sharing rotors and motors) in one array call of :func:`rotor_shaft_power`
(warm-started inflow solve per rotor), a :class:`sim.physics.battery.BatteryBank`, and the
rotors' in-plane force that the runner applies to the body (:func:`inplane_force_body`, and
:meth:`PowerChain.inplane_force_batch` for a batch). The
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

import numba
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
from sim.physics.battery import BatteryBank, TheveninBattery
from sim.physics.powertrain import esc_input_power, motor_input
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "PowerChain",
    "PowerChainBatch",
    "PowerSample",
    "inplane_force_body",
    "power_chain_key",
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


@numba.njit(cache=True)
def _row_sum_2d(a):
    out = np.empty(a.shape[0])
    for k in range(a.shape[0]):
        acc = a[k, 0]
        for j in range(1, a.shape[1]):
            acc += a[k, j]
        out[k] = acc
    return out


@numba.njit(cache=True)
def _inplane_flow(vb):
    """Per vehicle (rows of ``vb``, air-relative velocity in body axes): in-plane speed (K, 1),
    axial velocity (K, 1), unit in-plane flow direction (K, 2; +x when there is no in-plane
    flow) and whether the inflow warm start is kept (climb or level flight, (K, 1))."""
    k = vb.shape[0]
    vxy = np.empty((k, 1))
    vz = np.empty((k, 1))
    flow = np.empty((k, 2))
    climb = np.empty((k, 1), dtype=np.bool_)
    for j in range(k):
        vx, vy = vb[j, 0], vb[j, 1]
        v = math.sqrt(vx * vx + vy * vy)
        vxy[j, 0] = v
        vz[j, 0] = vb[j, 2]
        if v > 0.0:
            flow[j, 0], flow[j, 1] = vx / v, vy / v
        else:
            flow[j, 0], flow[j, 1] = 1.0, 0.0
        climb[j, 0] = vb[j, 2] >= 0.0
    return vxy, vz, flow, climb


def _row_sum(a: np.ndarray) -> np.ndarray:
    """Sum over the last axis in a fixed left-to-right order (independent of the batch)."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 2 and a.flags.c_contiguous:
        return _row_sum_2d(a)
    return _row_sum_2d(np.ascontiguousarray(a.reshape(-1, a.shape[-1]))).reshape(a.shape[:-1])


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
    return _row_sum(hx)[()], _row_sum(hy)[()]


def power_chain_key(spec: PlatformSpec) -> tuple:
    """What vehicles must share to be stepped by one :class:`PowerChain` (rotors and motors)."""
    return (
        spec.n_rotors,
        spec.rotor,
        spec.motor,
        spec.disc_area_per_rotor_m2,
        spec.rotor_radius_m,
        tuple(map(tuple, np.asarray(spec.rotor_xy, dtype=float).tolist())),
    )


class PowerChainBatch(NamedTuple):
    """One step of a batch of power chains: arrays of length K (see :class:`PowerSample`)."""

    voltage_v: np.ndarray
    current_a: np.ndarray
    electrical_power_w: np.ndarray
    shaft_power_w: np.ndarray
    induced_power_w: np.ndarray
    profile_power_w: np.ndarray
    soc: np.ndarray
    depleted: np.ndarray


class PowerChain:
    """Stateful rotors -> motors -> ESC -> battery chains of K vehicles, stepped together.

    ``PowerChain(spec, env, soc0)`` is one vehicle; :meth:`batch` builds K vehicles that share
    rotors and motors (:func:`power_chain_key`; batteries, avionics and environments are per
    vehicle). Row k of every array is vehicle k, and its numbers are the ones it would get
    alone: every operation is elementwise or a fixed-order sum over its own rotors.
    """

    def __init__(self, spec: PlatformSpec, env: Environment, soc0: float = 1.0) -> None:
        self._init([spec], [env], [soc0])

    @classmethod
    def batch(
        cls,
        specs: Sequence[PlatformSpec],
        envs: Sequence[Environment],
        soc0: Sequence[float],
    ) -> PowerChain:
        """K vehicles' chains (``specs``, ``envs``, ``soc0`` of equal length K >= 1)."""
        if not (len(specs) == len(envs) == len(soc0) >= 1):
            raise ValueError("PowerChain.batch needs specs, envs and soc0 of one length >= 1")
        keys = {power_chain_key(s) for s in specs}
        if len(keys) > 1:
            raise ValueError("PowerChain.batch: the vehicles must share rotors and motors")
        pc = cls.__new__(cls)
        pc._init(list(specs), list(envs), list(soc0))
        return pc

    def _init(self, specs: list, envs: list, soc0: list) -> None:
        spec = specs[0]
        self.spec = spec
        self.env = envs[0]
        self._specs, self._envs = specs, envs
        self._n = spec.n_rotors
        m = spec.motor
        self._motor = (m.kv_si, m.resistance_ohm, m.no_load_current_a)
        self._esc = m.esc_efficiency
        self._avionics = np.array([s.avionics_power_w for s in specs], dtype=float)
        self.reset_all(soc0)

    def reset_all(self, soc0: Sequence[float]) -> None:
        """Fresh batteries at ``soc0`` (one per vehicle), inflow warm starts cleared."""
        self.batteries = [
            TheveninBattery(s.battery, e.temperature_c, float(q))
            for s, e, q in zip(self._specs, self._envs, soc0, strict=True)
        ]
        self.bank = BatteryBank(self.batteries)
        k = len(self._specs)
        self._guess = np.ones((k, self._n))
        self.depleted_all = np.zeros(k, dtype=np.bool_)

    def reset(self, soc0: float = 1.0) -> None:
        """Restore fresh batteries at ``soc0`` and clear the inflow warm starts."""
        self.reset_all([soc0] * len(self._specs))

    @property
    def depleted(self) -> bool:
        """Whether (every vehicle's) battery has been depleted."""
        return bool(self.depleted_all.all())

    @property
    def battery(self) -> TheveninBattery:
        """The battery of a one-vehicle chain, with its current state."""
        if len(self._specs) != 1:
            raise ValueError("battery is for a one-vehicle PowerChain; use .bank")
        b = self.batteries[0]
        b.soc, b.v_rc = float(self.bank.soc[0]), float(self.bank.v_rc[0])
        return b

    def select(self, keep: np.ndarray) -> None:
        """Keep only the vehicles ``keep`` (indices or a boolean mask), in that order."""
        idx = np.arange(len(self._specs))[keep]
        self._specs = [self._specs[i] for i in idx]
        self._envs = [self._envs[i] for i in idx]
        self.batteries = [self.batteries[i] for i in idx]
        self.bank.select(idx)
        self._avionics = self._avionics[idx]
        self._guess = np.ascontiguousarray(self._guess[idx])
        self.depleted_all = self.depleted_all[idx]

    def step_batch(
        self, thrusts_n: np.ndarray, v_air_body: np.ndarray, rho: np.ndarray, dt: float
    ) -> PowerChainBatch:
        """Advance every chain by ``dt`` s: thrusts (K, n), air-relative velocity (K, 3) body.

        ``v_air_body`` is each vehicle's velocity relative to the air in its body frame
        (z = thrust axis; body rotation is neglected, all rotors see the same velocity);
        ``rho`` (K,) the air density. Returns battery terminal V, I and power, and the summed
        shaft, induced and profile power of each vehicle's rotors. The inflow solve of a rotor
        is warm-started from its previous root in climb and level flight.
        """
        t = np.asarray(thrusts_n, dtype=float)
        vxy, vz, flow, climb = _inplane_flow(np.ascontiguousarray(v_air_body, dtype=float))
        rho_c = np.asarray(rho, dtype=float)[:, None]
        shaft, p_ind, p_pro, omega, r = rotor_shaft_power(
            self.spec, t, vxy, vz, rho_c, self._guess, flow
        )
        np.copyto(self._guess, r, where=climb)
        p_motor = motor_input(shaft, omega, *self._motor)[0]
        p_batt = esc_input_power(_row_sum(p_motor), self._esc) + self._avionics
        volt, amp, soc, dep = self.bank.step_power(p_batt, dt)
        self.depleted_all = self.depleted_all | dep
        return PowerChainBatch(
            volt,
            amp,
            volt * amp,
            _row_sum(shaft),
            _row_sum(p_ind),
            _row_sum(p_pro),
            soc,
            self.depleted_all.copy(),
        )

    def step(
        self,
        thrusts_n: Sequence[float] | np.ndarray,
        v_air_body: tuple[float, float, float],
        rho: float,
        dt: float,
    ) -> PowerSample:
        """:meth:`step_batch` of a one-vehicle chain, as floats."""
        if len(self._specs) != 1:
            raise ValueError("step is for a one-vehicle PowerChain; use step_batch")
        b = self.step_batch(
            np.asarray(thrusts_n, dtype=float)[None, :],
            np.asarray(v_air_body, dtype=float)[None, :],
            np.array([float(rho)]),
            dt,
        )
        return PowerSample(*(bool(v[0]) if i == 7 else float(v[0]) for i, v in enumerate(b)))

    def inplane_force_batch(
        self, thrusts_n: np.ndarray, v_air_body: np.ndarray, rho: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Each vehicle's total in-plane rotor force (N, body x and y; arrays (K,))."""
        vb = (v_air_body[:, 0:1], v_air_body[:, 1:2])
        return inplane_force_body(self.spec, thrusts_n, vb, np.asarray(rho)[:, None])

    def inplane_force_body(
        self,
        thrusts_n: Sequence[float] | np.ndarray,
        v_air_body: tuple[float, float, float],
        rho: float,
    ) -> tuple[float, float, float]:
        """Total in-plane rotor force (N, body frame): :func:`inplane_force_body`."""
        hx, hy = inplane_force_body(self.spec, thrusts_n, v_air_body, rho)
        return float(hx), float(hy), 0.0
