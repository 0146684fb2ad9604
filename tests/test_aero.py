"""Tests for sim.physics.aero against closed forms and direct numerical solutions."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from sim.physics.aero import (
    H_FORCE_PROFILE_K,
    advance_ratio,
    disc_overlap,
    glauert_inflow_ratio,
    hover_induced_velocity,
    induced_power,
    induced_velocity,
    induced_velocity_ratio,
    inplane_force_coefficient,
    parasite_drag_force,
    profile_power,
    rotor_inplane_force,
    tip_speed_from_thrust,
    vrs_empirical_ratio,
    wake_alignment,
    wake_interference_velocity,
    wake_skew_sin2,
)

RHO, AREA = 1.225, 0.05


def _smallest_root(x: float, m: float) -> float:
    """Smallest positive root of r^2 (m^2 + (x + r)^2) - 1 by scanning + brentq."""

    def g(r: float) -> float:
        return r * r * (m * m + (x + r) ** 2) - 1.0

    grid = np.linspace(1e-9, 2.0 + abs(x), 20001)
    vals = [g(r) for r in grid]
    for a, b, ga, gb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True):
        if ga < 0.0 <= gb:
            return brentq(g, a, b, xtol=1e-15, rtol=1e-14)
    raise AssertionError("no root found")


@pytest.mark.parametrize("x", [-4.0, -3.0, -2.5, -2.05, -1.5, -1.0, -0.3, 0.0, 0.2, 1.0, 3.0])
@pytest.mark.parametrize("m", [0.0, 0.1, 0.5, 1.0, 2.0, 4.0])
def test_glauert_matches_brentq(x: float, m: float) -> None:
    expected = _smallest_root(x, m)
    assert glauert_inflow_ratio(x, m) == pytest.approx(expected, rel=1e-8)
    # warm starts from anywhere converge to the same root
    for guess in (0.05, 0.7, 1.3, 5.0):
        assert glauert_inflow_ratio(x, m, guess) == pytest.approx(expected, rel=1e-8)


def test_glauert_matches_fsolve_forward_flight() -> None:
    """Dimensional Glauert equation v = T/(2 rho A sqrt(V_ip^2 + (V_ax + v)^2)) via fsolve."""
    t = 6.0
    for v_ip, v_ax in [(5.0, 0.3), (10.0, 1.0), (15.0, 2.5), (12.0, -0.5)]:

        def f(v: np.ndarray, v_ip: float = v_ip, v_ax: float = v_ax) -> np.ndarray:
            return v - t / (2 * RHO * AREA * np.sqrt(v_ip**2 + (v_ax + v) ** 2))

        ref = float(fsolve(f, 3.0, xtol=1e-13)[0])
        assert induced_velocity(t, v_ip, v_ax, RHO, AREA) == pytest.approx(ref, rel=1e-8)


def test_hover_limit_is_momentum_theory() -> None:
    t = 8.0
    vh = math.sqrt(t / (2 * RHO * AREA))
    assert hover_induced_velocity(t, RHO, AREA) == pytest.approx(vh, rel=1e-15)
    assert induced_velocity(t, 0.0, 0.0, RHO, AREA) == pytest.approx(vh, rel=1e-9)
    assert induced_power(t, 0.0, 0.0, RHO, AREA, 1.15) == pytest.approx(1.15 * t * vh, rel=1e-9)
    assert hover_induced_velocity(0.0, RHO, AREA) == 0.0
    assert induced_velocity(0.0, 5.0, 0.0, RHO, AREA) == 0.0


def test_axial_climb_and_windmill_closed_forms() -> None:
    for x in (0.5, 1.0, 3.0):
        assert induced_velocity_ratio(x, 0.0) == pytest.approx(-x / 2 + math.sqrt(x * x / 4 + 1))
    for x in (-2.5, -3.0, -6.0):  # windmill-brake state: v = -Vc/2 - sqrt(Vc^2/4 - vh^2)
        assert induced_velocity_ratio(x, 0.0) == pytest.approx(-x / 2 - math.sqrt(x * x / 4 - 1))


def test_induced_power_falls_with_forward_speed() -> None:
    t = 5.0
    speeds = np.linspace(0.0, 25.0, 51)
    p = [induced_power(t, v, 0.0, RHO, AREA, 1.15) for v in speeds]
    assert all(b < a for a, b in itertools.pairwise(p))
    # high-speed limit of Glauert: v_i -> T / (2 rho A V)
    v = 60.0
    assert induced_velocity(t, v, 0.0, RHO, AREA) == pytest.approx(
        t / (2 * RHO * AREA * v), rel=1e-3
    )


def test_vortex_ring_treatment_continuous_and_bounded() -> None:
    # pure axial descent inside the VRS band: the (end-corrected) empirical fit
    # Leishman's fit at x = -1: (1.15 + 1.125 - 1.372 + 1.718 - 0.655) / 1.15 = 1.70957
    assert vrs_empirical_ratio(-1.0) == pytest.approx(1.966 / 1.15, rel=1e-12)
    # end correction: c(-2) = (1.15 + 2.25 - 5.488 + 13.744 - 10.48) / 1.15 = 1.02261,
    # so r(-1) = 1.70957 - 0.02261 / 2 = 1.69826
    assert induced_velocity_ratio(-1.0, 0.0) == pytest.approx(1.966 / 1.15 - 0.0113043, rel=1e-5)
    assert induced_velocity_ratio(-2.0, 0.0) == pytest.approx(1.0, rel=1e-12)
    assert induced_velocity_ratio(-1e-9, 0.0) == pytest.approx(1.0, rel=1e-6)
    # far from VRS (in-plane >= 1.2 v_h) the pure Glauert root is used
    assert induced_velocity_ratio(-1.0, 1.3) == glauert_inflow_ratio(-1.0, 1.3)
    xs = np.linspace(-5.0, 2.0, 7001)
    ms = np.linspace(0.0, 2.0, 201)
    for m in ms:
        r = induced_velocity_ratio(xs, float(m))  # elementwise: each the scalar call's value
        assert np.all(np.isfinite(r)) and np.all(r > 0) and np.all(r < 2.0)
        # continuity in x on a 1e-3 grid (the windmill root has a square-root, infinite-slope
        # join at x = -2, hence the absolute bound; steepest elsewhere is slope ~4.1)
        assert np.max(np.abs(np.diff(r))) < 0.04
        lo, hi = (
            induced_velocity_ratio(-2.0 - 1e-10, float(m)),
            induced_velocity_ratio(-2.0, float(m)),
        )
        assert abs(lo - hi) < 1e-3
    for x in (-3.0, -2.0, -1.8, -1.0, -0.2):
        r = induced_velocity_ratio(x, ms)
        assert np.max(np.abs(np.diff(r))) < 6.0 * (ms[1] - ms[0])


def test_parasite_drag_exact() -> None:
    v = np.array([3.0, -4.0, 1.0])
    f = parasite_drag_force(v, 1.2, 0.3, 0.09)
    assert np.allclose(f, -0.5 * 1.2 * 0.3 * 0.09 * math.sqrt(26.0) * v, rtol=1e-15, atol=0)
    assert np.array_equal(parasite_drag_force(np.zeros(3), 1.2, 0.3, 0.09), np.zeros(3))
    with pytest.raises(ValueError, match="shape"):
        parasite_drag_force(np.zeros(2), 1.2, 0.3, 0.09)


def test_tip_speed_and_profile_power() -> None:
    ct, sigma, cd0 = 0.014, 0.12, 0.025
    t = 4.0
    omega_r = tip_speed_from_thrust(t, RHO, AREA, ct)
    assert ct * RHO * AREA * omega_r**2 == pytest.approx(t, rel=1e-14)
    p_hover = profile_power(RHO, AREA, omega_r, sigma, cd0, 0.0, 4.65)
    assert p_hover == pytest.approx(sigma * cd0 / 8 * RHO * AREA * omega_r**3, rel=1e-14)
    mu = advance_ratio(0.1 * omega_r, omega_r)
    assert mu == pytest.approx(0.1)
    assert profile_power(RHO, AREA, omega_r, sigma, cd0, mu, 4.65) == pytest.approx(
        p_hover * (1 + 4.65 * 0.01), rel=1e-14
    )
    assert advance_ratio(5.0, 0.0) == 0.0


def test_inplane_force_blade_element() -> None:
    # profile part: sigma Cd0/4 rho A (Omega R)^2 mu (Leishman 2006 sec 5.4), against the flow
    ct, sigma, cd0, t = 0.014, 0.12, 0.025, 4.0
    omega_r = tip_speed_from_thrust(t, RHO, AREA, ct)
    v = (6.0, -8.0, 1.0)
    c = inplane_force_coefficient(sigma, cd0, ct, 0.0)
    hx, hy = rotor_inplane_force(t, omega_r, v[0], v[1], c)
    mu = 10.0 / omega_r
    mag = sigma * cd0 / 4 * RHO * AREA * omega_r**2 * mu
    assert math.hypot(hx, hy) == pytest.approx(mag, rel=1e-13)
    assert hx / hy == pytest.approx(v[0] / v[1]) and hx < 0 < hy
    # rotor drag adds c_rd T mu; a stopped rotor has none
    hx2, hy2 = rotor_inplane_force(t, omega_r, v[0], v[1], c + 0.8)
    assert math.hypot(hx2, hy2) == pytest.approx(mag + 0.8 * t * mu, rel=1e-13)
    assert rotor_inplane_force(t, 0.0, v[0], v[1], c) == (0.0, 0.0)


def test_h_force_work_plus_torque_is_leishmans_profile_power() -> None:
    # the double count fixed: torque part (1 + (K - 2) mu^2) plus the H-force's work H V is
    # Leishman's total (1 + K mu^2), for any mu
    ct, sigma, cd0, t, k = 0.012, 0.09, 0.022, 8.0, 4.65
    omega_r = tip_speed_from_thrust(t, RHO, AREA, ct)
    c = inplane_force_coefficient(sigma, cd0, ct, 0.0)
    for v in (0.0, 3.0, 10.0, 20.0):
        mu = v / omega_r
        torque = profile_power(RHO, AREA, omega_r, sigma, cd0, mu, k - H_FORCE_PROFILE_K)
        hx, _ = rotor_inplane_force(t, omega_r, v, 0.0, c)
        total = profile_power(RHO, AREA, omega_r, sigma, cd0, mu, k)
        assert torque - hx * v == pytest.approx(total, rel=1e-12)


def test_disc_overlap_closed_forms() -> None:
    assert disc_overlap(0.0) == 1.0 and disc_overlap(2.0) == 0.0 and disc_overlap(3.0) == 0.0
    # lens of two unit circles one radius apart: (2 acos(1/2) - sqrt(3)/2) / pi
    assert disc_overlap(1.0) == pytest.approx((2 * math.pi / 3 - math.sqrt(3) / 2) / math.pi)
    assert np.all(np.diff(disc_overlap(np.linspace(0, 2, 41))) <= 0)


def test_wake_alignment_x_quad() -> None:
    th = np.radians([45.0, 135.0, 225.0, 315.0])
    xy = 0.325 * np.column_stack([np.cos(th), np.sin(th)])
    a = wake_alignment(xy, (1.0, 0.0), 0.1651)  # nose first: the rear pair behind the front
    expect = np.zeros((4, 4))
    expect[0, 1] = expect[3, 2] = 1.0
    assert np.allclose(a, expect)
    assert np.allclose(wake_alignment(xy, (-1.0, 0.0), 0.1651), expect.T)  # backwards: swapped
    c = wake_alignment(xy, (0.0, 1.0), 0.1651)  # to the left: rotors 3, 2 trail 0, 1
    assert c[0, 3] == pytest.approx(1.0) and c[1, 2] == pytest.approx(1.0)
    assert c.sum() == pytest.approx(2.0)
    both = wake_alignment(xy, np.array([[1.0, 0.0], [0.0, 1.0]]), 0.1651)
    assert np.array_equal(both[0], a) and np.array_equal(both[1], c)


def test_wake_interference_limits() -> None:
    assert wake_skew_sin2(0.0, 5.0, 0.0) == 0.0  # hover: the wake goes straight down
    assert wake_skew_sin2(1e6, 5.0, 0.0) == pytest.approx(1.0)
    assert wake_skew_sin2(4.0, 2.0, 1.0) == pytest.approx(16.0 / 25.0)
    a = np.array([[0.0, 1.0], [0.0, 0.0]])
    dv = wake_interference_velocity(np.array([4.0, 3.0]), np.array([1.0, 1.0]), a, 2.0)
    assert np.allclose(dv, [0.0, 8.0])  # rotor 1 in rotor 0's far wake: twice its v_i
