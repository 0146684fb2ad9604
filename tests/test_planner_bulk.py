"""Tests of bulk missions (sim/planner/bulk.py): planner.estimate_many and its tables."""

from __future__ import annotations

import math
import pathlib

import pandas as pd
import pytest

from sim import planner
from sim.planner import PlannerError, bulk

ROUTE = (
    "lat,lon,alt\n40.4168,-3.7038,0\n40.4168,-3.7020,30\n40.4180,-3.7020,30\n40.4168,-3.7038,0\n"
)


def _rows() -> list[dict]:
    return [
        {"id": "a", "platform": "m100", "payload_kg": 0.5, "distance_m": 4000, "speed_ms": 10,
         "wind_speed_ms": 5, "wind_from_deg": 0},
        {"id": "b", "platform": "iris", "payload_kg": 0.3, "route": "r.csv", "speed_ms": 12,
         "temperature_c": 5, "reserve": 0.3},
        {"id": "c", "platform": "m100", "payload_kg": 9.0, "distance_m": 4000},  # too heavy
        {"id": "d", "platform": "nosuch", "distance_m": 4000},
        {"id": "e", "platform": "typhoon_h480", "payload_kg": "", "distance_m": "2500",
         "speed_ms": None, "payload_drag_area_m2": 0.02},  # blanks take the defaults
        {"id": "f", "platform": "m100", "payload_kg": "heavy", "distance_m": 4000},
        {"id": "g", "platform": "m100", "distance_m": 4000, "route": "r.csv"},
    ]  # fmt: skip


def test_each_row_equals_its_single_estimate(tmp_path: pathlib.Path) -> None:
    (tmp_path / "r.csv").write_text(ROUTE)
    out = planner.estimate_many(_rows(), base_dir=tmp_path, calibration=False, workers=1)
    assert [o["id"] for o in out] == list("abcdefg") and [o["row"] for o in out] == [
        1,
        2,
        3,
        4,
        5,
        6,
        7,
    ]
    a = planner.estimate("m100", 0.5, distance_m=4000.0, speed_ms=10.0,
                         environment=planner.weather(5.0, 0.0), calibration=False)  # fmt: skip
    assert out[0]["energy_wh"] == a.energy_wh and out[0]["soc_landing"] == a.soc_landing
    assert (
        out[0]["feasible"] is True and out[0]["error"] == "" and out[0]["model"] == "quasi_steady"
    )
    b = planner.estimate("iris", 0.3, route=tmp_path / "r.csv", speed_ms=12.0,
                         environment=planner.weather(temperature_c=5.0), reserve_fraction=0.3,
                         calibration=False)  # fmt: skip
    assert out[1]["energy_wh"] == b.energy_wh and out[1]["reason"] == b.reason
    e = planner.estimate("typhoon_h480", 0.0, distance_m=2500.0, calibration=False,
                         payload_drag_area_m2=0.02)  # fmt: skip
    assert out[4]["energy_wh"] == e.energy_wh and out[4]["speed_ms"] == 10.0
    assert out[4]["payload_kg"] == 0.0 and out[4]["payload_drag_area_m2"] == 0.02
    # bad rows: their error in their own row, nothing else lost
    for i, word in ((2, "maximum is"), (3, "unknown platform"), (5, "payload_kg must be a number"),
                    (6, "exactly one of distance_m or route")):  # fmt: skip
        assert out[i]["feasible"] is False and out[i]["reason"] == "bad input"
        assert word in out[i]["error"] and math.isnan(out[i]["energy_wh"])


def test_results_do_not_depend_on_workers_or_chunks(
    tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "r.csv").write_text(ROUTE)
    one = planner.estimate_many(_rows(), base_dir=tmp_path, calibration=False, workers=1)
    monkeypatch.setattr(bulk, "ROWS_PER_CHUNK", 2)
    calls: list[tuple[int, int]] = []
    two = planner.estimate_many(_rows(), base_dir=tmp_path, calibration=False, workers=2,
                                progress=lambda d, n: calls.append((d, n)))  # fmt: skip
    pd.testing.assert_frame_equal(pd.DataFrame(one), pd.DataFrame(two))
    assert calls[-1] == (7, 7) and len(calls) == 4  # 4 chunks of at most 2 rows


def test_optimal_rows_fly_the_optimum() -> None:
    mission = {"platform": "iris", "payload_kg": 0.3, "distance_m": 5000}
    rows = [{**mission, "optimal": "true"}, {**mission, "optimal": "maybe"}]
    out = planner.estimate_many(rows, calibration=False, workers=1)
    o = planner.optimal_speed("iris", 0.3, distance_m=5000.0, calibration=False)
    assert out[0]["speed_ms"] == pytest.approx(o.v_opt_ms) and out[0]["optimal"] is True
    assert out[0]["energy_wh"] == pytest.approx(o.e_min_wh)
    assert "optimal must be true or false" in out[1]["error"]


def test_closed_loop_rows() -> None:
    rows = [{"platform": "m100", "distance_m": 200, "altitude_m": 10}]
    out = planner.estimate_many(rows, calibration=False, model="closed_loop", workers=1)
    cl = planner.estimate("m100", distance_m=200.0, altitude_m=10.0, calibration=False,
                          model="closed_loop")  # fmt: skip
    assert out[0]["model"] == "closed_loop" and out[0]["energy_wh"] == cl.energy_wh


@pytest.mark.parametrize(
    ("rows", "match"),
    [
        ([{"platform": "m100", "distance_m": 1, "payload": 2}], "unknown column"),
        ([{"distance_m": 100}], "'platform' is missing"),
        ([{"platform": "m100", "speed_ms": 3}], "'distance_m' or 'route'"),
    ],
)
def test_bad_tables(rows: list[dict], match: str) -> None:
    with pytest.raises(PlannerError, match=match):
        planner.estimate_many(rows, workers=1)


def test_csv_and_parquet_round_trip(tmp_path: pathlib.Path) -> None:
    (tmp_path / "r.csv").write_text(ROUTE)
    df = pd.DataFrame(_rows()[:2])
    df.to_csv(tmp_path / "m.csv", index=False)
    df.assign(payload_kg=df["payload_kg"].astype(float)).to_parquet(tmp_path / "m.parquet")
    answers = []
    for name in ("m.csv", "m.parquet"):
        table = bulk.read_missions(tmp_path / name)
        out = planner.estimate_many(table, base_dir=tmp_path, calibration=False, workers=1)
        for ext in ("csv", "parquet"):
            target = tmp_path / f"{name}.out.{ext}"
            bulk.write_answers(out, target)
            back = pd.read_csv(target) if ext == "csv" else pd.read_parquet(target)
            assert list(back.columns[:3]) == ["id", "row", "platform"]
            assert back["energy_wh"].tolist() == [o["energy_wh"] for o in out]  # full precision
        answers.append(out)
    assert [a["energy_wh"] for a in answers[0]] == [a["energy_wh"] for a in answers[1]]


@pytest.mark.parametrize(
    ("name", "text", "match"),
    [
        ("m.txt", "platform\nm100\n", "must be .csv or .parquet"),
        ("m.csv", "platform,distance_m\n", "has no rows"),
        ("m.csv", "platform,distance_km\nm100,3\n", "unknown column"),
        ("m.parquet", "not parquet", "cannot read missions file"),
    ],
)
def test_bad_missions_files(tmp_path: pathlib.Path, name: str, text: str, match: str) -> None:
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(PlannerError, match=match):
        bulk.read_missions(p)
    with pytest.raises(PlannerError, match="cannot read"):
        bulk.read_missions(tmp_path / "none.csv")
