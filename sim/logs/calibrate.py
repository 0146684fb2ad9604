"""Calibrate a user's multirotor from its flight logs: the Experiment 1 calibration on any logs.

Path of every log (the same functions Experiment 1 calls where they exist):

1. read (:func:`sim.logs.read.read_log`: adapter -> tidy schema); a log of a plane, a rover or
   another non-multirotor is refused;
2. clean (:func:`sim.logs.clean.clean_log`: named rules, reported per flight);
3. segment (:func:`sim.data.phases.segment`, the data layer's segmentation) with thresholds
   scaled to the vehicle: airborne above ``airborne_fraction`` x the prior model's hover power,
   motors on above ``motors_on_fraction`` x it, cruise at ground speed >= ``cruise_min_ms``;
   a log with no airborne phase is refused;
4. states (:func:`sim.experiments.exp1.states.measured_states`) on a uniform grid; states
   overlapping an excluded window (cleaning) are dropped;
5. identifiability (:func:`identifiability`): what the logs can separate, with the reason for
   each parameter kept at its prior (hover-only logs identify the hover efficiency, not rotor
   drag vs body drag; one mass cannot separate the avionics load from the rotor efficiency);
6. the bounded fit (:func:`sim.experiments.exp1.calibration.fit_calibration`, the function
   Experiment 1 calls) with the unidentifiable parameters fixed; the vehicle mass is given,
   never fitted; an ESC-summed current (ArduPilot ``BATT_MONITOR = 9``) has no avionics in it,
   so the fit compares it with the model's power without avionics;
7. grouped k-fold held-out validation by flight (:func:`sim.analysis.cv.grouped_kfold`, one
   group per log): each flight's airborne energy on its states predicted by the fit on the other
   flights, beside the simplest baseline with the same information (the training flights' mean
   airborne power x the flight's airborne time);
8. the envelope of the logs (:func:`sim.analysis.envelope.envelope_from_states`) and the
   platform file (:func:`platform_file`): the base file with every fitted number replaced
   (``{value, source}``, source = the logs and the fit), every kept prior saying why, and the
   envelope block.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis.cv import grouped_kfold
from sim.analysis.envelope import Envelope, envelope_from_states
from sim.data.phases import PhaseParams, Segmentation, segment
from sim.experiments.exp1.calibration import (
    FIT_PARAMS,
    PHYSICS_VARIANTS,
    Calibration,
    FitResult,
    apply_calibration,
    figure_of_merit,
    fit_calibration,
    observation_groups,
)
from sim.experiments.exp1.states import measured_states, state_model
from sim.logs.clean import CleaningParams, Note, airborne_ends, clean_log
from sim.logs.read import read_log
from sim.logs.schema import FlightLog, LogError
from sim.physics.atmosphere import Environment
from sim.physics.constants import ISA_SEA_LEVEL_DENSITY_KGM3, J_PER_WH
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "FIGURE_OF_MERIT",
    "CalibrationRun",
    "FlightResult",
    "Identifiability",
    "Options",
    "PreparedFlight",
    "calibrate_logs",
    "fit_config",
    "hover_power_w",
    "identifiability",
    "platform_file",
    "prepare_flight",
    "read_payloads",
]

#: Hover figure-of-merit range of the rotors (the physical range Experiment 1 bounds its rotor
#: factor with: ``config.yaml exp1.fit.figure_of_merit``; a test checks they agree).
FIGURE_OF_MERIT: tuple[float, float] = (0.45, 0.80)
_PARAM_LABEL = {
    "rotor_factor": "rotor efficiency (hover figure of merit)",
    "rotor_drag_coefficient": "rotor drag coefficient",
    "drag_area_m2": "body drag area",
    "package_drag_area_m2": "parcel drag area",
    "avionics_power_w": "avionics power",
    "interference": "speed-shape parameter",
}


@dataclass(frozen=True)
class Options:
    """Settings of :func:`calibrate_logs` (every field documented in the module docstring).

    Attributes:
        physics: the physics variant (Experiment 1's primary: ``advance_ratio``).
        grid_s: state grid (s); ``steady_accel_ms2``, ``steady_vz_ms``: steady cruise limits.
        airborne_fraction, motors_on_fraction: segmentation thresholds as fractions of the
            prior hover power; ``cruise_min_ms``: cruise at ground speed >= this;
            ``min_leg_s``: straight legs at least this long.
        temperature_c, relative_humidity_pct: the air (not in the logs).
        folds: k of the grouped k-fold (at most the number of flights); ``seed`` its seed.
        min_airborne_states: fewer airborne states in all: nothing is identifiable.
        min_legs, min_leg_states: steady legs needed for the drag terms (legs with at least
            ``min_leg_states`` steady states).
        drag_speed_ratio: rotor vs body drag separate only with legs whose airspeeds span
            this ratio (or with payload variation).
        shape_speed_ratio, shape_min_airspeed_ms: the speed-shape parameter needs this span
            and this top airspeed.
        cleaning: :class:`~sim.logs.clean.CleaningParams`.
    """

    physics: str = "advance_ratio"
    grid_s: float = 2.0
    steady_accel_ms2: float = 0.3
    steady_vz_ms: float = 0.5
    airborne_fraction: float = 0.5
    motors_on_fraction: float = 0.05
    cruise_min_ms: float = 2.0
    min_leg_s: float = 3.0
    temperature_c: float = 15.0
    relative_humidity_pct: float = 50.0
    folds: int = 5
    seed: int = 0
    min_airborne_states: int = 10
    min_legs: int = 3
    min_leg_states: int = 3
    drag_speed_ratio: float = 1.5
    shape_speed_ratio: float = 2.0
    shape_min_airspeed_ms: float = 8.0
    cleaning: CleaningParams = field(default_factory=CleaningParams)


def fit_config(spec: PlatformSpec, opts: Options) -> dict[str, Any]:
    """The ``cfg`` of :func:`fit_calibration` for ``spec``: Experiment 1's structure, bounds
    scaled to the vehicle (drag areas relative to the base file's, avionics around its value)."""
    cda = spec.drag_coefficient * spec.frontal_area_m2
    av = max(spec.avionics_power_w, 1.0)
    return {
        "grid_s": opts.grid_s,
        "figure_of_merit": list(FIGURE_OF_MERIT),
        "bounds": {
            "rotor_drag_coefficient": [0.0, 3.0],
            "drag_area_m2": [0.1 * cda, 5.0 * cda],
            "package_drag_area_m2": [0.0, cda],
            "avionics_power_w": [0.25 * av, 3.0 * av],
            "wake_interference": [0.0, 2.0],
            "induced_mu_slope": [0.0, 10.0],
        },
        "x0": {
            "rotor_drag_coefficient": spec.rotor.rotor_drag_coefficient,
            "drag_area_m2": cda,
            "package_drag_area_m2": 0.0,
            "avionics_power_w": av,
            "wake_interference": spec.rotor.wake_interference,
            "induced_mu_slope": spec.rotor.induced_mu_slope,
        },
        "priors": {"avionics_power_w": [av, 0.25 * av]},
        "tilt_scale": 0.01,
        "steady": {"accel_ms2": opts.steady_accel_ms2, "vz_ms": opts.steady_vz_ms},
    }


def _hover_state(payload_kg: float, rho: float) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "payload_kg": [payload_kg],
            "rho": [rho],
            "vax": [0.0],
            "vay": [0.0],
            "vaz": [0.0],
            "ax": [0.0],
            "ay": [0.0],
            "az": [0.0],
            "nose_x": [1.0],
            "nose_y": [0.0],
        }
    )


