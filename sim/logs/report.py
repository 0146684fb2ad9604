"""The calibration report of ``uav-energy calibrate --report``: one self-contained HTML file.

Sections: the logs used and refused, the cleaning rules per log, what the logs could and could
not identify, the fitted parameters with standard errors and correlations, the held-out error
per flight (grouped k-fold by flight) beside the baseline, the shape table (measured vs model
mean power per flight and phase group) and the envelope. Plots (PNG, embedded): power against
time per flight with the phases shaded and the model at the states, model against measured
mean power per phase group, held-out error per flight.
"""

from __future__ import annotations

import base64
import html
import io
import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from sim.logs.calibrate import CalibrationRun, fitted_parameters, hover_fm, model_vs_real_by_group

__all__ = ["figures", "render_report"]

_PHASE_COLOURS = {
    "takeoff": "#9ecae1",
    "hover_start": "#c7e9c0",
    "cruise": "#fdd0a2",
    "hover_end": "#c7e9c0",
    "landing": "#dadaeb",
    "hover": "#c7e9c0",
    "ground": "#f0f0f0",
}


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    return buf.getvalue()


def figures(run: CalibrationRun) -> dict[str, bytes]:
    """``{name: PNG bytes}`` of the report's plots."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out: dict[str, bytes] = {}
    n = len(run.flights)
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(11, 2.6 * rows), squeeze=False)
    for i, f in enumerate(run.flights):
        ax = axes[i // cols][i % cols]
        df = f.log.samples
        t = df["t_s"].to_numpy(float)
        ph = df["phase"].astype(str).to_numpy()
        for a, b in _runs_of(ph):
            c = _PHASE_COLOURS.get(ph[a])
            if c:
                ax.axvspan(t[a], t[min(b + 1, len(t) - 1)], color=c, lw=0)
        ax.plot(t, df["power_w"].to_numpy(float) / 1000.0, lw=0.8, color="k", label="logged")
        sel = run.states["flight"].to_numpy() == i
        ax.plot(
            run.states["t_s"].to_numpy()[sel],
            run.model_power[sel] / 1000.0,
            ".",
            ms=3,
            color="tab:red",
            label="model (all-flight fit)",
        )
        for a, b in f.log.meta.get("excluded_windows") or []:
            ax.axvspan(a, b, color="tab:red", alpha=0.15, lw=0)
        ax.set_title(f.log.name, fontsize=9)
        ax.set_xlabel("time (s)", fontsize=8)
        ax.set_ylabel("power (kW)", fontsize=8)
        ax.tick_params(labelsize=7)
    for j in range(n, rows * cols):
        axes[j // cols][j % cols].axis("off")
    handles = [
        plt.Rectangle((0, 0), 1, 1, color=c) for c in ("#9ecae1", "#c7e9c0", "#fdd0a2", "#dadaeb")
    ]
    lab = ["take-off", "hover", "cruise", "landing"]
    h0, l0 = axes[0][0].get_legend_handles_labels()
    fig.legend(
        [*h0, *handles, plt.Rectangle((0, 0), 1, 1, color="tab:red", alpha=0.15)],
        [*l0, *lab, "excluded (cleaning)"],
        loc="upper center",
        ncol=7,
        fontsize=8,
        bbox_to_anchor=(0.5, 1.02),
    )
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    out["power_time"] = _png(fig)
    plt.close(fig)

    tab = model_vs_real_by_group(run)
    fig, ax = plt.subplots(figsize=(5, 4.5))
    for g, sub in tab.groupby("group"):
        ax.plot(sub["real_w"] / 1000, sub["model_w"] / 1000, "o", ms=5, label=g)
    lo = float(min(tab["real_w"].min(), tab["model_w"].min())) / 1000 * 0.97
    hi = float(max(tab["real_w"].max(), tab["model_w"].max())) / 1000 * 1.03
    ax.plot([lo, hi], [lo, hi], "k-", lw=0.8)
    ax.set_xlabel("logged mean power (kW)")
    ax.set_ylabel("model mean power (kW)")
    ax.set_title("per flight and phase group (all-flight fit)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out["phase_parity"] = _png(fig)
    plt.close(fig)

    if run.heldout:
        fig, ax = plt.subplots(figsize=(7, 3.2))
        x = np.arange(len(run.heldout))
        ax.bar(x - 0.2, [r.error_pct for r in run.heldout], 0.4, label="calibrated model")
        ax.bar(
            x + 0.2,
            [r.baseline_error_pct for r in run.heldout],
            0.4,
            color="0.6",
            label="baseline: training mean power x time",
        )
        ax.axhline(0, color="k", lw=0.8)
        ax.set_xticks(x, [r.log for r in run.heldout], rotation=30, fontsize=8)
        ax.set_ylabel("held-out airborne energy error (%)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        out["heldout"] = _png(fig)
        plt.close(fig)
    return out


def _runs_of(labels: np.ndarray) -> list[tuple[int, int]]:
    if len(labels) == 0:
        return []
    change = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change - 1, [len(labels) - 1]])
    return list(zip(starts.tolist(), ends.tolist(), strict=True))


def _table(df: pd.DataFrame, floatfmt: str = "{:.4g}") -> str:
    def cell(v) -> str:
        if isinstance(v, float):
            return "" if math.isnan(v) else floatfmt.format(v)
        return html.escape(str(v))

    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    body = "".join(
        "<tr>" + "".join(f"<td>{cell(v)}</td>" for v in row) + "</tr>"
        for row in df.itertuples(index=False)
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _img(png: bytes, alt: str) -> str:
    return (
        f'<img alt="{html.escape(alt)}" src="data:image/png;base64,'
        f'{base64.b64encode(png).decode()}">'
    )


def render_report(
    run: CalibrationRun, output_name: str, command: Sequence[str], attribution: str = ""
) -> str:
    """The report's HTML text."""
    figs = figures(run)
    esc = html.escape
    p = []
    p.append(f"<h1>Calibration of {esc(run.spec.name)} from its flight logs</h1>")
    p.append(
        f"<p><code>{esc(' '.join(command))}</code> &rarr; <code>{esc(output_name)}</code>. "
        f"Mass {run.spec.mass_kg:g} kg (given, never fitted); physics variant "
        f"<code>{esc(run.opts.physics)}</code>; air {run.opts.temperature_c:g} &deg;C, "
        f"{run.opts.relative_humidity_pct:g} % RH (not logged).</p>"
    )
    if attribution:
        p.append(f"<p class='attr'>Flight logs: {esc(attribution)}</p>")
    cols = (
        "log",
        "duration_s",
        "airborne_s",
        "n_states",
        "states_dropped",
        "airborne_energy_wh",
        "mean_air_power_w",
        "max_ground_speed_ms",
        "n_legs",
        "wind_ms",
    )
    used = pd.DataFrame([{k: f.summary[k] for k in cols} for f in run.flights])
    src = sorted(
        {
            f"{f.summary['format']}, current: {f.summary['current_scope']}, wind: "
            f"{f.summary['wind_source']}"
            for f in run.flights
        }
    )
    p.append("<h2>Logs</h2>" + _table(used) + "<p>" + esc("; ".join(src)) + "</p>")
    if run.refused:
        p.append("<h3>Refused</h3>" + _table(pd.DataFrame(run.refused, columns=["log", "reason"])))
    rows = [
        {"log": f.log.name, "rule": n.rule, "samples": n.n, "what it did": n.action}
        for f in run.flights
        for n in f.notes
    ]
    p.append("<h2>Cleaning (every rule, every log)</h2>" + _table(pd.DataFrame(rows)))
    p.append("<h2>What the logs identify</h2><ul>")
    p.append(
        f"<li>identified: {esc(', '.join(run.ident.free))}; hover figure of merit "
        f"{hover_fm(run):.3f} at the logs' mass</li>"
    )
    for k, why in run.ident.reasons.items():
        p.append(f"<li>not identifiable, kept at the prior: <b>{esc(k)}</b>: {esc(why)}</li>")
    ev = run.ident.evidence
    p.append(
        f"<li>evidence: {ev['airborne_states']} airborne states "
        f"({ev['airborne_states'] * run.opts.grid_s:.0f} s), {ev['steady_legs']} steady "
        f"legs, payloads {ev['payloads_kg']} kg, current {esc(ev['current_scope'])}</li></ul>"
    )
    par = fitted_parameters(run)[["parameter", "value", "se", "status", "reason"]]
    p.append("<h2>Parameters</h2>" + _table(par))
    if run.fit.at_bound:
        p.append(
            f"<p class='warn'>At a bound: {esc(', '.join(run.fit.at_bound))}: a fitted "
            "value at the edge of its physical range is a report on the model or its "
            "inputs (mass, rotor size), not a result.</p>"
        )
    corr = run.fit.correlation.copy()
    if len(corr) > 1:
        p.append("<h3>Correlations</h3>" + _table(corr.reset_index(names="")))
    if run.heldout:
        ho = pd.DataFrame(
            [
                {
                    "log": r.log,
                    "fold": r.fold,
                    "airborne_s": r.airborne_s,
                    "real_wh": r.real_wh,
                    "model_wh": r.model_wh,
                    "error_pct": r.error_pct,
                    "baseline_wh": r.baseline_wh,
                    "baseline_error_pct": r.baseline_error_pct,
                }
                for r in run.heldout
            ]
        )
        p.append(
            f"<h2>Held-out error per flight (grouped {len(run.fold_fits)}-fold by flight)"
            f"</h2><p>Mean absolute error {run.mape_pct:.2f} % (baseline with the same "
            f"information: {run.baseline_mape_pct:.2f} %).</p>" + _table(ho)
        )
        p.append(_img(figs["heldout"], "held-out error per flight"))
    else:
        p.append("<h2>Held-out error</h2><p>One flight: no held-out validation.</p>")
    p.append("<h2>Power against time</h2>" + _img(figs["power_time"], "power vs time"))
    p.append(
        "<h2>Shape table: logged vs model per phase group</h2>"
        + _table(model_vs_real_by_group(run))
        + _img(figs["phase_parity"], "parity")
    )
    p.append(
        "<h2>Envelope (what the logs covered)</h2>"
        + _table(run.envelope.to_frame()[["quantity", "unit", "min", "max", "n", "description"]])
    )
    css = (
        "body{font-family:sans-serif;max-width:1100px;margin:2em auto;font-size:14px}"
        "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;"
        "padding:2px 6px;font-size:12px;vertical-align:top}th{background:#eee}"
        "img{max-width:100%}.warn{color:#a00}.attr{color:#555}"
    )
    return (
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>Calibration of "
        f"{esc(run.spec.name)}</title><style>{css}</style></head><body>{''.join(p)}"
        "</body></html>"
    )
