"""D'Andrea (2014): energy per distance from lift-to-drag ratio and efficiency."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from sim.models.peers.base import (
    CONFIRMED_IMPLEMENTATION,
    J_PER_WH,
    UNCONFIRMED,
    FlightFeatures,
    PeerModel,
    Provenance,
)

__all__ = ["DAndrea2014"]

_AWE = (
    "rymanderson/drone_awe classes.py (__getPowerDandrea: 'powerelectronics = 0.1 # kW, "
    "estimate from paper')"
)
_CLASS = "DandreaEnergyModel class docstring in the public code index, file id 39731068554"
_NOTES = (
    "lecture notes quoting the editorial (MICRO-502, file id 6720565767): 0.59 kW for 2 kg at "
    "45 km/h; about 0.39 kWh within 10 km against a 30 km/h headwind"
)


class DAndrea2014(PeerModel):
    """D'Andrea (2014), "Guest editorial: Can drones deliver?", IEEE Trans. Autom. Sci. Eng.
    11(3):647-648, doi:10.1109/TASE.2014.2326952 (venue confirmed from an implementation and a
    reference list; not IEEE Spectrum).

    Energy per distance, in the published units (kWh/km, kg, kW, km/h):
    ``e = (m_p + m_v) / (370 eta r) + p / u``, with ``370 ~ 3600 / g`` (kWh/km per kg of weight
    over unit L/D and efficiency), ``r`` the lift-to-drag ratio, ``eta`` the power-transfer
    efficiency, ``p`` the avionics power and ``u`` the cruise speed. A flight's energy is
    ``E = 1000 e d_km`` Wh with ``d_km = path_length_m / 1000`` and ``u = 3.6 speed_ms`` (the
    commanded cruise speed), i.e. the published form: no hover, climb or idle terms.

    Values used as defaults: ``eta = 0.5``, ``r = 3``, ``p = 0.1 kW``. ``p = 0.1 kW`` is read in
    an implementation ("estimate from paper"); ``eta = 0.5`` and ``r = 3`` (and a 4 kg vehicle)
    are only what reproduces the editorial's worked example as quoted second-hand (0.59 kW for a
    2 kg payload at 45 km/h, and about 0.39 kWh for 10 km against a 30 km/h headwind; both
    reproduced in tests/test_peers.py): as read, unconfirmed. Only the product ``eta r`` is
    identifiable from energies; ``fit`` solves the closed-form non-negative least squares
    ``E = a (m d) + b (d/u)`` for ``a = 1000/(370 eta r)`` and ``b = 1000 p``, keeps ``eta`` at
    its current value and reports ``lift_to_drag = 1000/(370 eta a)``.
    """

    name = "dandrea2014"
    citation = "D'Andrea (2014), IEEE T-ASE 11:647, doi:10.1109/TASE.2014.2326952"
    reference: ClassVar[tuple[str, ...]] = ("dandrea2014",)
    published: ClassVar[dict[str, float]] = {"eta": 0.5, "lift_to_drag": 3.0, "p_avionics_kw": 0.1}
    free_parameters: ClassVar[tuple[str, ...]] = ("lift_to_drag", "p_avionics_kw")
    #: The editorial's rounded constant, kWh/km per kg (3600 s/h / 9.81 m/s^2 = 367).
    K370: ClassVar[float] = 370.0
    PROVENANCE: ClassVar[tuple[Provenance, ...]] = (
        Provenance(
            "venue",
            "IEEE T-ASE 11(3):647-648, doi:10.1109/TASE.2014.2326952",
            CONFIRMED_IMPLEMENTATION,
            f"{_CLASS}; a paper's reference list (file id 53199386140)",
            "equation",
        ),
        Provenance(
            "energy per distance",
            "e = (m_p + m_v) / (370 eta r) + p / u",
            CONFIRMED_IMPLEMENTATION,
            f"{_CLASS}; {_AWE}",
            "equation",
        ),
        Provenance("p", "0.1 kW", CONFIRMED_IMPLEMENTATION, _AWE, "start value (fitted)"),
        Provenance(
            "eta",
            "0.5 (only eta r is identifiable)",
            UNCONFIRMED,
            f"consistent with the worked example ({_NOTES}) for r = 3, m_v = 4 kg",
            "fixed",
        ),
        Provenance(
            "r (L/D)",
            "3",
            UNCONFIRMED,
            f"drone_awe's 'quick estimate'; consistent with the worked example ({_NOTES})",
            "start value (fitted)",
        ),
    )

    @staticmethod
    def _terms(f: FlightFeatures) -> tuple[np.ndarray, np.ndarray]:
        if np.any(f.speed_ms <= 0):
            raise ValueError(
                f"dandrea2014: speed_ms must be positive; flights "
                f"{f.flight[f.speed_ms <= 0][:10].tolist()} have none"
            )
        d_km = f.path_length_m / 1000.0
        return f.mass_kg * d_km, d_km / (3.6 * f.speed_ms)

    def _phase_energy_j(self, f: FlightFeatures, p: Mapping[str, float]) -> dict[str, np.ndarray]:
        if p["eta"] <= 0 or p["lift_to_drag"] <= 0:
            raise ValueError("dandrea2014: eta and lift_to_drag must be positive")
        md, d_over_u = self._terms(f)
        kwh_lift = md / (self.K370 * p["eta"] * p["lift_to_drag"])
        kwh_av = p["p_avionics_kw"] * d_over_u
        return {"cruise": kwh_lift * 1000.0 * J_PER_WH, "avionics": kwh_av * 1000.0 * J_PER_WH}

    def _fit(self, f: FlightFeatures, y_wh: np.ndarray) -> dict[str, float]:
        md, d_over_u = self._terms(f)
        a, b = self._nnls(
            np.column_stack([md * 1000.0 / self.K370, d_over_u * 1000.0]), y_wh, "dandrea2014.fit"
        )
        if a <= 0:
            raise ValueError("dandrea2014.fit: fitted 1/(eta r) is zero")
        return {"lift_to_drag": float(1.0 / (a * self.params["eta"])), "p_avionics_kw": float(b)}
