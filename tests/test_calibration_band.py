"""The realistic set's calibration band: covariance, draws, propagation, penalties.

Closed-loop rows are replaced by the planner's quasi-steady mission model of the same physics
(every phase flown with the nominal calibration), so every test runs in seconds.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import yaml

from sim.experiments.exp1.calibration import FIT_PARAMS, Calibration, FitResult
from sim.experiments.exp1.covariance import FitCovariance, covariance_table, free_covariance
from sim.experiments.exp23 import calibration_band as cb
from sim.experiments.exp23.extended import MissionTerms, extended_optimum
from sim.experiments.exp23.points import Scenario
from sim.experiments.exp23.transfer import DragAnchor, realistic_spec
from sim.flight.mission import PHASE_CODE, StraightMission
from sim.physics.atmosphere import Environment
from sim.physics.quasi_steady import level_flight, limit_violated, max_level_airspeed, trim_power
from sim.planner.qs_mission import FlightPlan, flight_pieces, power_timelines, touchdown_s
from sim.vehicle.spec import load_platform

CFG = yaml.safe_load(open("config/config.yaml", encoding="utf-8"))
ANCHOR = DragAnchor.from_config(CFG["exp2"]["transfer"]["drag_area"])
REF = load_platform("m100_rodrigues")
NOMINAL = Calibration(rotor_factor=1.04, rotor_drag_coefficient=1.04, drag_area_m2=0.0437,
                      package_drag_area_m2=0.00175, avionics_power_w=26.1, interference=2.16,
                      physics="advance_ratio")  # fmt: skip
TRANSFER = cb.Transfer(REF, 0.2, ANCHOR)
ENV = Environment(temperature_c=25.0, relative_humidity_pct=50.0)
CALM = Scenario("baseline", 25.0, 50.0)
NAMES = list(FIT_PARAMS)
LOWER = np.array([0.8, 0.0, 0.005, 0.0, 10.0, 0.0])
UPPER = np.array([1.4, 3.0, 0.3, 0.05, 35.0, 10.0])


def _cov_table(se, corr=None, fixed=(), lower=LOWER, upper=UPPER) -> pd.DataFrame:
    """A fit_covariance.csv block of the nominal calibration."""
    se = np.asarray(se, float)
    c = np.eye(len(NAMES)) if corr is None else np.asarray(corr, float)
    cov = c * np.outer(se, se)
    rows = []
    for i, k in enumerate(NAMES):
        row = {"variant": "advance_ratio", "parameter": k, "estimate": getattr(NOMINAL, k),
               "lower_bound": lower[i], "upper_bound": upper[i],
               "at_bound": k in fixed}  # fmt: skip
        row.update({f"cov__{b}": (np.nan if (k in fixed or b in fixed) else cov[i, j])
                    for j, b in enumerate(NAMES)})  # fmt: skip
        rows.append(row)
    return pd.DataFrame(rows)


def _folds(rel: float = 0.0, k: int = 5) -> pd.DataFrame:
    rows = [{"fold": str(f), "physics": "advance_ratio",
             **{n: getattr(NOMINAL, n) * (1.0 + rel * math.sin(1.7 * f + i))
                for i, n in enumerate(NAMES)}} for f in range(k)]  # fmt: skip
    return pd.DataFrame([*rows, {"fold": "mean", "physics": "advance_ratio"}])


def _unc(se, rel_fold=0.0, **kw) -> cb.CalibrationUncertainty:
    return cb.CalibrationUncertainty.from_tables(_cov_table(se, **kw), _folds(rel_fold),
                                                 "advance_ratio")  # fmt: skip


SE = [0.0076, 0.045, 0.003, 0.0018, 3.7, 0.093]


def _rows(spec, payload: float, speeds, distance: float = 5000.0, altitude: float = 50.0):
    """Closed-loop-like rows of ``spec``: the planner's quasi-steady mission (every phase)."""
    out = []
    for v in speeds:
        ms = StraightMission(distance_m=distance, cruise_speed_ms=float(v), altitude_m=altitude)
        plan = FlightPlan(flight_pieces(ms, touchdown_s(spec)), spec.total_mass(payload),
                          spec.drag_coefficient * spec.frontal_area_m2, ENV)  # fmt: skip
        tl = power_timelines(spec, [plan])[0]
        e = tl.power_w * tl.dt_s / 3600.0
        cr = tl.phase == PHASE_CODE["cruise"]
        out.append({"platform": spec.name, "payload_kg": payload, "speed_ms": float(v),
                    "energy_wh": float(e.sum()), "cruise_energy_wh": float(e[cr].sum()),
                    "cruise_duration_s": float(tl.dt_s[cr].sum())})  # fmt: skip
    return out


