"""Fault matrix (issue 26), item 5: route distances across the date line and near the poles.

The routes' legs are WGS84 geodesics (``sim.planner.routes.geodesic_legs``). Each distance is
checked against a closed form that does not use the geodesic code: the equator is a geodesic
(arc = a * dlon), a meridian's arc is the integral of the meridional radius of curvature
M(phi) = a (1 - e^2) / (1 - e^2 sin^2 phi)^1.5, and near a pole the ellipsoid is a sphere of
radius a^2 / b (the radius of curvature at the pole) to within 1e-5.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from scipy.integrate import quad

from sim import planner
from sim.planner.routes import geodesic_legs

A = 6378137.0  # WGS84 semi-major axis (m)
F = 1.0 / 298.257223563  # WGS84 flattening
E2 = F * (2.0 - F)
B = A * (1.0 - F)


def _meridian_arc(lat0: float, lat1: float) -> float:
    m = lambda p: A * (1.0 - E2) / (1.0 - E2 * math.sin(p) ** 2) ** 1.5  # noqa: E731
    return quad(m, math.radians(lat0), math.radians(lat1), epsabs=1e-9)[0]


def _polar_sphere(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    p1, p2, dl = math.radians(lat1), math.radians(lat2), math.radians(lon2 - lon1)
    h = math.sin((p2 - p1) / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    return 2.0 * math.asin(math.sqrt(h)) * A * A / B


def _route(tmp_path: Path, *pts: tuple[float, float]) -> planner.Route:
    p = tmp_path / "r.csv"
    p.write_text("lat,lon\n" + "\n".join(f"{a},{b}" for a, b in pts) + "\n")
    return planner.load_route(p)


def test_across_the_date_line(tmp_path: Path) -> None:
    r = _route(tmp_path, (0.0, 179.999), (0.0, -179.999))
    assert r.length_m == pytest.approx(A * math.radians(0.002), rel=1e-9)  # 222.639 m
    assert r.points_enu_m[1] == pytest.approx((222.639, 0.0), abs=1e-3)  # east, not west
    e = planner.estimate("m100", 0.5, route=r, calibration=False)
    assert e.feasible and e.distance_m < 300  # before: 40,074,794 m, infeasible
    back = _route(tmp_path, (10.0, -179.9995), (10.0, 179.9995))  # westward
    assert back.points_enu_m[1][0] < 0 and back.length_m == pytest.approx(109.6, abs=0.1)


def test_over_the_pole_and_along_a_meridian(tmp_path: Path) -> None:
    r = _route(tmp_path, (89.9, 0.0), (89.9, 180.0))  # through the pole
    assert r.length_m == pytest.approx(2.0 * _meridian_arc(89.9, 90.0), rel=1e-7)  # 22,339 m
    q = _route(tmp_path, (0.0, 0.0), (90.0, 0.0))
    assert q.length_m == pytest.approx(_meridian_arc(0.0, 90.0), rel=1e-9)
    assert q.length_m == pytest.approx(10_001_965.729, abs=1e-3)  # the WGS84 quarter meridian


@pytest.mark.parametrize(
    "pts",
    [((89.5, 0.0), (89.5, 90.0)), ((-89.7, 10.0), (-89.8, -150.0)), ((89.95, -170), (89.9, 170))],
)
def test_near_the_poles(tmp_path: Path, pts) -> None:
    (lat1, lon1), (lat2, lon2) = pts
    r = _route(tmp_path, *pts)
    assert r.length_m == pytest.approx(_polar_sphere(lat1, lon1, lat2, lon2), rel=2e-5)


def test_a_polyline_keeps_each_leg_and_its_heading(tmp_path: Path) -> None:
    pts = ((40.4168, -3.7038), (40.4168, -3.7020), (40.4180, -3.7020))
    legs = geodesic_legs([p[0] for p in pts], [p[1] for p in pts])
    assert legs[0][1] == pytest.approx(90.0, abs=1e-3) and legs[1][1] == pytest.approx(0.0)
    assert legs[1][0] == pytest.approx(_meridian_arc(40.4168, 40.4180), rel=1e-9)
    r = _route(tmp_path, *pts)
    (x0, y0), (x1, y1), (x2, y2) = r.points_enu_m
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(legs[0][0], rel=1e-12)
    assert math.hypot(x2 - x1, y2 - y1) == pytest.approx(legs[1][0], rel=1e-12)
    assert r.length_m == pytest.approx(legs[0][0] + legs[1][0], rel=1e-12)
