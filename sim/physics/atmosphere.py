"""Atmosphere: moist-air density, ISA pressure with altitude, constant wind + Dryden turbulence.

Conventions: the world frame is ENU (x east, y north, z up). ``wind_enu_ms`` is the velocity OF
THE AIR (the direction it blows towards), so a vehicle's air-relative velocity is
``v_ground - wind``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.physics.constants import KELVIN_OFFSET, STANDARD_PRESSURE_PA
from sim.physics.jit import kernel

__all__ = [
    "DRY_AIR_GAS_CONSTANT",
    "Environment",
    "WindField",
    "air_density",
    "dryden_advance",
    "dryden_output",
    "moist_air_density",
    "pressure_at_altitude",
    "saturation_vapour_pressure",
]

# Specific gas constant of dry air, J/(kg K); the value used by Choi (2026) sec 2.3.
DRY_AIR_GAS_CONSTANT = 287.05
# Magnus-Tetens (Bolton 1980) saturation vapour pressure constants, as quoted by Choi (2026) [21].
MAGNUS_E0_PA = 611.2
MAGNUS_A = 17.67
MAGNUS_B_C = 243.5
# Ratio (1 - eps) with eps = R_d/R_v = 0.622: moist-air density correction (Choi 2026 sec 2.3).
VAPOUR_CORRECTION = 0.378
# ICAO / ISA standard atmosphere (ISO 2533): troposphere lapse rate and the exponent g0 M / (R L).
ISA_LAPSE_K_PER_M = 0.0065
ISA_EXPONENT = 5.255877
# MIL-F-8785C low-altitude Dryden model (valid below 1000 ft): heights are in feet.
FT_PER_M = 1.0 / 0.3048
DRYDEN_MIN_HEIGHT_FT = 10.0
DRYDEN_MAX_HEIGHT_FT = 1000.0
# Airspeed floor for the Dryden time scales L/V (the model is undefined at V = 0; hover uses the
# frozen-turbulence time scale at this speed). Engineering choice.
DRYDEN_MIN_AIRSPEED_MS = 1.0


@kernel
def saturation_vapour_pressure(temperature_c: float) -> float:
    """Saturation vapour pressure over water (Pa): 611.2 exp(17.67 T / (T + 243.5))."""
    return MAGNUS_E0_PA * math.exp(MAGNUS_A * temperature_c / (temperature_c + MAGNUS_B_C))


def moist_air_density(
    temperature_c: float, relative_humidity_pct: float, pressure_pa: float = STANDARD_PRESSURE_PA
) -> float:
    """Moist-air density (kg/m^3), Choi (2026) sec 2.3: rho = (P - 0.378 Pv) / (R_d (T+273.15)).

    ``Pv = RH/100 * 611.2 exp(17.67 T / (T + 243.5))``.

    Raises:
        ValueError: temperature below -100 C or above 60 C, RH outside [0, 100], or
            non-positive pressure.
    """
    _check_air(temperature_c, relative_humidity_pct, pressure_pa)
    return _moist_air_density(temperature_c, relative_humidity_pct, pressure_pa)


def _check_air(temperature_c: float, relative_humidity_pct: float, pressure_pa: float) -> None:
    if not (-100.0 <= temperature_c <= 60.0):
        raise ValueError(f"temperature_c must be in [-100, 60] C, got {temperature_c!r}")
    if not (0.0 <= relative_humidity_pct <= 100.0):
        raise ValueError(
            f"relative_humidity_pct must be in [0, 100], got {relative_humidity_pct!r}"
        )
    if not pressure_pa > 0.0:
        raise ValueError(f"pressure_pa must be positive, got {pressure_pa!r}")


@kernel
def _moist_air_density(temperature_c: float, relative_humidity_pct: float, pressure_pa: float):
    pv = relative_humidity_pct / 100.0 * saturation_vapour_pressure(temperature_c)
    return (pressure_pa - VAPOUR_CORRECTION * pv) / (
        DRY_AIR_GAS_CONSTANT * (temperature_c + KELVIN_OFFSET)
    )


def pressure_at_altitude(
    altitude_m: float, sea_level_pa: float = STANDARD_PRESSURE_PA, temperature_c: float = 15.0
) -> float:
    """ISA troposphere pressure (Pa) at ``altitude_m`` above sea level.

    ``p = p0 (1 - L h / T0)^(g0 M / (R L))`` with ``T0`` the sea-level temperature
    ``temperature_c`` and ``L = 0.0065 K/m`` (ISO 2533). Valid below 11 km.
    """
    t0 = temperature_c + KELVIN_OFFSET
    if not (-500.0 <= altitude_m <= 11000.0):
        raise ValueError(f"altitude_m must be in [-500, 11000] m, got {altitude_m!r}")
    if t0 <= 0.0:
        raise ValueError(f"temperature_c must be above absolute zero, got {temperature_c!r}")
    return _isa_pressure(altitude_m, sea_level_pa, temperature_c)


@kernel
def _isa_pressure(altitude_m: float, sea_level_pa: float, temperature_c: float) -> float:
    t0 = temperature_c + KELVIN_OFFSET
    return sea_level_pa * (1.0 - ISA_LAPSE_K_PER_M * altitude_m / t0) ** ISA_EXPONENT


@kernel
def air_density(
    temperature_c: float,
    relative_humidity_pct: float,
    pressure_pa: float,
    site_elevation_m: float,
    height_m: float,
) -> float:
    """Moist-air density (kg/m^3) at ``height_m`` above a site (:meth:`Environment.density`,
    whose arguments it takes as floats and does not check)."""
    if height_m == 0.0 and site_elevation_m == 0.0:
        p = pressure_pa
    else:
        t_sea = temperature_c + ISA_LAPSE_K_PER_M * site_elevation_m
        p = _isa_pressure(site_elevation_m + height_m, pressure_pa, t_sea)
    t = temperature_c - ISA_LAPSE_K_PER_M * height_m
    return _moist_air_density(t, relative_humidity_pct, p)


@dataclass(frozen=True)
class Environment:
    """Ambient conditions of one simulation.

    ``temperature_c`` and ``relative_humidity_pct`` are at the site (ground level);
    ``pressure_pa`` is the sea-level (QNH-like) pressure, so the site's ground pressure follows
    from ``site_elevation_m`` through the ISA lapse. ``wind_enu_ms`` is the air's velocity
    (direction it blows towards) in ENU; ``turbulence_sigma_ms`` is the horizontal Dryden
    turbulence intensity (sigma_u = sigma_v), 0 disables turbulence.
    """

    temperature_c: float = 25.0
    relative_humidity_pct: float = 50.0
    pressure_pa: float = STANDARD_PRESSURE_PA
    wind_enu_ms: tuple[float, float, float] = (0.0, 0.0, 0.0)
    turbulence_sigma_ms: float = 0.0
    site_elevation_m: float = 0.0

    def __post_init__(self) -> None:
        if len(self.wind_enu_ms) != 3 or not all(math.isfinite(w) for w in self.wind_enu_ms):
            raise ValueError(f"wind_enu_ms must be 3 finite numbers, got {self.wind_enu_ms!r}")
        if not (self.turbulence_sigma_ms >= 0.0 and math.isfinite(self.turbulence_sigma_ms)):
            raise ValueError(
                f"turbulence_sigma_ms must be finite and >= 0, got {self.turbulence_sigma_ms!r}"
            )
        # validates temperature, humidity and pressure ranges
        moist_air_density(self.temperature_c, self.relative_humidity_pct, self.pressure_pa)

    def temperature_at(self, height_m: float = 0.0) -> float:
        """Air temperature (C) at ``height_m`` above the site, ISA lapse from the site value."""
        return self.temperature_c - ISA_LAPSE_K_PER_M * height_m

    def pressure_at(self, height_m: float = 0.0) -> float:
        """Static pressure (Pa) at ``height_m`` above the site."""
        t_sea = self.temperature_c + ISA_LAPSE_K_PER_M * self.site_elevation_m
        return pressure_at_altitude(self.site_elevation_m + height_m, self.pressure_pa, t_sea)

    def density(self, height_m: float = 0.0) -> float:
        """Moist-air density (kg/m^3) at ``height_m`` above the site (RH held constant).

        At the defaults (25 C, 50 % RH, 101325 Pa, sea level, height 0) this is exactly the
        paper's moist-air formula.
        """
        if height_m == 0.0 and self.site_elevation_m == 0.0:
            p = self.pressure_pa
        else:
            p = self.pressure_at(height_m)  # checks the altitude range
        _check_air(self.temperature_at(height_m), self.relative_humidity_pct, p)
        return air_density(
            self.temperature_c,
            self.relative_humidity_pct,
            self.pressure_pa,
            self.site_elevation_m,
            float(height_m),
        )


@kernel
def dryden_scales(height_m: float, sigma_horizontal_ms: float) -> tuple[float, float, float]:
    """MIL-F-8785C low-altitude Dryden scales: (L_uv_m, L_w_m, sigma_w_ms).

    With h in feet (clamped to [10, 1000] ft): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
    sigma_u / sigma_w = 1 / (0.177 + 0.000823 h)^0.4. ``sigma_horizontal_ms`` is sigma_u.
    """
    h_ft = min(max(height_m * FT_PER_M, DRYDEN_MIN_HEIGHT_FT), DRYDEN_MAX_HEIGHT_FT)
    f = 0.177 + 0.000823 * h_ft
    l_uv_m = h_ft / f**1.2 / FT_PER_M
    l_w_m = h_ft / FT_PER_M
    sigma_w = sigma_horizontal_ms * f**0.4
    return l_uv_m, l_w_m, sigma_w


@kernel
def _dryden_chain(x1: float, x2: float, d: float, z1: float, z2: float) -> tuple[float, float]:
    """Exact update of x1' = (-x1 + q w)/tau, x2' = (x1 - x2)/tau over d = dt/tau.

    Normalised so that the stationary covariance is [[1/2, 1/4], [1/4, 1/4]] (unit white
    noise intensity times tau). Transition: e^{-d} [[1, 0], [d, 1]]; process covariance
    Q11 = (1 - e^{-2d})/2, Q12 = (1 - e^{-2d}(2d + 1))/4, Q22 = (1 - e^{-2d}(2d^2 + 2d + 1))/4.
    """
    e = math.exp(-d)
    e2 = e * e
    y1 = e * x1
    y2 = e * (d * x1 + x2)
    q11 = 0.5 * (1.0 - e2)
    q12 = 0.25 * (1.0 - e2 * (2.0 * d + 1.0))
    q22 = 0.25 * (1.0 - e2 * (2.0 * d * d + 2.0 * d + 1.0))
    l11 = math.sqrt(max(q11, 0.0))
    l21 = q12 / l11 if l11 > 0.0 else 0.0
    l22 = math.sqrt(max(q22 - l21 * l21, 0.0))
    return y1 + l11 * z1, y2 + l21 * z1 + l22 * z2


@kernel
def dryden_advance(dt, height_m, airspeed_ms, sigma_ms, xu, xv1, xv2, xw1, xw2, n0, n1, n2, n3, n4):
    """The Dryden states (:class:`WindField`) advanced exactly over ``dt`` > 0 at the given height
    and airspeed, with five standard normal draws: ``(xu, xv1, xv2, xw1, xw2)``."""
    l_uv, l_w, _ = dryden_scales(height_m, sigma_ms)
    v = max(airspeed_ms, DRYDEN_MIN_AIRSPEED_MS)
    # u: Ornstein-Uhlenbeck with unit stationary variance, exact update
    a = math.exp(-dt * v / l_uv)
    xu = a * xu + math.sqrt(max(0.0, 1.0 - a * a)) * n0
    xv1, xv2 = _dryden_chain(xv1, xv2, dt * v / l_uv, n1, n2)
    xw1, xw2 = _dryden_chain(xw1, xw2, dt * v / l_w, n3, n4)
    return xu, xv1, xv2, xw1, xw2


@kernel
def dryden_output(height_m, sigma_ms, xu, xv1, xv2, xw1, xw2, ux, uy):
    """Turbulence velocity (ENU, m/s) of the Dryden states (:class:`WindField`); ``(ux, uy)`` the
    unit horizontal direction of the mean wind (u axis)."""
    _, _, sigma_w = dryden_scales(height_m, sigma_ms)
    # output of (1 + sqrt3 tau s)/(1 + tau s)^2 = sqrt3 x1 + (1 - sqrt3) x2 has stationary
    # variance 1 in these normalised states (3/2 + 2 sqrt3 (1 - sqrt3)/4 + (1 - sqrt3)^2/4).
    s3 = math.sqrt(3.0)
    tu = sigma_ms * xu
    tv = sigma_ms * (s3 * xv1 + (1.0 - s3) * xv2)
    tw = sigma_w * (s3 * xw1 + (1.0 - s3) * xw2)
    # rotate (u along mean wind, v to its left) into ENU
    return ux * tu - uy * tv, uy * tu + ux * tv, tw


class WindField:
    """Constant wind plus optional Dryden turbulence (MIL-F-8785C low altitude), deterministic.

    Turbulence components are along the mean-wind direction (u), horizontal-perpendicular (v)
    and vertical (w); with no mean wind u is along east. u uses the first-order Dryden form
    ``sigma sqrt(2L/(pi V)) / (1 + (L/V) s)``; v and w the second-order form
    ``sigma sqrt(L/(pi V)) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2``. Both are propagated with
    their EXACT discretisation for the elapsed time (so results do not depend on the step size
    used to reach a given time, for constant V and h), scaled so the stationary standard
    deviation equals sigma. State starts from a stationary draw. Random numbers come from
    ``np.random.default_rng(seed)``.
    """

    def __init__(self, env: Environment, seed: int) -> None:
        self.env = env
        self._rng = np.random.default_rng(seed)
        self._mean = tuple(float(w) for w in env.wind_enu_ms)
        self._sigma = float(env.turbulence_sigma_ms)
        wx, wy = self._mean[0], self._mean[1]
        norm = math.hypot(wx, wy)
        self._ux, self._uy = (wx / norm, wy / norm) if norm > 0.0 else (1.0, 0.0)
        self._t = 0.0
        self._h = 10.0
        self._v = DRYDEN_MIN_AIRSPEED_MS
        # states: u (1st order, unit-variance normalised), v and w (2-state chains)
        if self._sigma > 0.0:
            n = self._rng.standard_normal(5)
            self._xu = float(n[0])
            # stationary covariance of the normalised 2-state chain is [[1/2, 1/4], [1/4, 1/4]]
            # (tau-free after normalising by tau); draw it exactly via its Cholesky factor.
            self._xv = self._stationary_pair(float(n[1]), float(n[2]))
            self._xw = self._stationary_pair(float(n[3]), float(n[4]))
        else:
            self._xu, self._xv, self._xw = 0.0, (0.0, 0.0), (0.0, 0.0)

    @staticmethod
    def _stationary_pair(z1: float, z2: float) -> tuple[float, float]:
        # Cholesky of [[1/2, 1/4], [1/4, 1/4]]: l11 = sqrt(1/2), l21 = sqrt(1/8), l22 = sqrt(1/8)
        a = math.sqrt(0.5) * z1
        return a, math.sqrt(0.125) * z1 + math.sqrt(0.125) * z2

    def _advance(self, dt: float) -> None:
        if dt <= 0.0 or self._sigma == 0.0:
            return
        n = self._rng.standard_normal(5)
        self._xu, xv1, xv2, xw1, xw2 = dryden_advance(
            dt, self._h, self._v, self._sigma, self._xu, *self._xv, *self._xw, *n.tolist()
        )
        self._xv, self._xw = (xv1, xv2), (xw1, xw2)

    def _turbulence(self) -> tuple[float, float, float]:
        if self._sigma == 0.0:
            return 0.0, 0.0, 0.0
        return dryden_output(
            self._h, self._sigma, self._xu, *self._xv, *self._xw, self._ux, self._uy
        )

    def step(self, dt: float) -> None:
        """Advance the turbulence state by ``dt`` seconds (at the last height/airspeed)."""
        if not dt >= 0.0:
            raise ValueError(f"dt must be >= 0, got {dt!r}")
        self._advance(dt)
        self._t += dt

    def velocity(self, t_s: float, height_m: float, airspeed_ms: float) -> np.ndarray:
        """Air velocity (ENU, m/s) at time ``t_s``; advances the state from the last time.

        ``t_s`` must be non-decreasing between calls. ``height_m`` (above ground) and
        ``airspeed_ms`` set the Dryden length and time scales for the elapsed interval.
        """
        if t_s < self._t - 1e-12:
            raise ValueError(f"t_s must be non-decreasing: got {t_s} after {self._t}")
        self._h = float(height_m)
        self._v = float(airspeed_ms)
        self._advance(t_s - self._t)
        self._t = max(self._t, t_s)
        tx, ty, tz = self._turbulence()
        m = self._mean
        return np.array((m[0] + tx, m[1] + ty, m[2] + tz))
