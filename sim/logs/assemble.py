"""Per-message streams of a log -> the tidy schema on one time base.

Autopilots log each message at its own rate (ArduPilot: BAT 10 Hz, GPS 5 Hz, ATT 25 Hz, ...).
:func:`assemble` puts every stream on the battery stream's time stamps (the samples the energy
integral is made of): numeric columns linearly interpolated, quaternions component-wise with
their sign made continuous and renormalised, modes and arming as the last value before. Outside
a stream's time span its columns are NaN (nothing is extrapolated). :func:`monotone` keeps the
longest strictly increasing run of a stream (a log restart or time jump back splits it).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from sim.data.flights import local_enu

__all__ = ["Streams", "assemble", "message_rates", "monotone", "quaternion_from_ned_euler"]


@dataclass
class Streams:
    """The streams one adapter extracted (each a frame with ``t_s`` in seconds).

    ``battery``: ``voltage_v, current_a``; ``position``: ``lat_deg, lon_deg, alt_m``
    (GPS or the autopilot's global estimate); ``local`` (optional): the autopilot's local
    ``up_m`` and ENU velocity ``vel_east_ms, vel_north_ms, vel_up_ms``; ``velocity``
    (optional, used when ``local`` has none): ENU ground velocity; ``attitude``: ``qx, qy, qz,
    qw`` (FLU -> ENU); ``wind`` (optional): ``wind_east_ms, wind_north_ms``; ``mode``,
    ``armed`` (optional); ``motors`` (optional): ``motor_<i>``.
    """

    battery: pd.DataFrame
    position: pd.DataFrame | None = None
    attitude: pd.DataFrame | None = None
    local: pd.DataFrame | None = None
    velocity: pd.DataFrame | None = None
    wind: pd.DataFrame | None = None
    mode: pd.DataFrame | None = None
    armed: pd.DataFrame | None = None
    motors: pd.DataFrame | None = None

    def items(self) -> list[tuple[str, pd.DataFrame]]:
        """(name, frame) of the streams present."""
        names = (
            "battery",
            "position",
            "attitude",
            "local",
            "velocity",
            "wind",
            "mode",
            "armed",
            "motors",
        )
        return [(n, getattr(self, n)) for n in names if getattr(self, n) is not None]


def monotone(df: pd.DataFrame) -> tuple[pd.DataFrame, int]:
    """(the longest run of strictly increasing ``t_s``, number of samples dropped)."""
    if len(df) < 2:
        return df.reset_index(drop=True), 0
    t = df["t_s"].to_numpy(float)
    breaks = np.flatnonzero(~(np.diff(t) > 0)) + 1
    starts = np.concatenate([[0], breaks])
    ends = np.concatenate([breaks, [len(t)]])
    k = int(np.argmax(ends - starts))
    out = df.iloc[starts[k] : ends[k]].reset_index(drop=True)
    return out, len(df) - len(out)


def message_rates(streams: Streams) -> dict[str, float]:
    """Median sample rate (Hz) of each stream."""
    out = {}
    for name, df in streams.items():
        t = df["t_s"].to_numpy(float)
        dt = np.diff(t)
        dt = dt[dt > 0]
        out[name] = float(1.0 / np.median(dt)) if dt.size else float("nan")
    return out


def quaternion_from_ned_euler(roll_deg, pitch_deg, yaw_deg) -> np.ndarray:
    """FLU -> ENU scalar-last quaternions (n, 4) of aerospace Euler angles (body FRD in NED,
    Z-Y-X: yaw clockwise from north, pitch nose up, roll right wing down; degrees).

    R_FLU->ENU = P R_FRD->NED F with P the NED->ENU swap and F = diag(1, -1, -1).
    """
    from scipy.spatial.transform import Rotation

    r = Rotation.from_euler(
        "ZYX", np.column_stack([yaw_deg, pitch_deg, roll_deg]), degrees=True
    ).as_matrix()
    p = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    f = np.diag([1.0, -1.0, -1.0])
    return Rotation.from_matrix(p @ r @ f).as_quat()


def _interp(t: np.ndarray, src: pd.DataFrame, cols: list[str]) -> dict[str, np.ndarray]:
    ts = src["t_s"].to_numpy(float)
    out = {}
    inside = (t >= ts[0]) & (t <= ts[-1]) if len(ts) else np.zeros(len(t), bool)
    for c in cols:
        v = src[c].to_numpy(float)
        ok = np.isfinite(v)
        if ok.sum() < 2:
            out[c] = np.full(len(t), np.nan)
            continue
        y = np.interp(t, ts[ok], v[ok])
        out[c] = np.where(inside, y, np.nan)
    return out


def _previous(t: np.ndarray, src: pd.DataFrame, col: str, fill) -> np.ndarray:
    ts = src["t_s"].to_numpy(float)
    idx = np.searchsorted(ts, t, side="right") - 1
    vals = src[col].to_numpy()
    out = np.array([vals[i] if i >= 0 else fill for i in idx], dtype=object)
    return out


def assemble(streams: Streams) -> tuple[pd.DataFrame, dict[str, int]]:
    """(samples in the schema's columns on the battery time base, samples dropped per stream by
    :func:`monotone`)."""
    dropped = {}
    clean: dict[str, pd.DataFrame] = {}
    for name, df in streams.items():
        df = df.sort_values("t_s", kind="stable") if name != "battery" else df
        clean[name], dropped[name] = monotone(df.reset_index(drop=True))
    bat = clean["battery"]
    t = bat["t_s"].to_numpy(float)
    out: dict[str, np.ndarray] = {
        "t_s": t,
        "voltage_v": bat["voltage_v"].to_numpy(float),
        "current_a": bat["current_a"].to_numpy(float),
    }
    if "position" in clean:
        out.update(_interp(t, clean["position"], ["lat_deg", "lon_deg", "alt_m"]))
        lat, lon, alt = out["lat_deg"], out["lon_deg"], out["alt_m"]
        ok = np.isfinite(lat) & np.isfinite(lon) & np.isfinite(alt)
        if ok.any():
            i0 = int(np.flatnonzero(ok)[0])
            e, n, u = local_enu(lon, lat, alt, (lon[i0], lat[i0], alt[i0]))
            out["east_m"], out["north_m"], out["up_m"] = e, n, u
    vel = ["vel_east_ms", "vel_north_ms", "vel_up_ms"]
    if "local" in clean:
        loc = clean["local"]
        have = [c for c in ["up_m", *vel] if c in loc.columns]
        out.update(_interp(t, loc, have))
    if "velocity" in clean and not all(c in out for c in vel):
        out.update(_interp(t, clean["velocity"], vel))
    if "attitude" in clean:
        att = clean["attitude"].copy()
        q = att[["qx", "qy", "qz", "qw"]].to_numpy(float)
        # q and -q are the same rotation: make consecutive samples agree in sign
        flip = np.concatenate([[1.0], np.sign(np.sum(q[1:] * q[:-1], axis=1))])
        flip[flip == 0] = 1.0
        q = q * np.cumprod(flip)[:, None]
        att[["qx", "qy", "qz", "qw"]] = q
        qi = _interp(t, att, ["qx", "qy", "qz", "qw"])
        qq = np.column_stack([qi[c] for c in ("qx", "qy", "qz", "qw")])
        norm = np.linalg.norm(qq, axis=1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            qq = qq / norm
        out.update({c: qq[:, i] for i, c in enumerate(("qx", "qy", "qz", "qw"))})
    if "wind" in clean:
        out.update(_interp(t, clean["wind"], ["wind_east_ms", "wind_north_ms"]))
    if "mode" in clean:
        out["mode"] = _previous(t, clean["mode"], "mode", "").astype(str)
    if "armed" in clean:
        a = _previous(t, clean["armed"], "armed", np.nan)
        out["armed"] = np.array([float(x) for x in a])
    if "motors" in clean:
        mot = clean["motors"]
        out.update(_interp(t, mot, [c for c in mot.columns if c.startswith("motor_")]))
    return pd.DataFrame(out), dropped


def motor_columns(df: pd.DataFrame) -> list[str]:
    """The ``motor_<i>`` columns of ``df``."""
    return [c for c in df.columns if c.startswith("motor_")]


def fraction_finite(df: pd.DataFrame, cols: Mapping[str, str] | list[str]) -> dict[str, float]:
    """Fraction of finite values per column."""
    return {c: float(np.isfinite(df[c].to_numpy(float)).mean()) for c in cols}
