"""Tests of the cascaded controller and mixer (sim.flight.control), partly in closed loop."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sim.flight.control import (
    GRAVITY_MS2,
    ControllerConfig,
    ControllerGains,
    Mixer,
    PositionController,
)
from sim.flight.kernels import cascade_update
from sim.vehicle.model import build_model
from sim.vehicle.spec import load_platform


def _alloc(spec):
    pos = np.asarray(spec.rotor_positions_m)
    c = spec.yaw_torque_per_thrust_m
    return np.vstack([np.ones(len(pos)), pos[:, 1], -pos[:, 0], -np.asarray(spec.rotor_spin) * c])


@pytest.mark.parametrize("name", ["iris", "typhoon_h480", "octocopter"])
def test_mixer_reproduces_wrench_when_unsaturated(name: str) -> None:
    spec = load_platform(name)
    mix = Mixer(spec.rotor_positions_m, spec.rotor_spin, spec.yaw_torque_per_thrust_m, 1e9)
    wrench = np.array([20.0, 0.3, -0.2, 0.05])
    t = np.array(mix.mix(*wrench))
    np.testing.assert_allclose(_alloc(spec) @ t, wrench, rtol=1e-9, atol=1e-12)


def test_mixer_saturation_priorities() -> None:
    spec = load_platform("iris")
    tmax = spec.max_thrust_per_rotor_n
    mix = Mixer(spec.rotor_positions_m, spec.rotor_spin, spec.yaw_torque_per_thrust_m, tmax)
    a = _alloc(spec)
    # near-full collective + roll: roll torque is kept, collective gives way
    t = np.array(mix.mix(4 * tmax * 0.98, 0.5, 0.0, 0.0))
    assert np.all(t >= 0) and np.all(t <= tmax)
    w = a @ t
    assert w[1] == pytest.approx(0.5, rel=1e-9)
    assert w[0] < 4 * tmax * 0.98
    # huge yaw demand with hover collective: yaw reduced, roll/pitch/collective intact
    t = np.array(mix.mix(4 * tmax * 0.5, 0.0, 0.1, 50.0))
    w = a @ t
    assert np.all(t >= -1e-12) and np.all(t <= tmax + 1e-12)
    assert w[0] == pytest.approx(4 * tmax * 0.5, rel=1e-9)
    assert w[2] == pytest.approx(0.1, rel=1e-9)
    assert 0 < w[3] < 50.0


def test_gain_derivation() -> None:
    cfg = ControllerConfig()
    g = ControllerGains.from_platform(0.03, 0.02, cfg)
    t_d = 0.03 + 0.01
    assert g.k_rate == pytest.approx(cfg.rate_bandwidth_factor / t_d)
    assert g.k_att == pytest.approx(g.k_rate / cfg.loop_separation)
    # critically damped attitude pair: zeta = 0.5 sqrt(k_rate / k_att) = 1
    assert 0.5 * math.sqrt(g.k_rate / g.k_att) == pytest.approx(1.0)
    assert 0.5 * math.sqrt(g.kv_xy / g.kp_xy) == pytest.approx(1.0)
    # slower motors -> lower gains
    assert ControllerGains.from_platform(0.06, 0.02, cfg).k_rate < g.k_rate
    with pytest.raises(ValueError):
        ControllerConfig(loop_separation=0.0)


def _closed_loop(name: str, seconds: float, init, ref, payload=0.0, dt=0.005, cdt=0.02):
    spec = load_platform(name)
    vm = build_model(spec, payload, dt)
    d = vm.make_data()
    init(d)
    mujoco.mj_forward(vm.model, d)
    d.act[:] = vm.mass_kg * GRAVITY_MS2 / spec.n_rotors
    cfg = ControllerConfig()
    mix = Mixer(
        spec.rotor_positions_m,
        spec.rotor_spin,
        spec.yaw_torque_per_thrust_m,
        spec.max_thrust_per_rotor_n,
    )
    ctl = PositionController(
        vm.mass_kg,
        vm.inertia_kgm2,
        mix,
        spec.n_rotors,
        spec.max_thrust_per_rotor_n,
        spec.max_tilt_deg,
        ControllerGains.from_platform(spec.motor_time_constant_s, cdt, cfg),
        cdt,
        cfg,
    )
    xs = []
    for _ in range(round(seconds / cdt)):
        q = d.qpos.tolist()
        qv = d.qvel.tolist()
        state = {"x": q[:3], "v": qv[:3], "R": d.xmat[vm.body_id], "w": qv[3:]}
        flat = {"x": ref[0:3], "x_dot": ref[3:6], "x_ddot": ref[6:9], "yaw": 0.0}
        d.ctrl[:] = ctl.update(d.time, state, flat)
        mujoco.mj_step(vm.model, d, nstep=round(cdt / dt))
        xs.append(d.qpos[:3].copy())
    return d, np.array(xs)


@pytest.mark.parametrize("name", ["iris", "m100", "typhoon_h480", "octocopter"])
def test_attitude_recovery(name: str) -> None:
    """Released at 20 deg roll and 10 deg pitch, the vehicle levels and holds its position."""

    def init(d):
        d.qpos[:3] = (0.0, 0.0, 20.0)
        quat = np.zeros(4)
        mujoco.mju_euler2Quat(quat, np.radians([20.0, 10.0, 0.0]), "xyz")
        d.qpos[3:7] = quat

    ref = (0.0, 0.0, 20.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    d, xs = _closed_loop(name, 40.0, init, ref)
    assert np.linalg.norm(d.qpos[:3] - (0, 0, 20.0)) < 0.05
    assert np.max(np.abs(xs[:, 2] - 20.0)) < 1.0
    assert abs(d.xmat[1][8] - 1.0) < 1e-4


def test_position_step_no_large_overshoot() -> None:
    def init(d):
        d.qpos[:3] = (0.0, 0.0, 20.0)

    ref = (5.0, 0.0, 20.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    d, xs = _closed_loop("m100", 30.0, init, ref)
    assert np.max(xs[:, 0]) < 5.0 * 1.15  # critically damped design, integrator adds a little
    assert abs(d.qpos[0] - 5.0) < 0.05


def _grounded_step(ctl: PositionController, pitch_deg: float, ref, integrals, grounded: bool):
    """One cascade step of ``ctl`` at rest, pitched ``pitch_deg`` about body y."""
    th = math.radians(pitch_deg)
    c, s = math.cos(th), math.sin(th)
    rmat = np.array([c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c])  # rotation about y
    rec = ctl.record()
    rec["integral"] = integrals
    out = np.zeros(ctl.mixer.n)
    cascade_update(
        rec[()], np.zeros(3), np.zeros(3), rmat, np.zeros(3), np.asarray(ref, dtype=float), 0.0,
        True, grounded, out,
    )  # fmt: skip
    integ = rec["integral"].copy()
    return out, integ


def test_ground_contact_idles_the_thrust_levels_and_resets_the_integrals() -> None:
    """PX4's "flying but ground contact": once the landing vehicle touches the ground the
    thrust is the minimum collective, the thrust direction vertical (the attitude loop levels
    the vehicle) and the velocity integrals are reset, whatever the position error and wind-up.
    Without it the octocopter kept ~0.8 of hover thrust on its downwind feet and tipped over
    (issue 20)."""
    spec = load_platform("octocopter")
    payload = 5.0
    vm = build_model(spec, payload)
    cfg = ControllerConfig()
    ctl = PositionController(
        vm.mass_kg, vm.inertia_kgm2,
        Mixer(spec.rotor_positions_m, spec.rotor_spin, spec.yaw_torque_per_thrust_m,
              spec.max_thrust_per_rotor_n),
        spec.n_rotors, spec.max_thrust_per_rotor_n, spec.max_tilt_deg,
        ControllerGains.from_platform(spec.motor_time_constant_s, 0.02, cfg), 0.02, cfg,
    )  # fmt: skip
    f_min = cfg.min_thrust_share * spec.n_rotors * spec.max_thrust_per_rotor_n
    x = np.asarray(spec.rotor_positions_m)[:, 0]
    # set-point 0.4 m upwind and below the ground (the landing set-point keeps descending),
    # the wind-compensating integral wound up: in flight this asks for tilt and thrust
    ref = (-0.4, 0.0, -1.0, 0.0, 0.0, -0.7, 0.0, 0.0, 0.0)
    wound = (-5.3, 0.0, 0.4)
    air, _ = _grounded_step(ctl, 10.0, ref, wound, grounded=False)
    gnd, integ = _grounded_step(ctl, 10.0, ref, wound, grounded=True)
    assert air.sum() > 2.0 * f_min
    assert gnd.sum() == pytest.approx(f_min * math.cos(math.radians(10.0)), rel=1e-9)
    assert np.all(integ == 0.0)
    assert float(np.sum(-x * gnd)) < 0.0  # pitch torque back towards level
    # no correction of the set-point: the same output for any position error or integral
    other, _ = _grounded_step(ctl, 10.0, (3.0, -2.0, 5.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
                              (1.0, 2.0, -0.3), grounded=True)  # fmt: skip
    np.testing.assert_array_equal(other, gnd)
    # level on the ground: equal idle thrust on every rotor
    lvl, _ = _grounded_step(ctl, 0.0, ref, wound, grounded=True)
    np.testing.assert_allclose(lvl, f_min / spec.n_rotors, rtol=1e-12)
