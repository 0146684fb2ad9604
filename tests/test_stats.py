"""Statistics against hand-computed cases (arithmetic in the comments)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from sim.analysis import stats as st


# ----------------------------------------------------------------------------- MAPE
def test_mape_three_elements_by_hand() -> None:
    # |10-11|/10 = 0.1, |20-18|/20 = 0.1, |40-40|/40 = 0 -> mean 0.2/3 -> 6.6667 %
    assert st.mape([10, 20, 40], [11, 18, 40]) == pytest.approx(100 * 0.2 / 3, abs=1e-12)


def test_mape_is_relative_to_real_not_pred() -> None:
    # |100-50|/100 = 50 %  (would be 100 % if divided by pred)
    assert st.mape([100.0], [50.0]) == pytest.approx(50.0)


@pytest.mark.parametrize(
    ("real", "pred", "match"),
    [
        ([1.0, 0.0], [1.0, 1.0], "zero"),
        ([1.0, float("nan")], [1.0, 1.0], "non-finite"),
        ([1.0, 2.0], [1.0, float("inf")], "non-finite"),
        ([1.0, 2.0], [1.0], "differ in length"),
        ([], [], "empty"),
    ],
)
def test_mape_bad_input(real: list, pred: list, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        st.mape(real, pred)


# ----------------------------------------------------------------------------- t-tests
REAL = np.array([10.0, 12.0, 14.0, 16.0])
PRED = np.array([9.0, 12.0, 12.0, 13.0])


def test_paired_t_by_formula() -> None:
    # d = [1, 0, 2, 3], mean 1.5; squared deviations 0.25+2.25+0.25+2.25 = 5, var = 5/3,
    # sd = 1.2909944, se = sd/sqrt(4) = 0.6454972, t = 1.5/0.6454972 = 2.3237900, df = 3
    res = st.paired_ttest(REAL, PRED)
    t_hand = 1.5 / (math.sqrt(5 / 3) / 2)
    assert t_hand == pytest.approx(2.3237900, abs=1e-7)
    assert res.statistic == pytest.approx(t_hand, rel=1e-12)
    assert res.df == 3
    assert res.mean_diff == pytest.approx(1.5)
    assert res.pvalue == pytest.approx(2 * sps.t.sf(t_hand, 3), rel=1e-12)
    assert 0.10 < res.pvalue < 0.11  # two-sided p for t = 2.32 on 3 df is 0.1027


def test_welch_by_formula() -> None:
    # x = [1,2,3]: mean 2, var 1; y = [2,4,6,8]: mean 5, var 20/3
    # se^2 = 1/3 + (20/3)/4 = 2 -> t = (2-5)/sqrt(2) = -2.1213203
    # df = 2^2 / ((1/3)^2/2 + (5/3)^2/3) = 4 / (1/18 + 25/27) = 4.0754717
    res = st.welch_ttest([1, 2, 3], [2, 4, 6, 8])
    assert res.statistic == pytest.approx(-3 / math.sqrt(2), rel=1e-12)
    assert res.df == pytest.approx(4 / (1 / 18 + 25 / 27), rel=1e-12)
    assert res.pvalue == pytest.approx(2 * sps.t.cdf(-3 / math.sqrt(2), res.df), rel=1e-9)


def test_ttests_refuse_degenerate_input() -> None:
    with pytest.raises(ValueError, match="at least 2"):
        st.paired_ttest([1.0], [2.0])
    with pytest.raises(ValueError, match="identical"):
        st.paired_ttest([1.0, 2.0], [0.0, 1.0])
    with pytest.raises(ValueError, match=">= 2"):
        st.welch_ttest([1.0], [2.0, 3.0])


# ----------------------------------------------------------------------------- TOST
def test_tost_by_formula() -> None:
    # d = [1,0,2,3]: mean 1.5, se 0.6454972, df 3. Margin 5 Wh:
    # t_lower = (1.5 + 5)/se = 10.06975, t_upper = (1.5 - 5)/se = -5.42218
    # p = max(P(T3 > 10.07), P(T3 < -5.42)) = P(T3 < -5.42) = 0.00614
    se = math.sqrt(5 / 3) / 2
    res = st.tost_paired(REAL, PRED, margin=5.0, margin_unit="wh")
    assert res.t_lower == pytest.approx(6.5 / se, rel=1e-9)
    assert res.t_upper == pytest.approx(-3.5 / se, rel=1e-9)
    p_hand = max(sps.t.sf(6.5 / se, 3), sps.t.cdf(-3.5 / se, 3))
    assert res.pvalue == pytest.approx(p_hand, rel=1e-9)
    assert res.equivalent and res.verdict == "equivalent"


def test_tost_margin_in_percent_of_mean_real() -> None:
    # mean(REAL) = 13 -> 5 % = 0.65 Wh; mean difference 1.5 > 0.65 -> cannot be equivalent
    res = st.tost_paired(REAL, PRED, margin=5.0, margin_unit="pct")
    assert res.margin_wh == pytest.approx(0.65)
    assert not res.equivalent and res.pvalue > 0.5


def test_tost_obvious_cases() -> None:
    rng = np.random.default_rng(3)
    real = 100 + rng.normal(0, 5, 60)
    close = real + 0.2 + rng.normal(0, 0.3, 60)  # 0.2 Wh bias, margin 5 Wh
    far = real - 20 + rng.normal(0, 0.3, 60)  # 20 Wh bias, margin 5 Wh
    assert st.tost_paired(real, close).pvalue < 1e-10
    assert st.tost_paired(real, far).pvalue > 0.999
    assert st.tost_ind(real, close).equivalent
    assert not st.tost_ind(real, far).equivalent


def test_nonsignificant_ttest_is_not_equivalence() -> None:
    # Large, noisy errors: mean difference 2 Wh, sd about 9 Wh. The t-test does not reject
    # (p > 0.05), yet TOST at +-1 Wh cannot show equivalence: p > 0.05 proves nothing.
    real = np.array([50.0, 60.0, 55.0, 65.0, 52.0, 58.0])
    pred = real - np.array([10.0, -8.0, 12.0, -6.0, 9.0, -5.0])
    assert st.paired_ttest(real, pred).pvalue > 0.05
    assert not st.tost_paired(real, pred, margin=1.0, margin_unit="wh").equivalent


def test_margin_validation() -> None:
    with pytest.raises(ValueError, match="margin_unit"):
        st.margin_to_wh([1.0], 5.0, "percent")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="positive"):
        st.margin_to_wh([1.0], -1.0, "wh")


# ----------------------------------------------------------------------------- bootstrap
def test_bootstrap_deterministic_with_seed() -> None:
    x = np.random.default_rng(0).normal(10, 2, 40)
    a = st.bootstrap_ci(x, np.mean, n_boot=500, seed=42)
    b = st.bootstrap_ci(x, np.mean, n_boot=500, seed=42)
    c = st.bootstrap_ci(x, np.mean, n_boot=500, seed=43)
    assert a == b
    assert a != c


def test_bootstrap_two_point_by_hand() -> None:
    # data [0, 1]: resampled means are 0 (p=1/4), 0.5 (p=1/2), 1 (p=1/4). The 2.5 % and
    # 97.5 % quantiles fall inside the 25 % point masses: CI = (0, 1).
    assert st.bootstrap_ci([0.0, 1.0], np.mean, n_boot=4000, seed=1) == (0.0, 1.0)


def test_bootstrap_constant_data() -> None:
    for method in ("percentile", "bca"):
        assert st.bootstrap_ci([3.0] * 10, np.mean, n_boot=200, method=method) == (3.0, 3.0)


def test_bootstrap_mean_matches_normal_theory() -> None:
    # n = 400, sd 2 -> se = 0.1, 95 % half width 0.196
    x = np.random.default_rng(5).normal(10, 2, 400)
    for method in ("percentile", "bca"):
        lo, hi = st.bootstrap_ci(x, np.mean, n_boot=3000, seed=7, method=method)
        half = 1.96 * x.std(ddof=1) / math.sqrt(x.size)
        assert lo < x.mean() < hi
        assert (hi - lo) / 2 == pytest.approx(half, rel=0.1)


def test_bootstrap_paired_mape() -> None:
    real = np.array([10.0, 20.0, 40.0, 30.0, 25.0])
    pred = real * np.array([1.1, 0.9, 1.0, 1.05, 0.95])  # errors 10, 10, 0, 5, 5 % -> MAPE 6 %
    lo, hi = st.bootstrap_ci((real, pred), st.mape, n_boot=2000, seed=0)
    assert st.mape(real, pred) == pytest.approx(6.0)
    assert 0.0 <= lo <= 6.0 <= hi <= 10.0
    lo2, hi2 = st.bootstrap_ci((real, pred), st.mape, n_boot=2000, seed=0, method="bca")
    assert 0.0 <= lo2 <= 6.0 <= hi2 <= 10.0


def test_bootstrap_bad_input() -> None:
    with pytest.raises(ValueError, match="differ in length"):
        st.bootstrap_ci(([1.0, 2.0], [1.0]), st.mape)
    with pytest.raises(ValueError, match="level"):
        st.bootstrap_ci([1.0, 2.0], level=1.5)
    with pytest.raises(ValueError, match="method"):
        st.bootstrap_ci([1.0, 2.0], method="basic")  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- spline
SPEEDS = np.arange(2.0, 17.0)


def parabola(v: np.ndarray) -> np.ndarray:
    # vertex at v = 8.3 m/s, minimum 50 Wh
    return 2.0 * (v - 8.3) ** 2 + 50.0


def test_spline_parabola_vertex() -> None:
    # A not-a-knot cubic spline reproduces any cubic (so a parabola) exactly.
    res = st.spline_optimum(SPEEDS, parabola(SPEEDS))
    assert res.v_opt == pytest.approx(8.3, abs=1e-6)
    assert res.e_min == pytest.approx(50.0, abs=1e-6)
    assert res.interior and res.n_used == 15 and res.excluded_speeds == ()


def test_spline_unsorted_input() -> None:
    order = np.random.default_rng(0).permutation(SPEEDS.size)
    res = st.spline_optimum(SPEEDS[order], parabola(SPEEDS)[order])
    assert res.v_opt == pytest.approx(8.3, abs=1e-6)


def test_spline_natural_close() -> None:
    res = st.spline_optimum(SPEEDS, parabola(SPEEDS), bc_type="natural")
    assert res.v_opt == pytest.approx(8.3, abs=0.05)
    assert res.bc_type == "natural"


def test_spline_boundary_minimum() -> None:
    # E = 100 - 3 v decreases over the whole range: the minimum is the last point, 16 m/s.
    res = st.spline_optimum(SPEEDS, 100.0 - 3.0 * SPEEDS)
    assert not res.interior and res.limit == "highest flown speed"
    assert res.v_opt == pytest.approx(16.0)
    assert res.e_min == pytest.approx(52.0)
    rising = st.spline_optimum(SPEEDS, 10.0 + SPEEDS)
    assert not rising.interior and rising.limit == "lowest flown speed"


def test_spline_excludes_infeasible_points() -> None:
    e = parabola(SPEEDS)
    e[-2:] = np.nan  # 15 and 16 m/s infeasible
    res = st.spline_optimum(SPEEDS, e)
    assert res.excluded_speeds == (15.0, 16.0)
    assert not res.gap_inside
    assert res.v_opt == pytest.approx(8.3, abs=1e-6) and res.interior
    e[10] = np.inf  # 12 m/s failed too: the curve is split there, no spline bridges it
    split = st.spline_optimum(SPEEDS, e)
    assert split.gap_inside and split.segment == (2.0, 11.0)
    assert split.v_opt == pytest.approx(8.3, abs=1e-6) and split.interior


def test_spline_never_bridges_a_failed_run() -> None:
    # Falling energy up to 14 m/s, 15 and 16 failed, then a lower point at 17: the old spline
    # through every finite point read an optimum between 14 and 17 across the failed runs.
    v = np.arange(10.0, 18.0)
    e = 100.0 - 2.0 * v
    e[5:7] = np.nan
    res = st.spline_optimum(v, e)
    assert res.segment == (10.0, 14.0)  # the run holding the lowest flown energy (10..14)
    assert not res.interior and res.limit == "next to a failed run at 15 m/s"
    assert res.v_opt == pytest.approx(14.0)


def test_interior_means_bracketed_by_flown_speeds() -> None:
    # The spline dips between the last two points although the last flown point is the lowest
    # but one: interior needs the lowest flown point to have flown neighbours on both sides.
    v = np.array([18.0, 20.0, 22.0, 24.0])
    e = np.array([230.0, 224.0, 221.0, 220.9])
    assert not st.spline_optimum(v, e).interior
    e2 = np.array([230.0, 224.0, 220.0, 221.0])
    assert st.spline_optimum(v, e2).interior


def test_spline_value_reads_one_flown_run_only() -> None:
    e = parabola(SPEEDS)
    e[6] = np.nan  # 8 m/s failed
    assert math.isnan(st.spline_value(SPEEDS, e, 8.0))
    assert math.isnan(st.spline_value(SPEEDS, e, 7.5))  # between a valid and a failed point
    assert st.spline_value(SPEEDS, e, 12.5) == pytest.approx(parabola(np.array(12.5)), rel=1e-9)
    assert math.isnan(st.spline_value(SPEEDS, e, 20.0))  # beyond the flown speeds
    assert math.isnan(st.spline_value(SPEEDS, e, math.nan))


def test_spline_bad_input() -> None:
    with pytest.raises(ValueError, match="at least 4"):
        st.spline_optimum([2.0, 3.0, 4.0, 5.0], [1.0, np.nan, 2.0, 3.0])
    with pytest.raises(ValueError, match="duplicate"):
        st.spline_optimum([2.0, 3.0, 3.0, 5.0, 6.0], [1.0, 2.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="equal length"):
        st.spline_optimum([2.0, 3.0], [1.0])


# ----------------------------------------------------------------------------- penalties, MC
def test_penalty_pct() -> None:
    # (110 - 100)/100 = +10 %; (90 - 100)/100 = -10 %
    assert st.penalty_pct(110.0, 100.0) == pytest.approx(10.0)
    np.testing.assert_allclose(st.penalty_pct([110.0, 90.0], 100.0), [10.0, -10.0])
    with pytest.raises(ValueError, match="positive"):
        st.penalty_pct(1.0, 0.0)


def test_interval_summary_by_hand() -> None:
    # 0..100: median 50; linear-interpolated 2.5th percentile at position 2.5 -> 2.5; 97.5 -> 97.5
    draws = np.append(np.arange(101.0), [np.nan, np.inf])
    s = st.interval_summary(draws)
    assert (s.median, s.lo, s.hi) == pytest.approx((50.0, 2.5, 97.5))
    assert s.n == 101 and s.n_nonfinite == 2
    with pytest.raises(ValueError, match="no finite"):
        st.interval_summary([np.nan])


# ----------------------------------------------------------------------------- Table 2
def _validation_frame() -> pd.DataFrame:
    rng = np.random.default_rng(11)
    rows = []
    for payload, bias in ((0, 0.0), (250, 0.02), (500, 0.10)):
        real = 40 + payload / 50 + rng.normal(0, 3, 30)
        sim = real * (1 - bias) + rng.normal(0, 0.5, 30)
        rows.append(
            pd.DataFrame({"payload_g": payload, "energy_real_wh": real, "energy_sim_wh": sim})
        )
    rows.append(
        pd.DataFrame({"payload_g": [750], "energy_real_wh": [60.0], "energy_sim_wh": [57.0]})
    )
    return pd.concat(rows, ignore_index=True)


def test_table2_columns_and_values() -> None:
    fr = _validation_frame()
    t2 = st.table2(fr, n_boot=500, seed=3)
    assert list(t2["payload_g"]) == [0, 250, 500, 750]
    assert list(t2["n"]) == [30, 30, 30, 1]
    g0 = fr[fr.payload_g == 0]
    assert t2.loc[0, "mape_pct"] == pytest.approx(st.mape(g0.energy_real_wh, g0.energy_sim_wh))
    assert t2.loc[0, "sd_real_wh"] == pytest.approx(g0.energy_real_wh.std(ddof=1))
    # unbiased group: equivalent at 5 %; 10 % biased group: not equivalent, t-test rejects
    assert t2.loc[0, "tost_verdict"] == "equivalent"
    assert t2.loc[2, "tost_verdict"] == "not shown equivalent"
    assert t2.loc[2, "paired_p"] < 1e-6
    assert t2.loc[0, "mape_ci_lo"] <= t2.loc[0, "mape_pct"] <= t2.loc[0, "mape_ci_hi"]
    # the single 750 g flight: MAPE only, no interval or tests
    assert t2.loc[3, "mape_pct"] == pytest.approx(5.0)
    assert np.isnan(t2.loc[3, "paired_p"]) and "no interval" in t2.loc[3, "note"]


def test_table2_deterministic_and_group_seeded() -> None:
    fr = _validation_frame()
    a = st.table2(fr, n_boot=300, seed=1)
    b = st.table2(fr, n_boot=300, seed=1)
    pd.testing.assert_frame_equal(a, b)
    # a group's interval does not depend on which other groups are present
    only = st.table2(fr[fr.payload_g == 250], n_boot=300, seed=1)
    assert only.loc[0, "mape_ci_lo"] == a.loc[1, "mape_ci_lo"]


def test_table2_missing_column() -> None:
    with pytest.raises(ValueError, match="energy_sim_wh"):
        st.table2(pd.DataFrame({"payload_g": [0], "energy_real_wh": [1.0]}))
