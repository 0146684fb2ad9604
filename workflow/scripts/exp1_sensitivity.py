"""Snakemake script of rule ``exp1_sensitivity``: physics variants and the temperature model.

Writes physics_variants.csv (each variant fitted on all eligible flights: the parameter sets
Experiments 2-3 transfer), fit_covariance.csv (the same fits' valid covariance,
sim.experiments.exp1.covariance) and sensitivity.csv (held-out state-replay MAPE per variant and per
temperature model; sim.experiments.exp1.sensitivity).
"""

import logging
import sys
from dataclasses import replace

import pandas as pd

from sim.data.prepare import load_summary
from sim.experiments.exp1.calibration import fit_ground_powers
from sim.experiments.exp1.climate import Climate
from sim.experiments.exp1.experiment import build_replays, training_states
from sim.experiments.exp1.io import read_samples, write_csv_atomic
from sim.experiments.exp1.replay import ReplayParams
from sim.experiments.exp1.sensitivity import state_holdout, summarise_holdout, variant_fits
from sim.io import log_to_file
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """Fit the variants on all flights; held-out state replays per variant and climate."""
    log_to_file(smk.log[0])
    cfg = smk.params.exp1
    fit_cfg = cfg["fit"]
    spec = load_platform(cfg["platform"])
    summary = load_summary(smk.input.summary)
    folds = pd.read_csv(smk.input.folds)
    flights = folds["flight"].astype(int).tolist()
    samples = read_samples(smk.input.samples, flights)
    params = ReplayParams.from_config(cfg["replay"], smk.params.phases)
    states = training_states(build_replays(samples, summary, flights, params), fit_cfg)
    ground = fit_ground_powers(summary[summary["flight"].isin(flights)])
    variants = list(fit_cfg["variants"])
    fits, covariance = variant_fits(spec, states, fit_cfg, variants, ground)
    write_csv_atomic(fits, smk.output.variants)
    write_csv_atomic(covariance, smk.output.covariance)
    rows = []
    for v in variants:
        per = state_holdout(spec, states, folds, fit_cfg, v)
        rows += summarise_holdout(per, analysis="physics", value=v, climate=params.climate.model)
        logging.info("variant %s: state-replay MAPE %.2f %%", v, per["error_pct"].abs().mean())
    const = replace(params, climate=Climate(model="constant", constant_c=params.climate.constant_c))
    if const.climate != params.climate:
        st_c = training_states(build_replays(samples, summary, flights, const), fit_cfg)
        per = state_holdout(spec, st_c, folds, fit_cfg, str(fit_cfg["physics"]))
        label = f"constant {const.climate.constant_c:g} C"
        rows += summarise_holdout(per, analysis="climate", value=label, climate="constant")
    write_csv_atomic(pd.DataFrame(rows), smk.output.sensitivity)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp1")
