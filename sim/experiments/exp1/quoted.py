"""The numbers of Experiment 1 the report quotes in its text (rule ``exp1_quoted``).

Every value is read or computed here from Experiment 1's result tables and written to
``results/exp1/quoted.csv`` (:mod:`sim.quoting`); the report places them and computes nothing.
Keys (``exp1.<topic>.<name>``):

- ``mape.<mode>.<payload>`` (+ ``ci_lo``/``ci_hi`` for ``all``): held-out MAPE per validation mode
  (replay, plan, plan_calm) and payload (``all``, ``0``, ``250``, ``500``);
- ``floorset.<mode>.<payload>``, ``floor.loo.<payload>``, ``floor.true.<payload>``,
  ``regression.<mode>.<payload>``: like for like on the repeat-group flights;
- ``peer.<name>``; ``eq.<mass>.<kind>.<payload>`` (Eqs. (3)-(9) at the paper's and the flown mass,
  against whole flights, with the simulated non-cruise energy, against cruise alone);
- ``fit.*``: the calibration (fold mean and spread, the all-flights fit with SEs, correlations,
  parameters at a bound, the avionics load where each value is used);
- ``shape.*``, ``tests.*``, ``trend.<mode>.<covariate>.*`` (the residual's linear trend with the
  mean wind, the programmed speed and the altitude, with 95 % CIs), ``manufacturer.*``,
  ``paperset.*``, ``envelope.<quantity>.{min,max}``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis.stats import DEFAULT_ALPHA, DEFAULT_POWER, linear_trend
from sim.quoting import QuoteSet
from sim.vehicle.spec import load_platform

__all__ = ["PAYLOADS", "exp1_quotes"]

PAYLOADS = ("all", "0", "250", "500")
MODES = ("replay", "plan", "plan_calm")
#: residual covariates: column of the per-flight tables -> quoted name
COVARIATES = {"wind_speed_ms": "wind", "speed_ms": "speed", "altitude_m": "altitude"}
_SHAPE_PCT = 3.0


def _mape(t2: pd.DataFrame, payload: str, col: str = "mape_pct") -> float:
    row = t2[t2["payload_g"].astype(str) == payload]
    return float(row[col].iloc[0]) if len(row) else math.nan


def _baseline(base: pd.DataFrame, mode: str, prefix: str, flight_set: str, payload: str) -> float:
    sel = base[
        (base["mode"] == mode)
        & base["baseline"].astype(str).str.startswith(prefix)
        & (base["flight_set"].astype(str) == flight_set)
        & (base["payload"].astype(str) == payload)
    ]
    return float(sel["mape_pct"].iloc[0]) if len(sel) else math.nan


def _peer(peers: pd.DataFrame, model: str, payload: str = "all") -> float:
    col = "mape_all_pct" if payload == "all" else f"mape_{payload}g_pct"
    sel = peers[peers["model"].astype(str) == model]
    return float(sel[col].iloc[0]) if len(sel) and col in sel else math.nan


def _add_mapes(qs: QuoteSet, t2: pd.DataFrame, t2p: pd.DataFrame) -> None:
    for mode in MODES:
        t = t2 if mode == "replay" else t2p[t2p["mode"] == mode]
        for pl in PAYLOADS:
            qs.add(f"exp1.mape.{mode}.{pl}", _mape(t, pl), "%", 2,
                   f"held-out MAPE, {mode} mode, payload {pl}", evidence="inside",
                   source="results/exp1/table2*.csv")  # fmt: skip
            if pl == "all":
                for c in ("ci_lo", "ci_hi"):
                    qs.add(f"exp1.mape.{mode}.all.{c}", _mape(t, "all", f"mape_{c}"), "%", 2,
                           f"95 % bootstrap interval ({c}) of the {mode} MAPE",
                           source="results/exp1/table2*.csv")  # fmt: skip
        n = t[t["payload_g"].astype(str) == "all"]["n"]
        qs.add(f"exp1.n.{mode}", float(n.iloc[0]) if len(n) else math.nan, "", 0,
               f"route flights in the {mode} MAPE", source="results/exp1/table2*.csv")  # fmt: skip


def _add_baselines(qs: QuoteSet, base: pd.DataFrame) -> None:
    src = "results/exp1/baselines.csv"
    for pl in PAYLOADS:
        for mode, prefix in (("replay", "this work"), ("plan", "this work: MuJoCo plan ("),
                             ("plan_calm", "this work: MuJoCo plan without wind")):  # fmt: skip
            m = "plan" if mode == "plan_calm" else mode
            qs.add(f"exp1.floorset.{mode}.{pl}", _baseline(base, m, prefix, "repeat groups", pl),
                   "%", 2, f"{mode} MAPE on the repeat-group flights, payload {pl}",
                   evidence="inside", source=src)  # fmt: skip
        qs.add(f"exp1.floor.loo.{pl}",
               _baseline(base, "plan", "condition mean, leave-one-out", "repeat groups", pl),
               "%", 2, f"condition-mean floor (leave-one-out), payload {pl}", evidence="data",
               source=src)  # fmt: skip
        qs.add(f"exp1.floor.true.{pl}",
               _baseline(base, "plan", "condition mean, true-mean", "repeat groups", pl),
               "%", 2, f"condition-mean floor (true-mean estimate), payload {pl}",
               evidence="data", source=src)  # fmt: skip
        qs.add(f"exp1.regression.plan.{pl}",
               _baseline(base, "plan", "mission regression", "all eligible", pl), "%", 2,
               f"mission regression (route, speed, altitude, payload), payload {pl}",
               evidence="data", source=src)  # fmt: skip
        qs.add(f"exp1.regression.replay.{pl}",
               _baseline(base, "replay", "duration x payload", "all eligible", pl), "%", 2,
               f"duration x payload regression (logged time), payload {pl}", evidence="data",
               source=src)  # fmt: skip
        qs.add(f"exp1.paper.table2.{pl}",
               _baseline(base, "plan", "Choi 2026 Table 2", "the paper's", pl), "%", 2,
               f"the paper's Table 2 MAPE, payload {pl}", source=src)  # fmt: skip
    sel = base[(base["mode"] == "plan") & (base["flight_set"] == "repeat groups")
               & (base["payload"].astype(str) == "all")]  # fmt: skip
    qs.add("exp1.n.floorset", float(sel["n"].max()) if len(sel) else math.nan, "", 0,
           "flights of the repeat groups (conditions flown more than once)",
           source=src)  # fmt: skip


def _add_peers(qs: QuoteSet, peers: pd.DataFrame) -> None:
    src = "results/exp1/peer_models.csv"
    for name in ("liu2017", "stolaroff2018", "dorling2017", "dandrea2014", "kirschstein2020"):
        qs.add(f"exp1.peer.{name}", _peer(peers, name), "%", 2,
               f"peer {name}, fitted on the same training folds, held-out MAPE",
               evidence="inside", source=src)  # fmt: skip
    eq = peers[peers["kind"].astype(str).str.startswith("paper")].copy()
    masses = sorted(pd.to_numeric(eq.get("paper_mass_kg"), errors="coerce").dropna().unique())
    kinds = {"paper": "whole", "paper + simulated non-cruise": "full",
             "paper vs measured cruise": "cruise"}  # fmt: skip
    for tag, mass in zip(("paper", "flown"), masses, strict=False):
        qs.add(f"exp1.eq.mass.{tag}", mass, "kg", 2, f"mass of Eqs. (3)-(9): {tag}", source=src)
        for kind, short in kinds.items():
            row = eq[(eq["kind"] == kind) & np.isclose(eq["paper_mass_kg"].astype(float), mass)]
            for pl in PAYLOADS:
                col = "mape_all_pct" if pl == "all" else f"mape_{pl}g_pct"
                v = float(row[col].iloc[0]) if len(row) else math.nan
                qs.add(f"exp1.eq.{tag}.{short}.{pl}", v, "%", 1,
                       f"Eqs. (3)-(9) at {mass:g} kg, {kind}, payload {pl}",
                       evidence="arithmetic", source=src)  # fmt: skip


def _add_fit(qs: QuoteSet, fits: pd.DataFrame, variants: pd.DataFrame, physics: str) -> None:
    src = "results/exp1/fit_parameters.csv, physics_variants.csv"
    fits = fits.assign(fold=fits["fold"].astype(str)).set_index("fold")
    allf = variants[variants["variant"].astype(str) == physics]
    units = {"rotor_factor": ("", 3), "rotor_drag_coefficient": ("", 2),
             "drag_area_m2": ("m²", 3), "package_drag_area_m2": ("m²", 4),
             "avionics_power_w": ("W", 1), "interference": ("", 2)}  # fmt: skip
    for k, (unit, dec) in units.items():
        qs.add(f"exp1.fit.{k}.mean", float(fits.loc["mean", k]), unit, dec,
               f"{k}, mean over the training-fold fits", source=src)  # fmt: skip
        qs.add(f"exp1.fit.{k}.sd", float(fits.loc["sd", k]), unit, dec,
               f"{k}, spread (sd) over the training-fold fits", source=src)  # fmt: skip
        a = float(allf[k].iloc[0]) if len(allf) else math.nan
        se = float(allf[f"se_{k}"].iloc[0]) if len(allf) and f"se_{k}" in allf else math.nan
        qs.add(f"exp1.fit.{k}.all", a, unit, dec, f"{k}, fitted on all flights", source=src)
        qs.add(f"exp1.fit.{k}.se", se, unit, dec, f"{k}, SE of the all-flights fit (NaN at a "
               "bound)", source=src)  # fmt: skip
    qs.add(
        "exp1.fit.fm.mean",
        float(fits.loc["mean", "fit_figure_of_merit"]),
        "",
        3,
        "hover figure of merit of the calibrated rotors (fold mean)",
        source=src,
    )
    qs.add("exp1.fit.ground_w", float(fits.loc["mean", "ground_power_w"]), "W", 1,
           "motors idling on the ground (fold mean)", source=src)  # fmt: skip
    pairs = {"drag_ridge": "corr_rotor_drag_coefficient__drag_area_m2",
             "rotor_avionics": "corr_rotor_factor__avionics_power_w"}  # fmt: skip
    for name, col in pairs.items():
        v = float(allf[col].iloc[0]) if len(allf) and col in allf else math.nan
        qs.add(f"exp1.fit.corr.{name}", v, "", 2, f"correlation {col} (all-flights fit)",
               source=src)  # fmt: skip
    folds = fits.drop(index=["mean", "sd"], errors="ignore")
    at_bound = folds["fit_at_bound"].fillna("").astype(str)
    qs.add(
        "exp1.fit.folds_at_bound",
        float((at_bound != "").sum()),
        "",
        0,
        "training-fold fits with a parameter at a bound of its range",
        source=src,
    )
    qs.add("exp1.n.folds", float(len(folds)), "", 0, "folds of the grouped K-fold", source=src)
    bound_all = str(allf["fit_at_bound"].iloc[0]) if len(allf) else ""
    qs.add_text("exp1.fit.at_bound_all", "" if bound_all == "nan" else bound_all,
                "parameters at a bound in the all-flights fit", source=src)  # fmt: skip


def _add_shape(qs: QuoteSet, shape: pd.DataFrame) -> None:
    src = "results/exp1/cruise_shape.csv"
    for mode in MODES:
        s = shape[shape["mode"] == mode]
        cruise = s[s["phase"] == "cruise"]
        hover = s[s["phase"] != "cruise"]
        ok_c = int((cruise["error_pct"].abs() <= _SHAPE_PCT).sum())
        ok_h = int((hover["error_pct"].abs() <= _SHAPE_PCT).sum())
        qs.add(
            f"exp1.shape.{mode}.within",
            ok_c + ok_h,
            "",
            0,
            f"power-shape bins within +-{_SHAPE_PCT:g} % ({mode})",
            source=src,
        )
        qs.add(f"exp1.shape.{mode}.bins", len(cruise) + len(hover), "", 0,
               f"power-shape bins ({mode})", source=src)  # fmt: skip
        top = cruise[cruise["speed_ms"] == cruise["speed_ms"].max()]
        qs.add(
            f"exp1.shape.{mode}.fastest_lo",
            top["error_pct"].min(),
            "%",
            1,
            f"lowest error of the fastest programmed-speed bins ({mode})",
            source=src,
        )
        qs.add(
            f"exp1.shape.{mode}.fastest_hi",
            top["error_pct"].max(),
            "%",
            1,
            f"highest error of the fastest programmed-speed bins ({mode})",
            source=src,
        )
    qs.add("exp1.shape.pct", _SHAPE_PCT, "%", 0, "the power-shape tolerance", source=src)


def _add_tests(qs: QuoteSet, t2: pd.DataFrame, t2p: pd.DataFrame) -> None:
    src = "results/exp1/table2*.csv"
    both = pd.concat([t2.assign(mode="replay"), t2p], ignore_index=True)
    tested = both[pd.to_numeric(both["tost_p"], errors="coerce").notna()
                  & (both["payload_g"].astype(str) != "all")]  # fmt: skip
    qs.add("exp1.tests.n", len(tested), "", 0, "payload-mode cases with tests", source=src)
    qs.add("exp1.tests.alpha", DEFAULT_ALPHA, "", 2, "significance level of the tests",
           source="sim.analysis.stats")  # fmt: skip
    qs.add(
        "exp1.tests.power_pct",
        100.0 * DEFAULT_POWER,
        "%",
        0,
        "power at which the detectable bias is stated",
        source="sim.analysis.stats",
    )
    qs.add("exp1.tests.tost_equivalent", int((tested["tost_verdict"] == "equivalent").sum()), "",
           0, "cases the TOST shows equivalent within the margin", source=src)  # fmt: skip
    qs.add("exp1.tests.t_rejects", int((tested["paired_p"].astype(float) < DEFAULT_ALPHA).sum()),
           "", 0, f"cases where the paired t-test rejects equality at {DEFAULT_ALPHA:g}",
           source=src)  # fmt: skip
    qs.add("exp1.tests.margin_pct", float(tested["tost_margin_pct"].iloc[0]) if len(tested)
           else math.nan, "%", 0, "TOST margin", source=src)  # fmt: skip
    for col, unit, dec in (("sd_diff_wh", "Wh", 2), ("detectable_bias_wh", "Wh", 2),
                           ("detectable_bias_pct", "%", 1)):  # fmt: skip
        vals = pd.to_numeric(tested.get(col), errors="coerce")
        qs.add(f"exp1.tests.{col}.lo", vals.min() if vals is not None else math.nan, unit, dec,
               f"smallest {col} over the cases", source=src)  # fmt: skip
        qs.add(f"exp1.tests.{col}.hi", vals.max() if vals is not None else math.nan, unit, dec,
               f"largest {col} over the cases", source=src)  # fmt: skip


def _add_trends(qs: QuoteSet, per_mode: Mapping[str, pd.DataFrame]) -> None:
    src = "results/exp1/validation_by_flight.csv, validation_planning.csv"
    for mode, v in per_mode.items():
        for col, name in COVARIATES.items():
            key = f"exp1.trend.{mode}.{name}"
            try:
                t = linear_trend(v[col], v["error_pct"])
            except (ValueError, KeyError):
                t = dict.fromkeys(("slope", "slope_lo", "slope_hi", "p", "r"), math.nan)
            unit = {"wind": "%/(m/s)", "speed": "%/(m/s)", "altitude": "%/m"}[name]
            dec = 3 if name == "altitude" else 2
            for k in ("slope", "slope_lo", "slope_hi"):
                qs.add(f"{key}.{k}", t[k], unit, dec,
                       f"{k} of the {mode} error (%) on {col}", source=src)  # fmt: skip
            qs.add(f"{key}.p", t["p"], "", 3, f"p of that slope ({mode}, {col})", source=src)
            qs.add(f"{key}.r", t["r"], "", 2, f"Pearson r ({mode}, {col})", source=src)
        err = pd.to_numeric(v["error_pct"], errors="coerce").dropna()
        qs.add(f"exp1.residual.{mode}.sd", err.std(ddof=1), "%", 2,
               f"spread (sd) of the per-flight {mode} errors", source=src)  # fmt: skip


def _add_manufacturer(qs: QuoteSet, man: pd.DataFrame, tol: float) -> None:
    src = "results/exp1/manufacturer_check.csv"
    e = pd.to_numeric(man["error_cutoff_pct"], errors="coerce")
    qs.add("exp1.manufacturer.n", len(man), "", 0, "DJI published flight times", source=src)
    qs.add("exp1.manufacturer.within", int((e.abs() <= tol).sum()), "", 0,
           f"predicted within +-{tol:g} % (to cut-off)", source=src)  # fmt: skip
    qs.add("exp1.manufacturer.err_lo", e.min(), "%", 1, "smallest error to cut-off", source=src)
    qs.add("exp1.manufacturer.err_hi", e.max(), "%", 1, "largest error to cut-off", source=src)
    qs.add("exp1.manufacturer.tol", tol, "%", 0, "the manufacturer-check target", source=src)
    av = pd.to_numeric(man["avionics_w"], errors="coerce")
    qs.add(
        "exp1.manufacturer.avionics_w",
        av.max(),
        "W",
        1,
        "avionics load of the manufacturer check (the fold mean)",
        source=src,
    )


def _add_paper_set(qs: QuoteSet, ps: pd.DataFrame) -> None:
    src = "results/exp1/table2_paper_set.csv"
    for mode in ("plan", "replay"):
        for fset, tag in (("the paper's (route + hover + ground)", "paper"),):
            sel = ps[(ps["mode"] == mode) & (ps["flight_set"] == fset)
                     & (ps["payload_g"].astype(str) == "0")]  # fmt: skip
            qs.add(f"exp1.paperset.{mode}.{tag}.0", float(sel["mape_pct"].iloc[0]) if len(sel)
                   else math.nan, "%", 2, f"{mode} MAPE on the paper's flight set at 0 g",
                   evidence="inside", source=src)  # fmt: skip
        other = ps[(ps["mode"] == mode) & (ps["flight_set"] != "the paper's (route + hover + "
                   "ground)") & (ps["payload_g"].astype(str) == "0")]  # fmt: skip
        nog = other[other["flight_set"].astype(str).str.contains("without")]
        qs.add(f"exp1.paperset.{mode}.no_ground.0", float(nog["mape_pct"].iloc[0]) if len(nog)
               else math.nan, "%", 2, f"{mode} MAPE on the paper's set without the ground tests",
               evidence="inside", source=src)  # fmt: skip


def _add_envelope(qs: QuoteSet, env: pd.DataFrame) -> None:
    src = "results/exp1/envelope.csv"
    units = {"airspeed_ms": ("m/s", 1), "advance_ratio": ("", 3),
             "disc_loading_n_m2": ("N/m²", 0), "hover_thrust_share": ("", 2),
             "payload_fraction": ("", 2), "wind_ms": ("m/s", 1)}  # fmt: skip
    for r in env.itertuples():
        unit, dec = units.get(str(r.quantity), ("", 3))
        for side in ("min", "max"):
            qs.add(f"exp1.envelope.{r.quantity}.{side}", float(getattr(r, side)), unit, dec,
                   f"{side} of {r.quantity} over the calibration flights", evidence="data",
                   source=src)  # fmt: skip


def exp1_quotes(
    tables: Mapping[str, pd.DataFrame], cfg: Mapping[str, Any], targets: Mapping[str, Any]
) -> QuoteSet:
    """Every quoted number of Experiment 1 (module docstring) from its result ``tables``
    (``table2, table2_planning, baselines, peer_models, fit_parameters, physics_variants,
    cruise_shape, manufacturer_check, table2_paper_set, validation_by_flight,
    validation_planning, envelope``)."""
    qs = QuoteSet("results/exp1")
    t2, t2p = tables["table2"], tables["table2_planning"]
    _add_mapes(qs, t2, t2p)
    _add_baselines(qs, tables["baselines"])
    _add_peers(qs, tables["peer_models"])
    _add_fit(qs, tables["fit_parameters"], tables["physics_variants"], str(cfg["fit"]["physics"]))
    _add_shape(qs, tables["cruise_shape"])
    _add_tests(qs, t2, t2p)
    vp = tables["validation_planning"]
    per_mode = {"replay": tables["validation_by_flight"]}
    per_mode.update({m: vp[vp["mode"] == m] for m in ("plan", "plan_calm") if "mode" in vp})
    _add_trends(qs, per_mode)
    _add_manufacturer(qs, tables["manufacturer_check"], float(targets["manufacturer_pct"]))
    _add_paper_set(qs, tables["table2_paper_set"])
    _add_envelope(qs, tables["envelope"])
    spec = load_platform(cfg["platform"])
    qs.add(
        "exp1.spec.profile_k",
        spec.rotor.profile_k,
        "",
        2,
        "profile-power factor K of the rotors",
        source=f"platform file {spec.name}",
    )
    return qs
