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

import math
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
    "detectable_bias",
    "interval_summary",
    "linear_trend",
    "mape",
    "margin_to_wh",
    "paired_ttest",
    "penalty_pct",
    "spline_optimum",
    "spline_value",
    "table2",
    "tost_ind",
    "tost_paired",
    "welch_ttest",
]

#: Default significance level of the tests (conventional 5 %).
DEFAULT_ALPHA = 0.05
#: Fewest flights (or clusters) a Table 2 group needs for an interval and the tests.
DEFAULT_MIN_N = 3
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
    groups: ArrayLike | None = None,
) -> tuple[float, float]:
    """Bootstrap confidence interval ``(lo, hi)`` of ``statistic``.

    ``data`` is one 1-D array, or a tuple of equal-length 1-D arrays that are resampled
    *jointly* by row (paired data, e.g. ``(real, pred)`` with ``statistic=mape``);
    ``statistic`` receives as many arrays as ``data`` holds. Resampling uses
    ``np.random.default_rng(seed)``: same inputs and seed give the identical interval.

    ``groups`` (one label per row) makes it a *cluster* bootstrap (Davison & Hinkley 1997,
    *Bootstrap Methods and their Application*, sec. 3.8): the distinct groups are resampled with
    replacement, each drawn group contributing all its rows, so rows that are not independent
    of each other (flights of one condition) move together. Groups are taken in the sorted
    order of their labels (``repr`` for labels of mixed types: independent of the row order);
    BCa's jackknife then deletes one group at a time. Without ``groups`` every row is its own
    group (the i.i.d. bootstrap).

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

    members = _cluster_members(groups, n)
    rng = np.random.default_rng(seed)
    if members is None:
        idx = list(rng.integers(0, n, size=(n_boot, n)))
    else:
        pick = rng.integers(0, len(members), size=(n_boot, len(members)))
        idx = [np.concatenate([members[j] for j in row]) for row in pick]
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
    units = [np.array([i]) for i in range(n)] if members is None else members
    if len(units) < 3:
        accel = 0.0
    else:
        keep = [np.setdiff1d(np.arange(n), u) for u in units]
        jack = np.array([float(statistic(*(c[k] for c in cols))) for k in keep])
        dev = jack.mean() - jack
        denom = 6.0 * float(np.sum(dev**2)) ** 1.5
        accel = float(np.sum(dev**3)) / denom if denom > 0 else 0.0
    z = sps.norm.ppf([alpha, 1.0 - alpha])
    adj = sps.norm.cdf(z0 + (z0 + z) / (1.0 - accel * (z0 + z)))
    lo, hi = np.quantile(boot, adj)
    return float(lo), float(hi)


def _cluster_members(groups: ArrayLike | None, n: int) -> list[np.ndarray] | None:
    """Row indices of each group (groups in sorted label order), None without groups."""
    if groups is None:
        return None
    labels = np.asarray(groups, dtype=object).ravel()
    if labels.size != n:
        raise ValueError(f"groups has {labels.size} labels for {n} rows")
    if any(g is None or (isinstance(g, float) and np.isnan(g)) for g in labels):
        raise ValueError("groups contains empty labels (None/NaN)")
    keys = [g.item() if isinstance(g, np.generic) else g for g in labels]
    try:
        order = sorted(set(keys))
    except TypeError:  # labels of mixed types: their repr
        order = sorted(set(keys), key=repr)
    pos = {k: i for i, k in enumerate(order)}
    code = np.array([pos[k] for k in keys])
    return [np.flatnonzero(code == i) for i in range(len(order))]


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

    The spline is drawn only through the contiguous run of valid points (finite energy) that
    holds the lowest flown energy among the runs of at least ``SPLINE_MIN_SEGMENT`` points: a
    failed point (NaN/inf energy) ends a run, and no curve is ever drawn across one.
    ``interior`` is True only when that lowest point has valid flown
    neighbours on both sides (the minimum is bracketed by flown speeds); otherwise ``limit``
    says which end it sits at: ``"lowest flown speed"``, ``"highest flown speed"``, or
    ``"next to a failed run at X m/s"``. ``excluded_speeds`` lists the failed points;
    ``gap_inside`` is True when one lies strictly between valid speeds (the curve is then split
    there).
    """

    v_opt: float
    e_min: float
    interior: bool
    n_used: int
    excluded_speeds: tuple[float, ...]
    gap_inside: bool
    bc_type: str
    limit: str = ""
    segment: tuple[float, float] = (float("nan"), float("nan"))


