"""Snakemake script of rule ``data_figures``: energy vs speed, example flights, route map."""

import logging
import sys
from pathlib import Path

from sim.data import figures
from sim.data.prepare import load_summary
from sim.io import log_to_file
from sim.tables import read_table


def main(smk) -> None:
    """Draw the three real-data figures (PNG + SVG each)."""
    log_to_file(smk.log[0])
    log = logging.getLogger("data_figures")
    cfg = smk.params.data
    dpi = int(smk.params.dpi)
    summary = load_summary(smk.input.summary)
    samples = read_table(smk.input.samples, "flights")
    stem = lambda key: Path(getattr(smk.output, key)).with_suffix("")  # noqa: E731
    figures.energy_vs_speed(summary, stem("energy_png"), dpi)
    figures.example_timeseries(
        samples, summary, list(cfg["example_flights"]), stem("series_png"), dpi
    )
    figures.route_map(samples, summary, stem("map_png"), dpi)
    log.info("wrote %s", list(smk.output))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 data")
