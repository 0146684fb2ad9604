# Experiment 1: held-out validation of the simulator on the DJI Matrice 100 route flights
# (Choi 2026 Table 2, Figure 1). Folds -> calibration per fold (training folds only) ->
# closed-loop replays of each fold's held-out flights in a few batches -> tables -> figures.
# Intermediate files (folds, per-fold fits, replay batches) are in RESOURCES/exp1.
# Target:  snakemake --cores 2 exp1   (library: sim/experiments/exp1, method: its README.md)
from pathlib import Path

EXP1 = f"{RESULTS}/exp1"
EXP1_RES = f"{RESOURCES}/exp1"
EXP1_FOLDS = list(range(int(config["exp1"]["folds"]["k"])))
EXP1_BATCHES = list(range(int(config["exp1"]["batches_per_fold"])))
EXP1_MODES = list(config["exp1"]["modes"])
# The library is an input too, so that editing it reruns the experiment (Snakemake's code
# trigger only sees the script file itself).
EXP1_CODE = sorted(str(p) for p in Path("sim/experiments/exp1").glob("*.py"))
PEERS_CODE = sorted(str(p) for p in Path("sim/models/peers").glob("*.py"))


rule exp1_folds:
    input:
        summary=rules.prepare_flights.output.summary,
    output:
        folds=f"{EXP1_RES}/folds.csv",
    params:
        exp1={k: config["exp1"][k] for k in ("flights", "folds")},
        exclude_flags=config["data"]["floor"]["exclude_flags"],
    log:
        f"{LOGS}/exp1/exp1_folds.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_folds.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_folds.py"


rule exp1_fit:
    input:
        summary=rules.prepare_flights.output.summary,
        samples=rules.prepare_flights.output.samples,
        folds=rules.exp1_folds.output.folds,
        code=EXP1_CODE,
    output:
        fit=f"{EXP1_RES}/fit_{{fold}}.csv",
        autopilot=f"{EXP1_RES}/autopilot_{{fold}}.json",
    params:
        exp1={k: config["exp1"][k] for k in ("platform", "replay", "fit")},
        phases=config["data"]["phases"],
    log:
        f"{LOGS}/exp1/exp1_fit_{{fold}}.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_fit/{{fold}}.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_fit.py"


rule exp1_simulate:
    wildcard_constraints:
        mode="replay|plan_calm|plan",
        fold=r"\d+",
        batch=r"\d+",
    input:
        summary=rules.prepare_flights.output.summary,
        samples=rules.prepare_flights.output.samples,
        folds=rules.exp1_folds.output.folds,
        fit=f"{EXP1_RES}/fit_{{fold}}.csv",
        autopilot=f"{EXP1_RES}/autopilot_{{fold}}.json",
        code=EXP1_CODE,
    output:
        sims=f"{EXP1_RES}/sim_{{mode}}_{{fold}}_{{batch}}.csv",
    params:
        exp1={k: config["exp1"][k] for k in ("platform", "replay", "seed", "batches_per_fold")},
        phases=config["data"]["phases"],
    log:
        f"{LOGS}/exp1/exp1_simulate_{{mode}}_{{fold}}_{{batch}}.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_simulate/{{mode}}_{{fold}}_{{batch}}.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_simulate.py"


rule exp1_aggregate:
    input:
        summary=rules.prepare_flights.output.summary,
        folds=rules.exp1_folds.output.folds,
        floor=rules.empirical_floor.output.json,
        paper_values="workflow/resources/paper_values.yaml",
        code=EXP1_CODE,
        peers_code=PEERS_CODE,
        fits=expand(f"{EXP1_RES}/fit_{{fold}}.csv", fold=EXP1_FOLDS),
        sims=expand(
            f"{EXP1_RES}/sim_{{mode}}_{{fold}}_{{batch}}.csv",
            mode=EXP1_MODES,
            fold=EXP1_FOLDS,
            batch=EXP1_BATCHES,
        ),
    output:
        validation=f"{EXP1}/validation_by_flight.csv",
        validation_planning=f"{EXP1}/validation_planning.csv",
        table2=f"{EXP1}/table2.csv",
        table2_planning=f"{EXP1}/table2_planning.csv",
        baselines=f"{EXP1}/baselines.csv",
        cruise_shape=f"{EXP1}/cruise_shape.csv",
        fit_parameters=f"{EXP1}/fit_parameters.csv",
        peer_models=f"{EXP1}/peer_models.csv",
        peer_parameters=f"{EXP1}/peer_parameters.csv",
    params:
        exp1={k: v for k, v in config["exp1"].items() if k in ("platform", "peers", "modes", "stats")},
    log:
        f"{LOGS}/exp1/exp1_aggregate.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_aggregate.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_aggregate.py"


rule exp1_sensitivity:
    input:
        summary=rules.prepare_flights.output.summary,
        samples=rules.prepare_flights.output.samples,
        folds=rules.exp1_folds.output.folds,
        code=EXP1_CODE,
    output:
        variants=f"{EXP1}/physics_variants.csv",
        covariance=f"{EXP1}/fit_covariance.csv",
        sensitivity=f"{EXP1}/sensitivity.csv",
    params:
        exp1={k: config["exp1"][k] for k in ("platform", "replay", "fit")},
        phases=config["data"]["phases"],
    log:
        f"{LOGS}/exp1/exp1_sensitivity.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_sensitivity.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_sensitivity.py"


