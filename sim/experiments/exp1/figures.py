"""Figures of Experiment 1 (PNG + SVG via :func:`sim.plot_style.save_figure`)."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from sim.plot_style import OKABE_ITO, STYLE, save_figure

__all__ = ["figure1", "parity_plot", "residuals_plot", "shape_figure"]


def _payload_colour(payloads: list[int]) -> dict[int, str]:
    return {p: OKABE_ITO[i % len(OKABE_ITO)] for i, p in enumerate(payloads)}


def figure1(v: pd.DataFrame, stem: str | os.PathLike[str], dpi: int) -> list[Path]:
    """Real vs simulated energy against cruise speed, one panel per payload (Figure 1).

    Real flights: grey points and mean +- 1 sd per speed; simulation (held-out): coloured
    points and the mean per speed.
    """
    payloads = sorted(v["payload_g"].astype(int).unique())
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(
            1,
            len(payloads),
            figsize=(2.6 * len(payloads) + 0.6, 2.9),
            sharex=True,
            sharey=True,
            squeeze=False,
        )
        for ax, pl in zip(axes[0], payloads, strict=True):
            g = v[v["payload_g"] == pl]
            sp = g["speed_ms"].to_numpy(float)
            ax.scatter(sp - 0.15, g["energy_real_wh"], s=8, c="#999999", lw=0, label="real flights")
            ax.scatter(sp + 0.15, g["energy_sim_wh"], s=8, c=OKABE_ITO[0], lw=0, label="simulated")
            m = g.groupby("speed_ms").agg(
                r=("energy_real_wh", "mean"),
                rs=("energy_real_wh", "std"),
                s=("energy_sim_wh", "mean"),
            )
            ax.errorbar(
                m.index - 0.15, m["r"], yerr=m["rs"].fillna(0.0), fmt="o-", c="#333333",
                ms=3, capsize=2, label="real mean ± sd",
            )  # fmt: skip
            ax.plot(m.index + 0.15, m["s"], "s--", c=OKABE_ITO[3], ms=3, label="simulated mean")
            ax.set_title(f"payload {pl} g (n = {len(g)})")
            ax.set_xlabel("programmed cruise speed (m/s)")
        axes[0][0].set_ylabel("flight energy, Eq. (1) (Wh)")
        axes[0][-1].legend(loc="upper right", frameon=False)
        fig.suptitle("DJI M100 route flights: real vs held-out simulated energy", y=1.02)
        return save_figure(fig, stem, dpi)  # inside the style: svg.hashsalt fixes the ids


def parity_plot(
    v: pd.DataFrame, stem: str | os.PathLike[str], dpi: int, band_pct: float
) -> list[Path]:
    """Simulated vs real energy per flight, 1:1 line and a +-``band_pct`` % band."""
    payloads = sorted(v["payload_g"].astype(int).unique())
    col = _payload_colour(payloads)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(3.6, 3.4))
        lo = float(np.nanmin(v[["energy_real_wh", "energy_sim_wh"]].to_numpy())) * 0.95
        hi = float(np.nanmax(v[["energy_real_wh", "energy_sim_wh"]].to_numpy())) * 1.05
        x = np.array([lo, hi])
        ax.plot(x, x, c="#333333", lw=0.8, label="1:1")
        ax.fill_between(
            x, x * (1 - band_pct / 100), x * (1 + band_pct / 100), color="#DDDDDD", lw=0,
            label=f"± {band_pct:g} %",
        )  # fmt: skip
        for pl in payloads:
            g = v[v["payload_g"] == pl]
            ax.scatter(g["energy_real_wh"], g["energy_sim_wh"], s=9, c=col[pl], lw=0,
                       label=f"{pl} g")  # fmt: skip
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_aspect("equal")
        ax.set_xlabel("real energy (Wh)")
        ax.set_ylabel("simulated energy, held out (Wh)")
        ax.legend(frameon=False, loc="upper left")
        return save_figure(fig, stem, dpi)  # inside the style: svg.hashsalt fixes the ids


def residuals_plot(v: pd.DataFrame, stem: str | os.PathLike[str], dpi: int) -> list[Path]:
    """Per-flight error (%) against wind speed, altitude and cruise speed."""
    payloads = sorted(v["payload_g"].astype(int).unique())
    col = _payload_colour(payloads)
    alt = pd.to_numeric(v["altitude_m"], errors="coerce")
    panels = (
        ("wind_speed_ms", "mean ambient wind in cruise (m/s)", v["wind_speed_ms"]),
        ("altitude_m", "programmed altitude (m)", alt),
        ("speed_ms", "programmed cruise speed (m/s)", v["speed_ms"]),
    )
    units = ("%/(m/s)", "%/m", "%/(m/s)")
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(8.4, 3.0), sharey=True)
        for ax, (_, label, x), unit in zip(axes, panels, units, strict=True):
            for pl in payloads:
                m = (v["payload_g"] == pl).to_numpy()
                ax.scatter(x[m], v["error_pct"][m], s=8, c=col[pl], lw=0, label=f"{pl} g")
            xs = x.to_numpy(float)
            ok = np.isfinite(xs) & np.isfinite(v["error_pct"].to_numpy(float))
            if ok.sum() > 2:
                b = np.polyfit(xs[ok], v["error_pct"].to_numpy(float)[ok], 1)
                r = np.corrcoef(xs[ok], v["error_pct"].to_numpy(float)[ok])[0, 1]
                xx = np.linspace(xs[ok].min(), xs[ok].max(), 2)
                ax.plot(xx, np.polyval(b, xx), c="#333333", lw=0.8, label="linear trend")
                ax.set_title(f"trend {b[0]:+.2f} {unit}, r = {r:+.2f}")
            ax.axhline(0.0, c="#999999", lw=0.6)
            ax.set_xlabel(label)
        axes[0].set_ylabel("error (sim - real) / real (%)")
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="upper center", ncol=len(labels), frameon=False,
                   bbox_to_anchor=(0.5, 1.08))  # fmt: skip
        return save_figure(fig, stem, dpi)  # inside the style: svg.hashsalt fixes the ids


def shape_figure(
    shape: pd.DataFrame, stem: str | os.PathLike[str], dpi: int, mode: str = "replay"
) -> list[Path]:
    """Real vs held-out model power in cruise (per programmed speed) and hover, per payload.

    Points: medians over the flights of a bin; bars: interquartile range; the model's bins are
    offset to the right. Hover is drawn at speed 0. From ``cruise_shape.csv`` (one mode).
    """
    s = shape[shape["mode"] == mode]
    payloads = sorted(s["payload_g"].astype(int).unique())
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(
            1, len(payloads), figsize=(2.6 * len(payloads) + 0.6, 2.9), sharey=True, squeeze=False
        )
        for ax, pl in zip(axes[0], payloads, strict=True):
            g = s[s["payload_g"] == pl].copy()
            g["x"] = g["speed_ms"].fillna(0.0)
            for who, dx, colour, marker in (
                ("real", -0.18, "#333333", "o"),
                ("model", 0.18, OKABE_ITO[0], "s"),
            ):
                med = g[f"{who}_median_w"].to_numpy(float)
                lo = med - g[f"{who}_q25_w"].to_numpy(float)
                hi = g[f"{who}_q75_w"].to_numpy(float) - med
                ax.errorbar(
                    g["x"] + dx, med, yerr=[lo, hi], fmt=marker, c=colour, ms=3.5, capsize=2,
                    label="real flights" if who == "real" else "model (held out)",
                )  # fmt: skip
            ax.set_xticks(g["x"].to_numpy(float))
            ax.set_xticklabels(["hover" if x == 0 else f"{x:g}" for x in g["x"]])
            ax.set_title(f"payload {pl} g")
            ax.set_xlabel("programmed cruise speed (m/s)")
        axes[0][0].set_ylabel("phase power (W): median, IQR")
        axes[0][-1].legend(loc="upper left", frameon=False)
        fig.suptitle(f"Cruise and hover power: real vs model ({mode})", y=1.02)
        return save_figure(fig, stem, dpi)
