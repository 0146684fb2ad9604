"""Figures of Experiments 2 and 3 (matplotlib; PNG + SVG, deterministic output).

Figure 2: energy vs cruise speed, one row per parameter set, one panel per platform, every
payload, closed loop (solid, circles; hollow = infeasible with the real battery) and the paper's
Eqs. (3)-(9) (dashed, paper set), spline optimum marked (star), the uncertainty band shaded
(paper set: the parameter Monte Carlo of assumed spreads; realistic set: the calibration's own
uncertainty, ``energy_cal_lo/hi_wh``). Figure 3: energy change against the calm baseline per
platform and parameter set for every Experiment 3 scenario (closed loop). Wind plot:
energy-optimal ground speed and the airspeed at the optimum vs along-track wind.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline

from sim.plot_style import OKABE_ITO, STYLE, platform_colour, save_figure, shades

__all__ = ["figure2", "figure3", "scenario_label", "wind_optimal_figure"]

PLATFORM_LABELS = {
    "iris": "Iris",
    "typhoon_h480": "Typhoon H480",
    "octocopter": "Octocopter",
    "m100": "DJI M100",
    "m100_rodrigues": "M100 (instrumented)",
}


def _spline(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ok = np.isfinite(y)
    if ok.sum() < 4:
        return x[ok], y[ok]
    xs = np.linspace(x[ok].min(), x[ok].max(), 200)
    return xs, CubicSpline(x[ok], y[ok])(xs)


# Mantissas of the labelled log-axis ticks, sparsest first; the first set that puts at least
# _MIN_TICKS labels inside the axis range is used (a panel spanning less than a decade would
# otherwise show only 2 labels).
_LOG_SUBS = ((1.0, 2.0, 5.0), (1.0, 1.5, 2.0, 3.0, 5.0, 7.0), tuple(float(k) for k in range(1, 10)))
_MIN_TICKS = 4


def _log_ticks_in(lo: float, hi: float, subs: tuple[float, ...]) -> int:
    n = 0
    for e in range(int(np.floor(np.log10(lo))) - 1, int(np.ceil(np.log10(hi))) + 1):
        n += sum(lo <= s * 10.0**e <= hi for s in subs)
    return n


def _log_energy_axis(ax: plt.Axes) -> None:
    """Log energy axis labelled at 1-2-5 steps (the low-speed end is ~5x the optimum), denser
    when the panel spans too little for >= _MIN_TICKS labels. Call after plotting."""
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    subs = next((s for s in _LOG_SUBS if _log_ticks_in(lo, hi, s) >= _MIN_TICKS), _LOG_SUBS[-1])
    ax.yaxis.set_major_locator(matplotlib.ticker.LogLocator(subs=subs))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    minor = tuple(float(k) for k in range(1, 10) if float(k) not in subs)
    ax.yaxis.set_minor_locator(matplotlib.ticker.LogLocator(subs=minor or (1.0,)))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())


_WIND_WORDS = {"head": "headwind", "tail": "tailwind", "cross": "crosswind"}
# Line styles cycled together with the 8 Okabe-Ito colours: 9+ curves stay distinguishable
# in greyscale print (colour and dash pattern both differ between neighbours).
_DASHES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)))


def scenario_label(row: pd.Series | dict, base_t: float, base_rh: float) -> str:
    """Readable label of an Experiment 3 scenario from its physics and name, e.g.
    ``"headwind 5 m/s"``, ``"cold-dry 0 °C + headwind 5 m/s"``, ``"baseline (calm)"``."""
    name = str(row["scenario"])
    wa, wc = float(row["wind_along_ms"]), float(row["wind_cross_ms"])
    t, rh = float(row["temperature_c"]), float(row["relative_humidity_pct"])
    if wc != 0.0:
        wind = f"crosswind {abs(wc):g} m/s"
    elif wa < 0.0:
        wind = f"headwind {-wa:g} m/s"
    elif wa > 0.0:
        wind = f"tailwind {wa:g} m/s"
    else:
        wind = ""
    words = [
        w for w in name.split("_") if w not in _WIND_WORDS and not w.replace(".", "").isdigit()
    ]
    air = ""
    if t != base_t or rh != base_rh:
        prefix = "-".join(words)
        air = f"{prefix} {t:g} °C" if prefix else f"{t:g} °C"
        if rh != base_rh:
            air += f", {rh:g} % RH"
    if air and wind:
        return f"{air} + {wind}"
    if air or wind:
        return air or wind
    return f"{name} (calm)" if name else "calm"


SET_LABELS = {"realistic": "M100-calibrated set", "paper": "paper-geometry set"}
#: platforms in figure order (the paper's three, then the instrumented M100)
PLATFORM_ORDER = ("iris", "typhoon_h480", "octocopter", "m100_rodrigues")


def _sets(frame: pd.DataFrame) -> list[str]:
    if "parameter_set" not in frame:
        return ["paper"]
    return [s for s in ("realistic", "paper") if s in set(frame["parameter_set"])]


def _of_set(frame: pd.DataFrame, ps: str) -> pd.DataFrame:
    return frame[frame["parameter_set"] == ps] if "parameter_set" in frame else frame


def _runs(x: np.ndarray, y: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The contiguous runs of finite points (a failed point ends a run): curves are never drawn
    across a failed run."""
    ok = np.isfinite(y)
    out, start = [], None
    for i, flag in enumerate([*ok, False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            out.append((x[start:i], y[start:i]))
            start = None
    return out


def _curve(ax, x: np.ndarray, y: np.ndarray, **kw) -> None:
    first = True
    for xr, yr in _runs(x, y):
        xs, ys = _spline(xr, yr) if len(xr) >= 4 else (xr, yr)
        ax.plot(xs, ys, **({**kw} if first else {**kw, "label": None}))
        first = False


def _shade_beyond(ax, v_from: float) -> None:
    """Shade the speeds whose airspeed lies beyond the validated envelope (calm air)."""
    if np.isfinite(v_from):
        lo, hi = ax.get_xlim()
        if v_from < hi:
            ax.axvspan(max(v_from, lo), hi, color="#000000", alpha=0.06, lw=0, zorder=0)
            ax.set_xlim(lo, hi)


def _figure2_panel(ax, sub: pd.DataFrame, t4: pd.DataFrame, platform: str, eq: bool) -> None:
    payloads = sorted(sub["payload_kg"].unique())
    cols = shades(platform_colour(platform), len(payloads))
    for m, col in zip(payloads, cols, strict=True):
        c = sub[(sub["payload_kg"] == m) & (sub["model"] == "sim")].sort_values("speed_ms")
        x, y = c["speed_ms"].to_numpy(float), c["energy_wh"].to_numpy(float)
        # the band: the paper set's assumed spreads, the realistic set's calibration
        lo, hi = (c.get(k, pd.Series(np.nan, index=c.index)).to_numpy(float)
                  for k in ("energy_param_lo_wh", "energy_param_hi_wh"))  # fmt: skip
        if not np.isfinite(lo).any() and "energy_cal_lo_wh" in c:
            lo, hi = c["energy_cal_lo_wh"].to_numpy(float), c["energy_cal_hi_wh"].to_numpy(float)
        ok = np.isfinite(lo) & np.isfinite(hi)
        if ok.any():
            ax.fill_between(x[ok], lo[ok], hi[ok], color=col, alpha=0.2, lw=0)
        _curve(ax, x, y, ls="-", color=col, lw=1.3, label=f"{m:g} kg")
        feas = c["feasible"].to_numpy().astype(bool)
        ax.plot(x[feas], y[feas], "o", ms=2.4, color=col)
        ax.plot(x[~feas & np.isfinite(y)], y[~feas & np.isfinite(y)], "o", ms=3.2, mfc="white",
                mec=col, mew=0.8)  # fmt: skip
        o = t4[(t4["platform"] == platform) & (t4["payload_kg"] == m) & (t4["model"] == "sim")]
        vcol, ecol = "v_opt_closed_loop_ms", "e_min_closed_loop_wh"
        if vcol not in o or not len(o) or not np.isfinite(o[vcol].iloc[0]):
            vcol, ecol = "v_opt_ms", "e_min_wh"
        if len(o) and np.isfinite(o[vcol].iloc[0]):
            br = str(o.get("interior_closed_loop", o["interior"]).iloc[0]).lower() == "true"
            ax.plot(o[vcol], o[ecol], "*", ms=7.5, color=col, mec="black", mew=0.5, zorder=5,
                    mfc=col if br else "white")  # fmt: skip
    if eq:  # Eqs. (3)-(9) at the middle payload: one dashed curve
        m = payloads[len(payloads) // 2]
        c = sub[(sub["payload_kg"] == m) & (sub["model"] == "paper")].sort_values("speed_ms")
        if len(c):
            x, y = c["speed_ms"].to_numpy(float), c["energy_wh"].to_numpy(float)
            _curve(ax, x, y, ls="--", color="#333333", lw=1.0, label=f"Eqs. (3)-(9), {m:g} kg")


def figure2(
    ev: pd.DataFrame,
    t4: pd.DataFrame,
    stem: str | os.PathLike[str],
    dpi: int,
    envelope_airspeed_ms: float = float("nan"),
) -> list[Path]:
    """Figure 2: mission energy against cruise speed, one row per platform, one column per
    parameter set; every payload of the closed loop (shades of the platform's colour; hollow
    dots: the real pack cannot complete it), never drawn across a failed run, with its optimum
    (star; hollow: not bracketed by flown speeds); the paper's Eqs. (3)-(9) at the middle
    payload (dashed, paper-geometry column); shaded: speeds whose airspeed lies beyond the
    validated envelope (``envelope_airspeed_ms``)."""
    present = set(ev["platform"])
    platforms = [p for p in PLATFORM_ORDER if p in present] + sorted(present - set(PLATFORM_ORDER))
    sets = _sets(ev)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(
            len(platforms), len(sets), figsize=(3.4 * len(sets) + 0.3, 2.05 * len(platforms) + 0.5),
            squeeze=False,
        )  # fmt: skip
        for row, platform in enumerate(platforms):
            for col, ps in enumerate(sets):
                ax = axes[row][col]
                e_ps = _of_set(ev, ps)
                sub = e_ps[e_ps["platform"] == platform]
                if sub.empty:
                    ax.set_axis_off()
                    continue
                _figure2_panel(ax, sub, _of_set(t4, ps), platform, eq=ps == "paper")
                ax.set_title(f"{PLATFORM_LABELS.get(platform, platform)}: {SET_LABELS[ps]}")
                _log_energy_axis(ax)
                _shade_beyond(ax, envelope_airspeed_ms)
                ax.legend(loc="upper right", frameon=False, fontsize=6.5, handlelength=1.6)
                ax.set_xlabel("Cruise speed (m/s)")
                if col == 0:
                    ax.set_ylabel("Mission energy (Wh)")
        handles = [
            plt.Line2D([], [], color="#555555", ls="-", marker="o", ms=2.4,
                       label="closed loop (MuJoCo)"),
            plt.Line2D([], [], color="#333333", ls="--", label="Eqs. (3)-(9) as written"),
            plt.Line2D([], [], color="#555555", marker="o", ls="", mfc="white", ms=3.5,
                       label="real pack runs out"),
            plt.Line2D([], [], color="#555555", marker="*", ls="", ms=7, mec="black",
                       label="optimum (hollow: at the flown limit)"),
            matplotlib.patches.Patch(color="#000000", alpha=0.06,
                                     label="airspeed beyond the validated envelope"),
        ]  # fmt: skip
        fig.legend(handles=handles, loc="lower center", ncol=3, frameon=False,
                   bbox_to_anchor=(0.5, 0.0))  # fmt: skip
        # two legend rows of ~0.2 in each below the panels, whatever the figure's height
        fig.tight_layout(rect=(0.0, 0.5 / fig.get_figheight(), 1.0, 1.0))
        return save_figure(fig, stem, dpi)


def _scenario_style(sim: pd.DataFrame) -> tuple[str, dict, dict, dict]:
    scenarios = list(dict.fromkeys(sim["scenario"]))
    first = sim.drop_duplicates("scenario").set_index("scenario")
    calm = first[(first["wind_along_ms"] == 0) & (first["wind_cross_ms"] == 0)]
    ref = calm.iloc[0] if len(calm) else first.iloc[0]
    base = str(ref.name)
    base_t, base_rh = float(ref["temperature_c"]), float(ref["relative_humidity_pct"])
    labels = {
        s: scenario_label({"scenario": s, **first.loc[s].to_dict()}, base_t, base_rh)
        for s in scenarios
    }
    palette = [c for c in OKABE_ITO if c.lower() not in ("#000000", "black")]
    colours = {base: "black"}
    styles = {base: "-"}
    for i, s in enumerate(x for x in scenarios if x != base):
        colours[s] = palette[i % len(palette)]
        styles[s] = _DASHES[(i + 1) % len(_DASHES)]
    return base, labels, colours, styles


#: the scenarios of Figure 3 (at most five curves a panel; the others are in the tables)
FIG3_SCENARIOS = ("baseline", "head_5", "tail_5", "cross_5", "cold_dry_head_5")


def figure3(
    ev: pd.DataFrame, t3: pd.DataFrame, stem: str | os.PathLike[str], dpi: int
) -> list[Path]:
    """Figure 3: closed-loop energy change against the calm baseline (%) vs ground speed, per
    platform (columns) and parameter set (rows); the scenarios of :data:`FIG3_SCENARIOS` (at
    most five curves a panel), never drawn across a failed run; the baseline optimum as a
    vertical line."""
    sim = ev[ev["model"] == "sim"]
    shown = [s for s in FIG3_SCENARIOS if s in set(sim["scenario"])]
    if len(shown) >= 2:
        sim = sim[sim["scenario"].isin(shown)]
    platforms = list(dict.fromkeys(sim["platform"]))
    sets = _sets(sim)
    base, labels, colours, styles = _scenario_style(sim)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(
            len(sets), len(platforms), figsize=(2.45 * len(platforms) + 0.4, 2.6 * len(sets)),
            squeeze=False,
        )  # fmt: skip
        # each panel its own speed axis with its tick labels: the two sets fly different ranges
        for row, ps in enumerate(sets):
            s_ps = _of_set(sim, ps)
            for ax, platform in zip(axes[row], platforms, strict=True):
                sub = s_ps[s_ps["platform"] == platform]
                m = sub["payload_kg"].iloc[0]
                b = sub[sub["scenario"] == base].set_index("speed_ms")["energy_wh"]
                for s in labels:
                    c = sub[sub["scenario"] == s].sort_values("speed_ms")
                    x = c["speed_ms"].to_numpy(float)
                    y = 100.0 * (c["energy_wh"].to_numpy(float) / b.reindex(x).to_numpy() - 1.0)
                    _curve(ax, x, y, ls=styles[s], color=colours[s],
                           lw=1.5 if s == base else 1.1, label=labels[s])  # fmt: skip
                    feas = c["feasible"].to_numpy().astype(bool)
                    ax.plot(x[~feas], y[~feas], "o", ms=3, mfc="white", mec=colours[s], mew=0.7)
                o = _of_set(t3, ps)
                o = o[(o["platform"] == platform) & (o["scenario"] == base) & (o["model"] == "sim")]
                if len(o) and np.isfinite(o["v_opt_ms"].iloc[0]):
                    ax.axvline(float(o["v_opt_ms"].iloc[0]), color="#777777", lw=0.7, ls=":")
                name = PLATFORM_LABELS.get(platform, platform)
                title = f"{name} {m:g} kg, {SET_LABELS.get(ps, ps)}"
                ax.set_title(title, color=platform_colour(platform), fontsize=8.5)
                ax.set_xlabel("Cruise (ground) speed (m/s)")
            axes[row][0].set_ylabel("Energy change vs calm (%)")
        h, lab = axes[0][0].get_legend_handles_labels()
        h += [
            plt.Line2D([], [], color="#555555", marker="o", ls="", mfc="white", ms=3.5),
            plt.Line2D([], [], color="#777777", lw=0.7, ls=":"),
        ]
        lab += ["real pack runs out", "calm-air optimum (ground speed)"]
        rows = -(-len(lab) // 3)
        fig.legend(h, lab, loc="lower center", ncol=min(3, len(lab)), frameon=False,
                   bbox_to_anchor=(0.5, 0.0), handlelength=3.2)  # fmt: skip
        fig.set_figheight(2.6 * len(sets) + 0.2 * rows + 0.3)
        fig.tight_layout(rect=(0.0, (0.2 * rows + 0.3) / fig.get_figheight(), 1.0, 1.0))
        return save_figure(fig, stem, dpi)


def wind_optimal_figure(wind: pd.DataFrame, stem: str | os.PathLike[str], dpi: int) -> list[Path]:
    """Energy-optimal ground speed and airspeed at the optimum vs along-track wind."""
    platforms = list(dict.fromkeys(wind["platform"]))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(6.8, 2.9))
        for i, platform in enumerate(platforms):
            col = OKABE_ITO[i % len(OKABE_ITO)]
            series = [("sim", "realistic", "-", "o"), ("sim", "paper", ":", "s"),
                      ("paper", "paper", "--", "")]  # fmt: skip
            for model, ps, ls, mk in series:
                c = wind[(wind["platform"] == platform) & (wind["model"] == model)]
                if "parameter_set" in c:
                    c = c[c["parameter_set"] == ps]
                if c.empty:
                    continue
                c = c.sort_values("wind_along_ms")
                m = c["payload_kg"].iloc[0]
                lab = (
                    f"{PLATFORM_LABELS.get(platform, platform)} {m:g} kg"
                    if model == "sim" and ps == "realistic"
                    else None
                )
                axes[0].plot(
                    c["wind_along_ms"], c["v_opt_ms"], ls=ls, marker=mk, ms=3, color=col, label=lab
                )
                axes[1].plot(
                    c["wind_along_ms"], c["airspeed_at_opt_ms"], ls=ls, marker=mk, ms=3, color=col
                )
                if model == "sim":  # optimum on the edge of the speed grid: hollow marker
                    edge = ~c["interior"].astype(bool).to_numpy()
                    for ax, col_name in zip(axes, ("v_opt_ms", "airspeed_at_opt_ms"), strict=True):
                        ax.plot(
                            c["wind_along_ms"].to_numpy()[edge],
                            c[col_name].to_numpy()[edge],
                            "o",
                            ms=4.5,
                            mfc="white",
                            mec=col,
                            mew=0.9,
                            zorder=4,
                        )
        axes[0].set_ylabel("Energy-optimal ground speed (m/s)")
        axes[1].set_ylabel("Airspeed at the optimum (m/s)")
        for ax in axes:
            ax.set_xlabel("Along-track wind (m/s)  (- head, + tail)")
            ax.axvline(0, color="#999999", lw=0.6)
        axes[0].legend(frameon=False, loc="lower right")
        handles = [
            plt.Line2D(
                [], [], color="black", ls="-", marker="o", ms=3, label="closed loop, realistic set"
            ),
            plt.Line2D(
                [], [], color="black", ls=":", marker="s", ms=3, label="closed loop, paper set"
            ),
            plt.Line2D([], [], color="black", ls="--", label="paper Eqs. (3)-(9), wind"),
            plt.Line2D(
                [],
                [],
                color="black",
                ls="",
                marker="o",
                ms=4.5,
                mfc="white",
                label="optimum at the speed-grid edge",
            ),
        ]
        axes[1].legend(handles=handles, frameon=False, loc="upper right")
        fig.tight_layout()
        return save_figure(fig, stem, dpi)
