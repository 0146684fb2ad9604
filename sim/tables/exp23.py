"""Schemas of the tables of Experiments 2-3 (batches, Monte Carlo draws, results).

Every schema here allows undeclared columns (``extra_columns=True``): it fixes the columns that
downstream rules and the report read, and a new column can be added without touching it.
An infeasible point is a row like any other: its energies and optima may be empty (NaN),
``feasible`` is False and ``infeasible_reason`` says why.
"""

from __future__ import annotations

from sim.flight.status import ExitStatus
from sim.tables import Column, TableSchema

MODELS = ("sim", "paper")
EXIT_STATUSES = tuple(s.value for s in ExitStatus)


def _f(
    name: str, lo: float | None = None, hi: float | None = None, *, null: bool = False
) -> Column:
    return Column(name, "float", nullable=null, min=lo, max=hi)


def _s(name: str, *, null: bool = False, values: tuple[str, ...] | None = None) -> Column:
    return Column(name, "str", nullable=null, values=values)


def _b(name: str) -> Column:
    return Column(name, "bool")


_CASE = (_s("platform"), _f("payload_kg", 0.0, 1000.0))
_OUTCOME = (
    _b("feasible"),
    _s("infeasible_reason", null=True),
    _s("exit_status", values=EXIT_STATUSES),
    _s("battery"),
)
_OPT = (_f("v_opt_ms", 0.0, null=True), _f("e_min_wh", null=True), _b("interior"))
#: The evidence class of every row (sim.experiments.exp23.evidence): arithmetic of the paper's
#: equations, our model inside the validated envelope, or an extrapolation (and of what).
EVIDENCE_CLASSES = ("arithmetic", "inside", "extrapolated", "n/a")
_EVIDENCE = (
    _s("evidence", values=EVIDENCE_CLASSES),
    _s("evidence_detail", null=True),
    _s("evidence_outside", null=True),
    _s("evidence_short", null=True),
)


def _table(
    name: str, description: str, *columns: Column, key: str | None = None, min_rows: int = 1
) -> TableSchema:
    return TableSchema(
        name, description, tuple(columns), key=key, extra_columns=True, min_rows=min_rows
    )


POINTS = _table(
    "exp23_points",
    "Closed-loop missions, one row each: the batch files resources/exp{2,3}/batches/b<NNN>.csv "
    "and results/exp{2,3}/sim_points.csv (sim.experiments.exp23.run.ROW_COLUMNS).",
    Column("key", "str", unique=True),
    *_CASE,
    _f("speed_ms", 0.0, 200.0),
    _f("temperature_c", -80.0, 80.0),
    _f("relative_humidity_pct", 0.0, 100.0),
    _f("wind_along_ms", -100.0, 100.0),
    _f("wind_cross_ms", -100.0, 100.0),
    _f("turbulence_sigma_ms", 0.0, 100.0),
    Column("draw", "int", min=0),
    Column("seed", "int", min=0),
    _f("rho_kgm3", 0.0, 5.0),
    _f("energy_wh", null=True),
    *_OUTCOME,
    _f("energy_real_battery_wh", null=True),
    _f("cruise_energy_wh", null=True),
    _f("cruise_duration_s", null=True),
    _f("flight_time_s", null=True),
    key="key",
)

MC_DRAWS = _table(
    "exp2_parameter_mc",
    "Platform-parameter Monte Carlo energy draws, long format (rule exp2_parameter_mc).",
    *_CASE,
    _s("parameter_set"),
    _s("model", values=MODELS),
    Column("draw", "int", min=0),
    _f("speed_ms", 0.0, 200.0),
    _f("energy_wh", null=True),
    min_rows=0,  # no draws configured
)

EXTENDED = _table(
    "exp2_extended",
    "Energy optimum beyond the speed grid per case and model (rule exp2_extended); the "
    "columns are empty and extended_method says why when it cannot be computed.",
    *_CASE,
    _s("model", values=MODELS),
    _f("v_opt_extended_ms", 0.0, null=True),
    _f("e_min_extended_wh", null=True),
    _b("extended_interior"),
    _f("v_max_feasible_ms", 0.0, null=True),
    _s("v_max_limit", null=True),
    _f("extended_fit_max_err_pct", null=True),
    _s("extended_method"),
)

SPEED_CURVES = _table(
    "exp2_speed_curves",
    "Energy-speed curves of Experiment 2, closed loop and paper (results/exp2/speed_curves.csv).",
    *_CASE,
    _f("speed_ms", 0.0, 200.0),
    _s("model", values=MODELS),
    *_EVIDENCE,
    _f("energy_wh", null=True),
    *_OUTCOME,
    _f("rho_kgm3", 0.0, 5.0),
    _f("energy_param_lo_wh", null=True),
    _f("energy_param_hi_wh", null=True),
    *(_f(c, null=True) for c in ("energy_cal_lo_wh", "energy_cal_hi_wh")),
    *(_s(c, null=True) for c in ("param_band_source", "cal_band_source")),
)

TABLE4 = _table(
    "exp2_table4",
    "Energy-optimal cruise speed per case and model (results/exp2/table4.csv, Choi 2026 Table 4).",
    *_CASE,
    _s("model", values=MODELS),
    *_EVIDENCE,
    *_OPT,
    _b("feasible_at_opt"),
    _s("note", null=True),
    *(_f(f"{q}_cal_{e}", null=True) for q in ("v_opt", "e_min", "v_max") for e in ("lo", "hi")),
    _f("v_opt_cal_nominal_ms", null=True),
    _f("e_min_cal_nominal_wh", null=True),
    _f("cal_at_limit_frac", 0.0, 1.0, null=True),
    _f("cal_beyond_flown_frac", 0.0, 1.0, null=True),
    *(_s(c, null=True) for c in ("param_band_source", "form_band_source", "cal_band_source")),
)

