"""The validated envelope of Experiment 1: what the calibration flights covered.

The states the calibration fits (every eligible route flight's measured states,
:func:`sim.experiments.exp1.experiment.training_states`) with the fold-mean calibration applied to
the instrumented vehicle give the envelope (:mod:`sim.analysis.envelope`): airspeed and advance
ratio of the steady cruise legs, the flights' disc loadings, thrust shares, payload fractions and
mean winds. The family is every shipped platform with the instrumented vehicle's airframe and
rotors (the stock M100 with its packs), to which the calibration applies without transfer.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import pandas as pd

from sim.analysis.envelope import Envelope, envelope_from_states
from sim.experiments.exp1.calibration import Calibration, apply_calibration
from sim.experiments.exp1.experiment import training_states
from sim.experiments.exp1.replay import FlightReplay
from sim.vehicle.spec import PlatformSpec, available_platforms, load_platform

__all__ = ["airframe_family", "calibration_envelope"]


def airframe_family(spec: PlatformSpec) -> tuple[str, ...]:
    """Shipped platforms with ``spec``'s rotors, rotor count, arms and frontal area (sorted)."""

    def same(o: PlatformSpec) -> bool:
        return (
            o.rotor == spec.rotor
            and o.n_rotors == spec.n_rotors
            and o.arm_length_m == spec.arm_length_m
            and o.rotor_radius_m == spec.rotor_radius_m
            and o.frontal_area_m2 == spec.frontal_area_m2
        )

    return tuple(sorted(n for n in available_platforms() if same(load_platform(n))))


def calibration_envelope(
    spec: PlatformSpec,
    cal: Calibration,
    replays: Mapping[int, tuple[FlightReplay, pd.DataFrame]],
    fit_cfg: Mapping[str, Any],
    source: str,
    upper_quantile: float = 0.95,
) -> Envelope:
    """The envelope of the calibration flights ``replays`` (module docstring; the upper
    quantile of :func:`sim.analysis.envelope.envelope_from_states`)."""
    states = training_states(replays, fit_cfg)
    wind = {int(f): math.hypot(*rep.environment.wind_enu_ms[:2]) for f, (rep, _) in replays.items()}
    return envelope_from_states(
        apply_calibration(spec, cal, 0.0),
        states,
        wind,
        source,
        airframe_family(spec),
        cal.package_drag_area_m2,
        upper_quantile,
    )
