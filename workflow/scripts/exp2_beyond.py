"""Snakemake script of rule ``exp2_beyond``: closed-loop speeds above the grid, per parameter set
(sim.experiments.exp23.run.beyond_points + fly_beyond), so that every optimum reported is
bracketed by flown speeds or said to be at the flown limit."""

import logging
import sys

from sim.experiments.exp23.points import speed_grid
from sim.experiments.exp23.run import beyond_points, fly_beyond
from sim.experiments.exp23.shortcut import CruiseWindow
from sim.io import log_to_file, write_csv_atomic


def main(smk) -> None:
    """Fly the points above the grid of one parameter set and write them as a batch CSV."""
    log_to_file(smk.log[0])
    cfg = smk.params.cfg
    ps = str(smk.wildcards.parameter_set)
    pts = beyond_points(cfg, ps, smk.params.realistic)
    window = None if smk.params.exact else CruiseWindow.from_config(cfg.get("steady_cruise"))
    df = fly_beyond(pts, cfg, smk.params.realistic, max(speed_grid(cfg["speeds"])), window)
    write_csv_atomic(df, smk.output.csv)
    logging.info("%s: %d points beyond the grid (%d planned), up to %s m/s", ps, len(df),
                 len(pts), df["speed_ms"].max() if len(df) else "-")  # fmt: skip


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
