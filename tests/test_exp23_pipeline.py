"""Experiments 2-3: running points, aggregation, paper model under wind, parameter draws."""

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from sim.experiments.exp23 import run as run_mod
from sim.experiments.exp23.aggregate import concat_batches, curve_optimum, paper_energy_wind_wh
from sim.experiments.exp23.exp2 import exp2_tables, turbulence_curves
from sim.experiments.exp23.mc import draw_factors, perturb
from sim.experiments.exp23.points import Point, Scenario, exp2_points
from sim.flight.mission import StraightMission
from sim.flight.runner import simulate
from sim.models.paper import paper_breakdown, paper_energy_wh
from sim.physics.atmosphere import moist_air_density
from sim.tables import read_table, write_table
from sim.vehicle.spec import load_platform

MISSION = {"distance_m": 300.0, "altitude_m": 10.0, "heading_deg": 0.0}
PAPER = {
    "table4_ref": "ref",
    "table4": {"iris": {"v_opt_ms": 9.0, "e_min_wh": [30.0, 36.0]}},
}


def _cfg() -> dict:
    return {
        "batch_size": 3,
        "mission": MISSION,
        "environment": {"temperature_c": 25.0, "relative_humidity_pct": 50.0},
        "cases": [{"platform": "iris", "payloads_kg": [0.5]}],
        "speeds": [4.0, 6.0, 8.0, 10.0],
        "capacity_factor": 10.0,
        "turbulence": {"sigma_ms": 0.75, "draws": 1, "speeds": [4.0, 10.0]},
        "extended": {"max_speed_ms": 60.0, "step_ms": 0.5},
        "parameter_mc": {
            "draws": 5,
            "seed": 1,
            "relative_sigma": {
                "sim": {"drag_coefficient": 0.1, "mass_kg": 0.03},
                "paper": {"drag_coefficient": 0.1},
            },
        },
    }


def test_curve_optimum_parabola_and_too_few_points():
    v = np.arange(2.0, 17.0)
    o = curve_optimum(v, 3.0 + 0.5 * (v - 9.3) ** 2)
    assert o["v_opt_ms"] == pytest.approx(9.3, abs=1e-6) and o["interior"]
    bad = curve_optimum([2.0, 3.0, 4.0], [1.0, 2.0, 3.0])
    assert math.isnan(bad["v_opt_ms"])


def test_paper_model_under_wind_reduces_to_eq9():
    s0 = Scenario("b")
    e, rho = paper_energy_wind_wh("iris", 0.5, 10.0, s0, 5000.0)
    assert rho == moist_air_density(25.0, 50.0)
    assert e == pytest.approx(paper_energy_wh("iris", 0.5, 10.0, rho=rho), rel=1e-12)
    head = Scenario("h", wind_along_ms=-5.0)
    e_h, _ = paper_energy_wind_wh("iris", 0.5, 10.0, head, 5000.0)
    p_air = paper_breakdown("iris", 0.5, 15.0, rho=rho).p_total_w
    assert e_h == pytest.approx(p_air * 5000.0 / (10.0 * 3600.0), rel=1e-12)
    cross = Scenario("c", wind_cross_ms=5.0)
    e_c, _ = paper_energy_wind_wh("iris", 0.5, 10.0, cross, 5000.0)
    p_c = paper_breakdown("iris", 0.5, math.hypot(10.0, 5.0), rho=rho).p_total_w
    assert e_c == pytest.approx(p_c * 5000.0 / 36000.0, rel=1e-12)
    # Tailwind equal to the ground speed: zero airspeed, hover power.
    e_t, _ = paper_energy_wind_wh("iris", 0.5, 10.0, Scenario("t", wind_along_ms=10.0), 5000.0)
    assert np.isfinite(e_t) and e_t < e


def test_perturb_and_draws():
    spec = load_platform("iris")
    p = perturb(spec, {"rotor.blade_cd0": 1.1, "mass_kg": 0.9})
    assert p.rotor.blade_cd0 == pytest.approx(1.1 * spec.rotor.blade_cd0)
    assert p.mass_kg == pytest.approx(0.9 * spec.mass_kg) and p.motor == spec.motor
    with pytest.raises(ValueError, match="no field"):
        perturb(spec, {"rotor.nonexistent": 1.0})
    a = draw_factors({"x": 0.1, "y": 0.2}, 4, "k", 7)
    assert a == draw_factors({"y": 0.2, "x": 0.1}, 4, "k", 7)
    assert a != draw_factors({"x": 0.1, "y": 0.2}, 4, "k2", 7)


def test_turbulence_ratio_mapping():
    nom = pd.DataFrame({"speed_ms": [2.0, 4.0, 6.0, 8.0], "energy_wh": [10.0, 8.0, 7.0, 9.0]})
    turb = pd.DataFrame({"draw": [1, 1], "speed_ms": [4.0, 8.0], "energy_wh": [8.8, 9.0]})
    c = turbulence_curves(nom, turb)
    # ratio 1.1 at 4 m/s, 1.0 at 8 m/s: held below 4, linear in between.
    np.testing.assert_allclose(c[0], [11.0, 8.8, 7.0 * 1.05, 9.0])


