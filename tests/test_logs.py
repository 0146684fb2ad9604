"""Bring your own logs (sim.logs): adapters, cleaning rules, identifiability, bad input, the CLI,
Experiment 1 through the schema, and the synthetic round trip (slow)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from _synthetic_logs import sim_log_frame, write_dataflash_text, write_tlog

from sim.experiments.exp1.states import measured_states
from sim.logs import clean
from sim.logs.assemble import monotone, quaternion_from_ned_euler
from sim.logs.calibrate import (
    FIGURE_OF_MERIT,
    Options,
    calibrate_logs,
    fitted_parameters,
    hover_power_w,
    read_payloads,
)
from sim.logs.read import read_log
from sim.logs.rodrigues import from_rodrigues
from sim.logs.schema import FlightLog, LogError
from sim.vehicle.spec import load_platform

ROOT = Path(__file__).resolve().parents[1]
SHARED_LOGS = ROOT.parent / "shared" / "data" / "logs"
PT1 = SHARED_LOGS / "quiver_pt1"
ULG = SHARED_LOGS / "px4_pyulog" / "sample_log_small.ulg"
needs_pt1 = pytest.mark.skipif(
    not PT1.is_dir(), reason=f"the shared PT1 logs ({PT1}) are absent on this machine"
)
needs_ulg = pytest.mark.skipif(
    not ULG.is_file(), reason=f"the shared PX4 ULog fixture ({ULG}) is absent on this machine"
)


def hover_frame(spec, scale: float = 1.1, seed: int = 0, hover_s: float = 50.0) -> pd.DataFrame:
    """A synthetic hover flight (ground, climb to 10 m, hover, descent, ground) whose power is
    ``scale`` x the model's hover power of ``spec``, 1 % noise, in DataFlash quantities."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 20.0 + hover_s, 0.1)
    t1, t2 = 5.0, 10.0 + hover_s
    z = np.clip(np.minimum(t - t1, (t2 + 5.0) - t) * 2.0, 0.0, 10.0)
    vz = np.gradient(z, t)
    air = (t >= t1) & (t <= t2 + 5.0)
    p = np.where(air, hover_power_w(spec) * scale * (1 + 0.01 * rng.standard_normal(len(t))), 5.0)
    v = np.full(len(t), 24.0)
    return pd.DataFrame(
        {
            "TimeUS": (t * 1e6).astype(np.int64) + 1_000_000,
            "Volt": v,
            "Curr": p / v,
            "Lat": 40.0 + 1e-7 * rng.standard_normal(len(t)),
            "Lng": -80.0 + 0.0 * t,
            "Alt": 300.0 + z,
            "VN": 0.0 * t,
            "VE": 0.0 * t,
            "VD": -vz,
            "PD": -z,
            "Roll": 0.0 * t,
            "Pitch": 0.0 * t,
            "Yaw": 0.0 * t,
        }
    )


@pytest.fixture(scope="module")
def m100():
    return load_platform("m100")


# ----- adapters ---------------------------------------------------------------------------------
def test_euler_to_quaternion_axes() -> None:
    from sim.experiments.exp1.states import _quat_axes

    # yaw 90 (nose east), pitch -10 (nose down): thrust axis tilts east
    q = quaternion_from_ned_euler(np.array([0.0]), np.array([-10.0]), np.array([90.0]))
    zb, xb = _quat_axes(q)
    assert xb[0, 0] == pytest.approx(math.cos(math.radians(10)), abs=1e-9)  # nose east, down
    assert xb[0, 2] < 0
    assert zb[0, 0] == pytest.approx(math.sin(math.radians(10)), abs=1e-9)
    assert abs(zb[0, 1]) < 1e-12


