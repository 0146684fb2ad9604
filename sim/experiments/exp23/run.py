"""Run one batch of closed-loop missions (Experiments 2 and 3) and write it as CSV.

A batch (:func:`sim.experiments.exp23.points.make_batches`) is flown as one lockstep batch
(:func:`sim.flight.runner.simulate_batch`); each row is the one the point gets when flown
alone (:func:`run_point`), whatever batch it is in.

Battery capacity: the paper's Eq. (9) ignores the battery's capacity, and at 2-3 m/s some real
packs cannot fly the 5 km. Every point is flown ONCE, with the platform's pack scaled to
``capacity_factor`` times its capacity (same cells, OCV curve, resistances, cut-off and mass:
only the charge is larger), so that every energy-speed curve is complete. Eq. (1) integrates
terminal V*I, which is exactly the power the ESCs and avionics demand (the battery delivers the
demanded power; thrust does not depend on the pack voltage in this model), so the energy and
the whole flight are the same as with the real pack for as long as the real pack would last.

Whether the *real* pack could fly the mission is then decided by replaying the real pack
(:class:`sim.physics.battery.TheveninBattery` with the platform's own capacity at the scenario
temperature) on the flight's logged 10 Hz battery power, zero-order hold like the runner's
50 Hz loop: the coulomb count against the real usable capacity and the terminal voltage
against the cut-off at every sample (:func:`real_pack_replay`). If the replayed pack reaches
cut-off, ``feasible`` is False with the reason and the energy drawn until then is
``energy_real_battery_wh``; ``battery`` says which pack the energy figure represents
(``real`` when the real pack suffices, else ``capacity_x<factor>``). The 10 Hz replay differs
from an in-loop 50 Hz pack by ~1e-4 in charge (the Eq. (1) sampling error of the runner), so
only missions within ~0.01 % of the pack's limit could get a different verdict
(``tests/test_exp23_pipeline.py`` checks energy and verdict against real-pack flights). A
hover beyond the thrust-share limit (:class:`InfeasibleError`) or any other failure gives
``energy_wh`` NaN with the reason. No point is dropped. ``exit_status``
(:class:`sim.flight.status.ExitStatus`) says what decided the verdict: the flight's own status,
``battery_depleted`` when only the real-pack replay runs out, ``infeasible`` when not flown.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import os
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd

from sim.experiments.exp23.points import Point, wind_enu
from sim.experiments.exp23.shortcut import CruiseWindow, cruise_end_s, extend, shortened
from sim.flight.mission import StraightMission
from sim.flight.runner import Job, Result, SimConfig, simulate_batch
from sim.flight.status import ExitStatus
from sim.physics.atmosphere import Environment
from sim.physics.battery import TheveninBattery
from sim.physics.constants import J_PER_WH, SECONDS_PER_HOUR
from sim.tables import write_table
from sim.vehicle.spec import PlatformSpec, load_platform

__all__ = [
    "ROW_COLUMNS",
    "PackReplay",
    "beyond_points",
    "environment_for",
    "fly_beyond",
    "real_pack_replay",
    "run_batch",
    "run_point",
    "spec_for",
]

ROW_COLUMNS = [
    "key",
    "platform",
    "parameter_set",
    "payload_kg",
    "speed_ms",
    "temperature_c",
    "relative_humidity_pct",
    "wind_along_ms",
    "wind_cross_ms",
    "turbulence_sigma_ms",
    "draw",
    "seed",
    "rho_kgm3",
    "energy_wh",
    "feasible",
    "infeasible_reason",
    "exit_status",
    "battery",
    "energy_real_battery_wh",
    "cruise_energy_wh",
    "cruise_duration_s",
    "noncruise_duration_s",
    "flight_time_s",
    "mean_cruise_airspeed_ms",
    "max_tracking_error_m",
    "real_pack_charge_ah",
    "real_pack_min_voltage_v",
]


def environment_for(point: Point, heading_deg: float) -> Environment:
    """The :class:`Environment` of a point's scenario for a track of ``heading_deg``."""
    s = point.scenario
    return Environment(
        temperature_c=s.temperature_c,
        relative_humidity_pct=s.relative_humidity_pct,
        wind_enu_ms=wind_enu(s, heading_deg),
        turbulence_sigma_ms=s.turbulence_sigma_ms,
    )