def test_concat_rejects_duplicates():
    df = pd.DataFrame(
        {"key": ["a", "b"], "feasible": [True, False], "infeasible_reason": ["", "x"]}
    )
    with pytest.raises(ValueError, match="more than one batch"):
        concat_batches([df, df.iloc[:1]])
    assert list(concat_batches([df.iloc[::-1]])["key"]) == ["a", "b"]


def _pack(capacity_ah: float):
    spec = load_platform("iris")
    return dataclasses.replace(
        spec, battery=dataclasses.replace(spec.battery, capacity_ah=capacity_ah)
    )


def _real_flight(spec, point: Point):
    mission = StraightMission(
        MISSION["distance_m"], point.speed_ms, MISSION["altitude_m"], MISSION["heading_deg"]
    )
    env = run_mod.environment_for(point, MISSION["heading_deg"])
    return simulate(spec, mission, env, seed=point.seed, payload_kg=point.payload_kg)


@pytest.mark.parametrize("capacity_ah", [0.2, 0.4])
def test_single_big_pack_flight_matches_real_pack_flight(capacity_ah):
    """One flight with a x20 pack + replay of the real pack == a flight with the real pack:
    same energy (the flight is the same), same verdict, same cut-off time within 1 s."""
    spec = _pack(capacity_ah)
    pt = Point("iris", 0.5, 8.0, Scenario("b"))
    row = run_mod.run_point(pt, MISSION, 20.0, spec=spec)
    real = _real_flight(spec, pt)
    assert row["feasible"] is real.success
    if real.success:
        assert row["battery"] == "real" and row["infeasible_reason"] == ""
        assert row["energy_wh"] == pytest.approx(real.energy_wh, rel=1e-9)
        assert (
            row["real_pack_min_voltage_v"]
            > spec.battery.cells_series * spec.battery.cutoff_v_per_cell
        )
    else:
        assert real.reason.startswith("battery depleted")
        assert row["infeasible_reason"].startswith("real battery: battery depleted")
        assert row["battery"] == "capacity_x20" and np.isfinite(row["energy_wh"])
        # within ~one 10 Hz log sample of the cut-off (0.1 s at ~280 W is ~0.4 % of ~2 Wh; the
        # OCV table is steep near empty, so the cut-off moves by up to a sample)
        assert row["energy_real_battery_wh"] == pytest.approx(real.energy_wh, rel=0.01)
        t_real = float(real.reason.split("t=")[1].split(" ")[0])
        t_replay = float(row["infeasible_reason"].split("t=")[1].split(" ")[0])
        assert abs(t_real - t_replay) <= 1.0
        # the complete flight's energy is that of a pack large enough to finish
        big = _real_flight(_pack(10.0), pt)
        assert big.success and row["energy_wh"] == pytest.approx(big.energy_wh, rel=0.005)


def test_real_pack_replay_coulomb_count():
    """Constant power P for t seconds draws ~P t / V of charge; cut-off once it is used up."""
    spec = load_platform("iris")
    t = np.arange(0.0, 60.0, 0.1)
    log = pd.DataFrame({"t_s": t, "power_w": np.full_like(t, 100.0)})
    rp = run_mod.real_pack_replay(spec, 25.0, log)
    assert not rp.depleted
    v_nom = spec.battery.nominal_voltage_v
    assert rp.charge_ah == pytest.approx(100.0 * t[-1] / 3600.0 / v_nom, rel=0.1)
    assert rp.energy_until_wh == pytest.approx(100.0 * t[-1] / 3600.0, rel=1e-9)
    long = pd.DataFrame({"t_s": np.arange(0.0, 36000.0, 1.0), "power_w": 100.0})
    rp = run_mod.real_pack_replay(spec, 25.0, long)
    assert rp.depleted and 0.0 < rp.t_depleted_s < 36000.0


def test_infeasible_payload_is_reported_not_dropped():
    row = run_mod.run_point(Point("iris", 50.0, 8.0, Scenario("b")), MISSION, 10.0)
    assert row["feasible"] is False and row["infeasible_reason"].startswith("infeasible:")
    assert math.isnan(row["energy_wh"])


def test_tiny_end_to_end_curve_is_deterministic(tmp_path):
    cfg = _cfg()
    pts = exp2_points(cfg)
    assert len(pts) == 4 + 2
    df = run_mod.run_batch(pts, cfg["mission"], cfg["capacity_factor"])
    write_table(df, tmp_path / "a.csv", "exp23_points")
    # Any subset reruns to identical numbers (seed from the key): the turbulent point alone.
    turb = [p for p in pts if p.draw == 1][:1]
    again = run_mod.run_batch(turb, cfg["mission"], cfg["capacity_factor"])
    row = df[df["key"] == turb[0].key]
    assert again["energy_wh"].iloc[0] == row["energy_wh"].iloc[0]
    sim = concat_batches([read_table(tmp_path / "a.csv", "exp23_points")])
    out = exp2_tables(sim, cfg, PAPER)
    ev, t4 = out["speed_curves"], out["table4"]
    assert set(ev["model"]) == {"sim", "paper"} and len(ev) == 8
    assert ev["feasible"].all() and np.isfinite(ev["energy_wh"]).all()
    assert list(t4["model"]) == ["sim", "paper"]
    assert t4["paper_v_opt_ms"].tolist() == [9.0, 9.0] and (t4["n_param"] == 5).all()
    assert (t4["n_turb"] == [1, 0]).all()
    assert (out["quasi_steady_check"]["cruise_error_pct"].abs() < 2.0).all()