QUASI_STEADY = _table(
    "exp2_quasi_steady_check",
    "Quasi-steady vs closed-loop energy per flown point (results/exp2/quasi_steady_check.csv).",
    *_CASE,
    _f("speed_ms", 0.0, 200.0),
    _b("feasible"),
    _f("cruise_energy_sim_wh"),
    _f("cruise_energy_qs_wh"),
    _f("cruise_error_pct", null=True),
    min_rows=0,  # no point flown
)

SCENARIO_CURVES = _table(
    "exp3_scenario_curves",
    "Energy-speed curves per scenario and model (results/exp3/scenario_curves.csv).",
    *_CASE,
    _s("scenario"),
    _s("model", values=MODELS),
    _f("wind_along_ms"),
    _f("wind_cross_ms"),
    _f("temperature_c"),
    _f("relative_humidity_pct", 0.0, 100.0),
    _f("speed_ms", 0.0, 200.0),
    _f("energy_wh", null=True),
    *_OUTCOME,
    _f("rho_kgm3", 0.0, 5.0),
)

TABLE3 = _table(
    "exp3_table3",
    "Environmental penalties per scenario (results/exp3/table3.csv, Choi 2026 Table 3).",
    *_CASE,
    _s("scenario"),
    _s("model", values=MODELS),
    *_EVIDENCE,
    _f("rho_kgm3", 0.0, 5.0),
    _f("v_base_opt_ms", 0.0, null=True),
    _f("energy_wh", null=True),
    _f("change_pct", null=True),
    *_OPT,
    _b("feasible_at_opt"),
    _s("note", null=True),
    *(_f(f"change{k}_cal_{e}_pct", null=True) for k in ("", "_own_opt") for e in ("lo", "hi")),
    *(_f(f"v_opt_cal_{e}", null=True) for e in ("lo", "hi")),
    _s("cal_band_source", null=True),
)

WIND_OPTIMAL = _table(
    "exp3_wind_optimal_speed",
    "Energy-optimal ground speed vs along-track wind (results/exp3/wind_optimal_speed.csv).",
    *_CASE,
    _s("model", values=MODELS),
    _f("wind_along_ms"),
    *_OPT,
    _s("note", null=True),
)

DENSITIES = _table(
    "exp3_densities",
    "Air density per named scenario (results/exp3/densities.csv).",
    _s("scenario"),
    _f("temperature_c"),
    _f("relative_humidity_pct", 0.0, 100.0),
    _f("rho_kgm3", 0.0, 5.0),
    _f("change_pct"),
)

CAL_DRAWS = _table(
    "exp2_calibration_draws",
    "Draws of the realistic set's calibration, one row each with the drawn parameters "
    "(rule exp2_calibration_band; sim.experiments.exp23.calibration_band).",
    Column("draw", "int", min=1, unique=True),
    _s("cal_band_source"),
    key="draw",
)

CAL_OPTIMA = _table(
    "exp2_calibration_optima",
    "Each calibration draw's quasi-steady optimum per case on the dense speed range "
    "(draw 0 = the nominal calibration; rule exp2_calibration_band).",
    *_CASE,
    Column("draw", "int", min=0),
    _f("v_opt_ms", 0.0, null=True),
    _f("e_min_wh", null=True),
    _b("interior"),
    _b("at_limit"),
    _f("v_max_ms", 0.0, null=True),
    _s("limit", null=True),
    min_rows=0,  # no realistic set
)

CAL_FLOWN = _table(
    "exp2_calibration_flown",
    "2.5-97.5 % of E_draw / E_nominal per case and closed-loop speed (rule exp2_calibration_band).",
    *_CASE,
    _f("speed_ms", 0.0, 200.0),
    _f("ratio_lo", 0.0, null=True),
    _f("ratio_hi", 0.0, null=True),
    Column("n_cal", "int", min=0),
    min_rows=0,
)

CAL_BAND = _table(
    "exp2_calibration_band",
    "The realistic set's energy band from the calibration per case on the dense speed range "
    "(results/exp2/calibration_band.csv; the quasi-steady mission energy, not cut at the grid).",
    *_CASE,
    _f("speed_ms", 0.0, 200.0),
    _f("energy_nominal_wh", null=True),
    _f("energy_cal_lo_wh", null=True),
    _f("energy_cal_hi_wh", null=True),
    _f("cal_rel_lo_pct", null=True),
    _f("cal_rel_hi_pct", null=True),
    Column("n_cal", "int", min=0),
    Column("n_draws", "int", min=0),
    min_rows=0,
)

CAL_PENALTIES = _table(
    "exp3_calibration_penalties",
    "Table 3's penalties of the realistic set over the calibration draws per case and scenario "
    "(rule exp3_calibration_band).",
    *_CASE,
    _s("scenario"),
    min_rows=0,
)

SCHEMAS = (
    POINTS,
    MC_DRAWS,
    EXTENDED,
    SPEED_CURVES,
    TABLE4,
    QUASI_STEADY,
    SCENARIO_CURVES,
    TABLE3,
    WIND_OPTIMAL,
    DENSITIES,
    CAL_DRAWS,
    CAL_OPTIMA,
    CAL_FLOWN,
    CAL_BAND,
    CAL_PENALTIES,
)
