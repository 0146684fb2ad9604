"""Tests for sim.physics.battery: Thevenin model against closed forms."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from sim.physics.battery import (
    BatteryBank,
    TheveninBattery,
    capacity_factor,
    ocv_per_cell,
    resistance_factor,
    solve_current,
)
from sim.vehicle.spec import load_platform

SPEC = load_platform("m100").battery


def test_ocv_interpolation() -> None:
    assert ocv_per_cell(1.0, SPEC) == SPEC.ocv_v_per_cell[-1]
    assert ocv_per_cell(0.0, SPEC) == SPEC.ocv_v_per_cell[0]
    assert ocv_per_cell(1.5, SPEC) == SPEC.ocv_v_per_cell[-1]
    # halfway between the 0.50 and 0.55 table points
    mid = 0.5 * (SPEC.ocv_v_per_cell[10] + SPEC.ocv_v_per_cell[11])
    assert ocv_per_cell(0.525, SPEC) == pytest.approx(mid, rel=1e-14)
    vals = [ocv_per_cell(k / 100, SPEC) for k in range(101)]
    assert all(b >= a for a, b in itertools.pairwise(vals))


def test_temperature_factors() -> None:
    assert capacity_factor(25.0, SPEC) == 1.0
    assert capacity_factor(0.0, SPEC) == pytest.approx(1.0 - 0.005 * 25)
    assert capacity_factor(-200.0 + 100, SPEC) == SPEC.capacity_factor_min
    assert capacity_factor(60.0, SPEC) == SPEC.capacity_factor_max
    assert resistance_factor(25.0, SPEC) == 1.0
    expected = math.exp(2400.0 * (1 / 273.15 - 1 / 298.15))
    assert resistance_factor(0.0, SPEC) == pytest.approx(expected, rel=1e-14)
    assert resistance_factor(40.0, SPEC) < 1.0


def test_constant_current_matches_coulomb_counting() -> None:
    b = TheveninBattery(SPEC, temperature_c=25.0, soc0=1.0)
    current, dt, n = 20.0, 0.01, 30000  # 300 s
    for _ in range(n):
        b.step_current(current, dt)
    expected = 1.0 - current * dt * n / (SPEC.capacity_ah * 3600.0)
    assert b.soc == pytest.approx(expected, abs=1e-10)  # 30000 float additions
    # cold battery: less capacity, faster SoC drop
    c = TheveninBattery(SPEC, temperature_c=0.0, soc0=1.0)
    for _ in range(n):
        c.step_current(current, dt)
    assert c.soc == pytest.approx(
        1.0 - current * dt * n / (SPEC.capacity_ah * 0.875 * 3600.0), abs=1e-10
    )


def test_rc_step_response_is_exponential() -> None:
    b = TheveninBattery(SPEC, temperature_c=25.0, soc0=0.8)
    current, dt = 15.0, 0.05
    tau = SPEC.r1_ohm * SPEC.c1_farad
    for k in range(1, 2001):
        b.step_current(current, dt)
        t = k * dt
        assert b.v_rc == pytest.approx(current * SPEC.r1_ohm * (1 - math.exp(-t / tau)), rel=1e-9)


def test_terminal_voltage_and_energy_exact() -> None:
    b = TheveninBattery(SPEC, temperature_c=25.0, soc0=1.0)
    power, dt, n = 300.0, 0.1, 3000
    energy = 0.0
    for _ in range(n):
        e = b.emf()
        r = b.step_power(power, dt)
        assert r.voltage_v == pytest.approx(e - SPEC.r0_ohm * r.current_a, rel=1e-14)
        energy += r.voltage_v * r.current_a * dt
    assert energy == pytest.approx(power * dt * n, rel=1e-12)


def test_solve_current_root() -> None:
    i = solve_current(500.0, 24.0, 0.05)
    assert i is not None
    assert (24.0 - 0.05 * i) * i == pytest.approx(500.0, rel=1e-13)
    assert solve_current(24.0**2 / (4 * 0.05) * 1.01, 24.0, 0.05) is None
    assert solve_current(100.0, 20.0, 0.0) == 5.0


def test_depletion_by_cutoff_and_by_power() -> None:
    b = TheveninBattery(SPEC, temperature_c=25.0, soc0=0.05)
    depleted = False
    for _ in range(100000):
        r = b.step_power(400.0, 0.1)
        if r.depleted:
            depleted = True
            break
    assert depleted
    assert r.voltage_v <= SPEC.cells_series * SPEC.cutoff_v_per_cell or r.soc == 0.0
    big = TheveninBattery(SPEC, 25.0, 1.0)
    r = big.step_power(1e6, 0.01)
    assert r.depleted and big.soc == 1.0
    with pytest.raises(ValueError, match="soc0"):
        TheveninBattery(SPEC, 25.0, 1.2)


def test_bank_equals_single_batteries_bit_for_bit() -> None:
    """A BatteryBank's battery k follows exactly the single battery with the same inputs."""
    specs = [SPEC, load_platform("iris").battery, load_platform("octocopter").battery]
    temps, socs = (25.0, 0.0, 40.0), (1.0, 0.6, 0.3)
    singles = [TheveninBattery(s, t, q) for s, t, q in zip(specs, temps, socs, strict=True)]
    bank = BatteryBank([TheveninBattery(b.spec, b.temperature_c, b.soc) for b in singles])
    for step in range(400):
        p = [50.0 + 7.0 * step, 900.0 * (step % 3), 40.0]
        v, i, soc, dep = bank.step_power(np.array(p), 0.5)
        for k, b in enumerate(singles):
            one = b.step_power(p[k], 0.5)
            assert (float(v[k]), float(i[k]), float(soc[k]), bool(dep[k])) == tuple(one)
    assert dep.any()  # the loads were chosen to run some pack out