def hover_power_w(
    spec: PlatformSpec, payload_kg: float = 0.0, rho: float = ISA_SEA_LEVEL_DENSITY_KGM3
) -> float:
    """The model's electrical hover power of ``spec`` (W), the same function as the states'."""
    p, _ = state_model(spec, _hover_state(payload_kg, rho))
    return float(p[0])


@dataclass
class PreparedFlight:
    """One usable log after cleaning, segmentation and states."""

    log: FlightLog
    payload_kg: float
    environment: Environment
    segmentation: Segmentation
    states: pd.DataFrame
    notes: list[Note]
    summary: dict[str, Any]


def _vehicle_check(log: FlightLog) -> None:
    vt = str(log.meta.get("vehicle_type", "unknown"))
    what = {
        "fixed_wing": "a fixed-wing aircraft",
        "rover": "a rover or boat",
        "other": "a vehicle that is not a plain multirotor (VTOL, helicopter, sub, ...)",
    }.get(vt)
    if what is not None:
        fw = log.meta.get("firmware") or log.meta.get("format")
        raise LogError(f"{log.path}: the log is of {what} ({fw}): only multirotors are calibrated")


def _drop_excluded(
    states: pd.DataFrame, windows: Sequence[tuple[float, float]], half: float
) -> tuple[pd.DataFrame, int]:
    if not windows or states.empty:
        return states, 0
    t = states["t_s"].to_numpy(float)
    bad = np.zeros(len(t), bool)
    for a, b in windows:
        bad |= (t + half > a) & (t - half < b)
    return states[~bad].reset_index(drop=True), int(bad.sum())


