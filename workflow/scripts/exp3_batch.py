"""Snakemake script of rule ``exp3_batch``: fly one batch of closed-loop missions."""

import sys

from sim.experiments.exp23.run import run_batch_job
from sim.io import log_to_file


def main(smk) -> None:
    """Run batch ``smk.wildcards.batch`` and write its CSV (the summary goes to the log)."""
    log_to_file(smk.log[0])
    run_batch_job(
        "exp3", smk.wildcards.batch, smk.params.cfg, smk.output.csv, smk.params.exp2_cfg,
        smk.params.realistic, smk.params.exact,
    )  # fmt: skip


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp3")
