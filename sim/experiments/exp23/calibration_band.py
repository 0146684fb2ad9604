"""The realistic set's uncertainty band: the calibration's own uncertainty, propagated.

The realistic parameter set of Experiments 2-3 is Experiment 1's M100 calibration transferred
to each platform (:mod:`sim.experiments.exp23.transfer`). Its band here is what that
calibration does not know, carried through the same transfer and the same physics to every
optimum, energy and penalty. (The spread over the physics variants, all fitted to the same
flights, is the separate *model-form* band, ``*_form_*``; the paper set keeps its Monte Carlo
of assumed spreads, :mod:`sim.experiments.exp23.mc`.)

Variance components (of the primary physics variant, ``exp1.fit.physics``)
---------------------------------------------------------------------------
1. **Fit**: the Jacobian covariance of the all-flights fit (``results/exp1/fit_covariance.csv``,
   :mod:`sim.experiments.exp1.covariance`): the residual noise of the observations given the
   model, every observation treated as independent. It carries the correlations, above all the
   rotor-drag / body-drag ridge. A parameter pinned at its bound has no valid standard error:
   it is **held fixed** at its bound (never drawn), the others' covariance is the one given it,
   and the band says so (``fixed``).
2. **Folds**: the grouped jackknife of the K training-fold fits
   (``results/exp1/fit_parameters.csv``; each leaves out one fold of whole flight conditions):
   ``(K-1)/K sum_k (theta_k - mean)(theta_k - mean)^T``. It sees what the Jacobian cannot: how
   far the estimate moves when whole conditions are left out (between-condition variation,
   misfit, the non-independence of one condition's flights).

**Combination**: the sum ``Sigma = Sigma_fit + Sigma_fold`` of the free parameters. The
jackknife already contains part of the residual noise the Jacobian measures, so the sum counts
that part twice: it is a conservative (upper) combination, chosen over the larger of the two
because neither bounds the other in every direction (the jackknife has rank <= K-1 and misses
directions the five folds do not move). Its ``K - 1`` degrees of freedom make component 2 itself
uncertain (by ~ +-70 % in variance for K = 5).

Draws: ``theta ~ N(theta_hat, Sigma)`` over the free parameters, truncated to the fit's bounds
by **rejection** (a draw outside any bound is discarded and redrawn; the acceptance rate is
reported), from ``np.random.default_rng`` seeded by the SHA-256 of the configured seed and the
variant (deterministic; one draw is one calibration, shared by every platform and case).

Propagation
-----------
Each drawn calibration goes through the transfer rule ``transfer_platforms`` uses
(:func:`sim.experiments.exp23.transfer.realistic_spec`, one implementation) to every platform,
then through the quasi-steady mission energy of the extended optimum
(:class:`sim.experiments.exp23.extended.MissionTerms`):

    E(v) = P_level(v) * t_cruise(v) / 3600 + E_nc(v) * P_station / P_station,nominal

with ``P_level`` the draw's level-flight trim power (:func:`sim.physics.quasi_steady.level_flight`,
the per-rotor physics the closed loop evaluates every control step) at the air velocity of the
cruise, and ``P_station`` its station-keeping power in the scenario's wind (the hover in calm
air) scaling the non-cruise phases (take-off, climb, accelerations, descent, landing), as the
paper set's Monte Carlo does. ``t_cruise`` and ``E_nc`` are the closed-loop run's own at a
flown speed and the extension's fits to them elsewhere.

Why this model and not the planner's quasi-steady mission model (:mod:`sim.planner.qs_mission`,
every phase with the draw's physics): the cruise term, evaluated with the draw's physics, is
78-95 % of the 5 km mission's energy at 4-24 m/s (79-86 % near the optima); for calibrations
two standard errors off on every parameter the two give the same energy *ratio* draw /
nominal to within 0.07 % (Iris, Typhoon H480, Octocopter, 4-24 m/s;
``tests/test_calibration_band.py`` checks 0.1 %), while the mission model evaluates ~70-230
quasi-steady nodes per mission (every 0.1 s of each acceleration) instead of one. This model is
also the estimator of ``v_opt_extended_ms`` and of the model-form band, so the two bands of an
optimum are of the same quantity.

Experiment 2 (per case): the optimum of each draw on a dense speed range (``speed_step_ms``)
from the grid's lowest speed up to *that draw's* maximum level airspeed (tilt or thrust limit,
:func:`sim.physics.quasi_steady.limit_violated`, located between the dense speeds by linear
interpolation of the limit margin; at most ``extended.max_speed_ms``), cubic spline through the
dense points (:func:`sim.analysis.stats.spline_optimum`). A draw whose minimum is its feasible
limit is counted (``at_limit``), so the band says whether it is that of an interior minimum.
The energy band at a speed is ``E_closed_loop(v) x`` the 2.5-97.5 % of ``E_draw / E_nominal``
at a flown speed, and the percentiles of ``E_draw`` on the dense range (``calibration_band``).

Experiment 3 (per case and scenario): every closed-loop point of the scenario curves is scaled
by ``E_draw / E_nominal`` (wind and air density of the scenario), and the penalties are computed
from the scaled curves with the estimator of Table 3 (:func:`penalty_draw`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis.stats import interval_summary, spline_optimum
from sim.experiments.exp1.calibration import Calibration
from sim.experiments.exp1.covariance import FitCovariance
from sim.experiments.exp23.extended import MissionTerms
from sim.experiments.exp23.points import Scenario, seed_from_key, wind_enu
from sim.physics.atmosphere import Environment
from sim.physics.quasi_steady import level_flight, limit_violated, max_level_airspeed, tilt_rad
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "DENSE_COLUMNS",
    "FLOWN_COLUMNS",
    "FORM_SOURCE",
    "OPTIMA_COLUMNS",
    "PENALTY_COLUMNS",
    "CalibrationUncertainty",
    "CaseOptimum",
    "Cruise",
    "Transfer",
    "band_source",
    "calibrations",
    "cruise",
    "dense_optimum",
    "draw_parameters",
    "energy_ratio",
    "exp2_band",
    "exp3_band",
    "fold_covariance",
    "merge_exp2",
    "merge_exp3",
    "optimum_band",
    "param_source",
    "penalty_draw",
    "percentile_band",
]

_NAN = float("nan")
#: rejection sampling gives up below this acceptance rate (the bounds cut most of the mass)
MIN_ACCEPTANCE = 0.01


def fold_covariance(
    folds: pd.DataFrame, names: Sequence[str], variant: str
) -> tuple[np.ndarray, int]:
    """(grouped-jackknife covariance of the fold fits, number of folds K).

    ``folds``: ``fit_parameters.csv`` (rows with an integer ``fold``; its ``mean``/``sd`` rows
    are ignored), fitted with physics ``variant``.

    Raises:
        ValueError: fewer than 2 folds, another physics variant, or a missing parameter.
    """
    f = folds[pd.to_numeric(folds["fold"], errors="coerce").notna()]
    if "physics" in f.columns:
        other = sorted(set(f["physics"].astype(str)) - {variant})
        if other:
            raise ValueError(f"fold fits are of physics {other}, the band's variant is {variant!r}")
    missing = [k for k in names if k not in f.columns]
    if missing:
        raise ValueError(f"fold fits lack parameter column(s) {missing}")
    k = len(f)
    if k < 2:
        raise ValueError(f"the fold spread needs >= 2 fold fits, got {k}")
    x = f[list(names)].to_numpy(float)
    d = x - x.mean(axis=0)
    return (k - 1) / k * (d.T @ d), k


@dataclass(frozen=True)
class CalibrationUncertainty:
    """The two variance components of the primary variant's calibration (module docstring)."""

    fit: FitCovariance
    cov_fold: np.ndarray
    n_folds: int

    @classmethod
    def from_tables(
        cls, covariance: pd.DataFrame, folds: pd.DataFrame, variant: str
    ) -> CalibrationUncertainty:
        """From ``fit_covariance.csv`` and ``fit_parameters.csv``."""
        fit = FitCovariance.from_table(covariance, variant)
        cov_fold, k = fold_covariance(folds, fit.names, variant)
        return cls(fit, cov_fold, k)

    @property
    def names(self) -> tuple[str, ...]:
        """The fitted parameters."""
        return self.fit.names

    @property
    def covariance(self) -> np.ndarray:
        """``Sigma_fit + Sigma_fold`` (zero in the rows and columns of fixed parameters)."""
        f = self.fit.free
        out = np.zeros((len(f), len(f)))
        out[np.ix_(f, f)] = self.fit.cov[np.ix_(f, f)] + self.cov_fold[np.ix_(f, f)]
        return out

    def component_se(self) -> pd.DataFrame:
        """Per parameter: estimate, bounds, fit SE, fold (jackknife) SE, combined SE, fixed."""
        f = self.fit.free
        se_fit = np.where(f, np.sqrt(np.clip(np.diag(np.nan_to_num(self.fit.cov)), 0, None)), _NAN)
        se_fold = np.where(f, np.sqrt(np.diag(self.cov_fold)), _NAN)
        return pd.DataFrame(
            {
                "parameter": self.names,
                "estimate": self.fit.estimate,
                "lower_bound": self.fit.lower,
                "upper_bound": self.fit.upper,
                "fixed_at_bound": ~f,
                "se_fit": se_fit,
                "se_fold": se_fold,
                "se_combined": np.where(f, np.sqrt(np.diag(self.covariance)), _NAN),
            }
        )


