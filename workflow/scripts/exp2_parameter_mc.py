"""Snakemake script of rule ``exp2_parameter_mc``: the platform-parameter Monte Carlo draws."""

import logging
import sys

from sim.experiments.exp23.aggregate import concat_batches
from sim.experiments.exp23.exp2 import parameter_mc_curves
from sim.io import log_to_file
from sim.tables import read_table, write_table


def main(smk) -> None:
    """Write the energy draws (case, model, draw, speed) of the parameter Monte Carlo."""
    log_to_file(smk.log[0])
    sim = concat_batches([read_table(p, "exp23_points") for p in smk.input.batches])
    # the paper set only: the realistic set's uncertainty is its model-form spread
    if "parameter_set" in sim:
        sim = sim[sim["parameter_set"] == "paper"]
    draws = parameter_mc_curves(sim, smk.params.cfg)
    write_table(draws, smk.output.draws, "exp2_parameter_mc")
    logging.info("%d draws x speeds x cases x models", len(draws))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
