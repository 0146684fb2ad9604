"""The closed loop of K missions flown in lockstep (the one loop behind every runner call).

:func:`fly` takes K prepared flights (:class:`Flight`) that share the time steps and the rotor
and motor model (:func:`sim.flight.runner.simulate_batch` partitions a job list into such
groups) and advances them together, one control step at a time, with Python paid once per step
for the whole batch, not per vehicle:

- MuJoCo: one simulation per vehicle (its own model: payload, platform) in one
  ``mujoco.batch.Batch``, stepped by one call per control step (``nstep`` physics steps each);
  the batch's state rows, controls and applied forces are arrays the compiled step reads and
  writes in place, so there are no per-vehicle copies. MuJoCo states that its batch gives the
  bits of a loop over one ``MjData`` per simulation, at any thread count (it does here:
  ``tests/test_lockstep.py``), so every vehicle's physics stays its own. One model holding K
  non-colliding vehicles was measured before and rejected: it couples the vehicles through one
  constraint solver and through MuJoCo's reset of the whole ``MjData`` on a bad acceleration.
- Everything else of a step, for every vehicle, is one compiled call
  (:func:`sim.flight.kernels.control_step`: wind and Dryden turbulence, air-relative velocity,
  density at the log rate, the power chain, the in-plane rotor force and body drag, the log
  row, the divergence checks, the controller and the external force). The set-points are
  sampled in Python for a block of control steps at a time
  (:meth:`sim.flight.trajectory.Trajectory.sample_array`), and so are a turbulent flight's
  random draws (from its own generator, in the order the step consumes them).
- A vehicle that has landed and idled, or failed, leaves the batch at the end of that step;
  no quantity is reduced across vehicles, every operation is elementwise or a fixed-order sum
  over a vehicle's own rotors, so each flight's result is bit-identical to flying it alone
  (K = 1), whatever the batch and its position in it (``tests/test_lockstep.py``).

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
5. set-point, controller -> rotor thrust commands -> ``data.ctrl``; from the first ground
   contact of the landing phase on, the controller idles the thrust and stops correcting
   (PX4's ground-contact handling; :func:`sim.flight.kernels.cascade_update`, ``grounded``)
   until the land detector (contact with |vz| below ``land_detect_speed_ms`` for
   ``land_detect_s``) disarms the motors;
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
from mujoco import batch as mjbatch

from sim.flight import kernels
from sim.flight.control import ControllerConfig, ControllerGains, Mixer, PositionController
from sim.flight.kernels import EXIT_STATUSES, LOG_WIDTH, MAX_OCV_POINTS, VEHICLE_DTYPE
from sim.flight.mission import PHASES, Mission
from sim.flight.result import LOG_COLUMNS, N_LOG_COLUMNS, Result, SimConfig
from sim.flight.status import ExitStatus
from sim.physics.atmosphere import Environment, WindField
from sim.physics.battery import TheveninBattery
from sim.physics.constants import J_PER_WH
from sim.physics.power_chain import MAX_ROTORS, chain_params, power_chain_key
from sim.vehicle.model import build_model
from sim.vehicle.spec import PlatformSpec

__all__ = ["Flight", "batch_key", "fly", "prepare"]

REF_BLOCK = 512
"""Control steps of set-points (and turbulence draws) sampled per vehicle at a time."""
LOG_BLOCK = 512
"""Log rows buffered for the batch before they are handed to the vehicles' own logs."""
if len(LOG_COLUMNS) != LOG_WIDTH:  # pragma: no cover - the kernel writes LOG_WIDTH columns
    raise RuntimeError("sim.flight.kernels.LOG_WIDTH must equal len(LOG_COLUMNS)")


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
    controller: ControllerConfig,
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


