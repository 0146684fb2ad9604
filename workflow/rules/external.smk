# Evidence beyond the calibration envelope (issue 20 sec. 3): the Iris parameter sets against
# published power-vs-speed measurements of a 3DR IRIS up to 15 m/s and a current sweep to
# 16 m/s (workflow/resources/external/, with provenance and licences). Nothing is fitted to
# the data: a held-out check of the shape, speed type and wind unknown
# (library: sim/experiments/exp23/external.py).
#   snakemake --cores 2 exp2_external
EXTERNAL = "workflow/resources/external"


rule exp2_external:
    input:
        points=f"{EXTERNAL}/power_vs_speed.csv",
        sources=f"{EXTERNAL}/sources.yaml",
        platforms=realistic_paths(PLATFORM_RES, [config["external"]["platform"]], FORM_MEMBERS)
        if "realistic" in EXP2_SETS
        else [],
        envelope=rules.exp1_envelope.output.envelope,
        quasi_steady_check=rules.exp2_aggregate.output.quasi_steady_check,
    output:
        check=f"{EXP2}/external_check.csv",
        summary=f"{EXP2}/external_summary.csv",
        terms=f"{EXP2}/external_terms.csv",
        curves=f"{EXP2}/external_curves.csv",
        png=f"{EXP2}/figures/external_check.png",
        svg=f"{EXP2}/figures/external_check.svg",
    params:
        cfg=config["external"],
        dpi=config["figures"]["dpi"],
        sets=EXP2_SETS,
        realistic=REALISTIC,
        variants=FORM_MEMBERS,
    log:
        f"{LOGS}/exp2/exp2_external.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_external.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_external.py"