def prepare_flight(
    log: FlightLog, spec: PlatformSpec, payload_kg: float, opts: Options
) -> PreparedFlight:
    """Clean, segment and resample one log (module docstring, steps 1-4).

    Raises:
        LogError: not a multirotor, no battery current, no airborne phase, or too short.
    """
    _vehicle_check(log)
    r_pack = spec.battery.r0_ohm + spec.battery.r1_ohm
    notes = clean_log(log, opts.cleaning, r_pack)
    df = log.samples
    alt = df["alt_m"].to_numpy(float)
    site = float(np.nanmedian(alt[: max(5, len(alt) // 20)])) if np.isfinite(alt).any() else 0.0
    env0 = Environment(
        temperature_c=opts.temperature_c,
        relative_humidity_pct=opts.relative_humidity_pct,
        site_elevation_m=site,
    )
    p_hover = hover_power_w(spec, payload_kg, env0.density(0.0))
    params = PhaseParams(
        airborne_power_w=opts.airborne_fraction * p_hover,
        motors_on_power_w=opts.motors_on_fraction * p_hover,
        min_airborne_s=2.0,
        cruise_speed_fraction=0.8,
        cruise_reference_s=5.0,
        altitude_tolerance_m=2.0,
        altitude_tolerance_fraction=0.1,
        min_leg_s=opts.min_leg_s,
    )
    gs = np.hypot(df["vel_east_ms"].to_numpy(float), df["vel_north_ms"].to_numpy(float))
    seg_in = pd.DataFrame(
        {
            "t_s": df["t_s"],
            "power_w": df["power_w"].fillna(0.0),
            "up_m": df["up_m"].interpolate(limit_direction="both"),
            "ground_speed_ms": np.nan_to_num(gs),
        }
    )
    seg = segment(seg_in, opts.cruise_min_ms / params.cruise_speed_fraction, params)
    if seg.airborne is None:
        raise LogError(
            f"{log.path}: no airborne phase (the power never stays above "
            f"{params.airborne_power_w:.0f} W, half the model's hover power, "
            "for 2 s)"
        )
    notes += airborne_ends(log, seg.airborne)
    df["phase"] = seg.phase.astype(str)
    df["leg"] = seg.leg
    df["height_m"] = seg_in["up_m"].to_numpy(float) - seg.ground_height_m
    wind = np.column_stack(
        [df["wind_east_ms"].to_numpy(float), df["wind_north_ms"].to_numpy(float)]
    )
    a0, a1 = seg.airborne
    w_air = wind[a0 : a1 + 1]
    w_ok = np.all(np.isfinite(w_air), axis=1)
    we, wn = (float(x) for x in w_air[w_ok].mean(axis=0)) if w_ok.any() else (0.0, 0.0)
    env = replace(env0, wind_enu_ms=(we, wn, 0.0))
    try:
        st = measured_states(
            df, payload_kg, env, opts.grid_s, opts.steady_accel_ms2, opts.steady_vz_ms
        )
    except ValueError as exc:
        raise LogError(f"{log.path}: airborne phase too short to calibrate on ({exc})") from None
    st, n_drop = _drop_excluded(st, log.meta.get("excluded_windows") or [], opts.grid_s / 2)
    st = st.assign(flight=0)  # renumbered by calibrate_logs
    t = df["t_s"].to_numpy(float)
    summary = {
        "log": log.name,
        "format": log.meta.get("format", ""),
        "firmware": log.meta.get("firmware", ""),
        "duration_s": float(t[-1] - t[0]),
        "airborne_s": float(t[a1] - t[a0]),
        "n_states": len(st),
        "states_dropped": n_drop,
        "airborne_energy_wh": float(st["power_w"].sum() * opts.grid_s / J_PER_WH),
        "max_ground_speed_ms": float(np.nanmax(gs[a0 : a1 + 1])),
        "mean_air_power_w": float(st["power_w"].mean()) if len(st) else math.nan,
        "wind_ms": float(math.hypot(we, wn)),
        "wind_source": log.meta.get("wind_source") or "none logged (calm assumed)",
        "payload_kg": payload_kg,
        "current_scope": log.meta.get("current_scope", "battery"),
        "n_legs": int(np.unique(seg.leg[seg.leg >= 0]).size),
        "prior_hover_power_w": p_hover,
    }
    for ph in ("takeoff", "hover_start", "cruise", "hover_end", "landing", "hover"):
        summary[f"{ph}_s"] = float(np.sum(np.diff(t)[seg.phase[:-1] == ph]))
    return PreparedFlight(log, payload_kg, env, seg, st, notes, summary)


@dataclass(frozen=True)
class Identifiability:
    """What the logs can identify: the free parameters and, for each fixed one, why."""

    free: tuple[str, ...]
    fixed: dict[str, float]
    reasons: dict[str, str]
    evidence: dict[str, Any]


def _legs(states: pd.DataFrame, min_states: int) -> pd.DataFrame:
    st = states[states["steady"].astype(bool)]
    if st.empty:
        return pd.DataFrame(columns=["flight", "leg", "n", "airspeed_ms", "payload_kg"])
    g = st.assign(v=np.hypot(st["vax"], st["vay"])).groupby(["flight", "leg"])
    legs = g.agg(n=("v", "size"), airspeed_ms=("v", "mean"), payload_kg=("payload_kg", "first"))
    return legs[legs["n"] >= min_states].reset_index()


def identifiability(
    spec: PlatformSpec, states: pd.DataFrame, current_scope: str, opts: Options
) -> Identifiability:
    """Decide which of :data:`FIT_PARAMS` the states can identify (module docstring, step 5).

    Fixed values are the base file's (the prior), except the avionics load when the current
    is the ESCs' sum: the measured power has none, so the fit compares it with none.
    """
    field_name = PHYSICS_VARIANTS[opts.physics]
    prior = {
        "rotor_factor": 1.0,
        "rotor_drag_coefficient": spec.rotor.rotor_drag_coefficient,
        "drag_area_m2": spec.drag_coefficient * spec.frontal_area_m2,
        "package_drag_area_m2": 0.0,
        "avionics_power_w": spec.avionics_power_w,
        "interference": float(getattr(spec.rotor, field_name)) if field_name else 0.0,
    }
    n_air = len(states)
    legs = _legs(states, opts.min_leg_states)
    payloads = sorted(set(np.round(states["payload_kg"].to_numpy(float), 6)))
    vary = len(payloads) > 1
    v = legs["airspeed_ms"].to_numpy(float)
    span = float(v.max() / max(v.min(), 0.5)) if len(v) else 0.0
    ev = {
        "airborne_states": n_air,
        "steady_legs": len(legs),
        "leg_airspeed_ms": [float(v.min()), float(v.max())] if len(v) else [],
        "payloads_kg": [float(p) for p in payloads],
        "current_scope": current_scope,
    }
    free: list[str] = []
    reasons: dict[str, str] = {}
    if n_air < opts.min_airborne_states:
        raise LogError(
            f"only {n_air} airborne states ({n_air * opts.grid_s:.0f} s) in all the "
            f"logs: at least {opts.min_airborne_states} are needed to fit anything"
        )
    free.append("rotor_factor")
    if current_scope == "esc":
        reasons["avionics_power_w"] = (
            "not measured: the logged current is the sum of the ESCs' currents (ArduPilot "
            "BATT_MONITOR = 9), which excludes the avionics; the base file's value is kept"
        )
    elif not vary:
        reasons["avionics_power_w"] = (
            "one vehicle mass in all logs: the avionics load and the rotor efficiency give "
            "the same power at one mass (Experiment 1: r = -0.90 even with three masses); "
            "kept at the base file's value"
        )
    else:
        free.append("avionics_power_w")
    has_legs = len(legs) >= opts.min_legs
    if not has_legs:
        why = (
            f"{len(legs)} steady cruise leg(s) (>= {opts.min_legs} with >= "
            f"{opts.min_leg_states * opts.grid_s:.0f} s of steady level flight needed): the "
            "logs are hover-dominated, so they identify the hover power, not the drag"
        )
        reasons["rotor_drag_coefficient"] = reasons["drag_area_m2"] = why
    elif span < opts.drag_speed_ratio and not vary:
        why = (
            f"steady legs at {v.min():.1f}-{v.max():.1f} m/s only (a ratio of {span:.2f} < "
            f"{opts.drag_speed_ratio:g}) and one mass: rotor drag (~ T V) and body drag "
            "(~ V^2) cannot be told apart; both kept at the base file's values"
        )
        reasons["rotor_drag_coefficient"] = reasons["drag_area_m2"] = why
    else:
        free += ["rotor_drag_coefficient", "drag_area_m2"]
    if not (
        vary and has_legs and (legs["payload_kg"] > 0).any() and (legs["payload_kg"] == 0).any()
    ):
        reasons["package_drag_area_m2"] = (
            "needs steady cruise legs both with and without a payload: kept at 0"
        )
    else:
        free.append("package_drag_area_m2")
    if field_name is not None:
        if has_legs and span >= opts.shape_speed_ratio and v.max() >= opts.shape_min_airspeed_ms:
            free.append("interference")
        else:
            reasons["interference"] = (
                f"the speed shape ({field_name}) needs steady legs spanning a ratio of "
                f"{opts.shape_speed_ratio:g} up to >= {opts.shape_min_airspeed_ms:g} m/s: kept "
                "at the base file's value"
            )
    fixed = {k: prior[k] for k in FIT_PARAMS if k not in free}
    if current_scope == "esc":
        fixed["avionics_power_w"] = 0.0
    return Identifiability(tuple(k for k in FIT_PARAMS if k in free), fixed, reasons, ev)


@dataclass(frozen=True)
class FlightResult:
    """Held-out prediction of one flight's airborne energy (on its states)."""

    log: str
    fold: int
    real_wh: float
    model_wh: float
    baseline_wh: float
    airborne_s: float

    @property
    def error_pct(self) -> float:
        """Model error (%)."""
        return 100.0 * (self.model_wh / self.real_wh - 1.0)

    @property
    def baseline_error_pct(self) -> float:
        """Baseline error (%)."""
        return 100.0 * (self.baseline_wh / self.real_wh - 1.0)


@dataclass
class CalibrationRun:
    """Everything :func:`calibrate_logs` produced (the CLI prints it, the report shows it)."""

    spec: PlatformSpec
    calibrated: PlatformSpec
    flights: list[PreparedFlight]
    refused: list[tuple[str, str]]
    ident: Identifiability
    fit: FitResult
    heldout: list[FlightResult]
    envelope: Envelope
    states: pd.DataFrame
    model_power: np.ndarray
    opts: Options
    fold_fits: list[FitResult] = field(default_factory=list)

    @property
    def mape_pct(self) -> float:
        """Mean absolute held-out error (%) over the flights."""
        e = [abs(r.error_pct) for r in self.heldout]
        return float(np.mean(e)) if e else math.nan

    @property
    def baseline_mape_pct(self) -> float:
        """The baseline's (%)."""
        e = [abs(r.baseline_error_pct) for r in self.heldout]
        return float(np.mean(e)) if e else math.nan


def _calibrated_spec(spec: PlatformSpec, cal: Calibration, scope: str) -> PlatformSpec:
    s = apply_calibration(spec, cal, 0.0)
    if scope == "esc":  # the fit saw no avionics: the vehicle still has the base file's
        s = replace(s, avionics_power_w=spec.avionics_power_w)
    return s


def _energy_wh(power: np.ndarray, grid_s: float) -> float:
    return float(np.sum(power) * grid_s / J_PER_WH)


def _model_power(spec: PlatformSpec, cal: Calibration, states: pd.DataFrame) -> np.ndarray:
    out = np.empty(len(states))
    for pay, idx in states.groupby("payload_kg").indices.items():
        s = apply_calibration(spec, cal, float(pay))
        out[idx], _ = state_model(s, states.iloc[idx], cal.package_drag_area_m2)
    return out


def read_payloads(path: str | Path, logs: Sequence[str | Path]) -> dict[str, float]:
    """``{log file name: payload kg}`` from a CSV with columns ``log, payload_kg``; every log
    must have exactly one row and every row a log.

    Raises:
        LogError: unreadable file, missing columns, bad numbers or mismatched rows.
    """
    try:
        df = pd.read_csv(path, dtype={"log": str})
    except (OSError, ValueError) as exc:
        raise LogError(f"{path}: cannot read the payloads table ({exc})") from None
    missing = {"log", "payload_kg"} - set(df.columns)
    if missing:
        raise LogError(
            f"{path}: payloads table needs columns log, payload_kg (missing "
            f"{', '.join(sorted(missing))})"
        )
    names = [Path(p).name for p in logs]
    keys = [Path(str(x)).name for x in df["log"]]
    pay = pd.to_numeric(df["payload_kg"], errors="coerce").to_numpy(float)
    bad = [k for k, p in zip(keys, pay, strict=True) if not (math.isfinite(p) and p >= 0)]
    if bad:
        raise LogError(f"{path}: payload_kg must be a number >= 0 (rows for {', '.join(bad)})")
    dup = sorted({k for k in keys if keys.count(k) > 1})
    if dup:
        raise LogError(f"{path}: more than one row for {', '.join(dup)}")
    extra = sorted(set(keys) - set(names))
    absent = [n for n in names if n not in keys]
    if extra or absent:
        parts = []
        if extra:
            parts.append(f"rows for logs not given: {', '.join(extra)}")
        if absent:
            parts.append(f"no row for: {', '.join(absent)}")
        raise LogError(f"{path}: payloads table does not match the logs ({'; '.join(parts)})")
    return dict(zip(keys, (float(p) for p in pay), strict=True))


def calibrate_logs(
    paths: Sequence[str | Path],
    spec: PlatformSpec,
    mass_kg: float,
    payloads: Mapping[str, float] | None = None,
    opts: Options | None = None,
    progress: Any = None,
) -> CalibrationRun:
    """Calibrate ``spec`` (the base platform) at vehicle mass ``mass_kg`` on the logs.

    A log that cannot be used is refused with its one-line reason (``CalibrationRun.refused``);
    the others are processed. ``progress(name)`` is called before each log.

    Raises:
        LogError: a bad mass, no usable log, or too little airborne data to fit anything.
    """
    opts = opts or Options()
    if not (math.isfinite(mass_kg) and 0 < mass_kg <= 150):
        raise LogError(f"--mass-kg must be in (0, 150] kg, got {mass_kg!r}")
    if opts.physics not in PHYSICS_VARIANTS:
        raise LogError(f"physics must be one of {sorted(PHYSICS_VARIANTS)}")
    base = replace(spec, mass_kg=float(mass_kg))
    if base.battery.mass_kg >= base.mass_kg:
        raise LogError(
            f"--mass-kg {mass_kg:g} is not above the battery's "
            f"{base.battery.mass_kg:g} kg (the mass includes the pack)"
        )
    flights: list[PreparedFlight] = []
    refused: list[tuple[str, str]] = []
    for p in paths:
        name = Path(p).name
        if progress is not None:
            progress(name)
        try:
            pay = float((payloads or {}).get(name, 0.0))
            flights.append(prepare_flight(read_log(p), base, pay, opts))
        except LogError as exc:
            refused.append((name, " ".join(str(exc).split())))
    if not flights:
        raise LogError("no usable log: " + "; ".join(f"{n}: {m}" for n, m in refused))
    scopes = {f.summary["current_scope"] for f in flights}
    if len(scopes) > 1:
        raise LogError(
            "the logs mix battery currents with ESC-summed currents "
            "(BATT_MONITOR differs): calibrate them separately"
        )
    scope = scopes.pop()
    states = pd.concat(
        [f.states.assign(flight=i) for i, f in enumerate(flights)], ignore_index=True
    )
    ident = identifiability(base, states, scope, opts)
    cfg = fit_config(base, opts)
    fit = fit_calibration(base, states, cfg, opts.physics, fixed=ident.fixed)
    model_power = _model_power(base, fit.calibration, states)
    heldout: list[FlightResult] = []
    fold_fits: list[FitResult] = []
    n = len(flights)
    if n >= 2:
        k = min(opts.folds, n)
        names = [f.log.name for f in flights]
        for fold, (train, test) in enumerate(grouped_kfold(names, k, opts.seed)):
            tr = states[states["flight"].isin(train)]
            ff = fit_calibration(base, tr, cfg, opts.physics, fixed=ident.fixed)
            fold_fits.append(ff)
            base_power = float(tr["power_w"].mean())
            for i in test:
                st = states[states["flight"] == i]
                pm = _model_power(base, ff.calibration, st)
                heldout.append(
                    FlightResult(
                        flights[i].log.name,
                        fold,
                        _energy_wh(st["power_w"].to_numpy(), opts.grid_s),
                        _energy_wh(pm, opts.grid_s),
                        base_power * len(st) * opts.grid_s / J_PER_WH,
                        len(st) * opts.grid_s,
                    )
                )
        heldout.sort(key=lambda r: names.index(r.log))
    calibrated = _calibrated_spec(base, fit.calibration, scope)
    wind = {i: f.summary["wind_ms"] for i, f in enumerate(flights)}
    env = envelope_from_states(
        apply_calibration(base, fit.calibration, 0.0),
        states,
        wind,
        f"uav-energy calibrate: {n} flight log(s) ({', '.join(f.log.name for f in flights)})",
        (),
        fit.calibration.package_drag_area_m2,
    )
    return CalibrationRun(
        base,
        calibrated,
        flights,
        refused,
        ident,
        fit,
        heldout,
        env,
        states,
        model_power,
        opts,
        fold_fits,
    )


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def platform_file(run: CalibrationRun, name: str, base_raw: Mapping[str, Any]) -> dict[str, Any]:
    """The calibrated platform file (plain YAML types): ``base_raw`` (the base file's mapping,
    ``extends`` resolved) with the mass, every fitted number (source: the logs and the fit),
    the kept priors (source: why they were kept) and the envelope of the logs."""
    out = copy.deepcopy(dict(base_raw))
    out.pop("extends", None)
    cal, fit, base = run.fit.calibration, run.fit, run.spec
    logs = ", ".join(f.log.name for f in run.flights)
    tag = f"uav-energy calibrate on {len(run.flights)} log(s) ({logs})"
    se = fit.se
    out["name"] = name
    out["description"] = f"{base.name} calibrated from its flight logs ({len(run.flights)} logs)"
    out["mass_kg"] = {
        "value": float(run.spec.mass_kg),
        "source": "given (--mass-kg): the vehicle as flown in the logs, without "
        "payload; never fitted",
    }
    rot = out["rotor"]
    ho = (
        f"held-out error {run.mape_pct:.2f} % mean absolute over {len(run.heldout)} flights"
        if run.heldout
        else "no held-out validation (one flight)"
    )

    def fitted(key: str) -> str:
        return (
            f"{tag}: {_PARAM_LABEL[key]} {_fmt(getattr(cal, key))} +- {_fmt(se[key])} "
            f"(SE){' at its bound' if key in fit.at_bound else ''}; {ho}"
        )

    def kept(entry: Mapping[str, Any], key: str) -> dict[str, Any]:
        why = run.ident.reasons.get(key, "not fitted")
        return {
            "value": entry["value"],
            "source": f"prior kept, not identifiable from the logs ({why}); {entry['source']}",
        }

    cs = run.calibrated
    if "rotor_factor" in run.ident.free:
        src = fitted("rotor_factor") + f"; hover FM {fit.info['figure_of_merit']:.3f}"
        rot["induced_power_factor"] = {"value": cs.rotor.induced_power_factor, "source": src}
        rot["blade_cd0"] = {"value": cs.rotor.blade_cd0, "source": src}
    if "rotor_drag_coefficient" in run.ident.free:
        rot["rotor_drag_coefficient"] = {
            "value": cs.rotor.rotor_drag_coefficient,
            "source": fitted("rotor_drag_coefficient"),
        }
    else:
        rot["rotor_drag_coefficient"] = kept(
            rot["rotor_drag_coefficient"], "rotor_drag_coefficient"
        )
    if "drag_area_m2" in run.ident.free:
        out["drag_coefficient"] = {
            "value": cs.drag_coefficient,
            "source": fitted("drag_area_m2") + " (C_d = C_d A / frontal_area_m2)",
        }
    else:
        out["drag_coefficient"] = kept(out["drag_coefficient"], "drag_area_m2")
    if "avionics_power_w" in run.ident.free:
        out["avionics_power_w"] = {
            "value": cs.avionics_power_w,
            "source": fitted("avionics_power_w"),
        }
    else:
        out["avionics_power_w"] = kept(out["avionics_power_w"], "avionics_power_w")
    field_name = PHYSICS_VARIANTS[run.opts.physics]
    for f in ("wake_interference", "induced_mu_slope"):
        if f == field_name and "interference" in run.ident.free:
            rot[f] = {"value": getattr(cs.rotor, f), "source": fitted("interference")}
        elif f == field_name:
            rot[f] = kept(rot[f], "interference")
        else:
            rot[f] = {
                "value": 0.0,
                "source": f"0: physics variant {run.opts.physics!r} of the calibration ({tag})",
            }
    not_id = "; ".join(f"{_PARAM_LABEL[k]}: {v}" for k, v in run.ident.reasons.items())
    out["notes"] = (
        f"Calibrated by {tag}, physics variant {run.opts.physics!r}, base platform {base.name}. "
        f"Identified: {', '.join(_PARAM_LABEL[k] for k in run.ident.free)}. Not identifiable "
        f"from these logs (kept at their priors): {not_id or 'none'}. {ho}. Mass given, never "
        f"fitted. Air assumed {run.opts.temperature_c:g} C, {run.opts.relative_humidity_pct:g} % "
        "RH (not logged). The envelope block is what the logs covered: answers outside it are "
        "extrapolations."
    )
    out["envelope"] = replace(run.envelope, vehicle=name).to_mapping()
    return out


def fitted_parameters(run: CalibrationRun) -> pd.DataFrame:
    """One row per :data:`FIT_PARAMS` entry: value, SE (NaN if fixed), status, reason."""
    rows = []
    for k in FIT_PARAMS:
        free = k in run.ident.free
        rows.append(
            {
                "parameter": k,
                "label": _PARAM_LABEL[k],
                "value": float(getattr(run.fit.calibration, k)),
                "se": float(run.fit.se[k]) if free else math.nan,
                "status": ("fitted" + (" (at bound)" if k in run.fit.at_bound else ""))
                if free
                else "prior kept",
                "reason": run.ident.reasons.get(k, ""),
            }
        )
    return pd.DataFrame(rows)


def model_vs_real_by_group(run: CalibrationRun) -> pd.DataFrame:
    """Mean measured and model power per flight and observation group (the shape table)."""
    st = observation_groups(run.states.assign(model_power=run.model_power))
    st = st[st["group"] != "other"]
    names = {i: f.log.name for i, f in enumerate(run.flights)}
    g = (
        st.groupby(["flight", "group"])
        .agg(
            n=("power_w", "size"),
            real_w=("power_w", "mean"),
            model_w=("model_power", "mean"),
        )
        .reset_index()
    )
    g["log"] = g["flight"].map(names)
    g["error_pct"] = 100.0 * (g["model_w"] / g["real_w"] - 1.0)
    return g[["log", "group", "n", "real_w", "model_w", "error_pct"]]


def hover_fm(run: CalibrationRun) -> float:
    """Hover figure of merit of the calibrated rotors at the logs' mean mass."""
    pay = float(run.states["payload_kg"].mean())
    return figure_of_merit(apply_calibration(run.spec, run.fit.calibration), pay)
