"""Trajectories: straight rest-to-rest segments and holds, sampled as set-points.

A :class:`TrajectoryBuilder` appends segments (each flown with a trapezoidal speed profile:
limited acceleration, limited speed) and holds; :meth:`TrajectoryBuilder.build` gives the
:class:`Trajectory`, whose ``sample_array(t)`` returns the position, velocity and acceleration
set-points (world ENU) and the phase indices at many times in one call (the runner samples a
block of control steps at a time), ``sample(t)`` one of them. Missions
(:mod:`sim.flight.mission`) are built from these pieces, and so can custom missions (the
Experiment 1 replays). Phase codes index :data:`PHASES` (:data:`sim.phases.MISSION_PHASES`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sim import phases
from sim.phases import MISSION_PHASES

__all__ = [
    "IDLE_AFTER",
    "IDLE_BEFORE",
    "LAND",
    "PHASES",
    "PHASE_CODE",
    "TAKEOFF",
    "FlightProfile",
    "Piece",
    "Trajectory",
    "TrajectoryBuilder",
    "positive",
    "simplify_track",
]

#: Set-point phases (:data:`sim.phases.MISSION_PHASES`); a log stores the index.
PHASES: tuple[str, ...] = MISSION_PHASES
#: Index of each phase name in :data:`PHASES`.
PHASE_CODE: dict[str, int] = {name: i for i, name in enumerate(PHASES)}
IDLE_BEFORE = PHASE_CODE[phases.IDLE_BEFORE]
TAKEOFF = PHASE_CODE[phases.TAKEOFF]
LAND = PHASE_CODE[phases.LANDING]
IDLE_AFTER = PHASE_CODE[phases.IDLE_AFTER]


def positive(name: str, value: float, allow_zero: bool = False) -> float:
    """``value`` as a float, checked finite and > 0 (>= 0 with ``allow_zero``)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    ok = v >= 0.0 if allow_zero else v > 0.0
    if not (ok and math.isfinite(v)):
        raise ValueError(f"{name} must be a finite number {'>=' if allow_zero else '>'} 0, got {v}")
    return v


@dataclass(frozen=True)
class FlightProfile:
    """Speed/acceleration limits used by every mission (PX4 defaults, module docstring)."""

    takeoff_speed_ms: float = 1.5
    takeoff_height_m: float = 2.5
    climb_speed_ms: float = 3.0
    descent_speed_ms: float = 1.5
    land_speed_ms: float = 0.7
    land_height_m: float = 5.0
    horizontal_accel_ms2: float = 3.0
    vertical_accel_ms2: float = 3.0

    def __post_init__(self) -> None:
        for k, v in self.__dict__.items():
            positive(f"FlightProfile.{k}", v)


@dataclass(frozen=True)
class Piece:
    """A constant-acceleration interval of a trajectory's set-points (world ENU).

    Over ``0 <= tau < duration`` the set-point is ``p0 + v0 tau + accel tau^2 / 2`` with
    velocity ``v0 + accel tau``, in phase ``phase`` (an index of :data:`PHASES`).
    """

    t0: float
    duration: float
    p0: tuple[float, float, float]
    v0: tuple[float, float, float]
    accel: tuple[float, float, float]
    phase: int


@dataclass(frozen=True)
class _Segment:
    t0: float
    t_acc: float  # end of acceleration (relative)
    t_dec: float  # start of deceleration (relative)
    t_end: float  # duration
    p0: tuple[float, float, float]
    u: tuple[float, float, float]
    vmax: float
    amax: float
    length: float
    phases: tuple[int, int, int]  # accelerating, constant, decelerating


