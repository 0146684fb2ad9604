"""Adapter: the Rodrigues et al. (2021) M100 flights (``flights.parquet``) -> the tidy schema.

The data layer (:mod:`sim.data`) has already projected the GPS to local ENU, rotated the body
velocity to ENU and segmented the flight (``phase``, ``leg``, ``height_m``: the same
:func:`sim.data.phases.segment` the user-log path calls). What changes is the attitude: the
M100 logs' body frame is x right, y nose, z up (``sim/data/README.md``), the schema's is FLU
(x nose, y left, z up), so the quaternion is composed with the fixed rotation FLU -> that frame,
a +90 deg turn about z: ``q_FLU->ENU = q_RFU->ENU (x) q_z(+90 deg)``. The thrust axis is the
same; the nose is the same vector (body +y there, body +x here). The recovered ambient wind
(anemometer) is the schema's wind.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from sim.logs.schema import FlightLog, check_samples

__all__ = ["FLU_TO_RFU", "from_rodrigues", "rodrigues_log"]

#: q_z(+90 deg), scalar-last: the rotation taking FLU coordinates to the M100 logs' RFU ones.
FLU_TO_RFU: tuple[float, float, float, float] = (0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5))
_CARRY = ("flight", "phase", "leg", "height_m")


def _compose(q: np.ndarray, r: tuple[float, float, float, float]) -> np.ndarray:
    """Hamilton product ``q (x) r`` of scalar-last quaternions (q: (n, 4))."""
    x1, y1, z1, w1 = q.T
    x2, y2, z2, w2 = r
    return np.column_stack(
        [
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        ]
    )


def from_rodrigues(samples: pd.DataFrame) -> pd.DataFrame:
    """One flight's rows of ``flights.parquet`` in the tidy schema, with the data layer's
    ``flight``, ``phase``, ``leg`` and ``height_m`` carried along (for the calibration)."""
    q = _compose(samples[["qx", "qy", "qz", "qw"]].to_numpy(float), FLU_TO_RFU)
    out = pd.DataFrame(
        {
            "t_s": samples["t_s"].to_numpy(float),
            "voltage_v": samples["voltage_v"].to_numpy(float),
            "current_a": samples["current_a"].to_numpy(float),
            "lat_deg": samples["lat_deg"].to_numpy(float),
            "lon_deg": samples["lon_deg"].to_numpy(float),
            "alt_m": samples["alt_m"].to_numpy(float),
            "east_m": samples["east_m"].to_numpy(float),
            "north_m": samples["north_m"].to_numpy(float),
            "up_m": samples["up_m"].to_numpy(float),
            "vel_east_ms": samples["vel_east_ms"].to_numpy(float),
            "vel_north_ms": samples["vel_north_ms"].to_numpy(float),
            "vel_up_ms": samples["vel_up_ms"].to_numpy(float),
            "qx": q[:, 0],
            "qy": q[:, 1],
            "qz": q[:, 2],
            "qw": q[:, 3],
            "wind_east_ms": samples["wind_east_ms"].to_numpy(float),
            "wind_north_ms": samples["wind_north_ms"].to_numpy(float),
        }
    )
    for c in _CARRY:
        if c in samples.columns:
            out[c] = samples[c].astype(str).to_numpy() if c == "phase" else samples[c].to_numpy()
    # the data layer's power column is V*I already; keep it bit-identical
    out = check_samples(out, f"flight {int(samples['flight'].iloc[0])}")
    out["power_w"] = samples["power_w"].to_numpy(float)
    return out


def rodrigues_log(samples: pd.DataFrame) -> FlightLog:
    """:func:`from_rodrigues` as a :class:`FlightLog` (format ``rodrigues``)."""
    fid = int(samples["flight"].iloc[0])
    return FlightLog(
        name=f"flight {fid}",
        path=f"flights.parquet#{fid}",
        samples=from_rodrigues(samples),
        meta={"format": "rodrigues", "vehicle_type": "multirotor", "current_scope": "battery"},
    )