def _vehicle(f: Flight) -> np.ndarray:
    """The :data:`sim.flight.kernels.VEHICLE_DTYPE` record of a prepared flight."""
    v = np.zeros((), dtype=VEHICLE_DTYPE)
    c, env, traj = f.cfg, f.environment, f.traj
    v["z0"] = f.vm.ground_clearance_m
    v["track2"] = c.max_tracking_error_m**2
    v["wptol2"] = c.waypoint_tolerance_m**2
    v["cos_tilt"] = f.cos_tilt_lim
    v["z_max"] = f.z_max
    v["t_limit"] = f.t_limit
    v["t_hard"] = f.t_hard
    v["t_track"] = traj.end_time
    v["land_tol"] = c.land_detect_speed_ms
    v["land_need"] = c.land_detect_s - 1e-9
    v["idle_after"] = f.mission.idle_after_s
    v["grace"] = c.waypoint_grace_s
    v["n_checkpoints"] = len(traj.checkpoints)
    v["drag_area_m2"] = f.spec.drag_coefficient * f.spec.frontal_area_m2
    v["temperature_c"] = env.temperature_c
    v["humidity_pct"] = env.relative_humidity_pct
    v["pressure_pa"] = env.pressure_pa
    v["elevation_m"] = env.site_elevation_m
    v["wind_mean"] = env.wind_enu_ms
    w = f.wind
    v["sigma_ms"] = w._sigma
    v["wind_ux"], v["wind_uy"] = w._ux, w._uy
    v["xu"], (v["xv1"], v["xv2"]), (v["xw1"], v["xw2"]) = w._xu, w._xv, w._xw
    v["wind"] = w.velocity(0.0, 0.0, 0.0)
    v["turb_t"] = 0.0
    bat = TheveninBattery(f.spec.battery, env.temperature_c, c.initial_soc)
    m = len(bat._xs)
    if m > MAX_OCV_POINTS:
        raise ValueError(f"{f.spec.name}: at most {MAX_OCV_POINTS} OCV points, got {m}")
    v["n_cells"] = float(bat._n)
    v["ocv_soc"][:m] = bat._xs
    v["ocv_v"][:m] = bat._ys
    v["ocv_n"] = m
    v["r0"], v["r1"], v["tau"] = bat._r0, bat._r1, bat._tau
    v["capacity_as"], v["cutoff_v"] = bat._cap_as, bat._cutoff_v
    v["soc"], v["v_rc"] = bat.soc, bat.v_rc
    v["avionics_w"] = f.spec.avionics_power_w
    v["inflow_guess"] = 1.0
    v["rho"] = env.density(0.0)
    for name in ("touch_t", "armed_t", "touch_x", "touch_y", "p_prev"):
        v[name] = math.nan
    v["t_end_idle"] = math.inf
    return v


class _Batch:
    """The flights of one lockstep batch: MuJoCo's batch and the per-vehicle records."""

    def __init__(self, flights: list[Flight]) -> None:
        k = len(flights)
        self.flights = list(flights)
        f0 = flights[0]
        self.body = f0.vm.body_id
        self.nsub = f0.nsub
        self.mj = mjbatch.Batch(f0.vm.model, k, nthread=1)
        self.mj.set_models([f.vm.model for f in flights])
        integration = mujoco.mjtState.mjSTATE_INTEGRATION
        for j, f in enumerate(flights):
            mujoco.mj_getState(f.vm.model, f.data, self.mj.state[j], integration)
        self.qpos, self.qvel = self.mj.bind("qpos"), self.mj.bind("qvel")
        self.act, self.ctrl = self.mj.bind("act"), self.mj.bind("ctrl")
        self.xfrc = self.mj.bind("xfrc_applied")
        self._xmat, self._ncon = self.mj.bind("xmat"), self.mj.bind("ncon")  # from the 1st step
        # derived fields are MuJoCo's outputs from the first step on; before it, the flights'
        # own (after their mj_forward), read-only like the batch's
        self.xmat = np.stack([f.data.xmat for f in flights])
        self.ncon = np.array([f.data.ncon for f in flights], dtype=np.int32)
        for a in (self.xmat, self.ncon):
            a.flags.writeable = False
        self.V = np.stack([_vehicle(f) for f in flights])
        self.C = np.stack([f.ctl.record() for f in flights])
        self.chain = np.array([chain_params(f0.spec)])  # an array: numba types it fast
        ncp = max(max(len(f.traj.checkpoints) for f in flights), 1)
        self.cps = np.zeros((k, ncp, 4))
        for j, f in enumerate(flights):
            for c, (tc, pc, _) in enumerate(f.traj.checkpoints):
                self.cps[j, c] = (tc, pc[0], pc[1], pc[2])
        self.ref = np.zeros((REF_BLOCK, k, 9))
        self.ph = np.zeros((REF_BLOCK, k), dtype=np.int64)
        self.normals = np.zeros((REF_BLOCK, k, 5))
        self.turbulent = [j for j, f in enumerate(flights) if f.wind._sigma > 0.0]
        self.log = np.empty((LOG_BLOCK, k, N_LOG_COLUMNS))
        self.log_ph = np.empty((LOG_BLOCK, k), dtype=np.int64)
        self.work = np.zeros((MAX_ROTORS + 3, MAX_ROTORS))
        self.active = np.arange(k, dtype=np.int32)
        self.wall = np.zeros(k)
        self._first = True

    def sample(self, i: int, cdt: float) -> None:
        """Set-points (and turbulence draws) of the control steps ``i .. i + REF_BLOCK - 1``."""
        ts = np.arange(i, i + REF_BLOCK) * cdt
        for j in self.active.tolist():
            self.ref[:, j], self.ph[:, j] = self.flights[j].traj.sample_array(ts)
        first = 1 if i == 0 else 0  # the step at t = 0 advances no turbulence
        for j in self.turbulent:
            if self.V[j]["status"] == 0:
                rng = self.flights[j].wind._rng
                self.normals[first:, j] = rng.standard_normal((REF_BLOCK - first, 5))

    def step_physics(self) -> None:
        """``nsub`` physics steps of every vehicle still flying (one call for all)."""
        ids = None if len(self.active) == len(self.flights) else self.active
        self.mj.step(ids, self.nsub)
        if self._first:
            self.xmat, self.ncon = self._xmat, self._ncon
            self._first = False


