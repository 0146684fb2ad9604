"""Kirschstein (2020), with its 2022 corrigendum: induced, profile, parasite and avionics power."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from sim.models.peers.base import (
    CONFIRMED_IMPLEMENTATION,
    CONFIRMED_ORIGINAL,
    J_PER_WH,
    UNCONFIRMED,
    FlightFeatures,
    G,
    PeerModel,
    Provenance,
    level_flight_forces,
)
from sim.physics.aero import advance_ratio, induced_velocity, profile_power, tip_speed_from_thrust

__all__ = ["Kirschstein2020"]

_UNITY = (
    "KirchsteinECM.cs + Globals.cs (Unity drone simulator) in the public code index, file ids "
    "7988792169 and 7860193436, citing Kirschstein (2020) and Zhang et al. (2021)"
)


class Kirschstein2020(PeerModel):
    """Kirschstein (2020), Transp. Res. D 78:102209, doi:10.1016/j.trd.2019.102209, with the
    corrigendum Transp. Res. D 111:103457 (2022), doi:10.1016/j.trd.2022.103457.

    Power per flight phase from helicopter momentum theory (``W`` weight, ``A = n pi R^2``):

    ``P = [kappa T v_i + D V + P_profile] / eta + P_avio / eta_c``

    - level flight at airspeed ``V``: ``D = 0.5 rho (Cd A) V^2``, ``T = sqrt(W^2 + D^2)``
      (the implementation's ``T`` at flight-path angle 0), ``v_i`` from Glauert
      (:func:`sim.physics.aero.induced_velocity`; the disc tilts by ``arctan(D/W)``);
    - profile power ``k2 W^(3/2) + k3 W^(1/2) V^2`` as implemented, which is
      ``P_0(W) (1 + 3 mu^2)`` with ``P_0 = (sigma Cd0 / 8) rho A (Omega R)^3``, the tip speed
      ``Omega R = sqrt(W / (C_T rho A))`` of the rotor carrying ``W`` and ``mu = V / (Omega R)``
      (:func:`sim.physics.aero.profile_power` with ``K = 3``, the corrigendum's multiplier;
      ``k3 / k2 = 3 C_T rho A`` is our identification of the implementation's two factors with the
      rotor constants of the platform file);
    - vertical flight at rate ``v_z`` (climb > 0, descent < 0), ``T = W``:
      ``v_i = -v_z/2 + sqrt(v_z^2/4 + v_h^2)``, ``v_h = sqrt(T / (2 rho A))``, mechanical power
      ``T (v_z + kappa v_i) + P_0`` (climb adds the work ``W v_z``; slow descent uses the same
      momentum branch, an approximation outside its strict validity, floored at ``P_0``) — our
      reading: the implementation found has no vertical phase;
    - avionics ``P_avio / eta_c`` while airborne (``eta_c`` the battery charging efficiency);
      ground idle is outside the model.

    The original and the corrigendum could not be read offline; the form is that of one public
    implementation and of issue 14 (``1 + 3 mu^2``, the avionics term), see :meth:`provenance`.
    Rotor constants (``kappa, sigma, Cd0, C_T``) and the drag area come from ``Vehicle`` (for the
    M100, the platform file's estimates). Free parameters: ``eta`` and ``p_avionics_w``, fitted
    together by non-negative least squares on ``E = (1/eta) E_mech + (P_avio/eta_c) t_air``
    (closed form); only ``P_avio / eta_c`` is identifiable, so ``eta_c`` stays at its default
    0.9 (the implementation's) and scales the reported ``p_avionics_w`` only. Unfitted defaults
    ``eta = 0.73``, ``P_avio = 10 W`` (the implementation's).
    """

    name = "kirschstein2020"
    citation = (
        "Kirschstein (2020), Transp. Res. D 78:102209, doi:10.1016/j.trd.2019.102209; "
        "corrigendum Transp. Res. D 111:103457 (2022), doi:10.1016/j.trd.2022.103457"
    )
    reference: ClassVar[tuple[str, ...]] = ("kirschstein2020", "kirschstein2022")
    published: ClassVar[dict[str, float]] = {
        "eta": 0.73,
        "p_avionics_w": 10.0,
        "eta_charge": 0.9,
    }
    free_parameters: ClassVar[tuple[str, ...]] = ("eta", "p_avionics_w")
    #: The corrigendum's profile-power multiplier K in ``1 + K mu^2``.
    PROFILE_K: ClassVar[float] = 3.0
    PROVENANCE: ClassVar[tuple[Provenance, ...]] = (
        Provenance(
            "scope",
            "energy model for drone parcel delivery vs Diesel and electric trucks",
            CONFIRMED_ORIGINAL,
            "abstract as quoted by dronelife.com (2020-04-23) and suasnews.com",
            "equation",
        ),
        Provenance(
            "power",
            "[kappa T v_i + D V + k2 W^1.5 + k3 W^0.5 V^2] / eta + P_avio / eta_c",
            CONFIRMED_IMPLEMENTATION,
            _UNITY,
            "equation",
        ),
        Provenance(
            "thrust",
            "T = sqrt(W^2 + D^2) in level flight",
            CONFIRMED_IMPLEMENTATION,
            _UNITY,
            "equation",
        ),
        Provenance(
            "profile multiplier",
            "(1 + 3 mu^2) (corrigendum)",
            UNCONFIRMED,
            "issue 14's reading of doi:10.1016/j.trd.2022.103457; corrigendum not readable "
            "offline; the implementation's k2, k3 do not fix K",
            "fixed",
        ),
        Provenance(
            "vertical flight",
            "T (v_z + kappa v_i) + P_0 (our reading)",
            UNCONFIRMED,
            "not in the implementation found; this project's momentum-theory reading",
            "equation",
        ),
        Provenance(
            "eta",
            "0.73",
            CONFIRMED_IMPLEMENTATION,
            f"{_UNITY} (PwrXferEffic); the paper's value unconfirmed",
            "start value (fitted)",
        ),
        Provenance(
            "P_avio",
            "10 W",
            CONFIRMED_IMPLEMENTATION,
            f"{_UNITY} (AvionicsPwr); the paper's value unconfirmed",
            "start value (fitted)",
        ),
        Provenance(
            "eta_c",
            "0.9 (only P_avio / eta_c is identifiable)",
            CONFIRMED_IMPLEMENTATION,
            f"{_UNITY} (BatChargingEffic); the paper's value unconfirmed",
            "fixed",
        ),
    )

    def _tip_speed_ms(self, f: FlightFeatures) -> np.ndarray:
        """``Omega R = sqrt(W / (C_T rho A))`` of the rotors carrying the weight ``W``."""
        veh = self.vehicle
        return tip_speed_from_thrust(f.mass_kg * G, f.rho, veh.disc_area_m2, veh.thrust_coefficient)

    def profile_power_w(self, f: FlightFeatures, v_air: np.ndarray) -> np.ndarray:
        """``P_0(W) (1 + 3 mu^2)``, ``mu = V / (Omega R)`` (= ``k2 W^1.5 + k3 W^0.5 V^2``)."""
        veh = self.vehicle
        tip = self._tip_speed_ms(f)
        mu = advance_ratio(v_air, tip)
        return profile_power(
            f.rho,
            veh.disc_area_m2,
            tip,
            veh.blade_solidity,
            veh.blade_drag_coefficient,
            mu,
            self.PROFILE_K,
        )

    def level_power_w(self, f: FlightFeatures) -> np.ndarray:
        """Mechanical power in level flight at the cruise airspeed (eta = 1, no avionics)."""
        veh = self.vehicle
        v = f.cruise_airspeed_ms
        _, d, t, sin_a = level_flight_forces(f.mass_kg, v, f.rho, veh.drag_area_m2)
        cos_a = np.sqrt(1.0 - sin_a**2)
        vi = induced_velocity(t, v * cos_a, v * sin_a, f.rho, veh.disc_area_m2)
        return veh.induced_power_factor * t * vi + d * v + self.profile_power_w(f, v)

    def vertical_power_w(self, f: FlightFeatures, v_z: np.ndarray) -> np.ndarray:
        """Mechanical power in vertical flight at rate ``v_z`` (eta = 1, no avionics)."""
        veh = self.vehicle
        t = f.mass_kg * G
        vh2 = t / (2.0 * f.rho * veh.disc_area_m2)
        vi = -v_z / 2.0 + np.sqrt(v_z**2 / 4.0 + vh2)
        p0 = self.profile_power_w(f, np.zeros_like(t))
        return np.maximum(t * (v_z + veh.induced_power_factor * vi), 0.0) + p0

    def _mech_energy_j(self, f: FlightFeatures) -> dict[str, np.ndarray]:
        zero = np.zeros_like(f.mass_kg)
        return {
            "takeoff": self.vertical_power_w(f, f.climb_rate_ms) * f.takeoff_s,
            "cruise": self.level_power_w(f) * f.cruise_s,
            "landing": self.vertical_power_w(f, -f.descent_rate_ms) * f.landing_s,
            "hover": self.vertical_power_w(f, zero) * f.hover_s,
        }

    def _phase_energy_j(self, f: FlightFeatures, p: Mapping[str, float]) -> dict[str, np.ndarray]:
        if p["eta"] <= 0 or p["eta_charge"] <= 0:
            raise ValueError(
                f"kirschstein2020: eta and eta_charge must be positive, got {p['eta']}, "
                f"{p['eta_charge']}"
            )
        out = {k: v / p["eta"] for k, v in self._mech_energy_j(f).items()}
        out["avionics"] = p["p_avionics_w"] / p["eta_charge"] * f.airborne_s
        return out

    def _fit(self, f: FlightFeatures, y_wh: np.ndarray) -> dict[str, float]:
        mech = np.sum(np.vstack(list(self._mech_energy_j(f).values())), axis=0) / J_PER_WH
        x = np.column_stack([mech, f.airborne_s / J_PER_WH])
        inv_eta, p_av_eff = self._nnls(x, y_wh, "kirschstein2020.fit")
        if inv_eta <= 0:
            raise ValueError("kirschstein2020.fit: fitted 1/eta is zero")
        return {
            "eta": float(1.0 / inv_eta),
            "p_avionics_w": float(p_av_eff * self.params["eta_charge"]),
        }
