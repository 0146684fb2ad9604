"""Platform specifications loaded from ``sim/vehicle/platforms/<name>.yaml``.

Every numeric value in a platform file is written as ``{value: ..., source: "..."}`` so that each
number carries its provenance (a public specification, the paper, or an explicitly marked
engineering estimate). Files are validated against ``sim/vehicle/platforms/platform.schema.json``;
any malformed, missing or mistyped value raises :class:`PlatformError` naming file and field.

Frames and conventions (SI units throughout):

- Body frame FLU: x forward, y left, z up (z is the thrust axis of every rotor).
- Rotor ``i`` (0-based) sits at azimuth ``rotor_azimuth_offset_deg + i * 360/n`` measured
  counter-clockwise from +x (seen from above), at radius ``arm_length_m`` and height
  ``rotor_height_m`` above the centre of mass.
- ``rotor_spin[i] = +1`` means the rotor turns counter-clockwise seen from above; its aerodynamic
  reaction torque on the body is then negative about +z (clockwise). Spins alternate around the
  ring (+1, -1, +1, ...), which balances yaw torque for the flat quad/hex/octo layouts used here.
- Payload is a point mass at the centre of mass: it adds to the mass but not to the inertia
  tensor (a small package hung close under the CoM; the error is second order in its offset).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import itertools
import json
import math
import os
import pathlib
import re
import types
import typing
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.yamlio import YamlFileError, read_yaml

if TYPE_CHECKING:
    import jsonschema

__all__ = [
    "STANDARD_GRAVITY_MS2",
    "BatterySpec",
    "MotorSpec",
    "PaperParams",
    "PlatformError",
    "PlatformSpec",
    "RotorAeroSpec",
    "add_platform_dir",
    "available_platforms",
    "is_platform_name",
    "load_platform",
    "platform_mapping",
]


PLATFORM_DIR = pathlib.Path(__file__).resolve().parent / "platforms"
SCHEMA_PATH = PLATFORM_DIR / "platform.schema.json"


class PlatformError(ValueError):
    """A platform name is unknown or its YAML file is malformed."""


@dataclass(frozen=True)
class RotorAeroSpec:
    """Blade-element / momentum parameters of one rotor (all rotors identical).

    ``thrust_coefficient`` uses the rotorcraft convention C_T = T / (rho A (Omega R)^2)
    (Leishman, Principles of Helicopter Aerodynamics, 2nd ed., ch. 2); the rotor speed follows
    from the thrust through this constant C_T. ``profile_k`` is K in the profile power
    (1 + K mu^2) including the H-force's work (see :data:`sim.physics.aero.H_FORCE_PROFILE_K`).
    ``rotor_drag_coefficient`` c_rd: rotor drag H = c_rd T mu against the in-plane airflow
    (:func:`sim.physics.aero.inplane_force_coefficient`). ``wake_interference``: strength of the
    extra inflow a rotor meets in the wake of the rotors upstream of it
    (:func:`sim.physics.aero.wake_interference_velocity`, 0..2). ``induced_mu_slope`` a: an
    alternative physics choice, an induced-power factor kappa (1 + a mu) growing with advance
    ratio (used for the model-form spread; 0 in the primary model).
    """

    thrust_coefficient: float
    solidity: float
    blade_cd0: float
    induced_power_factor: float
    profile_k: float
    rotor_drag_coefficient: float = 0.0
    wake_interference: float = 0.0
    induced_mu_slope: float = 0.0


@dataclass(frozen=True)
class MotorSpec:
    """Brushless DC motor (Kv, winding resistance, no-load current) and ESC efficiency."""

    kv_rpm_per_v: float
    resistance_ohm: float
    no_load_current_a: float
    esc_efficiency: float

    @property
    def kv_si(self) -> float:
        """Speed constant in (rad/s)/V; its inverse is the torque constant in N m/A."""
        return self.kv_rpm_per_v * 2.0 * math.pi / 60.0


@dataclass(frozen=True)
class BatterySpec:
    """Thevenin LiPo pack: OCV(SoC) per cell, R0, one RC pair, temperature effects.

    Resistances are for the whole pack at the reference temperature. Temperature effects:
    capacity factor ``1 + capacity_temp_coeff_per_k * (T - T_ref)`` clipped to
    ``[capacity_factor_min, capacity_factor_max]``; resistances scale with the Arrhenius factor
    ``exp(resistance_activation_k * (1/T - 1/T_ref))`` (T in kelvin).
    """

    cells_series: int
    capacity_ah: float
    r0_ohm: float
    r1_ohm: float
    c1_farad: float
    cutoff_v_per_cell: float
    ocv_soc: tuple[float, ...]
    ocv_v_per_cell: tuple[float, ...]
    reference_temperature_c: float
    capacity_temp_coeff_per_k: float
    capacity_factor_min: float
    capacity_factor_max: float
    resistance_activation_k: float
    mass_kg: float
    rated_energy_wh: float = 0.0

    @property
    def nominal_voltage_v(self) -> float:
        """Pack OCV at 50 % state of charge."""
        return self.cells_series * _interp(0.5, self.ocv_soc, self.ocv_v_per_cell)

    @property
    def energy_wh(self) -> float:
        """Nominal stored energy: capacity times the mean OCV over 0..100 % SoC (trapezoid)."""
        s, v = self.ocv_soc, self.ocv_v_per_cell
        mean_v = sum(0.5 * (v[i] + v[i + 1]) * (s[i + 1] - s[i]) for i in range(len(s) - 1))
        return self.capacity_ah * self.cells_series * mean_v


@dataclass(frozen=True)
class PaperParams:
    """Choi (2026) sec. 2.2 parameters of Eqs. (3)-(9) for one platform."""

    mass_kg: float
    drag_coefficient: float
    frontal_area_m2: float
    disc_area_m2: float
    eta_motor: float
    eta_esc: float
    eta_prop_8ms: float
    eta_prop_16ms: float
    battery_loss_factor: float
    payloads_kg: tuple[float, ...]


@dataclass(frozen=True)
class PlatformSpec:
    """Physical description of one multirotor (see module docstring for frames)."""

    name: str
    description: str
    mass_kg: float
    n_rotors: int
    arm_length_m: float
    rotor_radius_m: float
    rotor_height_m: float
    rotor_azimuth_offset_deg: float
    inertia_kgm2: tuple[float, float, float]
    max_thrust_per_rotor_n: float
    motor_time_constant_s: float
    drag_coefficient: float
    frontal_area_m2: float
    max_tilt_deg: float
    max_hover_thrust_share: float
    avionics_power_w: float
    rotor: RotorAeroSpec
    motor: MotorSpec
    battery: BatterySpec
    paper: PaperParams | None
    sources: dict[str, str] = field(default_factory=dict)
    notes: str = ""

    # ----- derived geometry -------------------------------------------------------------------
    @property
    def disc_area_per_rotor_m2(self) -> float:
        """Disc area of one rotor, pi R^2."""
        return math.pi * self.rotor_radius_m**2

    @property
    def disc_area_m2(self) -> float:
        """Total disc area of all rotors, n pi R^2."""
        return self.n_rotors * self.disc_area_per_rotor_m2

    @property
    def rotor_positions_m(self) -> tuple[tuple[float, float, float], ...]:
        """Rotor hub positions in the body frame (FLU), relative to the centre of mass."""
        out = []
        for i in range(self.n_rotors):
            a = math.radians(self.rotor_azimuth_offset_deg + 360.0 * i / self.n_rotors)
            out.append(
                (
                    self.arm_length_m * math.cos(a),
                    self.arm_length_m * math.sin(a),
                    self.rotor_height_m,
                )
            )
        return tuple(out)

    @property
    def rotor_xy(self) -> tuple[tuple[float, float], ...]:
        """Rotor hub positions projected on the body x-y plane (m)."""
        return tuple((x, y) for x, y, _ in self.rotor_positions_m)

    @property
    def rotor_spin(self) -> tuple[int, ...]:
        """+1 = counter-clockwise seen from above (reaction torque on body is -z); alternating."""
        return tuple(1 if i % 2 == 0 else -1 for i in range(self.n_rotors))

    @property
    def yaw_torque_per_thrust_m(self) -> float:
        """Rotor reaction torque per unit thrust Q/T (m), from momentum + blade-element theory.

        With a constant thrust coefficient, hover shaft power per rotor is
        P = kappa T v_h + sigma Cd0/8 rho A (Omega R)^3, and Q = P/Omega, so
        Q/T = R (kappa sqrt(C_T/2) + sigma Cd0 / (8 C_T)), independent of thrust and density.
        """
        r = self.rotor
        return self.rotor_radius_m * (
            r.induced_power_factor * math.sqrt(r.thrust_coefficient / 2.0)
            + r.solidity * r.blade_cd0 / (8.0 * r.thrust_coefficient)
        )

    # ----- mass properties and feasibility ----------------------------------------------------
    def total_mass(self, payload_kg: float = 0.0) -> float:
        """Take-off mass with payload (kg); payload is a point mass at the CoM."""
        if not math.isfinite(payload_kg) or payload_kg < 0.0:
            raise ValueError(f"payload_kg must be a finite non-negative number, got {payload_kg!r}")
        return self.mass_kg + payload_kg

    @property
    def max_total_thrust_n(self) -> float:
        """Sum of the rotors' maximum thrust (N)."""
        return self.n_rotors * self.max_thrust_per_rotor_n

    @property
    def max_payload_kg(self) -> float:
        """Largest payload whose hover needs at most ``max_hover_thrust_share`` of max thrust."""
        m = self.max_hover_thrust_share * self.max_total_thrust_n / STANDARD_GRAVITY_MS2
        return max(0.0, m - self.mass_kg)

    def hover_thrust_share(self, payload_kg: float = 0.0) -> float:
        """Fraction of maximum total thrust needed to hover with ``payload_kg``."""
        return self.total_mass(payload_kg) * STANDARD_GRAVITY_MS2 / self.max_total_thrust_n

    def is_feasible(self, payload_kg: float = 0.0) -> bool:
        """True when hover needs no more than ``max_hover_thrust_share`` of max thrust."""
        return self.hover_thrust_share(payload_kg) <= self.max_hover_thrust_share + 1e-12


