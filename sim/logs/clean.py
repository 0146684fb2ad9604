"""Cleaning that real flight logs need: named rules, each reporting what it did per flight.

Each rule is a function ``rule(log, params, ...) -> Note`` that changes ``log.samples`` in
place (or not) and returns a :class:`Note` (rule name, what was done, how many samples). Time
windows whose energy is unknown (long gaps, long runs of missing current, isolated voltage
dropouts) are added to ``log.meta["excluded_windows"]``; the calibration drops every state that
overlaps one. :func:`clean_log` runs them in order:

1. ``time_restarts``: a time stamp that does not increase splits a stream (a log restart or a
   clock jump); the longest increasing run is kept (done while assembling; reported here).
2. ``sample_rates``: each message's median rate; the battery stream is the time base (a rate
   below ``min_battery_rate_hz`` is reported as too coarse to resolve the phases).
3. ``time_gaps``: battery samples further apart than ``max_gap_s``: the interval is excluded.
4. ``missing_current``: NaN (or missing) current or voltage samples: runs up to ``max_fill_s``
   are interpolated linearly, longer runs are excluded windows.
5. ``current_offset``: the current with the motors off (disarmed; or motor outputs at zero):
   a median below ``-offset_tolerance_a`` is a sensor offset and is removed from every sample
   (a positive one is real standby consumption and is kept, reported).
6. ``voltage_dropout``: a terminal voltage that the current does not explain, i.e. below
   ``(1 - dropout_fraction)`` of the open-circuit estimate ``max over the previous
   dropout_window_s of (V + I R)`` even with ``resistance_margin`` x the pack's resistance: a
   sensor or connection fault, not the battery. A dropout that lasts to the end of the log is
   trimmed off; others are excluded windows.
7. ``gps_glitch``: a horizontal step implying more than ``max_speed_ms`` (or a vertical one
   more than ``max_vertical_speed_ms``): those positions are interpolated from their neighbours.
8. ``starts_in_the_air`` / ``ends_in_the_air`` (:func:`airborne_ends`, after the phase
   segmentation): the log misses the take-off / landing; its heights are relative to the first
   sample and its ground phases are absent.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from sim.logs.schema import FlightLog, LogError

__all__ = ["RULES", "CleaningParams", "Note", "airborne_ends", "clean_log"]

RULES: tuple[str, ...] = (
    "time_restarts",
    "sample_rates",
    "time_gaps",
    "missing_current",
    "current_offset",
    "voltage_dropout",
    "gps_glitch",
    "starts_in_the_air",
    "ends_in_the_air",
)


@dataclass(frozen=True)
class CleaningParams:
    """Thresholds of the cleaning rules (module docstring)."""

    max_gap_s: float = 1.0
    max_fill_s: float = 1.0
    min_battery_rate_hz: float = 2.0
    offset_tolerance_a: float = 0.5
    dropout_fraction: float = 0.15
    dropout_window_s: float = 30.0
    resistance_margin: float = 3.0
    max_speed_ms: float = 40.0
    max_vertical_speed_ms: float = 20.0

    @classmethod
    def from_mapping(cls, cfg: Mapping[str, Any] | None) -> CleaningParams:
        """From a mapping of (some of) the fields; unknown keys raise ``ValueError``."""
        cfg = dict(cfg or {})
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(cfg) - names)
        if unknown:
            raise ValueError(f"unknown cleaning parameter(s) {unknown}; known {sorted(names)}")
        return cls(**{k: float(v) for k, v in cfg.items()})


@dataclass(frozen=True)
class Note:
    """What one rule did to one log: ``n`` samples affected (0: nothing to do)."""

    rule: str
    n: int
    action: str

    def as_dict(self) -> dict[str, Any]:
        """Plain dict."""
        return {"rule": self.rule, "n": self.n, "action": self.action}


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    if not mask.any():
        return []
    d = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return list(
        zip(np.flatnonzero(d == 1).tolist(), (np.flatnonzero(d == -1) - 1).tolist(), strict=True)
    )


def _exclude(log: FlightLog, t0: float, t1: float) -> None:
    log.meta.setdefault("excluded_windows", []).append((float(t0), float(t1)))


def time_restarts(log: FlightLog, p: CleaningParams) -> Note:
    """Rule 1 (module docstring): report the samples :func:`monotone` dropped."""
    dropped = {k: int(v) for k, v in (log.meta.get("restart_dropped") or {}).items() if v}
    if not dropped:
        return Note("time_restarts", 0, "time increases in every stream")
    txt = ", ".join(f"{k} {v}" for k, v in dropped.items())
    return Note(
        "time_restarts",
        sum(dropped.values()),
        f"time stamps go back (log restart): kept the longest increasing run; "
        f"dropped {txt} samples",
    )


def sample_rates(log: FlightLog, p: CleaningParams) -> Note:
    """Rule 2: the message rates; the battery stream is the time base."""
    rates = log.meta.get("message_rates_hz") or {}
    txt = ", ".join(f"{k} {v:.3g} Hz" for k, v in rates.items() if np.isfinite(v))
    bat = float(rates.get("battery", np.nan))
    if np.isfinite(bat) and bat < p.min_battery_rate_hz:
        return Note(
            "sample_rates",
            len(log.samples),
            f"battery at {bat:.2g} Hz is too coarse for the phases; rates: {txt}",
        )
    return Note("sample_rates", 0, f"time base = battery samples; rates: {txt}")


def time_gaps(log: FlightLog, p: CleaningParams) -> Note:
    """Rule 3: battery samples further apart than ``max_gap_s`` -> excluded interval."""
    t = log.samples["t_s"].to_numpy(float)
    dt = np.diff(t)
    big = np.flatnonzero(dt > p.max_gap_s)
    for i in big:
        _exclude(log, t[i], t[i + 1])
    if not big.size:
        return Note("time_gaps", 0, f"no gap longer than {p.max_gap_s:g} s")
    return Note(
        "time_gaps",
        int(big.size),
        f"{big.size} gap(s) longer than {p.max_gap_s:g} s (largest {dt.max():.1f} s, "
        f"{dt[big].sum():.1f} s in all) excluded",
    )


def missing_current(log: FlightLog, p: CleaningParams) -> Note:
    """Rule 4: missing current / voltage: short runs interpolated, long runs excluded."""
    df = log.samples
    t = df["t_s"].to_numpy(float)
    bad = ~(
        np.isfinite(df["current_a"].to_numpy(float)) & np.isfinite(df["voltage_v"].to_numpy(float))
    )
    if not bad.any():
        return Note("missing_current", 0, "no missing current or voltage")
    if bad.all():
        raise LogError(f"{log.path}: no battery current in the log (every sample is missing)")
    filled = excluded = 0
    long_s = 0.0
    for a, b in _runs(bad):
        lo, hi = a - 1, b + 1
        span = (t[hi] if hi < len(t) else t[b]) - (t[lo] if lo >= 0 else t[a])
        if lo >= 0 and hi < len(t) and span <= p.max_fill_s:
            filled += b - a + 1
            continue
        excluded += b - a + 1
        long_s += float(t[min(hi, len(t) - 1)] - t[max(lo, 0)])
        _exclude(log, t[max(lo, 0)], t[min(hi, len(t) - 1)])
    for c in ("current_a", "voltage_v"):
        v = df[c].to_numpy(float)
        ok = np.isfinite(v)
        df[c] = np.interp(t, t[ok], v[ok])  # excluded windows are dropped later
    df["power_w"] = df["voltage_v"] * df["current_a"]
    return Note(
        "missing_current",
        int(bad.sum()),
        f"{bad.sum()} sample(s) without current or voltage: {filled} interpolated "
        f"(runs <= {p.max_fill_s:g} s), {excluded} in {long_s:.1f} s excluded",
    )


def _motors_off(log: FlightLog) -> np.ndarray:
    df = log.samples
    armed = df["armed"].to_numpy(float)
    mot = [c for c in df.columns if c.startswith("motor_")]
    if mot:
        m = df[mot].to_numpy(float)
        off = np.all(np.nan_to_num(m, nan=1.0) <= 0.01, axis=1)
        if off.any():
            return off
    if np.isfinite(armed).any():
        return armed == 0.0
    cur = df["current_a"].to_numpy(float)
    return cur < 0.02 * np.nanmax(np.abs(cur))


def current_offset(log: FlightLog, p: CleaningParams) -> Note:
    """Rule 5: the motors-off current; a negative median beyond tolerance is removed."""
    off = _motors_off(log)
    if off.sum() < 5:
        return Note("current_offset", 0, "no motors-off samples to measure an offset on")
    cur = log.samples["current_a"].to_numpy(float)
    med = float(np.median(cur[off]))
    if med < -p.offset_tolerance_a:
        log.samples["current_a"] = cur - med
        log.samples["power_w"] = log.samples["voltage_v"] * log.samples["current_a"]
        return Note(
            "current_offset",
            len(cur),
            f"sensor reads {med:.2f} A with the motors off ({off.sum()} samples): "
            f"offset removed from every sample",
        )
    return Note(
        "current_offset",
        0,
        f"motors-off current {med:.2f} A ({off.sum()} samples): kept (standby draw, "
        f"within -{p.offset_tolerance_a:g} A)",
    )


def voltage_dropout(log: FlightLog, p: CleaningParams, resistance_ohm: float) -> Note:
    """Rule 6: voltage the current does not explain; trailing dropouts trimmed, others
    excluded. ``resistance_ohm``: the pack's R0 + R1."""
    df = log.samples
    t = df["t_s"].to_numpy(float)
    v = df["voltage_v"].to_numpy(float)
    i = np.clip(df["current_a"].to_numpy(float), 0.0, None)
    r = max(float(resistance_ohm), 0.0)
    ocv = v + i * r
    ref = np.empty_like(ocv)
    j0 = 0
    for k in range(len(t)):  # running maximum over the preceding window
        while t[j0] < t[k] - p.dropout_window_s:
            j0 += 1
        ref[k] = np.max(ocv[j0 : k + 1])
    drop = v + i * r * p.resistance_margin < (1.0 - p.dropout_fraction) * ref
    if not drop.any():
        return Note("voltage_dropout", 0, "no voltage the current does not explain")
    runs = _runs(drop)
    trimmed = 0
    a_last, b_last = runs[-1]
    if b_last == len(t) - 1:
        trimmed = len(t) - a_last
        vmin = float(np.min(v[a_last:]))
        log.samples = df.iloc[:a_last].reset_index(drop=True)
        runs = runs[:-1]
    for a, b in runs:
        _exclude(log, t[max(a - 1, 0)], t[min(b + 1, len(t) - 1)])
    parts = []
    if trimmed:
        parts.append(
            f"voltage collapses to {vmin:.1f} V at t = {t[a_last]:.1f} s and stays "
            f"down: last {trimmed} samples ({t[-1] - t[a_last]:.1f} s) trimmed"
        )
    if runs:
        n = sum(b - a + 1 for a, b in runs)
        parts.append(f"{len(runs)} dropout(s) ({n} samples) excluded")
    if len(log.samples) < 2:
        raise LogError(f"{log.path}: the voltage is collapsed from the start of the log")
    return Note("voltage_dropout", int(drop.sum()), "; ".join(parts))


