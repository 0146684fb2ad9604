"""Planning mode of Experiment 1: climate model, the autopilot's learned timing, baselines."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from sim.experiments.exp1.autopilot import fit_autopilot, planned_timing
from sim.experiments.exp1.climate import Climate


def test_climate_diurnal_closed_forms() -> None:
    c = Climate.from_mapping(
        {
            "model": "diurnal",
            "constant_c": 20.0,
            "monthly_max_c": {6: 26.0},
            "monthly_min_c": {6: 14.0},
            "min_hour": 6,
            "max_hour": 15,
        }
    )
    assert c.temperature("2019-06-11", "06:00") == pytest.approx(14.0)
    assert c.temperature("2019-06-11", "15:00") == pytest.approx(26.0)
    assert c.temperature("2019-06-11", "10:30") == pytest.approx(20.0)  # halfway up
    # falling branch: halfway from 15 h to the next 6 h (15 hours) is 22:30
    assert c.temperature("2019-06-11", "22:30") == pytest.approx(20.0)
    assert c.temperature("2019-12-01", "12:00") == 20.0  # no normals for December
    assert c.temperature("garbage", "12:00") == 20.0
    assert Climate().temperature("2019-06-11", "15:00") == 20.0  # constant model
    with pytest.raises(ValueError, match="unknown climate key"):
        Climate.from_mapping({"modle": "diurnal"})
    with pytest.raises(ValueError, match="max below min"):
        Climate.from_mapping(
            {"model": "diurnal", "monthly_max_c": {6: 10.0}, "monthly_min_c": {6: 14.0}}
        )
    with pytest.raises(ValueError, match="model must be one of"):
        Climate(model="hourly")


def _summary(n: int = 40, seed: int = 1) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    h = rng.choice([25.0, 50.0, 75.0, 100.0], n)
    v = rng.choice([4.0, 8.0, 12.0], n)
    return pd.DataFrame(
        {
            "altitude_m": h,
            "speed_ms": v,
            "takeoff_duration_s": 3.3 + h / 3.0 + rng.normal(0, 0.2, n),
            "landing_duration_s": 12.0 + h / 2.6 + rng.normal(0, 0.2, n),
            "hover_start_duration_s": 3.0 + 0.3 * v,
            "hover_end_duration_s": 4.0,
            "ground_duration_s": 3.7,
            "idle_duration_s": 36.0,
        }
    )


def test_autopilot_recovers_the_timing_law() -> None:
    ap = fit_autopilot(_summary(), pd.Series([1.5, 1.7]))
    assert ap.climb_speed_ms == pytest.approx(3.0, rel=0.02)
    assert ap.descent_speed_ms == pytest.approx(2.6, rel=0.02)
    assert ap.climb_offset_s == pytest.approx(3.3, abs=0.2)
    assert ap.hover_start_s(8.0) == pytest.approx(5.4) and ap.hover_start_s(6.0) == pytest.approx(
        4.8
    )
    assert ap.corner_hold_s == pytest.approx(1.6)
    t = planned_timing(ap, 50.0, 8.0)
    assert t["takeoff_s"] == pytest.approx(3.3 + 50 / 3.0, abs=0.3)
    assert t["landing_s"] == pytest.approx(12.0 + 50 / 2.6, abs=0.3)
    with pytest.raises(ValueError, match="altitude"):
        planned_timing(ap, -1.0, 8.0)


def test_autopilot_bad_input() -> None:
    with pytest.raises(ValueError, match="needs >= 3 training flights"):
        fit_autopilot(_summary().head(2))
    with pytest.raises(ValueError, match="lacks column"):
        fit_autopilot(_summary().drop(columns=["landing_duration_s"]))
    flat = _summary().assign(takeoff_duration_s=10.0 - _summary()["altitude_m"] / 100)
    with pytest.raises(ValueError, match="does not grow with altitude"):
        fit_autopilot(flat)
    # an altitude-varying flight (NaN altitude) is ignored by the lines, used by the holds
    s = _summary()
    s.loc[0, "altitude_m"] = math.nan
    assert math.isfinite(fit_autopilot(s).climb_speed_ms)


def test_fold_regression_recovers_a_linear_law_held_out() -> None:
    from sim.experiments.exp1.baselines import duration_regression, fold_regression

    rng = np.random.default_rng(0)
    n = 60
    f = pd.DataFrame(
        {
            "airborne_duration_s": rng.uniform(90, 200, n),
            "payload_g": rng.choice([0, 250, 500], n),
            "fold": np.arange(n) % 5,
        }
    )
    f["energy_wh"] = (
        1.0 + 0.12 * f.airborne_duration_s + 0.01 * f.payload_g / 1000 * f.airborne_duration_s
    )
    assert np.allclose(duration_regression(f), f["energy_wh"])
    with pytest.raises(ValueError, match="missing column"):
        fold_regression(f, "energy_wh", ["nope"])
    g = f.copy()
    g.loc[3, "airborne_duration_s"] = math.nan
    with pytest.raises(ValueError, match="non-finite inputs in rows \\[3\\]"):
        duration_regression(g)


def test_condition_mean_and_true_mean_correction() -> None:
    from sim.experiments.exp1.baselines import condition_mean, true_mean_mape

    f = pd.DataFrame(
        {"c": ["a", "a", "a", "b", "b", "z"], "energy_wh": [10.0, 11.0, 12.0, 20.0, 22.0, 5.0]}
    )
    cm = condition_mean(f, ["c"])
    assert list(cm["n_group"]) == [3, 3, 3, 2, 2, 1]
    assert cm["pred"].iloc[0] == pytest.approx(11.5) and cm["pred"].iloc[3] == pytest.approx(22.0)
    assert math.isnan(cm["pred"].iloc[5])  # a singleton has no repeat
    # large normal groups: the corrected LOO MAPE approaches the true-mean MAPE
    rng = np.random.default_rng(2)
    big = pd.DataFrame({"c": np.repeat(np.arange(400), 3)})
    big["energy_wh"] = 20.0 + rng.normal(0, 1.0, len(big))
    cmb = condition_mean(big, ["c"])
    true = float(np.mean(np.abs(big.energy_wh - 20.0) / big.energy_wh) * 100)
    loo = float(np.mean(np.abs(big.energy_wh - cmb.pred) / big.energy_wh) * 100)
    est = true_mean_mape(big.energy_wh.to_numpy(), cmb.pred.to_numpy(), cmb.n_group.to_numpy())
    assert loo == pytest.approx(true * np.sqrt(1.5), rel=0.05)  # LOO of 3 inflates sd by sqrt(3/2)
    assert est == pytest.approx(true, rel=0.05)


def test_autopilot_with_one_altitude_goes_through_the_origin() -> None:
    s = _summary().assign(altitude_m=50.0, takeoff_duration_s=20.0, landing_duration_s=25.0)
    ap = fit_autopilot(s)
    assert ap.climb_offset_s == 0.0 and ap.climb_speed_ms == pytest.approx(2.5)
    assert ap.descent_speed_ms == pytest.approx(2.0)
