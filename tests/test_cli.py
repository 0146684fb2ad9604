"""Tests of the ``uav-energy`` command line (sim/cli.py) with typer's CliRunner."""

from __future__ import annotations

import json
import pathlib

import pytest
import yaml
from typer.testing import CliRunner

from sim import cli
from sim.cli import app
from sim.vehicle.spec import available_platforms

PLATFORMS = pathlib.Path(__file__).resolve().parents[1] / "sim" / "vehicle" / "platforms"
runner = CliRunner()

SHORT = ["--distance-m", "150", "--altitude-m", "10", "--no-calibration"]


def _run(args: list[str]):
    return runner.invoke(app, args)


def _assert_one_line_error(res, *words: str) -> None:
    assert res.exit_code == cli.EXIT_BAD_INPUT, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith("error: ")
    for w in words:
        assert w in lines[0], lines[0]
    assert "Traceback" not in res.stderr and res.stdout == ""


# ----- success paths -----------------------------------------------------------------------------


def test_estimate_table() -> None:
    res = _run(["estimate", "m100", "--payload-kg", "0.25", *SHORT])
    assert res.exit_code == 0, res.stderr
    assert "energy (Wh)" in res.stdout and "feasible" in res.stdout
    assert "parameters: spec values (sim/vehicle/platforms/m100.yaml)" in res.stdout


def test_estimate_json_shape() -> None:
    res = _run(["estimate", "m100", "--payload-kg", "0.25", *SHORT, "--json"])
    assert res.exit_code == 0, res.stderr
    d = json.loads(res.stdout)
    expected = {
        "command", "platform", "parameter_source", "payload_kg", "speed_ms", "altitude_m",
        "distance_m", "energy_wh", "flight_time_s", "soc_landing", "peak_current_a",
        "battery_energy_wh", "reserve_fraction", "completed", "feasible", "reason",
        "wind_enu_ms", "wind_file", "model", "payload_drag_area_m2", "payload_drag_source",
        "evidence", "evidence_detail",
    }  # fmt: skip
    assert set(d) == expected
    assert d["command"] == "estimate" and d["feasible"] is True and d["reason"] == "ok"
    assert d["model"] == "quasi_steady" and d["payload_drag_area_m2"] == 0.0
    assert d["energy_wh"] > 0 and 0 < d["soc_landing"] < 1
    assert d["distance_m"] == 150.0


def test_estimate_infeasible_exit_status() -> None:
    res = _run(["estimate", "m100", *SHORT, "--reserve", "0.99", "--json"])
    assert res.exit_code == cli.EXIT_INFEASIBLE
    d = json.loads(res.stdout)
    assert d["completed"] is True and d["feasible"] is False and "reserve" in d["reason"]


def test_estimate_wind_convention_in_json() -> None:
    res = _run(["estimate", "m100", *SHORT, "--wind-speed-ms", "4", "--wind-from-deg", "90",
                "--json", "--quiet"])  # fmt: skip
    assert res.exit_code == 0, res.stderr
    we, wn, wu = json.loads(res.stdout)["wind_enu_ms"]
    assert (we, wn, wu) == pytest.approx((-4.0, 0.0, 0.0), abs=1e-12)  # from east -> west


def test_help_states_wind_convention() -> None:
    res = _run(["estimate", "--help"])
    assert res.exit_code == 0
    text = " ".join(res.stdout.split())
    assert "blows FROM" in text and "clockwise from north" in text


def test_estimate_route_files(tmp_path: pathlib.Path) -> None:
    csv_p = tmp_path / "r.csv"
    csv_p.write_text("lat,lon,alt\n40.4168,-3.7038,0\n40.4168,-3.7026,15\n40.4168,-3.7038,0\n")
    gj = tmp_path / "r.geojson"
    gj.write_text(json.dumps({"type": "LineString", "coordinates": [
        [-3.7038, 40.4168, 0], [-3.7026, 40.4168, 15], [-3.7038, 40.4168, 0]]}))  # fmt: skip
    out = []
    for p in (csv_p, gj):
        res = _run(["estimate", "iris", "--route", str(p), "--json", "--no-calibration"])
        assert res.exit_code == 0, res.stderr
        out.append(json.loads(res.stdout))
    assert out[0]["distance_m"] == pytest.approx(out[1]["distance_m"])
    assert out[0]["energy_wh"] == out[1]["energy_wh"]  # same route, deterministic
    assert out[0]["altitude_m"] == 15.0


