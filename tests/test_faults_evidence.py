"""Fault matrix (issue 26), item 10: honest ranges in the planner.

``optimal-speed m100_rodrigues --calibration ...`` stopped its scan at 16 m/s ("optimum inside
the range: no") although the vehicle flies faster; now the scan reaches the vehicle's own
maximum level airspeed, and every answer (estimate, optimal-speed, endurance, range, batch rows;
text and JSON) carries its evidence class against the calibration's validated envelope:
``inside``, ``extrapolated`` (which quantity, by how much) or ``uncalibrated`` (no envelope).

The calibration is ``tests/fixtures/m100_rodrigues_calibrated.yaml``: the planner file of the
smoke pipeline with its envelope block (airspeed up to 15.3 m/s, wind up to 7.0 m/s, payload
fraction up to 0.119, disc loading 106-121 N/m^2).
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from sim import planner
from sim.cli import app
from sim.planner import bulk
from sim.planner.checks import max_airspeed_ms
from sim.planner.optimal import SCAN_STEP_MS, default_grid
from sim.vehicle.spec import PLATFORM_DIR

ROOT = Path(__file__).resolve().parents[1]
CAL = ROOT / "tests" / "fixtures" / "m100_rodrigues_calibrated.yaml"
ENVELOPE = yaml.safe_load(CAL.read_text())["envelope"]["quantities"]
runner = CliRunner()


def _json(args: list[str]) -> dict:
    res = runner.invoke(app, [*args, "--json"])
    assert res.exit_code in (0, 1), res.output
    return json.loads(res.stdout)


def _row(res, name: str) -> str:
    m = re.search(rf"^{re.escape(name)}\s+(.*)$", res.stdout, re.M)
    assert m, res.stdout
    return m.group(1)


def test_the_scan_reaches_the_vehicles_maximum_airspeed() -> None:
    args = ["optimal-speed", "m100_rodrigues", "--calibration", str(CAL), "--distance-m", "5000"]
    res = runner.invoke(app, [*args, "--quiet"])
    assert res.exit_code == 0, res.output
    assert _row(res, "optimum inside the range") == "yes"  # before: "no", optimum 16 m/s
    d = _json(args)
    rp = planner.resolve_platform("m100_rodrigues", CAL)
    top = math.floor(max_airspeed_ms(rp.spec) / SCAN_STEP_MS) * SCAN_STEP_MS
    assert d["scan_limit_ms"] == pytest.approx(top, abs=SCAN_STEP_MS) and top > 20.0
    assert max(d["speeds_ms"]) == d["scan_limit_ms"]
    assert d["interior"] is True and 16.0 < d["v_opt_ms"] < d["scan_limit_ms"]
    # the optimum lies beyond the airspeeds the calibration flights covered: said so
    assert d["evidence"] == "extrapolated"
    assert re.search(r"airspeed 1\d\.\d m/s > 15\.3 \(x1\.\d\d\)", d["evidence_detail"])
    assert d["estimate_at_opt"]["evidence"] == "extrapolated"
    assert _row(res, "evidence").startswith("extrapolated: airspeed")


def test_the_uncalibrated_scan_top_is_the_platform_tables_limit() -> None:
    res = runner.invoke(app, ["platforms", "--json"])
    table = {p["name"]: p["max_airspeed_ms"] for p in json.loads(res.stdout)["platforms"]}
    for name in ("iris", "m100"):
        spec = planner.resolve_platform(name, False).spec
        grid, top = default_grid(spec)
        assert top == math.floor(table[name] / SCAN_STEP_MS) * SCAN_STEP_MS
        assert grid[0] == 2.0 and grid[-1] == top
    d = _json(["optimal-speed", "iris", "--payload-kg", "0.3", "--distance-m", "5000",
               "--no-calibration", "--speeds", "2:16:1"])  # fmt: skip
    assert d["scan_limit_ms"] == 16.0 and d["scan_limit"] == "the speed grid given"


def test_estimate_inside_and_extrapolated() -> None:
    base = ["estimate", "m100_rodrigues", "--calibration", str(CAL), "--distance-m", "2000"]
    calm = _json([*base, "--speed-ms", "10"])
    assert calm["evidence"] == "inside" and "12 route flights" in calm["evidence_detail"]
    res = runner.invoke(app, [*base, "--speed-ms", "10", "--quiet"])
    assert _row(res, "evidence").startswith("inside the calibrated envelope: every quantity")
    # a 9 m/s headwind: 19 m/s airspeed and a wind beyond the flights' 7.0 m/s
    windy = _json([*base, "--speed-ms", "10", "--wind-speed-ms", "9", "--wind-from-deg", "0"])
    assert windy["evidence"] == "extrapolated"
    det = windy["evidence_detail"]
    assert "airspeed 19 m/s > 15.3 (x1.24)" in det and "wind 9 m/s > 7.03 (x1.28)" in det
    # a payload beyond the flights' payload fractions
    heavy = _json([*base, "--payload-kg", "0.8"])
    assert (
        heavy["evidence"] == "extrapolated"
        and "payload fraction 0.177 > 0.119" in (heavy["evidence_detail"])
    )


def test_a_wind_file_is_classified_by_its_strongest_wind(tmp_path: Path) -> None:
    w = tmp_path / "w.csv"
    w.write_text("height_m,wind_speed_ms,wind_from_deg\n0,2,0\n200,8,90\n")  # 8 m/s aloft
    d = _json(["estimate", "m100_rodrigues", "--calibration", str(CAL), "--distance-m", "2000",
               "--speed-ms", "8", "--wind-file", str(w)])  # fmt: skip
    assert d["evidence"] == "extrapolated" and "wind 8 m/s > 7.03" in d["evidence_detail"]
    assert "airspeed 11.3 m/s" not in d["evidence_detail"]  # hypot(8, 8) = 11.3 is inside


def test_endurance_and_range_carry_the_evidence() -> None:
    base = ["m100_rodrigues", "--calibration", str(CAL)]
    e = _json(["endurance", *base, "--payload-kg", "0.3"])
    assert e["evidence"] == "inside"
    e = _json(["endurance", *base, "--wind-speed-ms", "8"])
    assert e["evidence"] == "extrapolated" and "airspeed 8 m/s" not in e["evidence_detail"]
    assert "wind 8 m/s > 7.03" in e["evidence_detail"]
    r = _json(["range", *base, "--speed-ms", "18"])
    assert r["evidence"] == "extrapolated" and "airspeed 18 m/s > 15.3" in r["evidence_detail"]
    r = _json(["range", *base, "--speed-ms", "12"])
    assert r["evidence"] == "inside"


def test_no_envelope_is_uncalibrated_not_inside(tmp_path: Path) -> None:
    d = _json(["estimate", "iris", "--distance-m", "1000", "--no-calibration"])
    assert d["evidence"] == "uncalibrated" and d["evidence_detail"].startswith("no envelope")
    cal = yaml.safe_load(CAL.read_text())
    cal.pop("envelope")
    old = tmp_path / "old_calibration.yaml"  # a calibration written before envelopes existed
    old.write_text(yaml.safe_dump(cal))
    d = _json(["estimate", "m100_rodrigues", "--calibration", str(old), "--distance-m", "1000"])
    assert d["evidence"] == "uncalibrated"
    assert d["evidence_detail"] == "no envelope: the calibration file has no envelope block"
    res = runner.invoke(app, ["estimate", "iris", "--distance-m", "1000", "--no-calibration"])
    assert _row(res, "evidence").startswith("uncalibrated: no envelope")


def test_another_airframe_is_a_transfer(tmp_path: Path) -> None:
    raw = yaml.safe_load((PLATFORM_DIR / "m100_rodrigues.yaml").read_text())
    raw["name"] = "my_copter"
    raw["envelope"] = yaml.safe_load(CAL.read_text())["envelope"]
    p = tmp_path / "my_copter.yaml"
    p.write_text(yaml.safe_dump(raw))
    d = _json(["estimate", "--platform-file", str(p), "--distance-m", "1000"])
    assert d["evidence"] == "extrapolated"
    assert d["evidence_detail"].startswith("transferred from m100_rodrigues")
    raw["name"] = "m100"  # a member of the calibrated family: no transfer
    p2 = tmp_path / "m100.yaml"
    p2.write_text(yaml.safe_dump({**raw, "name": "m100"}))
    d = _json(["estimate", "--platform-file", str(p2), "--distance-m", "1000"])
    assert d["evidence"] == "inside"


def test_batch_rows_carry_the_evidence(tmp_path: Path) -> None:
    rows = [
        {"id": "in", "platform": "m100_rodrigues", "distance_m": 2000, "speed_ms": 10},
        {"id": "fast", "platform": "m100_rodrigues", "distance_m": 2000, "speed_ms": 18},
        {"id": "opt", "platform": "m100_rodrigues", "distance_m": 5000, "optimal": True},
        {"id": "bad", "platform": "m100_rodrigues", "distance_m": 2000, "payload_kg": 5},
    ]
    out = bulk.estimate_many(rows, calibration=CAL, workers=1)
    assert [a["evidence"] for a in out] == ["inside", "extrapolated", "extrapolated", None]
    assert "airspeed 18 m/s > 15.3" in out[1]["evidence_detail"]
    bulk.write_answers(out, tmp_path / "a.csv")
    head = (tmp_path / "a.csv").read_text().splitlines()[0].split(",")
    assert head[-2:] == ["evidence", "evidence_detail"]
    solo = planner.estimate("m100_rodrigues", distance_m=2000.0, speed_ms=18.0, calibration=CAL)
    assert (solo.evidence, solo.evidence_detail) == (out[1]["evidence"],
                                                     out[1]["evidence_detail"])  # fmt: skip


def test_closed_loop_answers_carry_the_same_evidence() -> None:
    kw = {"distance_m": 200.0, "altitude_m": 10.0, "speed_ms": 16.0, "calibration": CAL}
    qs = planner.estimate("m100_rodrigues", **kw)
    cl = planner.estimate("m100_rodrigues", model="closed_loop", **kw)
    assert qs.evidence == cl.evidence == "extrapolated"
    assert qs.evidence_detail == cl.evidence_detail


def test_reading_an_envelope_loads_no_physics() -> None:
    """A bad input after resolving a calibrated platform is still answered before numba."""
    code = (
        "import sys\n"
        "from sim.cli import main\n"
        "try:\n"
        f"    main(['estimate', 'm100_rodrigues', '--calibration', {str(CAL)!r},\n"
        "          '--distance-m', '100', '--payload-kg', '-1'])\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(sorted(m for m in ('numba', 'mujoco', 'pandas', 'scipy') if m in sys.modules))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert "payload must be a finite number >= 0 kg" in r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]", r.stdout