def test_dataflash_text_reads_into_schema(tmp_path, m100) -> None:
    log = read_log(write_dataflash_text(hover_frame(m100), tmp_path / "h.log"))
    assert log.meta["format"] == "dataflash" and log.meta["vehicle_type"] == "multirotor"
    s = log.samples
    assert s["t_s"].iloc[0] == 0.0 and np.all(np.diff(s["t_s"]) > 0)
    assert s["up_m"].max() == pytest.approx(10.0, abs=1e-3)
    assert np.allclose(s["power_w"], s["voltage_v"] * s["current_a"], equal_nan=True)
    assert log.meta["message_rates_hz"]["battery"] == pytest.approx(10.0, rel=1e-3)


def test_tlog_reads_into_schema_and_a_rover_tlog_is_refused(tmp_path, m100) -> None:
    log = read_log(write_tlog(hover_frame(m100), tmp_path / "h.tlog"))
    assert log.meta["format"] == "tlog" and log.meta["vehicle_type"] == "multirotor"
    s = log.samples
    assert s["up_m"].max() == pytest.approx(10.0, abs=1e-3) and (s["armed"] == 1.0).all()
    assert s["qw"].iloc[5] == pytest.approx(math.sqrt(0.5))  # nose north = +90 deg about up
    rover = write_tlog(hover_frame(m100), tmp_path / "r.tlog", mav_type=10)
    run = calibrate_logs([tmp_path / "h.tlog", rover], m100, m100.mass_kg)
    assert [f.log.name for f in run.flights] == ["h.tlog"]
    assert "rover" in dict(run.refused)["r.tlog"]


@needs_ulg
def test_px4_ulog_fixture_reads_and_is_refused_as_vtol(m100) -> None:
    log = read_log(ULG)
    assert log.meta["format"] == "ulog" and log.meta["wind_source"]
    assert np.isfinite(log.samples["voltage_v"]).all() and log.duration_s > 5
    with pytest.raises(LogError, match="not a plain multirotor"):
        calibrate_logs([ULG], m100, 3.0)


@needs_pt1
def test_pt1_log_cleaning_report() -> None:
    spec = load_platform(ROOT / "sim" / "logs" / "vehicles" / "quiver_pt1.yaml")
    log = read_log(PT1 / "00000088.BIN")
    assert log.meta["current_scope"] == "esc" and log.meta["battery_capacity_ah"] == 30.0
    n0 = len(log.samples)
    notes = {n.rule: n for n in clean.clean_log(log, clean.CleaningParams(), 0.024)}
    assert notes["missing_current"].n == 50  # the NaN currents of the README
    assert "22.5 V" in notes["voltage_dropout"].action  # the collapse at the end
    assert len(log.samples) == n0 - 53 and log.samples["voltage_v"].min() > 45.0
    assert spec.n_rotors == 4


# ----- cleaning rules ---------------------------------------------------------------------------
def _log(df: pd.DataFrame) -> FlightLog:
    from sim.logs.schema import check_samples

    base = {
        "up_m": 0.0,
        "vel_east_ms": 0.0,
        "vel_north_ms": 0.0,
        "vel_up_ms": 0.0,
        "qx": 0.0,
        "qy": 0.0,
        "qz": 0.0,
        "qw": 1.0,
    }
    for k, v in base.items():
        if k not in df:
            df[k] = v
    return FlightLog("x", "x.log", check_samples(df, "x.log"), {})


def test_missing_current_short_runs_filled_long_runs_excluded() -> None:
    t = np.arange(0, 20, 0.1)
    cur = np.full(len(t), 10.0)
    cur[20:23] = np.nan  # 0.3 s: interpolated
    cur[100:150] = np.nan  # 5 s: excluded
    log = _log(pd.DataFrame({"t_s": t, "voltage_v": 20.0, "current_a": cur}))
    note = clean.missing_current(log, clean.CleaningParams())
    assert note.n == 53 and np.isfinite(log.samples["current_a"]).all()
    ((a, b),) = log.meta["excluded_windows"]
    assert a == pytest.approx(9.9) and b == pytest.approx(15.0)
    with pytest.raises(LogError, match="no battery current"):
        clean.missing_current(
            _log(pd.DataFrame({"t_s": t, "voltage_v": 20.0, "current_a": np.nan})),
            clean.CleaningParams(),
        )


