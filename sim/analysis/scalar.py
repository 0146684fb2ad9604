"""Minimum and root of a function of one variable on an interval (Brent's methods), in plain Python.

The planner's optimal speed needs one bounded minimisation and two bracketed roots per answer;
``scipy.optimize`` would do it, but importing it costs ~0.25-0.4 s, most of a planner answer's
time. These are the two classical algorithms of R. P. Brent, *Algorithms for Minimization
without Derivatives* (Prentice-Hall 1973; Dover 2002): ``localmin`` (ch. 5, golden section
with parabolic interpolation) and ``zero`` (ch. 4, bisection with secant and inverse quadratic
interpolation), written from the book's description. Both evaluate the function only inside the
interval and stop when the answer is known to ``xtol``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["minimize_bounded", "root_bracketed"]

_GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))
_SQRT_EPS = math.sqrt(2.220446049250313e-16)
_EPS = 2.220446049250313e-16


def minimize_bounded(
    f: Callable[[float], float], a: float, b: float, xtol: float, maxiter: int = 500
) -> tuple[float, float]:
    """(x, f(x)) of a local minimum of ``f`` on ``[a, b]``, located to about ``xtol``."""
    if not (a < b and xtol > 0.0):
        raise ValueError(f"minimize_bounded needs a < b and xtol > 0, got {a!r}, {b!r}, {xtol!r}")
    x = w = v = a + _GOLDEN * (b - a)
    fx = fw = fv = f(x)
    d = e = 0.0
    for _ in range(maxiter):
        m = 0.5 * (a + b)
        tol = _SQRT_EPS * abs(x) + xtol / 3.0
        t2 = 2.0 * tol
        if abs(x - m) <= t2 - 0.5 * (b - a):
            break
        golden = True
        if abs(e) > tol:  # try the parabola through x, w, v
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            else:
                q = -q
            r, e = e, d
            if abs(p) < abs(0.5 * q * r) and q * (a - x) < p < q * (b - x):
                d = p / q
                u = x + d
                if u - a < t2 or b - u < t2:  # not too close to an end
                    d = tol if x < m else -tol
                golden = False
        if golden:
            e = (b - x) if x < m else (a - x)
            d = _GOLDEN * e
        u = x + (d if abs(d) >= tol else (tol if d > 0.0 else -tol))
        fu = f(u)
        if fu <= fx:
            if u < x:
                b = x
            else:
                a = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v in (x, w):
                v, fv = u, fu
    return x, fx


def root_bracketed(
    f: Callable[[float], float], a: float, b: float, xtol: float, maxiter: int = 200
) -> float:
    """A root of ``f`` in ``[a, b]`` (``f(a)`` and ``f(b)`` of opposite signs), to ``xtol``."""
    fa, fb = f(a), f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if (fa > 0.0) == (fb > 0.0):
        raise ValueError(f"root_bracketed: f({a!r}) and f({b!r}) have the same sign")
    c, fc = a, fa
    d = e = b - a
    for _ in range(maxiter):
        if (fb > 0.0) == (fc > 0.0):  # keep the root between b and c
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 2.0 * _EPS * abs(b) + 0.5 * xtol
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return b
        if abs(e) < tol or abs(fa) <= abs(fb):
            d = e = m  # bisection
        else:
            s = fb / fa
            if a == c:  # secant
                p = 2.0 * m * s
                q = 1.0 - s
            else:  # inverse quadratic interpolation
                q = fa / fc
                r = fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e, d = d, p / q
            else:
                d = e = m
        a, fa = b, fb
        b += d if abs(d) > tol else (tol if m > 0.0 else -tol)
        fb = f(b)
    return b
