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
- **body drag area** (airframe, rotors not counted: rotor drag is its own term): geometric
  similarity, C_d A ~ m^(2/3) (area ~ length^2, mass ~ length^3), from an *anchor*
  (``exp2.transfer.drag_area``): ``measured`` = the bare airframe of the 3DR Iris+ in NASA's wind
  tunnel (Russell et al. 2016), or ``m100`` = the M100's fitted C_d A at its mass. The
  frontal areas of the paper's files are not used: they make the 1.4 kg Iris (0.09 m^2) larger
  than the M100 (0.07 m^2). The other anchor is flown as one more model-form member
  (:func:`model_form_members`);
- everything else (mass, motors, battery, avionics) stays the platform's own.

:func:`realistic_document` writes the result as a platform file that ``extends`` the paper-set
file, every transferred value with its source.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from sim.experiments.exp1.calibration import PHYSICS_VARIANTS, Calibration
from sim.physics.constants import REFERENCE_AIR_DENSITY_KGM3, STANDARD_GRAVITY_MS2
from sim.vehicle.spec import PlatformSpec

__all__ = [
    "ALT_DRAG",
    "DragAnchor",
    "drag_area_m2",
    "hover_reynolds",
    "model_form_members",
    "realistic_document",
    "realistic_paths",
    "realistic_spec",
    "realistic_values",
    "same_airframe",
    "transfer_source",
]

_MU_AIR = 1.81e-5  # Pa s, dynamic viscosity of air at ~15-20 C
_RHO = REFERENCE_AIR_DENSITY_KGM3
#: payload (kg) of the calibrated vehicle's hover Reynolds number: the mean of the Rodrigues
#: payloads 0, 0.25 and 0.5 kg
REFERENCE_PAYLOAD_KG = 0.25
#: suffix of the model-form member flown with the other drag anchor
ALT_DRAG = "_altdrag"


@dataclass(frozen=True)
class DragAnchor:
    """The anchors of the drag-area scaling (``exp2.transfer.drag_area`` in the config)."""

    anchor: str
    exponent: float
    measured_cda_m2: float
    measured_mass_kg: float
    measured_source: str

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> DragAnchor:
        """From ``exp2.transfer.drag_area``."""
        m = cfg["measured"]
        out = cls(
            anchor=str(cfg["anchor"]),
            exponent=float(cfg["exponent"]),
            measured_cda_m2=float(m["cda_m2"]),
            measured_mass_kg=float(m["mass_kg"]),
            measured_source=str(m["source"]),
        )
        if out.anchor not in ("measured", "m100"):
            raise ValueError(f"drag_area.anchor must be 'measured' or 'm100', got {out.anchor!r}")
        return out

    def other(self) -> DragAnchor:
        """The same scaling from the other anchor."""
        return replace(self, anchor="m100" if self.anchor == "measured" else "measured")


def drag_area_m2(
    target: PlatformSpec, reference: PlatformSpec, cal: Calibration, anchor: DragAnchor
) -> tuple[float, str]:
    """The target's airframe C_d A (m^2) scaled from the anchor as (m / m_anchor)^exponent, and
    the source text."""
    if anchor.anchor == "measured":
        a, m0 = anchor.measured_cda_m2, anchor.measured_mass_kg
        src = anchor.measured_source
    else:
        a, m0 = cal.drag_area_m2, reference.mass_kg
        src = f"the M100's fitted C_d A ({reference.name}, {m0:g} kg)"
    value = a * (target.mass_kg / m0) ** anchor.exponent
    why = (
        f"{a:.4f} m^2 at {m0:g} kg ({src}) x ({target.mass_kg:g} kg / {m0:g} kg)^"
        f"{anchor.exponent:.3g} (geometric similarity)"
    )
    return float(value), why


def model_form_members(variants: Sequence[str], primary: str) -> list[str]:
    """The realistic-set files of the model-form band: every physics variant with the primary
    drag anchor, and the primary variant with the other anchor (``<primary>_altdrag``)."""
    return [*variants, f"{primary}{ALT_DRAG}"]


def hover_reynolds(spec: PlatformSpec, payload_kg: float = 0.0) -> float:
    """Blade Reynolds number at 0.75 R in hover (two-bladed chord from the solidity)."""
    t = spec.total_mass(payload_kg) * STANDARD_GRAVITY_MS2 / spec.n_rotors
    r = spec.rotor
    tip = math.sqrt(t / (r.thrust_coefficient * _RHO * spec.disc_area_per_rotor_m2))
    chord = r.solidity * math.pi * spec.rotor_radius_m / 2.0
    return _RHO * 0.75 * tip * chord / _MU_AIR


def same_airframe(target: PlatformSpec, reference: PlatformSpec) -> bool:
    """Whether ``target`` has the calibrated vehicle's rotors, rotor count, arms and frontal area
    (the stock M100 with another pack, or the instrumented vehicle itself): its calibration
    applies as fitted, without transfer."""
    return (
        target.rotor == reference.rotor
        and target.n_rotors == reference.n_rotors
        and target.arm_length_m == reference.arm_length_m
        and target.rotor_radius_m == reference.rotor_radius_m
        and target.frontal_area_m2 == reference.frontal_area_m2
    )


