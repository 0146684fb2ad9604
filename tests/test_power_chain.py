"""Tests for sim.physics.power_chain: PowerChain facade and the quasi-steady trim."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from sim.physics.aero import inplane_force_coefficient, rotor_inplane_force, tip_speed_from_thrust
from sim.physics.atmosphere import Environment
from sim.physics.power_chain import PowerChain
from sim.physics.quasi_steady import trim_power
from sim.vehicle.spec import STANDARD_GRAVITY_MS2, available_platforms, load_platform

ENV = Environment()
RHO = ENV.density()


def _payloads(spec) -> tuple[float, ...]:
    return spec.paper.payloads_kg if spec.paper else (0.0, 0.25, 0.5)


def _hover_closed_form(spec, payload: float, rho: float) -> tuple[float, float, float]:
    """(battery power, shaft power, induced power) in hover by hand."""
    n = spec.n_rotors
    t = spec.total_mass(payload) * STANDARD_GRAVITY_MS2 / n
    a = math.pi * spec.rotor_radius_m**2
    r, m = spec.rotor, spec.motor
    vh = math.sqrt(t / (2 * rho * a))  # ideal momentum theory
    p_ind = r.induced_power_factor * t * vh  # kappa T v_h
    omega_r = math.sqrt(t / (r.thrust_coefficient * rho * a))
    p0 = r.solidity * r.blade_cd0 / 8 * rho * a * omega_r**3
    omega = omega_r / spec.rotor_radius_m
    kv = m.kv_rpm_per_v * 2 * math.pi / 60
    current = (p_ind + p0) / omega * kv + m.no_load_current_a
    p_motor = (current * m.resistance_ohm + omega / kv) * current
    p_batt = n * p_motor / m.esc_efficiency + spec.avionics_power_w
    return p_batt, n * (p_ind + p0), n * p_ind


@pytest.mark.parametrize("name", available_platforms())
def test_hover_power_closed_form(name: str) -> None:
    spec = load_platform(name)
    for payload in _payloads(spec):
        pc = PowerChain(spec, ENV)
        t = spec.total_mass(payload) * STANDARD_GRAVITY_MS2 / spec.n_rotors
        s = pc.step([t] * spec.n_rotors, (0.0, 0.0, 0.0), RHO, 0.01)
        p_batt, p_shaft, p_ind = _hover_closed_form(spec, payload, RHO)
        assert s.electrical_power_w == pytest.approx(p_batt, rel=1e-9)
        assert s.voltage_v * s.current_a == pytest.approx(p_batt, rel=1e-12)
        assert s.shaft_power_w == pytest.approx(p_shaft, rel=1e-9)
        assert s.induced_power_w == pytest.approx(p_ind, rel=1e-9)
        assert trim_power(spec, payload, 0.0, ENV).electrical_power_w == pytest.approx(p_batt)
        assert not s.depleted


def test_axial_climb_power_closed_form() -> None:
    spec = load_platform("iris")
    t, vc = 4.0, 2.0
    a = spec.disc_area_per_rotor_m2
    vh = math.sqrt(t / (2 * RHO * a))
    vi = -vc / 2 + math.sqrt(vc * vc / 4 + vh * vh)
    pc = PowerChain(spec, ENV)
    s = pc.step([t] * 4, (0.0, 0.0, vc), RHO, 0.01)
    assert s.induced_power_w == pytest.approx(4 * spec.rotor.induced_power_factor * t * vi)
    assert s.shaft_power_w == pytest.approx(s.induced_power_w + 4 * t * vc + s.profile_power_w)


@pytest.mark.parametrize("name", available_platforms())
def test_trim_matches_chain_in_forward_flight(name: str) -> None:
    spec = load_platform(name)
    tp = trim_power(spec, _payloads(spec)[-1], 10.0, ENV)
    # force balance of the trim
    w = spec.total_mass(_payloads(spec)[-1]) * STANDARD_GRAVITY_MS2
    tt = tp.thrust_per_rotor_n * spec.n_rotors
    c, s = math.cos(tp.tilt_rad), math.sin(tp.tilt_rad)
    assert tt * s - tp.parasite_drag_n - tp.h_force_n * c == pytest.approx(0.0, abs=1e-8)
    assert tt * c + tp.h_force_n * s - w == pytest.approx(0.0, abs=1e-8)
    pc = PowerChain(spec, ENV)
    smp = pc.step([tp.thrust_per_rotor_n] * spec.n_rotors, (10.0 * c, 0.0, 10.0 * s), RHO, 0.01)
    assert smp.electrical_power_w == pytest.approx(tp.electrical_power_w, rel=1e-9)
    assert smp.shaft_power_w == pytest.approx(tp.shaft_power_w, rel=1e-9)
    # parasite work appears through the tilt: T V sin(theta) = (D + H cos) V
    assert tp.axial_power_w == pytest.approx((tp.parasite_drag_n + tp.h_force_n * c) * 10.0)


@pytest.mark.parametrize("name", available_platforms())
def test_power_vs_airspeed_is_u_shaped(name: str) -> None:
    spec = load_platform(name)
    speeds = np.arange(0.0, 31.0, 1.0)
    for payload in _payloads(spec):
        p = np.array([trim_power(spec, payload, float(v), ENV).electrical_power_w for v in speeds])
        k = int(np.argmin(p))
        assert 0 < k < len(speeds) - 1, (name, payload, p)
        assert np.all(np.diff(p[k:]) > 0)
        # one minimum: before it the power may first rise a little (rotor drag grows with
        # V^2 before the induced power falls), then falls
        d = np.diff(p[: k + 1])
        assert np.all(d[np.argmax(d < 0) :] < 0) and p[k] < p[0], (name, payload, p)
        assert np.all(d < 0.005 * p[0]), (name, payload, p)
        # isolated rotors (no wake interference): induced power falls with speed over the
        # paper's range (at much higher speeds the growing thrust can raise T v_i again)
        if spec.rotor.wake_interference == 0.0:
            ind = [trim_power(spec, payload, float(v), ENV).induced_power_w for v in speeds[:17]]
            assert all(b < a for a, b in itertools.pairwise(ind))


def test_descent_and_vortex_ring_well_behaved() -> None:
    spec = load_platform("m100")
    t = spec.mass_kg * STANDARD_GRAVITY_MS2 / 4
    pc = PowerChain(spec, ENV)
    for vz in np.linspace(-20.0, 5.0, 251):
        for vx in (0.0, 2.0, 8.0):
            s = pc.step([t] * 4, (vx, 0.0, float(vz)), RHO, 0.01)
            assert math.isfinite(s.electrical_power_w) and s.electrical_power_w > 0.0
            assert math.isfinite(s.shaft_power_w)


def test_deterministic_and_warm_start_independent() -> None:
    spec = load_platform("octocopter")
    rng = np.random.default_rng(0)
    seq = [
        (list(150 + 20 * rng.standard_normal(8)), tuple(rng.normal(0, 5, 3))) for _ in range(200)
    ]
    a, b = PowerChain(spec, ENV), PowerChain(spec, ENV)
    ra = [a.step(t, v, RHO, 0.01) for t, v in seq]
    rb = [b.step(t, v, RHO, 0.01) for t, v in seq]
    assert ra == rb
    # the warm start changes nothing but speed: a fresh chain gives the same power
    for t, v in seq[::37]:
        c = PowerChain(spec, ENV)
        assert c.step(t, v, RHO, 0.01).shaft_power_w == pytest.approx(
            PowerChain(spec, ENV).step(t, v, RHO, 0.01).shaft_power_w, rel=1e-9
        )
        fresh = PowerChain(spec, ENV).step(t, v, RHO, 0.01)
        a.reset()
        assert a.step(t, v, RHO, 0.01).shaft_power_w == pytest.approx(fresh.shaft_power_w, 1e-9)


def test_hover_until_depleted() -> None:
    spec = load_platform("iris")
    pc = PowerChain(spec, ENV)
    t = [spec.mass_kg * STANDARD_GRAVITY_MS2 / 4] * 4
    dt, e, k = 0.1, 0.0, 0
    while True:
        s = pc.step(t, (0.0, 0.0, 0.0), RHO, dt)
        k += 1
        if s.depleted:
            break
        e += s.electrical_power_w * dt / 3600
        assert k < 10**6
    # endurance is plausible: most of the pack energy delivered before cut-off
    assert 0.8 * spec.battery.energy_wh < e < spec.battery.energy_wh
    assert pc.depleted


def test_inplane_force_sum() -> None:
    spec = load_platform("typhoon_h480")
    pc = PowerChain(spec, ENV)
    thrusts = [3.0, 3.2, 2.9, 3.1, 3.0, 3.05]
    v = (7.0, -2.0, 0.5)
    hx, hy, hz = pc.inplane_force_body(thrusts, v, RHO)
    r = spec.rotor
    c = inplane_force_coefficient(
        r.solidity, r.blade_cd0, r.thrust_coefficient, r.rotor_drag_coefficient
    )
    ex = sum(
        rotor_inplane_force(
            t,
            tip_speed_from_thrust(t, RHO, spec.disc_area_per_rotor_m2, r.thrust_coefficient),
            v[0],
            v[1],
            c,
        )[0]
        for t in thrusts
    )
    assert hx == pytest.approx(ex, rel=1e-12) and hx < 0 < hy and hz == 0.0


@pytest.mark.parametrize("name", ["m100", "octocopter"])
def test_batch_rows_equal_single_chains_bit_for_bit(name: str) -> None:
    """A batch of K chains gives each vehicle exactly the numbers its own chain gives."""
    spec = load_platform(name)
    rng = np.random.default_rng(5)
    k = 13
    envs = [Environment(temperature_c=float(rng.uniform(-5.0, 35.0))) for _ in range(k)]
    batch = PowerChain.batch([spec] * k, envs, [1.0] * k)
    singles = [PowerChain(spec, e) for e in envs]
    for _ in range(40):
        t = rng.uniform(0.0, 12.0, (k, spec.n_rotors))
        t[rng.random(t.shape) < 0.05] = 0.0  # a stopped rotor now and then
        vb = rng.normal(0.0, 8.0, (k, 3))
        vb[rng.random(k) < 0.2, :2] = 0.0  # no in-plane flow
        rho = rng.uniform(1.0, 1.3, k)
        got = batch.step_batch(t, vb, rho, 0.02)
        hx, hy = batch.inplane_force_batch(t, vb, rho)
        for j in range(k):
            one = singles[j].step(t[j], tuple(vb[j]), float(rho[j]), 0.02)
            assert tuple(float(v[j]) for v in got[:7]) == tuple(one[:7])
            h = singles[j].inplane_force_body(t[j], tuple(vb[j]), float(rho[j]))
            assert (float(hx[j]), float(hy[j])) == h[:2]
    with pytest.raises(ValueError, match="share rotors"):
        PowerChain.batch([spec, load_platform("iris")], [ENV, ENV], [1.0, 1.0])