def test_optimal_speed_json_shape() -> None:
    res = _run(["optimal-speed", "m100", *SHORT, "--speeds", "4:13:3", "--speed-ms", "5",
                "--json", "--quiet"])  # fmt: skip
    assert res.exit_code == 0, res.stderr
    d = json.loads(res.stdout)
    for k in ("v_opt_ms", "e_min_wh", "interval_ms", "user_energy_wh", "user_penalty",
              "speeds_ms", "energies_wh", "reserve_ok", "estimate_at_opt", "interior", "failed",
              "model", "method", "payload_drag_area_m2"):  # fmt: skip
        assert k in d
    assert d["model"] == "quasi_steady" and d["estimate_at_opt"]["model"] == "quasi_steady"
    assert d["speeds_ms"][0] == 4.0 and d["speeds_ms"][-1] == 13.0 and len(d["speeds_ms"]) > 30
    lo, hi = d["interval_ms"]
    assert lo <= d["v_opt_ms"] <= hi
    assert d["estimate_at_opt"]["speed_ms"] == pytest.approx(d["v_opt_ms"])


def test_optimal_speed_closed_loop_flies_the_grid() -> None:
    res = _run(["optimal-speed", "m100", *SHORT, "--speeds", "4:13:3", "--speed-ms", "5",
                "--workers", "1", "--closed-loop", "--json", "--quiet"])  # fmt: skip
    assert res.exit_code == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["model"] == "closed_loop" and d["speeds_ms"] == [4.0, 7.0, 10.0, 13.0]


def test_optimal_speed_table() -> None:
    res = _run(["optimal-speed", "m100", *SHORT, "--speeds", "4,7,10,13", "--workers", "1"])
    assert res.exit_code == 0, res.stderr
    assert "optimal speed (m/s)" in res.stdout and "interval within 1 %" in res.stdout


def test_endurance_and_range_with_calibration_file(tmp_path: pathlib.Path) -> None:
    cal = tmp_path / "cal.yaml"
    cal.write_text(yaml.safe_dump({"platform": "m100",
                                   "parameters": {"battery.capacity_ah": 0.25}}))  # fmt: skip
    res = _run(["endurance", "m100", "--calibration", str(cal), "--json"])
    assert res.exit_code == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["command"] == "endurance" and "calibrated" in d["parameter_source"]
    assert 0 < d["endurance_s"] < d["to_cutoff_s"]
    res = _run(["range", "m100", "--calibration", str(cal), "--speed-ms", "12", "--quiet"])
    assert res.exit_code == 0, res.stderr
    assert "range to reserve (km)" in res.stdout
    assert "parameters:" not in res.stdout  # --quiet drops the note


def test_platforms_table_and_json() -> None:
    res = _run(["platforms"])
    assert res.exit_code == 0
    for name in ("iris", "m100", "octocopter", "typhoon_h480"):
        assert name in res.stdout
    assert "DJI M100 spec" in res.stdout  # a source is shown
    d = json.loads(_run(["platforms", "--json"]).stdout)
    assert {p["name"] for p in d["platforms"]} == set(available_platforms())
    assert {"max_payload_kg", "battery_energy_wh", "sources"} <= set(d["platforms"][0])


# ----- bad input: one line on stderr, exit status 2 ----------------------------------------


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["estimate", "nosuch", *SHORT], ["unknown platform", "iris, m100"]),
        (["estimate", "m100", "--payload-kg", "5", *SHORT], ["maximum is 2.137 kg"]),
        (["estimate", "m100", "--payload-kg", "-1", *SHORT], ["payload"]),
        (["estimate", "m100", "--speed-ms", "-3", *SHORT], ["cruise speed", "-3"]),
        (["estimate", "m100", "--speed-ms", "200", *SHORT], ["maximum airspeed"]),
        (["estimate", "m100", "--wind-speed-ms", "40", *SHORT], ["faster than m100"]),
        (["estimate", "m100", "--wind-speed-ms", "-2", *SHORT], ["wind speed"]),
        (["estimate", "m100", "--humidity-pct", "150", *SHORT], ["humidity"]),
        (["estimate", "m100", "--reserve", "1.5", *SHORT], ["reserve"]),
        (["estimate", "m100", "--no-calibration"], ["--distance-m or --route"]),
        (["estimate", "--no-calibration", "--distance-m", "10"], ["no platform given", "m100"]),
        (["optimal-speed", "m100", *SHORT, "--speeds", "2:4:1"], ["at least 4"]),
        (["optimal-speed", "m100", *SHORT, "--speeds", "fast"], ["--speeds"]),
        (["endurance", "m100", "--payload-kg", "3"], ["maximum is"]),
        (["range", "m100", "--speed-ms", "0"], ["cruise speed"]),
        (["endurance", "m100", "--platform-file", "x.yaml"], ["not both"]),
        (["estimate", "m100", *SHORT, "--payload-drag-area-m2", "-1"], ["payload drag area"]),
        (["estimate", "m100", *SHORT, "--turbulence-sigma-ms", "1"], ["closed loop only"]),
        (["estimate", "m100", *SHORT, "--plot", "a.jpg"], ["--plot must end in"]),
        (
            ["estimate", "m100", *SHORT, "--wind-file", "w.csv", "--wind-speed-ms", "3"],
            ["either --wind-file"],
        ),
        (["estimate", "m100", *SHORT, "--wind-file", "nowhere.csv"], ["cannot read wind file"]),
        (["range", "m100", "--wind-file", "nowhere.csv"], ["cannot read wind file"]),
        (["batch", "nowhere.csv", "-o", "out.csv"], ["cannot read missions file"]),
        (["batch", "nowhere.csv", "-o", "out.xlsx"], ["must be .csv or .parquet"]),
        (["batch", "nowhere.csv", "-o", "out.csv", "--workers", "0"], ["--workers must be"]),
        (["optimal-speed", "m100", *SHORT, "--tolerance", "2"], ["tolerance"]),
    ],
)
def test_bad_input(args: list[str], words: list[str]) -> None:
    _assert_one_line_error(_run(args), *words)


