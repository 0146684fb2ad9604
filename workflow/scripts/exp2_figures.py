"""Snakemake script of rule ``exp2_figures``: Figure 2 (PNG + SVG)."""

import sys

from sim.experiments.exp23.figures import figure2
from sim.tables import read_table


def main(smk) -> None:
    """Draw Figure 2 from speed_curves.csv and table4.csv."""
    ev = read_table(smk.input.speed_curves, "exp2_speed_curves")
    t4 = read_table(smk.input.table4, "exp2_table4")
    figure2(ev, t4, smk.output.png[: -len(".png")], int(smk.params.dpi))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
