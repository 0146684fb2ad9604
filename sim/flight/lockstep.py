"""The closed loop of K missions flown in lockstep (the one loop behind every runner call).

:func:`fly` takes K prepared flights (:class:`Flight`) that share the time steps and the rotor
and motor model (:func:`sim.flight.runner.simulate_batch` partitions a job list into such
groups) and advances them together, one control step at a time:

- MuJoCo: one ``MjData`` per vehicle (its own model: payload, platform), stepped by
  ``mj_step(model, data, nstep)`` in a loop over the vehicles, which also copies each
  vehicle's state into the batch arrays. One model holding K non-colliding vehicles was
  measured too (m100, 2-core machine): 2.5-2.7 µs per vehicle-physics-step for K <= 32 against
  ~3.3 µs for the loop with its copies, but 8.2 µs at K = 128, and a shared model couples the
  vehicles through one constraint solver (contacts at take-off and landing) and through
  MuJoCo's reset of the whole ``MjData`` on a bad acceleration; separate ``MjData`` keep every
  vehicle's physics its own.
- Everything else is array code over the K vehicles, in the order of the serial runner it
  replaced: the set-points (:meth:`sim.flight.trajectory.Trajectory.sample_array`, sampled for
  a block of control steps at a time), wind (constant, or each turbulent vehicle's own
  :class:`sim.physics.atmosphere.WindField`), air-relative velocity, density at the log rate,
  the power chain (:meth:`sim.physics.power_chain.PowerChain.step_batch`), the controller
  (:class:`sim.flight.control.ControllerBatch`), the divergence checks and the external forces.
- A vehicle that has landed and idled, or failed, leaves the batch at the end of that step
  (its rows are dropped from every array); no quantity is reduced across vehicles, every
  operation is elementwise or a fixed-order sum over a vehicle's own rotors, so each flight's
  result is bit-identical to flying it alone (K = 1), whatever the batch and its position in
  it (``tests/test_lockstep.py``).

Per control step (period ``SimConfig.control_dt_s``), for every vehicle still flying:

1. state (``qpos``, ``qvel``, ``xmat``, contacts) and the actual rotor thrusts (the MuJoCo
   actuator activations, i.e. the motor-lag-filtered thrust) as left by the last ``mj_step``;
2. air velocity (:class:`sim.physics.atmosphere.WindField`, evaluated every step only with
   turbulence), air-relative velocity ``v_rel = v - v_air`` (world) and its body-frame version;
   air density from :meth:`sim.physics.atmosphere.Environment.density` at the current height,
   refreshed at the 10 Hz log rate (it changes by ~1e-4 per metre);
3. every ``power_dt_s`` (default every step) the power chain with the actual thrusts -> battery
   voltage, current, power, SoC for the interval that starts now (held over it, like the
   actuator commands);
4. divergence checks (NaN, tilt beyond ``max_tilt_deg + divergence_tilt_margin_deg``, height
   above the highest set-point + ``max_altitude_excess_m``, tracking error, waypoint not
   reached within ``waypoint_grace_s`` of its scheduled time, ground contact outside take-off
   and landing, no touchdown within ``landing_timeout_s``, battery depleted, time limit) ->
   ``Result(success=False, status=..., reason=...)``;
5. set-point, controller -> rotor thrust commands -> ``data.ctrl``;
6. body parasite drag ``-1/2 rho Cd A |v_rel| v_rel`` plus the rotors' in-plane force (profile
   H-force and rotor drag) -> ``data.xfrc_applied`` (world-frame force at the CoM);
7. every ``log_dt_s`` (10 Hz, like the Rodrigues data) one row into the log;
8. ``mj_step(model, data, nstep=k)`` with ``k = control_dt_s / physics_dt_s`` (zero-order hold
   of ctrl and the external force, like a real autopilot's output stage).

Energy: ``energy_wh`` is Eq. (1) of Choi (2026), the trapezoid rule over the 10 Hz log of
``V * I``; ``energy_control_rate_wh`` is the same integral at the power-chain rate (a
cross-check of the 10 Hz sampling; the difference is ``Result.energy_sampling_error``).
``Result.wall_s`` is the flight's share of the batch's wall time (each step's time split
equally among the vehicles flying in it).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
import pandas as pd

from sim.flight.control import ControllerBatch, ControllerGains, Mixer, PositionController
from sim.flight.mission import IDLE_AFTER, IDLE_BEFORE, LAND, PHASES, TAKEOFF, Mission
from sim.flight.result import _NCOL, LOG_COLUMNS, Result, SimConfig
from sim.flight.status import ExitStatus
from sim.physics.aero import parasite_drag
from sim.physics.atmosphere import Environment, WindField
from sim.physics.constants import J_PER_WH
from sim.physics.power_chain import PowerChain, power_chain_key
from sim.vehicle.model import build_model
from sim.vehicle.spec import PlatformSpec

__all__ = ["Flight", "batch_key", "fly", "prepare"]

REF_BLOCK = 256
"""Control steps of set-points sampled per vehicle at a time."""
LOG_BLOCK = 512
"""Log rows buffered for the batch before they are handed to the vehicles' own logs."""