def _big_battery(spec: PlatformSpec, factor: float) -> PlatformSpec:
    bat = dataclasses.replace(spec.battery, capacity_ah=spec.battery.capacity_ah * factor)
    return dataclasses.replace(spec, battery=bat)


def _phase_stats(res: Result) -> dict[str, float]:
    log = res.log
    cruise = log[log["phase"] == "cruise"]
    t_cruise = float(cruise["t_s"].iloc[-1] - cruise["t_s"].iloc[0]) if len(cruise) > 1 else 0.0
    return {
        "cruise_energy_wh": float(res.phase_energy_wh.get("cruise", float("nan"))),
        "cruise_duration_s": t_cruise,
        "noncruise_duration_s": float(res.flight_time_s) - t_cruise,
        "flight_time_s": float(res.flight_time_s),
        "mean_cruise_airspeed_ms": float(cruise["airspeed_ms"].mean())
        if len(cruise)
        else float("nan"),
        "max_tracking_error_m": float(res.max_tracking_error_m),
    }


class PackReplay(NamedTuple):
    """Outcome of :func:`real_pack_replay`."""

    depleted: bool
    t_depleted_s: float
    soc_end: float
    min_voltage_v: float
    charge_ah: float
    energy_until_wh: float


def real_pack_replay(spec: PlatformSpec, temperature_c: float, log: pd.DataFrame) -> PackReplay:
    """Replay the platform's real pack on a flight's logged battery power (module docstring).

    Steps :class:`TheveninBattery` (real capacity at ``temperature_c``) with the power of each
    10 Hz sample held until the next one. Returns whether and when it reaches cut-off, the
    lowest terminal voltage, the charge drawn and the Eq. (1) energy until cut-off (or the
    whole flight).
    """
    t = log["t_s"].to_numpy(dtype=float)
    p = log["power_w"].to_numpy(dtype=float)
    if len(t) < 2:
        raise ValueError("real_pack_replay needs a log of at least 2 samples")
    bat = TheveninBattery(spec.battery, temperature_c)
    steps, depleted, charge_as = bat.step_power_series(np.maximum(p[:-1], 0.0), np.diff(t))
    n_ok = len(steps) if depleted else len(t)
    t_dep = float(t[len(steps) - 1]) if depleted else math.nan
    v_min = float(np.min(steps[:, 0]))
    seg = 0.5 * (p[1:n_ok] + p[: n_ok - 1]) * np.diff(t[:n_ok])
    return PackReplay(
        depleted=depleted,
        t_depleted_s=t_dep,
        soc_end=bat.soc,
        min_voltage_v=v_min,
        charge_ah=charge_as / SECONDS_PER_HOUR,
        energy_until_wh=float(np.sum(seg)) / J_PER_WH,
    )


def spec_for(point: Point, realistic: Mapping[str, Any] | None = None) -> PlatformSpec:
    """The platform of a point in its parameter set: the platform file (``paper``) or the
    transferred file ``<dir>/<platform>_realistic_<variant>.yaml`` (``realistic``; ``realistic``
    = ``{dir, variant}``, see sim.experiments.exp23.transfer)."""
    if point.parameter_set == "paper":
        return load_platform(point.platform)
    if point.parameter_set == "realistic":
        if not realistic:
            raise ValueError(f"{point.key}: the realistic parameter set needs its platform files")
        name = f"{point.platform}_realistic_{realistic['variant']}.yaml"
        return load_platform(Path(realistic["dir"]) / name)
    raise ValueError(f"{point.key}: unknown parameter set {point.parameter_set!r}")