# --------------------------------------------------------------------------- physics
def test_level_flight_is_trim_power_over_arrays_and_limits_match() -> None:
    spec = load_platform("iris")
    v = np.array([0.0, 5.0, 12.0, 22.0])
    rho = ENV.density(50.0)
    q = level_flight(spec, 0.3, np.stack([v, 0 * v, 0 * v], axis=-1), rho)
    want = [trim_power(spec, 0.3, x, env=ENV, height_m=50.0).electrical_power_w for x in v]
    np.testing.assert_allclose(q.electrical_power_w, want, rtol=1e-12)
    v_max, lim = max_level_airspeed(spec, 0.3, ENV, 50.0, 80.0)
    c = cb.cruise(spec, 0.3, np.array([v_max - 0.01, v_max + 0.01]), CALM, 0.0, ENV, 50.0)
    assert c.feasible.tolist() == [True, False] and c.margin[0] < 0 < c.margin[1]
    assert lim == "tilt" and limit_violated(spec, math.radians(spec.max_tilt_deg) + 1e-6, 0) == lim


def test_the_transfer_spec_is_the_written_platform_file(tmp_path) -> None:
    from sim.experiments.exp23.transfer import realistic_document

    t = load_platform("typhoon_h480")
    doc = realistic_document(t, REF, NOMINAL, 0.2, ANCHOR, "test", "typhoon_h480_realistic_x")
    p = tmp_path / "typhoon_h480_realistic_x.yaml"
    p.write_text(yaml.safe_dump(doc))
    a, b = load_platform(p), realistic_spec(t, REF, NOMINAL, 0.2, ANCHOR)
    meta = ("name", "description", "sources", "notes")
    assert replace(a, **{k: getattr(b, k) for k in meta}) == b


# --------------------------------------------------------------------------- covariance
def _fit(information: np.ndarray, at_bound: tuple[str, ...], values: dict) -> FitResult:
    names = list(values)
    cov = np.linalg.pinv(information)
    se = np.sqrt(np.clip(np.diag(cov), 0, None))
    return FitResult(
        calibration=Calibration(**values, physics="advance_ratio"),
        se=dict(zip(names, se, strict=True)),
        correlation=pd.DataFrame(cov / np.outer(se, se), index=names, columns=names),
        scatter={}, at_bound=at_bound, observations=pd.DataFrame(), info={},
        information=pd.DataFrame(information, index=names, columns=names),
        bounds={k: (0.0, 1.0) for k in names} | {"rotor_factor": (0.5, 1.5)},
    )  # fmt: skip


