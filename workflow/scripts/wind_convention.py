"""Snakemake script of rule ``wind_convention``: evidence for the anemometer angle convention.

It writes the evidence (JSON + figure) and then fails if the configured convention
(``data.anemometer``, the single source) is not the one the route flights support.
"""

import logging
import sys
from pathlib import Path

import numpy as np

from sim.data import figures
from sim.data.prepare import load_summary
from sim.data.wind import (
    AnemometerConvention,
    candidate_conventions,
    evaluate_conventions,
    scan_offset,
)
from sim.io import log_to_file, write_json_atomic
from sim.tables import read_table

#: Offsets scanned for the best (frame, sense) family (deg), step 1 deg.
SCAN_OFFSETS_DEG = np.arange(-45.0, 46.0, 1.0)


def main(smk) -> None:
    """Score the 16 discrete conventions and scan the offset of the best one on route flights."""
    log_to_file(smk.log[0])
    log = logging.getLogger("wind_convention")
    chosen = AnemometerConvention.from_mapping(smk.params.data["anemometer"])
    summary = load_summary(smk.input.summary)
    route_ids = summary.loc[summary["kind"] == "route", "flight"]
    cols = [
        "flight",
        "leg",
        "qx",
        "qy",
        "qz",
        "qw",
        "vel_east_ms",
        "vel_north_ms",
        "anemometer_speed_ms",
        "anemometer_angle_deg",
    ]
    samples = read_table(smk.input.samples, "flights", columns=cols)
    samples = samples[samples["flight"].isin(route_ids) & (samples["leg"] >= 0)]
    discrete = evaluate_conventions(samples, candidate_conventions())
    table = discrete.groupby("convention")["leg_spread_ms"].agg(["median", "mean", "count"])
    table = table.sort_values("median")
    best = discrete[discrete["convention"] == table.index[0]].iloc[0]
    scan = scan_offset(samples, str(best["frame"]), str(best["sense"]), SCAN_OFFSETS_DEG)
    best_offset = float(scan.loc[scan["median_spread_ms"].idxmin(), "offset_deg"])
    at = lambda o: float(scan.loc[np.isclose(scan["offset_deg"], o), "median_spread_ms"].iloc[0])  # noqa: E731
    result = {
        "criterion": "median over route flights of the RMS spread of per-leg mean ambient wind",
        "n_flights": int(discrete["flight"].nunique()),
        "discrete": {
            c: {
                "median_spread_ms": float(r["median"]),
                "mean_spread_ms": float(r["mean"]),
                "n": int(r["count"]),
            }
            for c, r in table.iterrows()
        },
        "best_discrete": str(table.index[0]),
        "runner_up_discrete": str(table.index[1]),
        "offset_scan": {
            "frame": str(best["frame"]),
            "sense": str(best["sense"]),
            "best_offset_deg": best_offset,
            "median_spread_at_best_ms": at(best_offset),
            "median_spread_at_0_ms": at(0.0),
        },
        "configured": {
            "convention": chosen.label(),
            "median_spread_ms": at(chosen.offset_deg)
            if chosen.frame == best["frame"] and chosen.sense == best["sense"]
            else None,
        },
    }
    # The configured convention (config data.anemometer) is the single source, used upstream
    # by prepare_flights; this rule checks it against the data instead of being copied from.
    tol = float(smk.params.data["anemometer"]["offset_check_deg"])
    if chosen.frame != best["frame"] or chosen.sense != best["sense"]:
        problem = f"configured convention {chosen.label()} differs from the best {table.index[0]}"
    elif abs(chosen.offset_deg - best_offset) > tol:
        problem = (
            f"configured offset {chosen.offset_deg:.0f} deg differs from the best "
            f"{best_offset:.0f} deg by more than data.anemometer.offset_check_deg = {tol:g}"
        )
    else:
        problem = ""
    write_json_atomic(smk.output.json, result)
    figures.wind_convention_figure(
        discrete,
        scan,
        chosen.offset_deg,
        Path(smk.output.png).with_suffix(""),
        int(smk.params.dpi),
    )
    log.info("best discrete %s; best offset %.0f deg", table.index[0], best_offset)
    if problem:
        log.error(problem)
        raise RuntimeError(f"rule wind_convention: {problem} (fix config data.anemometer)")


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 data")
