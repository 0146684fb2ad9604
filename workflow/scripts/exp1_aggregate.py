"""Snakemake script of rule ``exp1_aggregate``: tables and the peer comparison."""

import json
import logging
import sys

import pandas as pd

from sim.data.prepare import load_summary
from sim.experiments.exp1.experiment import aggregate
from sim.experiments.exp1.io import write_csv_atomic
from sim.io import log_to_file
from sim.models.peers import Vehicle


def main(smk) -> None:
    """Write validation_by_flight, table2, fit_parameters, peer_models and peer_parameters."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    summary = load_summary(smk.input.summary)
    folds = pd.read_csv(smk.input.folds)
    sims = pd.concat([pd.read_csv(p) for p in smk.input.sims], ignore_index=True)
    fits = pd.concat([pd.read_csv(p) for p in smk.input.fits], ignore_index=True)
    with open(smk.input.floor) as fh:
        floor = json.load(fh)
    # the peers' vehicle: exp1.peers.platform, null or absent = exp1.platform
    peer_platform = (cfg.get("peers") or {}).get("platform") or cfg["platform"]
    logging.info("peer models: vehicle constants of platform %s", peer_platform)
    out = aggregate(
        summary,
        folds,
        sims.drop(columns=["fold"]),
        fits,
        floor,
        cfg,
        Vehicle.from_spec(peer_platform),
    )
    for name in ("validation", "table2", "fit_parameters", "peer_models", "peer_parameters"):
        write_csv_atomic(out[name], getattr(smk.output, name))
    logging.info("table2:\n%s", out["table2"].to_string())
    logging.info("peers:\n%s", out["peer_models"].to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
