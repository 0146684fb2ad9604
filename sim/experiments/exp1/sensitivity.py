"""What the calibration's answer depends on: physics variant and temperature model.

Flying every alternative closed loop would triple Experiment 1's cost, so the alternatives are
compared on the measured states (:mod:`sim.experiments.exp1.states`): each fold is calibrated on
its training flights with the alternative, and each held-out flight's airborne energy is
predicted by the quasi-steady model on its measured states (same window as the measurement).
The per-flight errors of this "state replay" track the closed-loop replay's closely (both use the
same physics; the closed loop adds the controller), so the *differences* between alternatives
are what this table is for, not its absolute level.

:func:`variant_fits` fits each physics variant on all eligible flights: the parameter sets that
Experiments 2-3 transfer to other platforms and spread over as model-form uncertainty, and
their fitted covariance (``fit_covariance.csv``, propagated by Experiments 2-3 as the
calibration's own uncertainty).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis import stats
from sim.experiments.exp1.calibration import apply_calibration, fit_calibration
from sim.experiments.exp1.covariance import covariance_table
from sim.experiments.exp1.states import state_model
from sim.vehicle.spec import PlatformSpec

__all__ = ["state_holdout", "summarise_holdout", "variant_fits"]


def _airborne_energy(spec, cal, states: pd.DataFrame) -> pd.DataFrame:
    p, _ = state_model(apply_calibration(spec, cal), states, cal.package_drag_area_m2)
    s = states.assign(model_power_w=p)
    return s.groupby("flight").agg(
        payload_g=("payload_kg", lambda x: round(1000 * float(x.iloc[0]))),
        measured=("power_w", "sum"),
        model=("model_power_w", "sum"),
    )


def state_holdout(
    spec: PlatformSpec,
    states: pd.DataFrame,
    folds: pd.DataFrame,
    fit_cfg: Mapping[str, Any],
    physics: str,
) -> pd.DataFrame:
    """Per held-out flight: airborne energy ratio model / measured on its measured states, with
    the calibration of its fold fitted on the other folds (``flight, fold, payload_g,
    error_pct``)."""
    rows = []
    for f in sorted(set(folds["fold"])):
        test = set(folds.loc[folds["fold"] == f, "flight"])
        train = states[~states["flight"].isin(test)]
        held = states[states["flight"].isin(test)]
        fit = fit_calibration(spec, train, fit_cfg, physics)
        e = _airborne_energy(spec, fit.calibration, held)
        e["error_pct"] = 100.0 * (e["model"] / e["measured"] - 1.0)
        rows.append(e.assign(fold=f).reset_index())
    return pd.concat(rows, ignore_index=True)


def summarise_holdout(per_flight: pd.DataFrame, **key: Any) -> list[dict[str, Any]]:
    """MAPE of the state replay per payload and over all."""
    out = []
    for pl in (*sorted(per_flight["payload_g"].unique()), "all"):
        g = per_flight if pl == "all" else per_flight[per_flight["payload_g"] == pl]
        e = g["error_pct"].to_numpy(float)
        out.append(
            {
                **key,
                "payload": str(pl),
                "n": len(g),
                "mape_pct": float(np.mean(np.abs(e))),
                "mean_error_pct": float(np.mean(e)),
            }
        )
    return out


def variant_fits(
    spec: PlatformSpec,
    states: pd.DataFrame,
    fit_cfg: Mapping[str, Any],
    variants: Sequence[str],
    ground: tuple[float, float],
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(one row per physics variant fitted on all flights: parameters, standard errors, their
    correlations (``corr_<a>__<b>``; NaN for a parameter at a bound), figure of merit, scatter
    and the state-replay MAPE in sample; the same fits' covariance,
    :func:`sim.experiments.exp1.covariance.covariance_table`)."""
    rows, cov = [], []
    for v in variants:
        fit = fit_calibration(spec, states, fit_cfg, v, ground)
        cov.append(covariance_table(fit, v))
        row: dict[str, Any] = {"variant": v, **fit.calibration.as_dict()}
        row.update({f"se_{k}": x for k, x in fit.se.items()})
        names = list(fit.correlation.index)
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                row[f"corr_{a}__{b}"] = float(fit.correlation.loc[a, b])
        row.update({f"fit_{k}": x for k, x in fit.info.items()})
        row["fit_at_bound"] = ";".join(fit.at_bound)
        e = _airborne_energy(spec, fit.calibration, states)
        row["state_mape_in_sample_pct"] = stats.mape(
            e["measured"].to_numpy(), e["model"].to_numpy()
        )
        rows.append(row)
    return pd.DataFrame(rows), pd.concat(cov, ignore_index=True)