def test_negative_current_offset_removed_positive_kept() -> None:
    t = np.arange(0, 10, 0.1)
    armed = (t > 3).astype(float)
    for off, removed in ((-0.8, True), (0.4, False)):
        cur = np.where(armed > 0, 20.0, 0.0) + off
        log = _log(pd.DataFrame({"t_s": t, "voltage_v": 20.0, "current_a": cur, "armed": armed}))
        note = clean.current_offset(log, clean.CleaningParams())
        assert (note.n > 0) == removed
        expect = cur - off if removed else cur
        assert np.allclose(log.samples["current_a"], expect)


def test_gps_glitch_interpolated_and_restart_kept_longest_run() -> None:
    t = np.arange(0, 10, 0.1)
    e = 2.0 * t
    e[50] += 80.0  # 800 m/s
    log = _log(
        pd.DataFrame({"t_s": t, "voltage_v": 20.0, "current_a": 1.0, "east_m": e, "north_m": 0.0})
    )
    note = clean.gps_glitch(log, clean.CleaningParams())
    assert note.n == 1 and log.samples["east_m"].iloc[50] == pytest.approx(10.0)
    df = pd.DataFrame({"t_s": [0, 1, 2, 3, 0.5, 1.5, 2.5, 3.5, 4.5, 5.5], "x": range(10)})
    kept, dropped = monotone(df)
    assert dropped == 4 and kept["x"].tolist() == [4, 5, 6, 7, 8, 9]


def test_voltage_dropout_not_explained_by_current() -> None:
    t = np.arange(0, 30, 0.1)
    cur = np.where((t > 5) & (t < 25), 30.0, 1.0)
    v = 25.0 - 0.05 * cur  # sag the resistance explains: no dropout
    v2 = v.copy()
    v2[100:105] = 12.0  # a dropout in the middle
    v2[280:] = 10.0  # a collapse at the end
    for volts, n_bad in ((v, 0), (v2, 25)):
        log = _log(pd.DataFrame({"t_s": t, "voltage_v": volts, "current_a": cur}))
        note = clean.voltage_dropout(log, clean.CleaningParams(), 0.05)
        assert note.n == n_bad
    assert len(log.samples) == 280 and len(log.meta["excluded_windows"]) == 1


# ----- identifiability and the fit --------------------------------------------------------------
def test_hover_only_logs_identify_hover_power_only(tmp_path, m100) -> None:
    paths = [
        write_dataflash_text(hover_frame(m100, 1.1, seed=i), tmp_path / f"h{i}.log")
        for i in range(3)
    ]
    run = calibrate_logs(paths, m100, m100.mass_kg, opts=Options(temperature_c=15.0))
    assert run.ident.free == ("rotor_factor",)
    for k in ("rotor_drag_coefficient", "drag_area_m2", "interference", "avionics_power_w"):
        assert k in run.ident.reasons
    assert "hover" in run.ident.reasons["drag_area_m2"]
    assert "one vehicle mass" in run.ident.reasons["avionics_power_w"]
    assert run.fit.calibration.drag_area_m2 == pytest.approx(0.042)  # the prior, untouched
    # the fit reproduces the 10 % higher hover power, held out flight by flight
    assert run.fit.calibration.rotor_factor > 1.05
    assert len(run.heldout) == 3 and run.mape_pct < 1.5
    assert run.calibrated.mass_kg == m100.mass_kg  # never fitted
    fp = fitted_parameters(run).set_index("parameter")
    assert math.isnan(fp.loc["drag_area_m2", "se"]) and fp.loc["rotor_factor", "se"] > 0
    env = run.envelope.to_mapping()["quantities"]
    assert env["payload_fraction"] == {"min": 0.0, "max": 0.0}


