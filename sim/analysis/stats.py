"""Statistics for the validation and optimisation experiments.

Everything here is a small, pure function of its inputs (plus an explicit seed where
resampling is involved), so that the same inputs and seed give bit-identical outputs.

Formulas
--------
- MAPE, Choi (2026) Eq. (2): ``MAPE = 100/n * sum_i |(E_real,i - E_sim,i) / E_real,i|``.
- Percentile bootstrap (Efron & Tibshirani 1993, *An Introduction to the Bootstrap*, ch. 13)
  and BCa (ibid. ch. 14; bias ``z0 = Phi^-1(#{theta*_b < theta_hat}/B)``, acceleration from the
  jackknife ``a = sum (tbar - t_i)^3 / (6 (sum (tbar - t_i)^2)^1.5)``).
- Paired t-test: ``t = mean(d) / (sd(d)/sqrt(n))``, ``d = real - pred``, ``df = n - 1``.
- Welch t-test: ``t = (mean(x) - mean(y)) / sqrt(s_x^2/n_x + s_y^2/n_y)``, Welch-Satterthwaite df.
- TOST (Schuirmann 1987, J. Pharmacokinet. Biopharm. 15:657): two one-sided t-tests of
  ``H0: mu_d <= -margin`` and ``H0: mu_d >= +margin``; p_TOST = max of the two one-sided p.

Why a t-test with p > 0.05 shows nothing, and which margin to use
------------------------------------------------------------------
A t-test's null hypothesis is "no difference". Failing to reject it (p > 0.05) is absence of
evidence, not evidence of agreement: with a noisy quantity (the real M100 energies scatter by
about 6 Wh per payload group, Choi 2026 Table 2) or a small sample, a large bias goes undetected,
and a *worse* simulator (more scatter in its errors) yields a *larger* p-value. Equivalence must
be the alternative hypothesis, which is what TOST does: p_TOST < 0.05 means the mean difference
lies inside ``(-margin, +margin)`` at the 5 % level. The margin has to be fixed *before* looking at
the results. We suggest +-5 % of the group's mean real energy (``margin_unit="pct"``): it is
slightly above the repeat-flight scatter of identical conditions in the dataset (the empirical
floor, about 4 %), so it asks the simulator to be as good as the data allow, and it is far tighter
than the 10-15 % the literature calls acceptable for planning (Choi 2026 sec. 1). A margin in Wh
(``margin_unit="wh"``) is supported for absolute tolerances; percent is preferred because the
groups differ in mean energy.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike


class _Lazy:
    """A module imported on first use: scipy's and statsmodels' imports cost ~0.5 s, which
    every pipeline job importing this module would pay (most use only :func:`mape`)."""

    def __init__(self, name: str) -> None:
        self._name = name

    def __getattr__(self, attr: str) -> object:
        import importlib

        return getattr(importlib.import_module(self._name), attr)


interpolate = _Lazy("scipy.interpolate")
optimize = _Lazy("scipy.optimize")
sps = _Lazy("scipy.stats")
_weightstats = _Lazy("statsmodels.stats.weightstats")


def ttost_paired(*args: object, **kw: object) -> object:
    """statsmodels' ``ttost_paired``."""
    return _weightstats.ttost_paired(*args, **kw)


def ttost_ind(*args: object, **kw: object) -> object:
    """statsmodels' ``ttost_ind``."""
    return _weightstats.ttost_ind(*args, **kw)


__all__ = [
    "IntervalSummary",
    "SplineOptimum",
    "TestResult",
    "TostResult",
    "bootstrap_ci",
    "interval_summary",
    "mape",
    "margin_to_wh",
    "paired_ttest",
    "penalty_pct",
    "spline_optimum",
    "table2",
    "tost_ind",
    "tost_paired",
    "welch_ttest",
]

#: Default significance level of the tests (conventional 5 %).
DEFAULT_ALPHA = 0.05
#: Suggested TOST equivalence margin, percent of the mean real energy (see module docstring).
DEFAULT_MARGIN_PCT = 5.0