@dataclass
class Flight:
    """One flight prepared for :func:`fly`: inputs, model, trajectory, controller, wind, limits."""

    spec: PlatformSpec
    mission: Mission
    environment: Environment
    seed: int
    payload_kg: float
    cfg: SimConfig
    vm: Any
    data: Any
    traj: Any
    ctl: PositionController
    wind: WindField
    nsub: int
    log_every: int
    power_every: int
    cos_tilt_lim: float
    z_max: float
    t_limit: float
    t_hard: float
    logs: list = field(default_factory=list)
    phases: list = field(default_factory=list)


def prepare(
    spec: PlatformSpec,
    mission: Mission,
    environment: Environment,
    seed: int,
    payload_kg: float,
    cfg: SimConfig,
    controller: Any,
    gain_scale: float,
) -> Flight:
    """Build one flight's model, trajectory, controller, wind field and limits."""
    vm = build_model(spec, payload_kg, cfg.physics_dt_s, cfg.payload_offset_m)
    data = vm.make_data()
    traj = mission.build(vm.ground_clearance_m)
    data.qpos[0], data.qpos[1] = traj.start[0], traj.start[1]
    mujoco.mj_forward(vm.model, data)
    cdt = cfg.control_dt_s
    gains = ControllerGains.from_platform(spec.motor_time_constant_s, cdt, controller)
    if gain_scale != 1.0:
        gains = gains.scaled(gain_scale)
    mixer = Mixer(
        spec.rotor_positions_m,
        spec.rotor_spin,
        spec.yaw_torque_per_thrust_m,
        spec.max_thrust_per_rotor_n,
    )
    ctl = PositionController(
        vm.mass_kg, vm.inertia_kgm2, mixer, spec.n_rotors, spec.max_thrust_per_rotor_n,
        spec.max_tilt_deg, gains, cdt, controller,
    )  # fmt: skip
    t_limit = traj.end_time + cfg.landing_timeout_s
    if cfg.max_duration_s is not None:
        t_limit = min(t_limit, cfg.max_duration_s)
    tilt_lim = min(spec.max_tilt_deg + cfg.divergence_tilt_margin_deg, 179.0)
    return Flight(
        spec=spec,
        mission=mission,
        environment=environment,
        seed=seed,
        payload_kg=payload_kg,
        cfg=cfg,
        vm=vm,
        data=data,
        traj=traj,
        ctl=ctl,
        wind=WindField(environment, seed),
        nsub=round(cdt / cfg.physics_dt_s),
        log_every=round(cfg.log_dt_s / cdt),
        power_every=1 if cfg.power_dt_s is None else round(cfg.power_dt_s / cdt),
        cos_tilt_lim=math.cos(math.radians(tilt_lim)),
        z_max=max(p[2] for _, p, _ in traj.checkpoints) + cfg.max_altitude_excess_m,
        t_limit=t_limit,
        t_hard=t_limit + mission.idle_after_s + cfg.land_detect_s,
    )