rule exp1_paper_set:
    input:
        summary=rules.prepare_flights.output.summary,
        samples=rules.prepare_flights.output.samples,
        validation=rules.exp1_aggregate.output.validation,
        validation_planning=rules.exp1_aggregate.output.validation_planning,
        fit_parameters=rules.exp1_aggregate.output.fit_parameters,
        paper_values="workflow/resources/paper_values.yaml",
        code=EXP1_CODE,
    output:
        table2=f"{EXP1}/table2_paper_set.csv",
        flights=f"{EXP1}/paper_set_flights.csv",
        counts=f"{EXP1}/paper_set_counts.csv",
    params:
        exp1={k: config["exp1"][k] for k in ("platform", "replay", "fit", "stats")},
        phases=config["data"]["phases"],
    log:
        f"{LOGS}/exp1/exp1_paper_set.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_paper_set.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_paper_set.py"


rule exp1_manufacturer:
    input:
        fit_parameters=rules.exp1_aggregate.output.fit_parameters,
        code=EXP1_CODE,
    output:
        table=f"{EXP1}/manufacturer_check.csv",
    params:
        manufacturer=config["exp1"]["manufacturer"],
    log:
        f"{LOGS}/exp1/exp1_manufacturer.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_manufacturer.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_manufacturer.py"


rule exp1_figures:
    input:
        validation=rules.exp1_aggregate.output.validation,
        cruise_shape=rules.exp1_aggregate.output.cruise_shape,
    output:
        fig1_png=f"{EXP1}/figures/figure1.png",
        fig1_svg=f"{EXP1}/figures/figure1.svg",
        parity_png=f"{EXP1}/figures/parity.png",
        parity_svg=f"{EXP1}/figures/parity.svg",
        residuals_png=f"{EXP1}/figures/residuals_vs_wind.png",
        residuals_svg=f"{EXP1}/figures/residuals_vs_wind.svg",
        shape_png=f"{EXP1}/figures/power_shape.png",
        shape_svg=f"{EXP1}/figures/power_shape.svg",
    params:
        dpi=config["figures"]["dpi"],
        tost_margin_pct=config["exp1"]["stats"]["tost_margin_pct"],
    log:
        f"{LOGS}/exp1/exp1_figures.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_figures.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_figures.py"


rule exp1_envelope:
    input:
        summary=rules.prepare_flights.output.summary,
        samples=rules.prepare_flights.output.samples,
        folds=rules.exp1_folds.output.folds,
        fit_parameters=rules.exp1_aggregate.output.fit_parameters,
        code=EXP1_CODE,
    output:
        envelope=f"{EXP1}/envelope.csv",
    params:
        exp1={k: config["exp1"][k] for k in ("platform", "replay", "fit", "envelope")},
        phases=config["data"]["phases"],
    log:
        f"{LOGS}/exp1/exp1_envelope.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_envelope.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_envelope.py"


rule exp1_calibrated_platform:
    input:
        fit_parameters=rules.exp1_aggregate.output.fit_parameters,
        envelope=rules.exp1_envelope.output.envelope,
    output:
        platform=f"{EXP1}/{config['exp1']['planner_platform']}_calibrated.yaml",
    params:
        exp1={k: config["exp1"][k] for k in ("platform", "planner_platform")},
    log:
        f"{LOGS}/exp1/exp1_calibrated_platform.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_calibrated_platform.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_calibrated_platform.py"


rule exp1_quoted:
    input:
        table2=rules.exp1_aggregate.output.table2,
        table2_planning=rules.exp1_aggregate.output.table2_planning,
        baselines=rules.exp1_aggregate.output.baselines,
        peer_models=rules.exp1_aggregate.output.peer_models,
        fit_parameters=rules.exp1_aggregate.output.fit_parameters,
        physics_variants=rules.exp1_sensitivity.output.variants,
        cruise_shape=rules.exp1_aggregate.output.cruise_shape,
        manufacturer_check=rules.exp1_manufacturer.output.table,
        table2_paper_set=rules.exp1_paper_set.output.table2,
        validation_by_flight=rules.exp1_aggregate.output.validation,
        validation_planning=rules.exp1_aggregate.output.validation_planning,
        envelope=rules.exp1_envelope.output.envelope,
        code=EXP1_CODE,
        peers_code=PEERS_CODE,
    output:
        quoted=f"{EXP1}/quoted.csv",
        peer_sources=f"{EXP1}/peer_sources.csv",
    params:
        exp1={"fit": {"physics": config["exp1"]["fit"]["physics"]}, "platform": config["exp1"]["platform"]},
        targets=config["report"]["targets"],
    log:
        f"{LOGS}/exp1/exp1_quoted.log",
    benchmark:
        f"{LOGS}/benchmarks/exp1_quoted.tsv"
    conda:
        ENV
    script:
        "../scripts/exp1_quoted.py"


rule exp1:
    input:
        rules.exp1_aggregate.output,
        rules.exp1_sensitivity.output,
        rules.exp1_manufacturer.output,
        rules.exp1_paper_set.output,
        rules.exp1_figures.output,
        rules.exp1_calibrated_platform.output,
        rules.exp1_envelope.output,
        rules.exp1_quoted.output,
