"""Experiment 1: held-out validation of the simulator on the M100 route flights.

Steps (each a function, each used by one thin Snakemake script):

1. :func:`select_flights` + :func:`assign_folds`: the eligible route flights and their grouped
   K-fold assignment (group = (speed, payload, altitude), :func:`sim.analysis.cv.grouped_kfold`).
2. :func:`fit_fold`: calibration (:mod:`sim.experiments.exp1.calibration`) on the flights of every
   OTHER fold only.
3. :func:`simulate_flights`: closed-loop MuJoCo replay (:mod:`sim.experiments.exp1.replay`) of the
   held-out flights with their fold's parameters; ground time charged at the fitted ground
   powers; per-phase energies from the data layer's own segmentation
   (:func:`sim.data.phases.segment`) applied to the simulated log, so real and simulated
   phases have the same definition.
4. :func:`validation_table`, :func:`peer_comparison`: aggregation and statistics.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis import stats
from sim.analysis.cv import grouped_kfold
from sim.data.phases import PhaseParams, segment
from sim.data.prepare import phase_totals
from sim.experiments.exp1.autopilot import AutopilotProfile, fit_autopilot
from sim.experiments.exp1.calibration import (
    Calibration,
    FitResult,
    apply_calibration,
    fit_calibration,
    fit_ground_powers,
)
from sim.experiments.exp1.replay import FlightReplay, ReplayParams, build_plan, build_replay
from sim.experiments.exp1.states import measured_states
from sim.flight.runner import Job, simulate_batch
from sim.logs.rodrigues import from_rodrigues
from sim.models.paper import paper_energy_wh
from sim.models.peers import Vehicle, cross_validate, make_peer_models
from sim.physics.constants import J_PER_WH
from sim.vehicle.spec import PaperParams, PlatformSpec

__all__ = [
    "MODES",
    "PHASES_COMPARED",
    "FoldFit",
    "assign_folds",
    "batch_flights",
    "build_replays",
    "fit_fold",
    "fit_summary",
    "paper_model_predictions",
    "peer_comparison",
    "select_flights",
    "simulate_flights",
    "training_states",
    "validation_table",
]

PHASES_COMPARED: tuple[str, ...] = (
    "ground",
    "takeoff",
    "hover_start",
    "cruise",
    "hover_end",
    "landing",
)
GROUP_COLS: tuple[str, ...] = ("speed_ms", "payload_g", "altitude_text")


def select_flights(
    summary: pd.DataFrame,
    exclude_flags: Sequence[str],
    flights: Sequence[int] | None = None,
) -> pd.DataFrame:
    """Eligible route flights (sorted by id): ``kind == route`` without an excluded QC flag.

    ``flights`` restricts to a subset (unknown or ineligible ids raise ``ValueError``).
    """
    r = summary[summary["kind"] == "route"].copy()
    flags = r["qc_flags"].fillna("").astype(str).str.split(";")
    bad = flags.apply(lambda fl: any(f in exclude_flags for f in fl))
    r = r[~bad]
    if flights is not None:
        want = sorted(int(f) for f in flights)
        missing = sorted(set(want) - set(r["flight"].astype(int)))
        if missing:
            raise ValueError(f"exp1.flights: {missing} are not eligible route flights")
        r = r[r["flight"].isin(want)]
    if r.empty:
        raise ValueError("no eligible route flights")
    return r.sort_values("flight").reset_index(drop=True)


def condition_group(frame: pd.DataFrame) -> pd.Series:
    """The flight condition of every row (``GROUP_COLS`` joined by ``|``): the group of the
    grouped K-fold, and the cluster of the bootstrap (flights of one condition are not
    independent). Rows of a ``kind`` other than ``route`` (hover, ground flights) are prefixed
    with it, so that they never share a condition with a route flight."""
    missing = [c for c in GROUP_COLS if c not in frame.columns]
    if missing:
        raise ValueError(f"condition_group: frame lacks column(s) {missing}")
    label = frame[list(GROUP_COLS)].astype(str).agg("|".join, axis=1)
    if "kind" in frame.columns:
        kind = frame["kind"].astype(str)
        label = label.where(kind == "route", kind + "|" + label)
    return label


def assign_folds(selected: pd.DataFrame, k: int, seed: int) -> pd.DataFrame:
    """``flight, fold, group`` with the grouped K-fold test fold of every flight."""
    groups = condition_group(selected)
    if groups.nunique() < k:
        raise ValueError(f"exp1.folds.k={k} exceeds the number of groups ({groups.nunique()})")
    fold = np.full(len(selected), -1, dtype=int)
    for f, (_, test) in enumerate(grouped_kfold(groups.to_numpy(), k, seed)):
        fold[test] = f
    return pd.DataFrame(
        {"flight": selected["flight"].astype(int).to_numpy(), "fold": fold, "group": groups}
    )


MODES: tuple[str, ...] = ("replay", "plan", "plan_calm")


def build_replays(
    samples: pd.DataFrame,
    summary: pd.DataFrame,
    flights: Sequence[int],
    params: ReplayParams,
    base_seed: int = 0,
    mode: str = "replay",
    autopilot: AutopilotProfile | None = None,
) -> dict[int, tuple[FlightReplay, pd.DataFrame]]:
    """``{flight: (replay or plan, samples_of_that_flight)}`` for the given flights.

    ``mode``: ``replay`` (logged timing and mean wind), ``plan`` (the autopilot's timing, the
    programmed altitude, the mean wind) or ``plan_calm`` (``plan`` without wind); the plans need
    the ``autopilot`` learned on the training flights.
    """
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    if mode != "replay" and autopilot is None:
        raise ValueError(f"mode {mode!r} needs the autopilot profile of the training flights")
    by_id = summary.set_index("flight", drop=False)
    out = {}
    sub = samples[samples["flight"].isin(list(flights))]
    for f, g in sub.groupby("flight", sort=True):
        g = g.sort_values("t_s")
        row = by_id.loc[f]
        if mode == "replay":
            out[int(f)] = (build_replay(g, row, params, base_seed), g)
        else:
            plan = build_plan(g, row, autopilot, params, base_seed, with_wind=mode == "plan")
            out[int(f)] = (plan, g)
    missing = sorted(set(int(f) for f in flights) - set(out))
    if missing:
        raise ValueError(f"no samples for flight(s) {missing}")
    return out


@dataclass(frozen=True)
class FoldFit:
    """Result of :func:`fit_fold`: the fit (calibration, uncertainty) and training flights."""

    fold: int
    fit: FitResult
    train_flights: tuple[int, ...]
    autopilot: AutopilotProfile | None = None

    @property
    def calibration(self) -> Calibration:
        """The fitted calibration."""
        return self.fit.calibration

    def to_row(self) -> dict[str, Any]:
        """One row of ``fit_parameters.csv``: parameters, their standard errors, the
        correlations (upper triangle, ``corr_<a>__<b>``), group scatters and diagnostics."""
        f = self.fit
        row: dict[str, Any] = {"fold": self.fold, **self.calibration.as_dict()}
        row.update({f"se_{k}": v for k, v in f.se.items()})
        names = list(f.correlation.index)
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                row[f"corr_{a}__{b}"] = float(f.correlation.loc[a, b])
        row.update({f"scatter_{k}": v for k, v in f.scatter.items()})
        row.update({f"fit_{k}": v for k, v in f.info.items()})
        row["fit_at_bound"] = ";".join(f.at_bound)
        row["n_train_flights"] = len(self.train_flights)
        return row


def training_states(
    replays: Mapping[int, tuple[FlightReplay, pd.DataFrame]], fit_cfg: Mapping[str, Any]
) -> pd.DataFrame:
    """Concatenated :func:`measured_states` of the given flights (with a ``flight`` column);
    each flight's environment (wind, site, temperature) is its replay's. The samples go through
    the tidy flight-log schema (:func:`sim.logs.rodrigues.from_rodrigues`), the path every
    user log takes (``uav-energy calibrate``)."""
    steady = fit_cfg.get("steady", {})
    out = []
    for f in sorted(replays):
        rep, g = replays[f]
        st = measured_states(
            from_rodrigues(g), rep.payload_kg, rep.environment, float(fit_cfg["grid_s"]),
            float(steady.get("accel_ms2", 0.3)), float(steady.get("vz_ms", 0.5)),
        )  # fmt: skip
        out.append(st.assign(flight=f))
    return pd.concat(out, ignore_index=True)


def fit_fold(
    spec: PlatformSpec,
    samples: pd.DataFrame,
    summary: pd.DataFrame,
    folds: pd.DataFrame,
    fold: int,
    replay_params: ReplayParams,
    fit_cfg: Mapping[str, Any],
) -> FoldFit:
    """Calibrate on the flights NOT in ``fold`` (training folds only).

    ``fit_cfg``: ``grid_s`` (state grid, s), ``physics`` (variant), ``figure_of_merit``,
    ``bounds``, ``priors``, ``tilt_scale``, ``steady`` (see :func:`fit_calibration`).
    """
    if fold not in set(folds["fold"]):
        raise ValueError(f"fold {fold} not in the fold table")
    train = sorted(folds.loc[folds["fold"] != fold, "flight"].astype(int))
    replays = build_replays(samples, summary, train, replay_params)
    st = training_states(replays, fit_cfg)
    rows = summary[summary["flight"].isin(train)]
    ground = fit_ground_powers(rows)
    fit = fit_calibration(spec, st, fit_cfg, str(fit_cfg.get("physics", "wake")), ground)
    corners = pd.Series([rep.timing["corner_hold_s"] for rep, _ in replays.values()])
    return FoldFit(fold, fit, tuple(train), fit_autopilot(rows, corners))


def _sim_phases(log: pd.DataFrame, speed_ms: float, phase_params: PhaseParams) -> dict:
    """Per-phase (duration, energy) of a simulated log, segmented like the real data."""
    df = pd.DataFrame(
        {
            "t_s": log["t_s"].to_numpy(float),
            "power_w": log["power_w"].to_numpy(float),
            "up_m": log["z"].to_numpy(float),
            "ground_speed_ms": np.hypot(log["vx"].to_numpy(float), log["vy"].to_numpy(float)),
        }
    )
    seg = segment(df, speed_ms, phase_params)
    return phase_totals(df["t_s"].to_numpy(), df["power_w"].to_numpy(), seg.phase)


def simulate_flights(
    spec: PlatformSpec,
    calibration: Calibration,
    replays: Mapping[int, tuple[FlightReplay, pd.DataFrame]],
    phase_params: PhaseParams,
    speed_by_flight: Mapping[int, float],
) -> pd.DataFrame:
    """Closed-loop replay of each flight; one row per flight (sorted by id).

    Columns: ``flight, energy_sim_wh`` (MuJoCo airborne Eq. (1) energy + ground charges),
    ``sim_airborne_wh, sim_ground_wh, sim_success, sim_reason, sim_airborne_s, wall_s`` and
    ``sim_<phase>_wh``, ``sim_<phase>_s`` for :data:`PHASES_COMPARED`.
    """
    flights = sorted(replays)
    jobs = []
    for f in flights:
        rep, _ = replays[f]
        cal_spec = apply_calibration(spec, calibration, rep.payload_kg)
        jobs.append(Job(cal_spec, rep.mission, rep.environment, rep.seed, rep.payload_kg))
    rows = []
    for f, res in zip(flights, simulate_batch(jobs), strict=True):  # one lockstep batch
        rep, _ = replays[f]
        tot = _sim_phases(res.log, float(speed_by_flight[f]), phase_params)
        # the simulated log's own ground tail (motors off, avionics only) is not counted:
        # the real ground and idle times are charged at the calibrated powers instead
        airborne_wh = res.energy_wh - sum(tot.get(p, (0.0, 0.0))[1] for p in ("ground", "idle"))
        ground_wh = (
            calibration.ground_power_w * rep.ground_s + calibration.idle_power_w * rep.idle_s
        ) / J_PER_WH
        row: dict[str, Any] = {
            "flight": f,
            "sim_success": bool(res.success),
            "sim_reason": res.reason,
            "sim_airborne_wh": airborne_wh,
            "sim_ground_wh": ground_wh,
            "energy_sim_wh": airborne_wh + ground_wh if res.success else math.nan,
            "sim_log_energy_wh": res.energy_wh,
            "wall_s": res.wall_s,
        }
        for ph in PHASES_COMPARED:
            d, e = tot.get(ph, (0.0, 0.0))
            if ph == "ground":  # not flown: charged at the calibrated ground power
                d, e = rep.ground_s, calibration.ground_power_w * rep.ground_s / J_PER_WH
            row[f"sim_{ph}_s"], row[f"sim_{ph}_wh"] = d, e
        row["sim_airborne_s"] = sum(row[f"sim_{p}_s"] for p in PHASES_COMPARED if p != "ground")
        row.update({f"replay_{k}": v for k, v in rep.timing.items()})
        rows.append(row)
    return pd.DataFrame(rows)


def validation_table(
    summary: pd.DataFrame, folds: pd.DataFrame, sims: pd.DataFrame
) -> pd.DataFrame:
    """``validation_by_flight.csv``: real vs simulated energy and per-phase energies."""
    cols = ["flight", "route", "payload_g", "speed_ms", "altitude_m", "altitude_text"]
    extra = ["energy_wh", "wind_speed_ms", "wind_from_deg", "airborne_duration_s"]
    real = summary[[*cols, *extra, "cruise_mean_airspeed_ms", "path_length_m"]]
    for ph in (*PHASES_COMPARED, "idle"):
        real = real.join(summary[[f"{ph}_energy_wh", f"{ph}_duration_s"]])
    out = folds[["flight", "fold"]].merge(real, on="flight").merge(sims, on="flight")
    out = out.rename(columns={"energy_wh": "energy_real_wh"})
    for ph in (*PHASES_COMPARED, "idle"):
        out = out.rename(
            columns={f"{ph}_energy_wh": f"real_{ph}_wh", f"{ph}_duration_s": f"real_{ph}_s"}
        )
    out["error_pct"] = (
        100.0 * (out["energy_sim_wh"] - out["energy_real_wh"]) / out["energy_real_wh"]
    )
    head = ["flight", "payload_g", "speed_ms", "altitude_m", "fold", "energy_real_wh"]
    head += ["energy_sim_wh", "error_pct"]
    return out[head + [c for c in out.columns if c not in head]].sort_values("flight")


def paper_model_predictions(frame: pd.DataFrame, params: PaperParams) -> np.ndarray:
    """Choi (2026) Eqs. (3)-(9) per flight: ``distance = path_length_m`` at the programmed
    speed (Eq. (9) generalised from 5 km), paper density 1.225 kg/m^3."""
    return np.array(
        [
            paper_energy_wh(params, p / 1000.0, v, d)
            for p, v, d in zip(
                frame["payload_g"], frame["speed_ms"], frame["path_length_m"], strict=True
            )
        ]
    )


#: the rows of Choi's equations in the peer table (cruise-only energy; see peer_comparison)
PAPER_EQ = "Choi 2026 Eqs. (3)-(9) (cruise only) vs whole flights"
PAPER_EQ_FULL = "Choi 2026 Eqs. (3)-(9) + simulated non-cruise energy"
PAPER_EQ_CRUISE = "Choi 2026 Eqs. (3)-(9) vs the measured cruise energy"


def peer_comparison(
    summary: pd.DataFrame,
    folds: pd.DataFrame,
    validation: pd.DataFrame,
    paper: PaperParams,
    vehicle: Vehicle,
    floor: Mapping[str, Any],
    flown_mass_kg: float | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """MAPE per payload (and over all) of our replay, Eqs. (3)-(9), the five peers, the floor.

    The peers are fitted on the same training folds (:func:`cross_validate` with this fold
    table). Eqs. (3)-(9) are evaluated with the paper's M100 mass (``paper.mass_kg``, 2.4 kg)
    and, when ``flown_mass_kg`` is given and differs, with the mass of the vehicle that flew
    (the instrumented M100, 3.71 kg), every other input unchanged: like for like with our
    model, which flies the flown vehicle (column ``paper_mass_kg``). Returns
    ``(table, peer_fitted_parameters)``; the table has one row per model with columns
    ``model, kind, paper_mass_kg, n, mape_all_pct, note, mape_<payload>g_pct``; a peer whose
    fit fails (too few distinct conditions) gets NaN and the reason in ``note``.
    """
    frame = folds[["flight", "fold"]].merge(summary, on="flight").sort_values("flight")
    frame = frame.reset_index(drop=True)
    k = int(frame["fold"].max()) + 1
    splits = [
        (np.flatnonzero(frame["fold"].to_numpy() != f), np.flatnonzero(frame["fold"] == f))
        for f in range(k)
    ]
    preds: dict[str, tuple[str, np.ndarray]] = {}
    val = validation.set_index("flight").loc[frame["flight"]]
    v = val["energy_sim_wh"].to_numpy(float)
    preds["this work (MuJoCo replay, calibrated)"] = ("simulator", v)
    # Eqs. (3)-(9) give cruise energy only: as the paper uses them (against whole flights), with
    # the replay's simulated non-cruise energy added (take-off, hovers, landing, ground), and
    # against the measured cruise energy alone; at the paper's mass and at the flown one
    noncruise = v - val["sim_cruise_wh"].to_numpy(float)
    real_of: dict[str, np.ndarray] = {}
    masses = [float(paper.mass_kg)]
    if flown_mass_kg is not None and not math.isclose(flown_mass_kg, paper.mass_kg):
        masses.append(float(flown_mass_kg))
    paper_mass: dict[str, float] = {}
    for i, mass in enumerate(masses):
        eq = paper_model_predictions(frame, replace(paper, mass_kg=mass))
        tag = "" if i == 0 else f" at the flown {mass:g} kg"
        for name, kind, pred in (
            (PAPER_EQ, "paper", eq),
            (PAPER_EQ_FULL, "paper + simulated non-cruise", eq + noncruise),
            (PAPER_EQ_CRUISE, "paper vs measured cruise", eq),
        ):
            preds[name + tag] = (kind, pred)
            paper_mass[name + tag] = mass
        real_of[PAPER_EQ_CRUISE + tag] = frame["cruise_energy_wh"].to_numpy(float)
    params = []
    notes: dict[str, str] = {}
    for name, model in make_peer_models(vehicle).items():
        try:
            p, fitted = cross_validate(lambda m=model: type(m)(vehicle), frame, splits)
        except ValueError as exc:  # e.g. too few distinct conditions in a small subset
            p, fitted = np.full(len(frame), math.nan), pd.DataFrame()
            notes[name] = f"fit failed: {exc}"
        preds[name] = ("peer (fitted on training folds)", p)
        params.append(fitted)
    payloads = sorted(frame["payload_g"].astype(int).unique())
    rows = []
    for name, (kind, p) in preds.items():
        real = real_of.get(name, frame["energy_wh"].to_numpy(float))
        ok = np.isfinite(p) & np.isfinite(real) & (real != 0.0)
        row: dict[str, Any] = {
            "model": name, "kind": kind, "paper_mass_kg": paper_mass.get(name, math.nan),
            "n": int(ok.sum()),
        }  # fmt: skip
        row["mape_all_pct"] = stats.mape(real[ok], p[ok]) if ok.any() else math.nan
        row["note"] = notes.get(name, "")
        for pl in payloads:
            m = ok & (frame["payload_g"].to_numpy() == pl)
            row[f"mape_{pl}g_pct"] = stats.mape(real[m], p[m]) if m.any() else math.nan
        rows.append(row)
    fl = floor["primary"]
    row = {"model": "empirical floor (group mean, leave-one-out)", "kind": "floor",
           "paper_mass_kg": math.nan}  # fmt: skip
    row["note"] = "all eligible route flights (results/data/empirical_floor.json)"
    row.update(n=int(fl["n_used"]), mape_all_pct=float(fl["mape_pct"]))
    for pl in payloads:
        blk = fl["per_payload_g"].get(str(pl))
        val = blk.get("mape_pct") if blk else None
        row[f"mape_{pl}g_pct"] = float(val) if val is not None else math.nan
    rows.append(row)
    return pd.DataFrame(rows), pd.concat(params, ignore_index=True)


def batch_flights(folds: pd.DataFrame, fold: int, batch: int, n_batches: int) -> list[int]:
    """Held-out flights of ``fold`` in ``batch`` (every ``n_batches``-th of the sorted ids)."""
    if not 0 <= batch < n_batches:
        raise ValueError(f"batch {batch} outside 0..{n_batches - 1}")
    test = sorted(folds.loc[folds["fold"] == fold, "flight"].astype(int))
    if not test:
        raise ValueError(f"fold {fold} has no flights")
    return test[batch::n_batches]


def fit_summary(fits: pd.DataFrame) -> pd.DataFrame:
    """``fit_parameters.csv``: one row per fold plus ``mean`` and ``sd`` rows over folds."""
    fits = fits.sort_values("fold").reset_index(drop=True)
    fits["fold"] = fits["fold"].astype(int).astype(str)
    num = [
        c
        for c in fits.columns
        if c != "fold" and pd.api.types.is_numeric_dtype(fits[c]) and fits[c].dtype != bool
    ]
    mean = {"fold": "mean", **fits[num].mean().to_dict()}
    sd = {"fold": "sd", **fits[num].std(ddof=1).to_dict()}
    if "physics" in fits.columns:  # the variant is the same in every fold
        variants = sorted(set(fits["physics"].astype(str)))
        if len(variants) != 1:
            raise ValueError(f"fit_summary: folds were fitted with different physics {variants}")
        mean["physics"] = sd["physics"] = variants[0]
    return pd.concat([fits, pd.DataFrame([mean, sd])], ignore_index=True)