def _reason(b: _Batch, j: int, st: ExitStatus, t: float, ph: int) -> str:
    """The words (``Result.reason``) of vehicle ``j``'s end with status ``st`` at time ``t``."""
    f = b.flights[j]
    cfg = f.cfg
    v = b.V[j]
    x, y, z = (float(c) for c in b.qpos[j, 0:3])
    h = z - float(v["z0"])
    if st is ExitStatus.DIVERGED:
        return f"state diverged (NaN/inf) at t={t:.2f} s"
    if st is ExitStatus.BATTERY_DEPLETED:
        return f"battery depleted at t={t:.1f} s (soc={float(v['soc']):.3f})"
    if st is ExitStatus.TILT_LIMIT:
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, float(b.xmat[j, b.body, 8])))))
        return f"tilt {tilt:.0f} deg beyond the divergence limit at t={t:.2f} s"
    if st is ExitStatus.ALTITUDE_LIMIT:
        return f"height {h:.1f} m above the altitude limit at t={t:.2f} s"
    if st is ExitStatus.TRACKING_ERROR:
        e = math.sqrt(float(v["max_err2"]))
        return f"tracking error {e:.1f} m exceeds {cfg.max_tracking_error_m:g} m at t={t:.2f} s"
    if st is ExitStatus.WAYPOINT_MISSED:
        kc = int(v["checkpoint"])
        tc, cp, label = f.traj.checkpoints[kc]
        d2 = (x - cp[0]) ** 2 + (y - cp[1]) ** 2 + (z - cp[2]) ** 2
        return (
            f"did not reach {label} within {cfg.waypoint_grace_s:g} s of its scheduled "
            f"time {tc:.1f} s (distance {math.sqrt(d2):.1f} m)"
        )
    if st is ExitStatus.GROUND_CONTACT:
        return f"ground contact during {PHASES[ph]} at t={t:.2f} s (crash)"
    if st is ExitStatus.NO_TOUCHDOWN:
        return (
            f"no touchdown within {cfg.landing_timeout_s:g} s after the landing "
            f"set-point reached the ground (height {h:.2f} m)"
        )
    if st is ExitStatus.TIME_LIMIT:
        return f"simulated-time limit {float(v['t_hard']):.0f} s reached"
    return "ok"


