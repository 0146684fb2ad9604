"""Snakemake script of rule ``exp2_extended``: the optimum beyond the speed grid."""

import logging
import sys

from sim.experiments.exp23.aggregate import concat_batches
from sim.experiments.exp23.exp2 import extended_table
from sim.io import log_to_file
from sim.tables import read_table, write_table


def main(smk) -> None:
    """Write the extended-range optimum per case and model."""
    log_to_file(smk.log[0])
    sim = concat_batches([read_table(p, "exp23_points") for p in smk.input.batches])
    table = extended_table(sim, smk.params.cfg)
    write_table(table, smk.output.extended, "exp2_extended")
    logging.info("extended optimum:\n%s", table.to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