# ---------------------------------------------------------------------------------------------
# loading
# ---------------------------------------------------------------------------------------------


def _interp(x: float, xs: tuple[float, ...], ys: tuple[float, ...]) -> float:
    """Piecewise-linear interpolation with end clamping (xs strictly increasing)."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    lo, hi = 0, len(xs) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    t = (x - xs[lo]) / (xs[hi] - xs[lo])
    return ys[lo] + t * (ys[hi] - ys[lo])


def available_platforms() -> list[str]:
    """Names (file stems) of the platform YAML files shipped in ``sim/vehicle/platforms``."""
    return sorted(p.stem for p in PLATFORM_DIR.glob("*.yaml"))


@functools.cache
def _validator() -> Any:
    import jsonschema  # ~0.05 s to import: only when a file is not known to be valid

    with SCHEMA_PATH.open(encoding="utf-8") as fh:
        return jsonschema.Draft202012Validator(json.load(fh))


def _valid_stamp(raw: dict[str, Any]) -> pathlib.Path | None:
    """Where a platform mapping that passed the schema is remembered: one empty file named by
    the SHA-256 of the schema and the mapping, under the user's cache folder (``None`` when
    there is no home); a mapping found there is not validated again."""
    base = os.environ.get("XDG_CACHE_HOME") or (
        os.path.join(os.path.expanduser("~"), ".cache") if os.path.expanduser("~") != "~" else ""
    )
    if not base:
        return None
    h = hashlib.sha256(SCHEMA_PATH.read_bytes())
    h.update(json.dumps(raw, sort_keys=True, default=repr).encode())
    return pathlib.Path(base) / "uav-energy" / "valid-platforms" / h.hexdigest()


def _schema_errors(raw: dict[str, Any]) -> list[Any]:
    """The schema's errors of a platform mapping (none for one validated before)."""
    stamp = _valid_stamp(raw)
    if stamp is not None and stamp.exists():
        return []
    errors = sorted(_validator().iter_errors(raw), key=lambda e: list(map(str, e.absolute_path)))
    if not errors and stamp is not None:
        try:
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.touch()
        except OSError:  # a read-only cache: validate every time
            pass
    return errors


