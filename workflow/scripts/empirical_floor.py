"""Snakemake script of rule ``empirical_floor``: leave-one-out MAPE of repeated missions."""

import logging
import sys

from sim.data.floor import empirical_floor
from sim.data.prepare import load_summary
from sim.io import log_to_file, write_json_atomic
from sim.tables import write_table


def main(smk) -> None:
    """Write empirical_floor.json (primary + secondary grouping) and the per-flight table."""
    log_to_file(smk.log[0])
    log = logging.getLogger("empirical_floor")
    cfg = smk.params.floor
    summary = load_summary(smk.input.summary)
    excl = list(cfg["exclude_flags"])
    primary, loo = empirical_floor(summary, cfg["group_by"], excl)
    secondary, _ = empirical_floor(summary, cfg["secondary_group_by"], excl)
    no_route = [k for k in cfg["group_by"] if k != "route"]
    across_routes, _ = empirical_floor(summary, no_route, excl)
    all_flights, _ = empirical_floor(summary, cfg["group_by"], [])
    result = {
        "definition": (
            "MAPE (Choi 2026 Eq. 2) of predicting each route flight's Eq. (1) energy by the mean "
            "energy of the other route flights of its group; singleton groups are excluded."
        ),
        "primary": primary,
        "secondary": secondary,
        "variants": {"without_route_key": across_routes, "including_flagged_flights": all_flights},
    }
    write_json_atomic(smk.output.json, result)
    write_table(loo, smk.output.flights, "empirical_floor_flights")
    log.info(
        "primary floor %s: MAPE %.2f %% (n=%d used, %d singleton, %d flagged)",
        cfg["group_by"],
        primary["mape_pct"],
        primary["n_used"],
        primary["n_singleton_excluded"],
        primary["n_flag_excluded"],
    )


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 data")
