"""The reduced DAG through Snakemake's generic cluster executor gives the same bytes as local runs.

A fresh ``git clone`` of this repository's HEAD is made in a temporary directory, with a
``shared`` symlink beside it (the config's dataset mirror is ``../shared/data/rodrigues``,
relative to the repository root). The data, exp1, exp2 and exp3 targets of the smoke config
are then run three times into separate output trees: through ``--profile
profiles/local-cluster`` (every job a separate process started by ``submit.sh``, so a job that
relied on in-memory state or an undeclared file would fail or differ), with ``--cores 1`` and
with ``--cores 2``. The SHA-256 of every CSV under ``results/exp*/``, ``results/data/`` and
``resources/`` and of ``flight_summary.csv`` must agree (the report target is left out: it only
renders these files).
"""

import hashlib
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
TARGETS = ["data", "exp1", "exp2", "exp3"]
TIMEOUT_S = 1500


def _clone(tmp: Path) -> Path:
    git = shutil.which("git")
    if git is None:
        pytest.skip("git not available")
    shared = (ROOT.parent / "shared").resolve()
    if not (shared / "data" / "rodrigues").is_dir():
        pytest.skip(f"dataset mirror not found at {shared / 'data' / 'rodrigues'}")
    repo = tmp / "repo"
    subprocess.run([git, "clone", "-q", str(ROOT), str(repo)], check=True, timeout=120)
    (tmp / "shared").symlink_to(shared, target_is_directory=True)
    return repo


def _run(repo: Path, tag: str, extra: list[str]) -> dict[str, str]:
    base = repo / "runs" / tag
    paths = (
        f"paths={{raw: {base}/raw, processed: {base}/processed, resources: {base}/resources, "
        f"results: {base}/results, logs: {base}/logs}}"
    )
    cmd = [str(SNAKEMAKE), *TARGETS, *extra, "-q", "--configfile", "config/smoke.yaml"]
    cmd += ["--config", paths]
    out = subprocess.run(cmd, cwd=repo, capture_output=True, text=True, timeout=TIMEOUT_S)
    assert out.returncode == 0, f"{tag}: {out.stderr[-4000:]}"
    res = base / "results"
    files = [p for p in res.glob("exp*/**/*.csv")] + list((res / "data").glob("**/*.csv"))
    files += list((base / "resources").glob("**/*.csv"))
    files.append(base / "processed" / "flight_summary.csv")
    return {
        str(p.relative_to(base)): hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(files)
    }


@pytest.mark.slow
def test_cluster_executor_matches_local_runs(tmp_path):
    repo = _clone(tmp_path)
    cluster = _run(repo, "cluster", ["--profile", "profiles/local-cluster"])
    # every job went through submit.sh (one log per jobscript)
    assert len(list((repo / "logs" / "cluster").glob("*.log"))) >= 10
    one = _run(repo, "cores1", ["--cores", "1"])
    two = _run(repo, "cores2", ["--cores", "2"])
    for must in (
        "results/exp1/table2.csv",
        "results/exp2/table4.csv",
        "results/exp3/table3.csv",
        "processed/flight_summary.csv",
    ):
        assert must in cluster
    assert any(k.startswith("results/data/") for k in cluster)
    assert cluster == one
    assert one == two
