"""Snakemake script of rule ``exp3_aggregate``: curves, penalties, Table 3, wind optimum."""

import logging
import sys

import pandas as pd
import yaml

from sim.analysis.envelope import Envelope
from sim.experiments.exp23.aggregate import (
    concat_batches,
    exp3_shared_beyond_keys,
    shared_rows,
)
from sim.experiments.exp23.evidence import exp3_evidence, spec_resolver
from sim.experiments.exp23.exp3 import exp3_tables
from sim.io import log_to_file
from sim.tables import read_table, write_table
from sim.vehicle.spec import add_platform_dir


def main(smk) -> None:
    """Concatenate the batches and write the Experiment 3 tables."""
    log_to_file(smk.log[0])
    beyond = [pd.read_csv(p) for p in smk.input.beyond]
    # the calm curves above the grid of Experiment 3's cases, flown by rule exp2_beyond
    beyond += [
        b[b["key"].isin(set(wanted))]
        for b, wanted in (
            (pd.read_csv(p), exp3_shared_beyond_keys(smk.params.cfg, smk.params.exp2_cfg, p))
            for p in smk.input.exp2_beyond
        )
    ]
    sim = concat_batches(
        [read_table(p, "exp23_points") for p in smk.input.batches]
        + shared_rows(smk.params.cfg, smk.params.exp2_cfg, smk.input.exp2_batches)
        + [b for b in beyond if len(b)]
    )
    with open(smk.input.paper_values, encoding="utf-8") as fh:
        paper = yaml.safe_load(fh)
    draws = read_table(smk.input.cal_draws, "exp2_calibration_draws")
    band = read_table(smk.input.cal_penalties, "exp3_calibration_penalties")
    out = exp3_tables(sim, smk.params.cfg, paper, band, str(draws["cal_band_source"].iloc[0]))
    add_platform_dir(smk.params.realistic["dir"])
    envelope = Envelope.from_frame(pd.read_csv(smk.input.envelope))
    out = exp3_evidence(out, envelope, spec_resolver(smk.params.realistic["variant"]))
    write_table(sim, smk.output.points, "exp23_points")
    for name in ("scenario_curves", "table3", "wind_optimal_speed", "densities"):
        write_table(out[name], getattr(smk.output, name), f"exp3_{name}")
    logging.info("exp3: %d closed-loop points, %d table rows", len(sim), len(out["table3"]))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp3")