def batch_key(spec: PlatformSpec, cfg: SimConfig) -> tuple:
    """Flights with equal keys can be flown in one lockstep batch (time steps, rotor model)."""
    return (cfg.physics_dt_s, cfg.control_dt_s, cfg.log_dt_s, cfg.power_dt_s, power_chain_key(spec))


class _Batch:
    """The per-vehicle arrays of the flights still flying (row k = vehicle k)."""

    def __init__(self, flights: list[Flight]) -> None:
        k = len(flights)
        self.ids = np.arange(k)
        self.flights = list(flights)
        n = flights[0].spec.n_rotors
        cfgs = [f.cfg for f in flights]

        def col(values: Any) -> np.ndarray:
            return np.array(list(values), dtype=float)

        self.z0 = col(f.vm.ground_clearance_m for f in flights)
        self.track2 = col(c.max_tracking_error_m**2 for c in cfgs)
        self.wp_tol2 = col(c.waypoint_tolerance_m**2 for c in cfgs)
        self.drag_area = col(f.spec.drag_coefficient * f.spec.frontal_area_m2 for f in flights)
        self.cos_tilt_lim = col(f.cos_tilt_lim for f in flights)
        self.z_max = col(f.z_max for f in flights)
        self.t_limit = col(f.t_limit for f in flights)
        self.t_hard = col(f.t_hard for f in flights)
        self.t_track_end = col(f.traj.end_time for f in flights)
        self.land_tol = col(c.land_detect_speed_ms for c in cfgs)
        self.land_need = col(c.land_detect_s - 1e-9 for c in cfgs)
        self.idle_after = col(f.mission.idle_after_s for f in flights)
        # dynamic state
        self.max_err2 = np.zeros(k)
        self.land_timer = np.zeros(k)
        self.touchdown_t = np.full(k, math.nan)
        self.armed_t = np.full(k, math.nan)
        self.touch_xy = np.full((k, 2), math.nan)
        self.t_end_idle = np.full(k, math.inf)
        self.ctrl_on = np.zeros(k, dtype=bool)
        self.e_ctrl = np.zeros(k)
        self.p_prev = np.full(k, math.nan)
        self.airspeed = np.zeros(k)
        self.rho = col(f.environment.density(0.0) for f in flights)
        self.wind = np.array([f.wind.velocity(0.0, 0.0, 0.0) for f in flights], dtype=float)
        self.power = np.zeros((k, 6))  # volt, amp, p_el, p_shaft, soc, depleted (held)
        self.k_cp = np.zeros(k, dtype=np.int64)
        self.next_cp_t = col(f.traj.checkpoints[0][0] if f.traj.checkpoints else math.inf
                             for f in flights)  # fmt: skip
        self.wall = np.zeros(k)
        # MuJoCo state copies and commands
        self.q = np.empty((k, 7))
        self.qv = np.empty((k, 6))
        self.act = np.empty((k, n))
        self.rm = np.empty((k, 9))
        self.ncon = np.zeros(k, dtype=np.int64)
        self.ctrl = np.zeros((k, n))
        self.xfrc = np.zeros((k, 3))
        self.ref = np.empty((REF_BLOCK, k, 9))
        self.ph = np.empty((REF_BLOCK, k), dtype=np.int8)
        self.log = np.empty((LOG_BLOCK, k, _NCOL))
        self.log_ph = np.empty((LOG_BLOCK, k), dtype=np.int8)
        self.ctl = ControllerBatch([f.ctl for f in flights])
        self.pc = PowerChain.batch(
            [f.spec for f in flights],
            [f.environment for f in flights],
            [c.initial_soc for c in cfgs],
        )
        self.turbulent = [j for j, f in enumerate(flights) if f.environment.turbulence_sigma_ms > 0]
        self._views()
        for j in range(k):
            self._read(j)

    def _views(self) -> None:
        self.io = [
            (
                f.vm.model,
                f.data,
                f.data.qpos,
                f.data.qvel,
                f.data.act,
                f.data.xmat[f.vm.body_id],
                f.data.ctrl,
                f.data.xfrc_applied[f.vm.body_id],
                f.nsub,
            )
            for f in self.flights
        ]

    def _read(self, j: int) -> None:
        _, d, qpos, qvel, act, xmat, _, _, _ = self.io[j]
        self.q[j] = qpos
        self.qv[j] = qvel
        self.act[j] = act
        self.rm[j] = xmat
        self.ncon[j] = d.ncon

    def step_physics(self) -> None:
        """Commands -> MuJoCo, ``nsub`` physics steps per vehicle, state -> arrays."""
        step = mujoco.mj_step
        q, qv, act, rm, ncon, ctrl, xfrc = (
            self.q, self.qv, self.act, self.rm, self.ncon, self.ctrl, self.xfrc
        )  # fmt: skip
        for j, (model, d, qpos, qvel, a, xmat, c, xf, nsub) in enumerate(self.io):
            c[:] = ctrl[j]
            xf[:3] = xfrc[j]
            step(model, d, nsub)
            q[j] = qpos
            qv[j] = qvel
            act[j] = a
            rm[j] = xmat
            ncon[j] = d.ncon

    _ROWS = (
        "ids", "z0", "track2", "wp_tol2", "drag_area", "cos_tilt_lim", "z_max", "t_limit",
        "t_hard", "t_track_end", "land_tol", "land_need", "idle_after", "max_err2",
        "land_timer", "touchdown_t", "armed_t", "touch_xy", "t_end_idle", "ctrl_on", "e_ctrl",
        "p_prev", "airspeed", "rho", "wind", "power", "k_cp", "next_cp_t", "wall", "q", "qv",
        "act", "rm", "ncon", "ctrl", "xfrc",
    )  # fmt: skip

    def select(self, keep: np.ndarray) -> None:
        """Keep the vehicles ``keep`` (boolean mask) in every array."""
        idx = np.flatnonzero(keep)
        for name in self._ROWS:
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[idx]))
        for name in ("ref", "ph", "log", "log_ph"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[:, idx]))
        self.flights = [self.flights[i] for i in idx]
        pos = {int(i): p for p, i in enumerate(idx)}
        self.turbulent = [pos[j] for j in self.turbulent if j in pos]
        self.ctl.select(idx)
        self.pc.select(idx)
        self._views()


