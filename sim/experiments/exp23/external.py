"""External held-out check: the Iris parameter sets against published power-vs-speed data.

The M100 calibration of Experiment 1 reaches about 11 m/s airspeed and an advance ratio
mu ~ 0.14 (``results/exp1/envelope.csv``). The optima of Experiments 2-3 lie at 14-31 m/s.
Published measurements of a 3DR IRIS, the vehicle type of the Iris platform, reach 15 m/s
(Di Franco & Buttazzo 2016). A battery-current sweep of an unconfirmed small quadrotor reaches
16 m/s (Chang et al. 2016). Their provenance is in ``workflow/resources/external/``. This module
compares the Iris parameter sets with them **without fitting anything to them**.

What is compared
----------------
- **The shape.** For a source, the ratio is r(V) = q(V) / q(V_ref), where q is the source's
  quantity (power or battery current) and V_ref its lowest speed (hover, or within 0.3 m/s of
  it). The model's ratio is taken at the same speeds and divided by its own value at V_ref.
  The model's power is the level-flight trim of the same physics as the closed loop, the
  planner and Experiment 2 (:func:`sim.physics.quasi_steady.trim_power`: electrical power at
  the battery terminals). Its current is that power drawn from the model's own battery (EMF at
  one state of charge behind R0 + R1, the steady-state resistance;
  :func:`sim.physics.battery.solve_current`).
- **The mass** is unknown for every source. It is a declared nuisance: every comparison is made
  at a bracket of masses, at the platform file's own mass, and at the one mass at which the
  model's hover power equals the hover power of a named source (``hover_match``). That hover
  power is the only thing matched. The speed dependence is left untouched. The drag area stays
  the parameter set's own: the airframe is the same Iris, and the extra mass is battery or
  payload.
- **The speed.** Whether it is airspeed or ground speed is unknown, and so is the wind (outdoor
  legs). The model flies in calm air, so that its speed is the airspeed. Hence the label
  :data:`EVIDENCE_LABEL`. The wind is a declared nuisance too: the summary also gives the
  model's ratio as the data would show it if their speeds were ground speeds on out-and-back
  legs in a steady along-track wind (``wind_ms``).

Metrics
-------
Per source, parameter set and mass (:func:`summary_rows`):

- RMS, maximum and mean signed difference of the ratios above the M100 calibration's top
  cruise airspeed (``above_ms``, ~11 m/s), and the speed at which the model reaches the
  calibration's largest advance ratio.
  A positive mean difference means the model's high-speed rise is too steep.
- The speed and depth of the power bucket: the minimum of r.
- The speed of least energy (charge, for a current) per metre in steady cruise, min q(V)/V,
  and the range of speeds within ``within_pct`` of that minimum.
- The model's advance ratio at the top data speed, against the calibration's maximum.

:func:`term_rows` splits the model's shaft power at a speed into its terms: induced power, with
the part due to the advance-ratio slope of kappa; blade profile power; body-drag work D V; and
the work of the rotors' in-plane force, split into the profile H-force and the rotor drag. It
also gives the sensitivity of the ratio to each parameter that shapes the high-speed rise,
dr / d ln p, and the far end of the calibration's rotor-drag/body-drag ridge
(:func:`ridge_member`: all drag in the body, the power at the envelope's edge kept). These are
diagnostics of which term a mismatch points at. They are not fits.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml
from scipy.optimize import brentq, minimize_scalar

from sim.analysis.envelope import Envelope, classify, operating_points
from sim.experiments.exp23.mc import perturb
from sim.physics.aero import inplane_force_coefficient
from sim.physics.atmosphere import Environment
from sim.physics.battery import ocv_per_cell, solve_current
from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.physics.quasi_steady import TrimPoint, max_level_airspeed, trim_power
from sim.tables import read_table
from sim.vehicle.spec import PlatformSpec, load_platform

__all__ = [
    "EVIDENCE_LABEL",
    "RIDGE",
    "SENSITIVITY_PARAMETERS",
    "Case",
    "ExternalSource",
    "LevelTrims",
    "ModelSet",
    "check_rows",
    "curve_rows",
    "environment",
    "hover_matched_mass",
    "hover_power",
    "load_sources",
    "make_cases",
    "model_quantity",
    "model_sets",
    "per_metre_optimum",
    "ridge_member",
    "summary_rows",
    "term_rows",
    "with_mass",
]

#: The evidence class of every number this module produces.
EVIDENCE_LABEL = "external held-out, shape only, speed type and wind unknown"
#: Parameters that shape the high-speed rise, for :func:`term_rows` (dotted spec fields).
SENSITIVITY_PARAMETERS: tuple[str, ...] = (
    "drag_coefficient",
    "rotor.rotor_drag_coefficient",
    "rotor.induced_mu_slope",
    "rotor.blade_cd0",
    "rotor.induced_power_factor",
)
#: ``member`` of the rows of :func:`ridge_member` in :func:`term_rows`.
RIDGE = "ridge end: rotor drag as body drag"
_QUANTITIES = {"power": "W", "current": "A"}
_KINDS = ("points", "polynomial")
_SOURCE_FIELDS = (
    "kind", "quantity", "unit", "citation", "vehicle", "test", "speed_type", "repository",
    "commit", "path", "licence", "copyright", "how_obtained", "uncertainty",
)  # fmt: skip
_COMMIT = re.compile(r"^[0-9a-f]{40}$")
_REL_STEP = 0.05  # relative step of the central differences of term_rows
_MIN_POINTS = 3


# ----- the external data ----------------------------------------------------------------------


@dataclass(frozen=True)
class ExternalSource:
    """One external source: its quantity at its speeds, and its provenance (``meta``).

    A ``polynomial`` source (an authors' fit) is sampled on its domain at the configured step.
    Its ``coefficients`` are in numpy/MATLAB order (highest power first).
    """

    key: str
    kind: str
    quantity: str
    unit: str
    speeds_ms: np.ndarray
    values: np.ndarray
    meta: Mapping[str, Any]
    coefficients: tuple[float, ...] = ()

    @property
    def reference_speed_ms(self) -> float:
        """V_ref: the lowest speed of the source (the ratios' denominator)."""
        return float(self.speeds_ms[0])

    @property
    def ratios(self) -> np.ndarray:
        """q(V) / q(V_ref) at the source's speeds."""
        return self.values / self.values[0]

    def value(self, speed_ms: float) -> float:
        """The polynomial at ``speed_ms`` (only for ``polynomial`` sources, inside the domain)."""
        if self.kind != "polynomial":
            raise ValueError(f"{self.key}: only a polynomial source has values between points")
        lo, hi = self.meta["domain_ms"]
        if not lo <= speed_ms <= hi:
            raise ValueError(f"{self.key}: {speed_ms:g} m/s is outside the domain [{lo}, {hi}]")
        return float(np.polyval(self.coefficients, speed_ms))

    def label(self) -> str:
        """A short label for figures and tables."""
        return str(self.meta.get("label", self.key))


def _source_meta(key: str, entry: Any, where: str) -> dict[str, Any]:
    if not isinstance(entry, Mapping):
        raise ValueError(f"{where}: source {key!r} must be a mapping")
    missing = [f for f in _SOURCE_FIELDS if not str(entry.get(f, "") or "").strip()]
    if missing:
        raise ValueError(f"{where}: source {key!r} lacks provenance field(s) {missing}")
    if entry["kind"] not in _KINDS:
        raise ValueError(f"{where}: source {key!r} kind must be one of {_KINDS}")
    if _QUANTITIES.get(entry["quantity"]) != entry["unit"]:
        raise ValueError(
            f"{where}: source {key!r} quantity/unit must be one of {_QUANTITIES}, got "
            f"{entry['quantity']!r} in {entry['unit']!r}"
        )
    if not _COMMIT.match(str(entry["commit"])):
        raise ValueError(f"{where}: source {key!r} commit must be 40 hex digits")
    return dict(entry)


def _polynomial(key: str, meta: Mapping[str, Any], step_ms: float, where: str) -> ExternalSource:
    try:
        coef = tuple(float(c) for c in meta["coefficients"])
        lo, hi = (float(x) for x in meta["domain_ms"])
    except (KeyError, TypeError, ValueError) as exc:
        raise ValueError(
            f"{where}: polynomial source {key!r} needs numeric 'coefficients' and 'domain_ms'"
        ) from exc
    if len(coef) < 2 or not all(math.isfinite(c) for c in coef) or not 0 <= lo < hi:
        raise ValueError(f"{where}: polynomial source {key!r}: bad coefficients or domain")
    if not (math.isfinite(step_ms) and 0 < step_ms <= hi - lo):
        raise ValueError(f"fit_step_ms must be in (0, {hi - lo:g}], got {step_ms!r}")
    n = math.floor((hi - lo) / step_ms + 1e-9)
    v = np.unique(np.append(np.round(lo + step_ms * np.arange(n + 1), 12), hi))
    q = np.polyval(coef, v)
    if not np.all(q > 0):
        raise ValueError(f"{where}: polynomial source {key!r} is not positive on its domain")
    meta = {**meta, "domain_ms": (lo, hi)}
    return ExternalSource(key, "polynomial", meta["quantity"], meta["unit"], v, q, meta, coef)


def load_sources(
    points_csv: str | Path, sources_yaml: str | Path, fit_step_ms: float
) -> list[ExternalSource]:
    """The external sources: ``sources.yaml`` (provenance, polynomials) and the points of
    ``power_vs_speed.csv`` (table ``external_power_vs_speed``), checked against each other.

    Raises:
        ValueError: a source without full provenance, a row naming an unknown source or
            another artefact than its source's, a quantity or unit that disagrees, speeds not
            strictly increasing, or a points source with fewer than 3 rows (the message names
            the file, and the CSV line where there is one).
    """
    where = str(sources_yaml)
    with open(sources_yaml, encoding="utf-8") as fh:
        doc = yaml.safe_load(fh) or {}
    entries = doc.get("sources")
    if not isinstance(entries, Mapping) or not entries:
        raise ValueError(f"{where}: a non-empty 'sources' mapping is required")
    metas = {str(k): _source_meta(str(k), v, where) for k, v in entries.items()}
    pts = read_table(points_csv, "external_power_vs_speed")
    unknown = sorted(set(pts["source"]) - set(metas))
    if unknown:
        raise ValueError(f"{points_csv}: rows name source(s) {unknown} not in {where}")
    for i, r in enumerate(pts.itertuples(index=False), start=2):
        m = metas[r.source]
        if m["kind"] != "points":
            raise ValueError(f"{points_csv} line {i}: source {r.source!r} is a {m['kind']}")
        if (r.quantity, r.unit) != (m["quantity"], m["unit"]):
            raise ValueError(
                f"{points_csv} line {i}: {r.quantity} in {r.unit}, but {r.source!r} is "
                f"{m['quantity']} in {m['unit']}"
            )
        art = f"{m['repository']}@{m['commit'][:12]}:{m['path']}"
        if r.artefact != art:
            raise ValueError(f"{points_csv} line {i}: artefact {r.artefact!r} is not {art!r}")
    out = []
    for key, m in metas.items():
        if m["kind"] == "polynomial":
            out.append(_polynomial(key, m, fit_step_ms, where))
            continue
        rows = pts[pts["source"] == key]
        v = rows["speed_ms"].to_numpy(float)
        if len(rows) < _MIN_POINTS or np.any(np.diff(v) <= 0):
            raise ValueError(
                f"{points_csv}: source {key!r} needs >= {_MIN_POINTS} rows at strictly "
                "increasing speeds"
            )
        q = rows["value"].to_numpy(float)
        out.append(ExternalSource(key, "points", m["quantity"], m["unit"], v, q, m))
    return out


# ----- the model ------------------------------------------------------------------------------


@dataclass(frozen=True)
class ModelSet:
    """One parameter set of the Iris: ``parameter_set`` (paper/realistic), its physics
    ``variant`` ("" for the paper set), whether it is the primary realistic set, and its spec."""

    parameter_set: str
    variant: str
    primary: bool
    spec: PlatformSpec

    @property
    def name(self) -> str:
        """``paper`` or ``realistic[<variant>]``."""
        return self.parameter_set if not self.variant else f"{self.parameter_set}[{self.variant}]"


def model_sets(
    platform: str, parameter_sets: Sequence[str], primary: str, variants: Sequence[str]
) -> list[ModelSet]:
    """The compared parameter sets of ``platform``: the paper set (the platform file) and,
    when ``realistic`` is flown, every model-form member ``<platform>_realistic_<variant>``
    (on the platform search path), the ``primary`` variant marked."""
    out = []
    if "paper" in parameter_sets:
        out.append(ModelSet("paper", "", False, load_platform(platform)))
    if "realistic" in parameter_sets:
        if primary not in variants:
            raise ValueError(f"primary variant {primary!r} is not among {list(variants)}")
        for v in variants:
            spec = load_platform(f"{platform}_realistic_{v}")
            out.append(ModelSet("realistic", v, v == primary, spec))
    if not out:
        raise ValueError(f"no parameter set to compare among {list(parameter_sets)}")
    return out


def hover_power(sources: Sequence[ExternalSource], key: str) -> float:
    """The hover power (W) of source ``key``: its power at its reference speed."""
    for s in sources:
        if s.key == key:
            if s.quantity != "power":
                raise ValueError(f"hover_match source {key!r} gives {s.quantity}, not power")
            return float(s.values[0])
    raise ValueError(f"hover_match source {key!r} is not among {[s.key for s in sources]}")


def with_mass(spec: PlatformSpec, mass_kg: float) -> PlatformSpec:
    """``spec`` at take-off mass ``mass_kg`` (everything else unchanged)."""
    if not (math.isfinite(mass_kg) and mass_kg > 0):
        raise ValueError(f"mass_kg must be a positive number, got {mass_kg!r}")
    return dataclasses.replace(spec, mass_kg=float(mass_kg))


def environment(env_cfg: Mapping[str, Any]) -> tuple[Environment, float]:
    """(environment, height above the site) of the comparison from the config section's
    ``environment`` (``temperature_c``, ``relative_humidity_pct``, ``altitude_m``)."""
    env = Environment(
        temperature_c=float(env_cfg["temperature_c"]),
        relative_humidity_pct=float(env_cfg["relative_humidity_pct"]),
    )
    return env, float(env_cfg["altitude_m"])


def _current(spec: PlatformSpec, power_w: float, soc: float) -> float:
    b = spec.battery
    emf = b.cells_series * ocv_per_cell(soc, b)
    i = solve_current(power_w, emf, b.r0_ohm + b.r1_ohm)
    return math.nan if i is None else i


class LevelTrims:
    """Level trims of one spec in one atmosphere, cached per speed (every metric of a case
    reads the same trims)."""

    def __init__(self, spec: PlatformSpec, env: Environment, height_m: float) -> None:
        self.spec, self.env, self.height_m = spec, env, height_m
        self.rho = env.density(height_m)
        self._cache: dict[float, TrimPoint] = {}

    def point(self, speed_ms: float) -> TrimPoint:
        """The trim at ``speed_ms`` (no payload, nose first, calm air)."""
        v = float(speed_ms)
        if v not in self._cache:
            self._cache[v] = trim_power(self.spec, 0.0, v, env=self.env, height_m=self.height_m)
        return self._cache[v]

    def quantity(self, quantity: str, speed_ms: float, soc: float) -> float:
        """Electrical ``power`` (W, battery terminals) or battery ``current`` (A)."""
        p = self.point(speed_ms).electrical_power_w
        if quantity == "power":
            return p
        if quantity == "current":
            return _current(self.spec, p, soc)
        raise ValueError(f"quantity must be 'power' or 'current', got {quantity!r}")

    def feasible(self, speed_ms: float) -> bool:
        """Within the tilt and per-rotor thrust limits."""
        t = self.point(speed_ms)
        return bool(
            t.tilt_rad <= math.radians(self.spec.max_tilt_deg)
            and t.thrust_per_rotor_n <= self.spec.max_thrust_per_rotor_n
        )


def model_quantity(
    spec: PlatformSpec,
    quantity: str,
    speed_ms: float,
    env: Environment,
    height_m: float = 0.0,
    soc: float = 0.5,
) -> float:
    """The model's ``power`` (W, battery terminals) or battery ``current`` (A) in level trim
    at ``speed_ms`` (:func:`sim.physics.quasi_steady.trim_power`, no payload)."""
    return LevelTrims(spec, env, height_m).quantity(quantity, speed_ms, soc)


def hover_matched_mass(
    spec: PlatformSpec, hover_w: float, env: Environment, height_m: float = 0.0
) -> float:
    """The take-off mass at which the model's hover electrical power is ``hover_w``.

    Raises:
        ValueError: ``hover_w`` is not reached between 0.3x the file's mass and the mass the
            rotors can hover at full thrust.
    """
    m_max = spec.max_thrust_per_rotor_n * spec.n_rotors / STANDARD_GRAVITY_MS2

    def gap(m: float) -> float:
        p = trim_power(with_mass(spec, m), 0.0, 0.0, env=env, height_m=height_m)
        return p.electrical_power_w - hover_w

    lo = 0.3 * spec.mass_kg
    if not gap(lo) < 0 < gap(m_max):
        raise ValueError(
            f"{spec.name}: hover power {hover_w:g} W is not reached between {lo:.3g} and "
            f"{m_max:.3g} kg"
        )
    return float(brentq(gap, lo, m_max, xtol=1e-6))


def _min_on(fn, lo: float, hi: float, step: float) -> tuple[float, float, bool]:
    """(x, fn(x), interior) of the minimum of ``fn`` on [lo, hi]: grid, then bounded Brent."""
    grid = np.unique(np.append(np.arange(lo, hi, step), hi))
    y = np.array([fn(float(x)) for x in grid])
    k = int(np.nanargmin(y))
    if k in (0, len(grid) - 1):
        return float(grid[k]), float(y[k]), False
    res = minimize_scalar(
        fn, bounds=(float(grid[k - 1]), float(grid[k + 1])), method="bounded",
        options={"xatol": 1e-4},
    )  # fmt: skip
    return float(res.x), float(res.fun), True


def _within(grid: np.ndarray, y: np.ndarray, y_min: float, pct: float) -> tuple[float, float]:
    ok = np.isfinite(y) & (y <= y_min * (1.0 + pct / 100.0))
    return (float(grid[ok].min()), float(grid[ok].max())) if ok.any() else (math.nan, math.nan)


def per_metre_optimum(
    fn, lo: float, hi: float, step: float, within_pct: float
) -> dict[str, float | bool]:
    """Least ``fn(V) / V`` (a quantity per metre of steady cruise) on [lo, hi]: the speed, the
    minimum, whether it is interior, and the speeds within ``within_pct`` of it."""
    v, y, interior = _min_on(lambda s: fn(s) / s, lo, hi, step)
    grid = np.unique(np.append(np.arange(lo, hi, step / 2.0), hi))
    per_m = np.array([fn(float(s)) / s for s in grid])
    a, b = _within(grid, per_m, y, within_pct)
    return {"v_opt_ms": v, "per_metre": y, "interior": interior, "within_lo_ms": a,
            "within_hi_ms": b}  # fmt: skip


def _source_per_metre(src: ExternalSource, lo: float, step: float, pct: float) -> dict[str, Any]:
    if src.kind == "polynomial":
        hi = float(src.meta["domain_ms"][1])
        return per_metre_optimum(src.value, lo, hi, step, pct)
    ok = src.speeds_ms >= lo
    v, q = src.speeds_ms[ok], src.values[ok]
    per_m = q / v
    k = int(np.argmin(per_m))
    a, b = _within(v, per_m, float(per_m[k]), pct)
    return {"v_opt_ms": float(v[k]), "per_metre": float(per_m[k]),
            "interior": 0 < k < len(v) - 1, "within_lo_ms": a, "within_hi_ms": b}  # fmt: skip


def _source_bucket(src: ExternalSource, step: float) -> tuple[float, float]:
    if src.kind == "polynomial":
        lo, hi = src.meta["domain_ms"]
        v, q, _ = _min_on(src.value, float(lo), float(hi), step)
        return v, q / src.values[0]
    k = int(np.argmin(src.values))
    return float(src.speeds_ms[k]), float(src.ratios[k])


# ----- the comparison -------------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    """One (parameter set, mass) of the comparison and its level trims."""

    model: ModelSet
    mass_kg: float
    mass_basis: str
    trim: LevelTrims

    @property
    def spec(self) -> PlatformSpec:
        """The set's spec at this mass."""
        return self.trim.spec

    def key(self) -> dict[str, Any]:
        """The identifying columns of a result row."""
        return {"parameter_set": self.model.parameter_set, "variant": self.model.variant,
                "primary": self.model.primary, "mass_kg": self.mass_kg,
                "mass_basis": self.mass_basis}  # fmt: skip


def make_cases(
    sets: Sequence[ModelSet],
    masses_kg: Sequence[float],
    hover_w: float,
    env: Environment,
    height_m: float,
) -> list[Case]:
    """Every parameter set at the bracket masses, its own file's mass and the hover-matched
    mass (sorted by mass within a set)."""
    out = []
    for ms in sets:
        rows = {float(m): "bracket" for m in masses_kg}
        rows[float(ms.spec.mass_kg)] = "platform file"
        rows[hover_matched_mass(ms.spec, hover_w, env, height_m)] = "hover matched"
        for m in sorted(rows):
            out.append(Case(ms, m, rows[m], LevelTrims(with_mass(ms.spec, m), env, height_m)))
    return out


def check_rows(
    sources: Sequence[ExternalSource],
    the_cases: Sequence[Case],
    envelope: Envelope,
    vehicle: str,
    soc: float,
) -> pd.DataFrame:
    """One row per source x parameter set x mass x speed (table ``exp2_external_check``)."""
    rows = []
    for c in the_cases:
        for src in sources:
            v = src.speeds_ms
            q = np.array([c.trim.quantity(src.quantity, s, soc) for s in v])
            pts = operating_points(c.spec, np.zeros_like(v), v, 0.0, c.trim.rho)
            r_model = q / q[0]
            for j, op in enumerate(pts.to_dict("records")):
                ev = classify(envelope, op, vehicle=vehicle)
                rows.append({
                    "source": src.key, "quantity": src.quantity, **c.key(),
                    "speed_ms": float(v[j]), "reference_speed_ms": src.reference_speed_ms,
                    "data_value": float(src.values[j]), "model_value": float(q[j]),
                    "unit": src.unit, "ratio_data": float(src.ratios[j]),
                    "ratio_model": float(r_model[j]),
                    "ratio_diff": float(r_model[j] - src.ratios[j]),
                    "advance_ratio": float(op["advance_ratio"]),
                    "feasible": c.trim.feasible(float(v[j])),
                    "evidence": ev.kind, "evidence_detail": ev.detail(),
                    "evidence_class": EVIDENCE_LABEL,
                })  # fmt: skip
    return pd.DataFrame(rows)


def curve_rows(the_cases: Sequence[Case], speeds_ms: Sequence[float], soc: float) -> pd.DataFrame:
    """The model's level-flight curves on a speed grid, one row per case x speed (table
    ``exp2_external_curves``): power, current, their ratios to hover, power per metre,
    advance ratio and feasibility. The grid starts at hover (0 m/s)."""
    v = np.asarray(speeds_ms, float)
    if len(v) < 2 or v[0] != 0.0 or np.any(np.diff(v) <= 0):
        raise ValueError("curve speeds must start at 0 m/s and increase strictly")
    rows = []
    for c in the_cases:
        p = np.array([c.trim.quantity("power", s, soc) for s in v])
        i = np.array([c.trim.quantity("current", s, soc) for s in v])
        mu = operating_points(c.spec, np.zeros_like(v), v, 0.0, c.trim.rho)["advance_ratio"]
        with np.errstate(divide="ignore"):
            per_m = np.where(v > 0, p / np.where(v > 0, v, 1.0), np.nan)
        for j, s in enumerate(v):
            rows.append({**c.key(), "speed_ms": float(s), "power_w": float(p[j]),
                         "current_a": float(i[j]), "power_ratio": float(p[j] / p[0]),
                         "current_ratio": float(i[j] / i[0]), "power_per_m_j": float(per_m[j]),
                         "advance_ratio": float(mu.iloc[j]),
                         "feasible": c.trim.feasible(float(s)),
                         "evidence_class": EVIDENCE_LABEL})  # fmt: skip
    return pd.DataFrame(rows)


def summary_rows(
    check: pd.DataFrame,
    sources: Sequence[ExternalSource],
    the_cases: Sequence[Case],
    envelope: Envelope,
    soc: float,
    jpm: Mapping[str, Any],
    closed_loop: pd.DataFrame | None = None,
    wind_ms: float = 0.0,
    above_ms: float = 11.0,
) -> pd.DataFrame:
    """One row per source x parameter set x mass (table ``exp2_external_summary``).

    The high-speed metrics use the data's speeds above ``above_ms``: the airspeed the M100
    calibration flights reach in steady cruise (about 11 m/s). The summary also gives the
    speed at which the case's advance ratio reaches the calibration's largest,
    ``mu_edge_speed_ms`` (the envelope's ``advance_ratio`` maximum; a transferred vehicle
    reaches it at its own speed). ``jpm``: ``min_ms``, ``max_ms`` (the model's search
    bound, capped at the level-flight limit), ``step_ms``, ``within_pct``. ``closed_loop``:
    ``results/exp2/quasi_steady_check.csv`` (optional). Its Iris rows of the same parameter
    set (the closed loop flies the set's primary file, at Experiment 2's payloads) give the
    trim's cruise error against the closed loop: ``closed_loop_max_abs_pct`` and its spread
    over speeds, ``closed_loop_spread_pct``. The spread bounds the trim's error in a ratio.

    ``wind_ms``: the wind nuisance. If the data's speeds are ground speeds flown on
    out-and-back legs in a steady along-track wind W, the measured ratio is the leg mean
    [q(V + W) + q(|V - W|)] / 2 over the same at the reference speed.
    ``ratio_model_top_wind`` and ``*_above_wind`` give the model's ratio measured that way.
    """
    above = float(above_ms)
    mu_cal = envelope.ranges.get("advance_ratio", (math.nan, math.nan))[1]
    lo, step, pct = float(jpm["min_ms"]), float(jpm["step_ms"]), float(jpm["within_pct"])
    cl = _closed_loop_errors(closed_loop)
    rows = []
    for c in the_cases:
        v_max, limit = max_level_airspeed(
            c.spec, 0.0, c.trim.env, c.trim.height_m, float(jpm["max_ms"])
        )
        mu_edge = _mu_edge_speed(c, mu_cal, v_max)
        opt: dict[str, dict] = {}
        for src in sources:
            sel = check[(check["source"] == src.key)
                        & (check["parameter_set"] == c.model.parameter_set)
                        & (check["variant"] == c.model.variant)
                        & (check["mass_kg"] == c.mass_kg)]  # fmt: skip
            d = sel.loc[sel["speed_ms"] > above, "ratio_diff"].to_numpy(float)

            def fq(s: float, src=src, c=c) -> float:
                return c.trim.quantity(src.quantity, s, soc)

            if src.quantity not in opt:
                opt[src.quantity] = per_metre_optimum(fq, lo, v_max, step, pct)
            m_opt = opt[src.quantity]
            d_opt = _source_per_metre(src, lo, step, pct)
            top = float(src.speeds_ms[-1])
            b_v, b_q, _ = _min_on(fq, 0.0, top, step)
            q_ref = fq(src.reference_speed_ms)
            db_v, db_r = _source_bucket(src, step)
            last = sel.iloc[-1]
            wind = _wind_columns(fq, src, sel, above, wind_ms)
            rows.append({
                "source": src.key, "quantity": src.quantity, **c.key(),
                "reference_speed_ms": src.reference_speed_ms,
                "reference_model": q_ref, "reference_data": float(src.values[0]),
                "unit": src.unit, "above_ms": above, "n_above": len(d),
                "rms_diff_above": float(np.sqrt(np.mean(d**2))) if len(d) else math.nan,
                "max_abs_diff_above": float(np.max(np.abs(d))) if len(d) else math.nan,
                "mean_diff_above": float(np.mean(d)) if len(d) else math.nan,
                "top_speed_ms": top, "ratio_model_top": float(last["ratio_model"]),
                "ratio_data_top": float(last["ratio_data"]),
                "advance_ratio_top": float(last["advance_ratio"]),
                "advance_ratio_calibration_max": mu_cal, "mu_edge_speed_ms": mu_edge,
                "feasible_all": bool(sel["feasible"].all()),
                "bucket_speed_model_ms": b_v, "bucket_ratio_model": b_q / q_ref,
                "bucket_speed_data_ms": db_v, "bucket_ratio_data": db_r,
                "v_opt_per_m_model_ms": m_opt["v_opt_ms"],
                "v_opt_per_m_model_interior": m_opt["interior"],
                "per_m_model_within_lo_ms": m_opt["within_lo_ms"],
                "per_m_model_within_hi_ms": m_opt["within_hi_ms"],
                "v_opt_per_m_data_ms": d_opt["v_opt_ms"],
                "v_opt_per_m_data_interior": d_opt["interior"],
                "per_m_data_within_lo_ms": d_opt["within_lo_ms"],
                "per_m_data_within_hi_ms": d_opt["within_hi_ms"],
                "per_m_within_pct": pct,
                "v_max_level_ms": v_max, "v_max_limit": limit, **wind,
                **cl.get(c.model.parameter_set, {"closed_loop_max_abs_pct": math.nan,
                                                 "closed_loop_spread_pct": math.nan}),
                "evidence_class": EVIDENCE_LABEL,
            })  # fmt: skip
    return pd.DataFrame(rows)


def _mu_edge_speed(c: Case, mu_max: float, v_max: float) -> float:
    """The speed at which the case's level-flight advance ratio reaches ``mu_max`` (NaN if it
    does not below ``v_max``)."""
    if not math.isfinite(mu_max):
        return math.nan

    def gap(v: float) -> float:
        op = operating_points(c.spec, [0.0], [v], 0.0, c.trim.rho)
        return float(op["advance_ratio"].iloc[0]) - mu_max

    if gap(v_max) < 0:
        return math.nan
    return float(brentq(gap, 0.0, v_max, xtol=1e-4))


def _wind_columns(fq, src: ExternalSource, sel: pd.DataFrame, above: float, w: float) -> dict:
    """The model's ratio as out-and-back legs at the data's speeds in along-track wind ``w``."""
    if w <= 0.0:
        nan = math.nan
        return {"wind_nuisance_ms": 0.0, "ratio_model_top_wind": nan,
                "rms_diff_above_wind": nan, "mean_diff_above_wind": nan}  # fmt: skip

    def legs(v: float) -> float:
        return 0.5 * (fq(v + w) + fq(abs(v - w)))

    v = src.speeds_ms
    r = np.array([legs(float(s)) for s in v]) / legs(src.reference_speed_ms)
    d = (r - src.ratios)[v > above]
    return {
        "wind_nuisance_ms": float(w),
        "ratio_model_top_wind": float(r[-1]),
        "rms_diff_above_wind": float(np.sqrt(np.mean(d**2))) if len(d) else math.nan,
        "mean_diff_above_wind": float(np.mean(d)) if len(d) else math.nan,
    }


def _closed_loop_errors(qs: pd.DataFrame | None, platform: str = "iris") -> dict[str, dict]:
    """Per parameter set: the Iris rows' largest |cruise error| and its spread over speeds."""
    if qs is None or qs.empty:
        return {}
    out = {}
    for ps, g in qs[qs["platform"] == platform].groupby("parameter_set"):
        e = g["cruise_error_pct"].to_numpy(float)
        e = e[np.isfinite(e)]
        if len(e):
            out[str(ps)] = {
                "closed_loop_max_abs_pct": float(np.max(np.abs(e))),
                "closed_loop_spread_pct": float(np.ptp(e)),
            }
    return out


def _terms(trim: LevelTrims, speed_ms: float) -> dict[str, float]:
    """The model's shaft power at ``speed_ms`` split by term (W; module docstring)."""
    spec = trim.spec
    t = trim.point(speed_ms)
    rot = spec.rotor
    c_pro = inplane_force_coefficient(rot.solidity, rot.blade_cd0, rot.thrust_coefficient, 0.0)
    c_all = c_pro + rot.rotor_drag_coefficient
    # T v_axial = D V + the work of the rotors' in-plane force (the trim's force balance)
    p_inplane = t.axial_power_w - t.parasite_drag_n * speed_ms
    mu = float(operating_points(spec, [0.0], [speed_ms], 0.0, trim.rho)["advance_ratio"].iloc[0])
    a = rot.induced_mu_slope
    return {
        "shaft_w": t.shaft_power_w,
        "electrical_w": t.electrical_power_w,
        "induced_w": t.induced_power_w,
        "induced_mu_slope_part_w": t.induced_power_w * a * mu / (1.0 + a * mu),
        "profile_w": t.profile_power_w,
        "body_drag_w": t.parasite_drag_n * speed_ms,
        "inplane_profile_h_w": p_inplane * c_pro / c_all if c_all > 0 else 0.0,
        "inplane_rotor_drag_w": p_inplane * rot.rotor_drag_coefficient / c_all
        if c_all > 0 else 0.0,
        "tilt_deg": math.degrees(t.tilt_rad),
        "advance_ratio": mu,
    }  # fmt: skip


def _ratio(trim: LevelTrims, speed_ms: float, ref_ms: float) -> float:
    return trim.point(speed_ms).electrical_power_w / trim.point(ref_ms).electrical_power_w


def ridge_member(case: Case, edge_ms: float) -> Case | None:
    """The case with its rotor drag moved into body drag, or None without rotor drag.

    ``rotor_drag_coefficient`` is set to 0 and the airframe C_d A is raised until the trim
    power at ``edge_ms`` (the calibration's top airspeed) is the case's own. Inside the
    envelope the calibration trades the two against each other (their fitted correlation is
    strongly negative); this member is the ridge's far end, all drag in the body (work ~ V^3
    instead of ~ V^2). It is a diagnostic of what the ridge does beyond the edge, not a fit:
    nothing about it comes from the external data.
    """
    spec = case.spec
    if spec.rotor.rotor_drag_coefficient <= 0.0:
        return None
    target = case.trim.point(edge_ms).electrical_power_w
    env, h = case.trim.env, case.trim.height_m
    base = dataclasses.replace(
        spec, rotor=dataclasses.replace(spec.rotor, rotor_drag_coefficient=0.0)
    )

    def gap(f: float) -> float:
        p = trim_power(perturb(base, {"drag_coefficient": f}), 0.0, edge_ms, env=env, height_m=h)
        return p.electrical_power_w - target

    f = brentq(gap, 1.0, 50.0, xtol=1e-9)
    ridge = perturb(base, {"drag_coefficient": f})
    ms = dataclasses.replace(case.model, primary=False, spec=ridge)
    return Case(ms, case.mass_kg, case.mass_basis, LevelTrims(ridge, env, h))


def term_rows(
    the_cases: Iterable[Case],
    speeds_ms: Sequence[float],
    ref_ms: float,
    edge_ms: float | None = None,
) -> pd.DataFrame:
    """Per case and speed: the shaft-power terms and dr/d ln p of the power ratio
    r = P(V)/P(ref_ms) for each of :data:`SENSITIVITY_PARAMETERS` (central differences, +-5 %
    at fixed mass; 0 for a parameter that is 0 in the set). With ``edge_ms``, every case with
    rotor drag is followed by its :func:`ridge_member` (``member`` = :data:`RIDGE`, its body
    drag factor in ``ridge_drag_factor``). Table ``exp2_external_terms``."""
    rows = []
    h = math.log1p(_REL_STEP) - math.log1p(-_REL_STEP)
    for case in the_cases:
        members = [("", case, 1.0)]
        ridge = ridge_member(case, edge_ms) if edge_ms is not None else None
        if ridge is not None:
            members.append((RIDGE, ridge, ridge.spec.drag_coefficient / case.spec.drag_coefficient))
        for member, c, factor in members:
            for v in speeds_ms:
                row = {**case.key(), "member": member, "ridge_drag_factor": factor,
                       "speed_ms": float(v), "reference_speed_ms": float(ref_ms),
                       "ratio_model": _ratio(c.trim, v, ref_ms), **_terms(c.trim, v)}  # fmt: skip
                for name in SENSITIVITY_PARAMETERS:
                    up, dn = (
                        LevelTrims(perturb(c.spec, {name: 1.0 + s * _REL_STEP}), c.trim.env,
                              c.trim.height_m)
                        for s in (1, -1)
                    )  # fmt: skip
                    row[f"dr_dlog_{name.split('.')[-1]}"] = (
                        _ratio(up, v, ref_ms) - _ratio(dn, v, ref_ms)
                    ) / h
                row["evidence_class"] = EVIDENCE_LABEL
                rows.append(row)
    return pd.DataFrame(rows)
