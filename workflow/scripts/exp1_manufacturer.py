"""Snakemake script of rule ``exp1_manufacturer``: DJI's published M100 flight times against the
M100-learned efficiencies (sim.experiments.exp1.manufacturer)."""

import logging
import sys

import pandas as pd

from sim.experiments.exp1.io import calibration_from_row, write_csv_atomic
from sim.experiments.exp1.manufacturer import manufacturer_table
from sim.io import log_to_file


def main(smk) -> None:
    """Write manufacturer_check.csv from the fold-mean calibration."""
    log_to_file(smk.log[0])
    fits = pd.read_csv(smk.input.fit_parameters, dtype={"fold": str}).set_index("fold")
    cal = calibration_from_row(fits.loc["mean"])
    p = smk.params.manufacturer
    table = manufacturer_table(cal, None, float(p["reserve"]), [float(p["avionics_w"])])
    write_csv_atomic(table, smk.output.table)
    logging.info("manufacturer check:\n%s", table.to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
