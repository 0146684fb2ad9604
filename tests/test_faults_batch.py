"""Fault matrix (issue 26), items 3, 6, 7 and 9: the batch command as an operator uses it.

3. Ctrl-C / SIGTERM stop a batch at once with a message and keep the rows answered (to
   ``<output>.partial.csv``, or ``--output`` with ``--partial``); the workers die with their
   parent, even on SIGKILL; stale temporary files are cleaned; ``-o`` equal to the missions
   file or a directory is refused before any work.
6. ``#`` is data in a missions CSV (no comment character).
7. Text cells that a spreadsheet would run as formulas are escaped (OWASP: prefix ``'``).
9. The smaller ones: a boolean speed in Parquet, a missing Parquet file, a wind direction of
   1e300 deg, the wind file's own line numbers.
"""

from __future__ import annotations

import csv
import multiprocessing as mp
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from sim import cli, planner
from sim.cli import app
from sim.planner import PlannerError, bulk

UAV = Path(sys.executable).with_name("uav-energy")
runner = CliRunner()


def _table(path: Path, n: int) -> Path:
    lines = ["id,platform,payload_kg,distance_m,speed_ms"]
    lines += [f"m{i},m100,0.5,{2000 + i % 3000},{6 + i % 8}" for i in range(n)]
    path.write_text("\n".join(lines) + "\n")
    return path


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(x) for x in out.split()]


