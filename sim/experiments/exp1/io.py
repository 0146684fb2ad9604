"""Small I/O helpers of Experiment 1 (atomic CSV, flight samples, fitted calibrations)."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence

import pandas as pd

from sim import io
from sim.experiments.exp1.autopilot import AutopilotProfile
from sim.experiments.exp1.calibration import Calibration

__all__ = [
    "calibration_from_csv",
    "calibration_from_row",
    "read_autopilot",
    "read_samples",
    "write_csv_atomic",
]


def write_csv_atomic(frame: pd.DataFrame, target: str | os.PathLike[str]) -> None:
    """:func:`sim.io.write_csv_atomic` with Experiment 1's float format."""
    io.write_csv_atomic(frame, target, io.EXP1_FLOAT_FORMAT)


def read_autopilot(path: str | os.PathLike[str]) -> AutopilotProfile:
    """The :class:`AutopilotProfile` written by ``exp1_fit`` (``autopilot_<fold>.json``)."""
    try:
        with open(path, encoding="utf-8") as fh:
            return AutopilotProfile.from_dict(json.load(fh))
    except (OSError, json.JSONDecodeError, ValueError, TypeError, KeyError) as exc:
        raise ValueError(f"{path}: not a valid autopilot profile: {exc}") from exc


def read_samples(path: str | os.PathLike[str], flights: Sequence[int]) -> pd.DataFrame:
    """The rows of ``flights.parquet`` of the given flights (only those are read)."""
    ids = [int(f) for f in flights]
    if not ids:
        raise ValueError("no flights requested")
    return pd.read_parquet(path, filters=[("flight", "in", ids)])


def calibration_from_csv(path: str | os.PathLike[str], fold: int) -> Calibration:
    """The :class:`Calibration` of ``fold`` from a ``fit_<fold>.csv`` written by ``exp1_fit``."""
    df = pd.read_csv(path)
    row = df[df["fold"] == fold]
    if len(row) != 1:
        raise ValueError(f"{path}: expected one row for fold {fold}, got {len(row)}")
    return calibration_from_row(row.iloc[0])


def calibration_from_row(r: pd.Series) -> Calibration:
    """A :class:`Calibration` from a row with its fields (``physics`` as text)."""
    kw = {k: float(r[k]) for k in Calibration.__dataclass_fields__ if k != "physics"}
    return Calibration(**kw, physics=str(r["physics"]))