#: Number of points of the fine grid on which the spline minimum is first located.
SPLINE_GRID_POINTS = 4001
#: Absolute tolerance (m/s) of the bounded scalar refinement of the spline minimum.
SPLINE_XATOL = 1e-10
#: Fewest valid points of the curve, and of the run holding the minimum, for a spline optimum.
SPLINE_MIN_POINTS = 4
SPLINE_MIN_SEGMENT = 3
#: Flown points either side of the lowest flown energy whose spline locates an interior optimum
#: (a local interpolant: a far, steep end of the curve cannot move it).
SPLINE_HALF_WINDOW = 4


def _valid_runs(ok: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) index ranges of the contiguous runs of True in ``ok``."""
    runs, start = [], None
    for i, flag in enumerate(ok):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            runs.append((start, i))
            start = None
    if start is not None:
        runs.append((start, len(ok)))
    return runs


def spline_optimum(
    speeds: ArrayLike,
    energies: ArrayLike,
    bc_type: Literal["not-a-knot", "natural"] = "not-a-knot",
) -> SplineOptimum:
    """Energy-optimal speed from a cubic spline through ``(speeds, energies)``.

    ``scipy.interpolate.CubicSpline`` (``bc_type`` "not-a-knot", the default, or "natural")
    through the contiguous run of valid points holding the lowest flown energy (class
    docstring); an interior minimum is located, on the spline of the ``SPLINE_HALF_WINDOW``
    flown points either side of the lowest flown energy, on a grid of ``SPLINE_GRID_POINTS``
    points between that point's flown neighbours (over the whole run when that point ends it)
    and refined with ``scipy.optimize.minimize_scalar`` (bounded) on the two neighbouring grid
    cells. Raises ``ValueError`` on fewer than ``SPLINE_MIN_POINTS`` valid points in all or
    ``SPLINE_MIN_SEGMENT`` in that run, duplicate speeds, non-finite speeds or mismatched
    lengths. A not-a-knot spline reproduces any cubic exactly, so a sampled parabola returns
    its vertex to rounding error.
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
    if ok.sum() < SPLINE_MIN_POINTS:
        raise ValueError(
            f"spline optimum needs at least {SPLINE_MIN_POINTS} valid (finite-energy) points, "
            f"got {int(ok.sum())} of {v.size}"
        )
    excluded = tuple(float(s) for s in v[~ok])
    valid_v = v[ok]
    gap_inside = bool(np.any((v[~ok] > valid_v[0]) & (v[~ok] < valid_v[-1])))
    runs = [(a, b) for a, b in _valid_runs(ok) if b - a >= SPLINE_MIN_SEGMENT]
    if not runs:
        raise ValueError(
            f"no run of {SPLINE_MIN_SEGMENT} consecutive valid points between failed ones"
        )
    lo, hi = min(runs, key=lambda r: float(np.min(e[r[0] : r[1]])))
    i_low = lo + int(np.argmin(e[lo:hi]))
    vv, ee = v[lo:hi], e[lo:hi]
    if lo < i_low < hi - 1:
        limit = ""
    elif i_low == lo:
        limit = f"next to a failed run at {v[lo - 1]:g} m/s" if lo > 0 else "lowest flown speed"
    else:
        limit = f"next to a failed run at {v[hi]:g} m/s" if hi < v.size else "highest flown speed"
    interior = not limit
    if interior:
        # an interior optimum is read from the spline of the flown points around the lowest
        # flown energy, between its flown neighbours: a spline through a whole curve that rises
        # steeply at one end (the paper's eta_prop(v) -> 0) rings everywhere, by orders of
        # magnitude more than the curvature of the minimum
        a = max(lo, i_low - SPLINE_HALF_WINDOW)
        b = min(hi, i_low + SPLINE_HALF_WINDOW + 1)
        spline = interpolate.CubicSpline(v[a:b], e[a:b], bc_type=bc_type)
        grid = np.linspace(v[i_low - 1], v[i_low + 1], SPLINE_GRID_POINTS)
    else:
        spline = interpolate.CubicSpline(vv, ee, bc_type=bc_type)
        grid = np.linspace(vv[0], vv[-1], SPLINE_GRID_POINTS)
    vals = spline(grid)
    i = int(np.argmin(vals))
    seg = (float(vv[0]), float(vv[-1]))
    if i == 0 or i == grid.size - 1:
        v_opt = float(grid[i])
        return SplineOptimum(
            v_opt, float(spline(v_opt)), False, int(vv.size), excluded, gap_inside, bc_type,
            limit or "spline minimum at the end of the flown run", seg,
        )  # fmt: skip
    res = optimize.minimize_scalar(
        lambda x: float(spline(x)),
        bounds=(float(grid[i - 1]), float(grid[i + 1])),
        method="bounded",
        options={"xatol": SPLINE_XATOL},
    )
    v_opt = float(res.x) if res.fun <= vals[i] else float(grid[i])
    return SplineOptimum(
        v_opt, float(spline(v_opt)), interior, int(vv.size), excluded, gap_inside, bc_type, limit,
        seg,
    )  # fmt: skip