# --------------------------------------------------------------------------- input checks
def _as_1d(x: ArrayLike, name: str) -> np.ndarray:
    """Return ``x`` as a finite 1-D float array or raise ``ValueError`` naming it."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} is empty")
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ValueError(
            f"{name} contains {int(bad.sum())} non-finite value(s) (NaN/inf) at positions "
            f"{np.flatnonzero(bad)[:10].tolist()}"
        )
    return arr


def _pair(real: ArrayLike, pred: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r = _as_1d(real, "real")
    p = _as_1d(pred, "pred")
    if r.shape != p.shape:
        raise ValueError(f"real and pred differ in length: {r.size} vs {p.size}")
    return r, p


# --------------------------------------------------------------------------- MAPE
def mape(real: ArrayLike, pred: ArrayLike) -> float:
    """Mean absolute percentage error, Choi (2026) Eq. (2), in percent.

    ``MAPE = 100/n * sum_i |(real_i - pred_i) / real_i|``.

    Raises ``ValueError`` for empty input, a length mismatch, NaN/inf values, or a zero in
    ``real`` (the percentage error is undefined there).
    """
    r, p = _pair(real, pred)
    zero = r == 0.0
    if zero.any():
        raise ValueError(
            f"real contains {int(zero.sum())} zero value(s) at positions "
            f"{np.flatnonzero(zero)[:10].tolist()}; MAPE is undefined"
        )
    return float(np.mean(np.abs((r - p) / r)) * 100.0)


# --------------------------------------------------------------------------- bootstrap
def bootstrap_ci(
    data: ArrayLike | tuple[ArrayLike, ...],
    statistic: Callable[..., float] = np.mean,
    n_boot: int = 2000,
    seed: int = 0,
    level: float = 0.95,
    method: Literal["percentile", "bca"] = "percentile",
) -> tuple[float, float]:
    """Bootstrap confidence interval ``(lo, hi)`` of ``statistic``.

    ``data`` is one 1-D array, or a tuple of equal-length 1-D arrays that are resampled
    *jointly* by row (paired data, e.g. ``(real, pred)`` with ``statistic=mape``);
    ``statistic`` receives as many arrays as ``data`` holds. Resampling uses
    ``np.random.default_rng(seed)``: same inputs and seed give the identical interval.

    ``method="percentile"``: the ``(1-level)/2`` and ``(1+level)/2`` quantiles of the bootstrap
    distribution (Efron & Tibshirani 1993, ch. 13). ``method="bca"``: bias-corrected and
    accelerated percentiles (ibid. ch. 14), ``alpha_j = Phi(z0 + (z0 + z_j)/(1 - a (z0 + z_j)))``
    with the jackknife acceleration ``a``; it costs ``n`` extra evaluations of ``statistic``.
    """
    arrays = tuple(data) if isinstance(data, tuple) else (data,)
    cols = [_as_1d(a, f"data[{i}]") for i, a in enumerate(arrays)]
    n = cols[0].size
    if any(c.size != n for c in cols):
        raise ValueError(f"bootstrap data arrays differ in length: {[c.size for c in cols]}")
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")
    if n_boot < 1:
        raise ValueError(f"n_boot must be >= 1, got {n_boot}")
    if method not in ("percentile", "bca"):
        raise ValueError(f"method must be 'percentile' or 'bca', got {method!r}")

    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(n_boot, n))
    boot = np.array([float(statistic(*(c[row] for c in cols))) for row in idx])
    alpha = (1.0 - level) / 2.0
    if method == "percentile":
        lo, hi = np.quantile(boot, [alpha, 1.0 - alpha])
        return float(lo), float(hi)

    theta = float(statistic(*cols))
    # Bias correction; ties counted half so a degenerate distribution gives z0 = 0.
    prop = (np.sum(boot < theta) + 0.5 * np.sum(boot == theta)) / n_boot
    prop = min(max(prop, 1.0 / (2 * n_boot)), 1.0 - 1.0 / (2 * n_boot))
    z0 = sps.norm.ppf(prop)
    if n < 3:
        accel = 0.0
    else:
        keep = ~np.eye(n, dtype=bool)
        jack = np.array([float(statistic(*(c[keep[i]] for c in cols))) for i in range(n)])
        dev = jack.mean() - jack
        denom = 6.0 * float(np.sum(dev**2)) ** 1.5
        accel = float(np.sum(dev**3)) / denom if denom > 0 else 0.0
    z = sps.norm.ppf([alpha, 1.0 - alpha])
    adj = sps.norm.cdf(z0 + (z0 + z) / (1.0 - accel * (z0 + z)))
    lo, hi = np.quantile(boot, adj)
    return float(lo), float(hi)


# --------------------------------------------------------------------------- t-tests, TOST
@dataclass(frozen=True)
class TestResult:
    """Result of a two-sided t-test (``mean_diff`` is ``mean(real) - mean(pred)``)."""

    statistic: float
    pvalue: float
    df: float
    mean_diff: float
    n: int


@dataclass(frozen=True)
class TostResult:
    """Result of a TOST equivalence test.

    ``pvalue`` is the TOST p-value (max of the two one-sided p); ``equivalent`` is
    ``pvalue < alpha``; ``margin_wh`` is the margin actually used, in Wh (the data's unit).
    """

    pvalue: float
    p_lower: float
    p_upper: float
    t_lower: float
    t_upper: float
    df: float
    margin_wh: float
    mean_diff: float
    alpha: float
    equivalent: bool

    @property
    def verdict(self) -> str:
        """``"equivalent"`` or ``"not shown equivalent"`` at ``alpha``."""
        return "equivalent" if self.equivalent else "not shown equivalent"


def paired_ttest(real: ArrayLike, pred: ArrayLike) -> TestResult:
    """Paired two-sided t-test of ``mean(real - pred) = 0`` (scipy.stats.ttest_rel).

    ``t = mean(d) / (sd(d) / sqrt(n))`` with ``d = real - pred``, ``sd`` with ``ddof=1``,
    ``df = n - 1``. Needs ``n >= 2`` and non-constant differences.
    """
    r, p = _pair(real, pred)
    if r.size < 2:
        raise ValueError(f"paired t-test needs at least 2 pairs, got {r.size}")
    d = r - p
    if np.all(d == d[0]):
        raise ValueError("paired t-test undefined: all differences are identical (sd = 0)")
    res = sps.ttest_rel(r, p)
    return TestResult(
        float(res.statistic), float(res.pvalue), float(r.size - 1), float(d.mean()), int(r.size)
    )


def welch_ttest(real: ArrayLike, pred: ArrayLike) -> TestResult:
    """Welch's unequal-variance two-sided t-test (scipy.stats.ttest_ind, equal_var=False).

    ``t = (mean(x) - mean(y)) / sqrt(s_x^2/n_x + s_y^2/n_y)``; Welch-Satterthwaite
    ``df = (s_x^2/n_x + s_y^2/n_y)^2 / ((s_x^2/n_x)^2/(n_x-1) + (s_y^2/n_y)^2/(n_y-1))``.
    The samples may differ in length. It ignores the pairing, so it is the weaker test here.
    """
    x = _as_1d(real, "real")
    y = _as_1d(pred, "pred")
    if x.size < 2 or y.size < 2:
        raise ValueError(f"Welch t-test needs >= 2 values per sample, got {x.size} and {y.size}")
    vx, vy = x.var(ddof=1) / x.size, y.var(ddof=1) / y.size
    if vx + vy == 0.0:
        raise ValueError("Welch t-test undefined: both samples are constant")
    res = sps.ttest_ind(x, y, equal_var=False)
    df = (vx + vy) ** 2 / (vx**2 / (x.size - 1) + vy**2 / (y.size - 1))
    return TestResult(
        float(res.statistic),
        float(res.pvalue),
        float(df),
        float(x.mean() - y.mean()),
        int(x.size + y.size),
    )


def margin_to_wh(real: ArrayLike, margin: float, margin_unit: Literal["pct", "wh"]) -> float:
    """Convert an equivalence margin to Wh: ``pct`` -> ``margin/100 * mean(real)``."""
    if not (np.isfinite(margin) and margin > 0):
        raise ValueError(f"margin must be a positive finite number, got {margin}")
    if margin_unit == "wh":
        return float(margin)
    if margin_unit == "pct":
        return float(margin / 100.0 * abs(np.mean(_as_1d(real, "real"))))
    raise ValueError(f"margin_unit must be 'pct' or 'wh', got {margin_unit!r}")


def _tost_result(out: tuple, margin_wh: float, mean_diff: float, alpha: float) -> TostResult:
    pval, (t1, p1, df1), (t2, p2, _df2) = out
    pval = float(pval)
    return TostResult(
        pval,
        float(p1),
        float(p2),
        float(t1),
        float(t2),
        float(df1),
        margin_wh,
        mean_diff,
        alpha,
        bool(pval < alpha),
    )


def tost_paired(
    real: ArrayLike,
    pred: ArrayLike,
    margin: float = DEFAULT_MARGIN_PCT,
    margin_unit: Literal["pct", "wh"] = "pct",
    alpha: float = DEFAULT_ALPHA,
) -> TostResult:
    """Paired TOST equivalence test (statsmodels ``ttost_paired``).

    Tests ``H0: |mean(real - pred)| >= m`` against ``H1: -m < mean(real - pred) < m`` with
    ``m = margin`` Wh (``margin_unit="wh"``) or ``m = margin/100 * mean(real)``
    (``margin_unit="pct"``, the default, 5 %; see the module docstring for why).
    """
    r, p = _pair(real, pred)
    if r.size < 2:
        raise ValueError(f"TOST needs at least 2 pairs, got {r.size}")
    m = margin_to_wh(r, margin, margin_unit)
    return _tost_result(ttost_paired(r, p, -m, m), m, float(np.mean(r - p)), alpha)


def tost_ind(
    real: ArrayLike,
    pred: ArrayLike,
    margin: float = DEFAULT_MARGIN_PCT,
    margin_unit: Literal["pct", "wh"] = "pct",
    alpha: float = DEFAULT_ALPHA,
    usevar: Literal["unequal", "pooled"] = "unequal",
) -> TostResult:
    """Two-sample TOST equivalence test (statsmodels ``ttost_ind``, Welch by default).

    Same hypotheses as :func:`tost_paired` for ``mean(real) - mean(pred)``, ignoring pairing.
    """
    x = _as_1d(real, "real")
    y = _as_1d(pred, "pred")
    if x.size < 2 or y.size < 2:
        raise ValueError(f"TOST needs >= 2 values per sample, got {x.size} and {y.size}")
    m = margin_to_wh(x, margin, margin_unit)
    out = ttost_ind(x, y, -m, m, usevar=usevar)
    return _tost_result(out, m, float(x.mean() - y.mean()), alpha)


# --------------------------------------------------------------------------- spline optimum
@dataclass(frozen=True)
class SplineOptimum:
    """Minimum of a cubic spline through an energy-speed curve.

    ``interior`` is False when the minimum sits on the first or last *valid* speed, i.e. the
    curve has no interior optimum in the sampled range. ``excluded_speeds`` lists points dropped
    because their energy was NaN/inf (infeasible); ``gap_inside`` is True when such a point lies
    strictly between valid speeds (the spline then bridges a gap and the caller should say so).
    """

    v_opt: float
    e_min: float
    interior: bool
    n_used: int
    excluded_speeds: tuple[float, ...]
    gap_inside: bool
    bc_type: str


#: Number of points of the fine grid on which the spline minimum is first located.
SPLINE_GRID_POINTS = 4001
#: Absolute tolerance (m/s) of the bounded scalar refinement of the spline minimum.
SPLINE_XATOL = 1e-10


def spline_optimum(
    speeds: ArrayLike,
    energies: ArrayLike,
    bc_type: Literal["not-a-knot", "natural"] = "not-a-knot",
) -> SplineOptimum:
    """Energy-optimal speed from a cubic spline through ``(speeds, energies)``.

    ``scipy.interpolate.CubicSpline`` (``bc_type`` "not-a-knot", the default, or "natural")
    through the valid points; the minimum is located on a grid of ``SPLINE_GRID_POINTS`` points
    over the valid speed range and refined with ``scipy.optimize.minimize_scalar`` (bounded) on
    the two neighbouring grid cells. Points whose energy is NaN/inf (infeasible) are excluded and
    reported. Raises ``ValueError`` on fewer than 4 valid points, duplicate speeds, non-finite
    speeds or mismatched lengths. A not-a-knot spline reproduces any cubic exactly, so a sampled
    parabola returns its vertex to rounding error.
    """
    v = np.asarray(speeds, dtype=float)
    e = np.asarray(energies, dtype=float)
    if v.ndim != 1 or e.ndim != 1 or v.shape != e.shape:
        raise ValueError(f"speeds and energies must be 1-D and equal length: {v.shape}, {e.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("speeds contains non-finite values")
    if bc_type not in ("not-a-knot", "natural"):
        raise ValueError(f"bc_type must be 'not-a-knot' or 'natural', got {bc_type!r}")
    order = np.argsort(v, kind="stable")
    v, e = v[order], e[order]
    if np.any(np.diff(v) == 0):
        raise ValueError(f"duplicate speeds: {np.unique(v[1:][np.diff(v) == 0]).tolist()}")
    ok = np.isfinite(e)
    if ok.sum() < 4:
        raise ValueError(
            f"spline optimum needs at least 4 valid (finite-energy) points, got {int(ok.sum())} "
            f"of {v.size}"
        )
    excluded = tuple(float(s) for s in v[~ok])
    vv, ee = v[ok], e[ok]
    gap_inside = bool(np.any((v[~ok] > vv[0]) & (v[~ok] < vv[-1])))
    spline = interpolate.CubicSpline(vv, ee, bc_type=bc_type)
    grid = np.linspace(vv[0], vv[-1], SPLINE_GRID_POINTS)
    vals = spline(grid)
    i = int(np.argmin(vals))
    if i == 0 or i == grid.size - 1:
        v_opt = float(grid[i])
        return SplineOptimum(
            v_opt, float(spline(v_opt)), False, int(vv.size), excluded, gap_inside, bc_type
        )
    res = optimize.minimize_scalar(
        lambda x: float(spline(x)),
        bounds=(float(grid[i - 1]), float(grid[i + 1])),
        method="bounded",
        options={"xatol": SPLINE_XATOL},
    )
    v_opt = float(res.x) if res.fun <= vals[i] else float(grid[i])
    return SplineOptimum(
        v_opt, float(spline(v_opt)), True, int(vv.size), excluded, gap_inside, bc_type
    )


# --------------------------------------------------------------------------- penalties, MC
def penalty_pct(e: ArrayLike, e_base: ArrayLike) -> np.ndarray | float:
    """Energy penalty relative to a baseline, percent: ``100 * (e - e_base) / e_base``.

    Broadcasts; returns a float for scalar inputs. Raises if any baseline is not positive.
    """
    ea = np.asarray(e, dtype=float)
    ba = np.asarray(e_base, dtype=float)
    if np.any(~np.isfinite(ba)) or np.any(ba <= 0):
        raise ValueError("e_base must be positive and finite")
    out = 100.0 * (ea - ba) / ba
    return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class IntervalSummary:
    """Median and central interval of Monte Carlo draws (non-finite draws are counted)."""

    median: float
    lo: float
    hi: float
    n: int
    n_nonfinite: int
    level: float


def interval_summary(draws: ArrayLike, level: float = 0.95) -> IntervalSummary:
    """Median and the ``(1-level)/2``, ``(1+level)/2`` percentiles (2.5/97.5 % by default).

    Non-finite draws (e.g. infeasible Monte Carlo samples) are excluded and counted in
    ``n_nonfinite``; raises if no finite draw remains.
    """
    d = np.asarray(draws, dtype=float).ravel()
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")
    fin = np.isfinite(d)
    if not fin.any():
        raise ValueError(f"no finite draws among {d.size}")
    a = (1.0 - level) / 2.0
    lo, med, hi = np.percentile(d[fin], [100 * a, 50.0, 100 * (1 - a)])
    return IntervalSummary(
        float(med), float(lo), float(hi), int(fin.sum()), int((~fin).sum()), level
    )


# --------------------------------------------------------------------------- Table 2
def _group_seed(seed: int, key: object) -> int:
    """Seed for one group derived from the group's key, not from its position."""
    digest = [ord(c) for c in repr(key)]
    return int(np.random.SeedSequence([int(seed), *digest]).generate_state(1)[0])


def table2(
    frame: pd.DataFrame,
    margin: float = DEFAULT_MARGIN_PCT,
    margin_unit: Literal["pct", "wh"] = "pct",
    n_boot: int = 2000,
    seed: int = 0,
    level: float = 0.95,
    alpha: float = DEFAULT_ALPHA,
    group_col: str = "payload_g",
    real_col: str = "energy_real_wh",
    sim_col: str = "energy_sim_wh",
    min_n_tests: int = 3,
) -> pd.DataFrame:
    """Paper Table 2, done properly: one row per ``group_col`` value (payload).

    Columns: ``payload_g, n, mape_pct, mape_ci_lo, mape_ci_hi`` (percentile bootstrap at
    ``level`` of Eq. (2), flights resampled in pairs, seed derived from the group key),
    ``mean_real_wh, mean_sim_wh, sd_real_wh`` (ddof=1), ``mean_diff_wh`` (real - sim),
    ``paired_t, paired_p, welch_t, welch_p, tost_margin_wh, tost_p, tost_verdict`` (paired TOST
    at ``margin`` ``margin_unit``), ``note``. Groups with fewer than ``min_n_tests`` flights get
    NaN for the interval and the tests, with a note saying so.
    """
    missing = [c for c in (group_col, real_col, sim_col) if c not in frame.columns]
    if missing:
        raise ValueError(f"table2: frame lacks column(s) {missing}; has {list(frame.columns)}")
    if frame.empty:
        raise ValueError("table2: frame is empty")
    rows = []
    nan = float("nan")
    for key, g in frame.groupby(group_col, sort=True):
        r = g[real_col].to_numpy(float)
        s = g[sim_col].to_numpy(float)
        row: dict[str, object] = {group_col: key, "n": int(r.size), "mape_pct": mape(r, s)}
        row.update(
            mean_real_wh=float(r.mean()),
            mean_sim_wh=float(s.mean()),
            sd_real_wh=float(r.std(ddof=1)) if r.size > 1 else nan,
            mean_diff_wh=float(np.mean(r - s)),
        )
        if r.size < min_n_tests:
            row.update(
                mape_ci_lo=nan,
                mape_ci_hi=nan,
                paired_t=nan,
                paired_p=nan,
                welch_t=nan,
                welch_p=nan,
                tost_margin_wh=nan,
                tost_p=nan,
                tost_verdict="n/a",
                note=f"n={r.size} < {min_n_tests}: no interval or tests",
            )
        else:
            lo, hi = bootstrap_ci(
                (r, s), mape, n_boot=n_boot, seed=_group_seed(seed, key), level=level
            )
            pt = paired_ttest(r, s)
            wt = welch_ttest(r, s)
            tt = tost_paired(r, s, margin=margin, margin_unit=margin_unit, alpha=alpha)
            row.update(
                mape_ci_lo=lo,
                mape_ci_hi=hi,
                paired_t=pt.statistic,
                paired_p=pt.pvalue,
                welch_t=wt.statistic,
                welch_p=wt.pvalue,
                tost_margin_wh=tt.margin_wh,
                tost_p=tt.pvalue,
                tost_verdict=tt.verdict,
                note="",
            )
        rows.append(row)
    cols = [
        group_col,
        "n",
        "mape_pct",
        "mape_ci_lo",
        "mape_ci_hi",
        "mean_real_wh",
        "mean_sim_wh",
        "sd_real_wh",
        "mean_diff_wh",
        "paired_t",
        "paired_p",
        "welch_t",
        "welch_p",
        "tost_margin_wh",
        "tost_p",
        "tost_verdict",
        "note",
    ]
    out = pd.DataFrame(rows)[cols]
    out.attrs.update(
        margin=margin, margin_unit=margin_unit, alpha=alpha, level=level, n_boot=n_boot, seed=seed
    )
    return out