def _status_reason(b: _Batch, j: int, status: ExitStatus, t: float) -> str:
    """The words (``Result.reason``) of vehicle ``j``'s end at time ``t`` (checks without
    their own message; tracking, waypoint and ground-contact messages are made on the spot)."""
    f = b.flights[j]
    cfg = f.cfg
    z = float(b.q[j, 2])
    h = z - float(b.z0[j])
    if status is ExitStatus.DIVERGED:
        return f"state diverged (NaN/inf) at t={t:.2f} s"
    if status is ExitStatus.BATTERY_DEPLETED:
        return f"battery depleted at t={t:.1f} s (soc={float(b.power[j, 4]):.3f})"
    if status is ExitStatus.TILT_LIMIT:
        r8 = float(b.rm[j, 8])
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, r8))))
        return f"tilt {tilt:.0f} deg beyond the divergence limit at t={t:.2f} s"
    if status is ExitStatus.ALTITUDE_LIMIT:
        return f"height {h:.1f} m above the altitude limit at t={t:.2f} s"
    if status is ExitStatus.NO_TOUCHDOWN:
        return (
            f"no touchdown within {cfg.landing_timeout_s:g} s after the landing "
            f"set-point reached the ground (height {h:.2f} m)"
        )
    if status is ExitStatus.TIME_LIMIT:
        return f"simulated-time limit {float(b.t_hard[j]):.0f} s reached"
    return "ok"


