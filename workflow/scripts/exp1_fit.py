"""Snakemake script of rule ``exp1_fit``: calibrate on the training folds of one fold."""

import logging
import sys

import pandas as pd

from sim.data.prepare import load_summary
from sim.experiments.exp1.experiment import fit_fold
from sim.experiments.exp1.io import read_samples, write_csv_atomic
from sim.experiments.exp1.replay import ReplayParams
from sim.io import log_to_file, write_json_atomic
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """Write fit_<fold>.csv (one row: parameters, uncertainties, diagnostics) and
    autopilot_<fold>.json (the autopilot timing learned on the same training flights)."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    fold = int(smk.wildcards.fold)
    summary = load_summary(smk.input.summary)
    folds = pd.read_csv(smk.input.folds)
    train = folds.loc[folds["fold"] != fold, "flight"].tolist()
    samples = read_samples(smk.input.samples, train)
    fit = fit_fold(
        load_platform(cfg["platform"]), samples, summary, folds, fold,
        ReplayParams.from_config(cfg["replay"], smk.params.phases), cfg["fit"],
    )  # fmt: skip
    write_csv_atomic(pd.DataFrame([fit.to_row()]), smk.output.fit)
    write_json_atomic(smk.output.autopilot, fit.autopilot.as_dict())
    logging.info("fold %d: %s", fold, fit.to_row())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
