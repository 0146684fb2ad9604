"""Energy-optimal cruise speed, by either of the planner's models.

Quasi-steady model (default): a dense scan of the mission energy over the range of the speed
grid (every ``SCAN_STEP_MS`` and every grid speed, all missions in one array call), then a
bounded minimisation (Brent's, :func:`sim.analysis.scalar.minimize_bounded`) of the model's
energy around the best scan speed, to ``OPTIMUM_XTOL_MS``; the interval within the tolerance is
bracketed on the scan and its ends found by root finding (Brent's,
:func:`sim.analysis.scalar.root_bracketed`) on the same energy.  No spline: the model itself is
minimised.

Closed loop: every grid speed is flown in MuJoCo, a cubic spline through the energies is
minimised (:func:`sim.analysis.stats.spline_optimum`), the interval read on the spline.

Speeds beyond the platform's capability in this wind and flights that do not complete (battery
depleted) are excluded from the optimum and reported in ``failed``; ``reserve_ok`` marks the
speeds whose flight lands with the reserve.

Without a speed grid the search spans 2 m/s to the vehicle's own maximum level airspeed
(:func:`default_grid`: the limit ``uav-energy platforms`` prints, here of the platform as
resolved, calibration included, with the payload in the mission's air), so that a fast
vehicle's optimum is not cut off at an arbitrary 16 m/s.
The answer carries the evidence class of the flight at the optimum
(:mod:`sim.planner.evidence`): an optimum beyond the airspeeds the calibration flights covered
is marked ``extrapolated``.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable, Sequence

import numpy as np

from sim.physics.atmosphere import Environment
from sim.physics.constants import J_PER_WH
from sim.planner import qs_flight
from sim.planner.api import answer
from sim.planner.base import (
    DEFAULT_ALTITUDE_M,
    DEFAULT_INTERVAL_TOLERANCE,
    DEFAULT_MODEL,
    DEFAULT_RESERVE_FRACTION,
    INTERVAL_GRID_POINTS,
    OPTIMUM_XTOL_MS,
    QUASI_STEADY,
    SCAN_STEP_MS,
    PlannerError,
)
from sim.planner.checks import check_legs, check_speed, max_airspeed_ms
from sim.planner.request import CalibrationLike, PlatformLike, Request, WindLike, request
from sim.planner.results import Estimate, OptimalSpeed
from sim.planner.routes import Route, build_mission, load_route
from sim.vehicle.spec import PlatformSpec

__all__ = ["default_grid", "optimal_speed", "scan_speeds", "speed_interval"]

#: Lowest speed of the default search (m/s): the lower end of Choi (2026)'s 2-16 m/s grid.
GRID_START_MS = 2.0
#: What set the top of the speeds searched (``OptimalSpeed.scan_limit``).
LIMIT_VEHICLE = "the vehicle's maximum level airspeed with this payload"
LIMIT_GRID = "the speed grid given"


def speed_interval(
    speeds: np.ndarray, energies: np.ndarray, v_opt: float, e_min: float, tol: float, bc: str
) -> tuple[float, float]:
    """(low, high) speeds around ``v_opt`` whose spline energy is within ``tol`` of ``e_min``."""
    from scipy.interpolate import CubicSpline

    ok = np.isfinite(energies)
    s, e = speeds[ok], energies[ok]
    spline = CubicSpline(s, e, bc_type=bc)  # same spline as spline_optimum
    grid = np.linspace(s[0], s[-1], INTERVAL_GRID_POINTS)
    inside = spline(grid) <= e_min * (1.0 + tol)
    k = int(np.argmin(np.abs(grid - v_opt)))
    lo = k
    while lo > 0 and inside[lo - 1]:
        lo -= 1
    hi = k
    while hi < len(grid) - 1 and inside[hi + 1]:
        hi += 1
    return float(grid[lo]), float(grid[hi])


def default_grid(
    spec: PlatformSpec,
    payload_kg: float = 0.0,
    env: Environment | None = None,
    height_m: float = 0.0,
) -> tuple[list[float], float]:
    """The default speed grid of ``spec`` and its top: every 1 m/s from :data:`GRID_START_MS`
    up to the vehicle's maximum level airspeed with ``payload_kg`` in ``env`` at ``height_m``
    (:func:`max_airspeed_ms`, the function whose no-payload, standard-atmosphere value
    ``uav-energy platforms`` prints), rounded down to the scan's step, and that top."""
    vmax = max_airspeed_ms(spec, payload_kg, env, height_m)
    top = math.floor(vmax / SCAN_STEP_MS) * SCAN_STEP_MS  # on the scan's own steps
    grid = [float(v) for v in range(int(GRID_START_MS), math.floor(top) + 1)]
    if top > grid[-1] + 1e-9:
        grid.append(float(top))
    return grid, float(top)


def scan_speeds(grid: Sequence[float]) -> list[float]:
    """The quasi-steady scan: every ``SCAN_STEP_MS`` from the grid's lowest to its highest
    speed, and the grid speeds themselves."""
    lo, hi = min(grid), max(grid)
    n = math.floor((hi - lo) / SCAN_STEP_MS + 1e-9)
    return sorted({*(round(lo + i * SCAN_STEP_MS, 9) for i in range(n + 1)), *grid})


