"""The validated envelope (sim.analysis.envelope): quantities against closed forms, the
classification of points, serialisation round trips and the clear errors."""

import math

import numpy as np
import pandas as pd
import pytest

from sim.analysis.envelope import (
    QUANTITIES,
    Envelope,
    classify,
    envelope_from_states,
    operating_point,
    operating_points,
)
from sim.physics.aero import tip_speed_from_thrust
from sim.physics.constants import STANDARD_GRAVITY_MS2
from sim.physics.quasi_steady import trim_power
from sim.vehicle.spec import load_platform

M100 = load_platform("m100_rodrigues")
ENV = Envelope(
    "m100_rodrigues",
    {"airspeed_ms": (0.0, 11.0), "advance_ratio": (0.0, 0.14),
     "disc_loading_n_m2": (100.0, 130.0), "wind_ms": (0.0, 8.0)},
    vehicles=("m100",),
    source="test",
)  # fmt: skip


def test_vehicle_quantities_are_closed_forms():
    p = operating_point(M100, 0.5, 0.0)
    w = (M100.mass_kg + 0.5) * STANDARD_GRAVITY_MS2
    assert p["disc_loading_n_m2"] == pytest.approx(w / M100.disc_area_m2, rel=1e-12)
    assert p["hover_thrust_share"] == pytest.approx(w / M100.max_total_thrust_n, rel=1e-12)
    assert p["payload_fraction"] == pytest.approx(0.5 / (M100.mass_kg + 0.5), rel=1e-12)
    assert p["advance_ratio"] == 0.0


def test_advance_ratio_is_the_trim_rotor_state():
    v = 10.0
    t = trim_power(M100, 0.25, v, rho=1.225)
    tip = tip_speed_from_thrust(
        t.thrust_per_rotor_n, 1.225, M100.disc_area_per_rotor_m2, M100.rotor.thrust_coefficient
    )
    mu = operating_point(M100, 0.25, v, rho=1.225)["advance_ratio"]
    # in level trim the in-plane airspeed is V cos(tilt)
    assert mu == pytest.approx(v * math.cos(t.tilt_rad) / tip, rel=1e-9)
    # elementwise: a batch gives the same numbers as single points
    batch = operating_points(M100, [0.25, 0.0], [v, 4.0])
    assert batch["advance_ratio"].iloc[0] == pytest.approx(mu, rel=1e-12)


def test_classify_inside_above_below_and_transfer():
    inside = classify(ENV, {"airspeed_ms": 2.0, "disc_loading_n_m2": 120.0}, "m100")
    assert inside.kind == "inside" and inside.detail() == ""
    fast = classify(ENV, {"airspeed_ms": 16.5, "disc_loading_n_m2": 90.0}, "m100_rodrigues")
    assert fast.kind == "extrapolated"
    assert fast.outside == ("airspeed_ms", "disc_loading_n_m2")
    assert fast.excursions[0].ratio == pytest.approx(1.5)
    assert "airspeed 16.5 m/s > 11 (x1.50)" in fast.detail()
    assert "disc loading 90 N/m^2 < 100 (x0.90)" in fast.detail()
    other = classify(ENV, {"airspeed_ms": 5.0}, "iris")
    assert other.kind == "extrapolated" and other.outside == ("vehicle",)
    assert other.as_columns()["evidence_detail"] == "transferred from m100_rodrigues"
    # airspeed and wind are bounded above only: hover and calm air are the data's own ends
    assert classify(ENV, {"airspeed_ms": 0.0, "wind_ms": 0.0}).kind == "inside"
    # NaN (a failed trim) is not evidence either way
    assert classify(ENV, {"airspeed_ms": math.nan}).kind == "inside"


def test_round_trips():
    assert Envelope.from_frame(ENV.to_frame()) == ENV
    assert Envelope.from_mapping(ENV.to_mapping()) == ENV
    assert ENV.family == ("m100_rodrigues", "m100")


@pytest.mark.parametrize(
    ("ranges", "match"),
    [
        ({"speed": (0.0, 1.0)}, "unknown quantities"),
        ({"airspeed_ms": (2.0, 1.0)}, "min <= max"),
        ({"airspeed_ms": (0.0, math.nan)}, "finite"),
    ],
)
def test_bad_envelopes_are_named(ranges, match):
    with pytest.raises(ValueError, match=match):
        Envelope("x", ranges)


def test_bad_mappings_and_tables_are_named():
    with pytest.raises(ValueError, match="'vehicle'"):
        Envelope.from_mapping({"quantities": {}})
    with pytest.raises(ValueError, match=r"quantities\.airspeed_ms"):
        Envelope.from_mapping({"vehicle": "x", "quantities": {"airspeed_ms": {"min": 0}}})
    with pytest.raises(ValueError, match="missing columns"):
        Envelope.from_frame(pd.DataFrame({"quantity": ["airspeed_ms"]}))


def _states(n=6):
    rng = np.random.default_rng(1)
    v = np.array([4.0, 4.2, 8.0, 8.1, 0.0, 0.1])[:n]
    return pd.DataFrame({
        "flight": [1, 1, 2, 2, 3, 3][:n], "payload_kg": [0.0, 0.0, 0.5, 0.5, 0.25, 0.25][:n],
        "rho": 1.2, "vax": v, "vay": 0.0, "vaz": 0.0,
        "ax": rng.normal(0, 0.01, n), "ay": 0.0, "az": 0.0,
        "steady": [True, True, True, True, False, False][:n], "leg": [0, 0, 0, 0, -1, -1][:n],
    })  # fmt: skip


def test_envelope_from_states_ranges_legs_and_flights():
    env = envelope_from_states(M100, _states(), {1: 2.0, 2: 6.5, 3: 1.0}, "unit test", ("m100",))
    # two steady legs, means 4.1 and 8.05 m/s: the bound is their 95th percentile
    assert env.ranges["airspeed_ms"] == pytest.approx((0.0, 4.1 + 0.95 * (8.05 - 4.1)))
    assert env.observed["airspeed_ms"] == pytest.approx((4.1, 8.05))
    full = envelope_from_states(M100, _states(), {1: 2.0, 2: 6.5, 3: 1.0}, "x", upper_quantile=1)
    assert full.ranges["airspeed_ms"] == pytest.approx((0.0, 8.05))
    lo, hi = env.ranges["payload_fraction"]
    assert lo == 0.0 and hi == pytest.approx(0.5 / (M100.mass_kg + 0.5))
    w = (M100.mass_kg + np.array([0.0, 0.5])) * STANDARD_GRAVITY_MS2
    assert env.ranges["disc_loading_n_m2"] == pytest.approx(tuple(w / M100.disc_area_m2))
    assert env.ranges["wind_ms"] == pytest.approx((0.0, 6.05))  # 95th percentile of 1, 2, 6.5
    assert 0.05 < env.ranges["advance_ratio"][1] < 0.12
    assert env.counts["airspeed_ms"] == 2  # two steady legs
    assert set(env.ranges) == set(QUANTITIES)


def test_envelope_from_states_errors():
    with pytest.raises(ValueError, match=r"lack column\(s\) \['flight'\]"):
        envelope_from_states(M100, _states().drop(columns="flight"), {}, "x")
    with pytest.raises(ValueError, match="no states"):
        envelope_from_states(M100, _states().iloc[:0], {}, "x")
