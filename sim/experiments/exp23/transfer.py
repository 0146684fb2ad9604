"""Realistic parameter sets: the M100-learned efficiencies transferred to other platforms.

The platform files of Iris, Typhoon H480 and Octocopter carry Choi (2026)'s parameters (the
``paper`` set: the paper's masses, drag areas and disc areas; rotor efficiencies giving a hover
figure of merit ~0.68-0.71; isolated rotors with body drag only). The ``realistic`` set replaces
what the real M100 flights taught (Experiment 1, ``results/exp1/physics_variants.csv``), each
scaled the way the physics says it scales:

- **induced-power factor** kappa: the M100's effective value (``1.15 x rotor_factor``), which is
  a property of momentum theory's losses, not of rotor size;
- **blade profile drag** Cd0: the M100's effective value scaled with the rotor's Reynolds number
  at hover, Cd0 ~ Re^-n (``reynolds_exponent``, 0.2: turbulent skin friction; Deters, Ananda &
  Selig 2014 show small-propeller performance improving with Re), Re = rho (0.75 Omega R) c / mu,
  chord c = sigma pi R / 2 (two blades);
- **rotor drag** c (H = c T mu) and the **speed-shape parameter** (wake-interference strength or
  advance-ratio slope of kappa): dimensionless, so transferred as they are (the rotor layout of
  each platform sets where the wakes meet);
- **body drag area**: the M100's fitted C_d A per frontal area (its ``frontal_area_m2``) times the
  platform's frontal area (the paper's areas);
- everything else (mass, motors, battery, avionics) stays the platform's own.

:func:`realistic_document` writes the result as a platform file that ``extends`` the paper-set
file, every transferred value with its source.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from sim.experiments.exp1.calibration import PHYSICS_VARIANTS, Calibration
from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "hover_reynolds",
    "realistic_document",
    "realistic_paths",
    "realistic_values",
    "transfer_source",
]

_MU_AIR = 1.81e-5  # Pa s, dynamic viscosity of air at ~15-20 C
_RHO = 1.2


def hover_reynolds(spec: PlatformSpec, payload_kg: float = 0.0) -> float:
    """Blade Reynolds number at 0.75 R in hover (two-bladed chord from the solidity)."""
    t = spec.total_mass(payload_kg) * STANDARD_GRAVITY_MS2 / spec.n_rotors
    r = spec.rotor
    tip = math.sqrt(t / (r.thrust_coefficient * _RHO * spec.disc_area_per_rotor_m2))
    chord = r.solidity * math.pi * spec.rotor_radius_m / 2.0
    return _RHO * 0.75 * tip * chord / _MU_AIR


def realistic_values(
    target: PlatformSpec,
    reference: PlatformSpec,
    cal: Calibration,
    reynolds_exponent: float,
    reference_payload_kg: float = 0.25,
    target_payload_kg: float = 0.0,
) -> dict[str, float]:
    """The transferred values (dotted platform-file keys -> value) for ``target``.

    ``reference`` is the calibrated vehicle's platform (the instrumented M100) and ``cal`` its
    calibration; the Reynolds numbers are taken at the reference's mean payload and at the
    target's ``target_payload_kg``.
    """
    re_ref = hover_reynolds(reference, reference_payload_kg)
    re_t = hover_reynolds(target, target_payload_kg)
    field = PHYSICS_VARIANTS[cal.physics]
    cd_per_area = cal.drag_area_m2 / reference.frontal_area_m2
    out = {
        "rotor.induced_power_factor": reference.rotor.induced_power_factor * cal.rotor_factor,
        "rotor.blade_cd0": reference.rotor.blade_cd0
        * cal.rotor_factor
        * (re_t / re_ref) ** (-reynolds_exponent),
        "rotor.rotor_drag_coefficient": cal.rotor_drag_coefficient,
        "rotor.wake_interference": cal.interference if field == "wake_interference" else 0.0,
        "rotor.induced_mu_slope": cal.interference if field == "induced_mu_slope" else 0.0,
        "drag_coefficient": cd_per_area,
    }
    return {k: float(v) for k, v in out.items()}


def realistic_document(
    target: PlatformSpec,
    reference: PlatformSpec,
    cal: Calibration,
    reynolds_exponent: float,
    source: str,
    name: str,
    payload_kg: float = 0.0,
) -> dict[str, Any]:
    """A platform file (mapping) that extends ``target`` with the transferred values."""
    vals = realistic_values(target, reference, cal, reynolds_exponent, target_payload_kg=payload_kg)
    re_t, re_ref = hover_reynolds(target, payload_kg), hover_reynolds(reference, 0.25)
    why = {
        "rotor.induced_power_factor": "the M100's effective kappa (1.15 x rotor factor)",
        "rotor.blade_cd0": (
            f"the M100's effective Cd0 x (Re {re_t:.3g} / {re_ref:.3g})^-{reynolds_exponent:g}"
        ),
        "rotor.rotor_drag_coefficient": "dimensionless (H = c T mu): the M100's value",
        "rotor.wake_interference": "dimensionless: the M100's value (0 unless variant wake)",
        "rotor.induced_mu_slope": "dimensionless: the M100's value (0 unless advance_ratio)",
        "drag_coefficient": (
            f"the M100's fitted C_d A per frontal area ({cal.drag_area_m2:.4f} m^2 / "
            f"{reference.frontal_area_m2:g} m^2) on this platform's frontal area "
            f"{target.frontal_area_m2:g} m^2"
        ),
    }  # fmt: skip
    doc: dict[str, Any] = {
        "extends": target.name,
        "name": name,
        "description": f"{target.description} - realistic parameter set ({cal.physics} physics)",
        "notes": (
            f"Generated by rule transfer_platforms (sim.experiments.exp23.transfer) from {source}. "
            "Values not listed are the paper-set file's."
        ),
    }
    for key, value in vals.items():
        node = doc
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = {"value": value, "source": f"{source}: {why[key]}"}
    return doc


def realistic_paths(
    platform_dir: str, platforms: Sequence[str], variants: Sequence[str]
) -> list[str]:
    """The transferred platform files ``<dir>/<platform>_realistic_<variant>.yaml``."""
    return [f"{platform_dir}/{p}_realistic_{v}.yaml" for p in platforms for v in variants]


def transfer_source(variant_row: Mapping[str, Any], path: str) -> str:
    """The source text of transferred values."""
    return (
        f"Experiment 1 calibration of the instrumented M100, variant {variant_row['variant']} "
        f"({path})"
    )