@pytest.mark.parametrize(
    ("text", "words"),
    [("", ["is empty"]), ("lat,lon\n40.0,-3.0\n", ["1 point", "at least 2"]),
     ("{oops", ["not valid JSON"])],
)  # fmt: skip
def test_bad_route_files(tmp_path: pathlib.Path, text: str, words: list[str]) -> None:
    p = tmp_path / ("r.geojson" if text.startswith("{") else "r.csv")
    p.write_text(text)
    _assert_one_line_error(_run(["estimate", "m100", "--route", str(p), "--no-calibration"]),
                           *words)  # fmt: skip


def test_unreadable_route_file(tmp_path: pathlib.Path) -> None:
    _assert_one_line_error(
        _run(["estimate", "m100", "--route", str(tmp_path / "none.csv")]), "cannot read route"
    )


def test_bad_platform_files(tmp_path: pathlib.Path) -> None:
    raw = yaml.safe_load((PLATFORMS / "m100.yaml").read_text())
    missing = {k: v for k, v in raw.items() if k != "frontal_area_m2"}
    p1 = tmp_path / "missing.yaml"
    p1.write_text(yaml.safe_dump(missing))
    _assert_one_line_error(
        _run(["estimate", "--platform-file", str(p1), *SHORT]), "missing.yaml", "frontal_area_m2"
    )
    typo = dict(raw, n_rotors={"value": "four", "source": "x"})
    p2 = tmp_path / "typo.yaml"
    p2.write_text(yaml.safe_dump(typo))
    _assert_one_line_error(_run(["estimate", "--platform-file", str(p2), *SHORT]), "n_rotors")
    _assert_one_line_error(
        _run(["estimate", "--platform-file", str(tmp_path / "no.yaml"), *SHORT]), "does not exist"
    )
    ok = tmp_path / "mine.yaml"
    ok.write_text(
        yaml.safe_dump(dict(raw, name="mine"))
    )  # sim.vehicle.spec: name must match the stem
    res = _run(["estimate", "--platform-file", str(ok), *SHORT, "--json"])
    assert res.exit_code == 0, res.stderr
    assert "mine.yaml" in json.loads(res.stdout)["parameter_source"]


