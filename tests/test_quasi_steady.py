"""Quasi-steady balance: closed forms of the force balance, the power identity, the old trim."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from sim.physics.aero import inplane_force_coefficient
from sim.physics.atmosphere import Environment
from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.physics.power_chain import PowerChain
from sim.physics.quasi_steady import quasi_steady, solve_thrust_attitude, trim_power
from sim.vehicle.spec import load_platform

RHO = 1.2


def test_force_balance_is_solved() -> None:
    spec = load_platform("m100")
    rng = np.random.default_rng(3)
    f = np.column_stack([rng.normal(0, 5, 50), rng.normal(0, 5, 50), rng.uniform(20, 40, 50)])
    v = rng.normal(0, 8, (50, 3))
    t, z = solve_thrust_attitude(spec, f, v, np.full(50, RHO))
    r = spec.rotor
    c = inplane_force_coefficient(
        r.solidity, r.blade_cd0, r.thrust_coefficient, r.rotor_drag_coefficient
    )
    tip = np.sqrt(t / spec.n_rotors / (r.thrust_coefficient * RHO * spec.disc_area_per_rotor_m2))
    v_in = v - np.sum(v * z, axis=1)[:, None] * z
    h = -(c * t / tip)[:, None] * v_in  # n rotors x (T/n)/tip = T / tip
    np.testing.assert_allclose(t[:, None] * z + h, f, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(z, axis=1), 1.0, rtol=1e-14)
    # each element is independent of the others in the batch
    t1, z1 = solve_thrust_attitude(spec, f[7], v[7], RHO)
    assert float(t1) == t[7] and np.array_equal(z1, z[7])


def test_level_trim_power_identity() -> None:
    # drag work appears through the tilt: T v_axial = (D_body + H_horizontal) V, and the
    # trim's electrical power equals the closed loop's power chain at the trim state
    spec = load_platform("m100_rodrigues")
    for v in (0.0, 4.0, 10.0, 15.0):
        tp = trim_power(spec, 0.5, v, rho=RHO)
        w = spec.total_mass(0.5) * STANDARD_GRAVITY_MS2
        tt = tp.thrust_per_rotor_n * spec.n_rotors
        c, s = math.cos(tp.tilt_rad), math.sin(tp.tilt_rad)
        assert tt * s - tp.parasite_drag_n - tp.h_force_n * c == pytest.approx(0.0, abs=1e-8)
        assert tt * c + tp.h_force_n * s - w == pytest.approx(0.0, abs=1e-8)
        assert tp.axial_power_w == pytest.approx(
            (tp.parasite_drag_n + tp.h_force_n * c) * v, abs=1e-9
        )
        pc = PowerChain(spec, Environment())
        smp = pc.step([tp.thrust_per_rotor_n] * 4, (v * c, 0.0, v * s), RHO, 0.01)
        assert smp.shaft_power_w == pytest.approx(tp.shaft_power_w, rel=1e-9)


def test_interference_adds_rear_rotor_power_only_in_forward_flight() -> None:
    spec = load_platform("m100")
    off = replace(spec, rotor=replace(spec.rotor, wake_interference=0.0))
    assert trim_power(spec, 0.0, 0.0, rho=RHO).electrical_power_w == pytest.approx(
        trim_power(off, 0.0, 0.0, rho=RHO).electrical_power_w, rel=1e-12
    )  # hover: the wakes go straight down
    on10, off10 = trim_power(spec, 0.0, 10.0, rho=RHO), trim_power(off, 0.0, 10.0, rho=RHO)
    assert on10.induced_power_w > 1.05 * off10.induced_power_w
    # per rotor: only the rear pair (rotors 1 and 2 of the X, nose first) pays
    pc_on, pc_off = PowerChain(spec, Environment()), PowerChain(off, Environment())
    t = [on10.thrust_per_rotor_n] * 4
    from sim.physics.power_chain import rotor_shaft_power

    c, s = math.cos(on10.tilt_rad), math.sin(on10.tilt_rad)
    a = rotor_shaft_power(spec, np.array(t), 10 * c, 10 * s, RHO, 0.0, (1.0, 0.0))[1]
    b = rotor_shaft_power(off, np.array(t), 10 * c, 10 * s, RHO, 0.0, (1.0, 0.0))[1]
    assert a[0] == pytest.approx(b[0]) and a[3] == pytest.approx(b[3])
    assert a[1] > b[1] and a[2] > b[2]
    assert pc_on.step(t, (10 * c, 0.0, 10 * s), RHO, 0.01).induced_power_w == pytest.approx(a.sum())
    assert pc_off.step(t, (10 * c, 0.0, 10 * s), RHO, 0.01).induced_power_w == pytest.approx(
        b.sum()
    )


def test_isolated_rotors_reproduce_the_classic_trim() -> None:
    # without rotor drag and interference, and with the H-force's work counted once, the trim
    # is the textbook one: P = kappa T v_i + P0 (1 + K mu^2) + D V (Leishman 2006 eq. 5.x)
    spec = load_platform("iris")
    for v in (0.0, 6.0, 12.0):
        tp = trim_power(spec, 0.3, v, rho=RHO)
        r = spec.rotor
        t = tp.thrust_per_rotor_n
        tip = math.sqrt(t / (r.thrust_coefficient * RHO * spec.disc_area_per_rotor_m2))
        mu = v * math.cos(tp.tilt_rad) / tip
        p0 = r.solidity * r.blade_cd0 / 8 * RHO * spec.disc_area_per_rotor_m2 * tip**3
        expect = tp.induced_power_w + 4 * p0 * (1 + r.profile_k * mu * mu) + tp.parasite_drag_n * v
        assert tp.shaft_power_w == pytest.approx(expect, rel=1e-9)


def test_quasi_steady_batch_matches_single_states() -> None:
    spec = load_platform("m100_rodrigues")
    rng = np.random.default_rng(9)
    f = np.column_stack([rng.normal(0, 3, 8), rng.normal(0, 3, 8), rng.uniform(30, 45, 8)])
    v = rng.normal(0, 6, (8, 3))
    nose = rng.normal(0, 1, (8, 2))
    nose /= np.linalg.norm(nose, axis=1, keepdims=True)
    q = quasi_steady(spec, f, v, np.full(8, RHO), nose)
    for k in (0, 5):
        one = quasi_steady(spec, f[k], v[k], RHO, nose[k])
        assert float(one.electrical_power_w) == pytest.approx(q.electrical_power_w[k], rel=1e-14)


def test_required_rotor_force_is_weight_plus_inertia_minus_body_drag() -> None:
    """m (a + g e_z) - D with the drag force D = -1/2 rho C_D A |v| v, elementwise, one mass
    per condition or one for all (the one glue the quasi-steady trim, the calibration states
    and the envelope share)."""
    from sim.physics.constants import STANDARD_GRAVITY_MS2
    from sim.physics.quasi_steady import required_rotor_force
    from sim.vehicle.spec import load_platform

    spec = load_platform("iris")
    cda = spec.drag_coefficient * spec.frontal_area_m2
    hover = required_rotor_force(spec, 0.5, 0.0, np.zeros(3), 1.2)
    assert hover == pytest.approx([0.0, 0.0, (spec.mass_kg + 0.5) * STANDARD_GRAVITY_MS2])
    v = np.array([[10.0, 0.0, 0.0], [0.0, -4.0, 3.0]])
    acc = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, -2.0]])
    pay = np.array([0.0, 0.3])
    f = required_rotor_force(spec, pay, acc, v, 1.2, np.array([0.0, 0.01]))
    m = spec.mass_kg + pay
    speed = np.linalg.norm(v, axis=1)
    drag = -0.5 * 1.2 * np.array([cda, cda + 0.01])[:, None] * speed[:, None] * v
    expect = m[:, None] * (acc + np.array([0.0, 0.0, STANDARD_GRAVITY_MS2])) - drag
    assert f == pytest.approx(expect, rel=1e-12)
