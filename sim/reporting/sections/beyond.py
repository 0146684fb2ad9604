"""Results: evidence beyond the envelope — the transferred Iris against published measurements
of a 3DR IRIS to 15 m/s (rule exp2_external; nothing fitted to the data)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sim.reporting.formatting import Column, fixed
from sim.reporting.registry import BuildContext, Section, figure_inputs
from sim.reporting.sections._shared import is_true, results_path

SOURCES = ("difranco2016_authorfit", "chang2016_digitised")  # the digitised points: Figure
BASES = ("platform file", "hover matched")


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "summary": results_path(config, "exp2/external_summary.csv"),
        **figure_inputs("external", results_path(config, "exp2/figures/external_check")),
    }


def build(ctx: BuildContext) -> dict[str, Any]:
    """The external check's table and figure."""
    s = ctx.csv("summary", ("source", "parameter_set", "mass_basis", "ratio_model_top"))
    sel = s[(s["parameter_set"] == "paper") | s["primary"].map(is_true)]
    rows = []
    for src in SOURCES:
        for ps in ("realistic", "paper"):
            for basis in BASES:
                g = sel[(sel["source"] == src) & (sel["parameter_set"] == ps)
                        & (sel["mass_basis"] == basis)]  # fmt: skip
                if g.empty:
                    continue
                r = g.iloc[0]
                rows.append({
                    "source": ctx.labels.name("external", src),
                    "set": ctx.labels.short("parameter_set", ps),
                    "basis": basis,
                    "mass": r["mass_kg"],
                    "top": r["top_speed_ms"],
                    "model": r["ratio_model_top"],
                    "data": r["ratio_data_top"],
                    "rms": r["rms_diff_above"],
                    "v_model": r["v_opt_per_m_model_ms"],
                    "v_data": r["v_opt_per_m_data_ms"],
                    "mu": r["advance_ratio_top"],
                })  # fmt: skip
    table = ctx.table(
        "tab:external",
        [
            Column("source", "Data", numeric=False),
            Column("set", "Set", numeric=False),
            Column("basis", "Mass from", numeric=False),
            Column("mass", "Mass", "kg", fixed(2)),
            Column("top", "V top", "m/s", fixed(0)),
            Column("model", "model", fmt=fixed(2), group="ratio at V top"),
            Column("data", "data", fmt=fixed(2), group="ratio at V top"),
            Column("rms", "RMS above", fmt=fixed(2)),
            Column("v_model", "model", "m/s", fixed(1), group="least energy per metre"),
            Column("v_data", "data", "m/s", fixed(1), group="least energy per metre"),
            Column("mu", "μ at V top", fmt=fixed(2)),
        ],
        rows,
        css_class="small",
        source="results/exp2/external_summary.csv",
    )
    return {"external_table": table, "external_fig": ctx.figure("fig:external", "external")}


SECTION = Section(
    key="beyond",
    title="Evidence beyond the envelope",
    order=55,
    template="main/beyond.html.j2",
    build=build,
    inputs=_inputs,
)
