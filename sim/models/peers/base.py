"""Shared pieces of the peer models: vehicle constants, per-flight features, provenance, base class.

Conventions common to all models are in the package docstring (:mod:`sim.models.peers`).
"""

from __future__ import annotations

import math
import re
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any, ClassVar

import numpy as np
import pandas as pd
from scipy import optimize

from sim.physics.constants import ISA_SEA_LEVEL_DENSITY_KGM3, J_PER_WH
from sim.physics.constants import STANDARD_GRAVITY_MS2 as G
from sim.vehicle.spec import PlatformSpec, load_platform

__all__ = [
    "CONFIRMED_IMPLEMENTATION",
    "CONFIRMED_ORIGINAL",
    "DEFAULT_PLATFORM",
    "STATUSES",
    "UNCONFIRMED",
    "FlightFeatures",
    "PeerModel",
    "Provenance",
    "Vehicle",
    "as_vehicle",
    "level_flight_forces",
    "weakest_status",
]


# =========================================================================== vehicle
@dataclass(frozen=True)
class Vehicle:
    """Vehicle constants the peer models need (SI units).

    ``mass_kg`` take-off mass without payload incl. battery; ``battery_mass_kg`` (Dorling's ``m``
    includes the battery); ``rotor_radius_m`` per rotor; ``drag_coefficient * frontal_area_m2``
    the body drag area; Kirschstein's rotor terms: ``induced_power_factor`` (kappa),
    ``blade_solidity`` (sigma), ``blade_drag_coefficient`` (Cd0) and ``thrust_coefficient``
    (C_T, which sets the tip speed ``Omega R = sqrt(W / (C_T rho A))`` at each weight).
    :meth:`from_spec` takes every number from a platform file
    (``sim/vehicle/platforms/<name>.yaml``); the publications' own constants (efficiencies,
    profile multipliers, fitted coefficients) belong to the model classes, not here.
    """

    mass_kg: float
    n_rotors: int
    rotor_radius_m: float
    drag_coefficient: float
    frontal_area_m2: float
    battery_mass_kg: float
    induced_power_factor: float
    blade_solidity: float
    blade_drag_coefficient: float
    thrust_coefficient: float
    air_density_kgm3: float = ISA_SEA_LEVEL_DENSITY_KGM3

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise ValueError(f"Vehicle.{f.name} must be a finite number, got {v!r}")
            if f.name != "battery_mass_kg" and v <= 0:
                raise ValueError(f"Vehicle.{f.name} must be positive, got {v!r}")
        if self.battery_mass_kg < 0 or self.battery_mass_kg > self.mass_kg:
            raise ValueError(
                f"Vehicle.battery_mass_kg must be in [0, mass_kg], got {self.battery_mass_kg!r}"
            )
        if int(self.n_rotors) != self.n_rotors:
            raise ValueError(f"Vehicle.n_rotors must be an integer, got {self.n_rotors!r}")

    @property
    def disc_area_m2(self) -> float:
        """Total rotor disc area ``n pi R^2``."""
        return self.n_rotors * math.pi * self.rotor_radius_m**2

    @property
    def drag_area_m2(self) -> float:
        """Body drag area ``Cd A``."""
        return self.drag_coefficient * self.frontal_area_m2

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any]) -> Vehicle:
        """Build from a dict; unknown keys raise ``ValueError`` naming them."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"unknown Vehicle field(s) {unknown}; known: {sorted(known)}")
        return cls(**dict(d))

    def as_dict(self) -> dict[str, float]:
        """Plain dict of the fields."""
        return asdict(self)

    @classmethod
    def from_spec(cls, spec: PlatformSpec | str) -> Vehicle:
        """The peer-model constants of a platform (a spec or a platform name): mass, rotors,
        body drag, battery mass and the rotor terms, all from the platform file."""
        if isinstance(spec, str):
            spec = load_platform(spec)
        rot = spec.rotor
        return cls(
            mass_kg=spec.mass_kg,
            n_rotors=spec.n_rotors,
            rotor_radius_m=spec.rotor_radius_m,
            drag_coefficient=spec.drag_coefficient,
            frontal_area_m2=spec.frontal_area_m2,
            battery_mass_kg=spec.battery.mass_kg,
            induced_power_factor=rot.induced_power_factor,
            blade_solidity=rot.solidity,
            blade_drag_coefficient=rot.blade_cd0,
            thrust_coefficient=rot.thrust_coefficient,
        )


#: Platform whose vehicle the peer models use when none is given: the instrumented research M100
#: that flew the Rodrigues et al. (2021) flights (3.71 kg without payload). Experiment 1 passes
#: its own choice (``config.yaml: exp1.peers.platform``, default ``exp1.platform``).
DEFAULT_PLATFORM = "m100_rodrigues"


def as_vehicle(v: Vehicle | Mapping[str, Any] | None) -> Vehicle:
    """``v`` as a :class:`Vehicle` (a mapping of its fields; None: the default platform's)."""
    if v is None:
        return Vehicle.from_spec(DEFAULT_PLATFORM)
    if isinstance(v, Vehicle):
        return v
    if isinstance(v, Mapping):
        return Vehicle.from_mapping(v)
    raise TypeError(f"vehicle must be a Vehicle or a mapping, got {type(v).__name__}")


# =========================================================================== provenance
#: How a published item (an equation's form or a constant) was checked, strongest first.
CONFIRMED_ORIGINAL = "confirmed from the original"
CONFIRMED_IMPLEMENTATION = "confirmed from an implementation"
UNCONFIRMED = "unconfirmed"
STATUSES: tuple[str, ...] = (CONFIRMED_ORIGINAL, CONFIRMED_IMPLEMENTATION, UNCONFIRMED)
#: What a constant does in Experiment 1: used as published, only the start value of a fitted
#: parameter, or a property of the publication's test vehicle (used only by the tests).
ROLES: tuple[str, ...] = ("fixed", "start value (fitted)", "their test vehicle", "equation")


@dataclass(frozen=True)
class Provenance:
    """One published item of a peer model and where it was checked.

    ``item`` names it (a symbol or an equation), ``value`` is the number or formula as
    implemented, ``status`` one of :data:`STATUSES`, ``source`` where it was read (the original
    with page/equation where known, else the implementation: repository and file), ``role``
    one of :data:`ROLES`. :attr:`mark` is the report's mark for unconfirmed items.
    """

    item: str
    value: str
    status: str
    source: str
    role: str = "fixed"

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"Provenance.status must be one of {STATUSES}, got {self.status!r}")
        if self.role not in ROLES:
            raise ValueError(f"Provenance.role must be one of {ROLES}, got {self.role!r}")
        if not self.item or not self.source:
            raise ValueError("Provenance needs an item and a source")

    @property
    def mark(self) -> str:
        """``"as read, unconfirmed"`` for an unconfirmed item, else ``""``."""
        return "as read, unconfirmed" if self.status == UNCONFIRMED else ""