def fly(flights: list[Flight]) -> list[Result]:
    """Fly ``flights`` (equal :func:`batch_key`) in lockstep; results in the same order."""
    if not flights:
        return []
    keys = {batch_key(f.spec, f.cfg) for f in flights}
    if len(keys) != 1:
        raise ValueError("fly: the flights of one batch must share time steps and rotor model")
    f0 = flights[0]
    cdt = f0.cfg.control_dt_s
    log_every, power_every = f0.log_every, f0.power_every
    pdt = power_every * cdt
    b = _Batch(flights)
    results: list[Result | None] = [None] * len(flights)
    jl = 0  # rows in the log block
    i = 0
    wall_prev = time.perf_counter()
    with np.errstate(all="ignore"):  # a diverged vehicle's NaNs are discarded with it
        while len(b.ids):
            t = i * cdt
            k = len(b.ids)
            blk = i % REF_BLOCK
            if blk == 0:
                ts = np.arange(i, i + REF_BLOCK) * cdt
                for j, f in enumerate(b.flights):
                    b.ref[:, j], b.ph[:, j] = f.traj.sample_array(ts)
            q, qv, rm = b.q, b.qv, b.rm
            x, y, z = q[:, 0], q[:, 1], q[:, 2]
            vx, vy, vz = qv[:, 0], qv[:, 1], qv[:, 2]
            h = z - b.z0
            status = np.zeros(k, dtype=np.int64)  # 0: flying; else index into _CODES
            fin = ~np.isfinite(z + vx + vy + vz + rm[:, 8] + qv[:, 3] + qv[:, 4] + qv[:, 5])
            status[fin] = _CODE[ExitStatus.DIVERGED]
            for j in b.turbulent:
                b.wind[j] = b.flights[j].wind.velocity(t, float(h[j]), float(b.airspeed[j]))
            w = b.wind
            rx = vx - w[:, 0]
            ry = vy - w[:, 1]
            rz = vz - w[:, 2]
            b.airspeed = np.sqrt(rx * rx + ry * ry + rz * rz)
            vb = np.empty((k, 3))
            vb[:, 0] = rm[:, 0] * rx + rm[:, 3] * ry + rm[:, 6] * rz
            vb[:, 1] = rm[:, 1] * rx + rm[:, 4] * ry + rm[:, 7] * rz
            vb[:, 2] = rm[:, 2] * rx + rm[:, 5] * ry + rm[:, 8] * rz
            log_now = i % log_every == 0
            if log_now:  # density at the log rate: it changes by ~1e-4 per metre of height
                hp = np.where(h > 0.0, h, 0.0).tolist()
                b.rho = np.array(
                    [f.environment.density(hj) for f, hj in zip(b.flights, hp, strict=True)]
                )
            if i % power_every == 0:
                ps = b.pc.step_batch(b.act, vb, b.rho, pdt)
                p_el = ps.electrical_power_w
                if i > 0:
                    b.e_ctrl = b.e_ctrl + 0.5 * (p_el + b.p_prev) * pdt
                b.p_prev = p_el
                pw = b.power
                pw[:, 0], pw[:, 1], pw[:, 2] = ps.voltage_v, ps.current_a, p_el
                pw[:, 3], pw[:, 4], pw[:, 5] = ps.shaft_power_w, ps.soc, ps.depleted
            ref = np.ascontiguousarray(b.ref[blk])
            ph = np.where(b.touchdown_t == b.touchdown_t, IDLE_AFTER, b.ph[blk]).astype(np.int8)

            if log_now:
                if jl == LOG_BLOCK:
                    _flush(b, jl, np.zeros(k, dtype=bool))
                    jl = 0
                row = b.log[jl]
                pw = b.power
                r = rm
                row[:, 0] = t
                row[:, 1], row[:, 2], row[:, 3] = x, y, h
                row[:, 4], row[:, 5], row[:, 6] = vx, vy, vz
                row[:, 7] = np.arctan2(r[:, 7], r[:, 8])
                row[:, 8] = np.arcsin(np.clip(-r[:, 6], -1.0, 1.0))
                row[:, 9] = np.arctan2(r[:, 3], r[:, 0])
                row[:, 10] = b.airspeed
                row[:, 11:15] = pw[:, [0, 1, 2, 4]]
                row[:, 15], row[:, 16] = ref[:, 0], ref[:, 1]
                row[:, 17] = ref[:, 2] - b.z0
                a = b.act
                s = a[:, 0].copy()
                for c in range(1, a.shape[1]):
                    s += a[:, c]
                row[:, 18] = s
                row[:, 19] = pw[:, 3]
                row[:, 20] = b.rho
                row[:, 21:24] = w
                b.log_ph[jl] = ph
                jl += 1
            logged = fin.copy() if log_now else None  # rows of vehicles that diverged now

            # ---- termination and divergence checks (in the serial runner's order)
            live = ~fin
            _end(status, fin, live & (b.power[:, 5] != 0.0), ExitStatus.BATTERY_DEPLETED)
            done = live & ~fin & (t >= b.t_end_idle)
            _end(status, fin, done, ExitStatus.OK)
            _end(status, fin, ~fin & (rm[:, 8] < b.cos_tilt_lim), ExitStatus.TILT_LIMIT)
            _end(status, fin, ~fin & (z > b.z_max), ExitStatus.ALTITUDE_LIMIT)
            idle = (ph == IDLE_BEFORE) | (ph == IDLE_AFTER)
            off = ~fin & idle & b.ctrl_on
            if off.any():
                b.ctrl[off] = 0.0
                b.ctrl_on[off] = False
            fly_ = ~fin & ~idle
            b.armed_t = np.where(fly_ & (b.armed_t != b.armed_t), t, b.armed_t)
            trk = fly_ & (t < b.t_track_end)
            ex = x - ref[:, 0]
            ey = y - ref[:, 1]
            ez = z - ref[:, 2]
            e2 = ex * ex + ey * ey + ez * ez
            up = trk & (e2 > b.max_err2)
            b.max_err2 = np.where(up, e2, b.max_err2)
            t_err = up & (e2 > b.track2)
            _end(status, fin, t_err, ExitStatus.TRACKING_ERROR)
            fly_ &= ~t_err
            reasons: dict[int, str] = {}
            for j in np.flatnonzero(t_err):
                reasons[int(j)] = (
                    f"tracking error {math.sqrt(float(e2[j])):.1f} m exceeds "
                    f"{b.flights[j].cfg.max_tracking_error_m:g} m at t={t:.2f} s"
                )
            for j in np.flatnonzero(fly_ & (t >= b.next_cp_t)):
                msg = _checkpoints(b, int(j), t)
                if msg is not None:
                    reasons[int(j)] = msg
                    fly_[j] = False
                    fin[j] = True
                    status[j] = _CODE[ExitStatus.WAYPOINT_MISSED]
            on_ground = b.ncon > 0
            gc = fly_ & on_ground & (ph != TAKEOFF) & (ph != LAND)
            for j in np.flatnonzero(gc):
                reasons[int(j)] = f"ground contact during {PHASES[ph[j]]} at t={t:.2f} s (crash)"
            _end(status, fin, gc, ExitStatus.GROUND_CONTACT)
            fly_ &= ~gc
            landing = fly_ & (ph == LAND) & on_ground & (-b.land_tol < vz) & (vz < b.land_tol)
            b.land_timer = np.where(landing, b.land_timer + cdt, np.where(fly_, 0.0, b.land_timer))
            td = landing & (b.land_timer >= b.land_need)
            if td.any():
                b.touchdown_t[td] = t
                b.touch_xy[td, 0] = x[td]
                b.touch_xy[td, 1] = y[td]
                b.t_end_idle[td] = t + b.idle_after[td]
                b.ctrl[td] = 0.0
                b.ctrl_on[td] = False
            run = fly_ & (b.touchdown_t != b.touchdown_t)
            if run.any():
                out = b.ctl.update(
                    q[:, 0:3], qv[:, 0:3], rm, qv[:, 3:6], ref, ~on_ground, None, run
                )
                b.ctrl[run] = out[run]
                b.ctrl_on[run] = True
                _end(status, fin, run & (ph == LAND) & (t > b.t_limit), ExitStatus.NO_TOUCHDOWN)
            _end(status, fin, ~fin & (t > b.t_hard), ExitStatus.TIME_LIMIT)

            # ---- external aerodynamic forces (world frame, at the CoM)
            # parasite drag (sim.physics.aero.parasite_drag, by components) + the rotors'
            # in-plane force (profile H-force + rotor drag; PowerChain.inplane_force_batch)
            dx, dy, dz = parasite_drag(rx, ry, rz, b.rho, b.drag_area)
            hx, hy = b.pc.inplane_force_batch(b.act, vb, b.rho)
            hz = 0.0  # body frame -> world: R h
            b.xfrc[:, 0] = dx + rm[:, 0] * hx + rm[:, 1] * hy + rm[:, 2] * hz
            b.xfrc[:, 1] = dy + rm[:, 3] * hx + rm[:, 4] * hy + rm[:, 5] * hz
            b.xfrc[:, 2] = dz + rm[:, 6] * hx + rm[:, 7] * hy + rm[:, 8] * hz

            now = time.perf_counter()
            b.wall += (now - wall_prev) / k
            wall_prev = now
            if fin.any():
                unlogged = logged if logged is not None else np.zeros(k, dtype=bool)
                _flush(b, jl, fin, unlogged)
                for j in np.flatnonzero(fin):
                    st = _CODES[status[j]]
                    msg = reasons.get(int(j)) or _status_reason(b, int(j), st, t)
                    results[int(b.ids[j])] = _result(b, int(j), i, t, st, msg)
                b.select(~fin)
                if not len(b.ids):
                    break
            b.step_physics()
            now = time.perf_counter()
            b.wall += (now - wall_prev) / len(b.ids)
            wall_prev = now
            i += 1
    return results  # type: ignore[return-value]


