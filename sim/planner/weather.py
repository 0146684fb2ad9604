"""Weather for the planner: an Environment from a meteorological wind, wind files along a route."""

from __future__ import annotations

import bisect
import csv
import math
import os
import pathlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from sim.planner.base import PlannerError, one_line, rel_path

if TYPE_CHECKING:  # numpy and the physics load when a weather is made, not on import
    from sim.physics.atmosphere import Environment


#: Largest wind direction accepted (deg, either sign): one turn.  A direction is an angle
#: modulo 360; a number far beyond (1e300) is a mistake, and its sine is meaningless.
MAX_DIRECTION_DEG = 360.0


def weather(
    wind_speed_ms: float = 0.0,
    wind_from_deg: float = 0.0,
    temperature_c: float | None = None,
    relative_humidity_pct: float | None = None,
    turbulence_sigma_ms: float = 0.0,
    site_elevation_m: float = 0.0,
) -> Environment:
    """Environment from a meteorological wind (speed, direction it blows FROM, deg from north).

    A wind from ``wind_from_deg`` moves the air towards ``wind_from_deg + 180``, so the ENU
    air velocity is ``(-s sin(d), -s cos(d), 0)``.  ``temperature_c`` and
    ``relative_humidity_pct`` default to :class:`~sim.physics.atmosphere.Environment`'s.

    Raises:
        PlannerError: negative or non-finite speed / turbulence, a direction beyond +-360 deg,
            humidity outside 0-100 %, temperature outside -60..60 C.
    """
    from sim.physics.atmosphere import Environment

    if temperature_c is None:
        temperature_c = Environment.temperature_c
    if relative_humidity_pct is None:
        relative_humidity_pct = Environment.relative_humidity_pct
    for name, v in (
        ("wind speed", wind_speed_ms),
        ("wind direction", wind_from_deg),
        ("temperature", temperature_c),
        ("humidity", relative_humidity_pct),
        ("turbulence sigma", turbulence_sigma_ms),
        ("site elevation", site_elevation_m),
    ):
        if not math.isfinite(v):
            raise PlannerError(f"{name} must be a finite number, got {v!r}")
    if abs(wind_from_deg) > MAX_DIRECTION_DEG:
        raise PlannerError(
            f"wind direction must be within +-{MAX_DIRECTION_DEG:g} deg, got {wind_from_deg:g}"
        )
    if wind_speed_ms < 0.0:
        raise PlannerError(f"wind speed must be >= 0 m/s, got {wind_speed_ms:g}")
    if turbulence_sigma_ms < 0.0:
        raise PlannerError(f"turbulence sigma must be >= 0 m/s, got {turbulence_sigma_ms:g}")
    if not 0.0 <= relative_humidity_pct <= 100.0:
        raise PlannerError(f"humidity must be within 0-100 %, got {relative_humidity_pct:g}")
    # -60..60 C spans the recorded surface extremes; the battery model is not meant beyond
    if not -60.0 <= temperature_c <= 60.0:
        raise PlannerError(f"temperature must be within -60..60 C, got {temperature_c:g}")
    wind = (*wind_enu(wind_speed_ms, wind_from_deg), 0.0)
    try:
        return Environment(
            temperature_c=temperature_c,
            relative_humidity_pct=relative_humidity_pct,
            wind_enu_ms=wind,
            turbulence_sigma_ms=turbulence_sigma_ms,
            site_elevation_m=site_elevation_m,
        )
    except ValueError as exc:
        raise PlannerError(one_line(exc)) from None


def _interp(x: float, xs: tuple[float, ...], ys: tuple[float, ...]) -> float:
    """Linear interpolation in ascending ``xs``, the end values beyond them."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    k = bisect.bisect_right(xs, x) - 1
    return ys[k] + (x - xs[k]) / (xs[k + 1] - xs[k]) * (ys[k + 1] - ys[k])


#: Columns of a wind file (names like the command-line options); ``time_s`` and ``height_m``
#: are optional.
WIND_FILE_COLUMNS: tuple[str, ...] = ("time_s", "height_m", "wind_speed_ms", "wind_from_deg")


def wind_enu(speed_ms: float, from_deg: float) -> tuple[float, float]:
    """(east, north) air velocity (m/s, towards) of a meteorological wind (``from_deg`` FROM)."""
    d = math.radians(from_deg)
    # + 0.0 turns -0.0 into 0.0 for a calm wind
    return -speed_ms * math.sin(d) + 0.0, -speed_ms * math.cos(d) + 0.0


@dataclass(frozen=True)
class WindProfile:
    """Mean wind along the flight from a wind file: air velocity by time and height.

    Attributes:
        source: the file it was read from.
        times_s: the file's distinct times (s after take-off), ascending (``(0.0,)`` without
            a ``time_s`` column).
        profiles: per time, ``(heights_m, east_ms, north_ms)`` ascending in height.

    :meth:`velocity_enu` interpolates linearly in height at each time, then linearly in time
    between the two nearest times; outside the file's range the nearest value holds.  The air
    velocity (east, north) is interpolated, not speed and direction (no wrap-around at north).
    """

    source: str
    times_s: tuple[float, ...]
    profiles: tuple[tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]], ...]

    def velocity_enu(self, t_s: float, height_m: float) -> tuple[float, float, float]:
        """Air velocity (east, north, up) in m/s at ``t_s`` after take-off and ``height_m``."""

        def at(k: int) -> tuple[float, float]:
            h, e, n = self.profiles[k]
            return _interp(height_m, h, e), _interp(height_m, h, n)

        ts = self.times_s
        if t_s <= ts[0] or len(ts) == 1:
            e, n = at(0)
        elif t_s >= ts[-1]:
            e, n = at(len(ts) - 1)
        else:
            k = bisect.bisect_right(ts, t_s) - 1
            w = (t_s - ts[k]) / (ts[k + 1] - ts[k])
            (e0, n0), (e1, n1) = at(k), at(k + 1)
            e, n = e0 + w * (e1 - e0), n0 + w * (n1 - n0)
        return e + 0.0, n + 0.0, 0.0

    @property
    def max_speed_ms(self) -> float:
        """The largest wind speed in the file (m/s)."""
        return max(
            math.hypot(e, n) for _, es, ns in self.profiles for e, n in zip(es, ns, strict=True)
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON dictionary."""
        return {"source": self.source, "times_s": list(self.times_s),
                "profiles": [[list(x) for x in p] for p in self.profiles]}  # fmt: skip