def _cpu_s(pids: list[int]) -> float:
    total = 0.0
    for p in pids:
        try:
            f = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        total += (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")
    return total


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _start(args: list[str], cwd: Path) -> subprocess.Popen:
    # Python installs its Ctrl-C handler only where SIGINT is not ignored (a background job)
    return subprocess.Popen(
        [str(UAV), *args], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip


def _wait_for_work(p: subprocess.Popen, cpu_s: float, timeout: float = 240.0) -> list[int]:
    """The workers, once they have spent ``cpu_s`` of CPU (some chunks are done by then)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and p.poll() is None:
        kids = _children(p.pid)
        if len(kids) >= 2 and _cpu_s(kids) >= cpu_s:
            return kids
        time.sleep(0.1)
    raise AssertionError(f"the batch did not get to work (rc {p.poll()})")


# ----- 3: interrupts ---------------------------------------------------------------------------


def test_ctrl_c_in_the_api_stops_at_once_and_keeps_the_finished_rows(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(bulk, "ROWS_PER_CHUNK", 3)
    rows = [{"id": f"m{i}", "platform": "m100", "distance_m": 1000 + 10 * i} for i in range(15)]
    seen: list[int] = []

    def ctrl_c_after_the_second_chunk(done: int, total: int) -> None:
        seen.append(done)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(bulk.Interrupted) as stop:
        bulk.estimate_many(rows, calibration=False, workers=2,
                           progress=ctrl_c_after_the_second_chunk)  # fmt: skip
    assert stop.value.how == "Ctrl-C" and stop.value.total == 15
    got = stop.value.answers
    assert len(got) == 6 and [a["row"] for a in got] == sorted(a["row"] for a in got)
    assert all(a["error"] == "" and a["energy_wh"] > 0 for a in got)
    assert mp.active_children() == []  # the workers were killed, not waited for


@pytest.mark.slow
def test_ctrl_c_stops_a_batch_promptly_and_keeps_the_rows(tmp_path: Path) -> None:
    _table(tmp_path / "m.csv", 6000)
    p = _start(["batch", "m.csv", "-o", "a.csv", "--workers", "2", "--no-calibration", "-q"],
               tmp_path)  # fmt: skip
    kids = _wait_for_work(p, cpu_s=6.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert time.monotonic() - t0 < 15.0  # before: only once every mission was answered
    assert p.returncode == 130, err
    assert "interrupted (Ctrl-C) after" in err and "answered rows are in" in err
    assert "a.partial.csv" in err and "a.csv not written" in err
    assert not (tmp_path / "a.csv").exists()
    part = pd.read_csv(tmp_path / "a.partial.csv")
    assert 0 < len(part) < 6000 and part["row"].is_monotonic_increasing
    assert (part["error"].isna()).all() and part["id"].tolist() == [
        f"m{r - 1}" for r in part["row"]
    ]
    time.sleep(0.5)
    assert not any(_alive(k) for k in kids)


@pytest.mark.slow
def test_sigterm_with_partial_writes_the_output(tmp_path: Path) -> None:
    _table(tmp_path / "m.csv", 6000)
    p = _start(["batch", "m.csv", "-o", "a.csv", "--workers", "2", "--no-calibration", "-q",
                "--partial"], tmp_path)  # fmt: skip
    kids = _wait_for_work(p, cpu_s=6.0)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 143, err
    assert "interrupted (SIGTERM)" in err and "--output holds a partial table" in err
    assert 0 < len(pd.read_csv(tmp_path / "a.csv")) < 6000
    time.sleep(0.5)
    assert not any(_alive(k) for k in kids)  # before: they ran on for minutes


@pytest.mark.slow
def test_workers_die_with_a_killed_parent(tmp_path: Path) -> None:
    _table(tmp_path / "m.csv", 6000)
    p = _start(["batch", "m.csv", "-o", "a.csv", "--workers", "2", "--no-calibration", "-q"],
               tmp_path)  # fmt: skip
    kids = _wait_for_work(p, cpu_s=2.0)
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=60)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(k) for k in kids):
        time.sleep(0.1)
    assert not any(_alive(k) for k in kids)  # before: ~330 MB each, for minutes


def test_stale_temporary_files_are_cleaned(tmp_path: Path) -> None:
    from sim.io import clean_stale_temps

    host = socket.gethostname()
    dead = subprocess.Popen(["true"])
    dead.wait()
    stale = tmp_path / f".a.csv.{dead.pid}-{host}.k3j2l1.tmp"  # a writer killed mid-write
    live = tmp_path / f".a.csv.{os.getpid()}-{host}.x9y8z7.tmp"  # a writer still at work
    other = tmp_path / f".a.csv.{dead.pid}-elsewhere.q1w2e3.tmp"  # another machine's
    for f in (stale, live, other):
        f.write_text("half")
    _table(tmp_path / "m.csv", 2)
    res = runner.invoke(app, ["batch", str(tmp_path / "m.csv"), "-o", str(tmp_path / "a.csv"),
                              "--workers", "1", "--no-calibration", "-q"])  # fmt: skip
    assert res.exit_code == 0, res.output
    assert not stale.exists() and live.exists() and other.exists()
    assert clean_stale_temps(tmp_path / "a.csv") == []
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == sorted(
        [live.name, other.name]
    )


@pytest.mark.parametrize("same", ["m.csv", "./m.csv", "link.csv", "m.partial.csv"])
def test_output_equal_to_the_missions_is_refused_before_any_work(tmp_path: Path,
                                                                 same: str) -> None:  # fmt: skip
    m = _table(tmp_path / "m.csv", 3)
    (tmp_path / "link.csv").symlink_to(m)
    before = m.read_bytes()
    out = tmp_path / ("m.csv" if same == "m.partial.csv" else same)
    missions = tmp_path / same if same == "m.partial.csv" else m
    if same == "m.partial.csv":
        missions.write_bytes(before)
    res = runner.invoke(app, ["batch", str(missions), "-o", str(out), "--workers", "1"])
    assert res.exit_code == cli.EXIT_BAD_INPUT
    assert "is the missions file itself" in res.stderr and len(res.stderr.splitlines()) == 1
    assert m.read_bytes() == before


def test_output_that_is_a_directory_is_refused_at_once(tmp_path: Path) -> None:
    _table(tmp_path / "m.csv", 3)
    (tmp_path / "out.csv").mkdir()
    t0 = time.perf_counter()
    res = runner.invoke(app, ["batch", str(tmp_path / "m.csv"), "-o", str(tmp_path / "out.csv")])
    assert res.exit_code == cli.EXIT_BAD_INPUT and "is a directory" in res.stderr
    assert time.perf_counter() - t0 < 2.0


# ----- 6: no comment character ----------------------------------------------------------------


def test_hash_is_data_in_a_missions_csv(tmp_path: Path) -> None:
    m = tmp_path / "m.csv"
    m.write_text("id,platform,distance_m\nm#1,m100,2000\n#2,m100,2000\nnote,m100,2000 # note\n")
    table = bulk.read_missions(m)
    assert table["id"].tolist() == ["m#1", "#2", "note"]  # before: 'm', the row '#2' dropped
    out = bulk.estimate_many(table, base_dir=tmp_path, calibration=False, workers=1)
    assert out[0]["error"] == "" and out[1]["error"] == ""
    assert "distance_m must be a number, got '2000 # note'" in out[2]["error"]  # before: 2000


# ----- 7: CSV injection ---------------------------------------------------------------------


def test_formula_cells_are_escaped_in_the_csv_only(tmp_path: Path) -> None:
    ids = ["=cmd|' /C calc'!A0", "+SUM(1+1)", "@SUM(A1)", "-2+3", "\t=1", "plain", "m-1"]
    rows = [{"id": i, "platform": "m100", "distance_m": 1000} for i in ids]
    rows.append({"id": "=HYPERLINK(x)", "platform": "=cmd", "distance_m": 1000})
    out = bulk.estimate_many(rows, calibration=False, workers=1)
    bulk.write_answers(out, tmp_path / "a.csv")
    bulk.write_answers(out, tmp_path / "a.parquet")
    with (tmp_path / "a.csv").open(newline="") as fh:
        back = list(csv.DictReader(fh))
    assert [r["id"] for r in back] == [
        "'=cmd|' /C calc'!A0", "'+SUM(1+1)", "'@SUM(A1)", "'-2+3", "'\t=1", "plain", "m-1",
        "'=HYPERLINK(x)",
    ]  # fmt: skip
    assert back[-1]["platform"] == "'=cmd" and back[-1]["error"].startswith("platform file")
    assert float(back[0]["energy_wh"]) > 0  # numbers stay numbers
    assert pd.read_parquet(tmp_path / "a.parquet")["id"].tolist() == [*ids, "=HYPERLINK(x)"]


def test_negative_numbers_are_not_escaped(tmp_path: Path) -> None:
    rows = [{"id": "x", "platform": "m100", "distance_m": 1000, "heading_deg": -45,
             "temperature_c": -10}]  # fmt: skip
    bulk.write_answers(bulk.estimate_many(rows, calibration=False, workers=1), tmp_path / "a.csv")
    back = pd.read_csv(tmp_path / "a.csv")
    assert back["heading_deg"].tolist() == [-45.0] and back["temperature_c"].tolist() == [-10.0]


# ----- 9: the smaller ones ---------------------------------------------------------------------


def test_a_boolean_speed_is_an_error_not_one_metre_per_second(tmp_path: Path) -> None:
    df = pd.DataFrame({"platform": ["m100", "m100"], "distance_m": [1000.0, 1000.0],
                       "speed_ms": [True, False]})  # fmt: skip
    df.to_parquet(tmp_path / "m.parquet")
    out = bulk.estimate_many(bulk.read_missions(tmp_path / "m.parquet"), calibration=False,
                             workers=1)  # fmt: skip
    assert ["speed_ms must be a number, got a boolean (True)" in out[0]["error"],
            "got a boolean (False)" in out[1]["error"]] == [True, True]  # fmt: skip


def test_a_missing_parquet_file_is_named_once() -> None:
    with pytest.raises(PlannerError, match=r"^cannot read missions file x\.parquet: no such "
                                           r"file$"):  # fmt: skip
        bulk.read_missions("x.parquet")


@pytest.mark.parametrize("deg", [1e300, -361.0, float("inf")])
def test_a_wind_direction_beyond_a_turn_is_refused(tmp_path: Path, deg: float) -> None:
    with pytest.raises(PlannerError, match="wind direction must be"):
        planner.weather(wind_speed_ms=3.0, wind_from_deg=deg)
    w = tmp_path / "w.csv"
    w.write_text(f"wind_speed_ms,wind_from_deg\n3,{deg}\n")
    with pytest.raises(PlannerError, match=r"(within|non-finite)"):
        planner.load_wind_file(w)
    planner.weather(wind_speed_ms=3.0, wind_from_deg=-360.0)  # a full turn is fine


def test_wind_file_errors_give_the_file_line(tmp_path: Path) -> None:
    w = tmp_path / "w.csv"
    w.write_text("# measured at the mast\n\nheight_m,wind_speed_ms,wind_from_deg\n"
                 "0,3,0\n\n# gust\n10,fast,0\n")  # fmt: skip
    with pytest.raises(PlannerError, match=r"w\.csv: line 7 holds a non-number"):
        planner.load_wind_file(w)  # before: "line 3"
    w.write_text("\n# note\nheight_m,wind_spd,wind_from_deg\n0,3,0\n")
    msg = r"header must name .* \(line 3\); column 2 of 3 is not one of them \(did you mean "
    with pytest.raises(PlannerError, match=msg + r"wind_speed_ms\?\)"):
        planner.load_wind_file(w)
