"""Snakemake script of rule ``exp1_paper_set``: Table 2 on the paper's own flight set (route +
hover + ground flights; sim.experiments.exp1.paper_set), per validation mode.

Writes table2_paper_set.csv (``mode, flight_set`` + the Table 2 columns), paper_set_flights.csv
(every flight of the paper's set: kind, real and predicted energy, error per mode) and
paper_set_counts.csv (the n = 80 / 62 / 66 reading checked on the data).
"""

import logging
import sys

import pandas as pd
import yaml

from sim.data.prepare import load_summary
from sim.experiments.exp1.io import calibration_from_row, read_samples, write_csv_atomic
from sim.experiments.exp1.paper_set import (
    paper_counts,
    paper_set_frame,
    predict_ground_flight,
    predict_hover_flight,
)
from sim.experiments.exp1.replay import ReplayParams, flight_environment
from sim.experiments.exp1.tables import mode_table2
from sim.io import log_to_file
from sim.vehicle.spec import load_platform

#: the flight sets tabulated (name -> kinds)
FLIGHT_SETS = {
    "the paper's (route + hover + ground)": ("route", "hover", "ground"),
    "route + hover": ("route", "hover"),
    "route (ours)": ("route",),
}


def main(smk) -> None:
    """Predict the hover and ground flights; tabulate every mode on the paper's set."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    summary = load_summary(smk.input.summary)
    with open(smk.input.paper_values, encoding="utf-8") as fh:
        paper_n = {str(k): int(v["n"]) for k, v in yaml.safe_load(fh)["table2"].items()}
    counts = paper_counts(summary, paper_n)
    logging.info("paper's n against the data:\n%s", counts.to_string())
    fits = pd.read_csv(smk.input.fit_parameters, dtype={"fold": str}).set_index("fold")
    cal = calibration_from_row(fits.loc["mean"])
    spec = load_platform(cfg["platform"])
    params = ReplayParams.from_config(cfg["replay"], smk.params.phases)
    pay = {int(p) for p in paper_n}
    static = summary[summary["kind"].isin(["hover", "ground"]) & summary["payload_g"].isin(pay)]
    samples = read_samples(smk.input.samples, static["flight"].tolist())
    rows = []
    for _, r in static.iterrows():
        row = r.to_dict()
        if row["kind"] == "ground":
            e = {w: predict_ground_flight(row, cal) for w in (True, False)}
        else:
            g = samples[samples["flight"] == row["flight"]].sort_values("t_s")
            grid_s = float(cfg["fit"]["grid_s"])
            e = {}
            for w in (True, False):
                env = flight_environment(g, row, params, w)
                e[w] = predict_hover_flight(g, row, spec, cal, env, grid_s)
        rows.append({"flight": int(row["flight"]), "wind": e[True], "calm": e[False]})
    static_pred = pd.DataFrame(rows)
    routes = pd.concat(
        [pd.read_csv(smk.input.validation).assign(mode="replay"),
         pd.read_csv(smk.input.validation_planning)],
        ignore_index=True,
    )  # fmt: skip
    tables, flights = [], []
    for mode, g in routes.groupby("mode", sort=False):
        col = "calm" if mode == "plan_calm" else "wind"
        st = static_pred.rename(columns={col: "energy_sim_wh"})
        frame = paper_set_frame(g[g["payload_g"].isin(pay)], st, summary)
        flights.append(frame.assign(mode=mode))
        for name, kinds in FLIGHT_SETS.items():
            t2 = mode_table2(frame[frame["kind"].isin(kinds)], cfg["stats"])
            t2.insert(0, "flight_set", name)
            t2.insert(0, "mode", mode)
            tables.append(t2)
    table = pd.concat(tables, ignore_index=True)
    write_csv_atomic(table, smk.output.table2)
    write_csv_atomic(pd.concat(flights, ignore_index=True), smk.output.flights)
    write_csv_atomic(counts, smk.output.counts)
    logging.info("Table 2 on the paper's set:\n%s", table.to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
