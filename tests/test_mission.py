"""Tests of the missions and the trajectory generator (sim.flight.mission)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from sim.flight.mission import PHASES, FlightProfile, HoverMission, StraightMission, WaypointMission

Z0 = 0.15


def _sample(traj, dt=0.01, t_end=None):
    t_end = traj.end_time if t_end is None else t_end
    ts = np.arange(0.0, t_end + dt / 2, dt)
    ref, codes = traj.sample_array(ts)  # elementwise: each time's set-point as sample() gives
    ph = [PHASES[k] for k in codes.tolist()]
    return ts, ref, ph


def test_straight_mission_geometry_and_limits() -> None:
    pr = FlightProfile()
    m = StraightMission(distance_m=1000.0, cruise_speed_ms=10.0, altitude_m=50.0, heading_deg=90)
    tr = m.build(Z0)
    assert tr.start == (0.0, 0.0, Z0)
    np.testing.assert_allclose(tr.goal, (1000.0, 0.0, Z0), atol=1e-9)
    ts, ref, ph = _sample(tr)
    p, v, a = ref[:, :3], ref[:, 3:6], ref[:, 6:]
    assert np.max(p[:, 2]) == pytest.approx(Z0 + 50.0)
    vh = np.hypot(v[:, 0], v[:, 1])
    assert np.max(vh) == pytest.approx(10.0)
    assert np.max(np.abs(a)) <= pr.horizontal_accel_ms2 + 1e-12
    assert np.max(v[:, 2]) <= pr.climb_speed_ms + 1e-12
    assert np.min(v[:, 2]) >= -pr.descent_speed_ms - 1e-12
    # the set-points are consistent: velocity is the derivative of position
    dp = np.gradient(p, ts, axis=0)
    assert np.max(np.abs(dp - v)[5:-5]) < 0.02
    # phases appear in mission order
    order = [k for i, k in enumerate(ph) if i == 0 or ph[i - 1] != k]
    assert order == ["takeoff", "climb", "accelerate", "cruise", "decelerate", "descend", "landing"]
    # landing descent speed below land height
    low = (p[:, 2] < Z0 + pr.land_height_m - 0.01) & (ts > ts[-1] / 2)
    assert np.max(np.abs(v[low, 2])) <= pr.land_speed_ms + 1e-12


def test_cruise_duration_closed_form() -> None:
    d, v, acc = 5000.0, 10.0, FlightProfile().horizontal_accel_ms2
    tr = StraightMission(distance_m=d, cruise_speed_ms=v).build(Z0)
    _, _, ph = _sample(tr, dt=0.01)
    cruise = sum(1 for k in ph if k == "cruise") * 0.01
    assert cruise == pytest.approx((d - v * v / acc) / v, abs=0.02)


def test_after_end_keeps_descending() -> None:
    tr = HoverMission(altitude_m=5.0, hover_s=1.0).build(Z0)
    ref, ph = tr.sample(tr.end_time + 2.0)
    assert PHASES[ph] == "landing"
    assert ref[2] == pytest.approx(Z0 - 2.0 * FlightProfile().land_speed_ms)


def test_short_leg_triangular_profile() -> None:
    tr = StraightMission(distance_m=10.0, cruise_speed_ms=16.0, altitude_m=5.0).build(Z0)
    _, ref, _ = _sample(tr, dt=0.001)
    vmax = np.max(np.hypot(ref[:, 3], ref[:, 4]))
    assert vmax == pytest.approx(math.sqrt(10.0 * 3.0), rel=1e-3)


def test_waypoint_mission() -> None:
    wps = ((0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 0.0))
    m = WaypointMission(
        waypoints_enu_m=wps,
        cruise_speed_ms=8.0,
        altitudes_m=(20.0, 30.0, 30.0, 25.0),
        idle_before_s=5.0,
        idle_after_s=3.0,
    )
    tr = m.build(Z0)
    labels = [c[2] for c in tr.checkpoints]
    assert labels[0] == "idle_before" and "waypoint 3" in labels
    for lab, pt in ((c[2], c[1]) for c in tr.checkpoints):
        if lab.startswith("waypoint"):
            i = int(lab.split()[1])
            assert pt[:2] == pytest.approx(wps[i])
            assert pt[2] == pytest.approx(Z0 + m.altitudes_m[i])
    ts, ref, ph = _sample(tr)
    assert ph[0] == "idle_before"
    assert np.all(ref[ts < 5.0, 2] == Z0)
    vh = np.hypot(ref[:, 3], ref[:, 4])
    assert np.max(vh) == pytest.approx(8.0)
    np.testing.assert_allclose(tr.goal, (0.0, 0.0, Z0), atol=1e-9)


def test_bad_missions() -> None:
    with pytest.raises(ValueError, match="distance_m"):
        StraightMission(distance_m=-1.0)
    with pytest.raises(ValueError, match="cruise_speed_ms"):
        StraightMission(cruise_speed_ms=0.0)
    with pytest.raises(ValueError, match="at least 2"):
        WaypointMission(waypoints_enu_m=((0.0, 0.0),))
    with pytest.raises(ValueError, match="altitudes_m has 1"):
        WaypointMission(waypoints_enu_m=((0, 0), (1, 1)), altitudes_m=(10.0,))
    with pytest.raises(ValueError, match=r"FlightProfile\.land_speed_ms"):
        FlightProfile(land_speed_ms=0.0)


def test_waypoints_from_recorded_track() -> None:
    """A noisy triangular track (like the Rodrigues R1 route) simplifies to its corners."""
    rng = np.random.default_rng(0)
    corners = np.array([[0.0, 0.0], [200.0, 0.0], [100.0, 150.0], [0.0, 0.0]])
    pts = []
    for a, b in itertools.pairwise(corners):
        for s in np.linspace(0, 1, 100, endpoint=False):
            pts.append(a + s * (b - a))
    pts.append(corners[-1])
    pts = np.array(pts) + rng.normal(0, 0.5, (len(pts), 2))
    up = np.full(len(pts), 350.0 + 25.0)  # 25 m above a 350 m site
    up[:5] = np.linspace(350.0, 375.0, 5)
    up[-5:] = np.linspace(375.0, 350.0, 5)
    m = WaypointMission.from_track(pts[:, 0], pts[:, 1], up, cruise_speed_ms=8.0, tolerance_m=5.0)
    w = np.array(m.waypoints_enu_m)
    assert 4 <= len(w) <= 6
    for c in corners[1:3]:
        assert np.min(np.hypot(*(w - c).T)) < 3.0
    assert all(a == pytest.approx(25.0, abs=2.0) for a in m.altitudes_m[1:-1])
    with pytest.raises(ValueError, match="equal length"):
        WaypointMission.from_track([0.0, 1.0], [0.0], [0.0, 1.0], cruise_speed_ms=5.0)