def _sqrt_psd(cov: np.ndarray) -> np.ndarray:
    """A matrix square root ``L`` with ``L L^T = cov`` of a symmetric PSD matrix."""
    w, v = np.linalg.eigh(0.5 * (cov + cov.T))
    return v * np.sqrt(np.clip(w, 0.0, None))


def draw_parameters(unc: CalibrationUncertainty, n: int, seed: int) -> tuple[pd.DataFrame, float]:
    """(``n`` truncated-normal draws of the parameters, one row each with ``draw`` 1..n;
    the acceptance rate of the rejection step). Fixed parameters keep their estimate.

    Raises:
        ValueError: ``n < 1``, or an acceptance rate below ``MIN_ACCEPTANCE``.
    """
    if n < 1:
        raise ValueError(f"calibration band: draws must be >= 1, got {n}")
    fit = unc.fit
    f = fit.free
    rng = np.random.default_rng(seed_from_key(f"{seed}|calibration|{fit.variant}"))
    root = _sqrt_psd(unc.covariance[np.ix_(f, f)])
    lo, hi = fit.lower[f], fit.upper[f]
    kept: list[np.ndarray] = []
    tried = 0
    while sum(len(k) for k in kept) < n:
        if tried >= n / MIN_ACCEPTANCE:
            raise ValueError(
                f"calibration band: only {sum(len(k) for k in kept)} of {tried} draws inside "
                f"the bounds (acceptance < {MIN_ACCEPTANCE:.0%}); the covariance is too wide "
                "for the bounds"
            )
        z = rng.standard_normal((n, int(f.sum())))
        x = fit.estimate[f] + z @ root.T
        ok = np.all((x >= lo) & (x <= hi), axis=1)
        kept.append(x[ok])
        tried += n
    xs = np.concatenate(kept)[:n]
    accepted = sum(len(k) for k in kept)
    out = np.tile(fit.estimate, (n, 1))
    out[:, f] = xs
    frame = pd.DataFrame(out, columns=list(fit.names))
    frame.insert(0, "draw", np.arange(1, n + 1))
    return frame, accepted / tried


