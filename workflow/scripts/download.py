"""Snakemake script of rule ``download``: fetch the dataset (figshare or offline mirror)."""

import logging
import sys
from pathlib import Path

from sim.data.download import fetch_dataset
from sim.io import log_to_file


def main(smk) -> None:
    """Install parameters.csv, flights.zip and MANIFEST.json into the rule's output folder."""
    log_to_file(smk.log[0])
    log = logging.getLogger("download")
    raw_dir = Path(smk.output.manifest).parent
    for name in ("parameters", "flights"):
        if Path(getattr(smk.output, name)).parent != raw_dir:
            raise RuntimeError("rule download: all outputs must be in one folder")
    try:
        manifest = fetch_dataset(
            raw_dir, dict(smk.params.dataset), base_dir=Path.cwd(), log=log.info
        )
    except Exception:
        log.exception("download failed")
        raise
    for name, rec in manifest["files"].items():
        log.info("%s: %d bytes sha256 %s (%s)", name, rec["size"], rec["sha256"], rec["url"])


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 data")
