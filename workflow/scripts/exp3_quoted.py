"""Snakemake script of rule ``exp3_quoted``: Experiment 3's numbers the report quotes
(results/exp3/quoted.csv; sim.experiments.exp23.quoted)."""

import sys

import pandas as pd

from sim.experiments.exp23.quoted import exp3_quotes
from sim.io import log_to_file
from sim.yamlio import read_yaml


def main(smk) -> None:
    """Write Experiment 3's quoted numbers."""
    log_to_file(smk.log[0])
    qs = exp3_quotes(
        pd.read_csv(smk.input.table3),
        pd.read_csv(smk.input.densities),
        read_yaml(smk.input.quotes, "paper quotes"),
    )
    qs.write(smk.output.quoted)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp3")
