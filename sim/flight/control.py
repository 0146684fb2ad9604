"""The controller interface of the closed loop, and its PX4-like cascaded multirotor controller.

A controller (:class:`Controller`, after RotorPy's ``ControlTemplate``) has an ``update(t, state,
flat_output)`` for one vehicle and, for the compiled closed loop, a record type and an update
kernel (:func:`sim.flight.kernels.register_controller`): the loop keeps one record per flight and
calls the kernel registered for its type. :class:`PositionController` is the cascade below; its
law is :func:`sim.flight.kernels.cascade_update` and its mixer :func:`sim.flight.kernels.mix`.

Cascade (as in PX4's ``mc_pos_control`` -> ``mc_att_control`` -> ``mc_rate_control`` ->
control allocation), all run at the same control rate with a zero-order hold in between:

1. position P:  ``v_cmd = v_ref + Kp (p_ref - p)`` (correction magnitude limited);
2. velocity PI with feed-forward: ``a_cmd = a_ref + Kv (v_cmd - v) + Ki * int(v_cmd - v)``; the
   integral is frozen while the output saturates (conditional-integration anti-windup) and
   clamped to ``integral_limit_ms2``; it is also frozen while the vehicle sits on the ground;
3. thrust vector ``f = m (a_cmd + g e_z)`` with tilt saturation (horizontal part scaled so the
   tilt is at most ``spec.max_tilt_deg``) and magnitude saturation (vertical priority, as PX4);
4. attitude: desired body z axis along ``f`` with the commanded yaw; geometric attitude error
   ``e_R = 1/2 vee(R_d^T R - R^T R_d)`` (Lee, Leok & McClamroch 2010), ``w_cmd = -K_att e_R``;
5. body rate P with gyroscopic compensation: ``tau = J K_rate (w_cmd - w) + w x J w``;
6. mixer: pseudo-inverse of the allocation matrix; on saturation the roll/pitch demand keeps
   priority (the collective is shifted, then the roll/pitch part scaled), yaw gets what is
   left (PX4's default "airmode off" desaturation order).  Collective thrust is the projection
   of ``f`` on the current body z axis (PX4 does the same).
7. ground contact while landing (``grounded``, PX4's "flying but ground contact"): steps 1-2
   are skipped and the integrals reset; ``f`` is vertical at the minimum collective, so the
   vehicle stands level on its feet at idle thrust until the land detector disarms it.

Gain derivation (``ControllerGains.from_platform``).  The motor is a first-order lag with time
constant ``tau_m`` and the controller adds half a control period of zero-order-hold delay, so
each torque loop sees an effective lag ``T_d = tau_m + T_s / 2``.  For a loop ``K / s`` with a
lag ``T_d`` the phase margin is about ``90 deg - atan(K T_d)``; choosing the rate-loop crossover
``w_rate = rate_bandwidth_factor / T_d`` (default 0.5 -> about 63 deg margin) fixes the rate gain
as an angular-acceleration gain, and the torque gain is ``J w_rate`` (so the inertia of each
platform, including the payload, enters directly).  Each outer loop is a P loop around an
inner loop that behaves like ``1/s``; a ratio of 4 between the inner and outer gains makes the
pair critically damped (``zeta = 0.5 sqrt(K_in / K_out) = 1``), which is used for attitude/rate
and position/velocity.  The attitude loop closes at ``w_rate / 4``; the attitude closed loop is
then a double pole at ``w_rate / 2`` and the horizontal velocity loop (acceleration through
tilt) is placed a further factor 4 below it, ``Kv = w_rate / 8``, and the position loop at
``Kv / 4``.  The vertical velocity loop acts on thrust directly (through the motor lag only),
so ``Kv_z = w_rate / 4`` and ``Kp_z = Kv_z / 4``.  The velocity integral gain is
``Ki = Kv^2 / 8`` (integral time constant ``8 / Kv``, well below the velocity crossover so it
costs little phase).  All factors are fields of :class:`ControllerConfig`, defaults chosen as
stated here and checked by the tests (hover hold, mission tracking, landing error).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from sim.flight import kernels
from sim.physics.constants import STANDARD_GRAVITY_MS2 as GRAVITY_MS2
from sim.physics.power_chain import MAX_ROTORS

__all__ = [
    "GRAVITY_MS2",
    "Controller",
    "ControllerConfig",
    "ControllerGains",
    "Mixer",
    "PositionController",
]


@dataclass(frozen=True)
class ControllerConfig:
    """Tuning knobs of the gain derivation (dimensionless factors, see the module docstring).

    Attributes:
        rate_bandwidth_factor: rate-loop crossover times the effective lag (0.5 -> ~63 deg PM).
        loop_separation: ratio of inner to outer loop gain (4 -> critically damped pair).
        velocity_integral_factor: ``Ki = Kv^2 / velocity_integral_factor``.
        yaw_rate_factor: yaw rate gain relative to roll/pitch (yaw torque authority is small;
            PX4 defaults MC_YAWRATE_P 0.2 vs MC_ROLLRATE_P 0.15 on normalised units).
        max_velocity_correction_ms: limit of the position-loop velocity correction (PX4
            MPC_XY_VEL_MAX default 12 m/s).
        integral_limit_ms2: clamp of the velocity integral term (m/s^2).
        thrust_headroom: share of total maximum thrust the position loop may request, leaving
            the remainder for attitude control (PX4 MPC_THR_MAX default 1.0; 0.95 keeps some
            roll/pitch authority at full collective).
        min_thrust_share: minimum collective share of maximum thrust in the air (PX4
            MPC_THR_MIN default 0.12).
    """

    rate_bandwidth_factor: float = 0.5
    loop_separation: float = 4.0
    velocity_integral_factor: float = 8.0
    yaw_rate_factor: float = 0.5
    max_velocity_correction_ms: float = 12.0
    integral_limit_ms2: float = 3.0
    thrust_headroom: float = 0.95
    min_thrust_share: float = 0.12

    def __post_init__(self) -> None:
        for name in (
            "rate_bandwidth_factor",
            "loop_separation",
            "velocity_integral_factor",
            "yaw_rate_factor",
            "max_velocity_correction_ms",
            "integral_limit_ms2",
            "thrust_headroom",
        ):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ValueError(f"ControllerConfig.{name} must be a finite number > 0, got {v!r}")
        if not 0.0 <= self.min_thrust_share < self.thrust_headroom <= 1.0:
            raise ValueError(
                "ControllerConfig needs 0 <= min_thrust_share < thrust_headroom <= 1, got "
                f"{self.min_thrust_share!r}, {self.thrust_headroom!r}"
            )


@dataclass(frozen=True)
class ControllerGains:
    """Gains of the cascade (SI units; rate gains are angular-acceleration gains, 1/s)."""

    kp_xy: float
    kp_z: float
    kv_xy: float
    kv_z: float
    ki_xy: float
    ki_z: float
    k_att: float
    k_att_yaw: float
    k_rate: float
    k_rate_yaw: float

    @classmethod
    def from_platform(
        cls, motor_time_constant_s: float, control_dt_s: float, config: ControllerConfig
    ) -> ControllerGains:
        """Derive the gains from the motor lag and control period (module docstring)."""
        if not motor_time_constant_s > 0 or not control_dt_s > 0:
            raise ValueError("motor_time_constant_s and control_dt_s must be > 0")
        t_d = motor_time_constant_s + 0.5 * control_dt_s
        sep = config.loop_separation
        w_rate = config.rate_bandwidth_factor / t_d
        k_att = w_rate / sep
        kv_xy = w_rate / (2.0 * sep)
        kv_z = w_rate / sep
        return cls(
            kp_xy=kv_xy / sep,
            kp_z=kv_z / sep,
            kv_xy=kv_xy,
            kv_z=kv_z,
            ki_xy=kv_xy * kv_xy / config.velocity_integral_factor,
            ki_z=kv_z * kv_z / config.velocity_integral_factor,
            k_att=k_att,
            k_att_yaw=k_att * config.yaw_rate_factor,
            k_rate=w_rate,
            k_rate_yaw=w_rate * config.yaw_rate_factor,
        )

    def scaled(self, factor: float) -> ControllerGains:
        """All gains multiplied by ``factor`` (used to build deliberately unstable tests)."""
        return ControllerGains(**{k: v * factor for k, v in self.__dict__.items()})


class Mixer:
    """Control allocation: (collective N, torque Nm x3) -> per-rotor thrust (N), saturating.

    Allocation ``[T, tau_x, tau_y, tau_z]^T = A t`` with rows ``1``, ``y_i``, ``-x_i`` and
    ``-s_i c`` (positions relative to the CoM; ``s_i = +1`` counter-clockwise from above gives a
    negative reaction yaw torque).  The mixer uses the Moore-Penrose pseudo-inverse of ``A``;
    the saturation law is the kernel :func:`sim.flight.kernels.mix`.
    """

    __slots__ = ("n", "rows", "tmax")

    def __init__(
        self,
        rotor_positions_m: Any,
        rotor_spin: Any,
        yaw_torque_per_thrust_m: float,
        max_thrust_per_rotor_n: float,
        com_z_m: float = 0.0,
    ) -> None:
        pos = np.asarray(rotor_positions_m, dtype=float)
        spin = np.asarray(rotor_spin, dtype=float)
        a = np.vstack(
            [np.ones(len(pos)), pos[:, 1], -pos[:, 0], -spin * float(yaw_torque_per_thrust_m)]
        )
        if np.linalg.matrix_rank(a) < 4:
            raise ValueError("rotor layout cannot produce independent thrust, roll, pitch and yaw")
        if len(pos) > MAX_ROTORS:
            raise ValueError(f"at most {MAX_ROTORS} rotors, got {len(pos)}")
        self.n = len(pos)
        self.rows = np.ascontiguousarray(np.linalg.pinv(a))  # (n, 4)
        self.tmax = float(max_thrust_per_rotor_n)
        del com_z_m  # thrust is along body z, so a CoM shift along z creates no moment arm

    def fill(self, record: np.void) -> None:
        """Write the mixer into a :data:`sim.flight.kernels.CASCADE_DTYPE` record."""
        record["n_rotors"] = self.n
        record["max_thrust_n"] = self.tmax
        record["mixer"][: self.n] = self.rows

    def mix(self, collective: float, tx: float, ty: float, tz: float) -> list[float]:
        """Per-rotor thrusts within [0, max], roll/pitch prioritised over collective over yaw."""
        rec = np.zeros((), dtype=kernels.CASCADE_DTYPE)
        self.fill(rec)
        out = np.empty(self.n)
        kernels.mix(rec[()], collective, tx, ty, tz, out)
        return out.tolist()


class Controller(ABC):
    """What the closed loop needs of a vehicle's controller (after RotorPy's ``ControlTemplate``).

    ``update(t, state, flat_output)`` runs one control step for this vehicle: ``state`` has the
    position ``x`` (world ENU, m), velocity ``v`` (m/s), body-to-world rotation ``R`` (row-major
    9 floats, MuJoCo's ``xmat``), body rates ``w`` (rad/s), ``on_ground`` (ground contact) and
    ``grounded`` (ground contact while landing, latched until disarmed); ``flat_output``
    the set-point ``x``, ``x_dot``, ``x_ddot`` (world) and ``yaw`` (rad, from east,
    counter-clockwise). It returns the per-rotor thrust commands (N).

    For the compiled closed loop a controller is a record type ``dtype`` (its constants and its
    state, one record per flight: :meth:`record`) with an update kernel of the signature of
    :func:`sim.flight.kernels.cascade_update`, registered for that type with
    :func:`sim.flight.kernels.register_controller`; the loop calls the kernel of the record it
    holds. ``update`` runs the same kernel on this controller's own record.
    """

    dtype: ClassVar[np.dtype]
    kernel: ClassVar[Any]

    @abstractmethod
    def record(self) -> np.ndarray:
        """A fresh 0-d record of :attr:`dtype` for one flight (constants set, state zero)."""

    def update(
        self, t: float, state: Mapping[str, Any], flat_output: Mapping[str, Any]
    ) -> list[float]:
        """One control step (class docstring); the state lives in this controller's record."""
        del t  # the controllers here are time-invariant
        rec = self._state()
        out = np.zeros(int(rec["n_rotors"]))
        ref = np.empty(9)
        ref[0:3] = flat_output["x"]
        ref[3:6] = flat_output.get("x_dot", (0.0, 0.0, 0.0))
        ref[6:9] = flat_output.get("x_ddot", (0.0, 0.0, 0.0))
        self.kernel(
            rec[()],
            np.asarray(state["x"], dtype=float),
            np.asarray(state["v"], dtype=float),
            np.asarray(state["R"], dtype=float).reshape(9),
            np.asarray(state["w"], dtype=float),
            ref,
            float(flat_output.get("yaw", 0.0)),
            not bool(state.get("on_ground", False)),
            bool(state.get("grounded", False)),
            out,
        )
        return out.tolist()

    def _state(self) -> np.ndarray:
        if getattr(self, "_rec", None) is None:
            self._rec = self.record()
        return self._rec


class PositionController(Controller):
    """Full cascade from position/velocity/acceleration set-points to rotor thrusts (one vehicle).

    The law is the kernel :func:`sim.flight.kernels.cascade_update` on a
    :data:`sim.flight.kernels.CASCADE_DTYPE` record (gains, limits, mixer, velocity integrals).

    Args:
        mass_kg: vehicle + payload mass.
        inertia_kgm2: diagonal inertia about the CoM.
        mixer: the :class:`Mixer` for this rotor layout.
        n_rotors, max_thrust_per_rotor_n: thrust limits.
        max_tilt_deg: tilt limit.
        gains: :class:`ControllerGains`.
        control_dt_s: control period (s), used by the integrator.
        config: :class:`ControllerConfig` (saturation settings).
    """

    dtype = kernels.CASCADE_DTYPE
    kernel = staticmethod(kernels.cascade_update)

    def __init__(
        self,
        mass_kg: float,
        inertia_kgm2: tuple[float, float, float],
        mixer: Mixer,
        n_rotors: int,
        max_thrust_per_rotor_n: float,
        max_tilt_deg: float,
        gains: ControllerGains,
        control_dt_s: float,
        config: ControllerConfig,
    ) -> None:
        if not 0.0 < max_tilt_deg < 90.0:
            raise ValueError(f"max_tilt_deg must be in (0, 90), got {max_tilt_deg!r}")
        if mixer.n != n_rotors:
            raise ValueError(f"mixer has {mixer.n} rotors, n_rotors is {n_rotors}")
        self.mixer = mixer
        self.g = gains
        self._rec: np.ndarray | None = None
        r = np.zeros((), dtype=self.dtype)
        for name in ("kp_xy", "kp_z", "kv_xy", "kv_z", "ki_xy", "ki_z", "k_att", "k_att_yaw",
                     "k_rate", "k_rate_yaw"):  # fmt: skip
            r[name] = getattr(gains, name)
        r["mass_kg"] = float(mass_kg)
        r["jx"], r["jy"], r["jz"] = (float(v) for v in inertia_kgm2)
        r["max_velocity_correction_ms"] = config.max_velocity_correction_ms
        r["f_min"] = config.min_thrust_share * n_rotors * max_thrust_per_rotor_n
        r["f_max"] = config.thrust_headroom * n_rotors * max_thrust_per_rotor_n
        r["tan_tilt"] = math.tan(math.radians(max_tilt_deg))
        r["dt"] = float(control_dt_s)
        r["integral_limit_xy"] = config.integral_limit_ms2 / gains.ki_xy
        r["integral_limit_z"] = config.integral_limit_ms2 / gains.ki_z
        mixer.fill(r)
        self._template = r

    def record(self) -> np.ndarray:
        """A fresh record: the constants, zero integrals."""
        return self._template.copy()

    @property
    def integrals(self) -> tuple[float, float, float]:
        """The velocity integrals (x, y, z) of :meth:`update`."""
        return tuple(self._state()["integral"].tolist())  # type: ignore[return-value]

    @property
    def saturated(self) -> bool:
        """Whether the last :meth:`update` saturated the thrust vector."""
        return bool(self._state()["saturated"])


kernels.register_controller(PositionController.dtype, PositionController.kernel)
