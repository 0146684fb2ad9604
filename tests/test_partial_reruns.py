"""Partial reruns stay partial: each rule receives only the configuration keys it uses.

Snakemake reruns a job whose params changed, so a rule that received a whole section (say all
of ``exp1``) reran whenever anything in it changed: an overlay that changed only
``exp1.figures.dpi`` scheduled 45 simulation and fit jobs. Here the workflow is loaded with the
shipped configuration and with an overlay changing one figure setting; the rules whose params
differ must be figure rules and the report (which prints the resolved configuration).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_DUMP = r"""
import json, sys
from pathlib import Path
from snakemake.api import SnakemakeApi
from snakemake.settings.types import ConfigSettings, DAGSettings, OutputSettings, ResourceSettings

out = []
with SnakemakeApi(OutputSettings(quiet={"all"})) as api:
    for files in json.loads(sys.argv[1]):
        wf = api.workflow(snakefile=Path("Snakefile"), resource_settings=ResourceSettings(cores=1),
                          config_settings=ConfigSettings(configfiles=[Path(p) for p in files]))
        wf.dag(DAGSettings())
        out.append({r.name: json.dumps(dict(r.params.items()), sort_keys=True, default=str)
                    for r in wf._workflow.rules})
print("PARAMS" + json.dumps(out))
"""
FIGURE_RULES = {
    "data_figures", "wind_convention", "exp1_figures", "exp2_figures", "exp3_figures",
    "exp2_external",
}  # fmt: skip


def test_a_figure_setting_reruns_only_figures_and_the_report(tmp_path) -> None:
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text("figures:\n  dpi: 150\n")  # the one figure setting (config.yaml)
    config = str(ROOT / "config" / "config.yaml")
    res = subprocess.run(
        [sys.executable, "-c", _DUMP, json.dumps([[config], [config, str(overlay)]])],
        cwd=ROOT, capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-3000:]
    line = next(s for s in res.stdout.splitlines() if s.startswith("PARAMS"))
    base, changed = json.loads(line[len("PARAMS") :])
    assert set(changed) == set(base)
    differ = {name for name in base if base[name] != changed[name]}
    # every figure rule sees its dpi, and nothing but the figures and the report reruns
    assert differ == FIGURE_RULES | {"report"}, sorted(differ)
