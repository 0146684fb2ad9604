"""Snakemake script of rule ``exp1_calibrated_platform``: the planner's calibration file.

The fold-mean of the training-fold fits (``fit_parameters.csv``, row ``mean``) becomes
``results/exp1/<platform>_calibrated.yaml``, which ``uav-energy`` applies by default; its
``envelope`` block (``envelope.csv``) says where the calibration flights tested the model.
"""

import logging
import sys

import pandas as pd
import yaml

from sim.analysis.envelope import Envelope
from sim.experiments.exp1.calibration import calibration_overrides
from sim.experiments.exp1.io import calibration_from_row
from sim.io import atomic_path, log_to_file
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """Write the overrides YAML from the mean of the per-fold calibrations."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    fits = pd.read_csv(smk.input.fit_parameters, dtype={"fold": str}).set_index("fold")
    cal = calibration_from_row(fits.loc["mean"])
    n_folds = int(((fits.index != "mean") & (fits.index != "sd")).sum())
    source = f"Experiment 1 calibration, mean of {n_folds} training-fold fits (fit_parameters.csv)"
    doc = calibration_overrides(
        load_platform(cfg["planner_platform"]), cal, source, load_platform(cfg["platform"])
    )
    doc["envelope"] = Envelope.from_frame(pd.read_csv(smk.input.envelope)).to_mapping()
    with atomic_path(smk.output.platform) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        yaml.safe_dump(doc, fh, sort_keys=False, width=100)
    logging.info("calibration from %d folds: %s", n_folds, cal)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
