"""The paper's flight set (sim.experiments.exp1.paper_set) on the real fixture flights 171 (route),
215 (ground test) and 221 (hover test)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from sim.data.prepare import PrepParams, prepare_dataset
from sim.experiments.exp1.calibration import Calibration, apply_calibration
from sim.experiments.exp1.paper_set import (
    paper_counts,
    paper_set_frame,
    predict_ground_flight,
    predict_hover_flight,
)
from sim.experiments.exp1.replay import ReplayParams, flight_environment
from sim.physics.quasi_steady import trim_power
from sim.vehicle.spec import load_platform

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "rodrigues"
CFG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
REPLAY = ReplayParams.from_config(CFG["exp1"]["replay"], CFG["data"]["phases"])
SPEC = load_platform("m100_rodrigues")
CAL = Calibration(
    rotor_factor=1.05, rotor_drag_coefficient=0.9, drag_area_m2=0.05, avionics_power_w=20.0,
    interference=2.0, ground_power_w=85.0, idle_power_w=1.2, physics="advance_ratio",
)  # fmt: skip


@pytest.fixture(scope="module")
def data() -> tuple[pd.DataFrame, pd.DataFrame]:
    return prepare_dataset(
        FIXTURES / "parameters.csv",
        FIXTURES / "flights.zip",
        PrepParams.from_config(CFG["data"]),
        progress=False,
    )


def _flight(data, fid: int) -> tuple[pd.DataFrame, dict]:
    samples, summary = data
    g = samples[samples["flight"] == fid].sort_values("t_s")
    return g, summary.set_index("flight", drop=False).loc[fid].to_dict()


def test_ground_flight_is_phase_power_times_logged_time(data) -> None:
    _, row = _flight(data, 215)
    e = predict_ground_flight(row, CAL)
    want = (85.0 * row["ground_duration_s"] + 1.2 * row["idle_duration_s"]) / 3600.0
    assert e == pytest.approx(want, rel=1e-12)
    assert predict_ground_flight(row, replace(CAL, ground_power_w=0.0, idle_power_w=0.0)) == 0.0


def test_hover_flight_matches_the_trim_hover_power(data) -> None:
    """In calm air the measured states of flight 221 are a near-steady hover, so the prediction
    is close to the trim power at zero airspeed x the logged airborne time (the states add the
    small accelerations and vertical speeds of the real hover)."""
    g, row = _flight(data, 221)
    env = flight_environment(g, row, REPLAY, wind=False)
    e = predict_hover_flight(g, row, SPEC, CAL, env, 2.0)
    trim = trim_power(apply_calibration(SPEC, CAL), 0.0, 0.0, env, height_m=3.0)
    want = trim.electrical_power_w * row["airborne_duration_s"] / 3600.0
    assert e == pytest.approx(want, rel=0.03)
    # and the real hover used about that: the calibration is plausible, not fitted here
    assert e == pytest.approx(row["energy_wh"], rel=0.15)


def test_hover_prediction_scales_with_the_avionics_load(data) -> None:
    g, row = _flight(data, 221)
    env = flight_environment(g, row, REPLAY, wind=False)
    lo = predict_hover_flight(g, row, SPEC, CAL, env, 2.0)
    hi = predict_hover_flight(g, row, SPEC, replace(CAL, avionics_power_w=30.0), env, 2.0)
    assert hi - lo == pytest.approx(10.0 * row["airborne_duration_s"] / 3600.0, rel=1e-6)


def test_wrong_kind_is_refused(data) -> None:
    g, hover = _flight(data, 221)
    _, ground = _flight(data, 215)
    with pytest.raises(ValueError, match="is not 'ground'"):
        predict_ground_flight(hover, CAL)
    env = flight_environment(g, hover, REPLAY, wind=False)
    with pytest.raises(ValueError, match="is not 'hover'"):
        predict_hover_flight(g, ground, SPEC, CAL, env, 2.0)
    with pytest.raises(ValueError, match="no airborne time"):
        predict_hover_flight(g, {**hover, "airborne_duration_s": math.nan}, SPEC, CAL, env, 2.0)


def test_counts_and_frame_on_the_fixture_summary(data) -> None:
    _, summary = data
    c = paper_counts(summary, {"0": 3, "250": 0})
    r0 = c.set_index("payload_g").loc[0]
    assert (r0["route"], r0["hover"], r0["ground"], r0["total"]) == (1, 1, 1, 3)
    assert bool(r0["matches"]) and bool(c.set_index("payload_g").loc[250, "matches"])
    route = pd.DataFrame({"flight": [171], "energy_sim_wh": [20.0]})
    static = pd.DataFrame({"flight": [215, 221], "energy_sim_wh": [0.1, 16.0]})
    f = paper_set_frame(route, static, summary)
    assert f["flight"].tolist() == [171, 215, 221]
    real = summary.set_index("flight").loc[[171, 215, 221], "energy_wh"].to_numpy()
    np.testing.assert_allclose(f["error_pct"], 100 * (np.array([20.0, 0.1, 16.0]) / real - 1))


def test_peer_table_states_what_the_equations_are_compared_with() -> None:
    """Eqs. (3)-(9) give cruise energy: the peer table has them against whole flights (as the
    paper), with the replay's simulated non-cruise energy added, and against the measured cruise
    energy, each MAPE recomputed here from its definition."""
    from sim.experiments.exp1.experiment import (
        PAPER_EQ,
        PAPER_EQ_CRUISE,
        PAPER_EQ_FULL,
        paper_model_predictions,
        peer_comparison,
    )
    from sim.models.paper import paper_params
    from sim.models.peers import Vehicle

    rng = np.random.default_rng(3)
    n = 12
    summary = pd.DataFrame(
        {
            "flight": np.arange(n),
            "payload_g": np.repeat([0, 250, 500], 4),
            "speed_ms": np.tile([4.0, 6.0, 8.0, 10.0], 3),
            "altitude_m": 25.0,
            "path_length_m": rng.uniform(800, 1200, n),
            "energy_wh": rng.uniform(15, 30, n),
            "cruise_energy_wh": rng.uniform(7, 15, n),
        }
    )
    folds = pd.DataFrame({"flight": np.arange(n), "fold": np.arange(n) % 2})
    sim_total = summary["energy_wh"].to_numpy() * 1.01
    sim_cruise = summary["cruise_energy_wh"].to_numpy() * 0.98
    validation = pd.DataFrame(
        {"flight": np.arange(n), "energy_sim_wh": sim_total, "sim_cruise_wh": sim_cruise}
    )
    floor = {"primary": {"n_used": n, "mape_pct": 2.0, "per_payload_g": {}}}
    table, _ = peer_comparison(
        summary, folds, validation, paper_params("m100"), Vehicle.from_spec("m100"), floor
    )
    t = table.set_index("model")["mape_all_pct"]
    eq = paper_model_predictions(summary, paper_params("m100"))
    real, cruise = summary["energy_wh"].to_numpy(), summary["cruise_energy_wh"].to_numpy()

    def mape(r, p):
        return 100 * np.mean(np.abs((p - r) / r))

    assert t[PAPER_EQ] == pytest.approx(mape(real, eq))
    assert t[PAPER_EQ_FULL] == pytest.approx(mape(real, eq + sim_total - sim_cruise))
    assert t[PAPER_EQ_CRUISE] == pytest.approx(mape(cruise, eq))