_CODES: tuple[ExitStatus, ...] = (ExitStatus.OK, *[s for s in ExitStatus if s is not ExitStatus.OK])
_CODE = {s: c for c, s in enumerate(_CODES)}


def _end(status: np.ndarray, fin: np.ndarray, mask: np.ndarray, st: ExitStatus) -> None:
    """Vehicles ``mask`` (not finished yet) finish now with status ``st``."""
    m = mask & ~fin
    if m.any():
        status[m] = _CODE[st]
        fin |= m


def _checkpoints(b: _Batch, j: int, t: float) -> str | None:
    """Vehicle ``j``'s due checkpoints: advance past the reached ones; the miss, if any."""
    f = b.flights[j]
    cps = f.traj.checkpoints
    x, y, z = (float(c) for c in b.q[j, 0:3])
    grace = f.cfg.waypoint_grace_s
    while t >= b.next_cp_t[j]:
        k_cp = int(b.k_cp[j])
        cp = cps[k_cp][1]
        d2 = (x - cp[0]) ** 2 + (y - cp[1]) ** 2 + (z - cp[2]) ** 2
        if d2 <= b.wp_tol2[j]:
            b.k_cp[j] = k_cp + 1
            b.next_cp_t[j] = cps[k_cp + 1][0] if k_cp + 1 < len(cps) else math.inf
        elif t > b.next_cp_t[j] + grace:
            return (
                f"did not reach {cps[k_cp][2]} within {grace:g} s of its scheduled "
                f"time {float(b.next_cp_t[j]):.1f} s (distance {math.sqrt(d2):.1f} m)"
            )
        else:
            return None
    return None


