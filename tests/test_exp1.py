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
from sim.experiments.exp1.autopilot import fit_autopilot
from sim.experiments.exp1.calibration import (
    Calibration,
    apply_calibration,
    figure_of_merit,
    fit_calibration,
)
from sim.experiments.exp1.experiment import (
    assign_folds,
    batch_flights,
    fit_fold,
    select_flights,
    simulate_flights,
    validation_table,
)
from sim.experiments.exp1.replay import ReplayParams, build_plan, build_replay, flight_seed
from sim.experiments.exp1.states import measured_states, state_model
from sim.logs.rodrigues import from_rodrigues
from sim.vehicle.spec import load_platform

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "rodrigues"
CFG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
REPLAY = ReplayParams.from_config(CFG["exp1"]["replay"], CFG["data"]["phases"])
PHASES = PhaseParams.from_mapping(CFG["data"]["phases"])
SPEC = load_platform("m100_rodrigues")
FIT = CFG["exp1"]["fit"]
# A plausible calibration (the order of magnitude the full run fits); only an input here.
CAL = Calibration(
    rotor_factor=1.05,
    rotor_drag_coefficient=0.95,
    drag_area_m2=0.05,
    package_drag_area_m2=0.002,
    avionics_power_w=30.0,
    interference=0.5,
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
def test_apply_calibration_sets_efficiencies_not_mass() -> None:
    s = apply_calibration(SPEC, CAL, payload_kg=0.5)
    assert s.mass_kg == SPEC.mass_kg  # mass comes from the platform file, never fitted
    assert s.drag_coefficient * s.frontal_area_m2 == pytest.approx(0.05 + 0.002)
    assert apply_calibration(
        SPEC, CAL, 0.0
    ).drag_coefficient * SPEC.frontal_area_m2 == pytest.approx(0.05)
    assert s.rotor.induced_power_factor == SPEC.rotor.induced_power_factor * 1.05
    assert s.rotor.blade_cd0 == SPEC.rotor.blade_cd0 * 1.05
    assert s.rotor.rotor_drag_coefficient == 0.95 and s.rotor.wake_interference == 0.5
    assert s.avionics_power_w == 30.0
    alt = apply_calibration(SPEC, replace(CAL, physics="advance_ratio", interference=2.0))
    assert alt.rotor.induced_mu_slope == 2.0 and alt.rotor.wake_interference == 0.0
    none = apply_calibration(SPEC, replace(CAL, physics="none"))
    assert none.rotor.induced_mu_slope == 0.0 and none.rotor.wake_interference == 0.0
    # the rotor factor divides the hover figure of merit
    assert figure_of_merit(s) == pytest.approx(figure_of_merit(SPEC) / 1.05, rel=1e-9)
    with pytest.raises(ValueError, match="must be >= 0"):
        Calibration(drag_area_m2=0.05, rotor_drag_coefficient=-1.0)
    with pytest.raises(ValueError, match="physics must be one of"):
        Calibration(drag_area_m2=0.05, physics="magic")


def test_state_model_hover_matches_trim() -> None:
    """At rest in still air the state model is the trim hover power of the same physics."""
    from sim.physics.quasi_steady import trim_power

    st = pd.DataFrame(
        {"payload_kg": [0.0], "rho": [1.2], "vax": [0.0], "vay": [0.0], "vaz": [0.0],
         "ax": [0.0], "ay": [0.0], "az": [0.0], "nose_x": [1.0], "nose_y": [0.0]}
    )  # fmt: skip
    p, _ = state_model(SPEC, st)
    assert p[0] == pytest.approx(trim_power(SPEC, 0.0, 0.0, rho=1.2).electrical_power_w, rel=1e-9)


def test_measured_tilt_of_flight_171_is_the_drag_it_flies_against(fixture_data) -> None:
    g, row = _flight(fixture_data, 171)
    rep = build_replay(g, row, REPLAY)
    st = measured_states(from_rodrigues(g), 0.0, rep.environment, grid_s=2.0)
    steady = st[st["steady"]]
    assert len(steady) >= 3 and set(steady["phase"]) == {"cruise"}  # short legs at 12 m/s
    # 12 m/s programmed: the M100 leans ~10-16 deg into the airflow (tan 0.18-0.29)
    assert 0.15 < steady["tilt_along"].median() < 0.32
    _, tilt = state_model(apply_calibration(SPEC, CAL), steady, 0.0)
    assert np.median(tilt) == pytest.approx(steady["tilt_along"].median(), abs=0.05)


def test_calibration_recovers_known_parameters(fixture_data) -> None:
    """Synthetic powers and tilts from known parameters on real flight-171 states, three
    payloads and two speed scalings: the fit recovers the parameters within their errors."""
    g, row = _flight(fixture_data, 171)
    rep = build_replay(g, row, REPLAY)
    base = measured_states(from_rodrigues(g), 0.0, rep.environment, grid_s=2.0)
    frames = []
    for k, (pay, scale) in enumerate((p, s) for p in (0.0, 0.25, 0.5) for s in (0.6, 1.0)):
        st = base.copy().assign(payload_kg=pay, flight=k)
        for c in ("vax", "vay", "ax", "ay"):
            st[c] *= scale
        frames.append(st)
    st = pd.concat(frames, ignore_index=True)
    truth = replace(CAL, ground_power_w=0.0, idle_power_w=0.0)
    p, t = state_model(apply_calibration(SPEC, truth), st, truth.package_drag_area_m2)
    st["power_w"], st["tilt_along"] = p, t
    fit = fit_calibration(SPEC, st, {**FIT, "priors": {}}, "wake")
    assert fit.info["power_rms_pct"] < 0.05
    for k in ("rotor_factor", "rotor_drag_coefficient", "drag_area_m2", "interference"):
        assert getattr(fit.calibration, k) == pytest.approx(getattr(truth, k), rel=0.03), k
    assert fit.correlation.shape == (6, 6) and set(fit.se) == set(fit.correlation.index)
    # bounds: a figure of merit outside 0.45-0.8 is out of reach of the rotor factor
    bad = st.assign(power_w=st["power_w"] * 1.8)
    worse = fit_calibration(SPEC, bad, {**FIT, "priors": {}}, "wake")
    assert "rotor_factor" in worse.at_bound or worse.info["figure_of_merit"] >= 0.45 - 1e-9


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
    assert fit.autopilot is not None and fit.autopilot.n_flights == len(fit.train_flights)
    assert seen and not (set(seen) & test)
    assert ground_seen and not (set(ground_seen) & test)
    assert not (set(fit.train_flights) & test)
    assert set(fit.train_flights) | test == set(folds["flight"])


# ------------------------------------------------------------------------------ end to end
def test_end_to_end_replay_of_flight_171(fixture_data) -> None:
    samples, summary = fixture_data
    reps = experiment.build_replays(samples, summary, [171], REPLAY)
    sims = simulate_flights(SPEC, CAL, reps, PHASES, {171: 12.0})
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
    again = simulate_flights(SPEC, CAL, reps, PHASES, {171: 12.0})
    pd.testing.assert_frame_equal(sims.drop(columns="wall_s"), again.drop(columns="wall_s"))


def test_replay_temperature_from_the_climate_model(fixture_data) -> None:
    g, row = _flight(fixture_data, 171)
    rep = build_replay(g, {**row.to_dict(), "date": "2019-06-11", "local_time": "15:00"}, REPLAY)
    assert rep.environment.temperature_c == pytest.approx(26.3)  # June mean daily maximum
    rep = build_replay(g, {**row.to_dict(), "date": "2019-06-11", "local_time": "06:00"}, REPLAY)
    assert rep.environment.temperature_c == pytest.approx(14.0)  # June mean daily minimum


def test_plan_of_flight_171_knows_no_logged_timing(fixture_data) -> None:
    g, row = _flight(fixture_data, 171)
    fake = pd.DataFrame(
        {"altitude_m": [25.0, 50.0, 100.0], "speed_ms": [12.0, 12.0, 12.0],
         "takeoff_duration_s": [11.6, 19.9, 36.6], "landing_duration_s": [21.4, 31.0, 50.0],
         "hover_start_duration_s": 7.0, "hover_end_duration_s": 4.0, "ground_duration_s": 3.7,
         "idle_duration_s": 36.0}
    )  # fmt: skip
    ap = fit_autopilot(fake, pd.Series([1.6]))
    plan = build_plan(g, row, ap, REPLAY)
    calm = build_plan(g, row, ap, REPLAY, with_wind=False)
    m = plan.mission
    assert plan.mode == "plan" and m.altitudes_m == (25.0,) * len(m.altitudes_m)  # programmed
    assert m.corner_hold_s == pytest.approx(1.6)
    assert plan.ground_s == pytest.approx(3.7) and plan.idle_s == pytest.approx(36.0)
    assert calm.environment.wind_enu_ms == (0.0, 0.0, 0.0)
    assert plan.environment.wind_enu_ms[:2] == (row["wind_east_ms"], row["wind_north_ms"])
    # the same plan whatever the log's durations say: change them, nothing moves
    g2 = g.copy()
    g2.loc[g2["phase"] == "hover_start", "phase"] = "cruise"
    assert build_plan(g2, row, ap, REPLAY).mission.hover_start_s == pytest.approx(m.hover_start_s)
    replay = build_replay(g, row, REPLAY)
    assert replay.mission.hover_start_s != pytest.approx(m.hover_start_s)


def test_build_replays_modes(fixture_data) -> None:
    samples, summary = fixture_data
    with pytest.raises(ValueError, match="mode must be one of"):
        experiment.build_replays(samples, summary, [171], REPLAY, mode="guess")
    with pytest.raises(ValueError, match="needs the autopilot"):
        experiment.build_replays(samples, summary, [171], REPLAY, mode="plan")
