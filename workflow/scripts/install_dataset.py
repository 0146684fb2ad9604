"""Snakemake script of rule ``install_dataset``: the verified download becomes ``data/raw``.

The download rule writes into a version folder of its own (``data/raw/versions/<key>``), so a
failed download never removes the files installed here; this rule runs only after it succeeds.
"""

import logging
import sys
from pathlib import Path

from sim.data.download import install_dataset
from sim.io import log_to_file


def main(smk) -> None:
    """Verify the version's files against its manifest and link them into the raw folder."""
    log_to_file(smk.log[0])
    version = Path(smk.input.manifest).parent
    raw = Path(smk.output.manifest).parent
    manifest = install_dataset(version, raw)
    logging.getLogger("install_dataset").info(
        "installed %s from %s (%s)", sorted(manifest["files"]), version, manifest["source"]
    )


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 data")
