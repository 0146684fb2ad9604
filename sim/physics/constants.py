"""Physical constants and unit factors, each defined once for the whole project."""

from __future__ import annotations

import math

__all__ = [
    "ISA_SEA_LEVEL_DENSITY_KGM3",
    "J_PER_WH",
    "KELVIN_OFFSET",
    "REFERENCE_AIR_DENSITY_KGM3",
    "RPM_TO_RAD_S",
    "SECONDS_PER_HOUR",
    "STANDARD_GRAVITY_MS2",
    "STANDARD_PRESSURE_PA",
]

#: Standard acceleration of gravity (3rd CGPM, 1901; ISO 80000-3), m/s^2.
STANDARD_GRAVITY_MS2 = 9.80665
#: Seconds per hour.
SECONDS_PER_HOUR = 3600.0
#: Joules per watt-hour.
J_PER_WH = SECONDS_PER_HOUR
#: ICAO / ISA standard sea-level air density (ICAO Doc 7488), kg/m^3.
ISA_SEA_LEVEL_DENSITY_KGM3 = 1.225
#: Round reference air density, kg/m^3, at which the hover ratios that do not depend on density
#: in momentum theory are evaluated (the figure of merit, the Reynolds-number ratio of the
#: parameter transfer). Deliberately not the ISA value: the absolute Reynolds numbers are quoted
#: in the realistic platform files' sources, and the ratios move in their last digits with the
#: density, so changing it would change stored results without changing any physics.
REFERENCE_AIR_DENSITY_KGM3 = 1.2
#: ICAO / ISA standard sea-level pressure, Pa.
STANDARD_PRESSURE_PA = 101325.0
#: 0 degrees Celsius in kelvin.
KELVIN_OFFSET = 273.15
#: Revolutions per minute to radians per second.
RPM_TO_RAD_S = 2.0 * math.pi / 60.0
