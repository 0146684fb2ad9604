"""Turn the raw dataset into the tidy sample table and the per-flight summary.

:func:`process_flight` does one flight (kinematics, phases, wind, QC, summary row);
:func:`prepare_dataset` runs it over every flight of flights.zip (with a tqdm progress bar) and
:func:`write_outputs` writes ``flights.parquet`` and ``flight_summary.csv`` atomically.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from tqdm import tqdm

from sim.data.flights import add_kinematics, energy_wh, iter_zip_flights, read_parameters
from sim.data.phases import PHASES, PhaseParams, Segmentation, segment
from sim.data.qc import QCParams, qc_flags
from sim.data.wind import AnemometerConvention, ambient_wind, leg_spread, wind_from_deg
from sim.physics.constants import J_PER_WH
from sim.tables import read_table, write_table

#: Phases whose duration and energy appear in the summary (``<phase>_duration_s`` etc.).
SUMMARY_PHASES = ("takeoff", "cruise", "landing", "hover_start", "hover_end", "ground", "idle")
SUMMARY_PHASES_EXTRA = ("hover",)


@dataclass(frozen=True)
class PrepParams:
    """Everything :func:`process_flight` needs, built from the config ``data`` section."""

    phases: PhaseParams
    qc: QCParams
    anemometer: AnemometerConvention

    @classmethod
    def from_config(cls, data_cfg: Mapping[str, Any]) -> PrepParams:
        """Build from ``config["data"]``."""
        return cls(
            PhaseParams.from_mapping(data_cfg["phases"]),
            QCParams.from_mapping(data_cfg["qc"]),
            AnemometerConvention.from_mapping(data_cfg["anemometer"]),
        )


def phase_totals(
    t_s: np.ndarray, power_w: np.ndarray, phase: np.ndarray
) -> dict[str, tuple[float, float]]:
    """Duration (s) and energy (Wh) per phase; they partition the Eq. (1) totals exactly.

    Interval ``[t_i, t_{i+1}]`` (trapezoid ``(P_i + P_{i+1}) dt / 2``) belongs to sample i's phase.
    """
    dt = np.diff(t_s)
    de = 0.5 * (power_w[1:] + power_w[:-1]) * dt / J_PER_WH
    lab = phase[:-1]
    return {p: (float(dt[lab == p].sum()), float(de[lab == p].sum())) for p in PHASES}


def _path_length(e: np.ndarray, n: np.ndarray) -> float:
    return float(np.hypot(np.diff(e), np.diff(n)).sum()) if e.size > 1 else 0.0


def process_flight(
    raw: pd.DataFrame, meta: Mapping[str, Any], params: PrepParams
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Process one raw flight; return (tidy samples, summary row).

    ``meta`` is the flight's row of :func:`read_parameters`.
    """
    df = add_kinematics(raw)
    seg: Segmentation = segment(df, float(meta["speed_ms"]), params.phases)
    df["height_m"] = df["up_m"] - seg.ground_height_m
    df["phase"] = pd.Categorical(seg.phase, categories=list(PHASES))
    df["leg"] = seg.leg
    w = ambient_wind(df, params.anemometer)
    df["wind_east_ms"], df["wind_north_ms"] = w[:, 0], w[:, 1]

    t = df["t_s"].to_numpy(dtype=float)
    p = df["power_w"].to_numpy(dtype=float)
    totals = phase_totals(t, p, seg.phase)
    row: dict[str, Any] = {
        k: meta[k]
        for k in (
            "flight",
            "route",
            "kind",
            "date",
            "local_time",
            "speed_ms",
            "payload_g",
            "altitude_m",
            "altitude_text",
            "altitude_varies",
        )
    }
    duration = float(t[-1] - t[0])
    e_total = energy_wh(t, df["voltage_v"].to_numpy(), df["current_a"].to_numpy())
    row.update(
        n_samples=len(df),
        duration_s=duration,
        energy_wh=e_total,
        mean_power_w=e_total * J_PER_WH / duration if duration > 0 else float("nan"),
        path_length_m=_path_length(df["east_m"].to_numpy(), df["north_m"].to_numpy()),
    )
    for ph in SUMMARY_PHASES + SUMMARY_PHASES_EXTRA:
        row[f"{ph}_duration_s"], row[f"{ph}_energy_wh"] = totals[ph]
    if seg.airborne is not None:
        a0, a1 = seg.airborne
        row["airborne_duration_s"] = float(t[a1] - t[a0])
        row["airborne_energy_wh"] = energy_wh(t[a0 : a1 + 1], p[a0 : a1 + 1], np.ones(a1 - a0 + 1))
    else:
        row["airborne_duration_s"] = row["airborne_energy_wh"] = 0.0

    cruise = seg.phase == "cruise"
    if cruise.any():
        c0, c1 = seg.cruise  # type: ignore[misc]
        row["cruise_distance_m"] = _path_length(
            df["east_m"].to_numpy()[c0 : c1 + 1], df["north_m"].to_numpy()[c0 : c1 + 1]
        )
        row["cruise_mean_ground_speed_ms"] = float(df["ground_speed_ms"][cruise].mean())
        row["cruise_mean_airspeed_ms"] = float(df["anemometer_speed_ms"][cruise].mean())
        row["cruise_mean_height_m"] = float(df["height_m"][cruise].mean())
    else:
        row["cruise_distance_m"] = 0.0
        row["cruise_mean_ground_speed_ms"] = float("nan")
        row["cruise_mean_airspeed_ms"] = float("nan")
        row["cruise_mean_height_m"] = float("nan")
    # mean ambient wind over cruise (route flights) or the hover (hover tests); none on the ground
    wind_mask = cruise if cruise.any() else (seg.phase == "hover")
    if wind_mask.any():
        we, wn = (float(x) for x in w[wind_mask].mean(axis=0))
        row.update(
            wind_phase="cruise" if cruise.any() else "hover",
            wind_speed_ms=float(np.hypot(we, wn)),
            wind_from_deg=wind_from_deg(we, wn),
            wind_east_ms=we,
            wind_north_ms=wn,
        )
    else:
        row.update(
            wind_phase="",
            wind_speed_ms=float("nan"),
            wind_from_deg=float("nan"),
            wind_east_ms=float("nan"),
            wind_north_ms=float("nan"),
        )
    row["n_legs"] = int(np.unique(seg.leg[seg.leg >= 0]).size)
    row["wind_leg_spread_ms"] = leg_spread(w, seg.leg)
    row["voltage_start_v"] = float(df["voltage_v"].iloc[0])
    row["voltage_end_v"] = float(df["voltage_v"].iloc[-1])
    row["max_gap_s"] = float(np.max(np.diff(t)))
    row["qc_flags"] = ";".join(
        qc_flags(
            df,
            seg,
            params.qc,
            kind=str(meta["kind"]),
            altitude_varies=bool(meta["altitude_varies"]),
        )
    )
    return df, row


