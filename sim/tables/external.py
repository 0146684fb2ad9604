"""Schemas of the external held-out check (rule ``exp2_external``): its input data file and
its result tables (:mod:`sim.experiments.exp23.external`). The result tables allow
undeclared columns; they fix the columns the report reads."""

from __future__ import annotations

from sim.tables import Column, RowCheck, TableSchema

_SETS = ("paper", "realistic")
_BASES = ("bracket", "platform file", "hover matched")
_QUANTITIES = ("power", "current")


def _f(name: str, lo: float | None = None, hi: float | None = None, *, null: bool = False):
    return Column(name, "float", nullable=null, min=lo, max=hi)


def _s(name: str, *, null: bool = False, values: tuple[str, ...] | None = None) -> Column:
    return Column(name, "str", nullable=null, values=values)


_CASE = (
    _s("parameter_set", values=_SETS),
    _s("variant", null=True),
    Column("primary", "bool"),
    _f("mass_kg", 0.0, 100.0),
    _s("mass_basis", values=_BASES),
)

POINTS = TableSchema(
    "external_power_vs_speed",
    "Published power (or battery current) vs speed points, one row each, with the artefact "
    "it was read from (workflow/resources/external/power_vs_speed.csv; the sources' "
    "provenance is in sources.yaml beside it).",
    (
        _s("source"),
        _f("speed_ms", 0.0, 100.0),
        _s("quantity", values=_QUANTITIES),
        _f("value", 0.0),
        _s("unit", values=("W", "A")),
        _s("artefact"),
        _s("how_obtained"),
    ),
    key="source",
    checks=(
        RowCheck("value must be positive", lambda df: ~(df["value"] > 0)),
        RowCheck(
            "unit must be W for power and A for current",
            lambda df: (
                ~(
                    ((df["quantity"] == "power") & (df["unit"] == "W"))
                    | ((df["quantity"] == "current") & (df["unit"] == "A"))
                )
            ),
        ),
    ),
)

CHECK = TableSchema(
    "exp2_external_check",
    "External held-out check, one row per source x parameter set x mass x speed: the model's "
    "and the data's ratio q(V)/q(V_ref), their difference, the model's advance ratio and "
    "evidence class (results/exp2/external_check.csv).",
    (
        _s("source"),
        _s("quantity", values=_QUANTITIES),
        *_CASE,
        _f("speed_ms", 0.0, 100.0),
        _f("reference_speed_ms", 0.0, 100.0),
        _f("data_value", 0.0),
        _f("model_value", 0.0, null=True),
        _f("ratio_data", 0.0),
        _f("ratio_model", 0.0, null=True),
        _f("ratio_diff", null=True),
        _f("advance_ratio", 0.0, null=True),
        Column("feasible", "bool"),
        _s("evidence", values=("inside", "extrapolated")),
        _s("evidence_detail", null=True),
        _s("evidence_class"),
    ),
    key="source",
    extra_columns=True,
)

SUMMARY = TableSchema(
    "exp2_external_summary",
    "External held-out check, one row per source x parameter set x mass: ratio errors above "
    "the calibration's top airspeed, the power bucket, the speed of least energy per metre "
    "(model vs data), the advance ratio reached (results/exp2/external_summary.csv).",
    (
        _s("source"),
        _s("quantity", values=_QUANTITIES),
        *_CASE,
        _f("above_ms", 0.0),
        Column("n_above", "int", min=0),
        _f("rms_diff_above", 0.0, null=True),
        _f("max_abs_diff_above", 0.0, null=True),
        _f("mean_diff_above", null=True),
        _f("top_speed_ms", 0.0),
        _f("ratio_model_top", 0.0, null=True),
        _f("ratio_data_top", 0.0),
        _f("advance_ratio_top", 0.0, null=True),
        _f("advance_ratio_calibration_max", 0.0, null=True),
        _f("bucket_speed_model_ms", 0.0),
        _f("bucket_ratio_model", 0.0),
        _f("bucket_speed_data_ms", 0.0),
        _f("bucket_ratio_data", 0.0),
        _f("v_opt_per_m_model_ms", 0.0),
        _f("v_opt_per_m_data_ms", 0.0),
        _s("evidence_class"),
    ),
    key="source",
    extra_columns=True,
)

TERMS = TableSchema(
    "exp2_external_terms",
    "The model's shaft power split by term at the check's speeds, and the sensitivity of its "
    "power ratio to the parameters that shape the high-speed rise (diagnostics, not fits; "
    "results/exp2/external_terms.csv).",
    (
        *_CASE,
        _f("speed_ms", 0.0, 100.0),
        _f("ratio_model", 0.0),
        _f("shaft_w"),
        _f("body_drag_w"),
        _f("inplane_rotor_drag_w"),
        _f("induced_mu_slope_part_w"),
        _s("evidence_class"),
    ),
    key="parameter_set",
    extra_columns=True,
)

CURVES = TableSchema(
    "exp2_external_curves",
    "The model's level-flight curves of the external check on a speed grid from hover, one "
    "row per parameter set x mass x speed (results/exp2/external_curves.csv).",
    (
        *_CASE,
        _f("speed_ms", 0.0, 100.0),
        _f("power_w", 0.0),
        _f("current_a", 0.0, null=True),
        _f("power_ratio", 0.0),
        _f("current_ratio", 0.0, null=True),
        _f("power_per_m_j", 0.0, null=True),
        _f("advance_ratio", 0.0),
        Column("feasible", "bool"),
        _s("evidence_class"),
    ),
    key="parameter_set",
    extra_columns=True,
)

SCHEMAS = (POINTS, CHECK, SUMMARY, TERMS, CURVES)