def calibrations(nominal: Calibration, draws: pd.DataFrame) -> list[Calibration]:
    """One :class:`Calibration` per draw row: ``nominal`` with the drawn parameters."""
    names = [c for c in draws.columns if c in Calibration.__dataclass_fields__]
    return [replace(nominal, **{k: float(r[k]) for k in names}) for r in draws.to_dict("records")]


def band_source(unc: CalibrationUncertainty, n: int, acceptance: float) -> str:
    """The ``cal_band_source`` text of every row the band is in."""
    fixed = f"; held fixed at their bound: {', '.join(unc.fit.fixed)}" if unc.fit.fixed else ""
    return (
        f"calibration covariance (fit + fold spread), {n} draws: Jacobian covariance of the "
        f"all-flights fit + grouped jackknife of {unc.n_folds} fold fits, variant "
        f"{unc.fit.variant}, truncated to the fit bounds by rejection (acceptance "
        f"{acceptance:.0%}){fixed}"
    )


def percentile_band(draws: np.ndarray) -> tuple[float, float, int]:
    """(2.5 %, 97.5 %, n finite) of the finite draws; NaNs when none is finite."""
    d = np.asarray(draws, float)
    n = int(np.isfinite(d).sum())
    if n == 0:
        return _NAN, _NAN, 0
    s = interval_summary(d)
    return s.lo, s.hi, n


# --------------------------------------------------------------------------- the energy model
def _air_velocity(speed_ms: np.ndarray, scenario: Scenario, heading_deg: float) -> np.ndarray:
    """Air-relative velocity (ENU, (n, 3)) at ground speeds ``speed_ms`` along the track."""
    h = math.radians(heading_deg)
    track = np.array([math.sin(h), math.cos(h), 0.0])
    return np.asarray(speed_ms, float)[:, None] * track - np.asarray(
        wind_enu(scenario, heading_deg)
    )


def _station_power(spec: PlatformSpec, payload: float, scenario: Scenario, h: float, rho) -> float:
    """Station-keeping power (W) in the scenario's wind (the hover in calm air)."""
    v = -np.asarray(wind_enu(scenario, h))[None, :]
    return float(level_flight(spec, payload, v, rho).electrical_power_w[0])