def test_a_parameter_pinned_at_its_bound_is_flagged_and_held_fixed() -> None:
    # the drag areas are nearly collinear (every flight carries the parcel) and the parcel's is
    # pinned at 0: the pseudo-inverse gives both a standard error ~1e3 x their value
    rng = np.random.default_rng(0)
    x = rng.standard_normal((200, 1))
    jac = np.hstack([rng.standard_normal((200, 1)), x, x + 1e-5 * rng.standard_normal((200, 1))])
    h = jac.T @ jac
    vals = {"rotor_factor": 1.0, "drag_area_m2": 0.08, "package_drag_area_m2": 0.0}
    fit = _fit(h, ("package_drag_area_m2",), vals)
    assert fit.se["drag_area_m2"] > 100 * 0.08  # the invalid SE the fixture shows (305)
    t = covariance_table(fit, "advance_ratio").set_index("parameter")
    assert not t.loc["package_drag_area_m2", "se_valid"]
    assert np.isnan(t.loc["package_drag_area_m2", "se"])
    assert np.isnan(t.loc["drag_area_m2", "cov__package_drag_area_m2"])
    # the others' covariance is the one given the pinned value: inverse of the free block,
    # equal to the Schur complement of the full covariance
    free = [True, True, False]
    sub = np.linalg.inv(h[:2, :2])
    np.testing.assert_allclose(free_covariance(h, free)[:2, :2], sub, rtol=1e-10)
    full = np.linalg.inv(h)
    schur = full[:2, :2] - np.outer(full[:2, 2], full[2, :2]) / full[2, 2]
    np.testing.assert_allclose(sub, schur, rtol=1e-5)
    assert t.loc["drag_area_m2", "se"] == pytest.approx(math.sqrt(sub[1, 1]))
    assert t.loc["drag_area_m2", "se"] < 0.01 * fit.se["drag_area_m2"]
    assert abs(t.loc["rotor_factor", "corr__drag_area_m2"]) <= 1.0
    fc = FitCovariance.from_table(t.reset_index(), "advance_ratio")
    assert fc.fixed == ("package_drag_area_m2",)


def test_pinned_parameters_are_never_drawn_and_the_source_says_so() -> None:
    unc = _unc(SE, fixed=("avionics_power_w",))
    draws, _ = cb.draw_parameters(unc, 200, 3)
    assert (draws["avionics_power_w"] == NOMINAL.avionics_power_w).all()
    assert draws["rotor_factor"].std() > 0
    src = cb.band_source(unc, 200, 0.9)
    assert "held fixed at their bound: avionics_power_w" in src
    assert src.startswith("calibration covariance (fit + fold spread), 200 draws")
    assert unc.component_se().set_index("parameter").loc["avionics_power_w", "fixed_at_bound"]


def test_a_covariance_that_is_not_positive_semidefinite_is_refused() -> None:
    corr = np.eye(len(NAMES))
    corr[1, 2] = corr[2, 1] = -1.5  # |r| > 1: what a pinned parameter's pseudo-inverse gave
    with pytest.raises(ValueError, match="positive semi-definite"):
        _unc(SE, corr=corr)


def test_fold_spread_is_the_grouped_jackknife() -> None:
    folds = _folds(0.02)
    cov, k = cb.fold_covariance(folds, NAMES, "advance_ratio")
    x = folds[folds["fold"] != "mean"]["rotor_factor"].to_numpy(float)
    assert k == 5
    assert cov[0, 0] == pytest.approx((k - 1) / k * np.sum((x - x.mean()) ** 2))
    with pytest.raises(ValueError, match="physics"):
        cb.fold_covariance(folds.assign(physics="wake"), NAMES, "advance_ratio")
    with pytest.raises(ValueError, match=">= 2 fold fits"):
        cb.fold_covariance(folds.iloc[:1], NAMES, "advance_ratio")
    unc = _unc(SE, rel_fold=0.02)
    np.testing.assert_allclose(np.diag(unc.covariance), np.array(SE) ** 2 + np.diag(cov))


