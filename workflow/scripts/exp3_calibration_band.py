"""Snakemake script of rule ``exp3_calibration_band``: the realistic set's penalty band.

The calibration draws of rule exp2_calibration_band, transferred to every platform and applied
to the closed-loop scenario curves (sim.experiments.exp23.calibration_band.exp3_band).
"""

import logging
import sys

import pandas as pd

from sim.experiments.exp1.io import calibration_from_row
from sim.experiments.exp23.aggregate import (
    concat_batches,
    exp3_shared_beyond_keys,
    shared_rows,
)
from sim.experiments.exp23.calibration_band import Transfer, calibrations, exp3_band
from sim.experiments.exp23.transfer import DragAnchor
from sim.io import log_to_file
from sim.tables import read_table, write_table
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """Write the penalty band per case and scenario."""
    log_to_file(smk.log[0])
    cfg = smk.params.cfg
    variants = pd.read_csv(smk.input.variants).set_index("variant", drop=False)
    nominal = calibration_from_row(variants.loc[smk.params.variant])
    draws = read_table(smk.input.draws, "exp2_calibration_draws")
    transfer = Transfer(
        load_platform(smk.params.reference),
        float(smk.params.transfer["reynolds_exponent"]),
        DragAnchor.from_config(smk.params.transfer["drag_area"]),
    )
    if "realistic" in cfg["parameter_sets"]:
        own = [read_table(p, "exp23_points") for p in smk.input.batches]
        beyond = [pd.read_csv(p) for p in smk.input.beyond]
        beyond += [
            b[b["key"].isin(set(exp3_shared_beyond_keys(cfg, smk.params.exp2_cfg, p)))]
            for b, p in ((pd.read_csv(p), p) for p in smk.input.exp2_beyond)
        ]
        shared = shared_rows(cfg, smk.params.exp2_cfg, smk.input.exp2_batches)
        sim = concat_batches(own + shared + [b for b in beyond if len(b)])
        band = exp3_band(sim, cfg, [nominal, *calibrations(nominal, draws)], transfer)
    else:
        band = pd.DataFrame(columns=["platform", "payload_kg", "scenario"])
    write_table(band, smk.output.penalties, "exp3_calibration_penalties")
    logging.info("penalty band:\n%s", band.to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp3")
