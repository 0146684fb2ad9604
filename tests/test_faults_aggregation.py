"""Fault matrix, case 2b: one infeasible point never breaks the Experiment 2/3 aggregation.

The closed-loop rows are synthetic (quasi-steady energies of the same physics), so the tests
run in a second; the tables are computed by the real aggregation code and checked against the
declared table schemas.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from sim.experiments.exp23.exp2 import exp2_tables
from sim.experiments.exp23.exp3 import exp3_tables
from sim.experiments.exp23.points import exp2_points, exp3_points, seed_from_key
from sim.experiments.exp23.run import ROW_COLUMNS
from sim.flight.status import ExitStatus
from sim.physics.atmosphere import Environment, moist_air_density
from sim.physics.quasi_steady import trim_power
from sim.tables import validate
from sim.vehicle.spec import load_platform

FIXTURE_ENVELOPE = Path(__file__).parent / "fixtures/report/results/exp1/envelope.csv"
MISSION = {"distance_m": 1000.0, "altitude_m": 20.0, "heading_deg": 0.0}
SPEEDS = [4.0, 6.0, 8.0, 10.0, 12.0, 14.0]
PAPER = {
    "table4_ref": "ref",
    "table4": {"iris": {"v_opt_ms": 9.0, "e_min_wh": [30.0, 36.0]}},
    "table3_ref": "ref",
    "table3": {},
    "densities": {},
}


def _exp2_cfg() -> dict:
    return {
        "batch_size": 4,
        "mission": MISSION,
        "environment": {"temperature_c": 25.0, "relative_humidity_pct": 50.0},
        "cases": [{"platform": "iris", "payloads_kg": [0.5]}],
        "speeds": SPEEDS,
        "capacity_factor": 10.0,
        "turbulence": {"sigma_ms": 0.75, "draws": 1, "speeds": [4.0, 14.0]},
        "extended": {"max_speed_ms": 60.0, "step_ms": 0.5},
        "parameter_mc": {
            "draws": 20,
            "seed": 1,
            "relative_sigma": {
                "sim": {"drag_coefficient": 0.1},
                "paper": {"drag_coefficient": 0.1},
            },
        },
    }


def _exp3_cfg() -> dict:
    scn = {"temperature_c": 25.0, "relative_humidity_pct": 50.0}
    return {
        "batch_size": 4,
        "mission": MISSION,
        "capacity_factor": 10.0,
        "cases": [{"platform": "iris", "payloads_kg": [0.5]}],
        "speeds": SPEEDS,
        "baseline": "baseline",
        "scenarios": [
            {"name": "baseline", **scn, "wind_ms": 0.0, "wind_direction": "calm"},
            {"name": "head_5", **scn, "wind_ms": 5.0, "wind_direction": "head"},
        ],
        "wind_scan": {"min_ms": -5.0, "max_ms": 0.0, "step_ms": 5.0, "speeds": SPEEDS},
    }


def _row(p) -> dict:
    """A plausible closed-loop row: trim power over the cruise plus 2 Wh for the rest."""
    s = p.scenario
    env = Environment(temperature_c=s.temperature_c, relative_humidity_pct=s.relative_humidity_pct)
    v_air = abs(p.speed_ms - s.wind_along_ms)
    power = trim_power(load_platform(p.platform), p.payload_kg, v_air, env=env).electrical_power_w
    t_cruise = MISSION["distance_m"] / p.speed_ms
    e_cruise = power * t_cruise / 3600.0 * (1.0 + 0.001 * p.draw)
    nan = float("nan")
    row = dict.fromkeys(ROW_COLUMNS, nan)
    row.update(
        key=p.key, platform=p.platform, payload_kg=p.payload_kg, speed_ms=p.speed_ms,
        parameter_set=p.parameter_set,
        temperature_c=s.temperature_c, relative_humidity_pct=s.relative_humidity_pct,
        wind_along_ms=s.wind_along_ms, wind_cross_ms=s.wind_cross_ms,
        turbulence_sigma_ms=s.turbulence_sigma_ms, draw=p.draw, seed=seed_from_key(p.key),
        rho_kgm3=moist_air_density(s.temperature_c, s.relative_humidity_pct),
        energy_wh=e_cruise + 2.0, feasible=True, infeasible_reason="", exit_status="ok",
        battery="real", energy_real_battery_wh=e_cruise + 2.0, cruise_energy_wh=e_cruise,
        cruise_duration_s=t_cruise, noncruise_duration_s=60.0, flight_time_s=t_cruise + 60.0,
    )  # fmt: skip
    return row


def _make_infeasible(sim: pd.DataFrame, mask: pd.Series, reason: str) -> pd.DataFrame:
    sim = sim.copy()
    for col in [*ROW_COLUMNS[ROW_COLUMNS.index("cruise_energy_wh") :], "energy_wh"]:
        sim.loc[mask, col] = float("nan")
    sim.loc[mask, "energy_real_battery_wh"] = float("nan")
    sim.loc[mask, "feasible"] = False
    sim.loc[mask, "infeasible_reason"] = reason
    sim.loc[mask, "exit_status"] = ExitStatus.TRACKING_ERROR.value
    return sim


def _with_evidence(out: dict, exp: str) -> dict:
    """The tables as the aggregate rules write them: with the evidence columns (against the
    report fixture's envelope; the paper set's platform files)."""
    from sim.analysis.envelope import Envelope
    from sim.experiments.exp23.evidence import exp2_evidence, exp3_evidence

    env = Envelope.from_frame(pd.read_csv(FIXTURE_ENVELOPE))
    add = exp2_evidence if exp == "exp2" else exp3_evidence
    return add(out, env, lambda platform, _set: load_platform(platform))


def _sim(points) -> pd.DataFrame:
    df = pd.DataFrame([_row(p) for p in points], columns=ROW_COLUMNS)
    return df.sort_values("key").reset_index(drop=True)


def test_one_infeasible_exp2_point_is_reported_and_the_table_computed():
    cfg = _exp2_cfg()
    sim = _sim(exp2_points(cfg))
    bad = (sim["speed_ms"] == 14.0) & (sim["draw"] == 0)
    sim = _make_infeasible(sim, bad, "capacity_x10: tracking error 12 m at t=80 s")
    out = _with_evidence(
        exp2_tables(sim, cfg, PAPER), "exp2"
    )  # before: ValueError: no finite draws
    ev, t4 = out["speed_curves"], out["table4"]
    validate(ev, "exp2_speed_curves")
    validate(t4, "exp2_table4")
    hit = ev[(ev["model"] == "sim") & (ev["speed_ms"] == 14.0)].iloc[0]
    assert not hit["feasible"] and "tracking error" in hit["infeasible_reason"]
    assert math.isnan(hit["energy_param_lo_wh"])
    ok = ev[(ev["model"] == "sim") & (ev["speed_ms"] < 14.0)]
    assert ok["energy_param_lo_wh"].notna().all() and ok["feasible"].all()
    sim_opt = t4[t4["model"] == "sim"].iloc[0]
    assert 4.0 < sim_opt["v_opt_ms"] < 14.0 and "bridges" not in sim_opt["note"]
    assert np.isfinite(t4[t4["model"] == "paper"]["v_opt_ms"]).all()


def test_a_wholly_infeasible_exp2_case_is_reported_not_fatal():
    cfg = _exp2_cfg()
    cfg["cases"] = [{"platform": "iris", "payloads_kg": [0.5, 0.6]}]
    sim = _sim(exp2_points(cfg))
    bad = sim["payload_kg"] == 0.6
    sim = _make_infeasible(sim, bad, "infeasible: hover needs 80 % of maximum thrust")
    out = _with_evidence(exp2_tables(sim, cfg, PAPER), "exp2")
    t4 = validate(out["table4"], "exp2_table4")
    row = t4[(t4["model"] == "sim") & (t4["payload_kg"] == 0.6)].iloc[0]
    assert math.isnan(row["v_opt_ms"]) and "at least 4 valid" in row["note"]
    good = t4[(t4["model"] == "sim") & (t4["payload_kg"] == 0.5)].iloc[0]
    assert np.isfinite(good["v_opt_ms"])


def test_one_infeasible_exp3_point_is_reported_and_the_table_computed():
    cfg = {**_exp3_cfg(), "speeds": [*SPEEDS, 16.0, 18.0, 20.0]}  # calm optimum bracketed
    sim = _sim(exp3_points(cfg))
    bad = (sim["speed_ms"] == 20.0) & (sim["wind_along_ms"] == -5.0)
    sim = _make_infeasible(sim, bad, "capacity_x10: tracking error 20 m at t=60 s")
    out = _with_evidence(exp3_tables(sim, cfg, PAPER), "exp3")
    curves = validate(out["scenario_curves"], "exp3_scenario_curves")
    t3 = validate(out["table3"], "exp3_table3")
    validate(out["wind_optimal_speed"], "exp3_wind_optimal_speed")
    hit = curves[(curves["model"] == "sim") & (curves["scenario"] == "head_5")]
    hit = hit[hit["speed_ms"] == 20.0].iloc[0]
    assert not hit["feasible"] and "tracking error" in hit["infeasible_reason"]
    head = t3[(t3["model"] == "sim") & (t3["scenario"] == "head_5")].iloc[0]
    assert np.isfinite(head["change_pct"]) and head["change_pct"] > 0.0


@pytest.mark.parametrize("table", ["exp2_table4", "exp2_speed_curves"])
def test_exp23_schemas_allow_extra_columns(table):
    cfg = _exp2_cfg()
    out = _with_evidence(exp2_tables(_sim(exp2_points(cfg)), cfg, PAPER), "exp2")
    name = table.removeprefix("exp2_")
    frame = out[name].assign(a_new_column=1.0)
    assert "a_new_column" in validate(frame, table).columns


def test_parameter_monte_carlo_bands_stay_with_the_paper_set(tmp_path, monkeypatch):
    """The parameter Monte Carlo covers the paper set only (rule exp2_parameter_mc); the
    realistic rows must not inherit the paper set's draws (they did: the draws carried no set,
    and the realistic set's renamed platforms matched them), their uncertainty is the model form."""
    import yaml

    from sim.experiments.exp1.calibration import Calibration
    from sim.experiments.exp23.exp2 import parameter_mc_curves
    from sim.experiments.exp23.transfer import DragAnchor, realistic_document
    from sim.vehicle import spec as spec_mod

    cfg_all = yaml.safe_load(open("config/config.yaml", encoding="utf-8"))
    anchor = DragAnchor.from_config(cfg_all["exp2"]["transfer"]["drag_area"])
    cal = Calibration(rotor_factor=1.04, rotor_drag_coefficient=1.0, drag_area_m2=0.044,
                      avionics_power_w=26.0, interference=2.2, physics="advance_ratio")  # fmt: skip
    name = "iris_realistic_advance_ratio"
    doc = realistic_document(
        load_platform("iris"), load_platform("m100_rodrigues"), cal, 0.2, anchor, "test", name
    )
    (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(doc))
    monkeypatch.setattr(spec_mod, "EXTRA_PLATFORM_DIRS", [*spec_mod.EXTRA_PLATFORM_DIRS, tmp_path])
    cfg = {**_exp2_cfg(), "parameter_sets": ["paper", "realistic"]}
    sim = _sim(exp2_points(cfg))
    draws = parameter_mc_curves(sim[sim["parameter_set"] == "paper"], cfg)
    out = exp2_tables(sim, cfg, PAPER, draws, variant="advance_ratio")
    t4 = out["table4"][out["table4"]["model"] == "sim"].set_index("parameter_set")
    assert t4.loc["paper", "n_param"] == 20 and math.isfinite(t4.loc["paper", "v_opt_param_lo"])
    assert t4.loc["realistic", "n_param"] == 0
    assert math.isnan(t4.loc["realistic", "v_opt_param_lo"])
    curves = out["speed_curves"]
    real = curves[(curves["parameter_set"] == "realistic") & (curves["model"] == "sim")]
    assert len(real) and real["energy_param_lo_wh"].isna().all()
