"""Snakemake script of rule ``exp2_extended``: the optimum beyond the speed grid."""

import logging
import sys

import pandas as pd

from sim.experiments.exp23.aggregate import concat_batches
from sim.experiments.exp23.exp2 import extended_table, model_form_table, per_set
from sim.io import log_to_file, write_csv_atomic
from sim.tables import read_table, write_table
from sim.vehicle.spec import add_platform_dir


def main(smk) -> None:
    """Write the extended-range optimum per case and model."""
    log_to_file(smk.log[0])
    sim = concat_batches([read_table(p, "exp23_points") for p in smk.input.batches])
    add_platform_dir(smk.params.realistic["dir"])
    table = per_set(
        sim, smk.params.cfg, smk.params.realistic["variant"],
        lambda sub, c, with_paper: {"t": extended_table(sub, c)},
    )["t"]  # fmt: skip
    write_table(table, smk.output.extended, "exp2_extended")
    if "realistic" in smk.params.cfg["parameter_sets"]:
        form = model_form_table(sim, smk.params.cfg, smk.params.variants)
    else:
        form = pd.DataFrame(columns=["platform", "payload_kg", "variant"])
    write_csv_atomic(form, smk.output.model_form)
    logging.info("extended optimum:\n%s", table.to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
