"""Simulation points of Experiments 2 and 3, their keys, seeds and batches.

A *point* is one closed-loop 5 km mission: platform, payload, commanded cruise (ground) speed,
environmental scenario and Monte Carlo draw (0 = nominal, no turbulence). Its *key* is a
canonical string of exactly those inputs; the turbulence seed is a SHA-256 digest of the key,
so a point's numbers never depend on run order, on which other points are run, or on Python's
per-process ``hash()`` randomisation. Points are grouped into batches (one Snakemake job each)
by chunking the sorted, de-duplicated list; a batch id is ``b000``, ``b001``, ...

Wind scenarios are given in the mission frame: ``head`` blows against the flight direction,
``tail`` along it, ``cross`` from the left of the track to its right (perpendicular).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = [
    "PARAMETER_SETS",
    "WIND_DIRECTIONS",
    "Point",
    "Scenario",
    "baseline_scenario",
    "batch_ids",
    "case_sets",
    "cases",
    "cases_for_set",
    "exp2_points",
    "exp3_beyond_plan",
    "exp3_points",
    "exp3_section",
    "exp3_shared_batches",
    "make_batches",
    "named_scenarios",
    "parameter_sets",
    "points_for",
    "scan_scenarios",
    "scenario_from_config",
    "seed_from_key",
    "shares_missions",
    "speed_grid",
    "unnamed",
    "wind_enu",
    "wind_scan_scenarios",
]

WIND_DIRECTIONS = ("calm", "head", "tail", "cross")
#: ``paper``: the platform files (Choi 2026's parameters); ``realistic``: the M100-learned
#: efficiencies transferred to each platform (sim.experiments.exp23.transfer).
PARAMETER_SETS = ("paper", "realistic")
# Seeds are taken modulo 2**31 so they fit every consumer (numpy accepts larger ones too).
_SEED_MODULUS = 2**31


@dataclass(frozen=True, order=True)
class Scenario:
    """Ambient conditions of one scenario (mission frame wind, see module docstring).

    ``wind_along_ms`` is the signed component of the wind along the flight direction
    (+ = tailwind, - = headwind) and ``wind_cross_ms`` the component towards the right of the
    track; ``turbulence_sigma_ms`` is the Dryden horizontal intensity (0 = steady air).
    """

    name: str
    temperature_c: float = 25.0
    relative_humidity_pct: float = 50.0
    wind_along_ms: float = 0.0
    wind_cross_ms: float = 0.0
    turbulence_sigma_ms: float = 0.0

    def physics_key(self) -> str:
        """Canonical text of the physical inputs (the name is not part of it)."""
        return (
            f"T={self.temperature_c:g}|RH={self.relative_humidity_pct:g}|"
            f"wa={self.wind_along_ms:g}|wc={self.wind_cross_ms:g}|"
            f"sig={self.turbulence_sigma_ms:g}"
        )


def scenario_from_config(name: str, spec: Mapping[str, Any]) -> Scenario:
    """Build a :class:`Scenario` from a config entry ``{temperature_c, relative_humidity_pct,
    wind_ms, wind_direction}`` (``wind_direction`` in ``WIND_DIRECTIONS``)."""
    direction = spec.get("wind_direction", "calm")
    if direction not in WIND_DIRECTIONS:
        raise ValueError(
            f"scenario {name!r}: wind_direction {direction!r} not one of {WIND_DIRECTIONS}"
        )
    w = float(spec.get("wind_ms", 0.0))
    if w < 0:
        raise ValueError(f"scenario {name!r}: wind_ms must be >= 0, got {w}")
    if direction == "calm" and w != 0.0:
        raise ValueError(f"scenario {name!r}: wind_ms={w} with wind_direction 'calm'")
    along = {"calm": 0.0, "head": -w, "tail": w, "cross": 0.0}[direction]
    cross = w if direction == "cross" else 0.0
    return Scenario(
        name=name,
        temperature_c=float(spec.get("temperature_c", 25.0)),
        relative_humidity_pct=float(spec.get("relative_humidity_pct", 50.0)),
        wind_along_ms=along,
        wind_cross_ms=cross,
    )


def wind_enu(scenario: Scenario, heading_deg: float) -> tuple[float, float, float]:
    """Air velocity (ENU, m/s) of a scenario for a track of compass heading ``heading_deg``.

    Flight direction (ENU) is ``(sin h, cos h)``; the right of the track is ``(cos h, -sin h)``.
    """
    h = math.radians(heading_deg)
    fx, fy = math.sin(h), math.cos(h)
    rx, ry = math.cos(h), -math.sin(h)
    wa, wc = scenario.wind_along_ms, scenario.wind_cross_ms
    # Adding 0.0 turns a negative zero into +0.0 (keeps keys and CSVs tidy).
    return (wa * fx + wc * rx + 0.0, wa * fy + wc * ry + 0.0, 0.0)


def wind_scan_scenarios(scan: Mapping[str, Any], base: Mapping[str, Any]) -> list[Scenario]:
    """Head/tail wind scan: along-track wind from ``min_ms`` to ``max_ms`` in ``step_ms``
    (+ = tailwind), at the baseline temperature and humidity."""
    lo, hi, step = float(scan["min_ms"]), float(scan["max_ms"]), float(scan["step_ms"])
    if step <= 0 or hi < lo:
        raise ValueError(f"wind_scan: need step_ms > 0 and max_ms >= min_ms, got {dict(scan)}")
    n = round((hi - lo) / step)
    if not math.isclose(lo + n * step, hi, abs_tol=1e-9):
        raise ValueError(f"wind_scan: (max_ms - min_ms) must be a multiple of step_ms: {scan}")
    out = []
    for i in range(n + 1):
        w = round(lo + i * step, 9) + 0.0
        out.append(
            Scenario(
                name=f"wind_{w:+g}",
                temperature_c=float(base.get("temperature_c", 25.0)),
                relative_humidity_pct=float(base.get("relative_humidity_pct", 50.0)),
                wind_along_ms=w,
            )
        )
    return out


@dataclass(frozen=True, order=True)
class Point:
    """One closed-loop mission (see module docstring). ``draw`` 0 is the nominal run;
    ``parameter_set`` names the platform's parameter set (:data:`PARAMETER_SETS`)."""

    platform: str
    payload_kg: float
    speed_ms: float
    scenario: Scenario
    draw: int = 0
    parameter_set: str = "paper"

    @property
    def key(self) -> str:
        """Canonical key: every input that changes the result, nothing else."""
        return (
            f"{self.platform}|set={self.parameter_set}|m={self.payload_kg:g}|"
            f"v={self.speed_ms:g}|{self.scenario.physics_key()}|draw={self.draw}"
        )

    @property
    def seed(self) -> int:
        """Turbulence seed derived from :attr:`key`."""
        return seed_from_key(self.key)