# --------------------------------------------------------------------------- draws
def test_draws_respect_the_bounds_are_deterministic_and_truncated_by_rejection() -> None:
    lower = LOWER.copy()
    lower[0] = NOMINAL.rotor_factor - 0.005  # cuts the rotor factor's lower tail
    unc = _unc(SE, lower=lower)
    a, acc = cb.draw_parameters(unc, 500, 7)
    b, _ = cb.draw_parameters(unc, 500, 7)
    pd.testing.assert_frame_equal(a, b)
    assert not a.equals(cb.draw_parameters(unc, 500, 8)[0])
    x = a[NAMES].to_numpy()
    assert (x >= lower).all() and (x <= UPPER).all()
    from scipy.stats import norm

    est = np.array([getattr(NOMINAL, k) for k in NAMES])
    inside = norm.cdf((UPPER - est) / SE) - norm.cdf((lower - est) / SE)
    assert acc == pytest.approx(np.prod(inside), abs=0.04)  # independent: the product
    assert acc < 0.7  # the rotor factor's cut (P = 0.75) and the parcel drag's at 0
    assert a["rotor_factor"].mean() > NOMINAL.rotor_factor  # the truncated draw is one-sided
    tight = LOWER.copy()
    tight[0] = NOMINAL.rotor_factor + 0.03  # 4 sigma above: almost nothing accepted
    with pytest.raises(ValueError, match="acceptance"):
        cb.draw_parameters(_unc(SE, lower=tight), 50, 1)


def test_draws_reproduce_the_covariance_and_a_linear_models_delta_method() -> None:
    corr = np.eye(len(NAMES))
    corr[1, 2] = corr[2, 1] = -0.89  # the rotor-drag / body-drag ridge
    est = np.array([getattr(NOMINAL, k) for k in NAMES])
    far = 50 * np.array(SE)
    unc = _unc(SE, corr=corr, rel_fold=0.01, lower=est - far, upper=est + far)
    d, acc = cb.draw_parameters(unc, 20000, 11)
    assert acc == 1.0  # bounds far away: the untruncated normal
    emp = np.cov(d[NAMES].to_numpy(), rowvar=False)
    np.testing.assert_allclose(emp, unc.covariance, rtol=0.05, atol=1e-3 * np.abs(emp).max())
    g = np.array([3.0, -2.0, 40.0, 0.0, 0.1, 0.5])
    y = d[NAMES].to_numpy() @ g
    sd = math.sqrt(g @ unc.covariance @ g)  # the delta method is exact for a linear model
    lo, hi, _ = cb.percentile_band(y)
    m = float(g @ unc.fit.estimate)
    # the 2.5 % quantile of 20000 draws has a standard error of 0.019 sd: 3 of them
    assert lo == pytest.approx(m - 1.96 * sd, abs=0.06 * sd)
    assert hi == pytest.approx(m + 1.96 * sd, abs=0.06 * sd)


# --------------------------------------------------------------------------- propagation
def test_energy_ratio_matches_the_full_mission_model() -> None:
    """The band's model (trim power x cruise time + non-cruise energy x station-keeping ratio)
    gives the same E_draw / E_nominal as the planner's mission model flying every phase with
    the draw's physics: the justification for the cheaper model (module docstring)."""
    iris = load_platform("iris")
    nom = realistic_spec(iris, REF, NOMINAL, 0.2, ANCHOR)
    rows = _rows(nom, 0.3, [4.0, 10.0, 16.0, 20.0])
    for sign in (1.0, -1.0):
        cal = replace(NOMINAL, rotor_factor=NOMINAL.rotor_factor + sign * 0.05,
                      rotor_drag_coefficient=NOMINAL.rotor_drag_coefficient + sign * 0.2,
                      interference=NOMINAL.interference - sign * 0.3)  # fmt: skip
        spec = realistic_spec(iris, REF, cal, 0.2, ANCHOR)
        mine = cb.energy_ratio(spec, nom, 0.3, rows, CALM, 0.0, ENV, 50.0)
        full = [a["energy_wh"] / b["energy_wh"] for a, b in zip(_rows(spec, 0.3, [4.0, 10.0,
                16.0, 20.0]), rows, strict=True)]  # fmt: skip
        assert abs(mine[0] - 1.0) > 0.02  # a perturbation that matters
        np.testing.assert_allclose(mine, full, atol=1e-3)


