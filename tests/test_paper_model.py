"""Tests for sim.models.paper: Choi (2026) Eqs. (3)-(9) against hand-computed values."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from sim.models.paper import (
    paper_breakdown,
    paper_energy_wh,
    paper_optimal_speed,
    paper_params,
    propeller_efficiency,
)
from sim.vehicle.spec import load_platform


def test_iris_hand_computed() -> None:
    # Iris (m = 1.4 kg), payload 0.5 kg, v = 9 m/s, rho = 1.225, 5 km. By hand:
    #   (3) F_d = 0.5 * 1.225 * 0.3 * 0.09 * 81 = 1.3395375 N
    #   (4) W = 1.9 * 9.81 = 18.639 N; W^1.5 = 18.639 * 4.317291 = 80.46998;
    #       sqrt(2 * 1.225 * 0.203) = sqrt(0.497350) = 0.705230; P_hover = 114.1045 W
    #   (5) P_thrust = 114.1045 + 1.3395375 * 9 = 126.1604 W
    #   eta_prop(9) = 0.80 + (0.65 - 0.80) * (9 - 8) / 8 = 0.78125
    #   (6) eta_total = 0.85 * 0.90 * 0.78125 = 0.59765625
    #   (7) P_actual = 126.1604 / 0.59765625 = 211.0918 W
    #   (8) P_total = 211.0918 * 1.05 = 221.6464 W
    #   (9) E = 221.6464 * 5000 / (9 * 3600) = 34.2047 Wh
    b = paper_breakdown("iris", 0.5, 9.0)
    assert b.drag_n == pytest.approx(1.3395375, rel=1e-12)
    assert b.p_hover_w == pytest.approx(114.1045, rel=2e-6)
    assert b.p_thrust_w == pytest.approx(126.1604, rel=2e-6)
    assert b.eta_prop == pytest.approx(0.78125, rel=1e-12)
    assert b.eta_total == pytest.approx(0.59765625, rel=1e-12)
    assert b.p_actual_w == pytest.approx(211.0918, rel=2e-6)
    assert b.p_total_w == pytest.approx(221.6464, rel=2e-6)
    assert b.energy_wh == pytest.approx(34.2047, rel=2e-6)
    assert paper_energy_wh("iris", 0.5, 9.0) == b.energy_wh


def test_octocopter_hand_computed_below_8ms() -> None:
    # Octocopter (14 kg), payload 2 kg, v = 5 m/s (eta_prop held at its 8 m/s value 0.70):
    #   F_d = 0.5 * 1.225 * 0.3 * 0.16 * 25 = 0.735 N
    #   W = 16 * 9.81 = 156.96 N; W^1.5 = 156.96 * 12.528368 = 1966.4527;
    #   sqrt(2 * 1.225 * 0.769) = sqrt(1.884050) = 1.372607; P_hover = 1432.641 W
    #   P_thrust = 1432.641 + 3.675 = 1436.316 W; eta_total = 0.75 * 0.85 * 0.70 = 0.44625
    #   P_actual = 3218.635 W; P_total = 3218.635 * 1.10 = 3540.498 W
    #   E = 3540.498 * 5000 / (5 * 3600) = 983.472 Wh
    b = paper_breakdown("octocopter", 2.0, 5.0)
    assert b.p_hover_w == pytest.approx(1432.641, rel=2e-6)
    assert b.eta_total == pytest.approx(0.44625, rel=1e-12)
    assert b.p_total_w == pytest.approx(3540.498, rel=2e-6)
    assert b.energy_wh == pytest.approx(983.472, rel=2e-6)


def test_propeller_efficiency_reading() -> None:
    p = paper_params("typhoon_h480")
    assert propeller_efficiency(p, 2.0) == propeller_efficiency(p, 8.0) == 0.80
    assert propeller_efficiency(p, 12.0) == pytest.approx(0.675)
    assert propeller_efficiency(p, 16.0) == pytest.approx(0.55)
    assert propeller_efficiency(p, 18.0) == pytest.approx(0.4875)  # extrapolated
    with pytest.raises(ValueError, match="propeller efficiency"):
        propeller_efficiency(p, 60.0)


def test_scalings() -> None:
    e1 = paper_energy_wh("iris", 0.3, 10.0, distance_m=5000.0)
    assert paper_energy_wh("iris", 0.3, 10.0, distance_m=10000.0) == pytest.approx(2 * e1)
    # at low speed drag is negligible and P_hover ~ rho^-1/2
    b1 = paper_breakdown("iris", 0.3, 2.0, rho=1.0)
    b2 = paper_breakdown("iris", 0.3, 2.0, rho=4.0)
    assert b1.p_hover_w == pytest.approx(2 * b2.p_hover_w)


def test_inputs() -> None:
    spec = load_platform("iris")
    assert paper_energy_wh(spec, 0.1, 8.0) == paper_energy_wh(spec.paper, 0.1, 8.0)
    assert paper_energy_wh("iris", 0.1, 8.0) == paper_energy_wh(spec, 0.1, 8.0)
    no_paper = dataclasses.replace(load_platform("m100"), paper=None)
    with pytest.raises(ValueError, match="no paper parameters"):
        paper_energy_wh(no_paper, 0.0, 8.0)
    # the M100's paper block (Experiment 1) comes from its platform file
    assert paper_params("m100").mass_kg == 2.4
    with pytest.raises(ValueError, match="speed_ms"):
        paper_energy_wh("iris", 0.1, 0.0)
    with pytest.raises(ValueError, match="payload_kg"):
        paper_energy_wh("iris", -0.1, 5.0)


@pytest.mark.parametrize("name", ["iris", "typhoon_h480", "octocopter"])
def test_optimal_speed_matches_dense_grid(name: str) -> None:
    params = paper_params(name)
    for payload in params.payloads_kg:
        v, e = paper_optimal_speed(params, payload)
        grid = np.linspace(2.0, 16.0, 14001)
        energies = [paper_energy_wh(params, payload, float(x)) for x in grid]
        k = int(np.argmin(energies))
        assert v == pytest.approx(grid[k], abs=2e-3)
        assert e <= energies[k] + 1e-9
