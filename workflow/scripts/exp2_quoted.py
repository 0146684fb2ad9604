"""Snakemake script of rule ``exp2_quoted``: Experiment 2's numbers the report quotes
(results/exp2/quoted.csv; sim.experiments.exp23.quoted)."""

import sys

import pandas as pd

from sim.experiments.exp23.quoted import exp2_quotes, external_quotes
from sim.io import log_to_file
from sim.yamlio import read_yaml


def main(smk) -> None:
    """Write Experiment 2's quoted numbers."""
    log_to_file(smk.log[0])
    qs = exp2_quotes(
        pd.read_csv(smk.input.table4),
        pd.read_csv(smk.input.vehicles),
        smk.params.cfg,
        read_yaml(smk.input.quotes, "paper quotes"),
    )
    if smk.input.get("external"):
        qs.extend(external_quotes(pd.read_csv(smk.input.external)))
    qs.write(smk.output.quoted)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
