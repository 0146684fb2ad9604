# uav-energy: reproducible pipeline for the energy use of multirotor delivery drones.
# Full reproduction:   snakemake --cores 2
# One part only:       snakemake --cores 2 data      (see README.md for every target)
from snakemake.utils import min_version, validate

min_version("9.27")


configfile: "config/config.yaml"


# a YAML alias (*name) in a config file is refused before anything walks the config: nested
# aliases expand to billions of entries in the schema validation (sim/yamlio.py)
from sim.yamlio import check_no_aliases

check_no_aliases(config, "config")
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/data.smk"
include: "workflow/rules/exp1.smk"
include: "workflow/rules/transfer.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/exp2.smk"
include: "workflow/rules/exp3.smk"
include: "workflow/rules/external.smk"


rule all:
    default_target: True
    input:
        rules.data.input,
        rules.exp2.input,
        rules.exp3.input,
        rules.exp2_external.output,
        rules.exp1.input,
        rules.report.output,