# the OCV table's stored energy must match the pack's rated energy within this fraction
_RATED_ENERGY_TOLERANCE = 0.01
#: Adjacent rotor discs (hubs ``2 L sin(pi/n)`` apart on the ring) may overlap by at most this
#: fraction of a rotor diameter: a few per cent covers rounded published dimensions and the
#: small overlaps real frames accept with staggered rotor heights. A file that needs more (a
#: paper's disc area on another airframe's arms) says so with ``disc_overlap_allowance``.
DISC_OVERLAP_TOLERANCE = 0.05
_NAME = re.compile(r"^[a-z0-9_]+$")
# longest chain of ``extends:`` (a platform file building on another)
_MAX_EXTENDS_DEPTH = 8

# parsed specs keyed by (resolved path, mtime_ns, size): loading validates with jsonschema,
# which costs ~15 ms; callers such as the runner may load the same platform many times.
_CACHE: dict[tuple[str, int, int], tuple[PlatformSpec, tuple]] = {}


def is_platform_name(text: str) -> bool:
    """True when ``text`` can be a platform name (``[a-z0-9_]+``); anything else is a path."""
    return bool(_NAME.match(text))


#: Further folders searched for platform names after PLATFORM_DIR (e.g. the pipeline's generated
#: realistic parameter sets, RESOURCES/platforms); see :func:`add_platform_dir`.
EXTRA_PLATFORM_DIRS: list[pathlib.Path] = []


