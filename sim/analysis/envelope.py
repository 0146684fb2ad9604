"""The validated envelope: where the calibration data tested the model, and where a number lies.

A model result is evidence only where the model was tested against real data. The envelope is
the range of the operating conditions that the calibration flights covered, one range per
quantity (:data:`QUANTITIES`):

- ``airspeed_ms``: horizontal air-relative speed of the steady cruise legs (leg means), from
  hover (0) up;
- ``advance_ratio``: mu = V_inplane / (Omega R) at those legs (the model's rotor state at the
  measured airspeeds), from hover (0) up;
- ``disc_loading_n_m2``: weight / total rotor disc area (N/m^2) of the flights;
- ``hover_thrust_share``: weight / maximum total thrust of the flights;
- ``payload_fraction``: payload / take-off mass of the flights;
- ``wind_ms``: the flights' mean wind speed, from calm (0) up.

``airspeed_ms``, ``advance_ratio`` and ``wind_ms`` are bounded above only (hover and calm air
are the trivial ends and are in the data); the vehicle quantities are bounded on both sides.
An envelope belongs to a vehicle family (``vehicles``: the airframes that share the calibrated
rotors and body); a point of another vehicle is a transfer, i.e. an extrapolation whatever its
quantities.

:func:`classify` places one operating point (:func:`operating_point`) against the envelope:
``inside`` or ``extrapolated`` with what lies outside and by how much. The same envelope is a
table (``results/exp1/envelope.csv``, :meth:`Envelope.to_frame`) and a block of a calibrated
platform file (:meth:`Envelope.to_mapping`), so that the pipeline, the planner and users'
own calibrations classify their numbers the same way.

The envelope itself and :func:`classify` import nothing heavy (the planner reads and applies
an envelope before numpy's physics loads); pandas and the physics load in the functions that
compute operating points or tables.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from sim.physics.constants import ISA_SEA_LEVEL_DENSITY_KGM3, STANDARD_GRAVITY_MS2

if TYPE_CHECKING:  # pandas, numpy and the numba physics load where they are used
    import numpy as np
    import pandas as pd

__all__ = [
    "EVIDENCE_CLASSES",
    "QUANTITIES",
    "Envelope",
    "Evidence",
    "Excursion",
    "Quantity",
    "classify",
    "envelope_from_states",
    "operating_arrays",
    "operating_point",
    "operating_points",
]

EVIDENCE_CLASSES: tuple[str, ...] = ("inside", "extrapolated")


@dataclass(frozen=True)
class Quantity:
    """One envelope quantity: its name, unit, label, and whether it is bounded below."""

    name: str
    unit: str
    label: str
    description: str
    lower_bounded: bool
    short: str = ""


QUANTITIES: dict[str, Quantity] = {
    q.name: q
    for q in (
        Quantity(
            "airspeed_ms", "m/s", "airspeed",
            "horizontal air-relative speed of the steady cruise legs (leg means), from hover",
            False, "airspeed",
        ),
        Quantity(
            "advance_ratio", "-", "advance ratio mu",
            "V_inplane / (Omega R) of the rotors at those legs (model rotor state), from hover",
            False, "mu",
        ),
        Quantity(
            "disc_loading_n_m2", "N/m^2", "disc loading",
            "weight / total rotor disc area of the flights", True, "disc loading",
        ),
        Quantity(
            "hover_thrust_share", "-", "hover thrust share",
            "weight / maximum total thrust of the flights", True, "thrust share",
        ),
        Quantity(
            "payload_fraction", "-", "payload fraction",
            "payload / take-off mass of the flights", True, "payload fraction",
        ),
        Quantity("wind_ms", "m/s", "wind", "mean wind speed of the flights, from calm", False,
                 "wind"),
    )
}  # fmt: skip

# relative slack on a bound, so that a value equal to a bound up to rounding is inside
_REL_TOL = 1e-6


@dataclass(frozen=True)
class Excursion:
    """One quantity outside the envelope: its value, the bound it crosses and their ratio."""

    quantity: str
    value: float
    bound: float
    side: str  # "above" or "below"

    @property
    def ratio(self) -> float:
        """value / bound (> 1 above the upper bound, < 1 below the lower one)."""
        return self.value / self.bound if self.bound != 0 else math.inf

    def text(self) -> str:
        """E.g. ``airspeed 16 m/s > 11.2 (x1.43)``; above a bound of 0 (e.g. no flight carried a
        payload): ``payload fraction 0.182 > 0 (none in the data)``."""
        q = QUANTITIES[self.quantity]
        unit = "" if q.unit == "-" else f" {q.unit}"
        op = ">" if self.side == "above" else "<"
        by = f"x{self.ratio:.2f}" if math.isfinite(self.ratio) else "none in the data"
        return f"{q.label} {_g(self.value)}{unit} {op} {_g(self.bound)} ({by})"


@dataclass(frozen=True)
class Evidence:
    """The evidence class of one number: ``inside`` or ``extrapolated`` (and why)."""

    excursions: tuple[Excursion, ...] = ()
    transfer_from: str = ""  # the calibrated vehicle, when the point is another vehicle's

    @property
    def kind(self) -> str:
        """``inside`` or ``extrapolated``."""
        return "extrapolated" if (self.excursions or self.transfer_from) else "inside"

    @property
    def outside(self) -> tuple[str, ...]:
        """Names of the quantities outside the envelope (``vehicle`` for a transfer)."""
        names = tuple(e.quantity for e in self.excursions)
        return (("vehicle",) if self.transfer_from else ()) + names

    def detail(self) -> str:
        """What lies outside and by how much; empty when inside."""
        parts = [f"transferred from {self.transfer_from}"] if self.transfer_from else []
        return "; ".join(parts + [e.text() for e in self.excursions])

    def short(self) -> str:
        """A compact form for table cells: ``transfer; airspeed x1.41; mu x1.43``."""
        parts = ["transfer"] if self.transfer_from else []
        for e in self.excursions:
            by = f"x{e.ratio:.2f}" if math.isfinite(e.ratio) else "none in the data"
            parts.append(f"{QUANTITIES[e.quantity].short} {by}")
        return "; ".join(parts)

    def as_columns(self) -> dict[str, str]:
        """``{evidence, evidence_detail}`` for a result table row."""
        return {"evidence": self.kind, "evidence_detail": self.detail()}


def _g(x: float) -> str:
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"


@dataclass(frozen=True)
class Envelope:
    """Ranges of the calibration data per quantity, for a family of vehicles."""

    vehicle: str
    ranges: Mapping[str, tuple[float, float]]
    vehicles: tuple[str, ...] = ()
    source: str = ""
    counts: Mapping[str, int] = field(default_factory=dict, compare=False)
    observed: Mapping[str, tuple[float, float]] = field(default_factory=dict, compare=False)
    upper_quantile: float = field(default=1.0, compare=False)

    def __post_init__(self) -> None:
        others = tuple(dict.fromkeys(v for v in self.vehicles if v and v != self.vehicle))
        object.__setattr__(self, "vehicles", others)
        unknown = sorted(set(self.ranges) - set(QUANTITIES))
        if unknown:
            raise ValueError(f"envelope: unknown quantities {unknown}; known {list(QUANTITIES)}")
        for k, (lo, hi) in self.ranges.items():
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise ValueError(f"envelope: {k} range must be finite with min <= max, got "
                                 f"[{lo}, {hi}]")  # fmt: skip

    @property
    def family(self) -> tuple[str, ...]:
        """The calibrated vehicle and the airframes that share its rotors and body."""
        return (self.vehicle, *self.vehicles)

    # ----- serialisation ----------------------------------------------------------------------
    def to_frame(self) -> pd.DataFrame:
        """One row per quantity: ``quantity, unit, min, max`` (the range used), ``lower_bounded,
        n, observed_min, observed_max, upper_bound`` (``max`` or the quantile that set ``max``),
        ``description, vehicle, vehicles, source``."""
        import pandas as pd

        rows = []
        for k, q in QUANTITIES.items():
            if k not in self.ranges:
                continue
            lo, hi = self.ranges[k]
            obs = self.observed.get(k, (math.nan, math.nan))
            rows.append({
                "quantity": k, "unit": q.unit, "min": lo, "max": hi,
                "lower_bounded": q.lower_bounded, "n": int(self.counts.get(k, 0)),
                "observed_min": obs[0], "observed_max": obs[1],
                "upper_bound": "max" if q.lower_bounded else f"q{100 * self.upper_quantile:g}",
                "description": q.description, "vehicle": self.vehicle,
                "vehicles": ";".join(self.family), "source": self.source,
            })  # fmt: skip
        return pd.DataFrame(rows)

    @classmethod
    def from_frame(cls, df: pd.DataFrame) -> Envelope:
        """The inverse of :meth:`to_frame`."""
        need = {"quantity", "min", "max", "vehicle"}
        missing = sorted(need - set(df.columns))
        if missing or df.empty:
            raise ValueError(f"envelope table: missing columns {missing} or no rows")
        first = df.iloc[0]
        listed = str(first.get("vehicles", "") or "") if "vehicles" in df else ""
        return cls(
            vehicle=str(first["vehicle"]),
            ranges={str(r.quantity): (float(r.min), float(r.max)) for r in df.itertuples()},
            vehicles=tuple(v for v in listed.split(";") if v),
            source=str(first.get("source", "") or ""),
            counts=({str(r.quantity): int(r.n) for r in df.itertuples()} if "n" in df else {}),
        )

    def to_mapping(self) -> dict[str, Any]:
        """The ``envelope:`` block of a calibrated platform file (plain YAML types)."""
        return {
            "vehicle": self.vehicle,
            "vehicles": list(self.family),
            "source": self.source,
            "quantities": {
                k: {"min": float(lo), "max": float(hi)} for k, (lo, hi) in self.ranges.items()
            },
        }

    @classmethod
    def from_mapping(cls, block: Mapping[str, Any]) -> Envelope:
        """The inverse of :meth:`to_mapping`; raises ``ValueError`` naming a malformed entry."""
        if not isinstance(block, Mapping) or "vehicle" not in block:
            raise ValueError("envelope: a mapping with 'vehicle' and 'quantities' is required")
        qs = block.get("quantities") or {}
        if not isinstance(qs, Mapping):
            raise ValueError("envelope.quantities must be a mapping of {min, max}")
        ranges = {}
        for k, v in qs.items():
            try:
                ranges[str(k)] = (float(v["min"]), float(v["max"]))
            except (TypeError, KeyError, ValueError) as exc:
                raise ValueError(f"envelope.quantities.{k} must be {{min, max}} numbers") from exc
        return cls(
            vehicle=str(block["vehicle"]),
            ranges=ranges,
            vehicles=tuple(str(v) for v in block.get("vehicles") or ()),
            source=str(block.get("source", "")),
        )


def classify(
    envelope: Envelope, point: Mapping[str, float], vehicle: str | None = None
) -> Evidence:
    """The evidence class of one operating point (quantity -> value; missing ones ignored).

    ``vehicle``: the platform the point belongs to; outside the envelope's family it is a
    transfer (``Evidence.transfer_from``). NaN values are ignored (not computable, e.g. a
    failed trim): the caller reports those points as failed, not as evidence.
    """
    out = []
    for k, (lo, hi) in envelope.ranges.items():
        v = point.get(k)
        if v is None or not math.isfinite(float(v)):
            continue
        v = float(v)
        tol = _REL_TOL * max(abs(lo), abs(hi), 1e-12)
        if v > hi + tol:
            out.append(Excursion(k, v, hi, "above"))
        elif QUANTITIES[k].lower_bounded and v < lo - tol:
            out.append(Excursion(k, v, lo, "below"))
    transfer = ""
    if vehicle is not None and vehicle not in envelope.family:
        transfer = envelope.vehicle
    return Evidence(excursions=tuple(out), transfer_from=transfer)


def _rotor_state(spec, force, v_air, rho) -> tuple[np.ndarray, np.ndarray]:
    """(thrust per rotor, advance ratio) of the quasi-steady balance (arrays)."""
    import numpy as np

    from sim.physics.aero import tip_speed_from_thrust
    from sim.physics.quasi_steady import quasi_steady

    q = quasi_steady(spec, force, v_air, rho)
    t_rot = q.thrust_n / spec.n_rotors
    tip = tip_speed_from_thrust(t_rot, rho, spec.disc_area_per_rotor_m2,
                                spec.rotor.thrust_coefficient)  # fmt: skip
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = np.where(tip > 0, q.v_inplane_ms / tip, 0.0)
    return t_rot, mu


def operating_arrays(
    spec,
    payload_kg: Sequence[float] | np.ndarray,
    airspeed_ms: Sequence[float] | np.ndarray,
    wind_ms: Sequence[float] | np.ndarray | float = 0.0,
    rho: Sequence[float] | np.ndarray | float = ISA_SEA_LEVEL_DENSITY_KGM3,
    package_drag_area_m2: float = 0.0,
) -> dict[str, np.ndarray]:
    """Envelope quantities of level flight of ``spec`` (arrays broadcast together), as
    arrays by quantity name (:func:`operating_points` as a table).

    The advance ratio is that of the quasi-steady level trim at the airspeed (the same balance
    as :func:`sim.physics.quasi_steady.trim_power`, elementwise).
    """
    import numpy as np

    from sim.physics.quasi_steady import required_rotor_force

    pay, v, w, r = np.broadcast_arrays(
        np.asarray(payload_kg, float), np.asarray(airspeed_ms, float),
        np.asarray(wind_ms, float), np.asarray(rho, float),
    )  # fmt: skip
    pay, v, w, r = (np.atleast_1d(a).astype(float) for a in (pay, v, w, r))
    mass = spec.mass_kg + pay
    weight = mass * STANDARD_GRAVITY_MS2
    vair = np.stack([v, 0.0 * v, 0.0 * v], axis=-1)
    parcel = np.where(pay > 0, package_drag_area_m2, 0.0)
    force = required_rotor_force(spec, pay, 0.0, vair, r, parcel)
    _, mu = _rotor_state(spec, force, vair, r)
    return {
        "airspeed_ms": v,
        "advance_ratio": mu,
        "disc_loading_n_m2": weight / spec.disc_area_m2,
        "hover_thrust_share": weight / spec.max_total_thrust_n,
        "payload_fraction": pay / mass,
        "wind_ms": w,
    }


def operating_points(
    spec,
    payload_kg: Sequence[float] | np.ndarray,
    airspeed_ms: Sequence[float] | np.ndarray,
    wind_ms: Sequence[float] | np.ndarray | float = 0.0,
    rho: Sequence[float] | np.ndarray | float = ISA_SEA_LEVEL_DENSITY_KGM3,
    package_drag_area_m2: float = 0.0,
) -> pd.DataFrame:
    """:func:`operating_arrays` as a table, one row per condition."""
    import pandas as pd

    return pd.DataFrame(
        operating_arrays(spec, payload_kg, airspeed_ms, wind_ms, rho, package_drag_area_m2)
    )


def operating_point(
    spec,
    payload_kg: float,
    airspeed_ms: float,
    wind_ms: float = 0.0,
    rho: float = ISA_SEA_LEVEL_DENSITY_KGM3,
    package_drag_area_m2: float = 0.0,
) -> dict[str, float]:
    """:func:`operating_points` of one condition, as a dict."""
    arr = operating_arrays(spec, [payload_kg], [airspeed_ms], wind_ms, rho, package_drag_area_m2)
    return {k: float(v[0]) for k, v in arr.items()}


def envelope_from_states(
    spec,
    states: pd.DataFrame,
    flight_wind_ms: Mapping[int, float],
    source: str,
    vehicles: Iterable[str] = (),
    package_drag_area_m2: float = 0.0,
    upper_quantile: float = 0.95,
) -> Envelope:
    """The envelope of calibration states (:func:`sim.experiments.exp1.states.measured_states`,
    concatenated with a ``flight`` column and, optionally, ``steady`` and ``leg``).

    ``spec`` is the calibrated vehicle (its rotor state gives the advance ratio at the measured
    states); ``flight_wind_ms`` the mean wind speed per flight. Airspeed and advance ratio are
    ranged over the means of the steady cruise legs (all states where no leg is marked steady,
    e.g. hover-only logs), up to their ``upper_quantile`` (as the wind over the flights): the
    fastest single leg, often one leg into the wind, is recorded (``observed``) but does not
    set the bound. The vehicle quantities are ranged over the flights, min to max.

    Raises:
        ValueError: no states, or a missing column (named).
    """
    import numpy as np
    import pandas as pd

    from sim.physics.quasi_steady import required_rotor_force

    need = {"flight", "payload_kg", "rho", "vax", "vay", "vaz", "ax", "ay", "az"}
    missing = sorted(need - set(states.columns))
    if missing:
        raise ValueError(f"envelope: states lack column(s) {missing}")
    if states.empty:
        raise ValueError("envelope: no states")
    st = states.reset_index(drop=True)
    pay = st["payload_kg"].to_numpy(float)
    rho = st["rho"].to_numpy(float)
    v = st[["vax", "vay", "vaz"]].to_numpy(float)
    acc = st[["ax", "ay", "az"]].to_numpy(float)
    parcel = np.where(pay > 0, package_drag_area_m2, 0.0)
    force = required_rotor_force(spec, pay, acc, v, rho, parcel)
    _, mu = _rotor_state(spec, force, v, rho)
    st = st.assign(_vh=np.hypot(v[:, 0], v[:, 1]), _mu=mu)
    steady = st["steady"].astype(bool) if "steady" in st else pd.Series(False, index=st.index)
    if steady.any():
        key = ["flight", "leg"] if "leg" in st else ["flight"]
        legs = st[steady].groupby(key)[["_vh", "_mu"]].mean()
    else:
        legs = st.groupby("flight")[["_vh", "_mu"]].mean()
    per_flight = st.groupby("flight")["payload_kg"].first()
    fl_pay = per_flight.to_numpy(float)
    fl_mass = spec.mass_kg + fl_pay
    weight = fl_mass * STANDARD_GRAVITY_MS2
    winds = np.array([float(flight_wind_ms.get(int(f), math.nan)) for f in per_flight.index])
    winds = winds[np.isfinite(winds)]
    values = {
        "airspeed_ms": legs["_vh"].to_numpy(float),
        "advance_ratio": legs["_mu"].to_numpy(float),
        "disc_loading_n_m2": weight / spec.disc_area_m2,
        "hover_thrust_share": weight / spec.max_total_thrust_n,
        "payload_fraction": fl_pay / fl_mass,
        "wind_ms": winds,
    }
    ranges, counts, observed = {}, {}, {}
    for k, arr in values.items():
        arr = arr[np.isfinite(arr)]
        if len(arr) == 0:
            continue
        if QUANTITIES[k].lower_bounded:
            ranges[k] = (float(arr.min()), float(arr.max()))
        else:
            # bounded above by a high quantile of the legs (flights), not by the single fastest:
            # one leg into the wind is not the evidence a range of conditions is
            ranges[k] = (0.0, float(np.quantile(arr, upper_quantile)))
        counts[k] = len(arr)
        observed[k] = (float(arr.min()), float(arr.max()))
    return Envelope(
        vehicle=spec.name, ranges=ranges, vehicles=tuple(vehicles), source=source, counts=counts,
        observed=observed, upper_quantile=upper_quantile,
    )  # fmt: skip
