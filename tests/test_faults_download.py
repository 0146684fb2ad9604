"""Fault matrix, case 3: a failed re-download leaves the verified copy in place.

Run through Snakemake (the deletion of a job's outputs before it runs is Snakemake's), on the
three fixture flights, in temporary folders: install from a good mirror, switch the
configuration to a corrupt one, rerun: the run fails naming the checksum, and ``data/raw`` is
byte for byte what it was.
"""

from __future__ import annotations

import hashlib
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from sim.data.download import ChecksumError, dataset_key, fetch_dataset, install_dataset

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "rodrigues"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
CFG = {
    "figshare_article": 12683453,
    "api_url": "https://api.figshare.com/v2/articles/12683453",
    "files": ["parameters.csv", "flights.zip", "README.txt"],
    "required_files": ["parameters.csv", "flights.zip"],
    "mirror": str(FIXTURES),
    "source": "mirror",
    "timeout_s": 20,
}


def _digests(folder: Path) -> dict[str, str]:
    return {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.iterdir())
        if p.is_file()
    }


def _snakemake(tmp: Path, mirror: Path) -> subprocess.CompletedProcess[str]:
    raw = tmp / "raw"
    cmd = [
        str(SNAKEMAKE), str(raw / "MANIFEST.json"), "--cores", "1", "-q",
        "--config",
        f"paths={{raw: {raw}, processed: {tmp}/processed, resources: {tmp}/resources, "
        f"results: {tmp}/results, logs: {tmp}/logs}}",
        f"dataset={{source: mirror, mirror: {mirror}}}",
    ]  # fmt: skip
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)


def _corrupt_mirror(tmp: Path) -> Path:
    bad = tmp / "corrupt_mirror"
    shutil.copytree(FIXTURES, bad)
    data = (bad / "flights.zip").read_bytes()
    (bad / "flights.zip").write_bytes(data[: len(data) // 2])
    return bad


def test_dataset_key_changes_with_the_source_not_with_the_timeout():
    base = dataset_key(CFG, env={})
    assert base.startswith("mirror-") and len(base) == len("mirror-") + 12
    assert dataset_key({**CFG, "timeout_s": 5}, env={}) == base
    assert dataset_key({**CFG, "mirror": "/elsewhere"}, env={}) != base
    assert dataset_key(CFG, env={"UAV_ENERGY_MIRROR": "/m"}) != base


def test_install_refuses_a_version_that_differs_from_its_manifest(tmp_path):
    version, raw = tmp_path / "v", tmp_path / "raw"
    fetch_dataset(version, CFG, env={})
    install_dataset(version, raw)
    before = _digests(raw)
    assert set(before) == {"parameters.csv", "flights.zip", "MANIFEST.json"}
    (version / "flights.zip").unlink()  # the installed file is a hard link: a new inode
    shutil.copy(FIXTURES / "parameters.csv", version / "flights.zip")
    with pytest.raises(ChecksumError, match=r"flights\.zip"):
        install_dataset(version, raw)
    assert _digests(raw) == before


def test_a_failed_redownload_keeps_the_verified_copy(tmp_path):
    ok = _snakemake(tmp_path, FIXTURES)
    assert ok.returncode == 0, ok.stderr[-3000:]
    raw = tmp_path / "raw"
    before = _digests(raw)
    assert {"parameters.csv", "flights.zip", "MANIFEST.json"} <= set(before)
    bad = _snakemake(tmp_path, _corrupt_mirror(tmp_path))
    assert bad.returncode != 0
    log = "".join(p.read_text() for p in (tmp_path / "logs" / "data").glob("download.log"))
    assert "checksum mismatch for 'flights.zip'" in log + bad.stderr
    assert _digests(raw) == before  # before the fix: only README.md was left
    # switching back needs no download: the verified version is still there
    again = _snakemake(tmp_path, FIXTURES)
    assert again.returncode == 0, again.stderr[-3000:]
    assert _digests(raw) == before