def test_bad_calibration_file(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "cal.yaml"
    p.write_text(yaml.safe_dump({"parameters": {"warp_drive": 1.0}}))
    _assert_one_line_error(
        _run(["estimate", "m100", "--distance-m", "100", "--calibration", str(p)]), "warp_drive"
    )


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["estimate", "m100", "--speed-ms", "abc", "--distance-m", "10"], ["--speed-ms"]),
        (["estimate", "m100", "--no-such-option"], ["No such option"]),
        (["fly"], ["No such command"]),
    ],
)
def test_main_usage_errors_are_one_line(
    argv: list[str], words: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as ei:
        cli.main(argv)
    assert ei.value.code == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    for w in words:
        assert w in err[0]


def test_closed_loop_and_parcel_drag_in_every_output() -> None:
    res = _run(["estimate", "m100", "--payload-kg", "0.5", *SHORT, "--closed-loop",
                "--payload-drag-area-m2", "0.04"])  # fmt: skip
    assert res.exit_code == 0, res.stderr
    assert "model                   closed_loop" in res.stdout
    assert "payload drag area (m2)  0.04" in res.stdout
    assert "payload drag area: given (--payload-drag-area-m2)" in res.stdout
    for cmd in (["endurance", "m100"], ["range", "m100", "--speed-ms", "12"]):
        out = _run([*cmd, "--payload-kg", "0.5", "--no-calibration", "--json"])
        assert out.exit_code == 0, out.stderr
        d = json.loads(out.stdout)
        assert d["model"] == "quasi_steady" and d["payload_drag_area_m2"] == 0.0
        assert "platform file has no parcel drag" in d["payload_drag_source"]


def test_wind_file_and_plot(tmp_path: pathlib.Path) -> None:
    w = tmp_path / "w.csv"
    w.write_text("time_s,height_m,wind_speed_ms,wind_from_deg\n0,0,2,0\n0,50,6,0\n")
    png = tmp_path / "m.png"
    res = _run(["estimate", "m100", *SHORT, "--wind-file", str(w), "--plot", str(png), "--json"])
    assert res.exit_code == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["wind_file"].endswith("w.csv") and d["wind_enu_ms"] is None
    assert png.read_bytes().startswith(b"\x89PNG")
    curve = tmp_path / "c.svg"
    res = _run(["optimal-speed", "m100", *SHORT, "--plot", str(curve), "--quiet"])
    assert res.exit_code == 0, res.stderr
    assert "optimum" in curve.read_text()


def test_bad_input_writes_no_picture(tmp_path: pathlib.Path) -> None:
    png = tmp_path / "m.png"
    res = _run(["estimate", "m100", "--payload-kg", "9", *SHORT, "--plot", str(png)])
    _assert_one_line_error(res, "maximum is")
    assert not png.exists()


def test_batch(tmp_path: pathlib.Path) -> None:
    m = tmp_path / "m.csv"
    m.write_text("id,platform,payload_kg,distance_m\nx,m100,0.5,3000\ny,m100,9,3000\n")
    out = tmp_path / "a.parquet"
    res = _run(["batch", str(m), "-o", str(out), "--workers", "1", "--no-calibration"])
    assert res.exit_code == 0, res.stderr
    assert "2 missions" in res.stdout and "1 feasible" in res.stdout and "1 with bad" in res.stdout
    import pandas as pd

    a = pd.read_parquet(out)
    assert a["id"].tolist() == ["x", "y"] and a["feasible"].tolist() == [True, False]
    assert "maximum is" in a["error"][1] and a["model"][0] == "quasi_steady"
    m.write_text("platform,distance_m,altitude_m\nm100,150,10\n")
    res = _run(["batch", str(m), "-o", str(out), "--workers", "1", "--closed-loop", "--quiet"])
    assert res.exit_code == 0 and res.stdout == ""
    assert pd.read_parquet(out)["model"].tolist() == ["closed_loop"]


@pytest.mark.parametrize(
    ("text", "words"),
    [("platform,distance_km\nm100,3\n", ["unknown column", "distance_km"]),
     ("platform\nm100\n", ["'distance_m' or 'route'"]), ("platform,distance_m\n", ["no rows"])],
)  # fmt: skip
def test_batch_bad_table_writes_nothing(tmp_path: pathlib.Path, text: str, words: list) -> None:
    m = tmp_path / "m.csv"
    m.write_text(text)
    out = tmp_path / "a.csv"
    _assert_one_line_error(_run(["batch", str(m), "-o", str(out)]), *words)
    assert not out.exists()


def test_start_up_imports_nothing_heavy() -> None:
    # --help and argument errors must not load numpy, numba, MuJoCo, pandas or matplotlib
    import subprocess
    import sys

    code = (
        "import atexit, sys\n"
        "heavy = ('numpy', 'numba', 'mujoco', 'pandas', 'matplotlib', 'scipy')\n"
        "atexit.register(lambda: print(sorted(m for m in heavy if m in sys.modules)))\n"
        "from sim.cli import main\n"
        "main(sys.argv[1:])\n"
    )
    for argv in (["--help"], ["estimate", "--help"], ["estimate", "m100", "--speed-ms", "x"]):
        r = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True,
                           check=False)  # fmt: skip
        assert r.returncode in (0, cli.EXIT_BAD_INPUT), r.stderr
        assert r.stdout.strip().splitlines()[-1] == "[]", (argv, r.stdout[-200:])


def test_main_success_exit_zero(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as ei:
        cli.main(["platforms", "--json"])
    assert ei.value.code == 0
    assert json.loads(capsys.readouterr().out)["command"] == "platforms"
