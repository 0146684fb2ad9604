"""Platforms for the planner: listing, resolution by name or file, the calibration overlay."""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
from dataclasses import dataclass
from typing import Any

from sim.physics.atmosphere import Environment
from sim.physics.quasi_steady import max_level_airspeed
from sim.planner.base import (
    CALIBRATION_ENV_VAR,
    DEFAULT_CALIBRATION_TEMPLATE,
    REPO_ROOT,
    PlannerError,
    one_line,
    rel_path,
)
from sim.vehicle.spec import (
    PlatformError,
    PlatformSpec,
    available_platforms,
    is_platform_name,
    load_platform,
)
from sim.yamlio import YamlFileError, read_yaml


@dataclass(frozen=True)
class ResolvedPlatform:
    """A platform spec plus where its values come from.

    Attributes:
        spec: the (possibly calibrated) :class:`PlatformSpec`.
        parameter_source: human-readable provenance, e.g.
            ``"spec values (sim/vehicle/platforms/m100.yaml)"`` or
            ``"calibrated (results/exp1/m100_calibrated.yaml) on top of sim/vehicle/..."``.
        calibrated: True when a calibration file was applied or loaded.
    """

    spec: PlatformSpec
    parameter_source: str
    calibrated: bool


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


def apply_calibration_file(spec: PlatformSpec, path: pathlib.Path) -> PlatformSpec:
    try:
        raw = read_yaml(path, "calibration file")
    except YamlFileError as exc:
        raise PlannerError(one_line(exc)) from None
    if not isinstance(raw, dict):
        raise PlannerError(f"calibration file {rel_path(path)} is not a YAML mapping")
    if "parameters" not in raw:
        # a complete platform YAML: validated by sim.vehicle.spec
        try:
            return load_platform(path)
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
    return out


#: Upper bound of the maximum-airspeed search (m/s), far above any multirotor's speed.
MAX_AIRSPEED_SEARCH_MS = 200.0


def resolve_platform(
    platform: str | os.PathLike[str] | PlatformSpec,
    calibration: str | os.PathLike[str] | bool | None = None,
) -> ResolvedPlatform:
    """Load a platform by name or YAML path, optionally with calibrated parameters.

    Args:
        platform: a name from :func:`sim.vehicle.spec.available_platforms`, a path to a platform
            YAML file, or a ready :class:`PlatformSpec` (returned as is).
        calibration: ``None`` (default) uses the default calibration file of a named
            platform if it exists (:data:`DEFAULT_CALIBRATION_TEMPLATE`); ``False`` never
            calibrates; a path applies that file (it must exist).

    Raises:
        PlannerError: unknown platform (lists the known ones), malformed platform YAML
            (names file and field), or a bad calibration file.
    """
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
    spec = apply_calibration_file(spec, cal)
    return ResolvedPlatform(spec, f"calibrated ({rel_path(cal)}) on top of {base}", True)


def max_airspeed_ms(
    spec: PlatformSpec, payload_kg: float = 0.0, env: Environment | None = None
) -> float:
    """Largest steady level airspeed (m/s) within the tilt and thrust limits, at the ground.

    :func:`sim.physics.power_chain.max_level_airspeed` (trim with rotor H-force) searched up to
    :data:`MAX_AIRSPEED_SEARCH_MS`; ``env`` defaults to :class:`Environment` (25 C, 50 % RH).
    """
    env = env if env is not None else Environment()
    return max_level_airspeed(spec, payload_kg, env, 0.0, MAX_AIRSPEED_SEARCH_MS)[0]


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