def _energy_wh(req: Request) -> float:
    """The quasi-steady mission energy of ``req`` (no battery: the energy does not need it)."""
    p = qs_flight.plan(req.spec, req.payload_kg, req.mission, req.env, req.wind)
    tl = qs_flight.power_timelines(req.spec, [p])[0]
    return float(np.sum(tl.power_w * tl.dt_s) / J_PER_WH)


def optimal_speed(
    platform: PlatformLike,
    payload_kg: float = 0.0,
    *,
    distance_m: float | None = None,
    route: Route | str | os.PathLike[str] | None = None,
    speed_ms: float = 10.0,
    speeds_ms: Sequence[float] | None = None,
    altitude_m: float = DEFAULT_ALTITUDE_M,
    heading_deg: float = 0.0,
    environment: Environment | None = None,
    wind: WindLike = None,
    seed: int = 0,
    reserve_fraction: float = DEFAULT_RESERVE_FRACTION,
    tolerance: float = DEFAULT_INTERVAL_TOLERANCE,
    workers: int | None = None,
    calibration: CalibrationLike = None,
    payload_drag_area_m2: float | None = None,
    model: str = DEFAULT_MODEL,
    progress: Callable[[int, int], None] | None = None,
) -> OptimalSpeed:
    """Energy-optimal cruise speed of a mission and the speeds within ``tolerance`` of it.

    ``speeds_ms``: the closed loop flies these speeds; the quasi-steady model scans their
    range densely (module docstring); default (None): :func:`default_grid`, 2 m/s up to the
    vehicle's maximum level airspeed.  ``speed_ms`` (the user's speed) is evaluated too, so
    the penalty of flying it can be reported.  ``progress(done, total)`` is called as the
    work proceeds; ``workers`` processes fly the closed loop's grid.

    Raises:
        PlannerError: bad inputs, fewer than 4 grid speeds, or too few speeds that complete
            the mission (4 for the closed loop's spline, 3 for the quasi-steady minimisation).
    """
    if route is not None and not isinstance(route, Route):
        route = load_route(route)
    if not math.isfinite(tolerance) or not 0.0 < tolerance < 1.0:
        raise PlannerError(f"interval tolerance must be in (0, 1), got {tolerance:g}")
    if speeds_ms is not None:
        grid = sorted({float(v) for v in speeds_ms})
        if len(grid) < 4:
            raise PlannerError(f"the speed grid needs at least 4 distinct speeds, got {len(grid)}")
        for v in grid:
            check_speed(v)
    check_speed(speed_ms)
    req = request(
        platform, payload_kg, distance_m=distance_m, route=route, speed_ms=speed_ms,
        altitude_m=altitude_m, heading_deg=heading_deg, environment=environment, wind=wind,
        seed=seed, reserve_fraction=reserve_fraction, calibration=calibration,
        payload_drag_area_m2=payload_drag_area_m2, model=model,
    )  # fmt: skip
    if speeds_ms is None:
        grid, top = default_grid(req.spec, req.payload_kg, req.env, req.altitude_m)
        limit = (top, LIMIT_VEHICLE)
    else:
        limit = (grid[-1], LIMIT_GRID)
    alt = float(altitude_m)  # checked by request(); a route's heights take precedence

    def at(v: float) -> Request:
        m = build_mission(v, alt, distance_m, route, heading_deg)[0]
        return dataclasses.replace(req, mission=m, speed_ms=float(v))

    if req.model == QUASI_STEADY:
        out = _optimal_qs(req, at, grid, tolerance, progress)
    else:
        out = _optimal_cl(req, at, grid, tolerance, workers, progress)
    return dataclasses.replace(out, scan_limit_ms=limit[0], scan_limit=limit[1])


def _result(
    req: Request,
    speeds: Sequence[float],
    ests: Sequence[Estimate | PlannerError],
    v_opt: float,
    e_min: float,
    interior: bool,
    interval: tuple[float, float],
    tolerance: float,
    user: Estimate | PlannerError,
    est_opt: Estimate,
    method: str,
) -> OptimalSpeed:
    energies = [e.energy_wh if isinstance(e, Estimate) and e.completed else math.nan for e in ests]
    failed = {
        f"{v:g}": (str(e) if isinstance(e, PlannerError) else e.reason)
        for v, e in zip(speeds, ests, strict=True)
        if not (isinstance(e, Estimate) and e.completed)
    }
    user_e = user.energy_wh if isinstance(user, Estimate) and user.completed else math.nan
    rp = req.rp
    return OptimalSpeed(
        platform=req.spec.name,
        parameter_source=rp.parameter_source,
        payload_kg=req.payload_kg,
        distance_m=req.distance_m,
        v_opt_ms=float(v_opt),
        e_min_wh=float(e_min),
        interior=bool(interior),
        interval_ms=interval,
        tolerance=float(tolerance),
        user_speed_ms=req.speed_ms,
        user_energy_wh=float(user_e),
        user_penalty=float(user_e / e_min - 1.0),
        speeds_ms=tuple(float(v) for v in speeds),
        energies_wh=tuple(float(e) for e in energies),
        reserve_ok=tuple(isinstance(e, Estimate) and e.feasible for e in ests),
        failed=failed,
        estimate_at_opt=est_opt,
        model=est_opt.model,
        method=method,
        payload_drag_area_m2=rp.payload_drag_area_m2,
        payload_drag_source=rp.payload_drag_source,
        evidence=est_opt.evidence,
        evidence_detail=est_opt.evidence_detail,
        scan_limit_ms=float(max(speeds)),
        scan_limit=LIMIT_GRID,
    )


