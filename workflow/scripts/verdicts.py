"""Snakemake script of rule ``verdicts``: the paper's claims against our results, each with the
evidence it rests on (results/discussion/claims.csv, quoted.csv; sim.experiments.verdicts)."""

import sys

import pandas as pd

from sim.experiments.verdicts import claims_table, verdict_quotes
from sim.io import log_to_file, write_csv_atomic
from sim.quoting import read_quoted
from sim.yamlio import read_yaml


def main(smk) -> None:
    """Decide every claim and write the table and its quoted counts."""
    log_to_file(smk.log[0])
    quoted = pd.concat([read_quoted(p) for p in smk.input.quoted], ignore_index=True)
    values = dict(zip(quoted["key"], quoted["value"], strict=True))
    quotes = read_yaml(smk.input.quotes, "paper quotes")
    claims = claims_table(
        values,
        pd.read_csv(smk.input.table4),
        pd.read_csv(smk.input.table3),
        pd.read_csv(smk.input.densities),
        quotes,
    )
    write_csv_atomic(claims, smk.output.claims)
    verdict_quotes(claims, quotes).write(smk.output.quoted)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 report")
