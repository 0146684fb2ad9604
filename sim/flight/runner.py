"""Closed-loop mission runner: MuJoCo rigid body + controller + aerodynamics + power chain.

Public API: :func:`simulate`, :func:`simulate_many`, :class:`Job`; the result types
(:class:`Result`, :class:`SimConfig`, :class:`InfeasibleError`, :func:`energy_wh_eq1`) live in
:mod:`sim.flight.result` and are re-exported here; how a flight ended is a
:class:`sim.flight.status.ExitStatus`. Endurance and range to cut-off or to a reserve are the
planner's (:func:`sim.planner.endurance`, :func:`sim.planner.max_range`).

Structure: :func:`_setup` builds the model, controller, power chain and limits, :func:`_fly`
runs the loop below, :func:`_exit_on_attitude` holds the divergence checks of every step and
:func:`_assemble` turns the log into the :class:`Result`.

Per control step (period ``SimConfig.control_dt_s``), in plain Python floats:

1. read the state (``qpos``, ``qvel``, ``xmat``) and the actual rotor thrusts (the MuJoCo
   actuator activations, i.e. the motor-lag-filtered thrust);
2. air velocity from :class:`sim.physics.atmosphere.WindField`, air-relative velocity
   ``v_rel = v - v_air`` (world) and its body-frame version; air density from
   :meth:`sim.physics.atmosphere.Environment.density` at the current height;
3. :meth:`PowerChain.step` with the actual thrusts -> battery voltage, current, power, SoC for
   the control interval that starts now (held over the interval, like the actuator commands);
4. divergence checks (NaN, tilt beyond ``max_tilt_deg + divergence_tilt_margin_deg``, height
   above the highest set-point + ``max_altitude_excess_m``, tracking error, waypoint not
   reached within ``waypoint_grace_s`` of its scheduled time, no touchdown within
   ``landing_timeout_s``, battery depleted) -> ``Result(success=False, status=..., reason=...)``;
5. set-point from the mission trajectory, controller -> rotor thrust commands -> ``data.ctrl``;
6. body parasite drag ``-1/2 rho Cd A |v_rel| v_rel`` plus the rotors' in-plane force (profile
   H-force and rotor drag) -> ``data.xfrc_applied``
   (world-frame force at the CoM);
7. every ``log_dt_s`` (10 Hz, like the Rodrigues data) one row into a preallocated array;
8. ``mj_step(model, data, nstep=k)`` with ``k = control_dt_s / physics_dt_s`` (zero-order hold
   of ctrl and the external force, like a real autopilot's output stage).

Energy: ``energy_wh`` is Eq. (1) of Choi (2026), the trapezoid rule over the 10 Hz log of
``V * I``; ``energy_control_rate_wh`` is the same integral at the control rate (a cross-check
of the 10 Hz sampling; the difference is reported in ``Result.energy_sampling_error``).

Time steps (measured on the 2-core development machine, 5 km at 10 m/s and 50 m, payloads
m100 0.25 / iris 0.3 / typhoon_h480 1.0 / octocopter 2.0 kg):

- physics ``implicitfast`` at 10 ms vs 5 ms (control 50 Hz in both): mission energy differs by
  0.000-0.015 %, landing error identical (0.0-2.5 cm), maximum tracking error identical within
  3 cm; on 500 m missions at 2, 10 and 16 m/s the difference is at most 0.16 % (octocopter at
  10 m/s), against 0.006 % between 5 ms and 2 ms.  Wall time per 5 km mission 0.85-0.98 s at
  10 ms vs 0.94-1.16 s at 5 ms.  The ground contact (default solref 0.02 s = 2 steps) stays
  stable at 10 ms.  Chosen: 10 ms.
- control at 50 Hz vs 100 Hz (gains re-derived for each): energy differs by <= 0.035 %,
  landing error by < 1 cm, tracking error 1.2 vs 1.0 m (m100); 100 Hz doubles the wall time.
  25 Hz still lands within 6 cm but doubles the tracking error.  Chosen: 50 Hz (also PX4's
  historical position-controller rate).  The rotor lag (19-60 ms) dominates the 10 ms hold.
- the 10 Hz Eq. (1) energy differs from the control-rate integral by < 1.3e-4 (relative).

Hot-loop cost per control step (2 physics steps), quiet machine: ~5 µs MuJoCo, ~5 µs
controller+mixer, ~5 µs runner bookkeeping and ~8-12 µs ``PowerChain.step`` (4-8 rotors):
~24 µs in all, so the 5 km mission (28,000 control steps) takes ~0.66 s and the loop runs
~85,000 physics steps/s, ~0.2 of bare airborne ``mj_step`` (~430,000/s).  The one-third
ratio target would need a smaller physics step (5 ms: ratio ~0.25-0.3) at the price of the
< 1 s mission target; the mission target was preferred (``python -m sim.bench --dt-study``
reproduces the accuracy comparison, ``--physics-dt`` the speed comparison).

Wind is evaluated every control step only with turbulence (a constant wind
is read once); air density is refreshed at the 10 Hz log rate (it changes by ~1e-4 per metre).
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
import pandas as pd

from sim.flight.control import ControllerConfig, ControllerGains, Mixer, PositionController
from sim.flight.mission import IDLE_AFTER, IDLE_BEFORE, LAND, PHASES, TAKEOFF, Mission
from sim.flight.result import (
    _NCOL,
    LOG_COLUMNS,
    InfeasibleError,
    Result,
    SimConfig,
    check_feasible,
    energy_wh_eq1,
    failed_result,
    resolve_platform,
)
from sim.flight.status import ExitStatus
from sim.parallel import map_processes
from sim.physics.aero import parasite_drag
from sim.physics.atmosphere import Environment, WindField
from sim.physics.constants import J_PER_WH
from sim.physics.power_chain import PowerChain
from sim.vehicle.model import build_model
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "LOG_COLUMNS",
    "ExitStatus",
    "InfeasibleError",
    "Job",
    "Result",
    "SimConfig",
    "check_feasible",
    "energy_wh_eq1",
    "simulate",
    "simulate_many",
]


@dataclass
class _Setup:
    """Everything the loop needs, built once per flight by :func:`_setup`."""

    vm: Any
    data: Any
    traj: Any
    ctl: PositionController
    pc: PowerChain
    wind: WindField
    nsub: int
    log_every: int
    power_every: int
    cos_tilt_lim: float
    z_max: float
    t_limit: float
    t_hard: float
    n_log: int


def _setup(
    spec: PlatformSpec,
    mission: Mission,
    environment: Environment,
    seed: int,
    payload_kg: float,
    cfg: SimConfig,
    controller: ControllerConfig,
    gain_scale: float,
) -> _Setup:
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
    return _Setup(
        vm=vm,
        data=data,
        traj=traj,
        ctl=ctl,
        pc=PowerChain(spec, environment, cfg.initial_soc),
        wind=WindField(environment, seed),
        nsub=round(cdt / cfg.physics_dt_s),
        log_every=round(cfg.log_dt_s / cdt),
        power_every=1 if cfg.power_dt_s is None else round(cfg.power_dt_s / cdt),
        cos_tilt_lim=math.cos(math.radians(tilt_lim)),
        z_max=max(p[2] for _, p, _ in traj.checkpoints) + cfg.max_altitude_excess_m,
        t_limit=t_limit,
        t_hard=t_limit + mission.idle_after_s + cfg.land_detect_s,
        n_log=int((t_limit + mission.idle_after_s) / cfg.log_dt_s) + 4,
    )


def _exit_on_attitude(
    r8: float, z: float, h: float, t: float, s: _Setup
) -> tuple[ExitStatus, str] | None:
    """Divergence checks of every step: tilt beyond the limit, height above the limit."""
    if r8 < s.cos_tilt_lim:
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, r8))))
        return (
            ExitStatus.TILT_LIMIT,
            f"tilt {tilt:.0f} deg beyond the divergence limit at t={t:.2f} s",
        )
    if z > s.z_max:
        return (
            ExitStatus.ALTITUDE_LIMIT,
            f"height {h:.1f} m above the altitude limit at t={t:.2f} s",
        )
    return None


def _fly(
    spec: PlatformSpec,
    mission: Mission,
    environment: Environment,
    seed: int,
    payload_kg: float,
    cfg: SimConfig,
    controller: ControllerConfig,
    gain_scale: float,
) -> Result:
    wall0 = time.perf_counter()
    s = _setup(spec, mission, environment, seed, payload_kg, cfg, controller, gain_scale)
    vm, data, traj = s.vm, s.data, s.traj
    model, z0 = vm.model, vm.ground_clearance_m
    cdt, nsub, log_every, power_every = cfg.control_dt_s, s.nsub, s.log_every, s.power_every
    pdt = power_every * cdt
    track2 = cfg.max_tracking_error_m**2
    wp_tol2 = cfg.waypoint_tolerance_m**2
    grace = cfg.waypoint_grace_s
    cps = list(traj.checkpoints)
    n_cp = len(cps)
    t_limit, t_hard = s.t_limit, s.t_hard
    drag_area = spec.drag_coefficient * spec.frontal_area_m2
    density = environment.density
    rho = density(0.0)
    traj_sample = traj.sample
    n_log = s.n_log
    buf = np.empty((n_log, _NCOL))
    phase_buf = np.empty(n_log, dtype=np.int8)
    j = 0
    qpos, qvel, act, ctrl = data.qpos, data.qvel, data.act, data.ctrl
    xmat = data.xmat[vm.body_id]
    xfrc = data.xfrc_applied[vm.body_id]
    step, update = mujoco.mj_step, s.ctl.update
    pc_step, inplane_force, wind_velocity = s.pc.step, s.pc.inplane_force_body, s.wind.velocity
    zero_thrust = [0.0] * spec.n_rotors
    e_ctrl = 0.0  # trapezoid at control rate (J)
    p_prev = math.nan
    max_err2 = land_timer = airspeed = t = 0.0
    k_cp = i = log_count = 0
    touchdown_t = armed_t = math.nan
    touchdown_xy = (math.nan, math.nan)
    status, reason = ExitStatus.OK, "ok"
    ctrl_on = False
    t_end_idle = math.inf
    # constant wind (no turbulence): the WindField returns its mean, evaluate it once
    turbulent = environment.turbulence_sigma_ms > 0.0
    wx, wy, wz = (float(c) for c in wind_velocity(0.0, 0.0, 0.0))
    next_cp_t = cps[0][0] if n_cp else math.inf
    t_track_end = traj.end_time
    land_tol = cfg.land_detect_speed_ms
    land_need = cfg.land_detect_s - 1e-9
    while True:
        t = i * cdt
        q = qpos.tolist()
        qv = qvel.tolist()
        r = xmat.tolist()
        x, y, z = q[0], q[1], q[2]
        vx, vy, vz = qv[0], qv[1], qv[2]
        h = z - z0
        if (z + vx + vy + vz + r[8] + qv[3] + qv[4] + qv[5]) * 0.0 != 0.0:  # NaN or inf
            status, reason = ExitStatus.DIVERGED, f"state diverged (NaN/inf) at t={t:.2f} s"
            break
        if turbulent:
            wx, wy, wz = wind_velocity(t, h, airspeed).tolist()
        rx = vx - wx
        ry = vy - wy
        rz = vz - wz
        airspeed = math.sqrt(rx * rx + ry * ry + rz * rz)
        vb = (
            r[0] * rx + r[3] * ry + r[6] * rz,
            r[1] * rx + r[4] * ry + r[7] * rz,
            r[2] * rx + r[5] * ry + r[8] * rz,
        )
        log_now = log_count == 0
        log_count += 1
        if log_count == log_every:
            log_count = 0
        if log_now:  # density at the log rate: it changes by ~1e-4 per metre of height
            rho = density(h if h > 0.0 else 0.0)
        if i % power_every == 0:
            volt, amp, _, p_shaft, _, _, soc, depleted = pc_step(act, vb, rho, pdt)
            p_el = volt * amp
            if i > 0:
                e_ctrl += 0.5 * (p_el + p_prev) * pdt
            p_prev = p_el

        ref, ph = traj_sample(t)
        if touchdown_t == touchdown_t:  # after touchdown (not NaN)
            ph = IDLE_AFTER

        if log_now:
            if j >= n_log:
                buf = np.concatenate([buf, np.empty_like(buf)])
                phase_buf = np.concatenate([phase_buf, np.empty_like(phase_buf)])
                n_log = len(buf)
            buf[j] = (
                t, x, y, h, vx, vy, vz,
                math.atan2(r[7], r[8]),
                math.asin(max(-1.0, min(1.0, -r[6]))),
                math.atan2(r[3], r[0]),
                airspeed, volt, amp, p_el, soc,
                ref[0], ref[1], ref[2] - z0,
                sum(act.tolist()), p_shaft, rho, wx, wy, wz,
            )  # fmt: skip
            phase_buf[j] = ph
            j += 1

        # ---- termination and divergence checks
        if depleted:
            status = ExitStatus.BATTERY_DEPLETED
            reason = f"battery depleted at t={t:.1f} s (soc={soc:.3f})"
            break
        if t >= t_end_idle:
            break
        exit_now = _exit_on_attitude(r[8], z, h, t, s)
        if exit_now is not None:
            status, reason = exit_now
            break

        if ph == IDLE_BEFORE or ph == IDLE_AFTER:
            if ctrl_on:
                ctrl[:] = zero_thrust
                ctrl_on = False
        else:
            if armed_t != armed_t:
                armed_t = t
            if t < t_track_end:
                ex = x - ref[0]
                ey = y - ref[1]
                ez = z - ref[2]
                e2 = ex * ex + ey * ey + ez * ez
                if e2 > max_err2:
                    max_err2 = e2
                    if e2 > track2:
                        status = ExitStatus.TRACKING_ERROR
                        reason = (
                            f"tracking error {math.sqrt(e2):.1f} m exceeds "
                            f"{cfg.max_tracking_error_m:g} m at t={t:.2f} s"
                        )
                        break
            while t >= next_cp_t:
                cp = cps[k_cp][1]
                d2 = (x - cp[0]) ** 2 + (y - cp[1]) ** 2 + (z - cp[2]) ** 2
                if d2 <= wp_tol2:
                    k_cp += 1
                    next_cp_t = cps[k_cp][0] if k_cp < n_cp else math.inf
                elif t > next_cp_t + grace:
                    status = ExitStatus.WAYPOINT_MISSED
                    reason = (
                        f"did not reach {cps[k_cp][2]} within {grace:g} s of its scheduled "
                        f"time {next_cp_t:.1f} s (distance {math.sqrt(d2):.1f} m)"
                    )
                    break
                else:
                    break
            if status is not ExitStatus.OK:
                break
            on_ground = data.ncon > 0
            if on_ground and ph != TAKEOFF and ph != LAND:
                status = ExitStatus.GROUND_CONTACT
                reason = f"ground contact during {PHASES[ph]} at t={t:.2f} s (crash)"
                break
            if ph == LAND and on_ground and -land_tol < vz < land_tol:
                land_timer += cdt
                if land_timer >= land_need:
                    touchdown_t = t
                    touchdown_xy = (x, y)
                    t_end_idle = t + mission.idle_after_s
                    ctrl[:] = zero_thrust
                    ctrl_on = False
            else:
                land_timer = 0.0
            if touchdown_t != touchdown_t:
                ctrl[:] = update(q, qv, r, qv[3:], ref, 0.0, not on_ground)
                ctrl_on = True
                if ph == LAND and t > t_limit:
                    status = ExitStatus.NO_TOUCHDOWN
                    reason = (
                        f"no touchdown within {cfg.landing_timeout_s:g} s after the landing "
                        f"set-point reached the ground (height {h:.2f} m)"
                    )
                    break
        if t > t_hard:
            status, reason = ExitStatus.TIME_LIMIT, f"simulated-time limit {t_hard:.0f} s reached"
            break

        # ---- external aerodynamic forces (world frame, at the CoM)
        # parasite drag (sim.physics.aero.parasite_drag, by components) + the rotors' in-plane
        # force (profile H-force + rotor drag; sim.physics.power_chain.inplane_force_body)
        dx, dy, dz = parasite_drag(rx, ry, rz, rho, drag_area)
        hx, hy, hz = inplane_force(act, vb, rho)  # body frame -> world: R h
        xfrc[0] = dx + r[0] * hx + r[1] * hy + r[2] * hz
        xfrc[1] = dy + r[3] * hx + r[4] * hy + r[5] * hz
        xfrc[2] = dz + r[6] * hx + r[7] * hy + r[8] * hz
        step(model, data, nsub)
        i += 1

    flown = {
        "control_steps": float(i),
        "physics_steps": float(i * nsub),
        "touchdown_t_s": touchdown_t,
        "distance_m": math.hypot(x - traj.start[0], y - traj.start[1]),
    }
    gx, gy, _ = traj.goal
    t_stop = touchdown_t if touchdown_t == touchdown_t else t
    return _assemble(
        spec, payload_kg, seed, status, reason, buf[:j], phase_buf[:j], e_ctrl / J_PER_WH,
        math.hypot(touchdown_xy[0] - gx, touchdown_xy[1] - gy), math.sqrt(max_err2),
        t_stop - armed_t if armed_t == armed_t else 0.0, time.perf_counter() - wall0, flown,
    )  # fmt: skip


def _assemble(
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


def simulate(
    platform: str | PlatformSpec,
    mission: Mission,
    environment: Environment | None = None,
    seed: int = 0,
    payload_kg: float = 0.0,
    *,
    config: SimConfig | None = None,
    controller: ControllerConfig | None = None,
    gain_scale: float = 1.0,
) -> Result:
    """Fly ``mission`` with ``platform`` carrying ``payload_kg`` and return the :class:`Result`.

    Args:
        platform: platform name (``sim.vehicle.spec.available_platforms()``) or a ``PlatformSpec``.
        mission: a :class:`sim.flight.mission.Mission` (Straight-, Waypoint-, HoverMission).
        environment: atmosphere and wind (default: ``Environment()``).
        seed: seed of the turbulence (the only random element).
        payload_kg: payload mass (kg), >= 0.
        config: :class:`SimConfig` (time steps, divergence limits).
        controller: :class:`sim.flight.control.ControllerConfig`.
        gain_scale: multiplies every controller gain (1 = derived gains; for robustness tests).

    Raises:
        InfeasibleError: hover would need more than ``spec.max_hover_thrust_share`` of maximum
            thrust (the message names the platform, the payload and the largest feasible one).
        ValueError / PlatformError: bad inputs.
    """
    spec = resolve_platform(platform)
    if not isinstance(mission, Mission):
        raise TypeError(
            f"mission must be a sim.flight.mission.Mission, got {type(mission).__name__}"
        )
    if not (isinstance(payload_kg, int | float) and math.isfinite(payload_kg) and payload_kg >= 0):
        raise ValueError(f"payload_kg must be a finite number >= 0, got {payload_kg!r}")
    if not (math.isfinite(gain_scale) and gain_scale > 0):
        raise ValueError(f"gain_scale must be > 0, got {gain_scale!r}")
    check_feasible(spec, payload_kg)
    return _fly(
        spec,
        mission,
        environment if environment is not None else Environment(),
        int(seed),
        float(payload_kg),
        config if config is not None else SimConfig(),
        controller if controller is not None else ControllerConfig(),
        float(gain_scale),
    )


@dataclass(frozen=True)
class Job:
    """One :func:`simulate` call for :func:`simulate_many` (fields = its arguments)."""

    platform: str | PlatformSpec
    mission: Mission
    environment: Environment | None = None
    seed: int = 0
    payload_kg: float = 0.0
    config: SimConfig | None = None
    controller: ControllerConfig | None = None
    gain_scale: float = 1.0


def _run_job(job: Job) -> Result:
    return simulate(
        job.platform,
        job.mission,
        job.environment,
        job.seed,
        job.payload_kg,
        config=job.config,
        controller=job.controller,
        gain_scale=job.gain_scale,
    )


def _run_job_safe(job: Job) -> Result:
    try:
        return _run_job(job)
    except InfeasibleError as exc:
        spec = resolve_platform(job.platform)
        return failed_result(
            spec, job.payload_kg, job.seed, ExitStatus.INFEASIBLE, f"infeasible: {exc}"
        )


def simulate_many(
    jobs: Sequence[Job | Mapping[str, Any]],
    workers: int | None = None,
    infeasible: str = "raise",
) -> list[Result]:
    """Run many simulations, in parallel processes, results in job order.

    Each job is independent and deterministic (its own model, controller, power chain and a
    wind field seeded by the job's ``seed``), so the results are bit-identical whatever the
    number of workers.  Workers are forked processes (spawned where fork is unavailable).

    Args:
        jobs: :class:`Job` objects or mappings with the same keys.
        workers: number of processes (default: ``os.cpu_count()``); 1 runs in this process.
        infeasible: "raise" (propagate :class:`InfeasibleError`) or "result" (return a failed
            ``Result`` whose reason starts with "infeasible:").
    """
    if infeasible not in ("raise", "result"):
        raise ValueError(f"infeasible must be 'raise' or 'result', got {infeasible!r}")
    jl = [j if isinstance(j, Job) else Job(**dict(j)) for j in jobs]
    if workers is None:
        workers = os.cpu_count() or 1
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    fn = _run_job if infeasible == "raise" else _run_job_safe
    return map_processes(fn, jl, workers)
