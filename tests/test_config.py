"""config/config.yaml validates against its schema, and the schema rejects bad values."""

from __future__ import annotations

import copy
from pathlib import Path

import jsonschema
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())


def _load(name: str) -> dict:
    return yaml.safe_load((ROOT / "config" / name).read_text())


@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "config").glob("*.yaml")))
def test_shipped_configs_validate(name: str) -> None:
    config = _load("config.yaml")
    if name != "config.yaml":  # overlay configs are merged over the main one, as snakemake does
        config = _deep_merge(config, _load(name))
    jsonschema.validate(config, SCHEMA)


def _deep_merge(base: dict, overlay: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = value
    return out


@pytest.mark.parametrize(
    ("path", "value"),
    [
        (("dataset", "source"), "ftp"),
        (("dataset", "timeout_s"), 0),
        (("dataset", "api_url"), "figshare.com"),
        (("data", "phases", "cruise_speed_fraction"), 1.5),
        (("data", "anemometer", "frame"), "body-ish"),
    ],
)
def test_schema_rejects_bad_values(path: tuple[str, ...], value: object) -> None:
    config = _load("config.yaml")
    node = config
    for key in path[:-1]:
        node = node[key]
    assert path[-1] in node, f"test is stale: {'.'.join(path)} is not in config.yaml"
    node[path[-1]] = value
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(config, SCHEMA)


def test_schema_rejects_unknown_dataset_key() -> None:
    config = _load("config.yaml")
    config["dataset"]["mirorr"] = "/typo"
    with pytest.raises(jsonschema.ValidationError, match="mirorr"):
        jsonschema.validate(config, SCHEMA)


def _undescribed(node: object, path: str, out: list[str]) -> None:
    if not isinstance(node, dict):
        return
    for k, v in (node.get("properties") or {}).items():
        if "description" not in v:
            out.append(f"{path}.{k}")
        _undescribed(v, f"{path}.{k}", out)
    for key in ("items", "additionalProperties"):
        _undescribed(node.get(key), f"{path}[{key}]", out)
    for opt in node.get("oneOf", []):
        _undescribed(opt, f"{path}[oneOf]", out)
    for k, v in node.get("$defs", {}).items():
        if "description" not in v:
            out.append(f"$defs.{k}")
        _undescribed(v, f"$defs.{k}", out)


def test_every_config_key_has_a_description() -> None:
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    missing: list[str] = []
    _undescribed(schema, "", missing)
    assert not missing, f"schema keys without a description: {missing}"


def test_exp2_payloads_are_the_platform_files_paper_payloads() -> None:
    """Experiment 2 flies the paper's payloads: the config's ``exp2.cases`` (what the pipeline
    reads) must agree with each platform file's ``paper.payloads_kg`` (what the planner's
    agreement grid reads), so the two homes cannot drift apart (issue 24: one home is left for
    when sim/planner/agreement.py can read the config's cases)."""
    from sim.vehicle.spec import load_platform

    for case in _load("config.yaml")["exp2"]["cases"]:
        paper = load_platform(case["platform"]).paper
        if paper is not None:
            assert tuple(case["payloads_kg"]) == paper.payloads_kg, case["platform"]