def realistic_values(
    target: PlatformSpec,
    reference: PlatformSpec,
    cal: Calibration,
    reynolds_exponent: float,
    anchor: DragAnchor,
    reference_payload_kg: float = REFERENCE_PAYLOAD_KG,
    target_payload_kg: float = 0.0,
) -> dict[str, float]:
    """The transferred values (dotted platform-file keys -> value) for ``target``.

    ``reference`` is the calibrated vehicle's platform (the instrumented M100) and ``cal`` its
    calibration; the Reynolds numbers are taken at the reference's mean payload and at the
    target's ``target_payload_kg``.
    """
    field = PHYSICS_VARIANTS[cal.physics]
    if same_airframe(target, reference):
        # the calibrated airframe itself: the fitted values as they are (no Reynolds scaling,
        # the fitted drag area), as Experiment 1 applies them (calibration.apply_calibration)
        re_ratio, cda = 1.0, cal.drag_area_m2
    else:
        re_ratio = hover_reynolds(target, target_payload_kg) / hover_reynolds(
            reference, reference_payload_kg
        )
        cda, _ = drag_area_m2(target, reference, cal, anchor)
    out = {
        "rotor.induced_power_factor": reference.rotor.induced_power_factor * cal.rotor_factor,
        "rotor.blade_cd0": reference.rotor.blade_cd0
        * cal.rotor_factor
        * re_ratio ** (-reynolds_exponent),
        "rotor.rotor_drag_coefficient": cal.rotor_drag_coefficient,
        "rotor.wake_interference": cal.interference if field == "wake_interference" else 0.0,
        "rotor.induced_mu_slope": cal.interference if field == "induced_mu_slope" else 0.0,
        "drag_coefficient": cda / target.frontal_area_m2,
    }
    return {k: float(v) for k, v in out.items()}


def _assign(obj: Any, values: Mapping[str, float]) -> Any:
    """Copy of a (nested) frozen dataclass with dotted fields set: ``{"rotor.blade_cd0": x}``."""
    top: dict[str, Any] = {}
    nested: dict[str, dict[str, float]] = {}
    for key, v in values.items():
        head, _, rest = key.partition(".")
        if not hasattr(obj, head):
            raise ValueError(f"{type(obj).__name__} has no field {head!r} (from {key!r})")
        if rest:
            nested.setdefault(head, {})[rest] = v
        else:
            top[head] = v
    for head, sub in nested.items():
        top[head] = _assign(getattr(obj, head), sub)
    return replace(obj, **top)


def realistic_spec(
    target: PlatformSpec,
    reference: PlatformSpec,
    cal: Calibration,
    reynolds_exponent: float,
    anchor: DragAnchor,
    payload_kg: float = 0.0,
) -> PlatformSpec:
    """The realistic platform itself: ``target`` with :func:`realistic_values` set (what
    :func:`realistic_document` writes and ``load_platform`` reads back, without the file), for
    calibrations that are never written, e.g. the draws of the calibration band."""
    vals = realistic_values(
        target, reference, cal, reynolds_exponent, anchor, target_payload_kg=payload_kg
    )
    return _assign(target, vals)


def realistic_document(
    target: PlatformSpec,
    reference: PlatformSpec,
    cal: Calibration,
    reynolds_exponent: float,
    anchor: DragAnchor,
    source: str,
    name: str,
    payload_kg: float = 0.0,
) -> dict[str, Any]:
    """A platform file (mapping) that extends ``target`` with the transferred values."""
    vals = realistic_values(
        target, reference, cal, reynolds_exponent, anchor, target_payload_kg=payload_kg
    )
    _, drag_why = drag_area_m2(target, reference, cal, anchor)
    re_t, re_ref = (
        hover_reynolds(target, payload_kg),
        hover_reynolds(reference, REFERENCE_PAYLOAD_KG),
    )
    own_airframe = same_airframe(target, reference)
    why = {
        "rotor.induced_power_factor": "the M100's effective kappa (1.15 x rotor factor)",
        "rotor.blade_cd0": (
            f"the M100's effective Cd0 x (Re {re_t:.3g} / {re_ref:.3g})^-{reynolds_exponent:g}"
        ),
        "rotor.rotor_drag_coefficient": "dimensionless (H = c T mu): the M100's value",
        "rotor.wake_interference": "dimensionless: the M100's value (0 unless variant wake)",
        "rotor.induced_mu_slope": "dimensionless: the M100's value (0 unless advance_ratio)",
        "drag_coefficient": (
            f"airframe C_d A {drag_why}, on this file's frontal area {target.frontal_area_m2:g} m^2"
        ),
    }  # fmt: skip
    if own_airframe:
        why["rotor.blade_cd0"] = "the M100's effective Cd0 (the calibrated airframe: as fitted)"
        why["drag_coefficient"] = (
            f"the fitted body C_d A {cal.drag_area_m2:.4f} m^2 (the calibrated airframe), on this "
            f"file's frontal area {target.frontal_area_m2:g} m^2"
        )
    doc: dict[str, Any] = {
        "extends": target.name,
        "name": name,
        "description": (
            f"{target.description} - realistic parameter set ({cal.physics} physics, "
            f"drag area from the {anchor.anchor} anchor)"
        ),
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
        # not from the fit: the measured anchor's drag area of another airframe
        own = key == "drag_coefficient" and anchor.anchor == "measured" and not own_airframe
        node[parts[-1]] = {"value": value, "source": why[key] if own else f"{source}: {why[key]}"}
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