def _flush(b: _Batch, jl: int, which: np.ndarray, unlogged: np.ndarray | None = None) -> None:
    """Hand the buffered log rows to the vehicles' own logs (all, or those in ``which``)."""
    sel = np.flatnonzero(which) if which.any() else np.arange(len(b.ids))
    for j in sel:
        n = jl - (1 if unlogged is not None and unlogged[j] else 0)
        f = b.flights[j]
        f.logs.append(b.log[:n, j].copy())
        f.phases.append(b.log_ph[:n, j].copy())


def _result(b: _Batch, j: int, i: int, t: float, status: ExitStatus, reason: str) -> Result:
    """The :class:`Result` of vehicle ``j``, finished at control step ``i`` (time ``t``)."""
    f = b.flights[j]
    x, y = float(b.q[j, 0]), float(b.q[j, 1])
    td = float(b.touchdown_t[j])
    armed = float(b.armed_t[j])
    flown = {
        "control_steps": float(i),
        "physics_steps": float(i * f.nsub),
        "touchdown_t_s": td,
        "distance_m": math.hypot(x - f.traj.start[0], y - f.traj.start[1]),
    }
    gx, gy, _ = f.traj.goal
    t_stop = td if td == td else t
    log = np.concatenate(f.logs) if f.logs else np.empty((0, _NCOL))
    phases = np.concatenate(f.phases) if f.phases else np.empty(0, dtype=np.int8)
    f.logs, f.phases = [], []
    return assemble(
        f.spec, f.payload_kg, f.seed, status, reason, log, phases,
        float(b.e_ctrl[j]) / J_PER_WH,
        math.hypot(float(b.touch_xy[j, 0]) - gx, float(b.touch_xy[j, 1]) - gy),
        math.sqrt(float(b.max_err2[j])), t_stop - armed if armed == armed else 0.0,
        float(b.wall[j]), flown,
    )  # fmt: skip


