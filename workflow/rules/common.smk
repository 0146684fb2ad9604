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
PLATFORM_RES = f"{RESOURCES}/platforms"
REALISTIC = {"dir": PLATFORM_RES, "variant": config["exp1"]["fit"]["physics"]}
EXP23_PLATFORMS = sorted(
    {c["platform"] for c in config["exp2"]["cases"]} | {c["platform"] for c in config["exp3"]["cases"]}
)


def realistic_files(variants=None):
    """The transferred platform files of the given physics variants (default: the primary)."""
    vs = [REALISTIC["variant"]] if variants is None else list(variants)
    return [f"{PLATFORM_RES}/{p}_realistic_{v}.yaml" for p in EXP23_PLATFORMS for v in vs]


def batch_platform_files(wildcards):
    """Inputs of a batch job: the realistic platform files for a realistic batch, else none."""
    return realistic_files() if wildcards.batch.startswith("realistic_") else []
