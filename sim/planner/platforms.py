"""Platforms for the planner: listing, resolution by name or file, the calibration overlay."""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from sim.planner.base import (
    CALIBRATION_ENV_VAR,
    DEFAULT_CALIBRATION_TEMPLATE,
    REPO_ROOT,
    PlannerError,
    one_line,
    rel_path,
)
from sim.planner.checks import check_payload_drag, max_airspeed_ms
from sim.vehicle.spec import (
    PlatformError,
    PlatformSpec,
    available_platforms,
    is_platform_name,
    load_platform,
)
from sim.yamlio import YamlFileError, read_yaml

if TYPE_CHECKING:
    from sim.analysis.envelope import Envelope

#: Provenance of the parcel drag when neither the user nor a calibration gives one (the
#: platform files have no parcel drag field).
NO_PACKAGE_DRAG = "none given: the platform file has no parcel drag (0 m^2)"
#: Key of the parcel's drag area in a calibration overrides file (Experiment 1 writes it).
PACKAGE_DRAG_KEY = "package_drag_area_m2"
#: Key of the validated envelope in a calibration or platform file
#: (:meth:`sim.analysis.envelope.Envelope.to_mapping`).
ENVELOPE_KEY = "envelope"
#: Why an answer has no envelope to be classified against (:mod:`sim.planner.evidence`).
NO_CALIBRATION = "spec values, no calibration with an envelope applied"
NO_ENVELOPE_BLOCK = "the calibration file has no envelope block"


@dataclass(frozen=True)
class ResolvedPlatform:
    """A platform spec plus where its values come from.

    Attributes:
        spec: the (possibly calibrated) :class:`PlatformSpec`, without the parcel.
        parameter_source: human-readable provenance, e.g.
            ``"spec values (sim/vehicle/platforms/m100.yaml)"`` or
            ``"calibrated (results/exp1/m100_calibrated.yaml) on top of sim/vehicle/..."``.
        calibrated: True when a calibration file was applied or loaded.
        payload_drag_area_m2: drag area of the parcel (m^2), added to the body's whenever a
            payload is carried (:func:`with_payload_drag`).
        payload_drag_source: where that value comes from.
        envelope: the validated envelope of the applied calibration or platform file (where
            its data tested the model), or None: then every answer is "uncalibrated".
        envelope_note: why there is no envelope, or where it comes from.
    """

    spec: PlatformSpec
    parameter_source: str
    calibrated: bool
    payload_drag_area_m2: float = 0.0
    payload_drag_source: str = NO_PACKAGE_DRAG
    envelope: Envelope | None = None
    envelope_note: str = NO_CALIBRATION