class _Flown(NamedTuple):
    """A point's job, its environment, the full mission and the steady-cruise cut (``None``:
    flown in full) with its window."""

    job: Job
    env: Environment
    mission: StraightMission
    cut: float | None
    window: CruiseWindow | None


def _job(
    point: Point,
    mission_cfg: Mapping[str, Any],
    capacity_factor: float,
    spec: PlatformSpec,
    window: CruiseWindow | None = None,
) -> _Flown:
    """The closed-loop job of a point (the platform's pack scaled by ``capacity_factor``),
    with its cruise cut to the steady-cruise ``window`` unless it is turbulent or its power
    chain is not at the log rate (:mod:`sim.experiments.exp23.shortcut`; ``None``: flown in
    full)."""
    if not (math.isfinite(capacity_factor) and capacity_factor >= 1.0):
        raise ValueError(f"capacity_factor must be >= 1, got {capacity_factor!r}")
    env = environment_for(point, float(mission_cfg["heading_deg"]))
    mission = StraightMission(
        distance_m=float(mission_cfg["distance_m"]),
        cruise_speed_ms=point.speed_ms,
        altitude_m=float(mission_cfg["altitude_m"]),
        heading_deg=float(mission_cfg["heading_deg"]),
    )
    cfg = SimConfig(power_dt_s=mission_cfg.get("power_dt_s"))
    flown, cut = mission, None
    at_log_rate = cfg.power_dt_s is not None and abs(cfg.power_dt_s - cfg.log_dt_s) < 1e-12
    if window is not None and env.turbulence_sigma_ms == 0.0 and at_log_rate:
        short = shortened(mission, window)
        if short is not None:
            flown, cut = short
    job = Job(
        _big_battery(spec, capacity_factor),
        flown,
        env,
        seed=point.seed,
        payload_kg=point.payload_kg,
        config=cfg,
    )
    return _Flown(job, env, mission, cut, window)


def _result(f: _Flown, res: Result) -> Result | None:
    """The full mission's result (the short flight's, extended by its steady cruise); ``None``
    when the window is not steady."""
    if f.cut is None or f.window is None:
        return res
    flown, cfg = f.job.platform, f.job.config  # the flown (scaled) pack: the extension checks it
    if not isinstance(flown, PlatformSpec) or cfg is None:  # pragma: no cover - _job makes both
        raise TypeError("a shortened job carries its platform spec and its SimConfig")
    return extend(res, flown, f.mission, f.cut, f.window, f.env.temperature_c, cfg)


def _row(
    point: Point, env: Environment, capacity_factor: float, spec: PlatformSpec, res: Result
) -> dict:
    """The CSV row of a flown point (module docstring)."""
    s = point.scenario
    row: dict[str, Any] = {
        "key": point.key,
        "platform": point.platform,
        "parameter_set": point.parameter_set,
        "payload_kg": point.payload_kg,
        "speed_ms": point.speed_ms,
        "temperature_c": s.temperature_c,
        "relative_humidity_pct": s.relative_humidity_pct,
        "wind_along_ms": s.wind_along_ms,
        "wind_cross_ms": s.wind_cross_ms,
        "turbulence_sigma_ms": s.turbulence_sigma_ms,
        "draw": point.draw,
        "seed": point.seed,
        "rho_kgm3": env.density(0.0),
    }
    nan = float("nan")
    blank = dict.fromkeys(ROW_COLUMNS[ROW_COLUMNS.index("cruise_energy_wh") :], nan)
    big_tag = f"capacity_x{capacity_factor:g}"
    if res.status is ExitStatus.INFEASIBLE:
        row.update(
            energy_wh=nan,
            feasible=False,
            infeasible_reason=res.reason,
            exit_status=ExitStatus.INFEASIBLE.value,
            battery="real",
            energy_real_battery_wh=nan,
            **blank,
        )
        return row
    if not res.success:
        reason = f"{big_tag}: {res.reason}"
        if len(res.log) >= 2:
            rp = real_pack_replay(spec, s.temperature_c, res.log)
            if rp.depleted:
                reason = f"real battery: depleted at t={rp.t_depleted_s:.1f} s; " + reason
        row.update(
            energy_wh=nan,
            feasible=False,
            infeasible_reason=reason,
            exit_status=res.status.value,
            battery=big_tag,
            energy_real_battery_wh=nan,
            **blank,
        )
        return row
    rp = real_pack_replay(spec, s.temperature_c, res.log)
    row.update(
        energy_wh=res.energy_wh,
        feasible=not rp.depleted,
        infeasible_reason=(
            f"real battery: battery depleted at t={rp.t_depleted_s:.1f} s "
            f"(soc={rp.soc_end:.3f}, replayed on the flight's power)"
            if rp.depleted
            else ""
        ),
        exit_status=(ExitStatus.BATTERY_DEPLETED if rp.depleted else ExitStatus.OK).value,
        battery=big_tag if rp.depleted else "real",
        energy_real_battery_wh=rp.energy_until_wh,
        **_phase_stats(res),
        real_pack_charge_ah=rp.charge_ah,
        real_pack_min_voltage_v=rp.min_voltage_v,
    )
    return row


