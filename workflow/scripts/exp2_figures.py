"""Snakemake script of rule ``exp2_figures``: Figure 2 (PNG + SVG)."""

import sys

import pandas as pd

from sim.experiments.exp23.figures import figure2
from sim.tables import read_table


def main(smk) -> None:
    """Draw Figure 2 from speed_curves.csv and table4.csv."""
    ev = read_table(smk.input.speed_curves, "exp2_speed_curves")
    t4 = read_table(smk.input.table4, "exp2_table4")
    env = pd.read_csv(smk.input.envelope).set_index("quantity")
    v_env = float(env.loc["airspeed_ms", "max"]) if "airspeed_ms" in env.index else float("nan")
    figure2(ev, t4, smk.output.png[: -len(".png")], int(smk.params.dpi), v_env)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
