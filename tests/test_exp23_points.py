"""Experiments 2-3: keys, seeds, wind frame, batching (sim.experiments.exp23.points)."""

import hashlib
import random

import pytest

from sim.experiments.exp23.points import (
    Point,
    Scenario,
    exp3_points,
    make_batches,
    scenario_from_config,
    seed_from_key,
    speed_grid,
    wind_enu,
    wind_scan_scenarios,
)

BASE = Scenario("baseline")


def test_seed_is_sha256_of_key_and_independent_of_order():
    p = Point("iris", 0.5, 10.0, BASE, 3)
    expected = int.from_bytes(hashlib.sha256(p.key.encode()).digest()[:8], "big") % 2**31
    assert p.seed == expected == seed_from_key(p.key)
    # Same inputs -> same key and seed, whatever else exists; any changed input -> new seed.
    q = Point("iris", 0.5, 10.0, Scenario("other name"), 3)
    assert q.key == p.key and q.seed == p.seed
    variants = [
        Point("typhoon_h480", 0.5, 10.0, BASE, 3),
        Point("iris", 0.3, 10.0, BASE, 3),
        Point("iris", 0.5, 11.0, BASE, 3),
        Point("iris", 0.5, 10.0, Scenario("b", wind_along_ms=-5.0), 3),
        Point("iris", 0.5, 10.0, Scenario("b", temperature_c=0.0), 3),
        Point("iris", 0.5, 10.0, BASE, 4),
    ]
    assert len({v.seed for v in variants} | {p.seed}) == len(variants) + 1


def test_seed_known_value():
    # Pinned: a change of the key format would silently change every turbulence draw.
    assert seed_from_key("abc") == int("ba7816bf8f01cfea", 16) % 2**31


def test_wind_frame_head_tail_cross():
    head = scenario_from_config("h", {"wind_ms": 5.0, "wind_direction": "head"})
    tail = scenario_from_config("t", {"wind_ms": 5.0, "wind_direction": "tail"})
    cross = scenario_from_config("c", {"wind_ms": 5.0, "wind_direction": "cross"})
    # Northbound track (heading 0): headwind blows towards the south.
    assert wind_enu(head, 0.0) == pytest.approx((0.0, -5.0, 0.0))
    assert wind_enu(tail, 0.0) == pytest.approx((0.0, 5.0, 0.0))
    assert wind_enu(cross, 0.0) == pytest.approx((5.0, 0.0, 0.0))  # from the left (west)
    # Eastbound track: headwind blows towards the west.
    assert wind_enu(head, 90.0) == pytest.approx((-5.0, 0.0, 0.0), abs=1e-12)
    with pytest.raises(ValueError, match="wind_direction"):
        scenario_from_config("x", {"wind_ms": 5.0, "wind_direction": "up"})
    with pytest.raises(ValueError, match="calm"):
        scenario_from_config("x", {"wind_ms": 5.0, "wind_direction": "calm"})


def test_speed_grid_and_wind_scan():
    assert speed_grid({"min_ms": 2.0, "max_ms": 16.0, "step_ms": 1.0}) == [
        float(v) for v in range(2, 17)
    ]
    assert speed_grid([8.0, 4.0]) == [4.0, 8.0]
    with pytest.raises(ValueError):
        speed_grid([4.0, 4.0])
    scan = wind_scan_scenarios({"min_ms": -10, "max_ms": 10, "step_ms": 2.5}, {})
    assert [s.wind_along_ms for s in scan] == [-10, -7.5, -5, -2.5, 0, 2.5, 5, 7.5, 10]
    with pytest.raises(ValueError, match="multiple"):
        wind_scan_scenarios({"min_ms": -10, "max_ms": 10, "step_ms": 3}, {})


def _pts(n: int) -> list[Point]:
    return [Point("iris", 0.5, float(v), BASE, d) for v in range(2, 2 + n) for d in range(3)]


@pytest.mark.parametrize("size", [1, 4, 7, 100])
def test_batches_cover_every_point_once_independent_of_input_order(size):
    pts = _pts(11)
    batches = make_batches(pts, size)
    flat = [p for b in batches.values() for p in b]
    assert sorted(flat) == sorted(pts) and len(flat) == len(set(flat))
    assert all(0 < len(b) <= size for b in batches.values())
    shuffled = pts[:]
    random.Random(1).shuffle(shuffled)
    assert make_batches(shuffled + pts[:5], size) == batches  # order and duplicates irrelevant
    with pytest.raises(ValueError):
        make_batches(pts, 0)


