"""Air temperature of a flight that logged none: a constant, or climate normals by month and hour.

The Rodrigues et al. (2021) logs carry no temperature, but density (and so every rotor power)
depends on it by ~0.17 %/K. :class:`Climate` gives a flight's temperature from its date and
local start time:

- ``model: constant``: ``constant_c`` for every flight;
- ``model: diurnal``: the month's mean daily minimum at ``min_hour`` and mean daily maximum at
  ``max_hour`` (local time), joined by half cosines (rising from ``min_hour`` to ``max_hour``,
  falling over the remaining hours to the next minimum), the usual shape of the fair-weather
  diurnal cycle (e.g. the WAVE model of Reicosky et al. 1989, Agric. For. Meteorol. 46:193).

Months without normals fall back to ``constant_c``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["Climate"]

_MODELS = ("constant", "diurnal")


@dataclass(frozen=True)
class Climate:
    """Temperature model of the flights (module docstring)."""

    model: str = "constant"
    constant_c: float = 20.0
    monthly_max_c: tuple[tuple[int, float], ...] = ()
    monthly_min_c: tuple[tuple[int, float], ...] = ()
    min_hour: float = 6.0
    max_hour: float = 15.0

    def __post_init__(self) -> None:
        if self.model not in _MODELS:
            raise ValueError(f"climate model must be one of {_MODELS}, got {self.model!r}")
        if not 0.0 <= self.min_hour < self.max_hour < 24.0:
            raise ValueError(
                f"climate hours must satisfy 0 <= min_hour < max_hour < 24, got "
                f"{self.min_hour}, {self.max_hour}"
            )
        hi, lo = dict(self.monthly_max_c), dict(self.monthly_min_c)
        if set(hi) != set(lo):
            raise ValueError("monthly_max_c and monthly_min_c must cover the same months")
        bad = [m for m in hi if hi[m] < lo[m] or not 1 <= m <= 12]
        if bad:
            raise ValueError(f"climate months {bad}: max below min or month outside 1-12")

    @classmethod
    def from_mapping(cls, cfg: Mapping[str, Any]) -> Climate:
        """From ``{model, constant_c, monthly_max_c: {month: C}, monthly_min_c, min_hour,
        max_hour}``; unknown keys raise ``ValueError``."""
        unknown = set(cfg) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"unknown climate key(s): {sorted(unknown)}")
        kw: dict[str, Any] = dict(cfg)
        for k in ("monthly_max_c", "monthly_min_c"):
            kw[k] = tuple(sorted((int(m), float(t)) for m, t in (cfg.get(k) or {}).items()))
        for k in ("constant_c", "min_hour", "max_hour"):
            if k in kw:
                kw[k] = float(kw[k])
        return cls(**kw)

    def temperature(self, date: object, local_time: object = "12:00") -> float:
        """Temperature (C) of a flight on ``date`` (YYYY-MM-DD) starting at ``local_time``
        (HH:MM)."""
        if self.model == "constant":
            return self.constant_c
        try:
            month = int(str(date)[5:7])
            hh, mm = str(local_time).split(":")[:2]
            hour = int(hh) + int(mm) / 60.0
        except ValueError:
            return self.constant_c
        hi, lo = dict(self.monthly_max_c), dict(self.monthly_min_c)
        if month not in hi:
            return self.constant_c
        return lo[month] + self.diurnal_fraction(hour) * (hi[month] - lo[month])

    def diurnal_fraction(self, hour: float) -> float:
        """0 at the daily minimum, 1 at the maximum (half cosines between)."""
        a, b = self.min_hour, self.max_hour
        if a <= hour <= b:
            return 0.5 - 0.5 * math.cos(math.pi * (hour - a) / (b - a))
        fall = (hour - b) % 24.0
        return 0.5 + 0.5 * math.cos(math.pi * fall / (24.0 - (b - a)))
