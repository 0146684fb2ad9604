"""Snakemake script of rule ``prepare_flights``: tidy samples (parquet) and per-flight summary."""

import contextlib
import logging
import sys
from collections import Counter

from sim.data.prepare import PrepParams, prepare_dataset, write_outputs
from sim.io import log_to_file


def main(smk) -> None:
    """Parse all flights of flights.zip and write flights.parquet and flight_summary.csv."""
    log_to_file(smk.log[0])
    log = logging.getLogger("prepare_flights")
    params = PrepParams.from_config(smk.params.data)
    with open(smk.log[0], "a", encoding="utf-8") as fh, contextlib.redirect_stderr(fh):
        samples, summary = prepare_dataset(smk.input.parameters, smk.input.flights, params)
    write_outputs(samples, summary, smk.output.samples, smk.output.summary)
    log.info(
        "%d flights, %d samples; kinds %s",
        len(summary),
        len(samples),
        {str(k): int(v) for k, v in summary["kind"].value_counts().items()},
    )
    flags = Counter(f for q in summary["qc_flags"] for f in q.split(";") if f)
    log.info("QC flags (flights per flag): %s", dict(sorted(flags.items())))


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 data")