@dataclass(frozen=True)
class Cruise:
    """Level-flight power and feasibility of one spec at ground speeds in a scenario."""

    power_w: np.ndarray
    limit: np.ndarray  # the limit broken ("tilt", "thrust") or "" (limit_violated)
    margin: np.ndarray  # max(tilt / tilt_max, thrust / thrust_max) - 1: > 0 beyond a limit
    station_w: float

    @property
    def feasible(self) -> np.ndarray:
        """Within both limits."""
        return self.limit == ""


def cruise(
    spec: PlatformSpec,
    payload: float,
    speeds: np.ndarray,
    scenario: Scenario,
    heading_deg: float,
    env: Environment,
    height_m: float,
) -> Cruise:
    """:class:`Cruise` of ``spec`` at ``speeds`` (ground speed along the track)."""
    rho = env.density(height_m)
    q = level_flight(spec, payload, _air_velocity(speeds, scenario, heading_deg), rho)
    tilt = tilt_rad(q.thrust_axis)
    thrust = q.thrust_n / spec.n_rotors
    margin = (
        np.maximum(tilt / math.radians(spec.max_tilt_deg), thrust / spec.max_thrust_per_rotor_n)
        - 1.0
    )
    return Cruise(
        q.electrical_power_w,
        limit_violated(spec, tilt, thrust),
        margin,
        _station_power(spec, payload, scenario, heading_deg, rho),
    )


def energy_ratio(
    spec: PlatformSpec,
    nominal: PlatformSpec,
    payload: float,
    rows: Sequence[Mapping[str, Any]],
    scenario: Scenario,
    heading_deg: float,
    env: Environment,
    height_m: float,
) -> np.ndarray:
    """``E_qs(spec) / E_qs(nominal)`` at each flown row (its own cruise time and non-cruise
    energy; NaN where the row has no energy or ``spec`` cannot fly its speed)."""
    v = np.array([r["speed_ms"] for r in rows], float)
    t_c = np.array([r["cruise_duration_s"] for r in rows], float)
    e_nc = np.array([r["energy_wh"] - r["cruise_energy_wh"] for r in rows], float)
    c_d = cruise(spec, payload, v, scenario, heading_deg, env, height_m)
    c_0 = cruise(nominal, payload, v, scenario, heading_deg, env, height_m)
    e_d = c_d.power_w * t_c / 3600.0 + e_nc * c_d.station_w / c_0.station_w
    e_0 = c_0.power_w * t_c / 3600.0 + e_nc
    out = e_d / e_0
    return np.where(c_d.feasible & np.isfinite(out), out, _NAN)


@dataclass(frozen=True)
class CaseOptimum:
    """One draw's optimum on the dense range (module docstring)."""

    v_opt_ms: float
    e_min_wh: float
    interior: bool
    at_limit: bool
    v_max_ms: float
    limit: str
    energies_wh: np.ndarray  # on the dense speeds; NaN beyond the draw's limit


def dense_optimum(
    spec: PlatformSpec,
    nominal: PlatformSpec,
    payload: float,
    terms: MissionTerms,
    speeds: np.ndarray,
    scenario: Scenario,
    heading_deg: float,
    env: Environment,
    height_m: float,
) -> CaseOptimum:
    """The optimum of ``spec``'s quasi-steady mission energy on ``speeds`` (increasing, dense)
    up to its own level-flight limit (module docstring). ``nominal`` gives the station-keeping
    power the closed loop's non-cruise energy belongs to."""
    c = cruise(spec, payload, speeds, scenario, heading_deg, env, height_m)
    p0 = cruise(nominal, payload, speeds[:1], scenario, heading_deg, env, height_m).station_w
    k = c.station_w / p0
    bad = np.flatnonzero(~c.feasible)
    nan = np.full(len(speeds), _NAN)
    if len(bad) and bad[0] == 0:
        return CaseOptimum(_NAN, _NAN, False, False, _NAN, "cannot fly the lowest speed", nan)
    stop = int(bad[0]) if len(bad) else len(speeds)
    v = speeds[:stop]
    e = terms.energy_wh(c.power_w[:stop], v, k)
    if stop < len(speeds):  # the limit between the last feasible and the first infeasible speed
        m0, m1 = c.margin[stop - 1], c.margin[stop]
        v_lim = float(v[-1] + (speeds[stop] - v[-1]) * (-m0) / (m1 - m0)) if m1 > m0 else v[-1]
        limit = str(c.limit[stop])
        if v_lim > v[-1] + 1e-9:
            c_l = cruise(spec, payload, np.array([v_lim]), scenario, heading_deg, env, height_m)
            v = np.append(v, v_lim)
            e = np.append(e, terms.energy_wh(c_l.power_w, v_lim, k))
    else:
        v_lim, limit = float(speeds[-1]), "search bound"
    curve = nan.copy()
    curve[:stop] = e[:stop]
    if len(v) < 4:
        return CaseOptimum(_NAN, _NAN, False, False, v_lim, limit, curve)
    o = spline_optimum(v, e)
    at_limit = (not o.interior) and o.v_opt >= v[-1] - 1e-9
    return CaseOptimum(o.v_opt, o.e_min, bool(o.interior), bool(at_limit), v_lim, limit, curve)


