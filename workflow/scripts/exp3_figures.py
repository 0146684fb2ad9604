"""Snakemake script of rule ``exp3_figures``: Figure 3 and the wind-optimal-speed plot."""

import sys

from sim.experiments.exp23.figures import figure3, wind_optimal_figure
from sim.tables import read_table


def main(smk) -> None:
    """Draw Figure 3 and the wind-optimal-speed figure (PNG + SVG)."""
    ev = read_table(smk.input.scenario_curves, "exp3_scenario_curves")
    t3 = read_table(smk.input.table3, "exp3_table3")
    wind = read_table(smk.input.wind_optimal_speed, "exp3_wind_optimal_speed")
    dpi = int(smk.params.dpi)
    figure3(ev, t3, smk.output.fig3_png[: -len(".png")], dpi)
    wind_optimal_figure(wind, smk.output.wind_png[: -len(".png")], dpi)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp3")