@dataclass(frozen=True)
class PlatformInfo:
    """Key parameters of one platform for listings."""

    name: str
    description: str
    n_rotors: int
    mass_kg: float
    max_payload_kg: float
    battery_energy_wh: float
    battery_cells: int
    battery_capacity_ah: float
    drag_area_m2: float
    disc_area_m2: float
    max_tilt_deg: float
    max_airspeed_ms: float
    sources: dict[str, str]

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON dictionary."""
        return dataclasses.asdict(self)


def with_payload_drag(spec: PlatformSpec, payload_kg: float, area_m2: float) -> PlatformSpec:
    """``spec`` carrying a parcel of drag area ``area_m2`` when ``payload_kg > 0``.

    The parcel's drag area is added to the body's (stored in ``drag_coefficient`` on the
    unchanged frontal area, as Experiment 1's calibration does), so the closed loop and the
    quasi-steady model both fly it.  No payload or no area: ``spec`` itself.
    """
    if payload_kg <= 0.0 or area_m2 <= 0.0:
        return spec
    cda = spec.drag_coefficient * spec.frontal_area_m2 + area_m2
    return dataclasses.replace(spec, drag_coefficient=cda / spec.frontal_area_m2)


def _package_drag(raw: dict[str, Any], path: pathlib.Path) -> tuple[float, str] | None:
    """The parcel drag ``{value, source}`` of a calibration file, if it has one."""
    if PACKAGE_DRAG_KEY not in raw:
        return None
    entry = raw[PACKAGE_DRAG_KEY]
    val = entry.get("value") if isinstance(entry, dict) else entry
    if isinstance(val, bool) or not isinstance(val, int | float):
        raise PlannerError(f"{rel_path(path)}: {PACKAGE_DRAG_KEY} must be a number (m^2)")
    try:
        val = check_payload_drag(val)
    except PlannerError as exc:
        raise PlannerError(f"{rel_path(path)}: {PACKAGE_DRAG_KEY}: {exc}") from None
    src = entry.get("source") if isinstance(entry, dict) else None
    return float(val), f"calibration {rel_path(path)}" + (f": {src}" if src else "")


def read_envelope(raw: dict[str, Any], path: pathlib.Path) -> Envelope | None:
    """The ``envelope`` block of a calibration or platform file's mapping, if it has one."""
    if ENVELOPE_KEY not in raw:
        return None
    from sim.analysis.envelope import Envelope

    try:
        return Envelope.from_mapping(raw[ENVELOPE_KEY])
    except ValueError as exc:
        raise PlannerError(f"{rel_path(path)}: {one_line(exc)}") from None


def _file_envelope(path: pathlib.Path) -> Envelope | None:
    """The envelope block of a (validated) complete platform file."""
    try:
        raw = read_yaml(path, "platform file")
    except YamlFileError as exc:
        raise PlannerError(one_line(exc)) from None
    return read_envelope(raw, path) if isinstance(raw, dict) else None


def default_calibration_path(name: str) -> pathlib.Path:
    template = os.environ.get(CALIBRATION_ENV_VAR, DEFAULT_CALIBRATION_TEMPLATE)
    p = pathlib.Path(template.format(name=name))
    if p.is_absolute():
        return p
    # a source checkout (editable install): the pipeline's results/ next to sim/; an installed
    # wheel has no results/, so the path is taken relative to the working directory
    base = REPO_ROOT if (REPO_ROOT / "pyproject.toml").is_file() else pathlib.Path.cwd()
    return base / p


def _override(obj: Any, dotted: str, value: float, path: pathlib.Path) -> Any:
    head, _, rest = dotted.partition(".")
    if not dataclasses.is_dataclass(obj) or head not in {f.name for f in dataclasses.fields(obj)}:
        raise PlannerError(f"{rel_path(path)}: parameter {dotted!r} is not a platform field")
    current = getattr(obj, head)
    if rest:
        return dataclasses.replace(obj, **{head: _override(current, rest, value, path)})
    if isinstance(current, bool) or not isinstance(current, int | float):
        raise PlannerError(f"{rel_path(path)}: parameter {dotted!r} is not a scalar number field")
    new: float | int = value
    if isinstance(current, int):
        if value != int(value):
            raise PlannerError(f"{rel_path(path)}: parameter {dotted!r} must be an integer")
        new = int(value)
    return dataclasses.replace(obj, **{head: new})


def apply_calibration_file(
    spec: PlatformSpec, path: pathlib.Path
) -> tuple[PlatformSpec, tuple[float, str] | None, Envelope | None]:
    """``spec`` with the calibration file applied, the file's parcel drag and its envelope
    (each None if it has none)."""
    try:
        raw = read_yaml(path, "calibration file")
    except YamlFileError as exc:
        raise PlannerError(one_line(exc)) from None
    if not isinstance(raw, dict):
        raise PlannerError(f"calibration file {rel_path(path)} is not a YAML mapping")
    if "parameters" not in raw:
        # a complete platform YAML: validated by sim.vehicle.spec
        try:
            return load_platform(path), None, read_envelope(raw, path)
        except PlatformError as exc:
            raise PlannerError(one_line(exc)) from None
    plat = raw.get("platform")
    if plat is not None and plat != spec.name:
        raise PlannerError(
            f"calibration file {rel_path(path)} is for platform {plat!r}, not {spec.name!r}"
        )
    params = raw["parameters"]
    if not isinstance(params, dict) or not params:
        raise PlannerError(
            f"calibration file {rel_path(path)}: 'parameters' must be a non-empty map"
        )
    out = spec
    sources = dict(spec.sources)
    for key, entry in params.items():
        val = entry.get("value") if isinstance(entry, dict) else entry
        if isinstance(val, bool) or not isinstance(val, int | float) or not math.isfinite(val):
            raise PlannerError(f"{rel_path(path)}: parameter {key!r} must be a finite number")
        out = _override(out, str(key), float(val), path)
        src = entry.get("source") if isinstance(entry, dict) else None
        sources[str(key)] = f"calibration {rel_path(path)}" + (f": {src}" if src else "")
    out = dataclasses.replace(out, sources=sources)
    if not out.is_feasible(0.0) or out.mass_kg <= 0.0:
        raise PlannerError(f"calibration file {rel_path(path)}: calibrated platform cannot hover")
    return out, _package_drag(raw, path), read_envelope(raw, path)


def resolve_platform(
    platform: str | os.PathLike[str] | PlatformSpec | ResolvedPlatform,
    calibration: str | os.PathLike[str] | bool | None = None,
    payload_drag_area_m2: float | None = None,
) -> ResolvedPlatform:
    """Load a platform by name or YAML path, optionally with calibrated parameters.

    Args:
        platform: a name from :func:`sim.vehicle.spec.available_platforms`, a path to a platform
            YAML file, a ready :class:`PlatformSpec` (used as is), or an already resolved
            platform (returned as is, ``calibration`` ignored).
        calibration: ``None`` (default) uses the default calibration file of a named
            platform if it exists (:data:`DEFAULT_CALIBRATION_TEMPLATE`); ``False`` never
            calibrates; a path applies that file (it must exist).
        payload_drag_area_m2: drag area of the parcel (m^2); ``None`` takes the calibration
            file's ``package_drag_area_m2`` when the applied file has one, else 0 (the
            platform files have none).

    Raises:
        PlannerError: unknown platform (lists the known ones), malformed platform YAML
            (names file and field), a bad calibration file or parcel drag area.
    """
    rp = _resolve(platform, calibration)
    if payload_drag_area_m2 is None:
        return rp
    area = check_payload_drag(payload_drag_area_m2)
    return dataclasses.replace(
        rp, payload_drag_area_m2=area, payload_drag_source="given (--payload-drag-area-m2)"
    )


def _resolve(
    platform: str | os.PathLike[str] | PlatformSpec | ResolvedPlatform,
    calibration: str | os.PathLike[str] | bool | None,
) -> ResolvedPlatform:
    if isinstance(platform, ResolvedPlatform):
        return platform
    if isinstance(platform, PlatformSpec):
        return ResolvedPlatform(platform, f"given spec ({platform.name})", False)
    p = str(platform)
    is_path = isinstance(platform, os.PathLike) or not is_platform_name(p)
    if is_path and not pathlib.Path(p).is_file():
        raise PlannerError(f"platform file {p!r} does not exist")
    try:
        spec = load_platform(pathlib.Path(p) if is_path else p)
    except PlatformError as exc:
        raise PlannerError(one_line(exc)) from None
    base = rel_path(pathlib.Path(p)) if is_path else f"sim/vehicle/platforms/{p}.yaml"
    own = _file_envelope(pathlib.Path(p)) if is_path else None
    if own is not None and calibration in (None, True, False):
        # a complete platform file with its own envelope (a user's calibrated vehicle)
        return ResolvedPlatform(spec, f"spec values ({base})", False, envelope=own,
                                envelope_note=f"envelope of {base}")  # fmt: skip
    if calibration is False:
        return ResolvedPlatform(spec, f"spec values ({base})", False)
    if calibration is None or calibration is True:
        if is_path:
            return ResolvedPlatform(spec, f"spec values ({base})", False)
        cal = default_calibration_path(spec.name)
        if not cal.is_file():
            return ResolvedPlatform(
                spec, f"spec values ({base}); no calibration file at {rel_path(cal)}", False
            )
    else:
        cal = pathlib.Path(calibration)
        if not cal.is_file():
            raise PlannerError(f"calibration file {str(cal)!r} does not exist")
    spec, package, envelope = apply_calibration_file(spec, cal)
    src = f"calibrated ({rel_path(cal)}) on top of {base}"
    note = f"envelope of {rel_path(cal)}" if envelope is not None else NO_ENVELOPE_BLOCK
    drag = package if package is not None else (0.0, NO_PACKAGE_DRAG)
    return ResolvedPlatform(spec, src, True, *drag, envelope=envelope, envelope_note=note)


def list_platforms() -> list[PlatformInfo]:
    """Key parameters and sources of every platform shipped in ``sim/vehicle/platforms``."""
    out = []
    for name in available_platforms():
        s = load_platform(name)
        out.append(
            PlatformInfo(
                name=s.name,
                description=s.description,
                n_rotors=s.n_rotors,
                mass_kg=s.mass_kg,
                max_payload_kg=s.max_payload_kg,
                battery_energy_wh=s.battery.energy_wh,
                battery_cells=s.battery.cells_series,
                battery_capacity_ah=s.battery.capacity_ah,
                drag_area_m2=s.drag_coefficient * s.frontal_area_m2,
                disc_area_m2=s.disc_area_m2,
                max_tilt_deg=s.max_tilt_deg,
                max_airspeed_ms=max_airspeed_ms(s),
                sources=dict(s.sources),
            )
        )
    return out
