"""Fault matrix, case 2: configuration values impossible for a platform fail when the workflow
loads (before any job), with the configuration key in the message."""

from __future__ import annotations

import copy
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from sim.config_checks import ConfigError, check_config

ROOT = Path(__file__).resolve().parents[1]


def _config(overlay: str | None = None) -> dict:
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    if overlay:
        for key, value in yaml.safe_load((ROOT / "config" / overlay).read_text()).items():
            if isinstance(value, dict):
                cfg[key] = {**cfg[key], **value}
            else:
                cfg[key] = value
    return cfg


@pytest.mark.parametrize("overlay", [None, "smoke.yaml"])
def test_shipped_configs_pass_the_load_checks(overlay):
    check_config(_config(overlay))


@pytest.mark.parametrize(
    ("section", "change", "message"),
    [
        ("exp2", {"cases": [{"platform": "irs", "payloads_kg": [0.5]}]},
         r"config exp2\.cases\[0\]\.platform: unknown platform 'irs'; known platforms: iris"),
        ("exp3", {"cases": [{"platform": "irs", "payloads_kg": [0.5]}]},
         r"config exp3\.cases\[0\]\.platform: unknown platform 'irs'"),
        ("exp2", {"cases": [{"platform": "iris", "payloads_kg": [0.5, 5.0]}]},
         r"config exp2\.cases\[0\]\.payloads_kg\[1\]: payload 5 kg is beyond iris's capability: "
         r"the maximum is 0\.619 kg"),
        ("exp3", {"cases": [{"platform": "iris", "payloads_kg": [5.0]}]},
         r"config exp3\.cases\[0\]\.payloads_kg\[0\]: payload 5 kg is beyond iris's"),
        ("exp2", {"speeds": [4.0, 10.0, 30.0]},
         r"config exp2\.speeds: 30 m/s is above iris's maximum level airspeed of 2\d\.\d m/s"),
        ("exp2", {"turbulence": {"sigma_ms": 0.75, "draws": 1, "speeds": [4.0, 30.0]}},
         r"config exp2\.turbulence\.speeds: 30 m/s is above iris's maximum"),
        ("exp3", {"speeds": {"min_ms": 2.0, "max_ms": 30.0, "step_ms": 1.0}},
         r"config exp3\.speeds: 30 m/s is above iris's maximum level airspeed"),
        ("exp3", {"wind_scan": {"min_ms": -5.0, "max_ms": 5.0, "step_ms": 5.0,
                                "speeds": [4.0, 30.0]}},
         r"config exp3\.wind_scan\.speeds: 30 m/s is above iris's"),
        ("exp1", {"platform": "m101"}, r"config exp1\.platform: unknown platform 'm101'"),
    ],
)  # fmt: skip
def test_impossible_values_name_their_config_key(section, change, message):
    cfg = copy.deepcopy(_config())
    cfg[section].update(change)
    with pytest.raises(ConfigError, match=message):
        check_config(cfg)


def test_a_fast_platform_accepts_the_speed_that_iris_cannot_fly():
    cfg = copy.deepcopy(_config())
    cfg["exp2"]["cases"] = [{"platform": "octocopter", "payloads_kg": [0.5]}]
    cfg["exp2"]["speeds"] = [4.0, 30.0]
    check_config(cfg)


@pytest.mark.parametrize(
    ("overlay", "message"),
    [
        ("exp2: {cases: [{platform: irs, payloads_kg: [0.5]}]}", "exp2.cases[0].platform"),
        ("exp3: {cases: [{platform: iris, payloads_kg: [5.0]}]}", "exp3.cases[0].payloads_kg[0]"),
        ("exp2: {speeds: [4.0, 30.0]}", "config exp2.speeds: 30 m/s"),
    ],
)
def test_snakemake_dry_run_stops_before_any_job(tmp_path, overlay, message):
    over = tmp_path / "bad.yaml"
    over.write_text(overlay + "\n")
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile",
         "config/smoke.yaml", str(over)],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
        env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"},
    )  # fmt: skip
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "ConfigError" in out and message in out, out[-2000:]
    assert "Job stats" not in out  # no DAG, no job was planned