def _optimal_qs(
    req: Request,
    at: Callable[[float], Request],
    grid: Sequence[float],
    tolerance: float,
    progress: Callable[[int, int], None] | None,
) -> OptimalSpeed:
    from sim.analysis.scalar import minimize_bounded, root_bracketed  # no scipy: ~0.3 s import

    speeds = scan_speeds(grid)
    reqs = [at(v) for v in [*speeds, req.speed_ms]]
    ests = qs_flight.estimates(reqs)
    scan, user = ests[:-1], ests[-1]
    if progress is not None:
        progress(len(reqs), len(reqs))
    s = np.array(speeds)
    e = np.array(
        [x.energy_wh if isinstance(x, Estimate) and x.completed else math.nan for x in scan]
    )
    ok = np.nonzero(np.isfinite(e))[0]
    if ok.size < 3:
        reasons = "; ".join(
            f"{v:g} m/s: {x if isinstance(x, PlannerError) else x.reason}"
            for v, x in zip(speeds, scan, strict=True)
            if not (isinstance(x, Estimate) and x.completed)
        )
        raise PlannerError(
            f"only {ok.size} of {len(speeds)} scanned speeds complete the mission; at least 3 "
            f"are needed (failures: {reasons})"
        )
    k = int(ok[np.argmin(e[ok])])
    interior = bool(ok[0] < k < ok[-1])

    def energy(v: float) -> float:
        return _energy_wh(at(v))

    if interior:
        x, fx = minimize_bounded(energy, float(s[k - 1]), float(s[k + 1]), OPTIMUM_XTOL_MS)
        v_opt, e_min = (float(x), float(fx)) if fx <= e[k] else (s[k], e[k])
    else:
        v_opt, e_min = float(s[k]), float(e[k])
    thr = e_min * (1.0 + tolerance)

    def edge(step: int) -> float:
        i = k
        while 0 <= i + step < len(s) and np.isfinite(e[i + step]) and e[i + step] <= thr:
            i += step
        j = i + step
        if not (0 <= j < len(s) and np.isfinite(e[j])):
            return float(s[i])
        a, b = sorted((float(s[i]), float(s[j])))
        return float(root_bracketed(lambda v: energy(v) - thr, a, b, OPTIMUM_XTOL_MS))

    lo, hi = edge(-1), edge(+1)
    lo, hi = min(lo, v_opt), max(hi, v_opt)
    est = answer(at(v_opt), keep_trace=False)
    return _result(req, speeds, scan, v_opt, e_min, interior, (lo, hi), tolerance, user, est,
                   "quasi-steady scan + bounded minimisation")  # fmt: skip


def _optimal_cl(
    req: Request,
    at: Callable[[float], Request],
    grid: Sequence[float],
    tolerance: float,
    workers: int | None,
    progress: Callable[[int, int], None] | None,
) -> OptimalSpeed:
    from sim.analysis.stats import spline_optimum
    from sim.planner import closed_loop

    for v in [*grid, req.speed_ms]:
        check_legs(req.spec, req.payload_kg, req.env, v, req.units)
    all_speeds = [*grid, *([] if req.speed_ms in grid else [req.speed_ms])]
    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    ests = closed_loop.answer_many([at(v) for v in all_speeds], n_workers, progress)
    energies = np.array(
        [e.energy_wh if isinstance(e, Estimate) and e.completed else math.nan for e in ests]
    )[: len(grid)]
    n_ok = int(np.sum(np.isfinite(energies)))
    if n_ok < 4:
        failed = "; ".join(
            f"{v:g} m/s: {e if isinstance(e, PlannerError) else e.reason}"
            for v, e, en in zip(grid, ests, energies, strict=False)
            if not np.isfinite(en)
        )
        raise PlannerError(
            f"only {n_ok} of {len(grid)} grid speeds completed the mission; at least 4 are "
            f"needed for the spline (failures: {failed})"
        )
    opt = spline_optimum(np.array(grid), energies)
    lo, hi = speed_interval(np.array(grid), energies, opt.v_opt, opt.e_min, tolerance, opt.bc_type)
    est = answer(at(opt.v_opt), keep_trace=False)
    user = ests[all_speeds.index(req.speed_ms)]
    return _result(req, grid, ests[: len(grid)], opt.v_opt, opt.e_min, opt.interior, (lo, hi),
                   tolerance, user, est, "closed-loop grid + cubic spline")  # fmt: skip
