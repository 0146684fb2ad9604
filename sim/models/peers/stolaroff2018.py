"""Stolaroff et al. (2018): momentum-theory hover and level-flight power."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from sim.models.peers.base import (
    CONFIRMED_IMPLEMENTATION,
    J_PER_WH,
    UNCONFIRMED,
    FlightFeatures,
    G,
    PeerModel,
    Provenance,
    Vehicle,
    level_flight_forces,
)
from sim.physics.aero import ideal_hover_power, induced_velocity

__all__ = ["Stolaroff2018"]

_TOSN = "bettisfr/MDPN_TOSN src/model/energy.cpp"
_QIN = (
    "stolaroff_drone.py in the public code index (file id 52242697455), after Qin & "
    "Pournaras (2023) App. A Eqs. 13-17"
)
_AWE = "rymanderson/drone_awe README.md (Momentum Theory)"


class Stolaroff2018(PeerModel):
    """Stolaroff et al. (2018), Nat. Commun. 9:409, doi:10.1038/s41467-017-02411-5.

    Momentum-theory power of a multirotor, in SI units, ``A = n pi R^2``:

    - steady level flight at airspeed ``V``: drag ``D = 0.5 rho (Cd A) V^2``, angle of attack
      ``alpha = arctan(D / W)``, induced velocity ``v_i`` from
      ``v_i = T / (2 rho A sqrt((V cos alpha)^2 + (V sin alpha + v_i)^2))`` (Glauert; the same
      root as the quartic of the implementations, :func:`sim.physics.aero.induced_velocity`),
      power ``P = T (V sin alpha + v_i) / eta``;
    - hover: ``P = T^(3/2) / sqrt(2 rho A) / eta`` with ``T = W``;
    - take-off, landing and hover at altitude are costed at hover power (the model describes
      hover and level flight only; our reading); ground idle is outside it.

    ``variant="published"`` (default): thrust ``T = W + D`` (scalar sum) and no avionics term,
    as both public implementations that reproduce the paper's equations have it; the paper's own
    Methods could not be read offline (:meth:`provenance`). Free parameter: ``eta`` (closed-form
    least squares on ``E = (1/eta) E_ideal``); unfitted default ``eta = 0.7``, the
    implementation's value.

    ``variant="vector_avionics"``: this project's earlier reading, kept for comparison, not a
    published form: ``T = sqrt(W^2 + D^2)`` (the vector sum, as drone_awe writes it for a
    "modified set" of Stolaroff's equations) plus an avionics power ``P_av`` while airborne,
    with ``eta`` and ``p_avionics_w`` fitted together (non-negative least squares on
    ``E = (1/eta) E_ideal + P_av t``).

    Payload drag is not added in either variant (the Rodrigues payload hangs inside the frame's
    wake; our reading); the body drag area is the platform file's.
    """

    name = "stolaroff2018"
    citation = "Stolaroff et al. (2018), Nat. Commun. 9:409, doi:10.1038/s41467-017-02411-5"
    reference: ClassVar[tuple[str, ...]] = ("stolaroff2018",)
    published: ClassVar[dict[str, float]] = {"eta": 0.7, "p_avionics_w": 0.0}
    VARIANTS: ClassVar[tuple[str, ...]] = ("published", "vector_avionics")
    PROVENANCE: ClassVar[tuple[Provenance, ...]] = (
        Provenance(
            "thrust",
            "T = W + D (scalar sum)",
            CONFIRMED_IMPLEMENTATION,
            f"{_TOSN}; {_QIN} (Eq. 13); the paper's Methods not readable offline",
            "equation",
        ),
        Provenance(
            "angle of attack",
            "alpha = arctan(D / W)",
            CONFIRMED_IMPLEMENTATION,
            f"{_TOSN}; {_QIN} (Eq. 14: D = W tan alpha)",
            "equation",
        ),
        Provenance(
            "level-flight power",
            "P = T (V sin alpha + v_i) / eta, Glauert v_i",
            CONFIRMED_IMPLEMENTATION,
            f"{_TOSN}; {_QIN} (Eqs. 15-16)",
            "equation",
        ),
        Provenance(
            "hover power",
            "P = T^1.5 / (eta sqrt(2 rho A)); the brief's 'Eq. 10' number not verified",
            CONFIRMED_IMPLEMENTATION,
            f"{_TOSN}; {_QIN} (Eq. 17)",
            "equation",
        ),
        Provenance(
            "avionics",
            "none",
            CONFIRMED_IMPLEMENTATION,
            f"{_TOSN}; {_QIN} (absent in both)",
            "equation",
        ),
        Provenance(
            "eta",
            "0.7",
            CONFIRMED_IMPLEMENTATION,
            f"{_TOSN} (eta = 0.7); the paper's value unconfirmed",
            "start value (fitted)",
        ),
    )
    PROVENANCE_VECTOR: ClassVar[tuple[Provenance, ...]] = (
        Provenance(
            "thrust",
            "T = sqrt(W^2 + D^2) (vector sum; project variant, not the published form)",
            UNCONFIRMED,
            f"{_AWE} writes it so for a 'modified set' of Stolaroff's equations",
            "equation",
        ),
        *PROVENANCE[1:4],
        Provenance(
            "avionics",
            "P_av while airborne (project variant; absent in the implementations)",
            UNCONFIRMED,
            "this project (issue 14)",
            "equation",
        ),
        PROVENANCE[5],
    )

    def __init__(
        self,
        vehicle: Vehicle | Mapping[str, Any] | None = None,
        variant: str = "published",
        **params: float,
    ) -> None:
        if variant not in self.VARIANTS:
            raise ValueError(
                f"stolaroff2018: variant must be one of {self.VARIANTS}, got {variant!r}"
            )
        super().__init__(vehicle, **params)
        self.variant = variant
        self.free_parameters = ("eta",) if variant == "published" else ("eta", "p_avionics_w")
        if variant == "published" and self.params["p_avionics_w"] != 0:
            raise ValueError("stolaroff2018: the published form has no avionics term")

    def provenance(self) -> tuple[Provenance, ...]:
        """Provenance of the implemented variant."""
        return self.PROVENANCE if self.variant == "published" else self.PROVENANCE_VECTOR

    def level_forces(
        self, f: FlightFeatures
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Weight, drag, thrust and ``sin(alpha)`` in level flight at the cruise airspeed."""
        v = f.cruise_airspeed_ms
        if self.variant == "vector_avionics":
            return level_flight_forces(f.mass_kg, v, f.rho, self.vehicle.drag_area_m2)
        w = f.mass_kg * G
        d = 0.5 * f.rho * self.vehicle.drag_area_m2 * v**2
        return w, d, w + d, d / np.hypot(w, d)  # alpha = arctan(D/W)

    def ideal_power_w(self, f: FlightFeatures) -> dict[str, np.ndarray]:
        """Ideal (``eta = 1``, no avionics) power per phase, W."""
        a = self.vehicle.disc_area_m2
        hover = ideal_hover_power(f.mass_kg * G, f.rho, a)
        v = f.cruise_airspeed_ms
        _, _, t, sin_a = self.level_forces(f)
        cos_a = np.sqrt(1.0 - sin_a**2)
        vi = induced_velocity(t, v * cos_a, v * sin_a, f.rho, a)
        return {"takeoff": hover, "cruise": t * (v * sin_a + vi), "landing": hover, "hover": hover}

    def _ideal_energy_j(self, f: FlightFeatures) -> dict[str, np.ndarray]:
        p = self.ideal_power_w(f)
        return {
            "takeoff": p["takeoff"] * f.takeoff_s,
            "cruise": p["cruise"] * f.cruise_s,
            "landing": p["landing"] * f.landing_s,
            "hover": p["hover"] * f.hover_s,
        }

    def _phase_energy_j(self, f: FlightFeatures, p: Mapping[str, float]) -> dict[str, np.ndarray]:
        if p["eta"] <= 0:
            raise ValueError(f"stolaroff2018: eta must be positive, got {p['eta']}")
        out = {k: v / p["eta"] for k, v in self._ideal_energy_j(f).items()}
        if self.variant == "vector_avionics":
            out["avionics"] = p["p_avionics_w"] * f.airborne_s
        return out

    def _fit(self, f: FlightFeatures, y_wh: np.ndarray) -> dict[str, float]:
        ideal = np.sum(np.vstack(list(self._ideal_energy_j(f).values())), axis=0) / J_PER_WH
        if self.variant == "published":
            (inv_eta,) = self._nnls(ideal[:, None], y_wh, "stolaroff2018.fit")
            p_av = 0.0
        else:
            x = np.column_stack([ideal, f.airborne_s / J_PER_WH])
            inv_eta, p_av = self._nnls(x, y_wh, "stolaroff2018.fit")
        if inv_eta <= 0:
            raise ValueError(
                "stolaroff2018.fit: fitted 1/eta is zero; the data do not support the model"
            )
        out = {"eta": float(1.0 / inv_eta)}
        if self.variant != "published":
            out["p_avionics_w"] = float(p_av)
        return out