def run_point(
    point: Point,
    mission_cfg: Mapping[str, Any],
    capacity_factor: float,
    spec: PlatformSpec | None = None,
    realistic: Mapping[str, Any] | None = None,
    window: CruiseWindow | None = None,
) -> dict:
    """Fly one point (see module docstring) and return its CSV row as a dict.

    ``spec`` overrides the platform of the point (tests use a smaller pack); otherwise
    :func:`spec_for` picks it from the point's parameter set. ``window``: the steady-cruise
    window (:mod:`sim.experiments.exp23.shortcut`), ``None`` flies the whole cruise.
    """
    spec = spec if spec is not None else spec_for(point, realistic)
    f, res = _fly([point], mission_cfg, capacity_factor, {point.key: spec}, window)[0]
    return _row(point, f.env, capacity_factor, spec, res)


def run_batch(
    points: Sequence[Point],
    mission_cfg: Mapping[str, Any],
    capacity_factor: float,
    realistic: Mapping[str, Any] | None = None,
    window: CruiseWindow | None = None,
) -> pd.DataFrame:
    """Fly the points of one batch in lockstep in this process; rows in key order (``window``:
    as for :func:`run_point`).

    Each row is the one :func:`run_point` gives (the lockstep runner's results do not
    depend on the batch).
    """
    pts = sorted(points, key=lambda p: p.key)
    specs = {
        k: spec_for(p, realistic)
        for k, p in {(p.parameter_set, p.platform): p for p in pts}.items()
    }
    by_key = {p.key: specs[p.parameter_set, p.platform] for p in pts}
    flown = _fly(pts, mission_cfg, capacity_factor, by_key, window)
    rows = [
        _row(p, f.env, capacity_factor, by_key[p.key], res)
        for p, (f, res) in zip(pts, flown, strict=True)
    ]
    return pd.DataFrame(rows, columns=ROW_COLUMNS)


def _fly(
    pts: Sequence[Point],
    mission_cfg: Mapping[str, Any],
    capacity_factor: float,
    specs: Mapping[str, PlatformSpec],
    window: CruiseWindow | None,
) -> list[tuple[_Flown, Result]]:
    """Each point's job and full-mission result, flown in one lockstep batch. A shortened
    flight that failed after its cut cruise (where it no longer flies the full mission: a pack
    at its cut-off in the descent, say) or whose window is not steady is flown again in full,
    in a second batch."""
    made = [_job(p, mission_cfg, capacity_factor, specs[p.key], window) for p in pts]
    flown = simulate_batch([f.job for f in made], infeasible="result")
    results: list[Result | None] = [_result(f, r) for f, r in zip(made, flown, strict=True)]
    again = [
        i for i, (f, r) in enumerate(zip(made, flown, strict=True))
        if f.cut is not None and (results[i] is None or (
            not r.success and r.status is not ExitStatus.INFEASIBLE and len(r.log)
            and float(r.log["t_s"].iloc[-1]) >= cruise_end_s(f.job.mission) - 1e-9))
    ]  # fmt: skip
    if again:
        logging.getLogger(__name__).info(
            "%d of %d shortened flights flown again in full (not steady, or failed after the cut)",
            len(again), sum(f.cut is not None for f in made),
        )  # fmt: skip
        redo = [_job(pts[i], mission_cfg, capacity_factor, specs[pts[i].key], None) for i in again]
        for i, f, r in zip(again, redo, simulate_batch([f.job for f in redo], "result"),
                           strict=True):  # fmt: skip
            made[i], results[i] = f, r
    return [(f, r) for f, r in zip(made, results, strict=True)]  # type: ignore[misc]