def test_figure_of_merit_range_is_experiment_1s() -> None:
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    assert tuple(cfg["exp1"]["fit"]["figure_of_merit"]) == FIGURE_OF_MERIT


# ----- bad input: one clear line each, the other logs still processed ----------------------------
def _bad_logs(tmp_path: Path, m100) -> dict[str, tuple[Path, str]]:
    hf = hover_frame(m100)
    no_cur = hf.assign(Curr=np.nan)
    ground = hf.assign(Curr=0.3)
    corrupt = tmp_path / "corrupt.BIN"
    corrupt.write_bytes(bytes(np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8)))
    return {
        "no_current": (write_dataflash_text(no_cur, tmp_path / "nocur.log"), "no battery current"),
        "no_bat": (write_dataflash_text(hf, tmp_path / "nobat.log", bat=False), "no battery"),
        "corrupt": (corrupt, "corrupt or not a .bin"),
        "plane": (
            write_dataflash_text(hf, tmp_path / "plane.log", "ArduPlane V4.5.7"),
            "fixed-wing",
        ),
        "rover": (write_dataflash_text(hf, tmp_path / "rover.log", "ArduRover V4.5.7"), "rover"),
        "ground": (write_dataflash_text(ground, tmp_path / "ground.log"), "no airborne phase"),
    }


def test_each_bad_log_refused_with_one_line_others_processed(tmp_path, m100) -> None:
    bad = _bad_logs(tmp_path, m100)
    good = [
        write_dataflash_text(hover_frame(m100, seed=i), tmp_path / f"g{i}.log") for i in range(2)
    ]
    run = calibrate_logs([*good, *(p for p, _ in bad.values())], m100, m100.mass_kg)
    assert [f.log.name for f in run.flights] == ["g0.log", "g1.log"]
    refused = dict(run.refused)
    for path, text in bad.values():
        msg = refused[path.name]
        assert text in msg and "\n" not in msg, (path.name, msg)


@needs_ulg
def test_truncated_ulog_refused(tmp_path, m100) -> None:
    cut = tmp_path / "cut.ulg"
    cut.write_bytes(ULG.read_bytes()[:3000])
    with pytest.raises(LogError) as err:
        read_log(cut)
    assert "cut.ulg" in str(err.value)


def test_payloads_table_must_match_the_logs(tmp_path) -> None:
    logs = [tmp_path / "a.BIN", tmp_path / "b.BIN"]
    ok = tmp_path / "ok.csv"
    ok.write_text("log,payload_kg\na.BIN,0\nb.BIN,1.5\n")
    assert read_payloads(ok, logs) == {"a.BIN": 0.0, "b.BIN": 1.5}
    cases = {
        "log,payload_kg\na.BIN,0\n": "no row for: b.BIN",
        "log,payload_kg\na.BIN,0\nb.BIN,1\nc.BIN,2\n": "rows for logs not given: c.BIN",
        "log,payload_kg\na.BIN,0\nb.BIN,heavy\n": "must be a number",
        "log,mass\na.BIN,0\n": "needs columns log, payload_kg",
        "log,payload_kg\na.BIN,0\na.BIN,1\nb.BIN,1\n": "more than one row",
    }
    for text, msg in cases.items():
        p = tmp_path / "p.csv"
        p.write_text(text)
        with pytest.raises(LogError, match=msg):
            read_payloads(p, logs)


# ----- the command line -------------------------------------------------------------------------
def _cli(argv: list[str]) -> int:
    from sim.cli import main

    with pytest.raises(SystemExit) as exc:
        main(argv)
    return int(exc.value.code or 0)


