# The report: HTML (screen, SVG figures) and PDF (A4, PNG figures) from the declared result files.
# Inputs are the union of every report section's declared inputs (sim/reporting/sections/*.py):
# adding a section module adds its files here. Benchmark convention for every rule:
#   benchmark: f"{LOGS}/benchmarks/<rule>.tsv"   (or f"{LOGS}/benchmarks/<rule>/{wildcards}.tsv")
# the Provenance section lists the wall time of every benchmark file it finds there.
from pathlib import Path

from sim.reporting.registry import report_inputs

# Templates and the report code are inputs too, so that editing a section re-renders the report
# (Snakemake's code trigger only sees the script file itself).
REPORT_SOURCES = sorted(
    str(p)
    for pattern in ("report/**/*", "sim/reporting/**/*.py")
    for p in Path().glob(pattern)
    if p.is_file() and "__pycache__" not in p.parts
)


rule report:
    input:
        **report_inputs(config),
        sources=REPORT_SOURCES,
    output:
        html=f"{RESULTS}/report/report.html",
        pdf=f"{RESULTS}/report/report.pdf",
        content=f"{RESULTS}/report/content.sha256",
    params:
        # The resolved configuration is printed in the report, so any change re-renders it.
        config=config,
    log:
        f"{LOGS}/report.log",
    benchmark:
        f"{LOGS}/benchmarks/report.tsv"
    conda:
        ENV
    script:
        "../scripts/report.py"