# --------------------------------------------------------------------------- Experiment 3
def penalty_draw(
    base_speeds: np.ndarray,
    base_energy: np.ndarray,
    speeds: np.ndarray,
    energy: np.ndarray,
    *,
    is_base: bool = False,
) -> dict[str, float]:
    """Table 3's penalties of one (scaled) scenario curve against its (scaled) calm curve
    (``is_base``: the calm curve itself): ``change_pct`` (at the calm optimum's ground speed),
    ``change_own_opt_pct`` (at the scenario's own optimum) and that optimum ``v_opt_ms``, read
    as :func:`sim.experiments.exp23.exp3.exp3_tables` reads them. ``change_pct`` is NaN when
    the calm optimum is not bracketed or the curve has no valid run around its speed (the
    draw's vehicle cannot fly it there): :func:`sim.analysis.stats.spline_value` never reads
    across a failed point."""
    from sim.experiments.exp23.aggregate import curve_optimum
    from sim.experiments.exp23.exp3 import energy_at_calm_optimum, pct

    ob = curve_optimum(base_speeds, base_energy)
    o = curve_optimum(speeds, energy)
    e_at_base = (
        energy_at_calm_optimum(ob, speeds, energy, is_base=is_base)
        if ob["interior"] or is_base
        else _NAN
    )
    return {
        "change_pct": pct(e_at_base, ob["e_min_wh"]),
        "change_own_opt_pct": pct(o["e_min_wh"], ob["e_min_wh"]),
        "v_opt_ms": float(o["v_opt_ms"]),
    }


# --------------------------------------------------------------------------- tables
@dataclass(frozen=True)
class Transfer:
    """What :func:`sim.experiments.exp23.transfer.realistic_spec` needs besides the
    calibration: the calibrated vehicle's platform, the Reynolds exponent, the drag anchor."""

    reference: PlatformSpec
    reynolds_exponent: float
    anchor: Any  # sim.experiments.exp23.transfer.DragAnchor

    def specs(self, platform: str, cals: Sequence[Calibration]) -> list[PlatformSpec]:
        """The realistic platform of every calibration."""
        from sim.experiments.exp23.transfer import realistic_spec
        from sim.vehicle.spec import load_platform

        target = load_platform(platform)
        return [
            realistic_spec(target, self.reference, c, self.reynolds_exponent, self.anchor)
            for c in cals
        ]


def _mission(cfg: Mapping[str, Any]) -> tuple[float, float]:
    return float(cfg["mission"]["heading_deg"]), float(cfg["mission"]["altitude_m"])


