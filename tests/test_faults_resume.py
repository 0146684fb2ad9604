"""Fault matrix, case 4: after SIGINT or SIGKILL a plain ``snakemake`` resumes by itself.

The workflow (Snakefile, rules, scripts, config, profiles) is copied into a temporary working
directory so that its ``.snakemake/`` state is its own; the data part runs on the three fixture
flights. A run is killed while a job runs, a plain rerun (no ``--unlock``, no
``--rerun-incomplete``) must finish, and its outputs must equal those of an uninterrupted run.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sim.workflow_state import clear_stale_locks, is_snakemake, other_snakemake_processes

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "rodrigues"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
TARGET = "data/processed/flight_summary.csv"
OUTPUTS = ("data/processed/flight_summary.csv", "data/processed/flights.parquet")


def _workdir(tmp: Path, name: str) -> Path:
    work = tmp / name
    work.mkdir()
    shutil.copy(ROOT / "Snakefile", work)
    for d in ("workflow", "config", "profiles", "envs"):
        shutil.copytree(ROOT / d, work / d, ignore=shutil.ignore_patterns("__pycache__"))
    return work


def _cmd() -> list[str]:
    return [str(SNAKEMAKE), TARGET, "--cores", "1", "--config",
            f"dataset={{source: mirror, mirror: {FIXTURES}}}"]  # fmt: skip


def _digests(work: Path) -> dict[str, str]:
    return {f: hashlib.sha256((work / f).read_bytes()).hexdigest() for f in OUTPUTS}


def _fake_proc(root: Path, pid: int, cmd: str, cwd: Path) -> None:
    d = root / str(pid)
    d.mkdir(parents=True)
    (d / "cmdline").write_bytes(cmd.replace(" ", "\x00").encode())
    (d / "cwd").symlink_to(cwd)


def test_stale_locks_are_removed_only_when_no_other_run_is_alive(tmp_path):
    work, proc = tmp_path / "work", tmp_path / "proc"
    locks = work / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.input.lock").write_text("a\n")
    _fake_proc(proc, 4242, "python .venv/bin/snakemake --cores 2", work)
    _fake_proc(proc, 4343, "python -m http.server", work)
    _fake_proc(proc, 4444, "python .venv/bin/snakemake --cores 2", tmp_path)
    assert other_snakemake_processes(work, str(proc)) == [4242]
    assert clear_stale_locks(work, str(proc)) == []  # another run works here: its locks
    assert (locks / "0.input.lock").exists()
    shutil.rmtree(proc / "4242")
    assert clear_stale_locks(work, str(proc)) == [locks / "0.input.lock"]
    assert not (locks / "0.input.lock").exists()
    assert clear_stale_locks(work, str(tmp_path / "no_proc")) == []


@pytest.mark.parametrize(
    ("cmd", "owner"),
    [
        ("/w/.venv/bin/python3.11 /w/.venv/bin/snakemake --cores 2", True),
        ("python -m snakemake -n", True),
        ("/w/.venv/bin/snakemake --cores 1", True),  # run directly (a frozen or shell wrapper)
        ("/w/.venv/bin/python3.11 /w/.snakemake/scripts/tmpa31vwp6d.prepare_flights.py", True),
        # issue 26.4: these kept the locks although none of them is Snakemake
        ("tail -f .snakemake/log/2026-01-01T000000.snakemake.log", False),
        ("timeout 100 .venv/bin/snakemake --cores 2", False),  # the wrapper, not its child
        ("less Snakefile", False),
        ("bash -c snakemake --cores 2", False),
        ("python -m http.server", False),
    ],
)
def test_only_snakemake_itself_keeps_the_locks(tmp_path, cmd, owner):
    work, proc = tmp_path / "work", tmp_path / "proc"
    locks = work / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.output.lock").write_text("a\n")
    _fake_proc(proc, 5151, cmd, work)
    assert is_snakemake(cmd.split()) is owner
    assert other_snakemake_processes(work, str(proc)) == ([5151] if owner else [])
    assert clear_stale_locks(work, str(proc)) == ([] if owner else [locks / "0.output.lock"])


def test_a_real_tail_of_the_log_does_not_keep_the_locks(tmp_path):
    work = tmp_path / "work"
    locks = work / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.input.lock").write_text("a\n")
    log = work / ".snakemake" / "log" / "x.snakemake.log"
    log.parent.mkdir()
    log.write_text("")
    tail = subprocess.Popen(["tail", "-f", str(log)], cwd=work, stdout=subprocess.DEVNULL)
    try:
        assert tail.pid not in other_snakemake_processes(work)
        assert clear_stale_locks(work) == [locks / "0.input.lock"]  # before: LockException
    finally:
        tail.kill()
        tail.wait()


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_plain_rerun_resumes_after_a_kill(tmp_path, sig):
    clean = _workdir(tmp_path, "clean")
    ref = subprocess.run(_cmd(), cwd=clean, capture_output=True, text=True, timeout=300)
    assert ref.returncode == 0, ref.stderr[-3000:]

    work = _workdir(tmp_path, "killed")
    run = subprocess.Popen(_cmd(), cwd=work, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, start_new_session=True)  # fmt: skip
    incomplete = work / ".snakemake" / "incomplete"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and run.poll() is None:
        markers = list(incomplete.glob("*")) if incomplete.is_dir() else []
        if markers and (work / "logs" / "data" / "prepare_flights.log").exists():
            break
        time.sleep(0.02)
    assert run.poll() is None, "the run ended before it could be interrupted"
    os.killpg(run.pid, sig)
    run.wait(timeout=60)

    again = subprocess.run(_cmd(), cwd=work, capture_output=True, text=True, timeout=300)
    out = again.stdout + again.stderr
    assert again.returncode == 0, out[-3000:]
    assert "LockException" not in out and "IncompleteFilesException" not in out
    assert _digests(work) == _digests(clean)
