"""Experiment 1 library: replays of real flights, calibration, folds, end-to-end on flight 171."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

import sim.experiments.exp1.experiment as experiment
from sim.data.phases import PhaseParams
from sim.data.prepare import PrepParams, prepare_dataset
from sim.experiments.exp1.calibration import (
    AIRBORNE_PARAMS,
    Calibration,
    apply_calibration,
    fit_calibration,
    measured_states,
    state_power,
)
from sim.experiments.exp1.experiment import (
    assign_folds,
    batch_flights,
    fit_fold,
    select_flights,
    simulate_flights,
    validation_table,
)
from sim.experiments.exp1.replay import ReplayParams, build_replay, flight_seed
from sim.vehicle.spec import load_platform

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "rodrigues"
CFG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
REPLAY = ReplayParams.from_config(CFG["exp1"]["replay"], CFG["data"]["phases"])
PHASES = PhaseParams.from_mapping(CFG["data"]["phases"])
SPEC = load_platform("m100")
# A plausible calibration (the order of magnitude the full run fits); only an input here.
CAL = Calibration(
    extra_mass_kg=1.6,
    rotor_factor=1.0,
    cda_factor=2.5,
    payload_cda_m2_per_kg=0.04,
    ground_power_w=85.0,
    idle_power_w=0.5,
)


@pytest.fixture(scope="module")
def fixture_data() -> tuple[pd.DataFrame, pd.DataFrame]:
    samples, summary = prepare_dataset(
        FIXTURES / "parameters.csv",
        FIXTURES / "flights.zip",
        PrepParams.from_config(CFG["data"]),
        progress=False,
    )
    return samples, summary


def _flight(data, fid: int) -> tuple[pd.DataFrame, pd.Series]:
    samples, summary = data
    g = samples[samples["flight"] == fid].sort_values("t_s")
    return g, summary.set_index("flight", drop=False).loc[fid]


# ---------------------------------------------------------------------------------- replay
def test_replay_of_flight_171_follows_its_log(fixture_data) -> None:
    g, row = _flight(fixture_data, 171)
    rep = build_replay(g, row, REPLAY)
    m = rep.mission
    # R1 triangle: take-off point, two or three corners, landing point
    assert 4 <= len(m.waypoints_enu_m) <= 6
    assert m.cruise_speed_ms == 12.0
    first = g[g["phase"] == "takeoff"].iloc[0]
    assert math.dist(m.waypoints_enu_m[0], (first["east_m"], first["north_m"])) < 1.0
    assert all(20.0 < a < 28.0 for a in m.altitudes_m)  # programmed 25 m, GPS heights
    # the M100's own vertical speeds (flight 171: ~2.8 m/s median climb, ~1.05 m/s descent)
    assert 1.5 < m.climb_speed_ms < 3.5
    assert 0.8 < m.descent_speed_ms < 1.5
    assert rep.environment.wind_enu_ms[:2] == (row["wind_east_ms"], row["wind_north_ms"])
    assert rep.payload_kg == 0.0
    assert rep.ground_s == row["ground_duration_s"] and rep.idle_s == row["idle_duration_s"]
    # compiled schedule (take-off to touchdown) + land detection = the logged airborne time
    traj = m.build(0.1)
    airborne = traj.end_time - m.idle_after_s + 0.5
    assert airborne == pytest.approx(row["airborne_duration_s"], abs=3.0)
    assert rep.seed == flight_seed(171) and flight_seed(171) != flight_seed(172)


def test_replay_refuses_flights_without_takeoff(fixture_data) -> None:
    g, row = _flight(fixture_data, 221)  # hover test: the log starts airborne
    with pytest.raises(ValueError, match="no takeoff"):
        build_replay(g, row, REPLAY)


def test_replay_params_reject_unknown_keys() -> None:
    with pytest.raises(ValueError, match=r"unknown exp1\.replay"):
        ReplayParams.from_mapping({"tolerance_m": 5.0, "typo_m": 1.0})


# ----------------------------------------------------------------------------- calibration
def test_apply_calibration_neutral_and_payload_drag() -> None:
    same = apply_calibration(SPEC, Calibration())
    assert same.mass_kg == SPEC.mass_kg and same.rotor == SPEC.rotor
    assert same.drag_coefficient == pytest.approx(SPEC.drag_coefficient)
    cal = replace(CAL, payload_cda_m2_per_kg=0.05)
    s = apply_calibration(SPEC, cal, payload_kg=0.5, max_hover_thrust_share=0.85)
    cda = SPEC.drag_coefficient * SPEC.frontal_area_m2 * cal.cda_factor + 0.05 * 0.5
    assert s.drag_coefficient * s.frontal_area_m2 == pytest.approx(cda)
    assert s.mass_kg == pytest.approx(SPEC.mass_kg + 1.6)
    assert s.rotor.induced_power_factor == SPEC.rotor.induced_power_factor * cal.rotor_factor
    assert s.max_hover_thrust_share == 0.85
    with pytest.raises(ValueError):
        Calibration(cda_factor=-1.0)


def test_state_power_hover_matches_power_chain_trim() -> None:
    """At rest in still air the state model is the trim hover power of the same physics."""
    from sim.physics.quasi_steady import trim_power

    st = pd.DataFrame(
        {"payload_kg": [0.0], "rho": [1.2], "vax": [0.0], "vay": [0.0], "vaz": [0.0],
         "ax": [0.0], "ay": [0.0], "az": [0.0]}
    )  # fmt: skip
    p = state_power(SPEC, st)[0]
    assert p == pytest.approx(trim_power(SPEC, 0.0, 0.0, rho=1.2).electrical_power_w, rel=1e-9)


def test_calibration_recovers_known_parameters(fixture_data) -> None:
    """Synthetic powers from known parameters on real flight-171 states, three payloads and
    two speed scalings: the least-squares fit recovers the parameters."""
    g, row = _flight(fixture_data, 171)
    rep = build_replay(g, row, REPLAY)
    base = measured_states(g, 0.0, rep.environment, grid_s=2.0)
    frames = []
    for pay in (0.0, 0.25, 0.5):
        for scale in (0.5, 1.0):
            st = base.copy()
            st["payload_kg"] = pay
            for c in ("vax", "vay", "ax", "ay"):
                st[c] *= scale
            frames.append(st)
    st = pd.concat(frames, ignore_index=True)
    truth = Calibration(extra_mass_kg=1.2, rotor_factor=1.1, cda_factor=2.0,
                        payload_cda_m2_per_kg=0.08)  # fmt: skip
    st["power_w"] = state_power(apply_calibration(SPEC, truth), st, truth.payload_cda_m2_per_kg)
    bounds = {k: tuple(CFG["exp1"]["fit"]["bounds"][k]) for k in AIRBORNE_PARAMS}
    cal, info = fit_calibration(SPEC, st, bounds, CFG["exp1"]["fit"]["x0"])
    assert info["rmse_w"] < 0.05
    for k in AIRBORNE_PARAMS:
        assert getattr(cal, k) == pytest.approx(getattr(truth, k), rel=0.02), k


# ----------------------------------------------------------------------------------- folds
def _fake_fleet(fixture_data, n: int = 8) -> tuple[pd.DataFrame, pd.DataFrame]:
    """n copies of flight 171 with distinct ids and conditions (for fold bookkeeping)."""
    g, row = _flight(fixture_data, 171)
    samples, rows = [], []
    for i in range(n):
        fid = 1000 + i
        s = g.copy()
        s["flight"] = fid
        samples.append(s)
        r = row.copy()
        r["flight"] = fid
        r["payload_g"] = (0, 250)[i % 2]
        r["altitude_text"] = ("25", "50")[(i // 2) % 2]
        r["speed_ms"] = (12, 10)[(i // 4) % 2]
        rows.append(r)
    return pd.concat(samples, ignore_index=True), pd.DataFrame(rows).reset_index(drop=True)


def test_folds_group_conditions_and_batches_partition(fixture_data) -> None:
    _, summary = _fake_fleet(fixture_data)
    sel = select_flights(summary, CFG["data"]["floor"]["exclude_flags"])
    folds = assign_folds(sel, 2, 0)
    for _, grp in folds.groupby("group"):
        assert grp["fold"].nunique() == 1  # a condition never straddles train and test
    for f in range(2):
        got = sorted(batch_flights(folds, f, 0, 2) + batch_flights(folds, f, 1, 2))
        assert got == sorted(folds.loc[folds["fold"] == f, "flight"])
    with pytest.raises(ValueError, match="not eligible"):
        select_flights(summary, [], flights=[1, 1000])
    with pytest.raises(ValueError, match="exceeds"):
        assign_folds(sel, 9, 0)


def test_fit_fold_uses_training_flights_only(fixture_data, monkeypatch) -> None:
    samples, summary = _fake_fleet(fixture_data)
    folds = assign_folds(select_flights(summary, []), 2, 0)
    seen: list[int] = []
    real_states = experiment.measured_states

    def spy(g, *a, **kw):
        seen.extend(np.unique(g["flight"]).tolist())
        return real_states(g, *a, **kw)

    monkeypatch.setattr(experiment, "measured_states", spy)
    ground_seen: list[int] = []
    real_ground = experiment.fit_ground_powers

    def spy_ground(rows):
        ground_seen.extend(rows["flight"].tolist())
        return real_ground(rows)

    monkeypatch.setattr(experiment, "fit_ground_powers", spy_ground)
    test = set(folds.loc[folds["fold"] == 0, "flight"])
    fit = fit_fold(SPEC, samples, summary, folds, 0, REPLAY, CFG["exp1"]["fit"])
    assert seen and not (set(seen) & test)
    assert ground_seen and not (set(ground_seen) & test)
    assert not (set(fit.train_flights) & test)
    assert set(fit.train_flights) | test == set(folds["flight"])


# ------------------------------------------------------------------------------ end to end
def test_end_to_end_replay_of_flight_171(fixture_data) -> None:
    samples, summary = fixture_data
    reps = experiment.build_replays(samples, summary, [171], REPLAY)
    sims = simulate_flights(SPEC, CAL, reps, PHASES, {171: 12.0}, 0.85)
    assert bool(sims.loc[0, "sim_success"]), sims.loc[0, "sim_reason"]
    folds = pd.DataFrame({"flight": [171], "fold": [0], "group": ["x"]})
    v = validation_table(summary, folds, sims)
    row = v.iloc[0]
    real = summary.set_index("flight").loc[171]
    # the flight's timing is reproduced and the energy is in the right range
    assert row["sim_airborne_s"] == pytest.approx(real["airborne_duration_s"], abs=3.0)
    assert abs(row["error_pct"]) < 15.0
    assert row["energy_sim_wh"] == pytest.approx(
        row["sim_airborne_wh"] + (85.0 * reps[171][0].ground_s + 0.5 * reps[171][0].idle_s) / 3600
    )
    for ph in ("takeoff", "cruise", "landing"):
        assert row[f"sim_{ph}_wh"] > 0 and row[f"real_{ph}_wh"] > 0
    again = simulate_flights(SPEC, CAL, reps, PHASES, {171: 12.0}, 0.85)
    pd.testing.assert_frame_equal(sims.drop(columns="wall_s"), again.drop(columns="wall_s"))


def test_replay_temperature_of_the_flight_month(fixture_data) -> None:
    p = ReplayParams.from_mapping({**CFG["exp1"]["replay"], "monthly_temperature_c": {5: 11.0}})
    assert p.temperature_for("2019-05-06") == 11.0
    assert p.temperature_for("2019-12-01") == p.temperature_c  # month not in the table
    assert p.temperature_for("not a date") == p.temperature_c
    g, row = _flight(fixture_data, 171)
    rep = build_replay(g, {**row.to_dict(), "date": "2019-05-06"}, p)
    assert rep.environment.temperature_c == 11.0