def weakest_status(items: tuple[Provenance, ...]) -> str:
    """The weakest status among ``items`` (:data:`STATUSES` order); raises if empty."""
    if not items:
        raise ValueError("no provenance items")
    return max((it.status for it in items), key=STATUSES.index)


# =========================================================================== features
_REQUIRED = (
    "payload_g",
    "speed_ms",
    "duration_s",
    "path_length_m",
    "altitude_m",
    "takeoff_duration_s",
    "cruise_duration_s",
    "cruise_distance_m",
    "landing_duration_s",
    "hover_start_duration_s",
    "hover_end_duration_s",
    "ground_duration_s",
)
_PHASE_DURATIONS = (
    "takeoff_duration_s",
    "cruise_duration_s",
    "landing_duration_s",
    "hover_start_duration_s",
    "hover_end_duration_s",
    "ground_duration_s",
    "cruise_distance_m",
)
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?")


@dataclass(frozen=True)
class FlightFeatures:
    """Per-flight features (1-D float arrays, one entry per row of the input frame).

    Built by :meth:`from_frame`. Phase durations that are NaN count as 0 (phase absent). Cruise
    airspeed falls back to the cruise ground speed (``cruise_distance_m / cruise_duration_s``),
    then to the commanded ``speed_ms``, where ``cruise_mean_airspeed_ms`` is missing or NaN;
    ``airspeed_fallback`` marks those rows. A NaN ``altitude_m`` (flights whose altitude varies)
    takes the first number of ``altitude_text`` when that column exists. The climb height is the
    measured ``cruise_mean_height_m`` where the frame has it (finite and positive), else the
    programmed ``altitude_m``.
    """

    flight: np.ndarray
    mass_kg: np.ndarray
    payload_kg: np.ndarray
    speed_ms: np.ndarray
    duration_s: np.ndarray
    path_length_m: np.ndarray
    climb_height_m: np.ndarray
    takeoff_s: np.ndarray
    cruise_s: np.ndarray
    cruise_distance_m: np.ndarray
    cruise_airspeed_ms: np.ndarray
    landing_s: np.ndarray
    hover_s: np.ndarray
    ground_s: np.ndarray
    rho: np.ndarray
    airspeed_fallback: np.ndarray

    @property
    def airborne_s(self) -> np.ndarray:
        """Take-off + cruise + landing + hover time."""
        return self.takeoff_s + self.cruise_s + self.landing_s + self.hover_s

    @property
    def climb_rate_ms(self) -> np.ndarray:
        """Mean take-off climb rate ``altitude / takeoff_duration`` (0 where no take-off)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.takeoff_s > 0, self.climb_height_m / self.takeoff_s, 0.0)

    @property
    def descent_rate_ms(self) -> np.ndarray:
        """Mean landing descent rate, positive down (0 where no landing)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.landing_s > 0, self.climb_height_m / self.landing_s, 0.0)

    @classmethod
    def from_frame(cls, frame: pd.DataFrame, vehicle: Vehicle) -> FlightFeatures:
        """Extract the features; raises ``ValueError`` naming missing columns or bad rows."""
        if not isinstance(frame, pd.DataFrame):
            raise TypeError(f"frame must be a pandas DataFrame, got {type(frame).__name__}")
        if frame.empty:
            raise ValueError("frame is empty")
        missing = [c for c in _REQUIRED if c not in frame.columns]
        if missing:
            raise ValueError(f"flight frame lacks column(s) {missing}")
        n = len(frame)
        flight = frame["flight"].to_numpy() if "flight" in frame.columns else np.arange(n)

        def num(col: str) -> np.ndarray:
            return pd.to_numeric(frame[col], errors="coerce").to_numpy(float, copy=True)

        for col in ("payload_g", "speed_ms", "duration_s", "path_length_m"):
            a = num(col)
            bad = ~np.isfinite(a) | (a < 0)
            if bad.any():
                raise ValueError(
                    f"column {col!r} has missing/negative values for flight(s) "
                    f"{flight[bad][:10].tolist()}"
                )
        phase = {}
        for col in _PHASE_DURATIONS:
            a = num(col)
            a = np.where(np.isnan(a), 0.0, a)
            if np.any(a < 0) or np.any(~np.isfinite(a)):
                raise ValueError(
                    f"column {col!r} has negative/infinite values for flight(s) "
                    f"{flight[(a < 0) | ~np.isfinite(a)][:10].tolist()}"
                )
            phase[col] = a
        alt = num("altitude_m")
        if "cruise_mean_height_m" in frame.columns:
            measured = num("cruise_mean_height_m")
            alt = np.where(np.isfinite(measured) & (measured > 0), measured, alt)
        if np.isnan(alt).any() and "altitude_text" in frame.columns:
            texts = frame["altitude_text"].astype(str).to_numpy()
            for i in np.flatnonzero(np.isnan(alt)):
                m = _NUMBER.search(texts[i])
                if m:
                    alt[i] = float(m.group())
        needs_alt = (phase["takeoff_duration_s"] > 0) | (phase["landing_duration_s"] > 0)
        bad = needs_alt & ~np.isfinite(alt)
        if bad.any():
            raise ValueError(
                f"altitude_m missing for flight(s) {flight[bad][:10].tolist()} "
                "that take off or land"
            )
        alt = np.where(np.isfinite(alt), alt, 0.0)
        cruise_s = phase["cruise_duration_s"]
        with np.errstate(divide="ignore", invalid="ignore"):
            ground_speed = np.where(cruise_s > 0, phase["cruise_distance_m"] / cruise_s, np.nan)
        airspeed = (
            num("cruise_mean_airspeed_ms")
            if "cruise_mean_airspeed_ms" in frame.columns
            else np.full(n, np.nan)
        )
        fallback = ~np.isfinite(airspeed)
        airspeed = np.where(fallback, ground_speed, airspeed)
        airspeed = np.where(np.isfinite(airspeed), airspeed, num("speed_ms"))
        if "air_density_kgm3" in frame.columns:
            rho = num("air_density_kgm3")
            if np.any(~np.isfinite(rho) | (rho <= 0)):
                raise ValueError("column 'air_density_kgm3' has non-positive/missing values")
        else:
            rho = np.full(n, vehicle.air_density_kgm3)
        payload_kg = num("payload_g") / 1000.0
        return cls(
            flight=flight,
            mass_kg=vehicle.mass_kg + payload_kg,
            payload_kg=payload_kg,
            speed_ms=num("speed_ms"),
            duration_s=num("duration_s"),
            path_length_m=num("path_length_m"),
            climb_height_m=alt,
            takeoff_s=phase["takeoff_duration_s"],
            cruise_s=cruise_s,
            cruise_distance_m=phase["cruise_distance_m"],
            cruise_airspeed_ms=np.abs(airspeed),
            landing_s=phase["landing_duration_s"],
            hover_s=phase["hover_start_duration_s"] + phase["hover_end_duration_s"],
            ground_s=phase["ground_duration_s"],
            rho=rho,
            airspeed_fallback=fallback,
        )