def exp2_band(
    sim: pd.DataFrame,
    beyond: pd.DataFrame | None,
    cfg: Mapping[str, Any],
    cals: Sequence[Calibration],
    transfer: Transfer,
) -> dict[str, pd.DataFrame]:
    """Experiment 2's calibration band of the realistic set (module docstring).

    ``sim``: the realistic closed-loop rows (grid), ``beyond``: those above the grid (may be
    None); ``cals[0]`` is the nominal calibration, ``cals[1:]`` the draws; ``cfg``: the exp2
    section (``cases``, ``speeds``, ``mission``, ``environment``, ``extended.max_speed_ms``,
    ``calibration_band.speed_step_ms``). Returns ``optima`` (per case and draw, 0 = nominal),
    ``flown`` (per case and flown speed: the 2.5-97.5 % of E_draw / E_nominal) and ``dense``
    (per case and dense speed: the nominal energy and the draws' 2.5-97.5 %).
    """
    from sim.experiments.exp23.aggregate import nominal_curve
    from sim.experiments.exp23.points import cases, speed_grid

    heading, height = _mission(cfg)
    envc = cfg["environment"]
    env = Environment(
        temperature_c=float(envc["temperature_c"]),
        relative_humidity_pct=float(envc["relative_humidity_pct"]),
    )
    calm = Scenario("baseline", env.temperature_c, env.relative_humidity_pct)
    grid = speed_grid(cfg["speeds"])
    step = float(cfg["calibration_band"]["speed_step_ms"])
    cap = float(cfg["extended"]["max_speed_ms"])
    optima, flown, dense = [], [], []
    for platform, m in cases(cfg):
        specs = transfer.specs(platform, cals)
        # the dense range: to 1.5 x the nominal limit (no draw comes near it), at most the cap
        v_nom, _ = max_level_airspeed(specs[0], m, env, height, cap)
        dense_v = np.arange(min(grid), min(cap, 1.5 * v_nom) + 1e-9, step)
        nom = nominal_curve(sim, platform, m, grid)
        terms = MissionTerms.fit(nom.to_dict("records"))
        extra = None
        if beyond is not None and len(beyond):
            extra = beyond[(beyond["platform"] == platform) & (beyond["payload_kg"] == m)]
        rows = pd.concat([nom, extra]) if extra is not None and len(extra) else nom
        rows = rows.sort_values("speed_ms").to_dict("records")
        curves, ratios = [], []
        for i, spec in enumerate(specs):
            o = dense_optimum(spec, specs[0], m, terms, dense_v, calm, heading, env, height)
            optima.append({"platform": platform, "payload_kg": m, "draw": i,
                           "v_opt_ms": o.v_opt_ms, "e_min_wh": o.e_min_wh,
                           "interior": o.interior, "at_limit": o.at_limit,
                           "v_max_ms": o.v_max_ms, "limit": o.limit})  # fmt: skip
            curves.append(o.energies_wh)
            ratios.append(energy_ratio(spec, specs[0], m, rows, calm, heading, env, height))
        curves_a, ratios_a = np.asarray(curves), np.asarray(ratios)
        for j, r in enumerate(rows):
            lo, hi, n_ok = percentile_band(ratios_a[1:, j])
            flown.append({"platform": platform, "payload_kg": m, "speed_ms": r["speed_ms"],
                          "ratio_lo": lo, "ratio_hi": hi, "n_cal": n_ok})  # fmt: skip
        top = np.nanmax([o["v_max_ms"] for o in optima[-len(specs) :]] + [min(grid)])
        for j, v in enumerate(dense_v):
            if v > top + 1e-9:
                break
            lo, hi, n_ok = percentile_band(curves_a[1:, j])
            e0 = curves_a[0, j]
            dense.append({
                "platform": platform, "payload_kg": m, "speed_ms": float(v),
                "energy_nominal_wh": e0, "energy_cal_lo_wh": lo, "energy_cal_hi_wh": hi,
                "cal_rel_lo_pct": 100.0 * (lo / e0 - 1.0),
                "cal_rel_hi_pct": 100.0 * (hi / e0 - 1.0),
                "n_cal": n_ok, "n_draws": len(specs) - 1,
            })  # fmt: skip
    return {
        "optima": pd.DataFrame(optima, columns=OPTIMA_COLUMNS),
        "flown": pd.DataFrame(flown, columns=FLOWN_COLUMNS),
        "dense": pd.DataFrame(dense, columns=DENSE_COLUMNS),
    }


OPTIMA_COLUMNS = ["platform", "payload_kg", "draw", "v_opt_ms", "e_min_wh", "interior",
                  "at_limit", "v_max_ms", "limit"]  # fmt: skip
FLOWN_COLUMNS = ["platform", "payload_kg", "speed_ms", "ratio_lo", "ratio_hi", "n_cal"]
DENSE_COLUMNS = ["platform", "payload_kg", "speed_ms", "energy_nominal_wh",
                 "energy_cal_lo_wh", "energy_cal_hi_wh", "cal_rel_lo_pct", "cal_rel_hi_pct",
                 "n_cal", "n_draws"]  # fmt: skip


def optimum_band(
    optima: pd.DataFrame, platform: str, m: float, flown_max_ms: float = _NAN
) -> dict[str, Any]:
    """Table 4's calibration-band columns of one case from :func:`exp2_band`'s ``optima``:
    the 2.5-97.5 % of the draws' optimum, minimum energy and feasible limit, the nominal draw's
    values, the fraction of draws whose optimum is their feasible limit (``cal_at_limit_frac``)
    and the fraction above the highest closed-loop speed ``flown_max_ms``
    (``cal_beyond_flown_frac``: where the band rests on the quasi-steady extension only)."""
    sel = optima[(optima["platform"] == platform) & (optima["payload_kg"] == m)]
    nom, d = sel[sel["draw"] == 0], sel[sel["draw"] > 0]
    v_lo, v_hi, n = percentile_band(d["v_opt_ms"].to_numpy(float))
    e_lo, e_hi, _ = percentile_band(d["e_min_wh"].to_numpy(float))
    m_lo, m_hi, _ = percentile_band(d["v_max_ms"].to_numpy(float))
    e0 = float(nom["e_min_wh"].iloc[0]) if len(nom) else _NAN
    return {
        "v_opt_cal_lo": v_lo,
        "v_opt_cal_hi": v_hi,
        "e_min_cal_lo": e_lo,
        "e_min_cal_hi": e_hi,
        "v_opt_cal_nominal_ms": float(nom["v_opt_ms"].iloc[0]) if len(nom) else _NAN,
        "e_min_cal_nominal_wh": e0,
        "e_min_cal_rel_lo_pct": 100.0 * (e_lo / e0 - 1.0),
        "e_min_cal_rel_hi_pct": 100.0 * (e_hi / e0 - 1.0),
        "v_max_cal_lo": m_lo,
        "v_max_cal_hi": m_hi,
        "n_cal": n,
        "cal_at_limit_frac": float(d["at_limit"].astype(bool).mean()) if len(d) else _NAN,
        "cal_beyond_flown_frac": (
            float((d["v_opt_ms"].to_numpy(float) > flown_max_ms + 1e-9).mean())
            if len(d) and np.isfinite(flown_max_ms)
            else _NAN
        ),
    }


