"""The electrical power chain of a multirotor: rotors -> motors -> ESCs -> battery.

Each effect is one function of floats or arrays (:func:`rotor_inflow`, :func:`rotor_power`, the
aerodynamics of :mod:`sim.physics.aero`, :mod:`sim.physics.powertrain`,
:mod:`sim.physics.battery`). Two compositions call them: :func:`rotor_shaft_power` on arrays (the
quasi-steady path, :mod:`sim.physics.quasi_steady`: trim, calibration states, the planner) and
:func:`chain_power` for one vehicle's rotors (a kernel, :mod:`sim.physics.jit`: the closed loop's
compiled step calls it every power step, with a warm-started inflow solve per rotor);
:class:`PowerChain` steps K vehicles' chains and batteries with it from Python. The record
:data:`CHAIN_DTYPE` holds a chain's rotor, motor and ESC parameters by name.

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

from sim.physics import jit
from sim.physics.aero import (
    H_FORCE_PROFILE_K,
    _wake_pair,
    _wake_skew_sin2,
    hover_induced_velocity,
    induced_velocity_ratio,
    inplane_force_coefficient,
    profile_power,
    rotor_inplane_force,
    tip_speed_from_thrust,
    wake_alignment,
    wake_inflow,
    wake_interference_velocity,
    wake_skew_sin2,
)
from sim.physics.atmosphere import Environment
from sim.physics.battery import BatteryBank, TheveninBattery
from sim.physics.jit import kernel
from sim.physics.powertrain import esc_input_power, motor_input
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "CHAIN_DTYPE",
    "PowerChain",
    "PowerChainBatch",
    "PowerSample",
    "chain_params",
    "chain_power",
    "inplane_force_body",
    "power_chain_key",
    "rotor_inflow",
    "rotor_power",
    "rotor_shaft_power",
    "rotors_inplane_force",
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


#: The rotor, motor and ESC parameters of one power chain, by name (:func:`chain_params`).
CHAIN_DTYPE = np.dtype(
    [
        ("n_rotors", np.int64),
        ("disc_area_m2", np.float64),
        ("radius_m", np.float64),
        ("thrust_coefficient", np.float64),
        ("induced_power_factor", np.float64),
        ("induced_mu_slope", np.float64),
        ("wake_interference", np.float64),
        ("profile_k_torque", np.float64),
        ("solidity", np.float64),
        ("blade_cd0", np.float64),
        ("inplane_coefficient", np.float64),
        ("kv_si", np.float64),
        ("resistance_ohm", np.float64),
        ("no_load_current_a", np.float64),
        ("esc_efficiency", np.float64),
        ("rotor_xy", np.float64, (8, 2)),
    ]
)
MAX_ROTORS = 8


def chain_params(spec: PlatformSpec) -> np.void:
    """The :data:`CHAIN_DTYPE` record of ``spec``'s rotors, motors and ESCs."""
    if spec.n_rotors > MAX_ROTORS:
        raise ValueError(f"at most {MAX_ROTORS} rotors, {spec.name} has {spec.n_rotors}")
    rot, m = spec.rotor, spec.motor
    r = np.zeros((), dtype=CHAIN_DTYPE)
    r["n_rotors"] = spec.n_rotors
    r["disc_area_m2"] = spec.disc_area_per_rotor_m2
    r["radius_m"] = spec.rotor_radius_m
    r["thrust_coefficient"] = rot.thrust_coefficient
    r["induced_power_factor"] = rot.induced_power_factor
    r["induced_mu_slope"] = rot.induced_mu_slope
    r["wake_interference"] = rot.wake_interference
    r["profile_k_torque"] = rot.profile_k - H_FORCE_PROFILE_K
    r["solidity"] = rot.solidity
    r["blade_cd0"] = rot.blade_cd0
    r["inplane_coefficient"] = inplane_force_coefficient(
        rot.solidity, rot.blade_cd0, rot.thrust_coefficient, rot.rotor_drag_coefficient
    )
    r["kv_si"] = m.kv_si
    r["resistance_ohm"] = m.resistance_ohm
    r["no_load_current_a"] = m.no_load_current_a
    r["esc_efficiency"] = m.esc_efficiency
    r["rotor_xy"][: spec.n_rotors] = np.asarray(spec.rotor_xy, dtype=float)
    return r[()]