def spline_value(speeds: ArrayLike, energies: ArrayLike, at: float) -> float:
    """The cubic spline of the valid run of ``(speeds, energies)`` that contains ``at``, there:
    the spline of the ``SPLINE_HALF_WINDOW`` flown points either side of the flown speed
    nearest ``at`` (a local interpolant, as in :func:`spline_optimum`: a far, steep end of the
    curve cannot move it).

    NaN when ``at`` is not finite or not inside a run of at least ``SPLINE_MIN_SEGMENT`` valid
    (finite-energy) points: no value is ever read across a failed point or beyond the flown
    speeds.
    """
    v = np.asarray(speeds, dtype=float)
    e = np.asarray(energies, dtype=float)
    order = np.argsort(v, kind="stable")
    v, e = v[order], e[order]
    if not math.isfinite(at):
        return float("nan")
    for a, b in _valid_runs(np.isfinite(e)):
        if b - a >= SPLINE_MIN_SEGMENT and v[a] - 1e-9 <= at <= v[b - 1] + 1e-9:
            i = a + int(np.argmin(np.abs(v[a:b] - at)))
            lo, hi = max(a, i - SPLINE_HALF_WINDOW), min(b, i + SPLINE_HALF_WINDOW + 1)
            return float(interpolate.CubicSpline(v[lo:hi], e[lo:hi])(at))
    return float("nan")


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


def linear_trend(x: ArrayLike, y: ArrayLike, level: float = 0.95) -> dict[str, float]:
    """Least-squares line of ``y`` on ``x`` over the finite pairs: ``slope`` with its
    ``level`` confidence interval (``slope_lo``, ``slope_hi``; Student t on n - 2 degrees of
    freedom), ``intercept``, Pearson ``r``, the two-sided ``p`` of a zero slope and ``n``.

    Raises:
        ValueError: fewer than three finite pairs or a constant ``x``.
    """
    xa = np.asarray(pd.to_numeric(pd.Series(np.asarray(x)), errors="coerce"), dtype=float)
    ya = np.asarray(pd.to_numeric(pd.Series(np.asarray(y)), errors="coerce"), dtype=float)
    if xa.shape != ya.shape:
        raise ValueError(f"linear_trend: x and y differ in length ({xa.size}, {ya.size})")
    ok = np.isfinite(xa) & np.isfinite(ya)
    xa, ya = xa[ok], ya[ok]
    if xa.size < 3 or np.unique(xa).size < 2:
        raise ValueError(f"linear_trend needs 3+ finite pairs and a varying x, got {xa.size}")
    res = sps.linregress(xa, ya)
    half = float(sps.t.ppf(0.5 + level / 2.0, xa.size - 2)) * float(res.stderr)
    return {
        "slope": float(res.slope),
        "slope_lo": float(res.slope) - half,
        "slope_hi": float(res.slope) + half,
        "intercept": float(res.intercept),
        "r": float(res.rvalue),
        "p": float(res.pvalue),
        "n": int(xa.size),
    }


#: Power at which :func:`detectable_bias` is quoted (the conventional 80 %).
DEFAULT_POWER = 0.8


