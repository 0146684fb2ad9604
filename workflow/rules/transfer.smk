# The realistic parameter sets of Experiments 2-3: Experiment 1's M100 calibration (every physics
# variant, fitted on all eligible flights) transferred to each platform (library:
# sim/experiments/exp23/transfer.py). Changing Experiment 1 reruns the realistic missions only.


rule transfer_platforms:
    input:
        variants=rules.exp1_sensitivity.output.variants,
    output:
        REALISTIC_VARIANT_FILES,
    params:
        reference=config["exp1"]["platform"],
        transfer=config["exp2"]["transfer"],
    log:
        f"{LOGS}/exp2/transfer_platforms.log",
    benchmark:
        f"{LOGS}/benchmarks/transfer_platforms.tsv"
    conda:
        ENV
    script:
        "../scripts/transfer_platforms.py"
