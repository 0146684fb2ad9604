# Experiment 2: energy-optimal cruise speed (Choi 2026 Table 4, Figure 2), closed loop + paper.
# Missions are grouped into batches (wildcard `batch`, files in RESOURCES/exp2/batches); the
# platform-parameter Monte Carlo and the extended-range search are rules of their own, so that
# changing either reruns it, the aggregation, the figures and the report, never the missions.
# Seeds come from each mission's key (sim.experiments.exp23.points): any subset of batches
# reruns to identical numbers.
#   snakemake --cores 2 exp2
from sim.experiments.exp23.points import batch_config, batch_ids

EXP2 = f"{RESULTS}/exp2"
EXP2_RES = f"{RESOURCES}/exp2"
EXP2_BATCHES = batch_ids("exp2", config["exp2"])
EXP2_BATCH_FILES = expand(f"{EXP2_RES}/batches/{{batch}}.csv", batch=EXP2_BATCHES)
EXP2_SETS = list(config["exp2"]["parameter_sets"])
EXP2_BEYOND_FILES = expand(f"{EXP2_RES}/beyond_{{parameter_set}}.csv", parameter_set=EXP2_SETS)
# what the closed-loop jobs depend on (not the Monte Carlo, the extended search or the figures)
EXP2_MISSION_CFG = batch_config(config["exp2"])
PAPER_VALUES = "workflow/resources/paper_values.yaml"


rule exp2_batch:
    input:
        platforms=lambda w: REALISTIC_FILES if w.batch.startswith("realistic_") else [],
    output:
        csv=f"{EXP2_RES}/batches/{{batch}}.csv",
    wildcard_constraints:
        batch=r"(paper|realistic)_b\d{3}",
    params:
        cfg=EXP2_MISSION_CFG,
        realistic=REALISTIC,
        exact=config.get("exact", False),
    log:
        f"{LOGS}/exp2/exp2_batch_{{batch}}.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_batch/{{batch}}.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_batch.py"


rule exp2_beyond:
    input:
        platforms=lambda w: REALISTIC_FILES if w.parameter_set == "realistic" else [],
    output:
        csv=f"{EXP2_RES}/beyond_{{parameter_set}}.csv",
    wildcard_constraints:
        parameter_set="paper|realistic",
    params:
        cfg={**EXP2_MISSION_CFG, "speeds_beyond": config["exp2"]["speeds_beyond"]},
        realistic=REALISTIC,
        exact=config.get("exact", False),
    log:
        f"{LOGS}/exp2/exp2_beyond_{{parameter_set}}.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_beyond/{{parameter_set}}.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_beyond.py"


rule exp2_parameter_mc:
    input:
        batches=EXP2_BATCH_FILES,
    output:
        draws=f"{EXP2_RES}/parameter_mc.csv",
    params:
        cfg={k: config["exp2"][k] for k in ("cases", "speeds", "mission", "environment", "parameter_mc", "parameter_sets")},
    log:
        f"{LOGS}/exp2/exp2_parameter_mc.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_parameter_mc.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_parameter_mc.py"


rule exp2_calibration_band:
    input:
        covariance=rules.exp1_sensitivity.output.covariance,
        variants=rules.exp1_sensitivity.output.variants,
        fit_parameters=rules.exp1_aggregate.output.fit_parameters,
        batches=EXP2_BATCH_FILES,
        beyond=EXP2_BEYOND_FILES,
        platforms=REALISTIC_FILES if "realistic" in EXP2_SETS else [],
    output:
        draws=f"{EXP2_RES}/calibration_draws.csv",
        optima=f"{EXP2_RES}/calibration_optima.csv",
        flown=f"{EXP2_RES}/calibration_flown.csv",
        parameters=f"{EXP2}/calibration_parameters.csv",
        band=f"{EXP2}/calibration_band.csv",
    params:
        cfg={k: config["exp2"][k] for k in ("cases", "speeds", "mission", "environment", "extended", "calibration_band", "transfer", "parameter_sets")},
        reference=config["exp1"]["platform"],
        realistic=REALISTIC,
    log:
        f"{LOGS}/exp2/exp2_calibration_band.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_calibration_band.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_calibration_band.py"


rule exp2_extended:
    input:
        batches=EXP2_BATCH_FILES,
        platforms=REALISTIC_VARIANT_FILES if "realistic" in EXP2_SETS else [],
    output:
        extended=f"{EXP2_RES}/extended.csv",
        model_form=f"{EXP2_RES}/model_form.csv",
    params:
        cfg={k: config["exp2"][k] for k in ("cases", "speeds", "mission", "environment", "extended", "parameter_sets")},
        realistic=REALISTIC,
        variants=FORM_MEMBERS,
    log:
        f"{LOGS}/exp2/exp2_extended.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_extended.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_extended.py"


rule exp2_aggregate:
    input:
        batches=EXP2_BATCH_FILES,
        draws=rules.exp2_parameter_mc.output.draws,
        extended=rules.exp2_extended.output.extended,
        model_form=rules.exp2_extended.output.model_form,
        beyond=EXP2_BEYOND_FILES,
        platforms=REALISTIC_FILES if "realistic" in EXP2_SETS else [],
        paper_values=PAPER_VALUES,
        envelope=rules.exp1_envelope.output.envelope,
        cal_draws=rules.exp2_calibration_band.output.draws,
        cal_optima=rules.exp2_calibration_band.output.optima,
        cal_flown=rules.exp2_calibration_band.output.flown,
    output:
        points=f"{EXP2}/sim_points.csv",
        speed_curves=f"{EXP2}/speed_curves.csv",
        table4=f"{EXP2}/table4.csv",
        quasi_steady_check=f"{EXP2}/quasi_steady_check.csv",
        vehicles=f"{EXP2}/vehicles.csv",
    params:
        cfg={k: v for k, v in config["exp2"].items() if k not in ("parameter_mc", "calibration_band", "extended", "figures")},
        realistic=REALISTIC,
    log:
        f"{LOGS}/exp2/exp2_aggregate.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_aggregate.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_aggregate.py"


rule exp2_figures:
    input:
        speed_curves=rules.exp2_aggregate.output.speed_curves,
        table4=rules.exp2_aggregate.output.table4,
        envelope=rules.exp1_envelope.output.envelope,
    output:
        png=f"{EXP2}/figures/figure2.png",
        svg=f"{EXP2}/figures/figure2.svg",
    params:
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/exp2/exp2_figures.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_figures.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_figures.py"


rule exp2_quoted:
    input:
        table4=rules.exp2_aggregate.output.table4,
        vehicles=rules.exp2_aggregate.output.vehicles,
        quotes="report/paper_quotes.yaml",
        # the external held-out check (rule exp2_external, workflow/rules/external.smk)
        external=f"{EXP2}/external_summary.csv",
    output:
        quoted=f"{EXP2}/quoted.csv",
    params:
        cfg={k: config["exp2"][k] for k in ("mission", "speeds", "transfer", "speeds_beyond")},
    log:
        f"{LOGS}/exp2/exp2_quoted.log",
    benchmark:
        f"{LOGS}/benchmarks/exp2_quoted.tsv"
    conda:
        ENV
    script:
        "../scripts/exp2_quoted.py"


rule exp2:
    input:
        rules.exp2_aggregate.output,
        rules.exp2_figures.output,
        rules.exp2_quoted.output,
