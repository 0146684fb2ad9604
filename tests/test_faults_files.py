"""Fault matrix (issue 26), items 1, 2 and 8: files named in a batch or on the command line.

1. No error quotes the content of a file that failed to parse (it reached the answers file:
   ``wind_file=/etc/shadow`` -> ``got root:*:20228:...``); batch paths are relative to the
   missions file and restricted to its folder unless ``--any-path``.
2. Reads are bounded (size checked before reading, only regular files), and one bad row is
   that row's error, not the batch's (a 2 GB file, ``/dev/zero``, an 11 km route height).
8. YAML aliases (the "billion laughs") are refused in platform, calibration and config files.
"""

from __future__ import annotations

import csv
import json
import os
import pathlib
import subprocess
import sys
import time

import pytest
import yaml
from typer.testing import CliRunner

from sim import cli
from sim.cli import app
from sim.config_checks import ConfigError, check_config
from sim.infiles import InputFileError, read_text
from sim.planner import PlannerError, bulk, load_route, load_wind_file
from sim.vehicle.spec import PLATFORM_DIR, PlatformError, load_platform
from sim.yamlio import YamlFileError, check_no_aliases, read_yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
runner = CliRunner()

#: Secrets in files that are not what the planner expects (a shadow file, a .env, credentials).
SECRETS = {
    "shadow": ("root:*:20228:0:99999:7:::\ndaemon:*:20228:0:99999:7:::\n", "20228"),
    ".env": ("API_TOKEN=s3cr3t-token-123\n", "s3cr3t"),
    "creds.csv": ("user,password\nbob,hunter2\n", "hunter2"),
    "creds.yaml": ("password: hunter2\nrotor: hunter2\n", "hunter2"),
}


def _secrets(folder: pathlib.Path) -> None:
    for name, (text, _) in SECRETS.items():
        (folder / name).write_text(text)


