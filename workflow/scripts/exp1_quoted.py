"""Snakemake script of rule ``exp1_quoted``: the numbers of Experiment 1 the report quotes
(results/exp1/quoted.csv; sim.experiments.exp1.quoted) and the peers' provenance
(results/exp1/peer_sources.csv; sim.models.peers.peer_notes)."""

import logging
import sys

import pandas as pd

from sim.experiments.exp1.quoted import exp1_quotes
from sim.io import log_to_file, write_csv_atomic
from sim.models.peers import peer_notes

TABLES = (
    "table2",
    "table2_planning",
    "baselines",
    "peer_models",
    "fit_parameters",
    "physics_variants",
    "cruise_shape",
    "manufacturer_check",
    "table2_paper_set",
    "validation_by_flight",
    "validation_planning",
    "envelope",
)


def main(smk) -> None:
    """Read Experiment 1's result tables and write the quoted numbers."""
    log_to_file(smk.log[0])
    tables = {name: pd.read_csv(getattr(smk.input, name)) for name in TABLES}
    qs = exp1_quotes(tables, smk.params.exp1, smk.params.targets)
    qs.write(smk.output.quoted)
    write_csv_atomic(peer_notes(), smk.output.peer_sources)
    logging.info("%d quoted numbers", len(qs))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
