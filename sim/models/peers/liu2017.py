"""Liu, Sengupta & Kurzhanskiy (2017): induced + profile + parasite power, fitted coefficients."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from scipy import optimize

from sim.models.peers.base import (
    CONFIRMED_IMPLEMENTATION,
    CONFIRMED_ORIGINAL,
    FlightFeatures,
    G,
    PeerModel,
    Provenance,
    Vehicle,
)

__all__ = ["Liu2017"]

#: Bisection steps of the force balance (halves [0, pi/2] to below 1e-17 rad).
_BISECTION_STEPS = 64
_CPP = "C++ EnergyModel (get_alpha, get_P_*) in the public code index, file id 31320917625"
_PY = "saychuwho/drone_trajectory controllers/drone_controller/energy_model.py"


class Liu2017(PeerModel):
    """Liu, Sengupta & Kurzhanskiy (2017), ICUAS 2017, doi:10.1109/ICUAS.2017.7991310.

    "A power consumption model for multi-rotor small unmanned aircraft systems": induced +
    profile + parasite power from helicopter theory, coefficients estimated from 3DR IRIS+
    flights. Implemented in its published form (thrust ``T`` in N, speeds in m/s):

    - vertical flight / hover at climb rate ``v_z`` (negative in descent), ``T = W``:
      ``P = k1 T [v_z/2 + sqrt((v_z/2)^2 + T/k2^2)] + c2 T^(3/2)``
    - horizontal flight at airspeed ``V``: the angle of attack ``alpha`` of the rotor disc solves
      the force balance ``tan(alpha) (W - c5 (V cos alpha)^2) = c4 V^2`` (:meth:`angle_of_attack`),
      ``T = sqrt((W - c5 (V cos alpha)^2)^2 + (c4 V^2)^2)``,
      ``P = (c1 + c2) T^(3/2) + c4 V^3`` with ``c1 = k1/k2`` (``c3 = c6 = 0``, as published)
    - ground idle: not modelled (0).

    Published coefficients (IRIS+ fit): ``k1 = 0.8554``, ``k2 = 0.3051 (kg/m)^0.5``,
    ``c2 = 0.3177 (m/kg)^0.5``, ``c4 = 0.0296 kg/m``, ``c5 = 0.0279 kg/m`` (``c1 = k1/k2 =
    2.8037``). They absorb the test air density and the powertrain efficiency, so no ``rho`` or
    ``eta`` appears. Read in two independent implementations, not in the paper
    (:meth:`provenance`). The flight summary has no attitude, so ``alpha`` comes from the force
    balance (the implementations' other option is the measured pitch).

    Which paper: Choi (2026) cites "Liu et al. 2017, Sensors 17:345" (route planning, which
    uses a model of this kind); we implement the ICUAS model because it is the published,
    parameterised multirotor power model that the routing literature builds on.

    Free parameters (fitted, bounded > 0, ``scipy.optimize.least_squares``): ``k1`` and ``c4``
    by default — the induced-power scale (which sets the hover coefficient ``k1/k2 + c2`` and
    differs most between vehicles: rotor size) and the parasite coefficient (which also sets
    ``alpha``). ``c2`` is nearly collinear with ``k1`` in whole-flight energies (both multiply
    ``T^1.5``; only the climb term separates them), and ``k2`` (climb inflow) and ``c5`` (lift
    from forward motion) are shape constants the energies barely constrain, so they stay at the
    published values unless ``free=`` includes them.
    """

    name = "liu2017"
    citation = "Liu, Sengupta & Kurzhanskiy (2017), ICUAS, doi:10.1109/ICUAS.2017.7991310"
    reference: ClassVar[tuple[str, ...]] = ("liu2017",)
    published: ClassVar[dict[str, float]] = {
        "k1": 0.8554,
        "k2": 0.3051,
        "c2": 0.3177,
        "c4": 0.0296,
        "c5": 0.0279,
    }
    free_parameters: ClassVar[tuple[str, ...]] = ("k1", "c4")
    PROVENANCE: ClassVar[tuple[Provenance, ...]] = (
        Provenance(
            "scope",
            "IRIS+ quadrotor; model from the helicopter literature",
            CONFIRMED_ORIGINAL,
            "abstract (synapsesocial.com record of doi:10.1109/ICUAS.2017.7991310)",
            "equation",
        ),
        Provenance(
            "vertical power",
            "k1 T [v_z/2 + sqrt((v_z/2)^2 + T/k2^2)] + c2 T^1.5",
            CONFIRMED_IMPLEMENTATION,
            f"{_CPP}; {_PY}",
            "equation",
        ),
        Provenance(
            "horizontal power",
            "(k1/k2 + c2) T^1.5 + c4 V^3, T = sqrt((W - c5 (V cos a)^2)^2 + (c4 V^2)^2)",
            CONFIRMED_IMPLEMENTATION,
            _CPP,
            "equation",
        ),
        Provenance(
            "angle of attack",
            "tan a (W - c5 (V cos a)^2) = c4 V^2",
            CONFIRMED_IMPLEMENTATION,
            f"{_CPP} (get_alpha)",
            "equation",
        ),
        Provenance(
            "k1", "0.8554", CONFIRMED_IMPLEMENTATION, f"{_PY}; {_CPP}", "start value (fitted)"
        ),
        Provenance("k2", "0.3051 (kg/m)^0.5", CONFIRMED_IMPLEMENTATION, f"{_PY}; {_CPP}"),
        Provenance("c2", "0.3177 (m/kg)^0.5", CONFIRMED_IMPLEMENTATION, f"{_PY}; {_CPP}"),
        Provenance(
            "c4", "0.0296 kg/m", CONFIRMED_IMPLEMENTATION, f"{_PY}; {_CPP}", "start value (fitted)"
        ),
        Provenance("c5", "0.0279 kg/m", CONFIRMED_IMPLEMENTATION, f"{_PY}; {_CPP}"),
        Provenance(
            "c3, c6", "0 (assumed in the paper)", CONFIRMED_IMPLEMENTATION, f"{_PY}; {_CPP}"
        ),
    )

    def __init__(
        self,
        vehicle: Vehicle | Mapping[str, Any] | None = None,
        free: tuple[str, ...] | None = None,
        **params: float,
    ) -> None:
        super().__init__(vehicle, **params)
        if free is not None:
            bad = sorted(set(free) - set(self.published))
            if bad or not free:
                raise ValueError(
                    f"liu2017: free parameters must be a non-empty subset of "
                    f"{', '.join(self.published)}; got {free}"
                )
            self.free_parameters = tuple(free)

    @staticmethod
    def vertical_power_w(t: np.ndarray, v_z: np.ndarray, p: Mapping[str, float]) -> np.ndarray:
        """``k1 T [v_z/2 + sqrt((v_z/2)^2 + T/k2^2)] + c2 T^1.5``."""
        return (
            p["k1"] * t * (v_z / 2 + np.sqrt((v_z / 2) ** 2 + t / p["k2"] ** 2)) + p["c2"] * t**1.5
        )

    @staticmethod
    def angle_of_attack(w: np.ndarray, v: np.ndarray, c4: float, c5: float) -> np.ndarray:
        """Disc angle of attack (rad) from ``tan(a) (W - c5 (V cos a)^2) = c4 V^2``.

        Solved by bisection on ``[0, pi/2]`` of ``g(a) = W sin a - c5 V^2 sin a cos^2 a -
        c4 V^2 cos a`` (the balance times ``cos a``): ``g(0) = -c4 V^2 <= 0`` and
        ``g(pi/2) = W > 0``, so a root is bracketed (the smallest one where there are several).
        """
        w, v = np.broadcast_arrays(np.asarray(w, float), np.asarray(v, float))
        if np.any(w <= 0):
            raise ValueError("liu2017.angle_of_attack: weight must be positive")
        v2 = v * v

        def g(a: np.ndarray) -> np.ndarray:
            s, c = np.sin(a), np.cos(a)
            return w * s - c5 * v2 * s * c * c - c4 * v2 * c

        lo = np.zeros_like(w)
        hi = np.full_like(w, np.pi / 2)
        for _ in range(_BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            neg = g(mid) < 0
            lo = np.where(neg, mid, lo)
            hi = np.where(neg, hi, mid)
        return 0.5 * (lo + hi)

    @classmethod
    def forward_power_w(cls, w: np.ndarray, v: np.ndarray, p: Mapping[str, float]) -> np.ndarray:
        """``(c1 + c2) T^1.5 + c4 V^3`` with ``T = sqrt((W - c5 (V cos a)^2)^2 + (c4 V^2)^2)``."""
        ca = np.cos(cls.angle_of_attack(w, v, p["c4"], p["c5"]))
        t = np.sqrt((w - p["c5"] * (v * ca) ** 2) ** 2 + (p["c4"] * v**2) ** 2)
        return (p["k1"] / p["k2"] + p["c2"]) * t**1.5 + p["c4"] * v**3

    def _phase_energy_j(self, f: FlightFeatures, p: Mapping[str, float]) -> dict[str, np.ndarray]:
        w = f.mass_kg * G
        zero = np.zeros_like(w)
        return {
            "takeoff": self.vertical_power_w(w, f.climb_rate_ms, p) * f.takeoff_s,
            "cruise": self.forward_power_w(w, f.cruise_airspeed_ms, p) * f.cruise_s,
            "landing": self.vertical_power_w(w, -f.descent_rate_ms, p) * f.landing_s,
            "hover": self.vertical_power_w(w, zero, p) * f.hover_s,
        }

    def _fit(self, f: FlightFeatures, y_wh: np.ndarray) -> dict[str, float]:
        names = self.free_parameters
        x0 = np.array([self.params[k] for k in names])
        if len(y_wh) < len(names):
            raise ValueError(f"liu2017.fit: {len(y_wh)} flights for {len(names)} parameters")

        def resid(x: np.ndarray) -> np.ndarray:
            p = {**self.params, **dict(zip(names, x, strict=True))}
            return self._energy_wh(f, p) - y_wh

        res = optimize.least_squares(
            resid,
            x0,
            bounds=(1e-9, np.inf),
            x_scale="jac",
            xtol=1e-14,
            ftol=1e-14,
            gtol=1e-14,
            max_nfev=2000,
        )
        if not res.success:
            raise RuntimeError(f"liu2017.fit did not converge: {res.message}")
        return dict(zip(names, (float(v) for v in res.x), strict=True))