FORM_SOURCE = (
    "model form: the quasi-steady optimum under every physics variant (wake, advance_ratio, "
    "none) and the other drag anchor, all fitted to the same flights; range over the members"
)


def param_source(n: int) -> str:
    """The ``param_band_source`` text of the paper set's Monte Carlo."""
    return f"assumed spreads (config exp2.parameter_mc), {n} draws"


def merge_exp2(
    out: Mapping[str, pd.DataFrame], band: Mapping[str, pd.DataFrame] | None, source: str
) -> dict[str, pd.DataFrame]:
    """``exp2_tables``' frames with the band columns: the calibration band on the realistic
    closed-loop rows (``*_cal_*``, ``cal_band_source``), the sources of the model-form band
    (``form_band_source``) and of the paper set's Monte Carlo (``param_band_source``)."""
    t4, sc = out["table4"].copy(), out["speed_curves"].copy()
    real4 = (t4["parameter_set"] == "realistic") & (t4["model"] == "sim")
    n_param = pd.to_numeric(t4.get("n_param"), errors="coerce").fillna(0).astype(int)
    t4["param_band_source"] = [param_source(n) if n > 0 else "" for n in n_param]
    t4["form_band_source"] = np.where(real4 & t4["v_opt_form_lo"].notna(), FORM_SOURCE, "")
    cols4 = list(optimum_band(pd.DataFrame(columns=OPTIMA_COLUMNS), "", 0))
    for c in cols4:
        t4[c] = _NAN
    t4["cal_band_source"] = ""
    n_by_set = dict(zip(t4["parameter_set"], n_param, strict=False))
    sc["param_band_source"] = [
        param_source(n_by_set.get(ps, 0)) if np.isfinite(lo) else ""
        for ps, lo in zip(sc["parameter_set"], sc["energy_param_lo_wh"], strict=True)
    ]
    sc["energy_cal_lo_wh"] = _NAN
    sc["energy_cal_hi_wh"] = _NAN
    sc["cal_band_source"] = ""
    if band is not None and len(band.get("optima", [])):
        for i in np.flatnonzero(real4.to_numpy()):
            r = t4.iloc[i]
            top = float(r["max_speed_closed_loop_ms"]) if "max_speed_closed_loop_ms" in r else _NAN
            vals = optimum_band(band["optima"], r["platform"], float(r["payload_kg"]), top)
            for c, v in vals.items():
                t4.iat[i, t4.columns.get_loc(c)] = v
            t4.iat[i, t4.columns.get_loc("cal_band_source")] = source
        fl = band["flown"].set_index(["platform", "payload_kg", "speed_ms"])
        real_c = (sc["parameter_set"] == "realistic") & (sc["model"] == "sim")
        for i in np.flatnonzero(real_c.to_numpy()):
            r = sc.iloc[i]
            key = (r["platform"], float(r["payload_kg"]), float(r["speed_ms"]))
            if key not in fl.index:
                continue
            f = fl.loc[key]
            sc.iat[i, sc.columns.get_loc("energy_cal_lo_wh")] = r["energy_wh"] * f["ratio_lo"]
            sc.iat[i, sc.columns.get_loc("energy_cal_hi_wh")] = r["energy_wh"] * f["ratio_hi"]
            sc.iat[i, sc.columns.get_loc("cal_band_source")] = source
    return {**out, "table4": t4, "speed_curves": sc}


#: Table 3's band columns (:func:`exp3_band`): per penalty the 2.5 / 97.5 % over the draws
#: and the nominal draw's value (Table 3's own)
PENALTY_BANDS = {"change_pct": "change", "change_own_opt_pct": "change_own_opt",
                 "v_opt_ms": "v_opt"}  # fmt: skip


