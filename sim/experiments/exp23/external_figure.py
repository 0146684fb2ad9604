"""Figure of the external held-out check (rule ``exp2_external``; PNG + SVG, deterministic).

Three panels, all against speed:

(a) The shape P(V)/P(hover). The data are the Di Franco & Buttazzo IRIS measurements: the
    authors' fit as a line, the digitised points as markers with the +-5 % scatter of one
    point, and Chang et al.'s current ratio in grey. The model curves are the primary
    realistic set and the paper set at the hover-matched mass, with the mass bracket as a
    band. The region beyond the calibration's top airspeed is shaded.
(b) The ratio difference, model minus data, against the authors' fit, for every set and mass,
    with the data's +-5 % noise as a band. The model-form members of the realistic set are
    drawn faint.
(c) The energy per metre of steady cruise, P/V, at the hover-matched mass (the only matched
    quantity), with each curve's minimum marked.

The figure title states the evidence class.
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from sim.experiments.exp23.external import EVIDENCE_LABEL
from sim.plot_style import OKABE_ITO, STYLE, save_figure

__all__ = ["external_figure"]

FIT = "difranco2016_authorfit"
POINTS = "difranco2016_digitised"
CURRENT = "chang2016_digitised"
MATCHED = "hover matched"
_NOISE = 0.05  # the +-5 % scatter of one digitised point above 13 m/s (sources.yaml)
_SET_STYLE = {
    "realistic": {"color": OKABE_ITO[0], "ls": "-", "label": "model, realistic"},
    "paper": {"color": OKABE_ITO[3], "ls": "--", "label": "model, paper set"},
}
_DATA = {"color": "black"}


def _main_sets(frame: pd.DataFrame) -> list[pd.DataFrame]:
    """Per shown set (the primary realistic member, the paper set): its rows."""
    out = []
    for ps in ("realistic", "paper"):
        sel = frame[frame["parameter_set"] == ps]
        if ps == "realistic":
            sel = sel[sel["primary"]]
        if len(sel):
            out.append(sel)
    return out


def _data(check: pd.DataFrame, source: str) -> pd.DataFrame:
    """One copy of a source's data rows (they repeat for every case)."""
    sel = check[check["source"] == source]
    if sel.empty:
        return sel
    first = sel.iloc[0]
    same = (
        (sel["parameter_set"] == first["parameter_set"])
        & (sel["variant"] == first["variant"])
        & (sel["mass_kg"] == first["mass_kg"])
    )
    return sel[same].sort_values("speed_ms")