def seed_from_key(key: str) -> int:
    """Stable seed in ``[0, 2**31)`` from the first 8 bytes of SHA-256(key)."""
    digest = hashlib.sha256(key.encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "big") % _SEED_MODULUS


def speed_grid(spec: Mapping[str, Any] | Sequence[float]) -> list[float]:
    """Speeds from a range ``{min_ms, max_ms, step_ms}`` (inclusive) or an explicit list.

    (A list, not a mapping, so that an overlay config replaces the range instead of being
    merged into it.)
    """
    if isinstance(spec, Sequence) and not isinstance(spec, str):
        speeds = [float(v) for v in spec]
    else:
        lo, hi, step = float(spec["min_ms"]), float(spec["max_ms"]), float(spec["step_ms"])
        if step <= 0 or hi < lo or lo <= 0:
            raise ValueError(f"speed grid needs 0 < min_ms <= max_ms and step_ms > 0: {spec}")
        n = round((hi - lo) / step)
        speeds = [round(lo + i * step, 9) for i in range(n + 1)]
    if any(v <= 0 for v in speeds) or len(set(speeds)) != len(speeds):
        raise ValueError(f"speeds must be positive and distinct: {speeds}")
    return sorted(speeds)


def parameter_sets(cfg: Mapping[str, Any]) -> list[str]:
    """The parameter sets a config section flies (default ``["paper"]``); unknown ones raise."""
    sets = [str(x) for x in cfg.get("parameter_sets", ["paper"])]
    bad = [x for x in sets if x not in PARAMETER_SETS]
    if bad or not sets or len(set(sets)) != len(sets):
        raise ValueError(f"parameter_sets must be distinct values of {PARAMETER_SETS}, got {sets}")
    return sets


