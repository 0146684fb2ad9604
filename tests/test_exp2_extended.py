"""Table 4 extension: maximum feasible airspeed and the quasi-steady extended optimum."""

import math

import numpy as np
import pytest

from sim.experiments.exp23.extended import (
    extended_optimum,
    paper_extended_optimum,
)
from sim.models.paper import paper_breakdown
from sim.physics.atmosphere import Environment
from sim.physics.quasi_steady import max_level_airspeed, trim_power
from sim.vehicle.spec import load_platform

ENV = Environment(temperature_c=25.0, relative_humidity_pct=50.0)
H = 50.0


def test_max_level_airspeed_is_the_tilt_or_thrust_boundary():
    spec = load_platform("typhoon_h480")
    v, limit = max_level_airspeed(spec, 1.0, ENV, H, 100.0)
    assert limit in ("tilt", "thrust")
    ok = trim_power(spec, 1.0, v, env=ENV, height_m=H)
    bad = trim_power(spec, 1.0, v + 0.01, env=ENV, height_m=H)
    assert math.degrees(ok.tilt_rad) <= spec.max_tilt_deg
    assert ok.thrust_per_rotor_n <= spec.max_thrust_per_rotor_n
    assert (
        math.degrees(bad.tilt_rad) > spec.max_tilt_deg
        or bad.thrust_per_rotor_n > spec.max_thrust_per_rotor_n
    )
    assert max_level_airspeed(spec, 1.0, ENV, H, 5.0) == (5.0, "search bound")


def test_extended_optimum_recovers_the_minimum_of_an_exact_quasi_steady_curve():
    """Rows built from the model's own form (d_c = d - v^2/a, E_nc = b0 + b1 v): the fit is
    exact and the optimum is the brute-force minimum of that function."""
    spec, m, d, acc = load_platform("typhoon_h480"), 1.0, 5000.0, 3.0

    def parts(v):
        t_c = (d - v * v / acc) / v
        e_c = trim_power(spec, m, v, env=ENV, height_m=H).electrical_power_w * t_c / 3600.0
        return t_c, e_c, e_c + 2.0 + 0.1 * v

    rows = []
    for v in np.arange(2.0, 17.0):
        t_c, e_c, e = parts(float(v))
        rows.append(
            {
                "platform": "typhoon_h480",
                "payload_kg": m,
                "speed_ms": float(v),
                "energy_wh": e,
                "cruise_energy_wh": e_c,
                "cruise_duration_s": t_c,
            }
        )
    out = extended_optimum(rows, ENV, H, {"max_speed_ms": 80.0, "step_ms": 0.5})
    assert out["extended_fit_max_err_pct"] < 1e-8
    # brute force: a 0.1 m/s scan of the whole range, then 1 mm/s around its minimum
    coarse = np.arange(2.0, out["v_max_feasible_ms"], 0.1)
    c = int(np.argmin([parts(float(v))[2] for v in coarse]))
    fine = np.arange(coarse[max(c - 1, 0)], coarse[min(c + 1, len(coarse) - 1)], 0.001)
    e = [parts(float(v))[2] for v in fine]
    k = int(np.argmin(e))
    assert out["extended_interior"] and out["v_opt_extended_ms"] > 16.0
    assert out["v_opt_extended_ms"] == pytest.approx(fine[k], abs=0.01)
    assert out["e_min_extended_wh"] == pytest.approx(e[k], rel=1e-9)
    with pytest.raises(ValueError, match=">= 3 finite"):
        extended_optimum(rows[:2], ENV, H, {"max_speed_ms": 80.0, "step_ms": 0.5})


def test_paper_extended_optimum_matches_a_fine_grid():
    out = paper_extended_optimum("iris", 0.5, 2.0, 30.0, 5000.0, 1.225, 0.5)
    fine = np.arange(2.0, 30.0, 0.001)
    e = [paper_breakdown("iris", 0.5, v, distance_m=5000.0, rho=1.225).energy_wh for v in fine]
    assert out["v_opt_extended_ms"] == pytest.approx(fine[int(np.argmin(e))], abs=0.01)


def test_paper_extended_range_stops_where_the_propeller_efficiency_line_reaches_zero():
    out = paper_extended_optimum("typhoon_h480", 1.0, 2.0, 60.0, 5000.0, 1.225, 0.5)
    assert out["v_max_limit"].startswith("paper propeller-efficiency")
    assert 16.0 < out["v_max_feasible_ms"] < 60.0 and np.isfinite(out["e_min_extended_wh"])
