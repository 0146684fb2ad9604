"""Pictures of the planner's answers, in the report's plot style (:mod:`sim.plot_style`).

- :func:`plot_mission`: battery power, state of charge and voltage over a flight, its phases
  shaded (``uav-energy estimate --plot``);
- :func:`plot_speed_curve`: mission energy against cruise speed, the optimum, the interval
  within the tolerance, the speeds that do not complete or land below the reserve
  (``uav-energy optimal-speed --plot``).

The file's extension picks the format (.png, .svg, .pdf); it is written atomically, with the
report's reproducible metadata settings.  Matplotlib loads only when a picture is drawn.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from sim.planner.base import PlannerError
from sim.planner.results import Estimate, OptimalSpeed

__all__ = ["PLOT_DPI", "plot_mission", "plot_speed_curve"]

#: Resolution of raster pictures (dots per inch).
PLOT_DPI = 150
_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None},
             "pdf": {"CreationDate": None, "Creator": None, "Producer": None}}  # fmt: skip


def _save(fig: Any, path: str | os.PathLike[str]) -> Path:
    import matplotlib.pyplot as plt

    from sim.io import atomic_path

    p = Path(path)
    ext = p.suffix.lower().lstrip(".")
    if ext not in _METADATA:
        plt.close(fig)
        raise PlannerError(f"a picture must be .png, .svg or .pdf, got {p.name!r}")
    with atomic_path(p) as tmp:
        fig.savefig(tmp, format=ext, dpi=PLOT_DPI, metadata=_METADATA[ext], bbox_inches="tight")
    plt.close(fig)
    return p


def _phase_colours(names: list[str]) -> dict[str, str]:
    """The report's colour of each phase it names; distinct palette colours for the others."""
    from sim.plot_style import OKABE_ITO, PHASE_COLOURS

    used = {PHASE_COLOURS[n] for n in names if n in PHASE_COLOURS}
    spare = iter(c for c in (*OKABE_ITO[:-1], "#999999", "#555555") if c not in used)  # no black
    return {n: PHASE_COLOURS[n] if n in PHASE_COLOURS else next(spare, "#DDDDDD") for n in names}


def _spans(t: np.ndarray, phase: tuple[str, ...], t_end: float) -> list[tuple[str, float, float]]:
    out: list[tuple[str, float, float]] = []
    for i, ph in enumerate(phase):
        t1 = float(t[i + 1]) if i + 1 < len(t) else t_end
        if out and out[-1][0] == ph:
            out[-1] = (ph, out[-1][1], t1)
        else:
            out.append((ph, float(t[i]), t1))
    return out


def plot_mission(est: Estimate, path: str | os.PathLike[str]) -> Path:
    """Power, state of charge and voltage over the flight of ``est``, phases shaded."""
    import matplotlib.pyplot as plt

    from sim.plot_style import OKABE_ITO, STYLE

    tr = est.trace
    if tr is None or len(tr.t_s) == 0:
        raise PlannerError("this estimate has no trace of its flight to draw")
    t_end = float(est.flight_time_s) if math.isfinite(est.flight_time_s) else float(tr.t_s[-1])
    spans = [s for s in _spans(tr.t_s, tr.phase, t_end) if s[2] > s[1]]
    names = list(dict.fromkeys(s[0] for s in spans))
    colours = _phase_colours(names)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(3, 1, sharex=True, figsize=(6.5, 5.2))
        draw = "steps-post" if est.model == "quasi_steady" else "default"
        series = ((tr.power_w, "battery power (W)"), (100.0 * tr.soc, "state of charge (%)"),
                  (tr.voltage_v, "terminal voltage (V)"))  # fmt: skip
        for ax, (y, label) in zip(axes, series, strict=True):
            for ph, a, b in spans:
                ax.axvspan(a, b, color=colours[ph], alpha=0.25, lw=0)
            ax.plot(tr.t_s, y, color=OKABE_ITO[0], drawstyle=draw)
            ax.set_ylabel(label)
        axes[1].axhline(100.0 * est.reserve_fraction, color=OKABE_ITO[3], ls="--", lw=0.9,
                        label=f"reserve {100 * est.reserve_fraction:g} %")  # fmt: skip
        axes[1].legend(loc="upper right")
        axes[-1].set_xlabel("time since take-off (s)")
        handles = [plt.Rectangle((0, 0), 1, 1, color=colours[n], alpha=0.4) for n in names]
        fig.legend(handles, names, loc="lower center", ncol=min(len(names), 5),
                   bbox_to_anchor=(0.5, -0.06), frameon=False)  # fmt: skip
        what = f"{est.distance_m / 1000:.3g} km at {est.speed_ms:g} m/s"
        verdict = "feasible" if est.feasible else f"not feasible: {est.reason}"
        axes[0].set_title(
            f"{est.platform}, {est.payload_kg:g} kg, {what}: {est.energy_wh:.1f} Wh, "
            f"{verdict} ({est.model.replace('_', '-')} model)"
        )
        return _save(fig, path)


def plot_speed_curve(opt: OptimalSpeed, path: str | os.PathLike[str]) -> Path:
    """Mission energy against cruise speed: optimum, interval, infeasible speeds."""
    import matplotlib.pyplot as plt

    from sim.plot_style import OKABE_ITO, STYLE

    v = np.array(opt.speeds_ms)
    e = np.array(opt.energies_wh)
    ok = np.isfinite(e)
    res = np.array(opt.reserve_ok, dtype=bool)
    lo, hi = opt.interval_ms
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.0, 3.8))
        ax.axvspan(lo, hi, color=OKABE_ITO[5], alpha=0.25, lw=0,
                   label=f"within {100 * opt.tolerance:g} % of the minimum")  # fmt: skip
        style = "-" if opt.model == "quasi_steady" else "o-"
        ax.plot(v[ok], e[ok], style, color=OKABE_ITO[0], ms=3, label="mission energy")
        low = ok & ~res
        if np.any(low):
            ax.plot(v[low], e[low], "o", mfc="none", color=OKABE_ITO[3], ms=5,
                    label="lands below the reserve")  # fmt: skip
        if np.any(~ok):
            y0 = float(np.nanmin(e)) if np.any(ok) else 0.0
            ax.plot(v[~ok], np.full(int(np.sum(~ok)), y0), "x", color=OKABE_ITO[3], ms=5,
                    label="does not complete / beyond the platform")  # fmt: skip
        ax.plot([opt.v_opt_ms], [opt.e_min_wh], "*", color=OKABE_ITO[1], ms=11,
                label=f"optimum {opt.v_opt_ms:.2f} m/s, {opt.e_min_wh:.2f} Wh")  # fmt: skip
        if math.isfinite(opt.user_energy_wh):
            ax.plot([opt.user_speed_ms], [opt.user_energy_wh], "D", color=OKABE_ITO[2], ms=5,
                    label=f"your speed {opt.user_speed_ms:g} m/s "
                          f"(+{100 * opt.user_penalty:.1f} %)")  # fmt: skip
        ax.set_xlabel("cruise ground speed (m/s)")
        ax.set_ylabel("mission energy (Wh)")
        ax.set_title(
            f"{opt.platform}, {opt.payload_kg:g} kg, {opt.distance_m / 1000:.3g} km "
            f"({opt.model.replace('_', '-')} model)"
        )
        ax.legend(loc="best")
        return _save(fig, path)
