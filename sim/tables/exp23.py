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
)
