"""Snakemake script of rule ``exp2_batch``: fly one batch of closed-loop missions."""

import sys

from sim.experiments.exp23.run import run_batch_job
from sim.io import log_to_file


def main(smk) -> None:
    """Run batch ``smk.wildcards.batch`` and write its CSV (the summary goes to the log)."""
    log_to_file(smk.log[0])
    run_batch_job(
        "exp2", smk.wildcards.batch, smk.params.cfg, smk.output.csv,
        realistic=smk.params.realistic, exact=smk.params.exact,
    )  # fmt: skip


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
