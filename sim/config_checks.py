"""Checks of the configuration that JSON schema cannot express, run when the workflow loads.

``workflow/rules/common.smk`` calls :func:`check_config` right after the schema validation,
before any job: an unknown platform, a payload beyond a platform's capability or a cruise speed
beyond its maximum level airspeed stops ``snakemake`` (also ``snakemake -n``) with one
:class:`ConfigError` naming the configuration key, instead of failing inside every batch job or
in the aggregation.

Limits (the same as the planner's, :mod:`sim.planner.checks`): a payload is possible when hover
needs at most the platform's ``max_hover_thrust_share`` of its maximum thrust
(:attr:`sim.vehicle.spec.PlatformSpec.max_payload_kg`); a commanded speed is possible when
level flight at that airspeed in calm air trims within the platform's tilt and thrust limits
(:func:`sim.physics.quasi_steady.max_level_airspeed`) at the experiment's temperature, humidity
and mission altitude. Wind scenarios are not checked: a headwind point beyond the limit is a
result (an infeasible point, reported as such), not a configuration error.

Before those, every number of the configuration must be finite: JSON schema's ``type: number``
and its bounds let NaN through (every comparison with NaN is false) and YAML reads ``.nan`` and
``.inf`` as floats, so a NaN would otherwise surface deep inside a check that does not know the
key (``cap_ms must be a positive number, got nan``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from sim.physics.atmosphere import Environment
from sim.physics.quasi_steady import max_level_airspeed
from sim.vehicle.spec import PlatformError, PlatformSpec, load_platform

__all__ = ["ConfigError", "check_config"]


class ConfigError(ValueError):
    """A configuration value is impossible for the platform it names (message names the key)."""


def _check_finite(node: Any, key: str = "") -> None:
    """Every number of the configuration is finite (module docstring); names the key."""
    if isinstance(node, Mapping):
        for k, v in node.items():
            _check_finite(v, f"{key}.{k}" if key else str(k))
    elif isinstance(node, list | tuple):
        for i, v in enumerate(node):
            _check_finite(v, f"{key}[{i}]")
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(f"config {key}: {node!r} is not a finite number")


def _platform(name: str, key: str) -> PlatformSpec:
    try:
        return load_platform(name)
    except PlatformError as exc:
        raise ConfigError(f"config {key}: {' '.join(str(exc).split())}") from None


def _speeds(spec: Any) -> list[float]:
    if isinstance(spec, Mapping):
        return [float(spec["min_ms"]), float(spec["max_ms"])]
    return [float(v) for v in spec]


def _check_cases(
    section: str,
    cases: Sequence[Mapping[str, Any]],
    speed_keys: Mapping[str, Any],
    env: Environment,
    height_m: float,
) -> None:
    top = max((max(_speeds(v)) for v in speed_keys.values() if _speeds(v)), default=0.0)
    for i, case in enumerate(cases):
        spec = _platform(str(case["platform"]), f"{section}.cases[{i}].platform")
        for j, m in enumerate(case["payloads_kg"]):
            key = f"{section}.cases[{i}].payloads_kg[{j}]"
            if not spec.is_feasible(float(m)):
                raise ConfigError(
                    f"config {key}: payload {float(m):g} kg is beyond {spec.name}'s capability: "
                    f"the maximum is {spec.max_payload_kg:.3f} kg (hover within "
                    f"{100 * spec.max_hover_thrust_share:.0f} % of maximum thrust)"
                )
            if top <= 0.0:
                continue
            vmax, limit = max_level_airspeed(spec, float(m), env, height_m, top)
            if limit == "search bound":
                continue
            for skey, grid in speed_keys.items():
                over = [v for v in _speeds(grid) if v > vmax]
                if over:
                    raise ConfigError(
                        f"config {section}.{skey}: {max(over):g} m/s is above {spec.name}'s "
                        f"maximum level airspeed of {vmax:.1f} m/s with {float(m):g} kg "
                        f"({limit} limit, {section}.cases[{i}]; "
                        f"{env.temperature_c:g} C, {env.relative_humidity_pct:g} % RH)"
                    )


def _baseline(exp3: Mapping[str, Any]) -> Mapping[str, Any]:
    for s in exp3.get("scenarios", []):
        if s.get("name") == exp3.get("baseline"):
            return s
    return {}


def _check_external(ext: Mapping[str, Any], config: Mapping[str, Any]) -> None:
    """``external.platform`` exists and, when the realistic set is flown, has its transferred
    files (rule transfer_platforms writes them for the platforms of the exp2/exp3 cases)."""
    name = str(ext["platform"])
    _platform(name, "external.platform")
    cases = [c for sec in ("exp2", "exp3") for c in (config.get(sec) or {}).get("cases", [])]
    flown = {str(c["platform"]) for c in cases}
    sets = (config.get("exp2") or {}).get("parameter_sets", [])
    if "realistic" in sets and name not in flown:
        raise ConfigError(
            f"config external.platform: {name!r} has no realistic parameter set (rule "
            f"transfer_platforms writes one for the platforms of exp2/exp3 cases only: "
            f"{sorted(flown)})"
        )


def check_config(config: Mapping[str, Any]) -> None:
    """Platform names, payload capability and speed limits of ``exp1``, ``exp2``, ``exp3``;
    the platform of ``external``.

    Raises:
        ConfigError: a number that is not finite, or the first impossible value, naming its
            configuration key.
    """
    _check_finite(config)
    exp1 = config.get("exp1") or {}
    if "platform" in exp1:
        _platform(str(exp1["platform"]), "exp1.platform")
    exp2 = config.get("exp2")
    if exp2:
        env = Environment(
            temperature_c=float(exp2["environment"]["temperature_c"]),
            relative_humidity_pct=float(exp2["environment"]["relative_humidity_pct"]),
        )
        speeds = {"speeds": exp2["speeds"]}
        if int(exp2.get("turbulence", {}).get("draws", 0)) > 0:
            speeds["turbulence.speeds"] = exp2["turbulence"]["speeds"]
        _check_cases("exp2", exp2["cases"], speeds, env, float(exp2["mission"]["altitude_m"]))
    exp3 = config.get("exp3")
    if exp3:
        base = _baseline(exp3)
        env = Environment(
            temperature_c=float(base.get("temperature_c", 25.0)),
            relative_humidity_pct=float(base.get("relative_humidity_pct", 50.0)),
        )
        speeds = {"speeds": exp3["speeds"]}
        if "wind_scan" in exp3:
            speeds["wind_scan.speeds"] = exp3["wind_scan"]["speeds"]
        height = float((exp2 or {}).get("mission", {}).get("altitude_m", 50.0))
        _check_cases("exp3", exp3["cases"], speeds, env, height)
    ext = config.get("external")
    if ext:
        _check_external(ext, config)