def detectable_bias(
    sd_diff: float, n: int, alpha: float = DEFAULT_ALPHA, power: float = DEFAULT_POWER
) -> float:
    """Smallest mean difference (in the units of ``sd_diff``) that the two-sided paired t-test on
    ``n`` pairs detects with probability ``power`` at level ``alpha`` (noncentral t,
    statsmodels ``TTestPower``); NaN for fewer than 2 pairs or no spread."""
    if n < 2 or not math.isfinite(sd_diff) or sd_diff <= 0.0:
        return float("nan")
    from statsmodels.stats.power import TTestPower

    d = TTestPower().solve_power(
        effect_size=None, nobs=n, alpha=alpha, power=power, alternative="two-sided"
    )
    return float(d) * sd_diff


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
    min_n_tests: int = DEFAULT_MIN_N,
    cluster_col: str | None = None,
    cluster_label: str = "",
) -> pd.DataFrame:
    """Paper Table 2, done properly: one row per ``group_col`` value (payload).

    Columns: ``payload_g, n, mape_pct, mape_ci_lo, mape_ci_hi`` (percentile bootstrap at
    ``level`` of Eq. (2), flights resampled in pairs, seed derived from the group key; with
    ``cluster_col`` a cluster bootstrap that resamples whole clusters, e.g. the flights of one
    condition, which are not independent of each other), ``mape_ci_iid_lo, mape_ci_iid_hi``
    (the i.i.d. bootstrap of flights, same seed, for comparison), ``n_clusters`` and
    ``mape_ci_method`` (which resampling ``mape_ci_lo/hi`` are; ``cluster_label`` names the
    clusters in it). A cluster interval needs ``min_n_tests`` clusters (else NaN, noted),
    ``mean_real_wh, mean_sim_wh, sd_real_wh`` (ddof=1), ``mean_diff_wh`` (real - sim),
    ``paired_t, paired_p, welch_t, welch_p, tost_margin_wh, tost_p, tost_verdict`` (paired TOST
    at ``margin`` ``margin_unit``), ``sd_diff_wh`` (spread of the paired differences),
    ``detectable_bias_wh`` / ``_pct`` (the bias the paired t-test detects with
    :data:`DEFAULT_POWER` at ``alpha``, :func:`detectable_bias`; in % of the mean real energy),
    ``note``. Groups with fewer than ``min_n_tests`` flights get
    NaN for the interval and the tests, with a note saying so.
    """
    need = (group_col, real_col, sim_col, *((cluster_col,) if cluster_col else ()))
    missing = [c for c in need if c not in frame.columns]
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
            sd_diff_wh=float(np.std(r - s, ddof=1)) if r.size > 1 else nan,
        )
        n_cl = int(g[cluster_col].nunique()) if cluster_col else int(r.size)
        row.update(n_clusters=n_cl, mape_ci_method=_ci_method(cluster_col, cluster_label, n_boot))
        if r.size < min_n_tests:
            row.update(
                mape_ci_lo=nan,
                mape_ci_hi=nan,
                mape_ci_iid_lo=nan,
                mape_ci_iid_hi=nan,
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
            gseed = _group_seed(seed, key)
            iid = bootstrap_ci((r, s), mape, n_boot=n_boot, seed=gseed, level=level)
            lo, hi = iid
            note = ""
            if cluster_col:
                lo, hi = nan, nan
                if n_cl >= min_n_tests:
                    lo, hi = bootstrap_ci(
                        (r, s), mape, n_boot=n_boot, seed=gseed, level=level,
                        groups=g[cluster_col].to_numpy(),
                    )  # fmt: skip
                else:
                    note = f"{n_cl} cluster(s) < {min_n_tests}: no cluster interval"
            pt = paired_ttest(r, s)
            wt = welch_ttest(r, s)
            tt = tost_paired(r, s, margin=margin, margin_unit=margin_unit, alpha=alpha)
            row.update(
                mape_ci_lo=lo,
                mape_ci_hi=hi,
                mape_ci_iid_lo=iid[0],
                mape_ci_iid_hi=iid[1],
                paired_t=pt.statistic,
                paired_p=pt.pvalue,
                welch_t=wt.statistic,
                welch_p=wt.pvalue,
                tost_margin_wh=tt.margin_wh,
                tost_p=tt.pvalue,
                tost_verdict=tt.verdict,
                note=note,
            )
        bias = detectable_bias(float(row["sd_diff_wh"]), int(r.size), alpha) if (
            r.size >= min_n_tests) else nan  # fmt: skip
        row.update(detectable_bias_wh=bias, detectable_bias_pct=100.0 * bias / float(r.mean()))
        rows.append(row)
    cols = [
        group_col,
        "n",
        "mape_pct",
        "mape_ci_lo",
        "mape_ci_hi",
        "mape_ci_method",
        "n_clusters",
        "mape_ci_iid_lo",
        "mape_ci_iid_hi",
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
        "sd_diff_wh",
        "detectable_bias_wh",
        "detectable_bias_pct",
        "note",
    ]
    out = pd.DataFrame(rows)[cols]
    out.attrs.update(
        margin=margin, margin_unit=margin_unit, alpha=alpha, level=level, n_boot=n_boot, seed=seed
    )
    return out


def _ci_method(cluster_col: str | None, cluster_label: str, n_boot: int) -> str:
    """What ``mape_ci_lo/hi`` of :func:`table2` are."""
    if not cluster_col:
        return f"i.i.d. bootstrap of flights ({n_boot} resamples)"
    what = cluster_label or cluster_col
    return f"cluster bootstrap: whole {what} resampled ({n_boot} resamples)"