def test_delta_method_through_the_transfer_and_the_energy() -> None:
    """Small spreads: the draws' energy at a speed has the delta method's standard deviation
    (numerical gradient of the whole chain: transfer, trim power, mission energy)."""
    iris = load_platform("iris")
    nom_spec = realistic_spec(iris, REF, NOMINAL, 0.2, ANCHOR)
    rows = _rows(nom_spec, 0.3, [10.0])
    se = np.array(SE) * 0.3
    unc = _unc(se)
    draws, _ = cb.draw_parameters(unc, 400, 5)
    cals = cb.calibrations(NOMINAL, draws)

    def energy(cal: Calibration) -> float:
        s = realistic_spec(iris, REF, cal, 0.2, ANCHOR)
        return float(cb.energy_ratio(s, nom_spec, 0.3, rows, CALM, 0.0, ENV, 50.0)[0])

    grad = []
    for i, k in enumerate(NAMES):
        h = se[i] * 0.1
        up = energy(replace(NOMINAL, **{k: getattr(NOMINAL, k) + h}))
        dn = energy(replace(NOMINAL, **{k: getattr(NOMINAL, k) - h}))
        grad.append((up - dn) / (2 * h))
    g = np.array(grad)
    sd_delta = math.sqrt(g @ unc.covariance @ g)
    e = np.array([energy(c) for c in cals])
    # the standard deviation of 400 draws is itself uncertain by 3.5 %
    assert np.std(e, ddof=1) == pytest.approx(sd_delta, rel=0.12)


def test_dense_optimum_is_the_extended_optimum_and_a_limit_is_said(tmp_path, monkeypatch) -> None:
    from sim.experiments.exp23.transfer import realistic_document
    from sim.vehicle import spec as spec_mod

    octo = load_platform("octocopter")
    name = "octocopter_realistic_band_test"
    doc = realistic_document(octo, REF, NOMINAL, 0.2, ANCHOR, "test", name)
    (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(doc))
    monkeypatch.setattr(spec_mod, "EXTRA_PLATFORM_DIRS", [*spec_mod.EXTRA_PLATFORM_DIRS, tmp_path])
    nom = load_platform(name)
    grid = [2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0]
    rows = _rows(nom, 1.0, grid)
    terms = MissionTerms.fit(rows)
    speeds = np.arange(2.0, 80.0, 0.25)
    o = cb.dense_optimum(nom, nom, 1.0, terms, speeds, CALM, 0.0, ENV, 50.0)
    ext = extended_optimum(rows, ENV, 50.0, {"max_speed_ms": 80.0, "step_ms": 0.25})
    assert o.interior and not o.at_limit
    assert o.v_opt_ms == pytest.approx(ext["v_opt_extended_ms"], abs=0.01)
    assert o.e_min_wh == pytest.approx(ext["e_min_extended_wh"], rel=1e-5)
    assert o.v_max_ms == pytest.approx(ext["v_max_feasible_ms"], abs=0.01)
    # a vehicle that may tilt only 12 deg: the energy still falls at its limit
    low = replace(nom, max_tilt_deg=12.0)
    o2 = cb.dense_optimum(low, nom, 1.0, terms, speeds, CALM, 0.0, ENV, 50.0)
    assert o2.at_limit and not o2.interior and o2.limit == "tilt"
    assert o2.v_opt_ms == pytest.approx(o2.v_max_ms)
    assert np.isnan(o2.energies_wh[speeds > o2.v_max_ms + 0.25]).all()


def _exp2_sim(cases, grid):
    out = []
    for platform, m in cases:
        spec = realistic_spec(load_platform(platform), REF, NOMINAL, 0.2, ANCHOR)
        for r in _rows(spec, m, grid, 1000.0, 20.0):
            out.append(r | {"platform": platform, "parameter_set": "realistic", "draw": 0,
                            "turbulence_sigma_ms": 0.0})  # fmt: skip
    return pd.DataFrame(out)


