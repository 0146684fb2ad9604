"""Snakemake script of rule ``report``: render results/report/report.html and report.pdf.

Every section reads only its declared inputs (the rule's inputs), each checked to be non-empty and
parseable; a missing or broken file raises ReportInputError naming it.
"""

import logging
import sys
from pathlib import Path

from sim.io import atomic_path, log_to_file
from sim.reporting.provenance import content_hashes
from sim.reporting.registry import report_inputs
from sim.reporting.render import quoted_paths, render_report


def main(smk) -> None:
    """Render the report for the Snakemake job ``smk``."""
    log_to_file(smk.log[0])
    log = logging.getLogger("report")
    config = smk.params.config
    declared = report_inputs(config)
    given = {k: v for k, v in smk.input.items() if k not in ("sources", "quoted")}
    if declared != given:
        diff = sorted(set(declared) ^ set(given))
        raise RuntimeError(f"rule report inputs differ from the section registry: {diff}")
    try:
        out = render_report(
            config,
            root=Path.cwd(),
            html_out=smk.output.html,
            pdf_out=smk.output.pdf,
            supplement_html_out=smk.output.supplement_html,
            supplement_pdf_out=smk.output.supplement_pdf,
        )
    except Exception:
        log.exception("report rendering failed")
        raise
    # the reproducible part: sha256sum listing of every table and figure shown (and the data)
    shown = {**declared, **quoted_paths(config)}
    content = content_hashes(shown, Path.cwd(), declared["s_provenance__manifest"])
    with atomic_path(smk.output.content) as tmp:
        tmp.write_text(content["listing"], encoding="utf-8")
    log.info("content digest %s (%d files)", content["digest"], len(content["files"]))
    log.info(
        "rendered sections %s: %d figures, %d tables -> %s, %s",
        out.sections,
        out.n_figures,
        out.n_tables,
        out.html,
        out.pdf,
    )


if __name__ == "__main__" and "snakemake" in globals():
    main(snakemake)  # noqa: F821 - injected by Snakemake
elif __name__ == "__main__":
    sys.exit("run this script through Snakemake: snakemake --cores 2 report")