def gps_glitch(log: FlightLog, p: CleaningParams) -> Note:
    """Rule 7: positions implying impossible speeds are interpolated from their neighbours."""
    df = log.samples
    t = df["t_s"].to_numpy(float)
    e, n, u = (df[c].to_numpy(float) for c in ("east_m", "north_m", "up_m"))
    ok = np.isfinite(e) & np.isfinite(n)
    if ok.sum() < 3:
        return Note("gps_glitch", 0, "no horizontal position logged")
    bad = np.zeros(len(t), bool)
    idx = np.flatnonzero(ok)
    last = idx[0]
    for k in idx[1:]:  # compare with the last good sample, so one glitch does not hide the next
        dt = t[k] - t[last]
        step = np.hypot(e[k] - e[last], n[k] - n[last])
        vstep = abs(u[k] - u[last]) if np.isfinite(u[k]) and np.isfinite(u[last]) else 0.0
        if step > p.max_speed_ms * dt + 1.0 or vstep > p.max_vertical_speed_ms * dt + 1.0:
            bad[k] = True
        else:
            last = k
    if not bad.any():
        return Note("gps_glitch", 0, "no position step beyond the speed limits")
    good = ok & ~bad
    for c in ("east_m", "north_m", "up_m", "lat_deg", "lon_deg", "alt_m"):
        x = df[c].to_numpy(float)
        g = good & np.isfinite(x)
        if g.sum() >= 2:
            df[c] = np.where(bad, np.interp(t, t[g], x[g]), x)
    return Note(
        "gps_glitch",
        int(bad.sum()),
        f"{bad.sum()} position sample(s) beyond {p.max_speed_ms:g} m/s horizontal or "
        f"{p.max_vertical_speed_ms:g} m/s vertical: interpolated",
    )


