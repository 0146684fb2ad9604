"""Snakemake script of rule ``exp1_aggregate``: every result table of Experiment 1."""

import json
import logging
import sys

import pandas as pd
import yaml

from sim.data.prepare import load_summary
from sim.experiments.exp1.io import write_csv_atomic
from sim.experiments.exp1.tables import aggregate
from sim.io import log_to_file
from sim.models.peers import Vehicle

OUTPUTS = (
    "validation",
    "validation_planning",
    "table2",
    "table2_planning",
    "baselines",
    "cruise_shape",
    "fit_parameters",
    "peer_models",
    "peer_parameters",
)


def main(smk) -> None:
    """Write the tables named in OUTPUTS (see sim.experiments.exp1.tables)."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    summary = load_summary(smk.input.summary)
    folds = pd.read_csv(smk.input.folds)
    sims = pd.concat([pd.read_csv(p) for p in smk.input.sims], ignore_index=True)
    fits = pd.concat([pd.read_csv(p) for p in smk.input.fits], ignore_index=True)
    with open(smk.input.floor, encoding="utf-8") as fh:
        floor = json.load(fh)
    with open(smk.input.paper_values, encoding="utf-8") as fh:
        paper_t2 = {str(k): float(v["mape_pct"]) for k, v in yaml.safe_load(fh)["table2"].items()}
    out = aggregate(
        summary, folds, sims, fits, floor, cfg, Vehicle.from_spec(cfg["platform"]), paper_t2,
        tuple(cfg["modes"]),
    )  # fmt: skip
    for name in OUTPUTS:
        write_csv_atomic(out[name], getattr(smk.output, name))
    for name in ("table2", "table2_planning", "baselines"):
        logging.info("%s:\n%s", name, out[name].to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
