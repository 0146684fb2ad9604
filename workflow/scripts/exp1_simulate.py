"""Snakemake script of rule ``exp1_simulate``: closed-loop replays of one batch of a fold."""

import logging
import sys

import pandas as pd

from sim.data.phases import PhaseParams
from sim.data.prepare import load_summary
from sim.experiments.exp1.experiment import batch_flights, build_replays, simulate_flights
from sim.experiments.exp1.io import (
    calibration_from_csv,
    read_autopilot,
    read_samples,
    write_csv_atomic,
)
from sim.experiments.exp1.replay import ReplayParams
from sim.io import log_to_file
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """Write sim_<mode>_<fold>_<batch>.csv: one row per held-out flight of the batch."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    fold, batch = int(smk.wildcards.fold), int(smk.wildcards.batch)
    mode = str(smk.wildcards.mode)
    summary = load_summary(smk.input.summary)
    folds = pd.read_csv(smk.input.folds)
    flights = batch_flights(folds, fold, batch, int(cfg["batches_per_fold"]))
    cal = calibration_from_csv(smk.input.fit, fold)
    samples = read_samples(smk.input.samples, flights)
    replays = build_replays(
        samples,
        summary,
        flights,
        ReplayParams.from_config(cfg["replay"], smk.params.phases),
        int(cfg["seed"]),
        mode,
        read_autopilot(smk.input.autopilot),
    )
    sims = simulate_flights(
        load_platform(cfg["platform"]), cal, replays,
        PhaseParams.from_mapping(smk.params.phases),
        summary.set_index("flight")["speed_ms"].to_dict(),
    )  # fmt: skip
    sims.insert(1, "fold", fold)
    sims.insert(2, "mode", mode)
    write_csv_atomic(sims.drop(columns=["wall_s"]), smk.output.sims)
    logging.info("%s fold %d batch %d: %d flights, %.1f s simulated wall time",
                 mode, fold, batch, len(sims), sims["wall_s"].sum())  # fmt: skip


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