@kernel
def rotor_inflow(thrust_n, v_inplane_ms, v_axial_ms, rho, guess, disc_area_m2):
    """(ideal induced velocity v_i (m/s), inflow ratio v_i / v_h) of rotors; a stopped rotor
    (``T <= 0``) gives 0 and keeps its ``guess``. Floats or arrays that broadcast."""
    spinning = thrust_n > 0.0
    t = thrust_n * spinning + (1.0 - spinning)  # 1 N where stopped: finite arithmetic, zeroed
    vh = hover_induced_velocity(t, rho, disc_area_m2)
    r = induced_velocity_ratio(v_axial_ms / vh, v_inplane_ms / vh, guess)
    return r * vh * spinning, r * spinning + guess * (1.0 - spinning)


@kernel
def rotor_power(thrust_n, v_total_ms, v_inplane_ms, v_axial_ms, rho, c):
    """(shaft, induced, profile power (W), rotor speed (rad/s)) of rotors of the chain ``c``
    (:data:`CHAIN_DTYPE`) with total inflow ``v_total_ms`` (ideal induced velocity plus the wake
    interference); zeros for a stopped rotor (module docstring)."""
    spinning = thrust_n > 0.0
    t = thrust_n * spinning + (1.0 - spinning)
    area = c["disc_area_m2"]
    omega_r = tip_speed_from_thrust(t, rho, area, c["thrust_coefficient"])
    mu = v_inplane_ms / omega_r
    kappa = c["induced_power_factor"] * (1.0 + c["induced_mu_slope"] * mu)
    p_ind = kappa * t * v_total_ms
    p_pro = profile_power(
        rho, area, omega_r, c["solidity"], c["blade_cd0"], mu, c["profile_k_torque"]
    )
    shaft = p_ind + t * v_axial_ms + p_pro
    omega = omega_r * (1.0 / c["radius_m"])
    return shaft * spinning, p_ind * spinning, p_pro * spinning, omega * spinning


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
    c = chain_params(spec)
    t = np.asarray(thrust_n, dtype=float)
    vi, r = rotor_inflow(t, v_inplane_ms, v_axial_ms, rho, guess, c["disc_area_m2"])
    if c["wake_interference"] > 0.0:
        d = flow_dir if flow_dir is not None else (1.0, 0.0)
        align = wake_alignment(spec.rotor_xy, d, spec.rotor_radius_m)
        s2 = wake_skew_sin2(v_inplane_ms, vi, v_axial_ms)
        vi = vi + wake_interference_velocity(vi, s2, align, c["wake_interference"])
    shaft, p_ind, p_pro, omega = rotor_power(t, vi, v_inplane_ms, v_axial_ms, rho, c)
    return shaft[()], p_ind[()], p_pro[()], omega[()], np.asarray(r)[()]


@kernel
def rotors_inplane_force(thrust, vx, vy, rho, c):
    """One vehicle's total in-plane rotor force (N, body x and y): :func:`rotor_inplane_force`
    of each of its rotors (``thrust`` (n,)) summed in rotor order."""
    hx, hy = 0.0, 0.0
    area, ct, k = c["disc_area_m2"], c["thrust_coefficient"], c["inplane_coefficient"]
    for i in range(c["n_rotors"]):
        tip = tip_speed_from_thrust(thrust[i], rho, area, ct)
        fx, fy = rotor_inplane_force(thrust[i], tip, vx, vy, k)
        if i == 0:
            hx, hy = fx, fy
        else:
            hx += fx
            hy += fy
    return hx, hy


def inplane_force_body(spec: PlatformSpec, thrust_n, v_air_body, rho):
    """Total in-plane rotor force (N, body axes): profile H-force plus rotor drag.

    ``thrust_n`` per rotor (last axis summed); ``v_air_body`` the vehicle's air-relative velocity
    in body axes (its x and y components set the force, which opposes them).
    """
    c = chain_params(spec)
    t = np.asarray(thrust_n, dtype=float)
    tip = tip_speed_from_thrust(t, rho, c["disc_area_m2"], c["thrust_coefficient"])
    hx, hy = rotor_inplane_force(t, tip, v_air_body[0], v_air_body[1], c["inplane_coefficient"])
    return _row_sum(np.asarray(hx))[()], _row_sum(np.asarray(hy))[()]