def prepare_dataset(
    parameters_path: str | os.PathLike[str],
    zip_path: str | os.PathLike[str],
    params: PrepParams,
    *,
    flights: Iterable[int] | None = None,
    progress: bool = True,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Process every flight listed in parameters.csv (or ``flights``); return (samples, summary)."""
    meta = read_parameters(parameters_path).set_index("flight", drop=False)
    ids = list(meta.index) if flights is None else [int(f) for f in flights]
    unknown = [f for f in ids if f not in meta.index]
    if unknown:
        raise KeyError(f"flights {unknown} are not listed in {parameters_path}")
    frames, rows = [], []
    it = iter_zip_flights(zip_path, ids)
    for fid, raw in tqdm(
        it, total=len(ids), desc="parsing flights", unit="flight", disable=not progress
    ):
        df, row = process_flight(raw, meta.loc[fid], params)
        frames.append(df)
        rows.append(row)
    samples = pd.concat(frames, ignore_index=True)
    samples["phase"] = pd.Categorical(samples["phase"], categories=list(PHASES))
    summary = pd.DataFrame(rows).sort_values("flight", kind="stable").reset_index(drop=True)
    return samples, summary


def write_outputs(
    samples: pd.DataFrame,
    summary: pd.DataFrame,
    parquet_path: str | os.PathLike[str],
    summary_path: str | os.PathLike[str],
) -> None:
    """Write the tidy parquet (zstd) and the summary CSV, each atomically, each validated
    against its declared schema first (:mod:`sim.tables.data`)."""
    write_table(samples, parquet_path, "flights")
    write_table(summary, summary_path, "flight_summary")


def load_summary(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Read flight_summary.csv, validated against its schema, with the declared dtypes
    (qc_flags and wind_phase as '' when empty).

    Raises:
        sim.tables.TableError: naming the file, the column and the rows of any violation.
    """
    return read_table(path, "flight_summary")
