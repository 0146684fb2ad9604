# Shared helpers for all rule files: paths from config, the conda environment, log locations.
# Data flow: RAW (downloaded) -> PROCESSED (prepared data) -> RESOURCES (intermediate files of
# the experiments: folds, fits, mission batches, Monte Carlo draws) -> RESULTS (tables, figures,
# report). Each rule `foo` runs workflow/scripts/foo.py; figures of rule `<x>_figures` are in
# RESULTS/<x>/figures/.
RAW = config["paths"]["raw"]
PROCESSED = config["paths"]["processed"]
RESOURCES = config["paths"]["resources"]
RESULTS = config["paths"]["results"]
LOGS = config["paths"]["logs"]
ENV = "../../envs/pipeline.yaml"

# Checks JSON schema cannot express (platform names, payload capability, speed limits), before
# any job: one error naming the configuration key (sim/config_checks.py).
from sim.config_checks import check_config

check_config(config)

# Resume after an interrupt: a killed run's locks are removed when no other Snakemake process
# works here (sim/workflow_state.py); incomplete jobs are rerun (profiles/default).
import sys

from sim.workflow_state import clear_stale_locks

if clear_stale_locks():
    print(
        "uav-energy: removed the stale locks of an interrupted run (no other Snakemake "
        "process works in this directory)",
        file=sys.stderr,
    )

# Realistic parameter sets (rule transfer_platforms, workflow/rules/transfer.smk): one platform
# file per platform of Experiments 2-3 and physics variant of Experiment 1; the closed-loop
# batches of the realistic set use the primary variant (exp1.fit.physics).
from sim.experiments.exp23.transfer import model_form_members, realistic_paths

PLATFORM_RES = f"{RESOURCES}/platforms"
REALISTIC = {"dir": PLATFORM_RES, "variant": config["exp1"]["fit"]["physics"]}
EXP23_PLATFORMS = sorted(
    {c["platform"] for c in config["exp2"]["cases"]} | {c["platform"] for c in config["exp3"]["cases"]}
)
REALISTIC_FILES = realistic_paths(PLATFORM_RES, EXP23_PLATFORMS, [REALISTIC["variant"]])
# the model-form members: every physics variant, and the primary one with the other drag anchor
FORM_MEMBERS = model_form_members(config["exp1"]["fit"]["variants"], REALISTIC["variant"])
REALISTIC_VARIANT_FILES = realistic_paths(PLATFORM_RES, EXP23_PLATFORMS, FORM_MEMBERS)
