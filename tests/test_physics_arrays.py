"""Array-first physics: arrays agree with scalars element by element, and the inflow solve
reproduces the scalar solve it replaced bit for bit (climb, level flight, descent, VRS)."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest

from sim.physics import aero
from sim.physics.atmosphere import Environment
from sim.physics.power_chain import PowerChain, rotor_shaft_power
from sim.physics.powertrain import motor_input
from sim.vehicle.spec import load_platform

REF = pathlib.Path(__file__).parent / "fixtures" / "inflow_reference.json"


def test_inflow_solve_matches_the_old_scalar_solve_bit_for_bit() -> None:
    rows = np.array(json.loads(REF.read_text())["rows"])
    x, m, g, ratio, glauert = rows.T
    assert np.array_equal(aero.induced_velocity_ratio(x, m, g), ratio)
    assert np.array_equal(aero.glauert_inflow_ratio(x, m, g), glauert)
    # descent (x < 0) and the vortex-ring band (m < 1.2) are covered
    assert np.sum((x < 0) & (m < 1.2)) > 100 and np.sum(x <= -2) > 50


def test_inflow_element_result_independent_of_the_array() -> None:
    rng = np.random.default_rng(3)
    x, m, g = rng.uniform(-5, 3, 64), rng.uniform(0, 2, 64), rng.uniform(0, 2, 64)
    r = aero.induced_velocity_ratio(x, m, g)
    assert all(
        aero.induced_velocity_ratio(a, b, c) == ri for a, b, c, ri in zip(x, m, g, r, strict=True)
    )
    # broadcasting: any shape
    assert aero.induced_velocity_ratio(x.reshape(8, 8), 0.5, 1.0).shape == (8, 8)


@pytest.mark.parametrize(
    ("fn", "args"),
    [
        (aero.hover_induced_velocity, (1.2, 0.08)),
        (aero.tip_speed_from_thrust, (1.2, 0.08, 0.012)),
        (aero.ideal_hover_power, (1.2, 0.08)),
    ],
)
def test_thrust_functions_array_equals_scalar(fn, args) -> None:
    t = np.array([0.0, 1.0, 5.5, 9.75])
    out = fn(t, *args)
    assert [fn(float(v), *args) for v in t] == list(out)


def test_profile_drag_h_force_motor_array_equals_scalar() -> None:
    rng = np.random.default_rng(5)
    tip, mu = rng.uniform(20, 80, 6), rng.uniform(0, 0.3, 6)
    p = aero.profile_power(1.2, 0.08, tip, 0.1, 0.02, mu, 4.65)
    assert list(p) == [
        aero.profile_power(1.2, 0.08, a, 0.1, 0.02, b, 4.65) for a, b in zip(tip, mu, strict=True)
    ]
    v = rng.normal(0, 8, (6, 3))
    d = aero.parasite_drag_force(v, 1.2, 0.6, 0.07)
    assert np.array_equal(d[2], aero.parasite_drag_force(v[2], 1.2, 0.6, 0.07))
    t = rng.uniform(1, 10, 6)
    hx, _ = aero.rotor_inplane_force(t, tip, v[:, 0], v[:, 1], 0.9)
    assert hx[1] == aero.rotor_inplane_force(t[1], tip[1], v[1, 0], v[1, 1], 0.9)[0]
    shaft, omega = rng.uniform(-5, 80, 6), rng.uniform(0, 900, 6)
    pw = motor_input(shaft, omega, 36.6, 0.12, 0.5)[0]
    assert list(pw) == [
        motor_input(a, b, 36.6, 0.12, 0.5)[0] for a, b in zip(shaft, omega, strict=True)
    ]


def test_power_chain_rotors_in_one_call_equal_rotor_by_rotor() -> None:
    spec = load_platform("octocopter")
    t = np.array([0.0, 40.0, 42.0, 41.0, 39.5, 40.5, 41.5, 38.0])
    one = rotor_shaft_power(spec, t, 9.0, -0.4, 1.18, np.ones(8))
    for k in range(8):
        each = rotor_shaft_power(spec, t[k], 9.0, -0.4, 1.18, 1.0)
        assert [float(q[k]) for q in one] == [float(q) for q in each]
    pc = PowerChain(spec, Environment())
    s = pc.step(t, (9.0, 0.0, -0.4), 1.18, 0.02)
    assert s.shaft_power_w == sum(float(v) for v in one[0])