def run_batch_job(
    experiment: str,
    batch: str,
    cfg: Mapping[str, Any],
    out: str | os.PathLike[str],
    exp2_cfg: Mapping[str, Any] | None = None,
    realistic: Mapping[str, Any] | None = None,
    exact: bool = False,
) -> pd.DataFrame:
    """Run batch ``batch`` of ``experiment`` (its config section ``cfg``) and write ``out``;
    the steady-cruise window is ``cfg["steady_cruise"]`` unless ``exact`` (every mission flown
    in full).

    ``exp2_cfg`` (Experiment 3 only): points shared with Experiment 2 are not in its batches
    (:func:`sim.experiments.exp23.points.points_for`).
    """
    from sim.experiments.exp23.points import make_batches, points_for

    batches = make_batches(points_for(experiment, cfg, exp2_cfg), int(cfg["batch_size"]))
    if batch not in batches:
        raise ValueError(f"{experiment}: unknown batch {batch!r} (have {list(batches)[:3]}...)")
    t0 = time.perf_counter()
    window = None if exact else CruiseWindow.from_config(cfg.get("steady_cruise"))
    df = run_batch(batches[batch], cfg["mission"], float(cfg["capacity_factor"]), realistic, window)
    write_table(df, out, "exp23_points")
    logging.getLogger(__name__).info(
        "%s batch %s: %d points, %d feasible, %.1f s", experiment, batch, len(df),
        int(df["feasible"].sum()), time.perf_counter() - t0,
    )  # fmt: skip
    return df


def _v_max(spec: PlatformSpec, m: float, scenario, height_m: float, cap: float) -> float | None:
    """Maximum level airspeed of ``spec`` with ``m`` kg in the scenario's air (None: cannot
    hover with that payload)."""
    from sim.physics.quasi_steady import max_level_airspeed

    env = Environment(
        temperature_c=scenario.temperature_c, relative_humidity_pct=scenario.relative_humidity_pct
    )
    try:
        return max_level_airspeed(spec, m, env, height_m, cap)[0]
    except ValueError:
        return None


def _airspeed(v: float, scenario) -> float:
    return math.hypot(v - scenario.wind_along_ms, scenario.wind_cross_ms)


