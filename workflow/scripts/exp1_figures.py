"""Snakemake script of rule ``exp1_figures``: Figure 1, parity plot, residuals (PNG + SVG)."""

import logging
import sys
from pathlib import Path

import pandas as pd

from sim.experiments.exp1.figures import figure1, parity_plot, residuals_plot, shape_figure
from sim.io import log_to_file


def main(smk) -> None:
    """Draw the Experiment 1 figures from validation_by_flight.csv and cruise_shape.csv."""
    log_to_file(smk.log[0])
    v = pd.read_csv(smk.input.validation)
    dpi = int(smk.params.dpi)
    stem = lambda key: Path(getattr(smk.output, key)).with_suffix("")  # noqa: E731
    figure1(v, stem("fig1_png"), dpi)
    parity_plot(v, stem("parity_png"), dpi, float(smk.params.tost_margin_pct))
    residuals_plot(v, stem("residuals_png"), dpi)
    shape_figure(pd.read_csv(smk.input.cruise_shape), stem("shape_png"), dpi)
    logging.info("wrote %s", list(smk.output))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
