"""Schemas of the data layer's tables (columns and units: ``sim/data/README.md``).

``flight_summary`` (``data/processed/flight_summary.csv``, rule ``prepare_flights``),
``flights`` (``data/processed/flights.parquet``) and ``empirical_floor_flights``
(``results/data/empirical_floor_flights.csv``). Ranges are physical bounds for a DJI Matrice 100
log (a 6S pack, programmed speeds 0-12 m/s, payloads 0-750 g, altitudes 0-100 m) with margin,
not the observed extremes: a value outside them is a corrupted file, not an unusual flight.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from sim.io import DATA_FLOAT_FORMAT
from sim.phases import LOG_PHASES
from sim.tables import Column, RowCheck, TableSchema

# phases with a duration/energy pair in the summary (sim.data.prepare.SUMMARY_PHASES + hover)
_SUMMARY_PHASES = ("takeoff", "cruise", "landing", "hover_start", "hover_end", "ground", "idle",
                   "hover")  # fmt: skip
KINDS = ("route", "hover", "ground")
WIND_PHASES = ("cruise", "hover")
#: Longest log accepted (s): the longest of the 209 flights lasts 428 s.
MAX_LOG_S = 3600.0
#: Eq. (1) energy bounds (Wh): a motors-off log integrates the current sensor's offset
#: (down to -0.16 Wh here); the M100's largest pack stores about 130 Wh.
ENERGY_WH = (-5.0, 500.0)


def _f(name: str, lo: float | None = None, hi: float | None = None, *, null: bool = False,
       desc: str = "") -> Column:  # fmt: skip
    return Column(name, "float", nullable=null, min=lo, max=hi, description=desc)


def _phase_columns() -> tuple[Column, ...]:
    out = []
    for ph in _SUMMARY_PHASES:
        out.append(_f(f"{ph}_duration_s", 0.0, MAX_LOG_S, desc=f"time in phase {ph} (s)"))
        out.append(_f(f"{ph}_energy_wh", *ENERGY_WH, desc=f"Eq. (1) energy in phase {ph} (Wh)"))
    return tuple(out)


def _phases_add_up(df: pd.DataFrame) -> pd.Series:
    """The phases partition the log: their energies add up to ``energy_wh`` (6 significant
    digits are written, so the tolerance is 1e-4 relative plus 1e-3 Wh)."""
    total = sum(df[f"{ph}_energy_wh"] for ph in _SUMMARY_PHASES)
    return (total - df["energy_wh"]).abs() > 1e-3 + 1e-4 * df["energy_wh"].abs()


def _route_has_cruise(df: pd.DataFrame) -> pd.Series:
    """A route flight with a cruise phase has its cruise statistics and wind."""
    has = (df["kind"] == "route") & (df["cruise_duration_s"] > 0)
    return has & df[["cruise_mean_ground_speed_ms", "wind_speed_ms"]].isna().any(axis=1)


FLIGHT_SUMMARY = TableSchema(
    name="flight_summary",
    description="One row per flight of the Rodrigues et al. (2021) dataset (rule prepare_flights).",
    key="flight",
    float_format=DATA_FLOAT_FORMAT,
    columns=(
        Column("flight", "int", min=1, max=10_000, unique=True, description="flight id"),
        Column("route", "str", description="route (R1-R7, A1-A3 ground tests, H hover tests)"),
        Column("kind", "str", values=KINDS),
        Column("date", "str"),
        Column("local_time", "str"),
        Column("speed_ms", "int", min=0, max=30, description="programmed cruise speed (m/s)"),
        Column("payload_g", "int", min=0, max=5000, description="payload (g)"),
        _f("altitude_m", 0.0, 500.0, null=True, desc="programmed altitude (m); NaN if it varies"),
        Column("altitude_text", "str", description="programmed altitude as written"),
        Column("altitude_varies", "bool"),
        Column("n_samples", "int", min=2, max=10_000_000),
        _f("duration_s", 0.0, MAX_LOG_S),
        _f("energy_wh", *ENERGY_WH, desc="Eq. (1) energy of the whole log (Wh)"),
        _f("mean_power_w", -100.0, 5000.0, null=True),
        _f("path_length_m", 0.0, 100_000.0),
        *_phase_columns(),
        _f("airborne_duration_s", 0.0, MAX_LOG_S),
        _f("airborne_energy_wh", *ENERGY_WH),
        _f("cruise_distance_m", 0.0, 100_000.0),
        _f("cruise_mean_ground_speed_ms", 0.0, 40.0, null=True),
        _f("cruise_mean_airspeed_ms", 0.0, 60.0, null=True),
        _f("cruise_mean_height_m", -50.0, 500.0, null=True),
        Column("wind_phase", "str", nullable=True, values=WIND_PHASES),
        _f("wind_speed_ms", 0.0, 40.0, null=True),
        _f("wind_from_deg", 0.0, 360.0, null=True),
        _f("wind_east_ms", -40.0, 40.0, null=True),
        _f("wind_north_ms", -40.0, 40.0, null=True),
        Column("n_legs", "int", min=0, max=1000),
        _f("wind_leg_spread_ms", 0.0, 60.0, null=True),
        _f("voltage_start_v", 0.0, 60.0),
        _f("voltage_end_v", 0.0, 60.0),
        _f("max_gap_s", 0.0, MAX_LOG_S),
        Column("qc_flags", "str", nullable=True, description="';'-separated QC flags, '' = clean"),
    ),
    checks=(
        RowCheck("phase energies must add up to energy_wh", _phases_add_up),
        RowCheck("a route flight with cruise needs its cruise speed and wind", _route_has_cruise),
    ),
)

#: ``flights.parquet``: every column the downstream rules read (the writer adds no others).
FLIGHTS = TableSchema(
    name="flights",
    description="Every sample of every flight, tidy (rule prepare_flights).",
    key="flight",
    columns=(
        Column("flight", "int", min=1, max=10_000),
        _f("t_s", 0.0, MAX_LOG_S),
        _f("voltage_v", 0.0, 60.0),
        _f("current_a", -20.0, 200.0),
        _f("power_w", -2000.0, 10_000.0),
        _f("lon_deg", -180.0, 180.0),
        _f("lat_deg", -90.0, 90.0),
        _f("alt_m", -500.0, 10_000.0),
        _f("east_m", -1e5, 1e5),
        _f("north_m", -1e5, 1e5),
        _f("up_m", -1e4, 1e4),
        _f("height_m", -1e4, 1e4),
        *(_f(f"vel_body_{a}_ms", -60.0, 60.0) for a in "xyz"),
        *(_f(f"vel_{a}_ms", -60.0, 60.0) for a in ("east", "north", "up")),
        _f("ground_speed_ms", 0.0, 60.0),
        *(_f(q, -1.0 - 1e-6, 1.0 + 1e-6) for q in ("qx", "qy", "qz", "qw")),
        _f("roll_deg", -180.0, 180.0),
        _f("pitch_deg", -180.0, 180.0),
        _f("yaw_deg", -180.0, 180.0),
        _f("heading_deg", 0.0, 360.0),
        *(_f(f"rate_{a}_rads", -100.0, 100.0) for a in "xyz"),
        *(_f(f"acc_{a}_ms2", -200.0, 200.0) for a in "xyz"),
        _f("anemometer_speed_ms", 0.0, 100.0),
        _f("anemometer_angle_deg", 0.0, 360.0),
        _f("wind_east_ms", -100.0, 100.0),
        _f("wind_north_ms", -100.0, 100.0),
        Column("phase", "str", values=LOG_PHASES),
        Column("leg", "int", min=-1, max=10_000),
    ),
)


def _loo_consistent(df: pd.DataFrame) -> pd.Series:
    """A flight with a prediction was in a group of two or more."""
    return df["predicted_wh"].notna() & (df["n_group"] < 2)


EMPIRICAL_FLOOR_FLIGHTS = TableSchema(
    name="empirical_floor_flights",
    description="Leave-one-out prediction of each route flight's energy (rule empirical_floor).",
    key="flight",
    float_format=DATA_FLOAT_FORMAT,
    columns=(
        Column("flight", "int", min=1, max=10_000, unique=True),
        Column("group", "str"),
        Column("n_group", "int", min=1),
        _f("energy_wh", *ENERGY_WH),
        _f("predicted_wh", *ENERGY_WH, null=True, desc="NaN for a flight alone in its group"),
        _f("ape_pct", 0.0, np.inf, null=True),
        Column("payload_g", "int", min=0, max=5000),
        Column("speed_ms", "int", min=0, max=30),
    ),
    checks=(RowCheck("a prediction needs a group of two or more", _loo_consistent),),
)

SCHEMAS = (FLIGHT_SUMMARY, FLIGHTS, EMPIRICAL_FLOOR_FLIGHTS)
