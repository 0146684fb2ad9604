"""Snakemake script of rule ``exp2_aggregate``: curves, optima, bands and Table 4.

The Monte Carlo draws and the extended optimum come from rules exp2_parameter_mc and exp2_extended.
"""

import logging
import sys

import pandas as pd
import yaml

from sim.analysis.envelope import Envelope
from sim.experiments.exp23.aggregate import concat_batches
from sim.experiments.exp23.evidence import exp2_evidence, spec_resolver
from sim.experiments.exp23.exp2 import exp2_tables
from sim.experiments.exp23.vehicles import vehicle_table
from sim.io import log_to_file, write_csv_atomic
from sim.tables import read_table, write_table
from sim.vehicle.spec import add_platform_dir


def main(smk) -> None:
    """Concatenate the batches and write the Experiment 2 tables."""
    log_to_file(smk.log[0])
    sim = concat_batches([read_table(p, "exp23_points") for p in smk.input.batches])
    with open(smk.input.paper_values, encoding="utf-8") as fh:
        paper = yaml.safe_load(fh)
    draws = read_table(smk.input.draws, "exp2_parameter_mc")
    ext = read_table(smk.input.extended, "exp2_extended")
    add_platform_dir(smk.params.realistic["dir"])
    beyond = pd.concat([pd.read_csv(p) for p in smk.input.beyond], ignore_index=True)
    form = pd.read_csv(smk.input.model_form)
    cal_draws = read_table(smk.input.cal_draws, "exp2_calibration_draws")
    cal = {
        "optima": read_table(smk.input.cal_optima, "exp2_calibration_optima"),
        "flown": read_table(smk.input.cal_flown, "exp2_calibration_flown"),
    }
    source = str(cal_draws["cal_band_source"].iloc[0])
    out = exp2_tables(
        sim, smk.params.cfg, paper, draws, ext, smk.params.realistic["variant"], beyond, form,
        cal, source,
    )  # fmt: skip
    variant = smk.params.realistic["variant"]
    envelope = Envelope.from_frame(pd.read_csv(smk.input.envelope))
    spec_of = spec_resolver(variant)
    out = exp2_evidence(out, envelope, spec_of)
    write_csv_atomic(vehicle_table(smk.params.cfg, spec_of), smk.output.vehicles)
    write_table(sim, smk.output.points, "exp23_points")
    for name in ("speed_curves", "table4", "quasi_steady_check"):
        write_table(out[name], getattr(smk.output, name), f"exp2_{name}")
    qs = out["quasi_steady_check"]
    logging.info(
        "quasi-steady vs closed loop, cruise: max |error| %.2f %%",
        qs["cruise_error_pct"].abs().max(),
    )


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