def _penalty_columns(key: str) -> tuple[str, str, str]:
    stem, unit = PENALTY_BANDS[key], "_pct" if key.endswith("_pct") else ""
    return (f"{stem}_cal_lo{unit}", f"{stem}_cal_hi{unit}", f"{stem}_cal_nominal{unit}")


PENALTY_COLUMNS = [c for k in PENALTY_BANDS for c in _penalty_columns(k)] + ["n_cal"]


def exp3_band(
    sim: pd.DataFrame,
    cfg: Mapping[str, Any],
    cals: Sequence[Calibration],
    transfer: Transfer,
) -> pd.DataFrame:
    """Experiment 3's penalty band of the realistic set: per case and named scenario, the
    2.5-97.5 % over the draws of Table 3's ``change_pct``, ``change_own_opt_pct`` and the
    scenario's optimum (the closed-loop curves scaled by E_draw / E_nominal; draw 0 = the
    nominal, which reproduces Table 3): :data:`PENALTY_COLUMNS`."""
    from sim.experiments.exp23.exp3 import _beyond_index
    from sim.experiments.exp23.points import (
        Point,
        baseline_scenario,
        cases_for_set,
        named_scenarios,
        speed_grid,
        unnamed,
    )

    heading, height = _mission(cfg)
    grid = speed_grid(cfg["speeds"])
    base = baseline_scenario(cfg)
    by_key = sim.set_index("key")
    beyond = _beyond_index(sim, max(grid))  # the curves flown above the grid (exp3_aggregate's)
    rows_out = []
    for platform, m in cases_for_set(cfg, "realistic"):
        specs = transfer.specs(platform, cals)
        curves: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for s in named_scenarios(cfg):
            env = Environment(temperature_c=s.temperature_c,
                              relative_humidity_pct=s.relative_humidity_pct)  # fmt: skip
            speeds = grid + beyond.get((platform, "realistic", m, unnamed(s).physics_key()), [])
            recs = [by_key.loc[Point(platform, m, v, unnamed(s), 0, "realistic").key].to_dict()
                    | {"speed_ms": v} for v in speeds]  # fmt: skip
            e = np.array([r["energy_wh"] for r in recs], float)
            # draw 0 is the flown curve itself (Table 3's), also where the nominal's
            # quasi-steady trim finds no solution; the draws scale it by E_qs ratios
            curves[s.name] = (np.asarray(speeds, float), np.array([e] + [
                e * energy_ratio(sp, specs[0], m, recs, s, heading, env, height)
                for sp in specs[1:]
            ]))  # fmt: skip
        sp0, base_curves = curves[base.name]
        for s in named_scenarios(cfg):
            sp, sc = curves[s.name]
            draws = [penalty_draw(sp0, base_curves[i], sp, sc[i], is_base=s.name == base.name)
                     for i in range(len(specs))]  # fmt: skip
            row: dict[str, Any] = {"platform": platform, "payload_kg": m, "scenario": s.name}
            for k in PENALTY_BANDS:
                lo, hi, n = percentile_band(np.array([d[k] for d in draws[1:]], float))
                c_lo, c_hi, c_nom = _penalty_columns(k)
                row.update({c_lo: lo, c_hi: hi, c_nom: draws[0][k]})
                if k == "change_pct":  # draws whose vehicle flies around the calm optimum
                    row["n_cal"] = n
            rows_out.append(row)
    return pd.DataFrame(rows_out, columns=["platform", "payload_kg", "scenario", *PENALTY_COLUMNS])


def merge_exp3(table3: pd.DataFrame, band: pd.DataFrame | None, source: str) -> pd.DataFrame:
    """Table 3 with the penalty band columns (:data:`PENALTY_COLUMNS`, ``cal_band_source``) on
    its realistic closed-loop rows (NaN and empty elsewhere)."""
    t = table3.copy()
    for c in PENALTY_COLUMNS:
        t[c] = _NAN
    t["cal_band_source"] = ""
    if band is None or band.empty:
        return t
    real = (t["parameter_set"] == "realistic") & (t["model"] == "sim")
    b = band.set_index(["platform", "payload_kg", "scenario"])
    for i in np.flatnonzero(real.to_numpy()):
        r = t.iloc[i]
        key = (r["platform"], float(r["payload_kg"]), r["scenario"])
        if key not in b.index:
            continue
        for c in PENALTY_COLUMNS:
            t.iat[i, t.columns.get_loc(c)] = b.loc[key, c]
        t.iat[i, t.columns.get_loc("cal_band_source")] = source
    return t
