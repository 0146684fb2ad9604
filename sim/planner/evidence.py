"""The evidence class of every planner answer: inside the calibrated envelope, or not.

A number of the planner is evidence only where its model was tested against real flights: the
**validated envelope** of the calibration applied (:mod:`sim.analysis.envelope`; Experiment 1
writes it into ``results/exp1/<platform>_calibrated.yaml``, and a complete platform file may
carry one). :attr:`ResolvedPlatform.envelope <sim.planner.platforms.ResolvedPlatform>` holds it.
Each answer is classified (:func:`classify_flight`):

- ``inside``: every operating quantity lies within the range the calibration flights covered;
- ``extrapolated``: at least one does not; the detail names which and by how much
  (``airspeed 17.3 m/s > 11.9 (x1.45)``), or that the vehicle is another airframe than the
  calibrated family (a transfer);
- ``uncalibrated``: no envelope was applied (spec values, or a calibration file without an
  envelope): nothing says where the model was tested, so the answer is not called "inside".

The operating points of an answer are its worst ones: the highest airspeed any leg of the
mission needs in the wind (the cruise ground speed along each leg's direction minus the wind;
with a wind file, every wind of the file on every leg), hovering in the wind counted as that
airspeed; the strongest wind; the payload's disc loading, thrust share and payload fraction; the
advance ratio of the level trim at that airspeed.  Imports nothing heavy until an envelope is
there to classify against.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sim.physics.atmosphere import Environment
    from sim.planner.platforms import ResolvedPlatform
    from sim.planner.weather import WindProfile

__all__ = [
    "EXTRAPOLATED",
    "INSIDE",
    "UNCALIBRATED",
    "classify_flight",
    "classify_many",
    "text",
    "worst_airspeed_ms",
]

INSIDE = "inside"
EXTRAPOLATED = "extrapolated"
UNCALIBRATED = "uncalibrated"


def _winds(env: Environment, wind: WindProfile | None) -> list[tuple[float, float]]:
    """The horizontal winds (east, north; m/s, towards) a flight can meet."""
    if wind is None:
        return [(float(env.wind_enu_ms[0]), float(env.wind_enu_ms[1]))]
    return [(e, n) for _, es, ns in wind.profiles for e, n in zip(es, ns, strict=True)]


def worst_airspeed_ms(
    speed_ms: float,
    directions: Sequence[tuple[float, float]],
    env: Environment,
    wind: WindProfile | None,
) -> tuple[float, float]:
    """(highest airspeed, strongest wind) in m/s of legs flown at ``speed_ms`` ground speed
    along ``directions`` (unit east, north) in the flight's winds; a hover (no direction, or
    ``speed_ms`` 0) flies at the wind's speed."""
    winds = _winds(env, wind)
    w = max(math.hypot(e, n) for e, n in winds)
    air = w
    for ux, uy in directions:
        for e, n in winds:
            air = max(air, math.hypot(speed_ms * ux - e, speed_ms * uy - n))
    return air, w


def classify_many(
    rps: Sequence[ResolvedPlatform],
    payload_kg: Sequence[float],
    airspeed_ms: Sequence[float],
    wind_ms: Sequence[float],
    rho: Sequence[float],
) -> list[tuple[str, str]]:
    """``(evidence, detail)`` of many flights at once: flight ``i`` of platform ``rps[i]``
    (with its parcel's drag) carrying ``payload_kg[i]``, at its worst airspeed and wind (module
    docstring) in air of density ``rho[i]``.  One array call per platform."""
    out: list[tuple[str, str] | None] = [None] * len(rps)
    groups: dict[int, list[int]] = {}
    for i, rp in enumerate(rps):
        if rp.envelope is None:
            out[i] = (UNCALIBRATED, f"no envelope: {rp.envelope_note}")
        else:
            groups.setdefault(id(rp), []).append(i)
    if groups:
        from sim.analysis.envelope import classify, operating_arrays

        for idx in groups.values():
            rp = rps[idx[0]]
            env = rp.envelope
            assert env is not None
            arr = operating_arrays(
                rp.spec, [payload_kg[i] for i in idx], [airspeed_ms[i] for i in idx],
                [wind_ms[i] for i in idx], [rho[i] for i in idx], rp.payload_drag_area_m2,
            )  # fmt: skip
            for k, i in enumerate(idx):
                ev = classify(env, {q: float(v[k]) for q, v in arr.items()}, rp.spec.name)
                if ev.kind == INSIDE:
                    what = f" ({env.source})" if env.source else ""
                    out[i] = (INSIDE, f"every quantity within the calibration data's range{what}")
                else:
                    out[i] = (EXTRAPOLATED, ev.detail())
    return out  # type: ignore[return-value]


def classify_flight(
    rp: ResolvedPlatform, payload_kg: float, airspeed_ms: float, wind_ms: float, rho: float
) -> tuple[str, str]:
    """:func:`classify_many` of one flight."""
    return classify_many([rp], [payload_kg], [airspeed_ms], [wind_ms], [rho])[0]


def text(evidence: str, detail: str) -> str:
    """One line for the command line's table, e.g. ``extrapolated: airspeed 17.5 m/s > 15.3
    (x1.14)``."""
    label = {INSIDE: "inside the calibrated envelope"}.get(evidence, evidence)
    return f"{label}: {detail}"
