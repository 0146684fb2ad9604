"""Snakemake script of rule ``exp1_envelope``: the validated envelope of the calibration.

Writes ``results/exp1/envelope.csv`` (one row per quantity with its range over the calibration
flights; sim.experiments.exp1.envelope): Experiments 2-3 and the planner classify every number
against it (inside, or extrapolated and by how much).
"""

import logging
import sys

import pandas as pd

from sim.data.prepare import load_summary
from sim.experiments.exp1.envelope import calibration_envelope
from sim.experiments.exp1.experiment import build_replays
from sim.experiments.exp1.io import calibration_from_row, read_samples, write_csv_atomic
from sim.experiments.exp1.replay import ReplayParams
from sim.io import log_to_file
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """The envelope of every eligible route flight with the fold-mean calibration."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    spec = load_platform(cfg["platform"])
    summary = load_summary(smk.input.summary)
    flights = pd.read_csv(smk.input.folds)["flight"].astype(int).tolist()
    samples = read_samples(smk.input.samples, flights)
    params = ReplayParams.from_config(cfg["replay"], smk.params.phases)
    fits = pd.read_csv(smk.input.fit_parameters, dtype={"fold": str}).set_index("fold")
    cal = calibration_from_row(fits.loc["mean"])
    replays = build_replays(samples, summary, flights, params)
    source = f"Experiment 1 calibration flights ({len(flights)} route flights of {spec.name})"
    q = float(cfg["envelope"]["upper_quantile"])
    env = calibration_envelope(spec, cal, replays, cfg["fit"], source, q)
    write_csv_atomic(env.to_frame(), smk.output.envelope)
    for k, (lo, hi) in env.ranges.items():
        logging.info("envelope %s: %.4g .. %.4g", k, lo, hi)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
