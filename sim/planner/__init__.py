"""Mission-planning API: energy, optimal cruise speed, endurance and range for a platform.

This is the library behind the ``uav-energy`` command (:mod:`sim.cli`, a thin layer on it).
Two models answer, both built on the same physics and the same missions:

- ``model="quasi_steady"`` (default): the quasi-steady mission model
  (:mod:`sim.planner.qs_mission`): the closed loop's set-points, piece by piece, with the
  closed loop's per-rotor, motor, ESC and battery functions (:mod:`sim.physics`), no rigid-body
  dynamics; milliseconds per mission, thousands per call.  Its agreement with the closed loop
  is measured on a grid of missions (:mod:`sim.planner.agreement`).
- ``model="closed_loop"``: the mission flown in MuJoCo (:func:`sim.flight.runner.simulate`,
  called from :mod:`sim.planner.closed_loop` only); needed for turbulence.

Every result names the model that answered (``model``) and the parcel drag it flew
(``payload_drag_area_m2``, ``payload_drag_source``).

Public API (all return frozen dataclasses with a ``to_dict()`` for JSON):

- :func:`list_platforms` -> list of :class:`PlatformInfo`
- :func:`resolve_platform` -> :class:`ResolvedPlatform` (spec + where its values came from)
- :func:`load_route` -> :class:`Route` (GeoJSON LineString or CSV ``lat,lon[,alt]``)
- :func:`estimate` -> :class:`Estimate`
- :func:`optimal_speed` -> :class:`OptimalSpeed`
- :func:`endurance` -> :class:`Endurance`
- :func:`max_range` -> :class:`Range`
- :func:`estimate_many` -> one answer dict per mission of a table (:mod:`sim.planner.bulk`)
- :func:`plot_mission`, :func:`plot_speed_curve`: pictures of an answer
- :func:`weather` builds the :class:`sim.physics.atmosphere.Environment` from a meteorological
  wind; :func:`load_wind_file` -> :class:`WindProfile`, the wind along the flight.

Submodules load on first use (numpy, numba and MuJoCo are not imported by
``from sim import planner``).

Example::

    from sim import planner
    w = planner.weather(wind_speed_ms=5.0, wind_from_deg=0.0)   # 5 m/s from the north
    est = planner.estimate("m100", payload_kg=0.5, distance_m=2000.0, speed_ms=10.0,
                           environment=w)
    print(est.energy_wh, est.soc_landing, est.feasible, est.reason)

Conventions:

- Wind is given meteorologically: ``wind_from_deg`` is the direction the wind blows FROM,
  degrees clockwise from north (a north wind, 0 deg, pushes the vehicle south).  It is
  converted to :attr:`Environment.wind_enu_ms`, the velocity the air moves TOWARDS (ENU).
- ``heading_deg`` of a straight mission is a compass heading (0 = north, 90 = east).
- The reserve is a fraction of the battery's state of charge (charge-based SoC, as logged
  by the power chain) that must remain at touchdown.
- Route altitudes (third coordinate) are flight heights above the take-off ground (m), like
  a mission planner's "relative altitude"; without them ``altitude_m`` is used for every
  waypoint.

Calibration hook: when a calibrated-parameters file exists for a platform (default path
``results/exp1/<name>_calibrated.yaml`` under the repository root -- or the working
directory for an installed wheel -- overridable with the ``UAV_ENERGY_CALIBRATION``
environment variable, see
:data:`DEFAULT_CALIBRATION_TEMPLATE`), :func:`resolve_platform` applies it on top of the
platform YAML and says so in :attr:`ResolvedPlatform.parameter_source`.  The file may be
either a complete platform YAML (validated like ``sim/vehicle/platforms/*.yaml``) or an overrides
file::

    platform: m100                     # optional; must match when given
    parameters:                        # dotted PlatformSpec field -> number or {value, source}
      drag_coefficient: {value: 0.9, source: "exp1 calibration, flights ..."}
      avionics_power_w: 35.0
      battery.r0_ohm: 0.03
      motor.esc_efficiency: 0.93

Unknown fields, non-numeric values or out-of-range results raise :class:`PlannerError`.  An
overrides file may also carry the parcel's drag area at top level,
``package_drag_area_m2: {value: ..., source: ...}`` (Experiment 1 writes it): the default of
``payload_drag_area_m2`` when that file is applied, and the validated envelope of the
calibration (``envelope:``, :meth:`sim.analysis.envelope.Envelope.to_mapping`; a complete
platform file may carry one too): every answer then says whether it lies ``inside`` it or is
``extrapolated`` (``evidence``, ``evidence_detail``; :mod:`sim.planner.evidence`), and without
one it is ``uncalibrated``.
"""

from __future__ import annotations

import importlib
from typing import Any

from sim.planner.base import (
    CALIBRATION_ENV_VAR,
    CLOSED_LOOP,
    DEFAULT_ALTITUDE_M,
    DEFAULT_CALIBRATION_TEMPLATE,
    DEFAULT_INTERVAL_TOLERANCE,
    DEFAULT_MODEL,
    DEFAULT_RESERVE_FRACTION,
    DEFAULT_SPEED_GRID_MS,
    MODELS,
    QUASI_STEADY,
    PlannerError,
)
from sim.planner.weather import weather  # cheap; eager so the name is not the submodule

# public name -> the submodule that defines it; imported on first use, so that
# ``from sim import planner`` costs nothing until a planner function is called (the command
# line's --help and argument errors must not load numpy, numba or MuJoCo)
_LAZY = {
    "endurance": "api",
    "estimate": "api",
    "max_range": "api",
    "optimal_speed": "optimal",
    "PlatformInfo": "platforms",
    "ResolvedPlatform": "platforms",
    "list_platforms": "platforms",
    "resolve_platform": "platforms",
    "Endurance": "results",
    "Estimate": "results",
    "OptimalSpeed": "results",
    "Range": "results",
    "Trace": "results",
    "Route": "routes",
    "load_route": "routes",
    "WindProfile": "weather",
    "load_wind_file": "weather",
    "estimate_many": "bulk",
    "read_missions": "bulk",
    "write_answers": "bulk",
    "plot_mission": "plots",
    "plot_speed_curve": "plots",
}

__all__ = [
    "CALIBRATION_ENV_VAR",
    "CLOSED_LOOP",
    "DEFAULT_ALTITUDE_M",
    "DEFAULT_CALIBRATION_TEMPLATE",
    "DEFAULT_INTERVAL_TOLERANCE",
    "DEFAULT_MODEL",
    "DEFAULT_RESERVE_FRACTION",
    "DEFAULT_SPEED_GRID_MS",
    "MODELS",
    "QUASI_STEADY",
    "PlannerError",
    "weather",
    *sorted(_LAZY),
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(f"sim.planner.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'sim.planner' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