def _exp2_cfg(grid):
    return {
        "cases": [{"platform": "iris", "payloads_kg": [0.5]}],
        "speeds": grid,
        "mission": {"distance_m": 1000.0, "altitude_m": 20.0, "heading_deg": 0.0},
        "environment": {"temperature_c": 25.0, "relative_humidity_pct": 50.0},
        "extended": {"max_speed_ms": 60.0, "step_ms": 0.5},
        "calibration_band": {"draws": 30, "seed": 1, "speed_step_ms": 0.5},
    }


def test_exp2_band_is_deterministic_and_wider_where_it_extrapolates() -> None:
    grid = [4.0, 7.0, 10.0, 13.0, 16.0]
    sim = _exp2_sim([("iris", 0.5)], grid)
    unc = _unc(SE, rel_fold=0.01)
    draws, _ = cb.draw_parameters(unc, 30, 1)
    cals = [NOMINAL, *cb.calibrations(NOMINAL, draws)]
    a = cb.exp2_band(sim, None, _exp2_cfg(grid), cals, TRANSFER)
    b = cb.exp2_band(sim, None, _exp2_cfg(grid), cals, TRANSFER)
    for k in a:
        pd.testing.assert_frame_equal(a[k], b[k])
    band = cb.optimum_band(a["optima"], "iris", 0.5)
    assert band["v_opt_cal_lo"] < band["v_opt_cal_nominal_ms"] < band["v_opt_cal_hi"]
    assert band["e_min_cal_lo"] < band["e_min_cal_nominal_wh"] < band["e_min_cal_hi"]
    assert band["n_cal"] == 30 and band["cal_at_limit_frac"] == 0.0
    d = a["dense"].set_index("speed_ms")
    assert d["n_draws"].eq(30).all()
    # nominal on the flown speeds: ratio 1 for the nominal, a band around it for the draws
    fl = a["flown"]
    assert ((fl["ratio_lo"] < 1.0) & (fl["ratio_hi"] > 1.0)).all()


def test_merge_exp2_labels_every_band_with_its_source() -> None:
    t4 = pd.DataFrame({
        "platform": ["iris", "iris", "iris"], "payload_kg": [0.5] * 3,
        "parameter_set": ["paper", "paper", "realistic"], "model": ["sim", "paper", "sim"],
        "n_param": [20, 20, 0], "v_opt_form_lo": [np.nan, np.nan, 14.0],
        "max_speed_closed_loop_ms": [16.0, np.nan, 15.5],
    })  # fmt: skip
    sc = pd.DataFrame({
        "platform": ["iris"] * 2, "payload_kg": [0.5] * 2, "speed_ms": [10.0] * 2,
        "parameter_set": ["paper", "realistic"], "model": ["sim", "sim"],
        "energy_wh": [30.0, 28.0], "energy_param_lo_wh": [29.0, np.nan],
    })  # fmt: skip
    optima = pd.DataFrame({"platform": "iris", "payload_kg": 0.5, "draw": [0, 1, 2],
                           "v_opt_ms": [15.0, 14.0, 16.0], "e_min_wh": [20.0, 19.0, 21.0],
                           "interior": True, "at_limit": [False, False, True],
                           "v_max_ms": 21.0, "limit": "tilt"})  # fmt: skip
    flown = pd.DataFrame({"platform": ["iris"], "payload_kg": [0.5], "speed_ms": [10.0],
                          "ratio_lo": [0.95], "ratio_hi": [1.04], "n_cal": [2]})  # fmt: skip
    out = cb.merge_exp2({"table4": t4, "speed_curves": sc},
                        {"optima": optima, "flown": flown}, "SRC")  # fmt: skip
    t, s = out["table4"], out["speed_curves"]
    assert t["param_band_source"].tolist()[:2] == [cb.param_source(20)] * 2
    assert "assumed spreads (config exp2.parameter_mc)" in t["param_band_source"].iloc[0]
    assert t["cal_band_source"].tolist() == ["", "", "SRC"]
    assert t["form_band_source"].tolist() == ["", "", cb.FORM_SOURCE]
    assert t["cal_at_limit_frac"].iloc[2] == 0.5 and np.isnan(t["v_opt_cal_lo"].iloc[0])
    assert t["cal_beyond_flown_frac"].iloc[2] == 0.5  # one of two draws above 15.5 m/s
    assert s["energy_cal_lo_wh"].iloc[1] == pytest.approx(28.0 * 0.95)
    assert np.isnan(s["energy_cal_lo_wh"].iloc[0]) and s["cal_band_source"].iloc[1] == "SRC"