def add_platform_dir(path: str | pathlib.Path) -> None:
    """Search ``path`` for platform names too (after the shipped platforms)."""
    p = pathlib.Path(path)
    if p not in EXTRA_PLATFORM_DIRS:
        EXTRA_PLATFORM_DIRS.append(p)


def _resolve(name_or_path: str | pathlib.Path) -> pathlib.Path:
    """A :class:`pathlib.Path` is always a file; a string is a name when it looks like one
    (:func:`is_platform_name`), otherwise a file (``x.bin`` is a file, not a name)."""
    p = pathlib.Path(name_or_path)
    if isinstance(name_or_path, pathlib.PurePath) or not is_platform_name(str(name_or_path)):
        if not p.is_file():
            raise PlatformError(f"platform file {p} does not exist")
        return p
    cand = PLATFORM_DIR / f"{p.name}.yaml"
    for d in EXTRA_PLATFORM_DIRS:
        if not cand.is_file():
            cand = d / f"{p.name}.yaml"
    if not cand.is_file():
        raise PlatformError(
            f"unknown platform {str(name_or_path)!r}; known platforms: "
            + ", ".join(available_platforms())
        )
    return cand


def _v(d: dict[str, Any], key: str) -> Any:
    return d[key]["value"]


def _src(prefix: str, d: dict[str, Any], sources: dict[str, str]) -> None:
    for k, v in d.items():
        if isinstance(v, dict) and "source" in v and "value" in v:
            sources[f"{prefix}{k}"] = v["source"]
        elif isinstance(v, dict):
            _src(f"{prefix}{k}.", v, sources)