def _answers(path: pathlib.Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


# ----- 1: no file content in any error --------------------------------------------------------


def test_batch_errors_never_quote_a_file(tmp_path: pathlib.Path) -> None:
    _secrets(tmp_path)
    rows = ["id,platform,payload_kg,distance_m,route,wind_file"]
    for name in SECRETS:
        rows.append(f"w{name},m100,0.5,2000,,{name}")
        rows.append(f"r{name},m100,0.5,,{name},")
    rows.append("p,creds.yaml,0.5,2000,,")  # a platform given as a file
    rows.append("ok,m100,0.5,2000,,")
    (tmp_path / "m.csv").write_text("\n".join(rows) + "\n")
    out = tmp_path / "a.csv"
    res = runner.invoke(app, ["batch", str(tmp_path / "m.csv"), "-o", str(out), "--workers",
                              "1", "--no-calibration", "--quiet"])  # fmt: skip
    assert res.exit_code == 0, res.output
    text = out.read_text()
    for _, secret in SECRETS.values():
        assert secret not in text and secret not in res.output
    got = {r["id"]: r for r in _answers(out)}
    assert got["ok"]["error"] == "" and float(got["ok"]["energy_wh"]) > 0
    assert "column 1 of 1 is not one of them" in got["wshadow"]["error"]
    assert "line 2 is not a number" in got["rcreds.csv"]["error"]
    assert "unexpected key(s)" in got["p"]["error"] or "required" in got["p"]["error"]


@pytest.mark.parametrize("name", sorted(SECRETS))
@pytest.mark.parametrize("option", ["--route", "--wind-file"])
def test_estimate_errors_never_quote_a_file(tmp_path: pathlib.Path, name: str,
                                            option: str) -> None:  # fmt: skip
    _secrets(tmp_path)
    mission = ["--distance-m", "500"] if option == "--wind-file" else []
    res = runner.invoke(app, ["estimate", "m100", option, str(tmp_path / name), *mission,
                              "--no-calibration"])  # fmt: skip
    assert res.exit_code == cli.EXIT_BAD_INPUT, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in res.stderr
    assert SECRETS[name][1] not in res.stderr


def test_platform_and_yaml_errors_name_no_text(tmp_path: pathlib.Path) -> None:
    raw = yaml.safe_load((PLATFORM_DIR / "iris.yaml").read_text())
    raw["rotor"] = "hunter2"  # a string where a mapping belongs
    raw["mas_kg"] = {"value": 1.0, "source": "typo"}
    p = tmp_path / "iris.yaml"
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(PlatformError) as err:
        load_platform(p)
    assert "hunter2" not in str(err.value)
    raw.pop("mas_kg")
    raw["mas_kg_"] = {"value": 1.0, "source": "typo"}
    raw["rotor"] = yaml.safe_load((PLATFORM_DIR / "iris.yaml").read_text())["rotor"]
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(PlatformError, match=r"1 unexpected key\(s\) \(did you mean mass_kg\?\)"):
        load_platform(p)
    # PyYAML's own messages quote the offending line; ours name line and column only
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nsecret: [hunter2\n  key: s3cr3t\n")
    with pytest.raises(YamlFileError, match=r"invalid YAML: .* at line \d+, column \d+") as err:
        read_yaml(bad, "platform file")
    assert "hunter2" not in str(err.value) and "s3cr3t" not in str(err.value)


def test_batch_paths_are_relative_to_the_missions_file_and_restricted(
    tmp_path: pathlib.Path,
) -> None:
    table = tmp_path / "jobs"
    (table / "routes").mkdir(parents=True)
    (table / "routes" / "r.csv").write_text("40.0,-3.0\n40.01,-3.0\n")
    (tmp_path / "outside.csv").write_text("40.0,-3.0\n40.01,-3.0\n")
    (table / "link.csv").symlink_to(tmp_path / "outside.csv")
    rows = [
        {"id": "in", "platform": "m100", "route": "routes/r.csv"},
        {"id": "up", "platform": "m100", "route": "../outside.csv"},
        {"id": "abs", "platform": "m100", "route": str(tmp_path / "outside.csv")},
        {"id": "link", "platform": "m100", "route": "link.csv"},  # a link leading outside
        {"id": "dev", "platform": "m100", "route": "/dev/zero"},
        {"id": "plat", "platform": "/etc/passwd", "distance_m": 100},
    ]
    out = bulk.estimate_many(rows, base_dir=table, calibration=False, workers=1)
    assert out[0]["error"] == "" and out[0]["energy_wh"] > 0
    for a in out[1:]:
        assert "lies outside the missions file's folder" in a["error"], a
        assert "--any-path" in a["error"]
    free = bulk.estimate_many(rows[:4], base_dir=table, calibration=False, workers=1,
                              restrict_paths=False)  # fmt: skip
    assert all(a["error"] == "" for a in free)
    assert free[1]["energy_wh"] == free[2]["energy_wh"] == free[3]["energy_wh"]


# ----- 2: bounded reads; one bad row is that row's error --------------------------------------


def test_reads_are_bounded_and_only_of_regular_files(tmp_path: pathlib.Path) -> None:
    big = tmp_path / "big.csv"
    with big.open("wb") as fh:
        fh.truncate(2 * 1024**3)  # a 2 GB sparse file: no disk used, refused by its size
    t0 = time.perf_counter()
    with pytest.raises(PlannerError, match=r"cannot read route file .*big.csv: it is 2 GiB, "
                                           r"above the 16 MiB limit"):  # fmt: skip
        load_route(big)
    with pytest.raises(PlannerError, match="it is 2 GiB"):
        load_wind_file(big)
    assert time.perf_counter() - t0 < 2.0  # nothing was read
    with pytest.raises(PlannerError, match="cannot read route file /dev/zero: it is a device"):
        load_route("/dev/zero")
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(PlannerError, match=r"it is a pipe \(FIFO\), not a regular file"):
        load_wind_file(fifo)
    with pytest.raises(PlannerError, match="it is a directory"):
        load_route(tmp_path)
    with pytest.raises(InputFileError, match="no such file"):
        read_text(tmp_path / "none.csv", "route file")
    with pytest.raises(YamlFileError, match="it is a device"):
        read_yaml("/dev/zero", "platform file")


def test_one_bad_row_does_not_lose_the_batch(tmp_path: pathlib.Path) -> None:
    with (tmp_path / "big.csv").open("wb") as fh:
        fh.truncate(2 * 1024**3)
    (tmp_path / "high.csv").write_text("lat,lon,alt\n40.0,-3.0,0\n40.01,-3.0,11500\n")
    (tmp_path / "m.csv").write_text(
        "id,platform,payload_kg,distance_m,route,wind_file\n"
        "big,m100,0.5,,big.csv,\nwbig,m100,0.5,1000,,big.csv\nhigh,m100,0.5,,high.csv,\n"
        "ok,m100,0.5,1000,,\n"
    )
    out = tmp_path / "a.csv"
    res = runner.invoke(app, ["batch", str(tmp_path / "m.csv"), "-o", str(out), "--workers",
                              "1", "--no-calibration", "--quiet"])  # fmt: skip
    assert res.exit_code == 0 and "Traceback" not in res.output, res.output
    got = {r["id"]: r for r in _answers(out)}
    assert "above the 16 MiB limit" in got["big"]["error"]
    assert "above the 16 MiB limit" in got["wbig"]["error"]
    assert "altitudes must be heights within [0, 500] m" in got["high"]["error"]
    assert got["ok"]["error"] == "" and float(got["ok"]["energy_wh"]) > 0


def test_an_unchecked_failure_is_the_row_error(monkeypatch: pytest.MonkeyPatch) -> None:
    """An input no check caught that fails in the model's array call: only its row fails."""
    from sim.planner import qs_flight

    real = qs_flight.estimates

    def fragile(reqs, *a, **k):
        if any(r.payload_kg == 0.25 for r in reqs):
            raise ValueError("altitude_m must be in [-500, 11000] m, got 12000")
        return real(reqs, *a, **k)

    monkeypatch.setattr(qs_flight, "estimates", fragile)
    rows = [{"platform": "m100", "payload_kg": p, "distance_m": 1000} for p in (0.5, 0.25, 0.0)]
    out = bulk.estimate_many(rows, calibration=False, workers=1)
    assert [bool(a["error"]) for a in out] == [False, True, False]
    assert "altitude_m must be in" in out[1]["error"]


@pytest.mark.parametrize("option", ["--route", "--wind-file"])
def test_estimate_refuses_big_and_special_files_in_one_line(tmp_path: pathlib.Path,
                                                            option: str) -> None:  # fmt: skip
    big = tmp_path / "big.csv"
    with big.open("wb") as fh:
        fh.truncate(2 * 1024**3)
    mission = ["--distance-m", "500"] if option == "--wind-file" else []
    for path, words in ((big, "above the 16 MiB limit"), ("/dev/zero", "it is a device")):
        res = runner.invoke(app, ["estimate", "m100", option, str(path), *mission,
                                  "--no-calibration"])  # fmt: skip
        assert res.exit_code == cli.EXIT_BAD_INPUT
        lines = res.stderr.strip().splitlines()
        assert len(lines) == 1 and words in lines[0] and "Traceback" not in res.stderr


# ----- 8: YAML aliases --------------------------------------------------------------------------


def _bomb(levels: int = 9) -> str:
    lines = ['a0: &a0 ["x", "x", "x", "x", "x", "x", "x", "x", "x"]']
    for k in range(1, levels):
        refs = ", ".join([f"*a{k - 1}"] * 9)
        lines.append(f"a{k}: &a{k} [{refs}]")
    return "name: iris\n" + "\n".join(lines) + "\n"


def test_alias_bomb_platform_is_refused_at_once(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "iris.yaml"
    p.write_text(_bomb())
    assert p.stat().st_size < 1200  # 9^9 = 387 million entries when expanded
    t0 = time.perf_counter()
    with pytest.raises(PlatformError, match=r"an alias \(\*name\) at line 3, column \d+: "
                                            r"aliases are not allowed"):  # fmt: skip
        load_platform(p)
    res = runner.invoke(app, ["estimate", "--platform-file", str(p), "--distance-m", "100"])
    assert res.exit_code == cli.EXIT_BAD_INPUT and "aliases are not allowed" in res.stderr
    assert time.perf_counter() - t0 < 5.0


def test_alias_bomb_calibration_is_refused(tmp_path: pathlib.Path) -> None:
    cal = tmp_path / "cal.yaml"
    cal.write_text("platform: m100\nparameters: {avionics_power_w: 30}\n" + _bomb()[11:])
    res = runner.invoke(app, ["estimate", "m100", "--calibration", str(cal), "--distance-m",
                              "100"])  # fmt: skip
    assert res.exit_code == cli.EXIT_BAD_INPUT
    assert "calibration file" in res.stderr and "aliases are not allowed" in res.stderr


def test_alias_bomb_config_is_refused_before_validation() -> None:
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    bomb = yaml.safe_load(_bomb())  # how Snakemake's own reader returns a config file
    cfg["exp2"]["speeds"] = bomb["a8"]
    t0 = time.perf_counter()
    with pytest.raises(YamlFileError, match=r"config: exp2\.speeds\[1\] repeats another entry "
                                            r"by a YAML alias"):  # fmt: skip
        check_no_aliases(cfg, "config")
    assert time.perf_counter() - t0 < 1.0
    check_no_aliases(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()), "config")
    check_no_aliases(json.loads(json.dumps(cfg["exp1"])), "config")  # plain data passes


@pytest.mark.slow
@pytest.mark.parametrize(
    ("overlay", "message"),
    [
        # nested list aliases: 387 million entries once the schema validation walks them
        (_bomb().replace("name: iris\n", "") + "exp2: {speeds: *a8}\n",
         "config: exp2.speeds repeats another entry by a YAML alias"),
        # issue 26.9: a NaN passes the schema (every comparison with NaN is false)
        ("exp2: {speeds: [4.0, .nan, 10.0]}", "config exp2.speeds[1]: nan is not a finite"),
    ],
)  # fmt: skip
def test_snakemake_refuses_alias_bombs_and_nan_naming_the_key(tmp_path, overlay, message):
    over = tmp_path / "bad.yaml"
    over.write_text(overlay + "\n")
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile",
         "config/smoke.yaml", str(over)],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
        env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"},
    )  # fmt: skip
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and message in out, out[-2000:]
    assert "Job stats" not in out
    assert time.perf_counter() - t0 < 120  # before: minutes in the validation


def test_nan_in_the_config_names_its_key() -> None:
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    check_config(cfg)
    cfg["exp3"]["speeds"]["max_ms"] = float("inf")
    with pytest.raises(ConfigError, match=r"^config exp3\.speeds\.max_ms: inf is not a finite "
                                          r"number$"):  # fmt: skip
        check_config(cfg)