def _segment(
    t0: float,
    p0: Sequence[float],
    p1: Sequence[float],
    vmax: float,
    amax: float,
    phase: int | tuple[int, int, int],
    hold_s: float = 0.0,
) -> _Segment:
    d = [p1[k] - p0[k] for k in range(3)]
    length = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
    phases = (phase, phase, phase) if isinstance(phase, int) else phase
    if length == 0.0:
        return _Segment(t0, 0.0, hold_s, hold_s, tuple(p0), (0.0, 0.0, 0.0), 0.0, 0.0, 0.0, phases)
    u = tuple(c / length for c in d)
    if length >= vmax * vmax / amax:
        t_a = vmax / amax
        t_c = (length - vmax * t_a) / vmax
        v_pk = vmax
    else:
        v_pk = math.sqrt(length * amax)
        t_a = v_pk / amax
        t_c = 0.0
    return _Segment(t0, t_a, t_a + t_c, 2.0 * t_a + t_c, tuple(p0), u, v_pk, amax, length, phases)


def simplify_track(points: np.ndarray, tol: float) -> list[int]:
    """Indices of ``points`` (n x 3) kept by Ramer-Douglas-Peucker simplification.

    Iterative; the first and last points are always kept, every dropped point lies within
    ``tol`` of the polyline through the kept ones.
    """
    keep = {0, len(points) - 1}
    stack = [(0, len(points) - 1)]
    while stack:
        a, b = stack.pop()
        if b <= a + 1:
            continue
        seg = points[b] - points[a]
        rel = points[a + 1 : b] - points[a]
        L = float(np.linalg.norm(seg))
        if L == 0.0:
            d = np.linalg.norm(rel, axis=1)
        else:
            d = np.linalg.norm(np.cross(rel, seg / L), axis=1)
        k = int(np.argmax(d))
        if d[k] > tol:
            m = a + 1 + k
            keep.add(m)
            stack.append((a, m))
            stack.append((m, b))
    return sorted(keep)