def _check_finite(path: pathlib.Path, node: Any, where: str = "") -> None:
    """Every number finite: JSON schema's ``type: number`` and its bounds let NaN through
    (every comparison with NaN is false), and YAML reads ``.nan`` / ``.inf`` as floats."""
    if isinstance(node, dict):
        for k, v in node.items():
            _check_finite(path, v, f"{where}.{k}" if where else str(k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _check_finite(path, v, f"{where}[{i}]")
    elif isinstance(node, float) and not math.isfinite(node):
        field_name = where.replace(".value[", "[").removesuffix(".value")
        raise PlatformError(f"{path}: field {field_name}: {node!r} is not a finite number")


def _check_geometry(path: pathlib.Path, raw: dict[str, Any]) -> None:
    """Adjacent rotor discs may not overlap by more than the tolerance (or the file's own,
    documented ``disc_overlap_allowance``); the pack is part of the take-off mass."""
    n, arm, radius = _v(raw, "n_rotors"), _v(raw, "arm_length_m"), _v(raw, "rotor_radius_m")
    spacing = 2.0 * arm * math.sin(math.pi / n)
    overlap = 2.0 * radius - spacing
    allowed = raw["disc_overlap_allowance"]["value"] if "disc_overlap_allowance" in raw else None
    tol = DISC_OVERLAP_TOLERANCE if allowed is None else allowed
    if overlap > tol * 2.0 * radius + 1e-12:
        how = (
            f"the file's disc_overlap_allowance {allowed:g}"
            if allowed is not None
            else f"the tolerance of {100 * DISC_OVERLAP_TOLERANCE:g} % (DISC_OVERLAP_TOLERANCE)"
        )
        raise PlatformError(
            f"{path}: fields n_rotors={n}, arm_length_m={arm:g}, rotor_radius_m={radius:g}: "
            f"adjacent hubs are {spacing:.3f} m apart, so the {2 * radius:.3f} m discs overlap "
            f"by {overlap:.3f} m ({100 * overlap / (2 * radius):.0f} % of a diameter), beyond "
            f"{how}: shorten the rotors, lengthen the arms, or document an exception with "
            "disc_overlap_allowance"
        )
    if _v(raw["battery"], "mass_kg") >= _v(raw, "mass_kg"):
        raise PlatformError(
            f"{path}: field battery.mass_kg={_v(raw['battery'], 'mass_kg'):g} must be below "
            f"mass_kg={_v(raw, 'mass_kg'):g} (the take-off mass includes the pack)"
        )


def _check_semantics(path: pathlib.Path, raw: dict[str, Any]) -> None:
    """Cross-field checks that JSON schema cannot express."""
    _check_geometry(path, raw)
    bat = raw["battery"]
    soc = _v(bat, "ocv_soc")
    ocv = _v(bat, "ocv_v_per_cell")
    if len(soc) != len(ocv):
        raise PlatformError(
            f"{path}: field battery.ocv_soc has {len(soc)} entries but battery.ocv_v_per_cell "
            f"has {len(ocv)}"
        )
    if any(b <= a for a, b in itertools.pairwise(soc)) or soc[0] != 0.0 or soc[-1] != 1.0:
        raise PlatformError(f"{path}: field battery.ocv_soc must increase strictly from 0.0 to 1.0")
    if any(b < a for a, b in itertools.pairwise(ocv)):
        raise PlatformError(f"{path}: field battery.ocv_v_per_cell must be non-decreasing")
    cutoff = _v(bat, "cutoff_v_per_cell")
    if not ocv[0] <= cutoff < ocv[-1]:
        raise PlatformError(
            f"{path}: field battery.cutoff_v_per_cell={cutoff} must lie in the OCV table's range "
            f"[{ocv[0]}, {ocv[-1]})"
        )
    if _v(bat, "capacity_factor_min") > _v(bat, "capacity_factor_max"):
        raise PlatformError(
            f"{path}: field battery.capacity_factor_min exceeds battery.capacity_factor_max"
        )
    rated = _v(bat, "rated_energy_wh")
    stored = (
        _v(bat, "capacity_ah")
        * _v(bat, "cells_series")
        * sum(0.5 * (ocv[i] + ocv[i + 1]) * (soc[i + 1] - soc[i]) for i in range(len(soc) - 1))
    )
    if abs(stored / rated - 1.0) > _RATED_ENERGY_TOLERANCE:
        raise PlatformError(
            f"{path}: the OCV table stores {stored:.2f} Wh (capacity x cells x mean OCV) but "
            f"field battery.rated_energy_wh is {rated:g} Wh (tolerance "
            f"{100 * _RATED_ENERGY_TOLERANCE:g} %): rescale the OCV table or correct the rating"
        )
    if raw["name"] != path.stem:
        raise PlatformError(f"{path}: field name must be the file stem {path.stem!r}")


def _schema_message(e: jsonschema.ValidationError) -> str:
    """The schema error without any text of the file: numbers are named (they are what a bound
    is about), strings and structures only by their type; an unexpected key gets a "did you
    mean" when it is a near miss of an allowed one (:func:`sim.infiles.hint`)."""
    from sim.infiles import hint

    inst = e.instance
    if e.validator == "additionalProperties" and isinstance(inst, dict):
        allowed = list((e.schema.get("properties") or {}).keys())
        extra = [k for k in inst if k not in allowed]
        hints = "".join(dict.fromkeys(hint(str(k), allowed) for k in extra))
        return f"{len(extra)} unexpected key(s){hints}; allowed: {', '.join(allowed)}"
    if e.validator == "required" and isinstance(e.validator_value, list):
        missing = [k for k in e.validator_value if isinstance(inst, dict) and k not in inst]
        return f"missing required key(s) {', '.join(map(repr, missing))}"
    if isinstance(inst, bool) or inst is None or not isinstance(inst, int | float):
        kind = {str: "a string", dict: "a mapping", list: "a list", bool: "a boolean",
                type(None): "an empty value"}.get(type(inst), "a value")  # fmt: skip
        return (
            e.message.replace(repr(inst), kind)
            if repr(inst) in e.message
            else (f"{kind} that fails the schema's {e.validator!r} rule")
        )
    return e.message


def load_platform(name_or_path: str | pathlib.Path) -> PlatformSpec:
    """Load and validate a platform by name (file stem in ``sim/vehicle/platforms``) or path.

    A file may start from another with ``extends: <name>`` and override any of its values
    (nested sections merge key by key). Results are cached per file and the files it extends
    (path, modification time, size); the returned spec is frozen and shared between callers.

    Raises:
        PlatformError: unknown name (the message lists the known ones), unreadable or malformed
            YAML, or a missing / mistyped / out-of-range field (the message names file and field).
    """
    path = _resolve(name_or_path)
    key = _stat_key(path)
    cached = _CACHE.get(key)
    if cached is not None and all(_stat_key(p) == k for p, k in cached[1]):
        return cached[0]
    chain: list[pathlib.Path] = []
    spec = _load_uncached(path, chain)
    _CACHE[key] = (spec, tuple((p, _stat_key(p)) for p in chain))
    return spec


def _stat_key(path: pathlib.Path) -> tuple[str, int, int]:
    st = path.stat()
    return str(path.resolve()), st.st_mtime_ns, st.st_size


def _read_yaml(path: pathlib.Path) -> dict[str, Any]:
    try:
        raw = read_yaml(path, "platform file")
    except YamlFileError as exc:
        raise PlatformError(str(exc)) from None
    if not isinstance(raw, dict):
        raise PlatformError(f"{path}: top level must be a mapping, got {type(raw).__name__}")
    return raw


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """``over`` on top of ``base``: nested sections merge key by key; a ``{value, source}``
    leaf (or any non-mapping) replaces the base entry whole."""
    out = dict(base)
    for k, v in over.items():
        b = out.get(k)
        if isinstance(v, dict) and isinstance(b, dict) and "value" not in v and "value" not in b:
            out[k] = _merge(b, v)
        else:
            out[k] = v
    return out


def _read_raw(
    path: pathlib.Path, depth: int = 0, chain: list[pathlib.Path] | None = None
) -> dict[str, Any]:
    """The file's mapping with its ``extends:`` chain resolved (base files from PLATFORM_DIR
    by name, or relative to the extending file when given as a path); ``chain`` collects the
    base files read."""
    raw = _read_yaml(path)
    base_name = raw.pop("extends", None)
    if base_name is None:
        return raw
    if depth >= _MAX_EXTENDS_DEPTH:
        raise PlatformError(f"{path}: extends chain longer than {_MAX_EXTENDS_DEPTH} (a cycle?)")
    if not isinstance(base_name, str) or not base_name:
        raise PlatformError(f"{path}: field extends must be a platform name")
    cand = pathlib.Path(base_name)
    base_path = path.parent / cand if cand.suffix in (".yaml", ".yml") else _resolve(base_name)
    if base_path.resolve() == path.resolve():
        raise PlatformError(f"{path}: a platform cannot extend itself")
    if chain is not None:
        chain.append(base_path)
    return _merge(_read_raw(base_path, depth + 1, chain), raw)


def platform_mapping(name_or_path: str | pathlib.Path) -> dict[str, Any]:
    """The raw mapping of a platform file with its ``extends:`` chain resolved (not validated;
    :func:`load_platform` validates). Used to write a derived platform file (a calibration)."""
    return _read_raw(_resolve(name_or_path))


def _convert(hint: Any, value: Any) -> Any:
    """One ``value`` of a file as the field's type: ``int``, ``float``, ``tuple[float, ...]`` or
    a fixed-length ``tuple[float, float, float]``."""
    if hint is int or hint is float:
        return hint(value)
    if typing.get_origin(hint) is tuple:
        args = typing.get_args(hint)
        item = args[0]
        return tuple(item(x) for x in value)
    raise TypeError(f"platform field type {hint!r} has no reader")  # a new kind of field


def _build(cls: type[Any], raw: dict[str, Any], sources: dict[str, str] | None = None) -> Any:
    """The dataclass ``cls`` from its mapping in a (validated) platform file, field by field.

    Numbers are read from ``{value, source}`` entries, text fields (``name``, ``description``,
    ``notes``) as they are; a field typed as a spec dataclass is its own mapping (``rotor:``,
    ``motor:``, ...), ``None`` where the type allows it and the file has none (``paper``); an
    absent key takes the field's default (an absent text field is empty). ``sources`` fills the
    field of that name. So a new parameter is its dataclass field plus its entry in the files
    and the schema (its bounds; ``tests/test_spec.py`` checks the two name the same fields).
    """
    hints = typing.get_type_hints(cls)
    kw: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        if f.name == "sources":
            kw[f.name] = sources if sources is not None else {}
            continue
        hint = hints[f.name]
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        optional = isinstance(hint, types.UnionType) and len(args) == 1
        kind = args[0] if optional else hint
        if f.name not in raw:
            if optional:
                kw[f.name] = None
            elif f.default is not dataclasses.MISSING:
                kw[f.name] = f.default
            elif kind is str:
                kw[f.name] = ""  # a text field may be left out (``description``)
            else:
                raise PlatformError(f"platform field {f.name!r} missing")  # the schema requires it
        elif dataclasses.is_dataclass(kind):
            kw[f.name] = _build(kind, raw[f.name])
        elif kind is str:
            kw[f.name] = str(raw[f.name])
        else:
            kw[f.name] = _convert(kind, _v(raw, f.name))
    return cls(**kw)


def _load_uncached(path: pathlib.Path, chain: list[pathlib.Path] | None = None) -> PlatformSpec:
    raw = _read_raw(path, chain=chain)
    _check_finite(path, raw)
    errors = _schema_errors(raw)
    if errors:
        e = errors[0]
        where = ".".join(str(p) for p in e.absolute_path).removesuffix(".value") or "<top level>"
        more = f" (and {len(errors) - 1} more problem(s))" if len(errors) > 1 else ""
        raise PlatformError(f"{path}: field {where}: {_schema_message(e)}{more}")
    _check_semantics(path, raw)

    sources: dict[str, str] = {}
    _src("", {k: v for k, v in raw.items() if k not in ("name", "description", "notes")}, sources)

    return _build(PlatformSpec, raw, sources)