def test_exp3_shares_physically_identical_points():
    cfg = {
        "cases": [{"platform": "iris", "payloads_kg": [0.5]}],
        "speeds": [4.0, 8.0],
        "baseline": "base",
        "scenarios": [
            {
                "name": "base",
                "temperature_c": 25.0,
                "relative_humidity_pct": 50.0,
                "wind_ms": 0.0,
                "wind_direction": "calm",
            },
            {
                "name": "head_5",
                "temperature_c": 25.0,
                "relative_humidity_pct": 50.0,
                "wind_ms": 5.0,
                "wind_direction": "head",
            },
        ],
        "wind_scan": {"min_ms": -5.0, "max_ms": 5.0, "step_ms": 2.5, "speeds": [4.0, 8.0, 12.0]},
    }
    pts = exp3_points(cfg)
    # named: 2 scenarios x 2 speeds; scan: 5 winds x 3 speeds; shared: -5 and 0 at 4, 8 m/s.
    assert len(pts) == 2 * 2 + 5 * 3 - 4
    assert len({p.key for p in pts}) == len(pts)


def test_batch_params_exclude_aggregate_only_keys_but_keep_every_point():
    """Batch jobs' Snakemake params leave out what only the aggregation reads, so changing
    e.g. the parameter Monte Carlo does not rerun missions; the points stay the same."""
    from pathlib import Path

    import yaml

    from sim.experiments.exp23.points import (
        AGGREGATE_ONLY_KEYS,
        batch_config,
        exp3_section,
        points_for,
    )

    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    exp2, exp3 = config["exp2"], exp3_section(config)  # exp3 flies exp2's mission
    for cfg in (exp2, exp3):
        reduced = batch_config(cfg)
        assert not AGGREGATE_ONLY_KEYS & set(reduced)
        assert set(cfg) - set(reduced) <= AGGREGATE_ONLY_KEYS
    assert points_for("exp2", batch_config(exp2)) == points_for("exp2", exp2)
    assert points_for("exp3", batch_config(exp3), batch_config(exp2)) == points_for(
        "exp3", exp3, exp2
    )


def test_parameter_sets_have_their_own_keys_and_batches() -> None:
    from sim.experiments.exp23.points import (
        Point,
        Scenario,
        exp2_points,
        make_batches,
        parameter_sets,
    )

    a = Point("iris", 0.3, 8.0, Scenario("b"), 0, "paper")
    b = Point("iris", 0.3, 8.0, Scenario("b"), 0, "realistic")
    assert a.key != b.key and a.seed != b.seed and "set=realistic" in b.key
    cfg = {
        "cases": [{"platform": "iris", "payloads_kg": [0.3]}],
        "speeds": [4.0, 8.0],
        "environment": {"temperature_c": 25.0, "relative_humidity_pct": 50.0},
        "turbulence": {"sigma_ms": 0.5, "draws": 0, "speeds": [4.0]},
        "parameter_sets": ["paper", "realistic"],
    }
    pts = exp2_points(cfg)
    assert len(pts) == 4 and {p.parameter_set for p in pts} == {"paper", "realistic"}
    batches = make_batches(pts, 3)
    assert set(batches) == {"paper_b000", "realistic_b000"}
    for bid, ps in batches.items():
        assert {p.parameter_set for p in ps} == {bid.split("_b")[0]}  # never mixed
    with pytest.raises(ValueError, match="parameter_sets must be distinct"):
        parameter_sets({"parameter_sets": ["paper", "guess"]})
    assert parameter_sets({}) == ["paper"]


def test_batches_hold_one_platform_and_neighbouring_speeds():
    """Lockstep batches: consecutive runs of the (platform, speed) order, fullest first."""
    pts = _pts(11) + [Point("octocopter", 1.0, float(v), BASE, 0) for v in range(2, 10)]
    batches = list(make_batches(pts, 5).values())
    assert len(pts) % 5 != 0 and [len(b) for b in batches] == [5] * (len(pts) // 5) + [1]
    order = [(p.platform, p.speed_ms) for b in batches for p in b]
    assert order == sorted(order)
    # 33 iris points: six batches of iris alone, then one shared with the octocopter
    assert [len({p.platform for p in b}) for b in batches] == [1] * 6 + [2] + [1] * 2
