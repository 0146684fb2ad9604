"""Snakemake script of rule ``transfer_platforms``: the realistic parameter sets.

For every platform of Experiments 2-3 and every physics variant fitted in Experiment 1
(physics_variants.csv), write RESOURCES/platforms/<platform>_realistic_<variant>.yaml
(sim.experiments.exp23.transfer).
"""

import logging
import sys
from pathlib import Path

import pandas as pd
import yaml

from sim.experiments.exp1.io import calibration_from_row
from sim.experiments.exp23.transfer import (
    ALT_DRAG,
    DragAnchor,
    realistic_document,
    transfer_source,
)
from sim.io import atomic_path, log_to_file
from sim.vehicle.spec import load_platform


def main(smk) -> None:
    """One platform file per (platform, variant)."""
    log_to_file(smk.log[0])
    variants = pd.read_csv(smk.input.variants).set_index("variant", drop=False)
    reference = load_platform(smk.params.reference)
    n = float(smk.params.transfer["reynolds_exponent"])
    primary = DragAnchor.from_config(smk.params.transfer["drag_area"])
    for out in smk.output:
        path = Path(out)
        platform, variant = path.stem.split("_realistic_")
        # <variant>_altdrag: the model-form member with the other drag-area anchor
        alt = variant.endswith(ALT_DRAG)
        row = variants.loc[variant.removesuffix(ALT_DRAG)]
        cal = calibration_from_row(row)
        doc = realistic_document(
            load_platform(platform), reference, cal, n, primary.other() if alt else primary,
            transfer_source(row, smk.input.variants), path.stem,
        )  # fmt: skip
        with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as fh:
            yaml.safe_dump(doc, fh, sort_keys=False, width=100)
        load_platform(path)  # validates the written file (schema, rated energy, extends chain)
        logging.info(
            "%s: %s", path, {k: v for k, v in doc.items() if k in ("rotor", "drag_coefficient")}
        )


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 exp2")
