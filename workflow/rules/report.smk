# The report: HTML (screen, SVG figures) and PDF (A4, PNG figures) from the declared result files.
# Inputs are the union of every report section's declared inputs (sim/reporting/sections/*.py):
# adding a section module adds its files here. Benchmark convention for every rule:
#   benchmark: f"{LOGS}/benchmarks/<rule>.tsv"   (or f"{LOGS}/benchmarks/<rule>/{wildcards}.tsv")
# the Provenance section lists the wall time of every benchmark file it finds there.
from pathlib import Path

from sim.reporting.registry import report_inputs
from sim.reporting.render import quoted_paths

# Templates and the report code are inputs too, so that editing a section re-renders the report
# (Snakemake's code trigger only sees the script file itself).
REPORT_SOURCES = sorted(
    str(p)
    for pattern in ("report/**/*", "sim/reporting/**/*.py")
    for p in Path().glob(pattern)
    if p.is_file() and "__pycache__" not in p.parts
)


rule verdicts:
    input:
        quoted=[
            f"{RESULTS}/exp1/quoted.csv",
            f"{RESULTS}/exp2/quoted.csv",
            f"{RESULTS}/exp3/quoted.csv",
        ],
        table4=f"{RESULTS}/exp2/table4.csv",
        table3=f"{RESULTS}/exp3/table3.csv",
        densities=f"{RESULTS}/exp3/densities.csv",
        quotes="report/paper_quotes.yaml",
        code="sim/experiments/verdicts.py",
    output:
        claims=f"{RESULTS}/discussion/claims.csv",
        quoted=f"{RESULTS}/discussion/quoted.csv",
    log:
        f"{LOGS}/verdicts.log",
    benchmark:
        f"{LOGS}/benchmarks/verdicts.tsv"
    conda:
        ENV
    script:
        "../scripts/verdicts.py"


rule report:
    input:
        **report_inputs(config),
        quoted=list(quoted_paths(config).values()),
        sources=REPORT_SOURCES,
    output:
        html=f"{RESULTS}/report/report.html",
        pdf=f"{RESULTS}/report/report.pdf",
        supplement_html=f"{RESULTS}/report/supplement.html",
        supplement_pdf=f"{RESULTS}/report/supplement.pdf",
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
