"""Calibration of the M100's efficiencies against the measured flights: bounded and identifiable.

The vehicle's mass is not fitted: it comes from the platform file of the instrumented research
vehicle (``m100_rodrigues``, the data set authors' own value). What is fitted are efficiencies
and drags, each inside its physical range, each pinned by the flight phase it dominates:

- ``rotor_factor`` multiplies the induced-power factor kappa and the blade profile-drag
  coefficient Cd0 together, i.e. divides the hover figure of merit; bounded so that the FM lies
  in ``fit.figure_of_merit`` (0.45-0.8: measured small-rotor values are ~0.5-0.7). Pinned by
  hover and by the payload dependence of every phase (P ~ m^1.5);
- ``rotor_drag_coefficient`` (c in H = c T mu) and ``drag_area_m2`` (body C_d A): pinned by the
  measured tilt in steady cruise (the tilt measures the drag force the rotors balance: rotor
  drag grows with thrust x speed, body drag with speed^2, so the three payloads separate them)
  and by cruise power;
- ``package_drag_area_m2``: the drag area of the parcel box, added when a payload is carried;
- ``avionics_power_w``: the constant electrical load (flight controller, datalink, logger),
  with a Gaussian prior (``fit.priors``): it is confounded with the rotor efficiency at a given
  mass (the correlation is reported);
- ``interference``: the physics variant's speed-shape parameter, the wake interference
  strength (variant ``wake``, bounded by 2, the fully developed wake) or the advance-ratio slope
  of kappa (variant ``advance_ratio``); fixed at 0 in variant ``none``.

Observations (per training flight): the mean power of each airborne phase (climb, hover, descent,
cruise transients) and, per straight cruise leg, the mean power and tilt of its steady samples
(:mod:`sim.experiments.exp1.states`). Each residual is scaled by its group's scatter
(re-estimated twice: iteratively re-weighted least squares), priors enter as residual rows, and
the standard errors and correlations come from the Jacobian at the optimum (``(J^T J)^-1``,
the residuals being in units of their scatter).

Ground powers (``ground_power_w`` motors idling on the ground, ``idle_power_w`` logger only) are
the training flights' total phase energy over total phase time.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np
import pandas as pd

from sim.experiments.exp1.states import state_model
from sim.physics import jit
from sim.physics.aero import ideal_hover_power
from sim.physics.constants import J_PER_WH, REFERENCE_AIR_DENSITY_KGM3, STANDARD_GRAVITY_MS2
from sim.physics.power_chain import rotor_shaft_power
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "FIT_PARAMS",
    "PHYSICS_VARIANTS",
    "Calibration",
    "FitResult",
    "apply_calibration",
    "calibration_overrides",
    "figure_of_merit",
    "fit_calibration",
    "fit_ground_powers",
    "observation_groups",
]

FIT_PARAMS: tuple[str, ...] = (
    "rotor_factor",
    "rotor_drag_coefficient",
    "drag_area_m2",
    "package_drag_area_m2",
    "avionics_power_w",
    "interference",
)
# physics variant -> the rotor field ``interference`` sets (None: not fitted, 0)
PHYSICS_VARIANTS: dict[str, str | None] = {
    "wake": "wake_interference",
    "advance_ratio": "induced_mu_slope",
    "none": None,
}
_GROUPS = ("hover", "climb", "descent", "cruise_steady", "cruise_transient")


@dataclass(frozen=True)
class Calibration:
    """Fitted parameters (module docstring); ``physics`` names the variant."""

    rotor_factor: float = 1.0
    rotor_drag_coefficient: float = 0.0
    drag_area_m2: float = 0.0
    package_drag_area_m2: float = 0.0
    avionics_power_w: float = 0.0
    interference: float = 0.0
    ground_power_w: float = 0.0
    idle_power_w: float = 0.0
    physics: str = "wake"

    def __post_init__(self) -> None:
        for k, v in asdict(self).items():
            if k != "physics" and not math.isfinite(v):
                raise ValueError(f"Calibration.{k} must be finite, got {v!r}")
        if self.physics not in PHYSICS_VARIANTS:
            raise ValueError(
                f"Calibration.physics must be one of {sorted(PHYSICS_VARIANTS)}, "
                f"got {self.physics!r}"
            )
        if self.rotor_factor <= 0 or self.drag_area_m2 <= 0:
            raise ValueError(f"Calibration out of range (factor and drag area > 0): {self}")
        neg = [k for k in FIT_PARAMS[1:] if getattr(self, k) < 0]
        if neg:
            raise ValueError(f"Calibration: {', '.join(neg)} must be >= 0: {self}")

    def as_dict(self) -> dict[str, Any]:
        """Plain dict of the parameters."""
        return asdict(self)


def apply_calibration(
    spec: PlatformSpec, cal: Calibration, payload_kg: float = 0.0
) -> PlatformSpec:
    """A copy of ``spec`` with the calibration applied (mass unchanged).

    kappa and Cd0 ``x rotor_factor``; rotor drag, avionics and the variant's interference
    parameter set; the drag area ``drag_area_m2`` plus ``package_drag_area_m2`` when
    ``payload_kg > 0`` (stored in ``drag_coefficient`` on the unchanged frontal area, so the
    spec is specific to carrying a package or not).
    """
    cda = cal.drag_area_m2 + (cal.package_drag_area_m2 if payload_kg > 0.0 else 0.0)
    rot = spec.rotor
    field = PHYSICS_VARIANTS[cal.physics]
    shape = {"wake_interference": 0.0, "induced_mu_slope": 0.0}
    if field is not None:
        shape[field] = cal.interference
    return replace(
        spec,
        drag_coefficient=cda / spec.frontal_area_m2,
        avionics_power_w=cal.avionics_power_w,
        rotor=replace(
            rot,
            induced_power_factor=rot.induced_power_factor * cal.rotor_factor,
            blade_cd0=rot.blade_cd0 * cal.rotor_factor,
            rotor_drag_coefficient=cal.rotor_drag_coefficient,
            **shape,
        ),
    )


def figure_of_merit(
    spec: PlatformSpec, payload_kg: float = 0.0, rho: float = REFERENCE_AIR_DENSITY_KGM3
) -> float:
    """Hover figure of merit of the rotors: ideal power / shaft power (induced + profile)."""
    n = spec.n_rotors
    t = spec.total_mass(payload_kg) * STANDARD_GRAVITY_MS2 / n
    shaft = float(np.sum(rotor_shaft_power(spec, np.full(n, t), 0.0, 0.0, rho)[0])) / n
    return float(ideal_hover_power(t, rho, spec.disc_area_per_rotor_m2) / shaft)


def calibration_overrides(
    spec: PlatformSpec, cal: Calibration, source: str, instrumented: PlatformSpec
) -> dict[str, Any]:
    """The calibration as a planner overrides file for the stock ``spec`` (e.g. ``m100``).

    What transfers from the instrumented research vehicle to the stock airframe: rotor
    efficiency, rotor drag, body drag area and the speed-shape parameter (same motors, props and
    airframe). The mass stays the stock one (the research vehicle's extra mass is its logging
    kit). The avionics load is transferred too (it is fitted jointly with the rotor efficiency,
    correlation ~ -0.97, so the two only make sense together). The package drag is given as a
    separate key for the planner's ``--payload-drag-area-m2`` default.
    """
    if spec.rotor != instrumented.rotor or spec.n_rotors != instrumented.n_rotors:
        raise ValueError(
            f"calibration_overrides: {spec.name} and {instrumented.name} must share rotors "
            "(the calibration's rotor factor multiplies their kappa and Cd0)"
        )
    cal_spec = apply_calibration(spec, cal, 0.0)
    fields = {
        "drag_coefficient": cal_spec.drag_coefficient,
        "avionics_power_w": cal_spec.avionics_power_w,
        "rotor.induced_power_factor": cal_spec.rotor.induced_power_factor,
        "rotor.blade_cd0": cal_spec.rotor.blade_cd0,
        "rotor.rotor_drag_coefficient": cal_spec.rotor.rotor_drag_coefficient,
        "rotor.wake_interference": cal_spec.rotor.wake_interference,
        "rotor.induced_mu_slope": cal_spec.rotor.induced_mu_slope,
    }
    fm = figure_of_merit(cal_spec)
    return {
        "platform": spec.name,
        "parameters": {k: {"value": float(v), "source": source} for k, v in fields.items()},
        "package_drag_area_m2": {"value": float(cal.package_drag_area_m2), "source": source},
        "notes": (
            f"Efficiencies learned from the instrumented research M100 of Rodrigues et al. "
            f"(2021) ({instrumented.name}, {instrumented.mass_kg:g} kg), physics variant "
            f"{cal.physics!r}: rotor factor {cal.rotor_factor:.4f} (hover figure of merit "
            f"{fm:.3f} at the stock mass), rotor drag coefficient "
            f"{cal.rotor_drag_coefficient:.3f}, body drag area {cal.drag_area_m2:.4f} m^2, "
            f"avionics {cal.avionics_power_w:.1f} W. Mass: the stock value of {spec.name}."
        ),
    }


def fit_ground_powers(summary: pd.DataFrame) -> tuple[float, float]:
    """(ground_power_w, idle_power_w): total phase energy / total phase time of the rows."""
    res = []
    for ph in ("ground", "idle"):
        e = pd.to_numeric(summary[f"{ph}_energy_wh"], errors="coerce").fillna(0.0).sum()
        d = pd.to_numeric(summary[f"{ph}_duration_s"], errors="coerce").fillna(0.0).sum()
        res.append(float(e * J_PER_WH / d) if d > 0 else 0.0)
    return res[0], res[1]


def observation_groups(states: pd.DataFrame) -> pd.DataFrame:
    """``states`` with ``group`` (hover, climb, descent, cruise_steady, cruise_transient) and
    ``obs`` (one observation: flight, group and, for steady cruise, the leg). Needs a ``flight``
    column."""
    ph = states["phase"].astype(str)
    steady = states["steady"].astype(bool)
    grp = np.select(
        [ph.isin(["hover_start", "hover_end", "hover"]), ph == "takeoff", ph == "landing",
         (ph == "cruise") & steady, ph == "cruise"],
        list(_GROUPS),
        default="other",
    )  # fmt: skip
    leg = np.where(grp == "cruise_steady", states["leg"].astype(int).astype(str), "")
    obs = states["flight"].astype(int).astype(str) + "|" + grp + "|" + leg
    return states.assign(group=grp, obs=obs)


def _aggregate(states: pd.DataFrame, power: np.ndarray, tilt: np.ndarray) -> pd.DataFrame:
    s = states.assign(model_power=power, model_tilt=tilt)
    return s.groupby("obs", sort=True).agg(
        group=("group", "first"),
        n=("power_w", "size"),
        power=("power_w", "mean"),
        model_power=("model_power", "mean"),
        tilt=("tilt_along", "mean"),
        model_tilt=("model_tilt", "mean"),
    )


def _uncertainty(jac: np.ndarray, pinned: list[bool]) -> tuple[np.ndarray, np.ndarray]:
    """(standard errors, correlation matrix) from the Jacobian of the scaled residuals,
    ``(J^T J)^-1`` over the free parameters only: a parameter pinned at a bound of its range has
    no valid standard error (the optimum is not a stationary point in it), so its SE and
    correlations are NaN and the others are those conditional on it (``|r| <= 1`` always)."""
    n = jac.shape[1]
    free = np.flatnonzero(~np.asarray(pinned, dtype=bool))
    se = np.full(n, np.nan)
    corr = np.full((n, n), np.nan)
    if free.size:
        cov = np.linalg.pinv(jac[:, free].T @ jac[:, free])
        s = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.clip(cov / np.outer(s, s), -1.0, 1.0)
        se[free] = s
        corr[np.ix_(free, free)] = c
    return se, corr


@dataclass(frozen=True)
class FitResult:
    """A fitted calibration with its uncertainty and the fitted observations."""

    calibration: Calibration
    se: dict[str, float]
    correlation: pd.DataFrame
    scatter: dict[str, float]
    at_bound: tuple[str, ...]
    observations: pd.DataFrame
    info: dict[str, Any]
    #: J^T J at the optimum (residuals in units of their scatter), fitted parameters only: the
    #: covariance of the free parameters with some held fixed is the inverse of its sub-block
    information: pd.DataFrame | None = None
    #: (lower, upper) bound of every fitted parameter
    bounds: dict[str, tuple[float, float]] | None = None


def _bounds(spec: PlatformSpec, cfg: Mapping[str, Any], physics: str, mass_kg: float):
    """(names, lo, hi, x0, priors) of the free parameters."""
    fm_lo, fm_hi = (float(x) for x in cfg["figure_of_merit"])
    fm1 = figure_of_merit(spec, mass_kg - spec.mass_kg)
    b = {"rotor_factor": (fm1 / fm_hi, fm1 / fm_lo)}
    for k in ("rotor_drag_coefficient", "drag_area_m2", "package_drag_area_m2", "avionics_power_w"):
        b[k] = tuple(float(x) for x in cfg["bounds"][k])
    field = PHYSICS_VARIANTS[physics]
    if field is not None:
        b["interference"] = tuple(float(x) for x in cfg["bounds"][field])
    names = [k for k in FIT_PARAMS if k in b]
    lo = np.array([b[k][0] for k in names])
    hi = np.array([b[k][1] for k in names])
    x0 = np.clip(np.array([float(cfg.get("x0", {}).get(k, 0.5 * (b[k][0] + b[k][1])))
                           for k in names]), lo, hi)  # fmt: skip
    priors = {k: tuple(float(x) for x in v) for k, v in (cfg.get("priors") or {}).items()}
    return names, lo, hi, x0, priors


def fit_calibration(
    spec: PlatformSpec,
    states: pd.DataFrame,
    cfg: Mapping[str, Any],
    physics: str = "wake",
    ground: tuple[float, float] = (0.0, 0.0),
    reweight: int = 2,
    *,
    fixed: Mapping[str, float] | None = None,
) -> FitResult:
    """Fit the calibration to concatenated :func:`measured_states` of the training flights.

    ``cfg``: ``figure_of_merit`` (FM range), ``bounds`` (per parameter, and per interference
    field), optional ``x0`` and ``priors`` (``{name: [mean, sd]}``), ``tilt_scale`` (the tilt
    residual unit, e.g. 0.01). ``fixed``: parameters of :data:`FIT_PARAMS` held at the given
    values instead of fitted (what the data cannot identify; ``sim.logs.calibrate``); they get
    no standard error and no correlation.

    Raises:
        ValueError: no states, a missing ``flight`` column, an unknown physics variant, an
            unknown fixed parameter, or nothing left to fit.
    """
    if physics not in PHYSICS_VARIANTS:
        raise ValueError(f"physics must be one of {sorted(PHYSICS_VARIANTS)}, got {physics!r}")
    if len(states) == 0:
        raise ValueError("no training states to fit")
    if "flight" not in states.columns:
        raise ValueError("states need a flight column")
    st = observation_groups(states)
    st = st[st["group"] != "other"].reset_index(drop=True)
    mass = float(spec.mass_kg + st["payload_kg"].mean())
    names, lo, hi, x0, priors = _bounds(spec, cfg, physics, mass)
    fixed = {k: float(v) for k, v in (fixed or {}).items()}
    unknown = sorted(set(fixed) - set(FIT_PARAMS))
    if unknown:
        raise ValueError(f"fixed parameter(s) {unknown} not in {list(FIT_PARAMS)}")
    free = np.array([k not in fixed for k in names])
    if not free.any():
        raise ValueError("every parameter is fixed: nothing to fit")
    names, lo, hi, x0 = [k for k in names if k not in fixed], lo[free], hi[free], x0[free]
    tilt_scale = float(cfg.get("tilt_scale", 0.01))
    scatter = dict.fromkeys((*_GROUPS, "tilt"), 1.0)

    def calib(x: np.ndarray) -> Calibration:
        kw = {**fixed, **dict(zip(names, (float(v) for v in x), strict=True))}
        return Calibration(**kw, physics=physics, ground_power_w=ground[0], idle_power_w=ground[1])

    def model(x: np.ndarray) -> pd.DataFrame:
        cal = calib(x)
        s = apply_calibration(spec, cal, 0.0)
        p, t = state_model(s, st, cal.package_drag_area_m2)
        return _aggregate(st, p, t)

    def residuals(x: np.ndarray) -> np.ndarray:
        a = model(x)
        rp = (a["model_power"] / a["power"] - 1.0) * 100.0
        steady = (a["group"] == "cruise_steady").to_numpy()
        rt = (a["model_tilt"] - a["tilt"]).to_numpy()[steady] / tilt_scale
        rows = [rp.to_numpy() / a["group"].map(scatter).to_numpy(), rt / scatter["tilt"]]
        for k, v in zip(names, x, strict=True):
            if k in priors:
                rows.append(np.array([(v - priors[k][0]) / priors[k][1]]))
        return np.concatenate(rows)

    from scipy.optimize import least_squares  # ~0.25 s to import: only when fitting

    jit.expect_work()  # hundreds of model evaluations over every state: compiled kernels

    for it in range(reweight + 1):
        sol = least_squares(residuals, x0, bounds=(lo, hi), x_scale=hi - lo, diff_step=1e-4)
        x0 = sol.x
        if it < reweight:
            a = model(sol.x)
            rp = (a["model_power"] / a["power"] - 1.0) * 100.0
            for g in _GROUPS:
                k = (a["group"] == g).to_numpy()
                if k.any():
                    scatter[g] = float(np.sqrt(np.mean(rp.to_numpy()[k] ** 2)))
            k = (a["group"] == "cruise_steady").to_numpy()
            if k.any():
                dt = (a["model_tilt"] - a["tilt"]).to_numpy()[k] / tilt_scale
                scatter["tilt"] = float(np.sqrt(np.mean(dt**2)))
    info_matrix = sol.jac.T @ sol.jac
    at_bound = tuple(k for k, v, a, b in zip(names, sol.x, lo, hi, strict=True)
                     if min(v - a, b - v) < 1e-3 * (b - a))  # fmt: skip
    se, corr = _uncertainty(sol.jac, [k in at_bound for k in names])
    cal = calib(sol.x)
    obs = model(sol.x)
    info = {
        "n_observations": len(obs),
        "n_states": len(st),
        "nfev": int(sol.nfev),
        "success": bool(sol.success),
        "figure_of_merit": figure_of_merit(apply_calibration(spec, cal), mass - spec.mass_kg),
        "power_rms_pct": float(
            np.sqrt(np.mean((obs["model_power"] / obs["power"] - 1) ** 2)) * 100
        ),
    }
    return FitResult(
        calibration=cal,
        se=dict(zip(names, (float(v) for v in se), strict=True)),
        correlation=pd.DataFrame(corr, index=names, columns=names),
        scatter=scatter,
        at_bound=at_bound,
        observations=obs,
        info=info,
        information=pd.DataFrame(info_matrix, index=names, columns=names),
        bounds={k: (float(a), float(b)) for k, a, b in zip(names, lo, hi, strict=True)},
    )