def assemble(
    spec: PlatformSpec,
    payload_kg: float,
    seed: int,
    status: ExitStatus,
    reason: str,
    log_arr: np.ndarray,
    phases: np.ndarray,
    e_ctrl_wh: float,
    landing_error: float,
    max_tracking_error: float,
    flight_time: float,
    wall: float,
    extra: dict[str, float],
) -> Result:
    """The :class:`Result` of a flight from its 10 Hz log (Eq. (1) energy, per phase)."""
    j = len(log_arr)
    df = pd.DataFrame(log_arr, columns=list(LOG_COLUMNS))
    df["phase"] = pd.Categorical.from_codes(phases.astype(np.int64), categories=PHASES)
    if j >= 2:
        tt = log_arr[:, 0]
        pw = log_arr[:, LOG_COLUMNS.index("power_w")]
        seg = 0.5 * (pw[1:] + pw[:-1]) * np.diff(tt) / J_PER_WH
        energy = float(np.sum(seg))
        per = np.bincount(phases[: j - 1].astype(np.int64), weights=seg, minlength=len(PHASES))
        phase_energy = {PHASES[k]: float(per[k]) for k in range(len(PHASES)) if per[k] != 0.0}
        duration = float(tt[-1] - tt[0])
    else:
        energy, phase_energy, duration = math.nan, {}, 0.0
    return Result(
        success=status is ExitStatus.OK,
        reason=reason,
        energy_wh=energy,
        duration_s=duration,
        log=df,
        phase_energy_wh=phase_energy,
        energy_control_rate_wh=e_ctrl_wh,
        energy_sampling_error=energy / e_ctrl_wh - 1.0 if e_ctrl_wh > 0 else math.nan,
        landing_error_m=landing_error,
        max_tracking_error_m=max_tracking_error,
        flight_time_s=flight_time,
        platform=spec.name,
        payload_kg=float(payload_kg),
        seed=int(seed),
        wall_s=wall,
        extra=extra,
        status=status,
    )
