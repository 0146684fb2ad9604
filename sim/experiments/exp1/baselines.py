"""Baselines for Experiment 1: the simplest predictors that know the same inputs as a model.

Every baseline is evaluated on the same flights and the same grouped folds as the simulator
(``fold`` column: the test fold of each flight), so that its MAPE can be set beside the model's
like for like.

- :func:`duration_regression` (replay-mode baseline): ordinary least squares of the measured
  energy on the logged airborne duration, the payload and their product, fitted on the training
  folds. It knows what a replay is told (the timing) and nothing about physics.
- :func:`mission_regression` (planning-mode baseline): the same regression on what a planner
  knows before take-off: programmed cruise time (route length / speed), programmed altitude,
  payload and their products. Fitted on the training folds.
- :func:`condition_mean` (repeat-flight floor): each flight predicted by the mean of the other
  flights flown under the same condition (route, programmed speed, payload, altitude), i.e.
  leave-one-out within the condition. It is *not* restricted to training folds (with grouped
  folds a held-out condition never appears in training), so it is a floor of what repeat flights
  allow rather than a competitor. :func:`true_mean_mape` corrects its leave-one-out inflation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

__all__ = [
    "condition_mean",
    "duration_regression",
    "fold_regression",
    "mission_regression",
    "true_mean_mape",
]


def _design(frame: pd.DataFrame, columns: Sequence[str], products: Sequence[tuple[str, str]]):
    cols = [np.ones(len(frame))]
    for c in columns:
        cols.append(frame[c].to_numpy(float))
    for a, b in products:
        cols.append(frame[a].to_numpy(float) * frame[b].to_numpy(float))
    return np.column_stack(cols)


def fold_regression(
    frame: pd.DataFrame,
    target: str,
    columns: Sequence[str],
    products: Sequence[tuple[str, str]] = (),
    fold_col: str = "fold",
) -> np.ndarray:
    """Held-out OLS predictions of ``target``: each fold predicted by a fit on the others.

    Raises ``ValueError`` on missing columns, non-finite inputs or a fold whose training set
    has fewer rows than coefficients.
    """
    need = [target, fold_col, *columns, *{c for p in products for c in p}]
    missing = [c for c in need if c not in frame.columns]
    if missing:
        raise ValueError(f"fold_regression: missing column(s) {missing}")
    X = _design(frame, columns, products)
    y = frame[target].to_numpy(float)
    if not (np.isfinite(X).all() and np.isfinite(y).all()):
        bad = frame.index[~(np.isfinite(X).all(axis=1) & np.isfinite(y))].tolist()
        raise ValueError(f"fold_regression: non-finite inputs in rows {bad[:10]}")
    folds = frame[fold_col].to_numpy()
    pred = np.full(len(frame), math.nan)
    for f in np.unique(folds):
        test = folds == f
        if (~test).sum() < X.shape[1]:
            raise ValueError(
                f"fold {f}: {(~test).sum()} training rows for {X.shape[1]} coefficients"
            )
        beta = np.linalg.lstsq(X[~test], y[~test], rcond=None)[0]
        pred[test] = X[test] @ beta
    return pred


def duration_regression(frame: pd.DataFrame, target: str = "energy_wh") -> np.ndarray:
    """Energy ~ 1 + t_airborne + payload + t_airborne x payload, held out by fold."""
    f = frame.assign(_t=frame["airborne_duration_s"], _p=frame["payload_g"] / 1000.0)
    return fold_regression(f, target, ["_t", "_p"], [("_t", "_p")])


def mission_regression(frame: pd.DataFrame, target: str = "energy_wh") -> np.ndarray:
    """Energy ~ programmed cruise time, altitude, payload and payload interactions, by fold.

    Programmed cruise time = ``path_length_m / speed_ms`` (``path_length_m`` is the route's
    length: a planner knows it from the waypoints).
    """
    f = frame.assign(
        _tc=frame["path_length_m"] / frame["speed_ms"],
        _h=frame["altitude_m"],
        _p=frame["payload_g"] / 1000.0,
    )
    return fold_regression(f, target, ["_tc", "_h", "_p"], [("_tc", "_p"), ("_h", "_p")])


def condition_mean(
    frame: pd.DataFrame, group_cols: Sequence[str], target: str = "energy_wh"
) -> pd.DataFrame:
    """Leave-one-out condition mean: ``flight, n_group, pred`` (NaN for singleton groups)."""
    missing = [c for c in (*group_cols, target) if c not in frame.columns]
    if missing:
        raise ValueError(f"condition_mean: missing column(s) {missing}")
    key = frame[list(group_cols)].astype(object).fillna("NA").astype(str).agg("|".join, axis=1)
    y = frame[target].to_numpy(float)
    s = pd.Series(y).groupby(key.to_numpy()).transform("sum").to_numpy()
    n = key.map(key.value_counts()).to_numpy()
    with np.errstate(invalid="ignore", divide="ignore"):
        pred = np.where(n > 1, (s - y) / np.maximum(n - 1, 1), math.nan)
    return pd.DataFrame({"n_group": n, "pred": pred}, index=frame.index)


def true_mean_mape(real: np.ndarray, loo_pred: np.ndarray, n_group: np.ndarray) -> float:
    """MAPE a predictor that knew each condition's true mean would score (estimate).

    A leave-one-out mean of n - 1 repeats errs by x_i - mean_(-i), whose variance is
    sigma^2 n / (n - 1); the true mean errs with variance sigma^2. Each absolute error is
    therefore scaled by sqrt((n - 1) / n) (exact in expectation for normal scatter).
    """
    real = np.asarray(real, float)
    pred = np.asarray(loo_pred, float)
    n = np.asarray(n_group, float)
    ok = np.isfinite(pred) & (n > 1)
    if not ok.any():
        return math.nan
    err = np.abs(real[ok] - pred[ok]) * np.sqrt((n[ok] - 1.0) / n[ok]) / real[ok]
    return float(100.0 * err.mean())
