"""Snakemake script of rule ``exp1_calibrated_platform``: the planner's calibration file.

The fold-mean of the training-fold fits (``fit_parameters.csv``, row ``mean``) becomes
``results/exp1/<platform>_calibrated.yaml``, which ``uav-energy`` applies by default.
"""

import logging
import sys

import pandas as pd
import yaml

from sim.experiments.exp1.calibration import Calibration, calibration_overrides
from sim.io import atomic_path, log_to_file
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """Write the overrides YAML from the mean of the per-fold calibrations."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    fits = pd.read_csv(smk.input.fit_parameters, dtype={"fold": str}).set_index("fold")
    mean = fits.loc["mean"]
    cal = Calibration(**{k: float(mean[k]) for k in Calibration.__dataclass_fields__})
    n_folds = int(((fits.index != "mean") & (fits.index != "sd")).sum())
    source = f"Experiment 1 calibration, mean of {n_folds} training-fold fits (fit_parameters.csv)"
    doc = calibration_overrides(
        load_platform(cfg["platform"]), cal, source, float(cfg["max_hover_thrust_share"])
    )
    with atomic_path(smk.output.platform) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        yaml.safe_dump(doc, fh, sort_keys=False, width=100)
    logging.info("calibration from %d folds: %s", n_folds, cal)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