class Trajectory:
    """Time-parametrised set-points of a mission.

    Attributes:
        start: initial (resting) position of the body origin.
        goal: landing point (x, y, ground-clearance z).
        end_time: time at which the landing set-point reaches the ground.
        checkpoints: (time, point, label) at the end of each segment, for the runner's
            "waypoint not reached in time" check.
        land_speed_ms: descent speed commanded after ``end_time`` until touchdown is detected.
    """

    def __init__(self, segments: list[_Segment], land_speed_ms: float, labels: list[str]) -> None:
        self._seg = segments
        last = segments[-1]
        self.start = segments[0].p0
        self.end_time = last.t0 + last.t_end
        self.goal = tuple(last.p0[k] + last.u[k] * last.length for k in range(3))
        self.land_speed_ms = land_speed_ms
        self.checkpoints = [
            (
                s.t0 + s.t_end,
                tuple(s.p0[k] + s.u[k] * s.length for k in range(3)),
                lab,
            )
            for s, lab in zip(segments, labels, strict=True)
        ]

        # the segments as arrays, for :meth:`sample_array`
        self._t0 = np.array([s.t0 for s in segments])
        self._seg_num = np.array(
            [(s.t_acc, s.t_dec, s.t_end, s.vmax, s.amax, s.length) for s in segments]
        )
        self._p0 = np.array([s.p0 for s in segments])
        self._u = np.array([s.u for s in segments])
        self._phases = np.array([s.phases for s in segments], dtype=np.int8)

    def pieces(self) -> tuple[Piece, ...]:
        """The set-points as constant-acceleration :class:`Piece` s, in time order, up to
        ``end_time`` (what :meth:`sample` returns, interval by interval; empty ones dropped)."""
        out = []
        for s in self._seg:
            u = s.u
            a = s.amax
            d_a = 0.5 * a * s.t_acc * s.t_acc
            parts = (
                (0.0, s.t_acc, 0.0, 0.0, a, s.phases[0]),
                (s.t_acc, s.t_dec - s.t_acc, d_a, s.vmax, 0.0, s.phases[1]),
                (s.t_dec, s.t_end - s.t_dec, s.length - d_a, s.vmax, -a, s.phases[2]),
            )
            for tau0, dur, dist, vel, acc, ph in parts:
                if dur <= 0.0:
                    continue
                p0 = tuple(s.p0[k] + u[k] * dist for k in range(3))
                out.append(
                    Piece(
                        s.t0 + tau0,
                        dur,
                        p0,  # type: ignore[arg-type]
                        (u[0] * vel, u[1] * vel, u[2] * vel),
                        (u[0] * acc, u[1] * acc, u[2] * acc),
                        ph,
                    )
                )
        return tuple(out)

    def reset(self) -> None:
        """Kept for callers of the former stateful sampler; sampling is stateless now."""

    def sample(self, t: float) -> tuple[tuple[float, ...], int]:
        """Set-point at time ``t``: (9-tuple, phase index); :meth:`sample_array` of one time."""
        ref, ph = self.sample_array(np.array([float(t)]))
        return tuple(ref[0].tolist()), int(ph[0])

    def sample_array(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Set-points at the times ``t`` (1-D): ``(ref (n, 9), phase (n,) int8)``.

        ``ref`` = position, velocity, acceleration (world ENU) of the trapezoidal profile of the
        segment running at each time; after the end of the landing segment the set-point keeps
        descending at ``land_speed_ms`` until touchdown. Elementwise: each time's set-point is
        the same whatever the other times.
        """
        t = np.asarray(t, dtype=float)
        n = len(self._seg)
        k = np.searchsorted(self._t0[1:], t, side="right")
        t_acc, t_dec, t_end, vmax, a, length = (self._seg_num[k, j] for j in range(6))
        ph3 = self._phases[k]
        tau = t - self._t0[k]
        c0 = tau <= 0.0
        c1 = tau < t_acc
        c2 = tau < t_dec
        c3 = tau < t_end
        r = t_end - tau
        d_a = 0.5 * a * t_acc * t_acc
        zero = np.zeros_like(tau)
        dist = np.select(
            [c0, c1, c2, c3],
            [zero, 0.5 * a * tau * tau, d_a + vmax * (tau - t_acc), length - 0.5 * a * r * r],
            length,
        )
        vel = np.select([c0, c1, c2, c3], [zero, a * tau, vmax, a * r], zero)
        acc = np.select([c0, c1, c2, c3], [np.where(length > 0.0, a, 0.0), a, zero, -a], zero)
        ph = np.select([c0 | c1, c2], [ph3[:, 0], ph3[:, 1]], ph3[:, 2]).astype(np.int8)
        u = self._u[k]
        p = self._p0[k]
        ref = np.empty((len(t), 9))
        for j in range(3):
            ref[:, j] = p[:, j] + u[:, j] * dist
            ref[:, 3 + j] = u[:, j] * vel
            ref[:, 6 + j] = u[:, j] * acc
        # after the end of the landing segment: keep descending until touchdown
        tail = (k == n - 1) & (tau >= t_end)
        if tail.any():
            g = self.goal
            ls = self.land_speed_ms
            ref[tail] = 0.0
            ref[tail, 0] = g[0]
            ref[tail, 1] = g[1]
            ref[tail, 2] = g[2] - ls * (tau[tail] - t_end[tail])
            ref[tail, 5] = -ls
            ph[tail] = LAND
        return ref, ph


class TrajectoryBuilder:
    """Builds a :class:`Trajectory` segment by segment (public: custom missions use it).

    ``add`` appends a rest-to-rest straight segment to a point, ``hold`` a pause, ``takeoff``,
    ``leg`` and ``land`` the profile-limited building blocks of the missions here; ``t`` and
    ``p`` are the time and position where the next segment starts.
    """

    def __init__(self, profile: FlightProfile, start: tuple[float, float, float]) -> None:
        self.pr = profile
        self.t = 0.0
        self.p = start
        self.segs: list[_Segment] = []
        self.labels: list[str] = []

    @classmethod
    def start(
        cls, profile: FlightProfile, xy: Sequence[float], z_ground: float, idle_before_s: float
    ) -> TrajectoryBuilder:
        """A builder at ``(x, y, z_ground)`` with the optional motors-off wait before take-off."""
        b = cls(profile, (float(xy[0]), float(xy[1]), z_ground))
        if idle_before_s > 0:
            b.hold(idle_before_s, IDLE_BEFORE, "idle_before")
        return b

    def add(
        self,
        p1: Sequence[float],
        vmax: float,
        amax: float,
        phase: int | tuple[int, int, int],
        label: str,
        hold_s: float = 0.0,
    ) -> None:
        """Straight rest-to-rest segment to ``p1`` (speed/acceleration limits, phase codes)."""
        s = _segment(self.t, self.p, p1, vmax, amax, phase, hold_s)
        self.segs.append(s)
        self.labels.append(label)
        self.t += s.t_end
        self.p = tuple(float(c) for c in p1)

    def hold(self, duration: float, phase: int, label: str) -> None:
        """Stay at the current point for ``duration`` seconds."""
        self.add(self.p, 1.0, 1.0, phase, label, hold_s=duration)

    def takeoff(self, z_ground: float, altitude: float) -> None:
        """Vertical take-off to the take-off height, then climb to ``altitude``."""
        pr = self.pr
        x, y, _ = self.p
        z_to = z_ground + min(pr.takeoff_height_m, altitude)
        self.add(
            (x, y, z_to),
            pr.takeoff_speed_ms,
            pr.vertical_accel_ms2,
            PHASE_CODE["takeoff"],
            "takeoff",
        )
        if altitude > pr.takeoff_height_m:
            self.add(
                (x, y, z_ground + altitude),
                pr.climb_speed_ms,
                pr.vertical_accel_ms2,
                PHASE_CODE["climb"],
                "climb",
            )

    def land(self, z_ground: float) -> None:
        """Descend to the landing-approach height, then land at landing speed."""
        pr = self.pr
        x, y, z = self.p
        z_app = z_ground + pr.land_height_m
        if z > z_app:
            self.add(
                (x, y, z_app),
                pr.descent_speed_ms,
                pr.vertical_accel_ms2,
                PHASE_CODE["descend"],
                "descend",
            )
        self.add((x, y, z_ground), pr.land_speed_ms, pr.vertical_accel_ms2, LAND, "land")

    def leg(self, p1: tuple[float, float, float], ground_speed: float, label: str) -> None:
        """Straight 3-D leg at ``ground_speed`` (climb rate limited by the profile)."""
        pr = self.pr
        dx = p1[0] - self.p[0]
        dy = p1[1] - self.p[1]
        dz = p1[2] - self.p[2]
        lh = math.hypot(dx, dy)
        l3 = math.sqrt(lh * lh + dz * dz)
        if l3 == 0.0:
            return
        if lh > 0.0:
            vmax = ground_speed * l3 / lh
            amax = pr.horizontal_accel_ms2 * l3 / lh
            vz = abs(dz) / l3 * vmax
            vz_lim = pr.climb_speed_ms if dz > 0 else pr.descent_speed_ms
            if vz > vz_lim:  # too steep for the commanded ground speed: limit the climb rate
                vmax *= vz_lim / vz
        else:  # vertical leg
            vmax = pr.climb_speed_ms if dz > 0 else pr.descent_speed_ms
            self.add(
                p1, vmax, pr.vertical_accel_ms2, PHASE_CODE["climb" if dz > 0 else "descend"], label
            )
            return
        self.add(
            p1,
            vmax,
            amax,
            (PHASE_CODE["accelerate"], PHASE_CODE["cruise"], PHASE_CODE["decelerate"]),
            label,
        )

    def build(self, land_speed: float) -> Trajectory:
        """The trajectory of the segments so far (then descending at ``land_speed``)."""
        return Trajectory(self.segs, land_speed, self.labels)