def _row_sum(a: np.ndarray) -> np.ndarray:
    """Sum over the last axis in a fixed left-to-right order (independent of the batch)."""
    out = a[..., 0].copy()
    for j in range(1, a.shape[-1]):
        out += a[..., j]
    return out


@kernel
def chain_power(thrust, vbx, vby, vbz, rho, guess, c, avionics_w, work, out):
    """One vehicle's rotors -> motors -> ESCs -> battery terminals (module docstring).

    ``thrust`` (n,) per-rotor thrust, ``(vbx, vby, vbz)`` the air-relative velocity in body axes,
    ``guess`` (n,) the inflow warm starts (updated in climb and level flight), ``c`` the
    :data:`CHAIN_DTYPE` record, ``work`` scratch of at least (n + 2, n). Writes ``out[0:4]`` =
    battery-terminal power, shaft, induced and profile power (totals over the rotors, in rotor
    order). The kernel of the closed loop; :meth:`PowerChain.step_batch` runs it per vehicle.
    """
    n = c["n_rotors"]
    v_in = math.sqrt(vbx * vbx + vby * vby)
    if v_in > 0.0:
        fx, fy = vbx / v_in, vby / v_in
    else:
        fx, fy = 1.0, 0.0
    area = c["disc_area_m2"]
    vi = work[n]
    for i in range(n):
        vi[i], r = rotor_inflow(thrust[i], v_in, vbz, rho, guess[i], area)
        if vbz >= 0.0:
            guess[i] = r
    strength = c["wake_interference"]
    if strength > 0.0:
        s2 = work[n + 1]
        for i in range(n):
            s2[i] = _wake_skew_sin2(v_in, vi[i], vbz)
            for j in range(n):
                work[i, j] = _wake_pair(
                    c["rotor_xy"][j, 0] - c["rotor_xy"][i, 0],
                    c["rotor_xy"][j, 1] - c["rotor_xy"][i, 1],
                    fx,
                    fy,
                    c["radius_m"],
                )
    p_motor = p_shaft = p_ind = p_pro = 0.0
    for j in range(n):
        v = vi[j] + wake_inflow(j, vi, work[n + 1], work, strength) if strength > 0.0 else vi[j]
        shaft, ind, pro, omega = rotor_power(thrust[j], v, v_in, vbz, rho, c)
        pm = motor_input(shaft, omega, c["kv_si"], c["resistance_ohm"], c["no_load_current_a"])[0]
        if j == 0:
            p_motor, p_shaft, p_ind, p_pro = pm, shaft, ind, pro
        else:
            p_motor += pm
            p_shaft += shaft
            p_ind += ind
            p_pro += pro
    out[0] = esc_input_power(p_motor, c["esc_efficiency"]) + avionics_w
    out[1] = p_shaft
    out[2] = p_ind
    out[3] = p_pro


def _chain_rows(thrust, vb, rho, guess, c, avionics, work, out):
    """:func:`chain_power` for each row (vehicle) of the arrays."""
    for k in range(thrust.shape[0]):
        chain_power(thrust[k], vb[k, 0], vb[k, 1], vb[k, 2], rho[k], guess[k], c, avionics[k],
                    work, out[k])  # fmt: skip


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
        self._c = chain_params(spec)
        self._work = np.zeros((self._n + 2, self._n))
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
        t = np.ascontiguousarray(thrusts_n, dtype=float)
        vb = np.ascontiguousarray(v_air_body, dtype=float)
        rho = np.ascontiguousarray(rho, dtype=float)
        out = np.empty((len(t), 4))
        rows = jit.njit(_chain_rows) if jit.use_compiled(t.size) else _chain_rows
        rows(t, vb, rho, self._guess, self._c, self._avionics, self._work, out)
        p_batt = out[:, 0]
        volt, amp, soc, dep = self.bank.step_power(p_batt, dt)
        self.depleted_all = self.depleted_all | dep
        return PowerChainBatch(
            volt, amp, volt * amp, out[:, 1], out[:, 2], out[:, 3], soc, self.depleted_all.copy()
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
