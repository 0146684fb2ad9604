"""Snakemake script of rule ``exp2_calibration_band``: the realistic set's calibration band.

Draws the primary variant's calibration from its fitted covariance and fold spread, transfers
every draw to every platform and writes each draw's optimum and the energy bands
(sim.experiments.exp23.calibration_band).
"""

import dataclasses
import logging
import sys
from pathlib import Path

import pandas as pd

from sim.experiments.exp1.io import calibration_from_row
from sim.experiments.exp23.aggregate import concat_batches
from sim.experiments.exp23.calibration_band import (
    DENSE_COLUMNS,
    FLOWN_COLUMNS,
    OPTIMA_COLUMNS,
    CalibrationUncertainty,
    Transfer,
    band_source,
    calibrations,
    draw_parameters,
    exp2_band,
)
from sim.experiments.exp23.points import cases
from sim.experiments.exp23.transfer import DragAnchor
from sim.io import log_to_file, write_csv_atomic
from sim.tables import read_table, write_table
from sim.vehicle.spec import load_platform

_META = ("name", "description", "sources", "notes")
EMPTY = {"optima": OPTIMA_COLUMNS, "flown": FLOWN_COLUMNS, "dense": DENSE_COLUMNS}


def _check_transfer(transfer: Transfer, cal, cfg, realistic) -> None:
    """The nominal draw must be the platform rule transfer_platforms wrote (one transfer)."""
    for platform, _ in cases(cfg):
        path = Path(realistic["dir"]) / f"{platform}_realistic_{realistic['variant']}.yaml"
        written = load_platform(path)
        mine = transfer.specs(platform, [cal])[0]
        diff = [f.name for f in dataclasses.fields(mine) if f.name not in _META
                and getattr(mine, f.name) != getattr(written, f.name)]  # fmt: skip
        if diff:
            raise ValueError(f"{path}: the nominal draw's transfer differs in {diff}")


def main(smk) -> None:
    """Write the draws, the per-draw optima and the energy bands."""
    log_to_file(smk.log[0])
    cfg = smk.params.cfg
    variant = smk.params.realistic["variant"]
    variants = pd.read_csv(smk.input.variants).set_index("variant", drop=False)
    nominal = calibration_from_row(variants.loc[variant])
    unc = CalibrationUncertainty.from_tables(
        pd.read_csv(smk.input.covariance), pd.read_csv(smk.input.fit_parameters), variant
    )
    bc = cfg["calibration_band"]
    draws, acceptance = draw_parameters(unc, int(bc["draws"]), int(bc["seed"]))
    source = band_source(unc, len(draws), acceptance)
    logging.info("%s\n%s", source, unc.component_se().to_string())
    write_csv_atomic(unc.component_se(), smk.output.parameters)
    write_table(draws.assign(cal_band_source=source), smk.output.draws, "exp2_calibration_draws")
    ref = load_platform(smk.params.reference)
    transfer = Transfer(
        ref,
        float(cfg["transfer"]["reynolds_exponent"]),
        DragAnchor.from_config(cfg["transfer"]["drag_area"]),
    )
    if "realistic" in cfg["parameter_sets"]:
        _check_transfer(transfer, nominal, cfg, smk.params.realistic)
        sim = concat_batches([read_table(p, "exp23_points") for p in smk.input.batches])
        sim = sim[sim["parameter_set"] == "realistic"]
        beyond = pd.concat([pd.read_csv(p) for p in smk.input.beyond], ignore_index=True)
        if "parameter_set" in beyond:
            beyond = beyond[beyond["parameter_set"] == "realistic"]
        out = exp2_band(sim, beyond, cfg, [nominal, *calibrations(nominal, draws)], transfer)
    else:
        out = {k: pd.DataFrame(columns=c) for k, c in EMPTY.items()}
    write_table(out["optima"], smk.output.optima, "exp2_calibration_optima")
    write_table(out["flown"], smk.output.flown, "exp2_calibration_flown")
    write_table(out["dense"], smk.output.band, "exp2_calibration_band")
    logging.info("optima:\n%s", out["optima"].query("draw == 0").to_string())


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