# =========================================================================== physics helpers
def level_flight_forces(
    mass_kg: np.ndarray, v_air: np.ndarray, rho: np.ndarray, drag_area: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Weight, drag, thrust ``T = sqrt(W^2 + D^2)`` and disc tilt ``sin a = D/T`` (level)."""
    w = mass_kg * G
    d = 0.5 * rho * drag_area * v_air**2
    t = np.hypot(w, d)
    return w, d, t, d / t


# =========================================================================== base class
class PeerModel(ABC):
    """Base class: published defaults in ``published``, current values in ``params``.

    Provenance, as data for the report's peer table: ``reference`` (keys of
    ``report/bibliography.yaml``), ``variant`` (which form is implemented; ``"published"`` unless
    a subclass offers others) and :meth:`provenance` (every published equation and constant the
    implementation uses, each with its :class:`Provenance`).
    """

    name: ClassVar[str]
    citation: ClassVar[str]
    reference: ClassVar[tuple[str, ...]]
    published: ClassVar[dict[str, float]]
    free_parameters: ClassVar[tuple[str, ...]]
    #: Provenance of the published form (subclasses with variants override :meth:`provenance`).
    PROVENANCE: ClassVar[tuple[Provenance, ...]]
    variant: str = "published"

    def __init__(self, vehicle: Vehicle | Mapping[str, Any] | None = None, **params: float) -> None:
        self.vehicle = as_vehicle(vehicle)
        unknown = sorted(set(params) - set(self.published))
        if unknown:
            raise ValueError(
                f"{self.name}: unknown parameter(s) {unknown}; known: {sorted(self.published)}"
            )
        self.params: dict[str, float] = {
            **self.published,
            **{k: float(v) for k, v in params.items()},
        }
        self.fitted = False

    # -- provenance
    def provenance(self) -> tuple[Provenance, ...]:
        """Equations and constants of the implemented variant with where they were checked."""
        return self.PROVENANCE

    def verdict(self) -> str:
        """The weakest status over :meth:`provenance` (a model is as strong as its weakest part)."""
        return weakest_status(self.provenance())

    # -- to implement
    @abstractmethod
    def _phase_energy_j(self, f: FlightFeatures, p: Mapping[str, float]) -> dict[str, np.ndarray]:
        """Energy per phase (J), keys among takeoff/cruise/landing/hover/ground/avionics."""

    @abstractmethod
    def _fit(self, f: FlightFeatures, y_wh: np.ndarray) -> dict[str, float]:
        """Return the fitted values of the free parameters."""

    # -- public API
    def breakdown(self, frame: pd.DataFrame) -> pd.DataFrame:
        """Energy per phase in Wh (columns ``<phase>_wh`` and ``energy_wh``), one row per flight."""
        f = FlightFeatures.from_frame(frame, self.vehicle)
        parts = self._phase_energy_j(f, self.params)
        out = pd.DataFrame({f"{k}_wh": v / J_PER_WH for k, v in parts.items()})
        out["energy_wh"] = out.sum(axis=1)
        out.index = frame.index
        return out

    def predict(self, frame: pd.DataFrame) -> np.ndarray:
        """Predicted flight energy in Wh, one value per row of ``frame``."""
        f = FlightFeatures.from_frame(frame, self.vehicle)
        return self._energy_wh(f, self.params)

    def fit(self, frame: pd.DataFrame, target: str = "energy_wh") -> PeerModel:
        """Fit the free parameters to the measured energies ``frame[target]`` (Wh); returns self."""
        if target not in frame.columns:
            raise ValueError(f"{self.name}.fit: frame lacks target column {target!r}")
        y = pd.to_numeric(frame[target], errors="coerce").to_numpy(float)
        if np.any(~np.isfinite(y)) or np.any(y <= 0):
            raise ValueError(f"{self.name}.fit: target {target!r} must be positive and finite")
        f = FlightFeatures.from_frame(frame, self.vehicle)
        self.params.update(self._fit(f, y))
        self.fitted = True
        return self

    def fitted_parameters(self) -> dict[str, float]:
        """The free parameters' current values."""
        return {k: self.params[k] for k in self.free_parameters}

    def _energy_wh(self, f: FlightFeatures, p: Mapping[str, float]) -> np.ndarray:
        parts = self._phase_energy_j(f, p)
        return np.sum(np.vstack(list(parts.values())), axis=0) / J_PER_WH

    @staticmethod
    def _nnls(x: np.ndarray, y: np.ndarray, what: str) -> np.ndarray:
        """Non-negative least squares ``min ||X theta - y||``, theta >= 0 (Lawson-Hanson)."""
        if np.linalg.matrix_rank(x) < x.shape[1]:
            raise ValueError(
                f"{what}: design matrix is rank deficient; the training flights "
                "cannot identify the free parameters"
            )
        theta, _ = optimize.nnls(x, y)
        return theta

    def __repr__(self) -> str:
        ps = ", ".join(f"{k}={v:.6g}" for k, v in self.params.items())
        return f"{type(self).__name__}({ps}, fitted={self.fitted})"
