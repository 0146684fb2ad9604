"""Snakemake script of rule ``exp2_external``: the Iris sets against published data beyond
the calibration envelope (sim.experiments.exp23.external; nothing is fitted to the data).

Writes results/exp2/external_{check,summary,terms,curves}.csv and the figure
results/exp2/figures/external_check.{png,svg}.
"""

import logging
import sys

import numpy as np
import pandas as pd

from sim.analysis.envelope import Envelope
from sim.experiments.exp23.external import (
    check_rows,
    curve_rows,
    environment,
    hover_power,
    load_sources,
    make_cases,
    model_sets,
    summary_rows,
    term_rows,
)
from sim.experiments.exp23.external_figure import external_figure
from sim.io import log_to_file
from sim.tables import read_table, write_table
from sim.vehicle.spec import add_platform_dir


def main(smk) -> None:
    """Compare, summarise, split the terms, draw."""
    log_to_file(smk.log[0])
    cfg = smk.params.cfg
    add_platform_dir(smk.params.realistic["dir"])
    sources = load_sources(smk.input.points, smk.input.sources, float(cfg["fit_step_ms"]))
    envelope = Envelope.from_frame(pd.read_csv(smk.input.envelope))
    env, height = environment(cfg["environment"])
    sets = model_sets(
        cfg["platform"], smk.params.sets, smk.params.realistic["variant"], smk.params.variants
    )
    hover_w = hover_power(sources, cfg["hover_match"])
    cases = make_cases(sets, cfg["masses_kg"], hover_w, env, height)
    soc = float(cfg["battery_soc"])
    check = check_rows(sources, cases, envelope, cfg["platform"], soc)
    qs = read_table(smk.input.quasi_steady_check, "exp2_quasi_steady_check")
    above = float(cfg["above_ms"])
    summary = summary_rows(
        check, sources, cases, envelope, soc, cfg["per_metre"], qs, float(cfg["wind_nuisance_ms"]),
        above,
    )  # fmt: skip
    terms = term_rows(cases, cfg["term_speeds_ms"], 0.0, edge_ms=above)
    c = cfg["curves"]
    grid = np.round(np.arange(0.0, float(c["max_ms"]) + 1e-9, float(c["step_ms"])), 9)
    curves = curve_rows(cases, grid, soc)
    write_table(check, smk.output.check, "exp2_external_check")
    write_table(summary, smk.output.summary, "exp2_external_summary")
    write_table(terms, smk.output.terms, "exp2_external_terms")
    write_table(curves, smk.output.curves, "exp2_external_curves")
    external_figure(check, curves, summary, above, smk.output.png[: -len(".png")],
                    int(smk.params.dpi))  # fmt: skip
    cols = ["source", "parameter_set", "variant", "mass_kg", "mass_basis", "rms_diff_above",
            "mean_diff_above", "ratio_model_top", "ratio_data_top", "advance_ratio_top",
            "v_opt_per_m_model_ms", "v_opt_per_m_data_ms"]  # fmt: skip
    logging.info("external check summary:\n%s", summary[cols].to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2_external")