def load_wind_file(path: str | os.PathLike[str], name: str | None = None) -> WindProfile:
    """Read a wind file: CSV with a header naming columns of :data:`WIND_FILE_COLUMNS`.

    ``wind_speed_ms`` and ``wind_from_deg`` (meteorological: the direction the wind blows FROM,
    degrees clockwise from north, within +-360) are required; ``time_s`` (seconds after
    take-off) and ``height_m`` (above the take-off ground) are optional: without them the wind
    is the same at every time / height.  Blank lines and lines starting with ``#`` are skipped
    (no header or data row can start so); errors give the file's own line numbers.  One row is
    a constant wind.  The file is read through :func:`sim.infiles.read_text` (a regular file of
    at most 16 MiB); errors name the line and column, never the file's content.  ``name``: how
    errors name the file (default: its path).

    Raises:
        PlannerError: unreadable file, unknown or missing columns, a non-number, a negative
            speed, time or height, a direction beyond +-360 deg, or the same (time, height)
            twice.
    """
    from sim.infiles import InputFileError, hint, read_text

    p = pathlib.Path(path)
    name = name if name is not None else rel_path(p)
    try:
        text = read_text(p, "wind file", name)
    except InputFileError as exc:
        raise PlannerError(one_line(exc)) from None
    rows: list[tuple[int, list[str]]] = []
    reader = csv.reader(text.splitlines())
    try:
        for r in reader:
            if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#"):
                rows.append((reader.line_num, [c.strip() for c in r]))
    except csv.Error:
        raise PlannerError(f"wind file {name}: line {reader.line_num} is not CSV") from None
    if not rows:
        raise PlannerError(f"wind file {name} is empty")
    head_line, head = rows[0]
    expected = (f"wind file {name}: header must name distinct columns of "
                f"{', '.join(WIND_FILE_COLUMNS)} (line {head_line})")  # fmt: skip
    for k, c in enumerate(head):
        if c not in WIND_FILE_COLUMNS:
            # the cell is not repeated (the file may not be a wind file at all): its position,
            # and the column it may be a misspelling of
            raise PlannerError(f"{expected}; column {k + 1} of {len(head)} is not one of them"
                               f"{hint(c, WIND_FILE_COLUMNS)}")  # fmt: skip
    if len(set(head)) != len(head):
        raise PlannerError(f"{expected}; a column is named twice")
    for c in ("wind_speed_ms", "wind_from_deg"):
        if c not in head:
            raise PlannerError(f"wind file {name}: column {c} is missing")
    if len(rows) < 2:
        raise PlannerError(f"wind file {name} has no data rows")
    table: dict[float, dict[float, tuple[float, float]]] = {}
    for i, r in rows[1:]:
        if len(r) != len(head):
            raise PlannerError(f"wind file {name}: line {i} has {len(r)} values, not {len(head)}")
        try:
            v = {c: float(x) for c, x in zip(head, r, strict=True)}
        except ValueError:
            raise PlannerError(f"wind file {name}: line {i} holds a non-number") from None
        if not all(math.isfinite(x) for x in v.values()):
            raise PlannerError(f"wind file {name}: line {i} holds a non-finite number")
        t, h, s = v.get("time_s", 0.0), v.get("height_m", 0.0), v["wind_speed_ms"]
        if t < 0.0 or h < 0.0 or s < 0.0:
            raise PlannerError(
                f"wind file {name}: line {i}: time, height and wind speed must be >= 0"
            )
        if abs(v["wind_from_deg"]) > MAX_DIRECTION_DEG:
            raise PlannerError(
                f"wind file {name}: line {i}: wind_from_deg must be within "
                f"+-{MAX_DIRECTION_DEG:g} deg"
            )
        if h in table.setdefault(t, {}):
            raise PlannerError(f"wind file {name}: line {i} repeats time {t:g} s, height {h:g} m")
        table[t][h] = wind_enu(s, v["wind_from_deg"])
    times = tuple(sorted(table))
    profiles = []
    for t in times:
        hs = sorted(table[t])
        profiles.append(
            (tuple(hs), tuple(table[t][h][0] for h in hs), tuple(table[t][h][1] for h in hs))
        )
    return WindProfile(name, times, tuple(profiles))
