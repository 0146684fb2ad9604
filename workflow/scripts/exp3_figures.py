"""Snakemake script of rule ``exp3_figures``: Figure 3 and the wind-optimal-speed plot."""

import sys

import pandas as pd

from sim.experiments.exp23.figures import figure3, wind_optimal_figure


def main(smk) -> None:
    """Draw Figure 3 and the wind-optimal-speed figure (PNG + SVG)."""
    ev = pd.read_csv(smk.input.scenario_curves)
    t3 = pd.read_csv(smk.input.table3)
    wind = pd.read_csv(smk.input.wind_optimal_speed)
    dpi = int(smk.params.dpi)
    figure3(ev, t3, smk.output.fig3_png[: -len(".png")], dpi)
    wind_optimal_figure(wind, smk.output.wind_png[: -len(".png")], dpi)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp3")
