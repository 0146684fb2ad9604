# Default workflow profile. Snakemake reads it on every run in this repository (its convention:
# profiles/default beside the Snakefile; `--workflow-profile none` skips it), so that a plain
# `snakemake --cores 2` (and `make reproduce`) resumes after an interrupt: a job that was running
# when the run was killed (Ctrl-C, SIGTERM, SIGKILL) is marked incomplete and is rerun from
# scratch. Every output is written atomically (sim/io.py), so none is ever half-written. Stale
# locks of a killed run are removed when the workflow loads if no other Snakemake process works
# in this directory (sim/workflow_state.py, called from workflow/rules/common.smk).
rerun-incomplete: true
