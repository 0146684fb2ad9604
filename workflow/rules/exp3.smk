# Experiment 3: environmental penalties (Choi 2026 Table 3, Figure 3) and the energy-optimal
# speed vs head/tail wind, closed loop + paper equations. Batching and seeds as in exp2.smk.
# Experiment 3 flies Experiment 2's mission with Experiment 2's pack scaling (config exp2), so
# its calm baselines are read from the exp2 batch files that hold them instead of being flown
# twice; `snakemake exp3` still runs on its own (it then runs those exp2 batches as well).
#   snakemake --cores 2 exp3
from sim.experiments.exp23.points import (
    batch_config,
    batch_ids,
    exp3_section,
    exp3_shared_batches,
)

EXP3 = f"{RESULTS}/exp3"
EXP3_RES = f"{RESOURCES}/exp3"
EXP3_CFG = exp3_section(config)
EXP3_BATCHES = batch_ids("exp3", EXP3_CFG, config["exp2"])
EXP3_FROM_EXP2 = sorted(exp3_shared_batches(EXP3_CFG, config["exp2"]))


rule exp3_batch:
    input:
        platforms=lambda w: REALISTIC_FILES if w.batch.startswith("realistic_") else [],
    output:
        csv=f"{EXP3_RES}/batches/{{batch}}.csv",
    wildcard_constraints:
        batch=r"(paper|realistic)_b\d{3}",
    params:
        cfg=batch_config(EXP3_CFG),
        exp2_cfg=batch_config(config["exp2"]),
        realistic=REALISTIC,
        exact=config.get("exact", False),
    log:
        f"{LOGS}/exp3/exp3_batch_{{batch}}.log",
    benchmark:
        f"{LOGS}/benchmarks/exp3_batch/{{batch}}.tsv"
    conda:
        ENV
    script:
        "../scripts/exp3_batch.py"


rule exp3_beyond:
    input:
        platforms=lambda w: REALISTIC_FILES if w.parameter_set == "realistic" else [],
    output:
        csv=f"{EXP3_RES}/beyond_{{parameter_set}}.csv",
    wildcard_constraints:
        parameter_set="paper|realistic",
    params:
        cfg={**batch_config(EXP3_CFG), "speeds_beyond": EXP3_CFG["speeds_beyond"]},
        exp2_cfg=batch_config(config["exp2"]),
        realistic=REALISTIC,
        exact=config.get("exact", False),
    log:
        f"{LOGS}/exp3/exp3_beyond_{{parameter_set}}.log",
    benchmark:
        f"{LOGS}/benchmarks/exp3_beyond/{{parameter_set}}.tsv"
    conda:
        ENV
    script:
        "../scripts/exp3_beyond.py"


rule exp3_calibration_band:
    input:
        draws=rules.exp2_calibration_band.output.draws,
        variants=rules.exp1_sensitivity.output.variants,
        batches=expand(f"{EXP3_RES}/batches/{{batch}}.csv", batch=EXP3_BATCHES),
        exp2_batches=expand(f"{EXP2_RES}/batches/{{batch}}.csv", batch=EXP3_FROM_EXP2),
        beyond=expand(f"{EXP3_RES}/beyond_{{parameter_set}}.csv", parameter_set=EXP3_CFG["parameter_sets"]),
        exp2_beyond=expand(f"{EXP2_RES}/beyond_{{parameter_set}}.csv", parameter_set=EXP3_CFG["parameter_sets"]),
    output:
        penalties=f"{EXP3_RES}/calibration_penalties.csv",
    params:
        cfg={k: v for k, v in EXP3_CFG.items() if k != "figures"},
        exp2_cfg=batch_config(config["exp2"]),
        transfer=config["exp2"]["transfer"],
        reference=config["exp1"]["platform"],
        variant=REALISTIC["variant"],
    log:
        f"{LOGS}/exp3/exp3_calibration_band.log",
    benchmark:
        f"{LOGS}/benchmarks/exp3_calibration_band.tsv"
    conda:
        ENV
    script:
        "../scripts/exp3_calibration_band.py"


rule exp3_aggregate:
    input:
        batches=expand(f"{EXP3_RES}/batches/{{batch}}.csv", batch=EXP3_BATCHES),
        exp2_batches=expand(f"{EXP2_RES}/batches/{{batch}}.csv", batch=EXP3_FROM_EXP2),
        beyond=expand(f"{EXP3_RES}/beyond_{{parameter_set}}.csv", parameter_set=EXP3_CFG["parameter_sets"]),
        exp2_beyond=expand(f"{EXP2_RES}/beyond_{{parameter_set}}.csv", parameter_set=EXP3_CFG["parameter_sets"]),
        paper_values=PAPER_VALUES,
        envelope=rules.exp1_envelope.output.envelope,
        platforms=REALISTIC_FILES,
        cal_draws=rules.exp2_calibration_band.output.draws,
        cal_penalties=rules.exp3_calibration_band.output.penalties,
    output:
        points=f"{EXP3}/sim_points.csv",
        scenario_curves=f"{EXP3}/scenario_curves.csv",
        table3=f"{EXP3}/table3.csv",
        wind_optimal_speed=f"{EXP3}/wind_optimal_speed.csv",
        densities=f"{EXP3}/densities.csv",
    params:
        cfg={k: v for k, v in EXP3_CFG.items() if k != "figures"},
        exp2_cfg=batch_config(config["exp2"]),
        realistic=REALISTIC,
    log:
        f"{LOGS}/exp3/exp3_aggregate.log",
    benchmark:
        f"{LOGS}/benchmarks/exp3_aggregate.tsv"
    conda:
        ENV
    script:
        "../scripts/exp3_aggregate.py"


rule exp3_figures:
    input:
        scenario_curves=rules.exp3_aggregate.output.scenario_curves,
        table3=rules.exp3_aggregate.output.table3,
        wind_optimal_speed=rules.exp3_aggregate.output.wind_optimal_speed,
    output:
        fig3_png=f"{EXP3}/figures/figure3.png",
        fig3_svg=f"{EXP3}/figures/figure3.svg",
        wind_png=f"{EXP3}/figures/wind_optimal_speed.png",
        wind_svg=f"{EXP3}/figures/wind_optimal_speed.svg",
    params:
        dpi=config["figures"]["dpi"],
    log:
        f"{LOGS}/exp3/exp3_figures.log",
    benchmark:
        f"{LOGS}/benchmarks/exp3_figures.tsv"
    conda:
        ENV
    script:
        "../scripts/exp3_figures.py"


rule exp3_quoted:
    input:
        table3=rules.exp3_aggregate.output.table3,
        densities=rules.exp3_aggregate.output.densities,
        quotes="report/paper_quotes.yaml",
    output:
        quoted=f"{EXP3}/quoted.csv",
    log:
        f"{LOGS}/exp3/exp3_quoted.log",
    benchmark:
        f"{LOGS}/benchmarks/exp3_quoted.tsv"
    conda:
        ENV
    script:
        "../scripts/exp3_quoted.py"


rule exp3:
    input:
        rules.exp3_aggregate.output,
        rules.exp3_figures.output,
        rules.exp3_quoted.output,
