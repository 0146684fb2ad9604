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