def cases(cfg: Mapping[str, Any]) -> list[tuple[str, float]]:
    """(platform, payload) pairs of ``cfg['cases']`` in config order; duplicates raise."""
    out = []
    for case in cfg["cases"]:
        for m in case["payloads_kg"]:
            out.append((str(case["platform"]), float(m)))
    if len(set(out)) != len(out):
        raise ValueError(f"duplicate (platform, payload) in cases: {out}")
    return out


def case_sets(case: Mapping[str, Any], cfg: Mapping[str, Any]) -> list[str]:
    """The parameter sets one case flies: its own ``parameter_sets`` (a subset of the
    section's) or the section's (:func:`parameter_sets`)."""
    sets = parameter_sets(cfg)
    own = case.get("parameter_sets")
    if own is None:
        return sets
    bad = [s for s in own if s not in sets]
    if bad or not own:
        raise ValueError(
            f"case {case.get('platform')!r}: parameter_sets {list(own)} must be a non-empty "
            f"subset of the section's {sets}"
        )
    return [s for s in sets if s in own]


def cases_for_set(cfg: Mapping[str, Any], parameter_set: str) -> list[tuple[str, float]]:
    """:func:`cases` of the cases that fly ``parameter_set`` (:func:`case_sets`)."""
    return [
        (str(case["platform"]), float(m))
        for case in cfg["cases"]
        if parameter_set in case_sets(case, cfg)
        for m in case["payloads_kg"]
    ]


def exp2_points(cfg: Mapping[str, Any]) -> list[Point]:
    """All closed-loop points of Experiment 2 (``config['exp2']``): the nominal curves and the
    turbulence Monte Carlo draws (draw >= 1, on ``turbulence.speeds``)."""
    base = scenario_from_config("baseline", cfg["environment"])
    turb = cfg["turbulence"]
    turb_scn = Scenario(
        name="turbulence",
        temperature_c=base.temperature_c,
        relative_humidity_pct=base.relative_humidity_pct,
        turbulence_sigma_ms=float(turb["sigma_ms"]),
    )
    speeds = speed_grid(cfg["speeds"])
    turb_speeds = speed_grid(turb["speeds"]) if int(turb["draws"]) > 0 else []
    pts = set()
    for ps in parameter_sets(cfg):
        for platform, m in cases_for_set(cfg, ps):
            for v in speeds:
                pts.add(Point(platform, m, v, base, 0, ps))
            for d in range(1, int(turb["draws"]) + 1):
                for v in turb_speeds:
                    pts.add(Point(platform, m, v, turb_scn, d, ps))
    return sorted(pts, key=lambda p: p.key)


def named_scenarios(cfg: Mapping[str, Any]) -> list[Scenario]:
    """The named scenarios of ``cfg['scenarios']`` (a list of mappings with ``name``)."""
    out = [scenario_from_config(s["name"], s) for s in cfg["scenarios"]]
    names = [s.name for s in out]
    if len(set(names)) != len(names):
        raise ValueError(f"duplicate scenario names: {names}")
    if cfg["baseline"] not in names:
        raise ValueError(f"baseline scenario {cfg['baseline']!r} not among {names}")
    return out


