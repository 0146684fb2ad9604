"""Snakemake script of rule ``exp1_folds``: eligible route flights and their grouped K-fold."""

import logging
import sys

from sim.data.prepare import load_summary
from sim.experiments.exp1.experiment import assign_folds, select_flights
from sim.experiments.exp1.io import write_csv_atomic
from sim.io import log_to_file


def main(smk) -> None:
    """Write folds.csv (flight, fold, group)."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    summary = load_summary(smk.input.summary)
    sel = select_flights(summary, smk.params.exclude_flags, cfg["flights"])
    folds = assign_folds(sel, int(cfg["folds"]["k"]), int(cfg["folds"]["seed"]))
    write_csv_atomic(folds, smk.output.folds)
    logging.info("%d flights in %d folds: %s", len(folds), cfg["folds"]["k"],
                 folds["fold"].value_counts().sort_index().to_dict())  # fmt: skip


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