def clean_log(log: FlightLog, params: CleaningParams, resistance_ohm: float) -> list[Note]:
    """Run rules 1-7 on ``log`` (in place); the notes in rule order."""
    log.meta["excluded_windows"] = []
    return [
        time_restarts(log, params),
        sample_rates(log, params),
        time_gaps(log, params),
        missing_current(log, params),
        current_offset(log, params),
        voltage_dropout(log, params, resistance_ohm),
        gps_glitch(log, params),
    ]


def airborne_ends(log: FlightLog, airborne: tuple[int, int] | None) -> list[Note]:
    """Rule 8: notes on a log that starts or ends in the air (``airborne``: the segmentation's
    first and last airborne sample index)."""
    n = len(log.samples)
    if airborne is None:
        return [
            Note("starts_in_the_air", 0, "no airborne phase"),
            Note("ends_in_the_air", 0, "no airborne phase"),
        ]
    a0, a1 = airborne
    start = (
        Note(
            "starts_in_the_air",
            1,
            "the log starts in the air: no take-off; heights relative to the first sample",
        )
        if a0 == 0
        else Note("starts_in_the_air", 0, "take-off logged")
    )
    end = (
        Note("ends_in_the_air", 1, "the log ends in the air: no landing")
        if a1 == n - 1
        else Note("ends_in_the_air", 0, "landing logged")
    )
    return [start, end]