def baseline_scenario(cfg: Mapping[str, Any]) -> Scenario:
    """The baseline scenario of an Experiment 3 config."""
    return next(s for s in named_scenarios(cfg) if s.name == cfg["baseline"])


def scan_scenarios(cfg: Mapping[str, Any]) -> list[Scenario]:
    """Wind-scan scenarios of an Experiment 3 config (baseline temperature and humidity)."""
    b = baseline_scenario(cfg)
    return wind_scan_scenarios(
        cfg["wind_scan"],
        {"temperature_c": b.temperature_c, "relative_humidity_pct": b.relative_humidity_pct},
    )


def exp3_points(cfg: Mapping[str, Any]) -> list[Point]:
    """All closed-loop points of Experiment 3. Scenarios with identical physics (e.g. the
    5 m/s headwind and the wind scan's -5 m/s) share their points (keys ignore names)."""
    speeds = speed_grid(cfg["speeds"])
    scan_speeds = speed_grid(cfg["wind_scan"]["speeds"])
    named = named_scenarios(cfg)
    scan = scan_scenarios(cfg)
    by_key: dict[str, Point] = {}
    for ps in parameter_sets(cfg):
        for platform, m in cases_for_set(cfg, ps):
            for scn, grid in [(s, speeds) for s in named] + [(s, scan_speeds) for s in scan]:
                for v in grid:
                    p = Point(platform, m, v, unnamed(scn), 0, ps)
                    by_key.setdefault(p.key, p)
    return [by_key[k] for k in sorted(by_key)]


def unnamed(s: Scenario) -> Scenario:
    """The scenario with its name blanked, so that physically identical ones compare equal."""
    return Scenario(
        "",
        s.temperature_c,
        s.relative_humidity_pct,
        s.wind_along_ms,
        s.wind_cross_ms,
        s.turbulence_sigma_ms,
    )


def shares_missions(cfg3: Mapping[str, Any], cfg2: Mapping[str, Any] | None) -> bool:
    """True when Experiment 3 points can be taken from Experiment 2 batches: same mission
    (distance, altitude, heading) and the same pack scaling, so equal keys mean equal runs."""
    if cfg2 is None:
        return False
    same_mission = {k: float(v) for k, v in cfg3["mission"].items()} == {
        k: float(v) for k, v in cfg2["mission"].items()
    }
    return same_mission and float(cfg3["capacity_factor"]) == float(cfg2["capacity_factor"])


def exp3_shared_batches(
    cfg3: Mapping[str, Any], cfg2: Mapping[str, Any] | None
) -> dict[str, list[Point]]:
    """Experiment 2 batches holding Experiment 3 points (exp3 baselines = exp2 nominal curves),
    as ``{exp2 batch id: [points]}``; empty when the missions differ (:func:`shares_missions`)."""
    if not shares_missions(cfg3, cfg2):
        return {}
    want = {p.key for p in exp3_points(cfg3)}
    out: dict[str, list[Point]] = {}
    for bid, pts in make_batches(exp2_points(cfg2), int(cfg2["batch_size"])).items():
        hit = [p for p in pts if p.key in want]
        if hit:
            out[bid] = hit
    return out


def points_for(
    experiment: str, cfg: Mapping[str, Any], exp2_cfg: Mapping[str, Any] | None = None
) -> list[Point]:
    """Points that ``experiment`` ("exp2" or "exp3") flies itself, given its config section.

    For "exp3" with ``exp2_cfg``, points that Experiment 2 flies too (same key, same mission,
    :func:`exp3_shared_batches`) are left out: they are read from the Experiment 2 batches.
    """
    if experiment == "exp2":
        return exp2_points(cfg)
    if experiment == "exp3":
        pts = exp3_points(cfg)
        shared = {p.key for ps in exp3_shared_batches(cfg, exp2_cfg).values() for p in ps}
        return [p for p in pts if p.key not in shared]
    raise ValueError(f"unknown experiment {experiment!r} (expected 'exp2' or 'exp3')")


