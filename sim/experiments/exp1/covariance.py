"""The calibration's fitted covariance, with parameters pinned at a bound treated explicitly.

:func:`sim.experiments.exp1.calibration.fit_calibration` gives the standard errors and
correlations of ``(J^T J)^-1`` (pseudo-inverse) over all fitted parameters. A parameter that
sits at its bound is not a free estimate: the local quadratic approximation behind the Jacobian
covariance does not hold there (the optimum is a corner, not a stationary point), and when the
pinned parameter is nearly collinear with another one the pseudo-inverse gives both meaningless
standard errors (e.g. 305 m^2 for a drag area of 0.08 m^2, correlation -1.0). Such a
parameter is **held fixed at its bound** and flagged (``at_bound``, ``se_valid`` false, no
standard error); the covariance of the others is the inverse of the information sub-block of
the free parameters, i.e. their covariance *given* the pinned ones (the Schur complement),
which is what the Jacobian says about them when the pinned value is taken as known.

:func:`covariance_table` writes one row per (variant, parameter) with the estimate, its
bounds, the pseudo-inverse standard error of the fit (``se_unconditional``, the number in
``physics_variants.csv``), the valid standard error (``se``, NaN when pinned) and the valid
covariance and correlation (``cov__<other>``, ``corr__<other>``; NaN in the rows and columns of
pinned parameters). :func:`FitCovariance.from_table` reads it back.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from sim.experiments.exp1.calibration import FitResult

__all__ = ["FitCovariance", "covariance_table", "free_covariance"]


def free_covariance(information: np.ndarray, free: Sequence[bool]) -> np.ndarray:
    """Covariance of the free parameters given the others fixed: the inverse of the
    information matrix's free sub-block (a full-size matrix, NaN in the fixed rows/columns).

    Raises:
        ValueError: the free sub-block is singular (the free parameters are not identified).
    """
    h = np.asarray(information, float)
    k = np.asarray(free, bool)
    out = np.full(h.shape, np.nan)
    if not k.any():
        return out
    sub = h[np.ix_(k, k)]
    if np.linalg.matrix_rank(sub) < int(k.sum()):
        raise ValueError("the free parameters are not identified (singular information matrix)")
    out[np.ix_(k, k)] = np.linalg.inv(sub)
    return out


def covariance_table(fit: FitResult, variant: str) -> pd.DataFrame:
    """The rows of ``fit_covariance.csv`` of one fitted variant (module docstring)."""
    if fit.information is None or fit.bounds is None:
        raise ValueError("covariance_table needs a FitResult with information and bounds")
    names = list(fit.information.index)
    free = [k not in fit.at_bound for k in names]
    cov = free_covariance(fit.information.to_numpy(), free)
    se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(se, se)
    cal = fit.calibration.as_dict()
    rows = []
    for i, k in enumerate(names):
        row: dict[str, Any] = {
            "variant": variant,
            "parameter": k,
            "estimate": float(cal[k]),
            "lower_bound": fit.bounds[k][0],
            "upper_bound": fit.bounds[k][1],
            "at_bound": not free[i],
            "se_valid": bool(free[i]),
            "se_unconditional": float(fit.se[k]),
            "se": float(se[i]) if free[i] else np.nan,
        }
        row.update({f"cov__{b}": float(cov[i, j]) for j, b in enumerate(names)})
        row.update({f"corr__{b}": float(corr[i, j]) for j, b in enumerate(names)})
        rows.append(row)
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class FitCovariance:
    """One variant's rows of ``fit_covariance.csv``.

    ``names``: the fitted parameters; ``estimate``, ``lower``, ``upper`` per parameter;
    ``fixed``: the parameters held at their bound; ``cov``: the valid covariance (NaN rows and
    columns of the fixed ones).
    """

    variant: str
    names: tuple[str, ...]
    estimate: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    fixed: tuple[str, ...]
    cov: np.ndarray

    @property
    def free(self) -> np.ndarray:
        """Mask of the free parameters."""
        return np.array([k not in self.fixed for k in self.names])

    @classmethod
    def from_table(cls, table: pd.DataFrame, variant: str) -> FitCovariance:
        """The variant's block of :func:`covariance_table` rows.

        Raises:
            ValueError: no rows of ``variant``, a missing covariance column, or a covariance
                that is not symmetric positive semi-definite over the free parameters.
        """
        t = table[table["variant"].astype(str) == variant]
        if t.empty:
            raise ValueError(f"fit covariance: no rows of variant {variant!r}")
        names = tuple(str(x) for x in t["parameter"])
        missing = [f"cov__{k}" for k in names if f"cov__{k}" not in t.columns]
        if missing:
            raise ValueError(f"fit covariance of {variant!r}: missing column(s) {missing}")
        cov = t[[f"cov__{k}" for k in names]].to_numpy(float)
        fixed = tuple(k for k, b in zip(names, t["at_bound"].astype(bool), strict=True) if b)
        out = cls(
            variant=variant,
            names=names,
            estimate=t["estimate"].to_numpy(float),
            lower=t["lower_bound"].to_numpy(float),
            upper=t["upper_bound"].to_numpy(float),
            fixed=fixed,
            cov=cov,
        )
        f = out.free
        sub = cov[np.ix_(f, f)]
        if not np.all(np.isfinite(sub)) or not np.allclose(sub, sub.T, rtol=1e-6, atol=0.0):
            raise ValueError(f"fit covariance of {variant!r}: not a finite symmetric matrix")
        if f.any() and np.linalg.eigvalsh(0.5 * (sub + sub.T)).min() < -1e-12 * np.abs(sub).max():
            raise ValueError(f"fit covariance of {variant!r}: not positive semi-definite")
        return out