def beyond_points(
    cfg: Mapping[str, Any],
    parameter_set: str,
    realistic: Mapping[str, Any] | None,
    scenarios: Sequence[Any] | None = None,
    case_list: Sequence[tuple[str, float]] | None = None,
) -> list[Point]:
    """Closed-loop points above the speed grid, up to each case's limit.

    For every case (``case_list``, default the config's cases flying ``parameter_set``) and
    scenario (default: the calm baseline of ``cfg['environment']``): ground speeds from the
    grid's top + ``speeds_beyond.step_ms`` while the *airspeed* in the scenario's wind stays
    within ``fraction_of_max`` of the platform's maximum level airspeed (tilt/thrust limit of
    the trim, :func:`sim.physics.quasi_steady.max_level_airspeed`, at the mission height and
    the scenario's air) and the ground speed at most ``max_ms``. :func:`fly_beyond` then
    extends a curve whose lowest energy is still its fastest flown point.
    """
    from sim.experiments.exp23.points import cases_for_set, scenario_from_config, speed_grid

    b = cfg["speeds_beyond"]
    step, frac, cap = float(b["step_ms"]), float(b["fraction_of_max"]), float(b["max_ms"])
    top = max(speed_grid(cfg["speeds"]))
    height = float(cfg["mission"]["altitude_m"])
    if scenarios is None:
        scenarios = [scenario_from_config("baseline", cfg["environment"])]
    out = []
    for platform, m in case_list if case_list is not None else cases_for_set(cfg, parameter_set):
        for scn in scenarios:
            spec = spec_for(Point(platform, m, top, scn, 0, parameter_set), realistic)
            v_max = _v_max(spec, m, scn, height, 2.0 * cap)
            if v_max is None:  # cannot hover with this payload: nothing flies beyond the grid
                continue
            v = top + step
            while v <= cap + 1e-9 and _airspeed(v, scn) <= frac * v_max + 1e-9:
                out.append(Point(platform, m, round(v, 9), scn, 0, parameter_set))
                v += step
    return out


def fly_beyond(
    points: Sequence[Point],
    cfg: Mapping[str, Any],
    realistic: Mapping[str, Any] | None,
    grid_top_ms: float,
    window: CruiseWindow | None = None,
) -> pd.DataFrame:
    """Fly ``points`` (:func:`beyond_points`), then extend every curve (platform, payload,
    scenario, set) whose lowest finite energy is still at its fastest flown speed (the optimum
    not yet bracketed) by ``speeds_beyond.extend_step_ms`` while the airspeed stays within
    ``extend_fraction_of_max`` of the maximum level airspeed, until it is bracketed, a run
    fails, or the limit is reached. Rows in key order. Every round is one lockstep batch
    (:func:`run_batch`) with the steady-cruise ``window`` (``None``: every mission in full)."""
    b = cfg["speeds_beyond"]
    ext_step = float(b.get("extend_step_ms", b["step_ms"]))
    ext_frac = float(b.get("extend_fraction_of_max", b["fraction_of_max"]))
    cap = float(b["max_ms"])
    height = float(cfg["mission"]["altitude_m"])
    mission, factor = cfg["mission"], float(cfg["capacity_factor"])
    frames = [run_batch(points, mission, factor, realistic, window)] if points else []
    by_curve: dict[tuple, list[Point]] = {}
    for p in points:
        by_curve.setdefault((p.platform, p.payload_kg, p.scenario, p.parameter_set), []).append(p)
    vmax: dict[tuple, float | None] = {}
    while frames:
        done = pd.concat(frames, ignore_index=True)
        new = []
        for (platform, m, scn, ps), pts in by_curve.items():
            keys = {p.key for p in pts}
            rows = done[done["key"].isin(keys)].sort_values("speed_ms")
            fin = rows[np.isfinite(rows["energy_wh"].to_numpy(float))]
            if fin.empty or len(fin) < len(rows):  # a failed run ends the curve
                continue
            if fin["energy_wh"].to_numpy(float).argmin() != len(fin) - 1:
                continue  # bracketed within the beyond-grid speeds (or by the grid)
            top = float(rows["speed_ms"].max())
            if top <= grid_top_ms:
                continue
            key = (platform, m, scn, ps)
            if key not in vmax:
                spec = spec_for(Point(platform, m, top, scn, 0, ps), realistic)
                vmax[key] = _v_max(spec, m, scn, height, 2.0 * cap)
            v = round(top + ext_step, 9)
            if vmax[key] is None or v > cap + 1e-9 or _airspeed(v, scn) > ext_frac * vmax[key]:
                continue
            p = Point(platform, m, v, scn, 0, ps)
            new.append(p)
            pts.append(p)
        if not new:
            break
        frames.append(run_batch(new, mission, factor, realistic, window))
    if not frames:
        return pd.DataFrame(columns=ROW_COLUMNS)
    return pd.concat(frames, ignore_index=True).sort_values("key").reset_index(drop=True)