def test_cli_calibrate_writes_a_platform_file_the_planner_uses(tmp_path, m100, capsys) -> None:
    logs = [
        str(write_dataflash_text(hover_frame(m100, seed=i), tmp_path / f"h{i}.log"))
        for i in range(2)
    ]
    out, rep = tmp_path / "my_m100.yaml", tmp_path / "cal.html"
    rc = _cli(
        [
            "calibrate",
            *logs,
            "--platform",
            "m100",
            "--mass-kg",
            "2.431",
            "-o",
            str(out),
            "--report",
            str(rep),
            "--quiet",
        ]
    )
    text = capsys.readouterr().out
    assert rc == 0, text
    assert "held-out airborne energy per flight" in text and "not identifiable" in text
    spec = load_platform(out)
    raw = yaml.safe_load(out.read_text())
    assert raw["name"] == "my_m100" and raw["envelope"]["vehicle"] == "my_m100"
    assert "uav-energy calibrate" in raw["rotor"]["induced_power_factor"]["source"]
    assert raw["drag_coefficient"]["source"].startswith("prior kept")
    assert spec.mass_kg == 2.431 and "<img" in rep.read_text()
    assert _cli(["endurance", "--platform-file", str(out), "--quiet"]) == 0
    assert "endurance to reserve" in capsys.readouterr().out


def test_cli_bad_input_writes_nothing(tmp_path, m100, capsys) -> None:
    bad = _bad_logs(tmp_path, m100)
    out = tmp_path / "v.yaml"
    args = ["--platform", "m100", "--mass-kg", "2.4", "-o", str(out)]
    assert _cli(["calibrate", *(str(p) for p, _ in bad.values()), *args]) == 2
    errors = [x for x in capsys.readouterr().err.splitlines() if not x.startswith("reading ")]
    assert len(errors) == 1 and errors[0].startswith("error: no usable log")
    assert not out.exists()
    good = str(write_dataflash_text(hover_frame(m100), tmp_path / "g.log"))
    assert (
        _cli(
            [
                "calibrate",
                good,
                "--platform",
                "m100",
                "--mass-kg",
                "2.4",
                "-o",
                str(tmp_path / "Bad Name.yaml"),
            ]
        )
        == 2
    )
    assert "must be [a-z0-9_]+" in capsys.readouterr().err
    pay = tmp_path / "p.csv"
    pay.write_text("log,payload_kg\nother.log,1\n")
    assert _cli(["calibrate", good, *args, "--payloads", str(pay)]) == 2
    assert "does not match" in capsys.readouterr().err and not out.exists()


# ----- Experiment 1 through the schema -----------------------------------------------------------
def test_rodrigues_adapter_keeps_experiment_1_states() -> None:
    """The states through the schema (FLU quaternion, nose = body +x) equal the states of the
    M100 frame (nose = body +y) to rounding."""
    from sim.data.prepare import PrepParams, prepare_dataset
    from sim.physics.atmosphere import Environment

    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    fx = ROOT / "tests" / "fixtures" / "rodrigues"
    samples, _ = prepare_dataset(
        fx / "parameters.csv",
        fx / "flights.zip",
        PrepParams.from_config(cfg["data"]),
        flights=[171],
        progress=False,
    )
    g = samples.sort_values("t_s")
    tidy = from_rodrigues(g)
    st = measured_states(tidy, 0.0, Environment(wind_enu_ms=(1.0, -2.0, 0.0)), 2.0)
    t = g["t_s"].to_numpy(float)
    q = np.column_stack(
        [np.interp(st["t_s"], t, g[c].to_numpy(float)) for c in ("qx", "qy", "qz", "qw")]
    )  # the old path: M100 frame
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    yb = np.column_stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z)])  # body +y = the nose
    yb /= np.linalg.norm(yb, axis=1, keepdims=True)
    assert np.max(np.abs(st[["nose_x", "nose_y"]].to_numpy() - yb)) < 1e-12
    assert np.array_equal(tidy["power_w"].to_numpy(), g["power_w"].to_numpy())
    assert np.allclose(
        tidy[["vel_east_ms", "vel_north_ms"]].to_numpy(),
        g[["vel_east_ms", "vel_north_ms"]].to_numpy(),
    )


