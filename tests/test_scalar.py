"""Brent's bounded minimum and bracketed root (sim.analysis.scalar) against closed forms."""

from __future__ import annotations

import math

import pytest

from sim.analysis.scalar import minimize_bounded, root_bracketed


@pytest.mark.parametrize(
    ("x0", "a", "b"), [(1.3, 0.0, 4.0), (-2.5, -3.0, 5.0), (14.98, 13.0, 16.0)]
)
def test_minimum_of_a_parabola_and_of_a_flat_quartic(x0: float, a: float, b: float) -> None:
    calls: list[float] = []

    def f(x: float) -> float:
        calls.append(x)
        return (x - x0) ** 2 + 3.0

    x, fx = minimize_bounded(f, a, b, 1e-6)
    assert abs(x - x0) < 1e-6 and fx == pytest.approx(3.0)
    assert all(a <= c <= b for c in calls) and len(calls) < 30
    x, _ = minimize_bounded(lambda t: (t - x0) ** 4, a, b, 1e-4)
    assert abs(x - x0) < 1e-2  # the quartic is flat: 1e-4 in x is 1e-16 in f


def test_minimum_at_an_end_and_of_a_mission_like_curve() -> None:
    x, _ = minimize_bounded(lambda t: t, 2.0, 3.0, 1e-6)
    assert 2.0 <= x < 2.0 + 1e-5
    # induced power falls, parasite power grows: E(v) = (a / v + b v^3) / v = a / v^2 + b v^2
    e = lambda v: (300.0 / v + 0.05 * v**3) / v  # noqa: E731
    v_star = (300.0 / 0.05) ** 0.25  # dE/dv = -2a / v^3 + 2 b v = 0
    x, _ = minimize_bounded(e, 5.0, 20.0, 1e-7)
    assert x == pytest.approx(v_star, abs=1e-6)


def test_roots() -> None:
    r = root_bracketed(lambda x: math.cos(x) - x, 0.0, 1.0, 1e-12)
    assert r == pytest.approx(0.7390851332151607, abs=1e-11)
    assert root_bracketed(lambda x: x**3 - 8.0, -10.0, 10.0, 1e-10) == pytest.approx(2.0, abs=1e-9)
    assert root_bracketed(lambda x: x - 1.0, 1.0, 3.0, 1e-9) == 1.0  # an end is the root
    with pytest.raises(ValueError, match="same sign"):
        root_bracketed(lambda x: x * x + 1.0, -1.0, 1.0, 1e-9)
    with pytest.raises(ValueError, match="a < b"):
        minimize_bounded(lambda x: x, 1.0, 1.0, 1e-6)
