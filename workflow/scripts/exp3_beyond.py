"""Snakemake script of rule ``exp3_beyond``: closed-loop speeds above the grid in every wind
scenario of Experiment 3, per parameter set, so that the calm-air optimum the penalties are read
at and each scenario's own optimum are bracketed by flown speeds (or said to be at the flown
limit). The calm baselines above the grid are Experiment 2's (rule exp2_beyond) when the two
experiments fly the same mission (sim.experiments.exp23.points.exp3_beyond_plan)."""

import logging
import sys

from sim.experiments.exp23.points import exp3_beyond_plan, speed_grid
from sim.experiments.exp23.run import beyond_points, fly_beyond
from sim.experiments.exp23.shortcut import CruiseWindow
from sim.io import log_to_file, write_csv_atomic


def main(smk) -> None:
    """Fly the points above the grid of one parameter set and write them as a batch CSV."""
    log_to_file(smk.log[0])
    cfg = smk.params.cfg
    ps = str(smk.wildcards.parameter_set)
    pts = []
    for cases, scenarios in exp3_beyond_plan(cfg, smk.params.exp2_cfg, ps):
        pts += beyond_points(cfg, ps, smk.params.realistic, scenarios, cases)
    window = None if smk.params.exact else CruiseWindow.from_config(cfg.get("steady_cruise"))
    df = fly_beyond(pts, cfg, smk.params.realistic, max(speed_grid(cfg["speeds"])), window)
    write_csv_atomic(df, smk.output.csv)
    logging.info("%s: %d points beyond the grid (%d planned)", ps, len(df), len(pts))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp3")
