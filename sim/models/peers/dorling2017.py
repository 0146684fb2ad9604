"""Dorling et al. (2017): hover-based power, energy linear in flight time."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from sim.models.peers.base import (
    CONFIRMED_IMPLEMENTATION,
    CONFIRMED_ORIGINAL,
    J_PER_WH,
    FlightFeatures,
    G,
    PeerModel,
    Provenance,
    Vehicle,
)
from sim.physics.aero import ideal_hover_power

__all__ = ["Dorling2017"]

_PY = (
    "Python implementation in the public code index quoting the paper's Eqs. (2)-(3) and "
    "'fitted constants (p. 73)', file id 55631524202; alpha, beta also in three other files"
)


class Dorling2017(PeerModel):
    """Dorling, Heinrichs, Messier & Magierowski (2017), IEEE TSMC 47:70-85,
    doi:10.1109/TSMC.2016.2582745 ("Vehicle routing problems for drone delivery").

    Hover-based power, energy linear in flight time:

    - ``variant="theory"`` (their derivation): ``P = (W_f + m)^(3/2) sqrt(g^3 / (2 rho zeta h))``
      with ``W_f`` the frame mass, ``m`` battery + payload mass (kg), ``zeta`` the disc area of
      one rotor, ``h`` the number of rotors; so ``W_f + m`` is the total mass. Energy
      ``E = P t_air / eta`` over the airborne time (take-off + cruise + landing + hover); the
      ideal power is divided by a fitted overall efficiency ``eta`` (closed-form least squares
      on ``E = (1/eta) P t_air``). Unfitted default ``eta = 1`` (the ideal form as derived).
    - ``variant="linear"`` (their linear approximation): ``P = alpha m + beta`` with ``m``
      battery + payload; ``alpha, beta`` fitted (non-negative least squares). The unfitted
      defaults ``alpha = 46.7 W/kg, beta = 26.9 W`` are their values for their test hexacopter
      (``h = 6``, ``W_f = 1.5 kg``, ``zeta = 0.2 m^2``, ``rho = 1.204 kg/m^3``), read in an
      implementation quoting p. 73. They are the least-squares line through Eq. (2) for that
      vehicle over ``m`` = 0-3 kg (46.66 W/kg, 26.91 W; tests/test_peers.py), so the quoted
      numbers are consistent with the quoted equation and vehicle.
    """

    name = "dorling2017"
    citation = "Dorling et al. (2017), IEEE TSMC 47:70-85, doi:10.1109/TSMC.2016.2582745"
    reference: ClassVar[tuple[str, ...]] = ("dorling2017",)
    published: ClassVar[dict[str, float]] = {"eta": 1.0, "alpha_w_per_kg": 46.7, "beta_w": 26.9}
    VARIANTS: ClassVar[tuple[str, ...]] = ("theory", "linear")
    #: Their test vehicle (Eq. (2) parameters), as read; used only by the tests.
    TEST_VEHICLE: ClassVar[dict[str, float]] = {
        "n_rotors": 6,
        "frame_mass_kg": 1.5,
        "rotor_area_m2": 0.2,
        "air_density_kgm3": 1.204,
    }
    _SCOPE = Provenance(
        "scope",
        "energy consumption varies approximately linearly with payload and battery weight",
        CONFIRMED_ORIGINAL,
        "abstract, arXiv:1608.02305 (ar5iv copy)",
        "equation",
    )
    _VEHICLE = Provenance(
        "test vehicle",
        "h = 6, W_f = 1.5 kg, zeta = 0.2 m^2, rho = 1.204 kg/m^3",
        CONFIRMED_IMPLEMENTATION,
        _PY,
        "their test vehicle",
    )
    PROVENANCE: ClassVar[tuple[Provenance, ...]] = (
        _SCOPE,
        Provenance(
            "Eq. (2)",
            "P = (W_f + m)^1.5 sqrt(g^3 / (2 rho zeta h)), E = P t_air / eta (eta: ours)",
            CONFIRMED_IMPLEMENTATION,
            _PY,
            "equation",
        ),
        _VEHICLE,
    )
    PROVENANCE_LINEAR: ClassVar[tuple[Provenance, ...]] = (
        _SCOPE,
        Provenance("Eq. (3)", "p(m) = alpha m + beta", CONFIRMED_IMPLEMENTATION, _PY, "equation"),
        Provenance(
            "alpha, beta",
            "46.7 W/kg, 26.9 W (= least-squares line of Eq. (2), m = 0-3 kg, their vehicle)",
            CONFIRMED_IMPLEMENTATION,
            f"{_PY} (p. 73)",
            "start value (fitted)",
        ),
        _VEHICLE,
    )

    def __init__(
        self,
        vehicle: Vehicle | Mapping[str, Any] | None = None,
        variant: str = "theory",
        **params: float,
    ) -> None:
        if variant not in self.VARIANTS:
            raise ValueError(
                f"dorling2017: variant must be one of {self.VARIANTS}, got {variant!r}"
            )
        super().__init__(vehicle, **params)
        self.variant = variant
        self.free_parameters = ("eta",) if variant == "theory" else ("alpha_w_per_kg", "beta_w")

    def provenance(self) -> tuple[Provenance, ...]:
        """Provenance of the implemented variant."""
        return self.PROVENANCE if self.variant == "theory" else self.PROVENANCE_LINEAR

    def ideal_power_w(self, f: FlightFeatures) -> np.ndarray:
        """``(W_f + m)^1.5 sqrt(g^3 / (2 rho zeta h))`` in W (ideal hover power of that weight)."""
        zeta = math.pi * self.vehicle.rotor_radius_m**2
        # = (m g)^1.5 / sqrt(2 rho zeta h): the ideal momentum-theory hover power
        return ideal_hover_power(f.mass_kg * G, f.rho, zeta * self.vehicle.n_rotors)

    def _power_w(self, f: FlightFeatures, p: Mapping[str, float]) -> np.ndarray:
        if self.variant == "theory":
            if p["eta"] <= 0:
                raise ValueError(f"dorling2017: eta must be positive, got {p['eta']}")
            return self.ideal_power_w(f) / p["eta"]
        m = self.vehicle.battery_mass_kg + f.payload_kg
        return p["alpha_w_per_kg"] * m + p["beta_w"]

    def _phase_energy_j(self, f: FlightFeatures, p: Mapping[str, float]) -> dict[str, np.ndarray]:
        pw = self._power_w(f, p)
        return {
            "takeoff": pw * f.takeoff_s,
            "cruise": pw * f.cruise_s,
            "landing": pw * f.landing_s,
            "hover": pw * f.hover_s,
        }

    def _fit(self, f: FlightFeatures, y_wh: np.ndarray) -> dict[str, float]:
        t = f.airborne_s / J_PER_WH
        if self.variant == "theory":
            (inv_eta,) = self._nnls((self.ideal_power_w(f) * t)[:, None], y_wh, "dorling2017.fit")
            if inv_eta <= 0:
                raise ValueError("dorling2017.fit: fitted 1/eta is zero")
            return {"eta": float(1.0 / inv_eta)}
        m = self.vehicle.battery_mass_kg + f.payload_kg
        alpha, beta = self._nnls(np.column_stack([m * t, t]), y_wh, "dorling2017.fit")
        return {"alpha_w_per_kg": float(alpha), "beta_w": float(beta)}