def make_batches(points: Sequence[Point], batch_size: int) -> dict[str, list[Point]]:
    """Cut the points of each parameter set into batches of ``batch_size`` (ids
    ``<set>_b000``, ...; the last of a set may be smaller; a batch never mixes sets).

    A batch is flown as one lockstep batch (:func:`sim.flight.runner.simulate_batch`), whose
    cost is set by its longest mission times the vehicles still flying: so the points are
    ordered by platform and then by speed (mission time ~ 1/speed), and the batches are
    consecutive runs of that order, each one platform and similar mission times as far as
    possible. The assignment depends only on the set of points and ``batch_size``.
    """
    if batch_size < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size}")
    batches: dict[str, list[Point]] = {}
    for ps in PARAMETER_SETS:
        uniq = sorted(
            {p for p in points if p.parameter_set == ps},
            key=lambda p: (p.platform, p.speed_ms, p.key),
        )
        for i in range(math.ceil(len(uniq) / batch_size)):
            batches[f"{ps}_b{i:03d}"] = uniq[i * batch_size : (i + 1) * batch_size]
    return batches


def batch_ids(
    experiment: str, cfg: Mapping[str, Any], exp2_cfg: Mapping[str, Any] | None = None
) -> list[str]:
    """Batch ids of an experiment (for the Snakefile's expand); see :func:`points_for`."""
    return list(make_batches(points_for(experiment, cfg, exp2_cfg), int(cfg["batch_size"])))


#: Config keys that only the aggregation, the uncertainty analysis or the figures read: a batch
#: job does not depend on them, so they are kept out of its Snakemake params (changing, say, the
#: number of parameter Monte Carlo draws must not rerun the closed-loop missions).
AGGREGATE_ONLY_KEYS: frozenset[str] = frozenset(
    {
        "parameter_mc",
        "calibration_band",
        "extended",
        "figures",
        "transfer",
        "model_form",
        "speeds_beyond",
    }
)
#: Keys of Experiment 3 that are Experiment 2's (one home: config ``exp2``).
SHARED_WITH_EXP2: tuple[str, ...] = (
    "mission",
    "capacity_factor",
    "parameter_sets",
    "speeds_beyond",
    "steady_cruise",
)


def batch_config(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The part of an experiment's config section that its batch jobs depend on."""
    return {k: v for k, v in cfg.items() if k not in AGGREGATE_ONLY_KEYS}


def exp3_section(config: Mapping[str, Any]) -> dict[str, Any]:
    """Experiment 3's config section completed with the keys it shares with Experiment 2
    (:data:`SHARED_WITH_EXP2`: the mission, the pack scaling, the beyond-grid speeds and the
    steady-cruise window, so the calm baselines are Experiment 2's missions)."""
    shared = {k: config["exp2"][k] for k in SHARED_WITH_EXP2 if k in config["exp2"]}
    return {**config["exp3"], **shared}


def exp3_beyond_plan(
    cfg3: Mapping[str, Any], cfg2: Mapping[str, Any] | None, parameter_set: str
) -> list[tuple[list[tuple[str, float]], list[Scenario]]]:
    """What rule ``exp3_beyond`` flies above the grid for one parameter set, as
    ``[(cases, scenarios)]``: every case in every named scenario but the calm baseline, and the
    baseline too for the cases whose calm curve above the grid is not Experiment 2's (another
    mission, or a case Experiment 2 does not fly in this set)."""
    named = [unnamed(s) for s in named_scenarios(cfg3)]
    base = unnamed(baseline_scenario(cfg3))
    winds = [s for s in named if s != base]
    mine = cases_for_set(cfg3, parameter_set)
    theirs = set(cases_for_set(cfg2, parameter_set)) if shares_missions(cfg3, cfg2) else set()
    own_base = [c for c in mine if c not in theirs]
    plan = [(mine, winds)]
    if own_base:
        plan.append((own_base, [base]))
    return plan
