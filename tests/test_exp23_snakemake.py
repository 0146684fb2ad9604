"""Experiments 2-3 through Snakemake on the reduced config: --cores 1 and --cores 2 agree."""

import hashlib
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def _run(tmp: Path, cores: int) -> dict[str, str]:
    res, logs, work = tmp / f"results{cores}", tmp / f"logs{cores}", tmp / f"resources{cores}"
    cmd = [
        str(SNAKEMAKE),
        "exp2",
        "exp3",
        "--cores",
        str(cores),
        "-q",
        "--configfile",
        "config/smoke.yaml",
        "--config",
        f"paths={{raw: data/raw, processed: data/processed, resources: {work}, results: {res}, "
        f"logs: {logs}}}",
    ]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    return {
        str(p.relative_to(res)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(res.rglob("*"))
        if p.is_file()
    }


@pytest.mark.slow
def test_smoke_exp2_exp3_identical_with_one_and_two_cores(tmp_path):
    one, two = _run(tmp_path, 1), _run(tmp_path, 2)
    expected = {
        "exp2/table4.csv",
        "exp2/speed_curves.csv",
        "exp2/figures/figure2.png",
        "exp2/figures/figure2.svg",
        "exp3/table3.csv",
        "exp3/scenario_curves.csv",
        "exp3/figures/figure3.png",
        "exp3/wind_optimal_speed.csv",
        "exp3/figures/wind_optimal_speed.svg",
        "exp3/densities.csv",
    }
    assert expected <= set(one)
    assert one == two


def test_rules_that_read_the_cases_also_read_the_parameter_sets():
    """A case may fly only some parameter sets (``parameter_sets`` of the case, a subset of the
    section's); a rule given the cases without the section's sets checks the case against the
    default ``[paper]`` and fails (exp2_parameter_mc did, on the full config's M100 case)."""
    import re

    for smk in sorted((ROOT / "workflow" / "rules").glob("exp[23]*.smk")):
        for keys in re.findall(r"for k in \(([^)]*)\)", smk.read_text()):
            names = {k.strip().strip('"') for k in keys.split(",") if k.strip()}
            if "cases" in names:
                assert "parameter_sets" in names, f"{smk.name}: {sorted(names)}"