# ----- the synthetic round trip (slow) -----------------------------------------------------------
@pytest.mark.slow
def test_round_trip_recovers_perturbed_parameters(tmp_path) -> None:
    """Fly the M100 with perturbed efficiencies and drags in MuJoCo (three speeds x two
    payloads), write DataFlash text logs, calibrate: every parameter within 2 SE of the truth."""
    from sim.experiments.exp1.calibration import Calibration, apply_calibration
    from sim.flight.mission import WaypointMission
    from sim.flight.runner import Job, simulate_batch
    from sim.physics.atmosphere import Environment

    base = load_platform("m100")
    true = Calibration(
        rotor_factor=1.06,
        rotor_drag_coefficient=1.3,
        drag_area_m2=0.06,
        package_drag_area_m2=0.02,
        avionics_power_w=30.0,
        interference=1.5,
        physics="advance_ratio",
    )
    env = Environment(temperature_c=15.0, relative_humidity_pct=50.0, site_elevation_m=300.0)
    jobs, names, pays = [], [], {}
    for v in (4.0, 8.0, 12.0):
        for pay in (0.0, 1.0):
            m = WaypointMission(
                waypoints_enu_m=((0, 0), (400, 0), (0, 0)),
                cruise_speed_ms=v,
                altitudes_m=20.0,
                idle_before_s=3,
                idle_after_s=3,
                hover_at_waypoints_s=8,
            )
            jobs.append(Job(apply_calibration(base, true, pay), m, env, 0, pay))
            names.append(f"v{int(v)}_p{int(pay * 1000)}.log")
            pays[names[-1]] = pay
    paths = []
    for n, r in zip(names, simulate_batch(jobs), strict=True):
        assert r.success, r.reason
        paths.append(write_dataflash_text(sim_log_frame(r.log, alt0=300.0), tmp_path / n))
    run = calibrate_logs(paths, base, base.mass_kg, pays, Options(temperature_c=15.0))
    assert set(run.ident.free) == set(fitted_parameters(run)["parameter"])
    for r in fitted_parameters(run).itertuples():
        truth = getattr(true, r.parameter)
        assert abs(r.value - truth) < 2.0 * r.se, (r.parameter, r.value, truth, r.se)


def test_pt1_base_file_is_sourced() -> None:
    path = ROOT / "sim" / "logs" / "vehicles" / "quiver_pt1.yaml"
    spec = load_platform(path)
    assert spec.mass_kg == 18.0 and spec.n_rotors == 4 and spec.rotor_radius_m == 0.3048
    assert spec.battery.energy_wh == pytest.approx(1596.0, rel=1e-3)
    assert all(len(s) > 10 for s in spec.sources.values())
    assert "not confirmed" in spec.sources["motor.kv_rpm_per_v"]


@pytest.mark.slow
@needs_pt1
def test_pt1_calibrate_then_plan(tmp_path, capsys) -> None:
    """The issue's done-when command on the seven PT1 logs, then endurance with its output."""
    base = ROOT / "sim" / "logs" / "vehicles" / "quiver_pt1.yaml"
    out = tmp_path / "pt1.yaml"
    logs = [str(p) for p in sorted(PT1.glob("*.BIN"))]
    rc = _cli(["calibrate", *logs, "--platform-file", str(base), "--mass-kg", "18", "-o",
               str(out), "--report", str(tmp_path / "pt1.html"), "--quiet"])  # fmt: skip
    text = capsys.readouterr().out
    assert rc == 0 and "logs: 7 used, 0 refused" in text
    assert text.count(".BIN ") >= 7 and "rotor_factor" in text and "drag_area_m2:" in text
    assert _cli(["endurance", "--platform-file", str(out), "--quiet"]) == 0