def external_figure(
    check: pd.DataFrame,
    curves: pd.DataFrame,
    summary: pd.DataFrame,
    above_ms: float,
    stem: str | os.PathLike[str],
    dpi: int,
) -> None:
    """Draw the figure from ``external_check``, ``external_curves`` and ``external_summary``."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(7.4, 3.0), constrained_layout=True)
        x_hi = float(curves["speed_ms"].max())
        for ax in axes:
            ax.axvspan(above_ms, x_hi, color="#EEEEEE", lw=0, zorder=0)
            ax.set_xlim(0.0, x_hi)
            ax.set_xlabel("speed (m/s)")
        _shape_panel(axes[0], check, curves)
        _difference_panel(axes[1], check)
        _per_metre_panel(axes[2], check, curves, summary)
        beyond = f"> {above_ms:g} m/s:\nbeyond the\ncalibration"
        for ax in (axes[0], axes[2]):  # (b) is full of curves up there
            ax.text(above_ms + 0.25, 0.99, beyond, fontsize=6.2, va="top",
                    transform=ax.get_xaxis_transform(), color="#555555")  # fmt: skip
        fig.suptitle(
            f"Iris model vs a 3DR IRIS in free flight (Di Franco & Buttazzo 2016): "
            f"{EVIDENCE_LABEL}",
            fontsize=8.5,
        )
        save_figure(fig, stem, dpi)


def _shape_panel(ax, check: pd.DataFrame, curves: pd.DataFrame) -> None:
    fit = _data(check, FIT)
    ax.plot(fit["speed_ms"], fit["ratio_data"], color="black", lw=1.4, label="IRIS, authors' fit",
            zorder=4)  # fmt: skip
    pts = _data(check, POINTS)
    ax.errorbar(pts["speed_ms"], pts["ratio_data"], yerr=_NOISE * pts["ratio_data"], fmt="o",
                ms=3.2, mfc="white", color="black", elinewidth=0.6, capsize=1.5,
                label="IRIS, digitised ±5 %", zorder=5)  # fmt: skip
    cur = _data(check, CURRENT)
    if len(cur):
        ax.plot(cur["speed_ms"], cur["ratio_data"], "^", ms=3.2, color="#777777",
                label="Chang 2016, current", zorder=4)  # fmt: skip
    for rows in _main_sets(curves):
        st = _SET_STYLE[rows["parameter_set"].iloc[0]]
        g = rows.groupby("speed_ms")["power_ratio"]
        ax.fill_between(g.min().index, g.min(), g.max(), color=st["color"], alpha=0.18, lw=0)
        m = rows[rows["mass_basis"] == MATCHED].sort_values("speed_ms")
        ax.plot(m["speed_ms"], m["power_ratio"], color=st["color"], ls=st["ls"],
                label=st["label"])  # fmt: skip
    ax.set_ylabel("power / hover power")
    lo, hi = curves["mass_kg"].min(), curves["mass_kg"].max()
    ax.set_title("(a) shape", loc="left")
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda k: (not labels[k].startswith("IRIS"),
                                                     labels[k].startswith("model"), k))  # fmt: skip
    ax.legend([handles[k] for k in order], [labels[k] for k in order],
              loc="upper left", frameon=False, fontsize=6.2, handlelength=1.8,
              title=f"bands: {lo:.2f}–{hi:.2f} kg", title_fontsize=6.2,
              alignment="left")  # fmt: skip


def _difference_panel(ax, check: pd.DataFrame) -> None:
    fit = check[check["source"] == FIT]
    ref = _data(check, FIT)
    ax.fill_between(ref["speed_ms"], -_NOISE * ref["ratio_data"], _NOISE * ref["ratio_data"],
                    color="#BBBBBB", alpha=0.6, lw=0, label="±5 % of the data")  # fmt: skip
    ax.axhline(0.0, color="black", lw=0.8)
    labelled = set()
    for _, g in fit.groupby(["parameter_set", "variant", "mass_kg"], sort=True):
        ps, basis = g["parameter_set"].iloc[0], g["mass_basis"].iloc[0]
        st = _SET_STYLE[ps]
        faint = ps == "realistic" and not bool(g["primary"].iloc[0])
        if faint and basis != MATCHED:
            continue  # the model-form members at the hover-matched mass only
        lw = 0.6 if faint else (1.4 if basis == MATCHED else 0.7)
        label = None
        if basis == MATCHED and not faint and ps not in labelled:
            label = f"{st['label']}, hover-matched mass"
            labelled.add(ps)
        g = g.sort_values("speed_ms")
        ax.plot(g["speed_ms"], g["ratio_diff"], color=st["color"], ls=st["ls"], lw=lw,
                alpha=0.45 if faint else 1.0, label=label)  # fmt: skip
    ax.set_xlim(0.0, float(ref["speed_ms"].max()) + 0.5)
    ax.set_ylabel("model − data (ratio to hover)")
    ax.set_title("(b) model − data (authors' fit)", loc="left")
    note = "thick: hover-matched mass\nthin: other masses\nfaint: model-form members"
    ax.text(0.02, 0.26, note, transform=ax.transAxes, fontsize=6.2, color="#555555",
            va="bottom")  # fmt: skip
    ax.legend(loc="lower left", frameon=False, fontsize=6.2)


def _per_metre_panel(ax, check: pd.DataFrame, curves: pd.DataFrame, summary: pd.DataFrame) -> None:
    fit = _data(check, FIT)
    v = fit["speed_ms"].to_numpy(float)
    ok = v >= 1.0
    e_fit = fit["data_value"].to_numpy(float)[ok] / v[ok]
    ax.plot(v[ok], e_fit, color="black", lw=1.4, label="IRIS, authors' fit")
    pts = _data(check, POINTS)
    vp = pts["speed_ms"].to_numpy(float)
    okp = vp >= 1.0
    ax.plot(vp[okp], pts["data_value"].to_numpy(float)[okp] / vp[okp], "o", ms=3.2,
            mfc="white", color="black", label="IRIS, digitised")  # fmt: skip
    s_fit = summary[(summary["source"] == FIT) & (summary["mass_basis"] == MATCHED)]
    ax.axvline(float(s_fit["v_opt_per_m_data_ms"].iloc[0]), color="black", lw=0.8, ls=":")
    for rows in _main_sets(curves):
        ps = rows["parameter_set"].iloc[0]
        st = _SET_STYLE[ps]
        m = rows[(rows["mass_basis"] == MATCHED) & (rows["speed_ms"] >= 1.0)]
        m = m.sort_values("speed_ms")
        ax.plot(m["speed_ms"], m["power_per_m_j"], color=st["color"], ls=st["ls"],
                label=st["label"])  # fmt: skip
        row = s_fit[s_fit["parameter_set"] == ps]
        if ps == "realistic":
            row = row[row["primary"]]
        ax.axvline(float(row["v_opt_per_m_model_ms"].iloc[0]), color=st["color"], lw=0.8,
                   ls=":")  # fmt: skip
    ax.set_ylim(0.0, 2.5 * float(np.nanmin(e_fit)))
    ax.set_ylabel("energy per metre P/V (J/m)")
    ax.set_title("(c) cruise energy per metre", loc="left")
    ax.text(0.02, 0.03, "hover-matched mass\ndotted: each curve's minimum", transform=ax.transAxes,
            fontsize=6.2, color="#555555", va="bottom")  # fmt: skip
    ax.legend(loc="upper right", bbox_to_anchor=(1.0, 0.84), frameon=False, fontsize=6.2)