def test_a_penalty_is_never_read_beyond_the_flown_run() -> None:
    sp = np.array([4.0, 7.0, 10.0, 13.0, 16.0])
    base = np.array([18.4, 11.3, 8.8, 7.6, 7.8])  # calm optimum bracketed in 13-16 m/s
    head = np.array([18.5, 12.3, 10.5, 9.9, np.nan])  # this draw cannot fly 16 m/s into 5 m/s
    d = cb.penalty_draw(sp, base, sp, head)
    assert np.isnan(d["change_pct"])  # not extrapolated from 4-13 m/s
    ok = cb.penalty_draw(sp, base, sp, np.array([18.5, 12.3, 10.5, 9.9, 10.0]))
    assert np.isfinite(ok["change_pct"]) and ok["change_pct"] > 0


def test_exp3_nominal_draw_reproduces_table3(tmp_path, monkeypatch) -> None:
    """Draw 0 (the nominal) through the band's estimator gives Table 3's own penalties: the
    band is of the quantity the table reports."""
    from test_faults_aggregation import PAPER, _exp3_cfg, _sim

    from sim.experiments.exp23.exp3 import exp3_tables
    from sim.experiments.exp23.points import exp3_points

    speeds = [4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0]  # the calm optimum bracketed
    cfg = {**_exp3_cfg(), "parameter_sets": ["paper", "realistic"], "speeds": speeds}
    cfg["scenarios"] = [*cfg["scenarios"], {"name": "cross_5", "temperature_c": 0.0,
                        "relative_humidity_pct": 50.0, "wind_ms": 5.0,
                        "wind_direction": "cross"}]  # fmt: skip
    sim = _sim(exp3_points(cfg))
    t3 = exp3_tables(sim, cfg, PAPER)["table3"]
    unc = _unc(SE)
    draws, _ = cb.draw_parameters(unc, 20, 2)
    band = cb.exp3_band(sim, cfg, [NOMINAL, *cb.calibrations(NOMINAL, draws)], TRANSFER)
    real = t3[(t3["parameter_set"] == "realistic") & (t3["model"] == "sim")]
    b = band.set_index("scenario")
    for r in real.itertuples():
        nominal = b.loc[r.scenario, "change_cal_nominal_pct"]
        if r.change_status == "ok" or r.scenario == "baseline":
            assert nominal == pytest.approx(r.change_pct)
        else:  # Table 3 flags the number (its calm optimum is at the grid's edge); no band
            assert np.isnan(nominal)
        assert b.loc[r.scenario, "v_opt_cal_nominal"] == pytest.approx(r.v_opt_ms)
    head = b.loc["head_5"]
    assert head["change_cal_lo_pct"] <= head["change_cal_nominal_pct"] <= head["change_cal_hi_pct"]
    assert b.loc["baseline", "change_cal_hi_pct"] == pytest.approx(0.0, abs=1e-9)
    merged = cb.merge_exp3(t3, band, "SRC")
    m_real = merged[(merged["parameter_set"] == "realistic") & (merged["model"] == "sim")]
    assert (m_real["cal_band_source"] == "SRC").all()
    assert merged[merged["parameter_set"] == "paper"]["change_cal_lo_pct"].isna().all()