def fly(flights: list[Flight]) -> list[Result]:
    """Fly ``flights`` (equal :func:`batch_key`) in lockstep; results in the same order."""
    if not flights:
        return []
    keys = {batch_key(f.spec, f.cfg) for f in flights}
    if len(keys) != 1:
        raise ValueError("fly: the flights of one batch must share time steps and rotor model")
    step = kernels.compiled_step()
    f0 = flights[0]
    cdt = f0.cfg.control_dt_s
    log_every, power_every = f0.log_every, f0.power_every
    pdt = power_every * cdt
    b = _Batch(flights)
    results: list[Result | None] = [None] * len(flights)
    jl = 0  # rows in the log block
    i = 0
    share = 0.0  # each vehicle's share of the wall time so far (summed per step / vehicles)
    start = np.zeros(len(flights))
    wall_prev = time.perf_counter()
    with np.errstate(all="ignore"):  # a diverged vehicle's NaNs are discarded with it
        while True:
            t = i * cdt
            blk = i % REF_BLOCK
            if blk == 0:
                b.sample(i, cdt)
            log_now = i % log_every == 0
            if log_now and jl == LOG_BLOCK:
                _flush(b, jl, b.active)
                jl = 0
            lj = jl if log_now else 0  # the row the kernel writes (only when log_now)
            stopped = step(
                t, cdt, log_now, i % power_every == 0, pdt, b.active, b.V, b.C, b.chain,
                b.qpos, b.qvel, b.xmat, b.act, b.ncon, b.body, b.ctrl, b.xfrc, b.ref[blk],
                b.ph[blk], b.normals[blk], b.cps, b.log[lj], b.log_ph[lj], b.work,
            )  # fmt: skip
            if log_now:
                jl += 1
            now = time.perf_counter()
            share += (now - wall_prev) / len(b.active)
            wall_prev = now
            if stopped:
                status = b.V["status"]
                fin = b.active[status[b.active] != 0]
                for j in fin.tolist():
                    b.wall[j] = share - start[j]
                    unlogged = log_now and status[j] == kernels.C_DIV
                    _flush(b, jl - (1 if unlogged else 0), np.array([j]))
                    st = EXIT_STATUSES[status[j] - 1]
                    msg = _reason(b, j, st, t, int(b.V[j]["phase"]))
                    results[j] = _result(b, j, i, t, st, msg)
                b.active = b.active[status[b.active] == 0]
                if not len(b.active):
                    break
            b.step_physics()
            now = time.perf_counter()
            share += (now - wall_prev) / len(b.active)
            wall_prev = now
            i += 1
    return results  # type: ignore[return-value]


def _flush(b: _Batch, n: int, which: np.ndarray) -> None:
    """Hand the first ``n`` buffered log rows to the logs of the vehicles ``which``."""
    for j in which.tolist():
        f = b.flights[j]
        f.logs.append(b.log[:n, j].copy())
        f.phases.append(b.log_ph[:n, j].copy())


def _result(b: _Batch, j: int, i: int, t: float, status: ExitStatus, reason: str) -> Result:
    """The :class:`Result` of vehicle ``j``, finished at control step ``i`` (time ``t``)."""
    f = b.flights[j]
    x, y = float(b.qpos[j, 0]), float(b.qpos[j, 1])
    v = b.V[j]
    td = float(v["touch_t"])
    armed = float(v["armed_t"])
    flown = {
        "control_steps": float(i),
        "physics_steps": float(i * f.nsub),
        "touchdown_t_s": td,
        "distance_m": math.hypot(x - f.traj.start[0], y - f.traj.start[1]),
    }
    gx, gy, _ = f.traj.goal
    t_stop = td if td == td else t
    log = np.concatenate(f.logs) if f.logs else np.empty((0, N_LOG_COLUMNS))
    phases = np.concatenate(f.phases) if f.phases else np.empty(0, dtype=np.int64)
    f.logs, f.phases = [], []
    return assemble(
        f.spec, f.payload_kg, f.seed, status, reason, log, phases,
        float(v["e_ctrl"]) / J_PER_WH,
        math.hypot(float(v["touch_x"]) - gx, float(v["touch_y"]) - gy),
        math.sqrt(float(v["max_err2"])), t_stop - armed if armed == armed else 0.0,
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
