"""Snakemake script of rule ``data_quoted``: the data layer's numbers the report quotes
(results/data/quoted.csv) and its summary tables (flight kinds, QC flags, energy groups;
sim.data.quoted)."""

import json
import sys

from sim.data.prepare import load_summary
from sim.data.quoted import data_quotes, energy_groups, flight_kinds, qc_counts
from sim.io import log_to_file, write_csv_atomic


def main(smk) -> None:
    """Write the data layer's quoted numbers."""
    log_to_file(smk.log[0])
    with open(smk.input.floor, encoding="utf-8") as fh:
        floor = json.load(fh)
    with open(smk.input.wind, encoding="utf-8") as fh:
        wind = json.load(fh)
    summary = load_summary(smk.input.summary)
    qs = data_quotes(summary, floor, smk.params.exclude_flags, wind)
    qs.write(smk.output.quoted)
    write_csv_atomic(flight_kinds(summary), smk.output.kinds)
    write_csv_atomic(qc_counts(summary), smk.output.qc)
    write_csv_atomic(energy_groups(summary), smk.output.groups)


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 data")
