"""The numbers of Experiments 2 and 3 the report quotes (rules ``exp2_quoted``, ``exp3_quoted``).

Keys: ``exp2.opt.<set>.<platform>.<payload>.{v,e,bracketed,form_lo,form_hi,cal_lo,cal_hi}`` (the
closed-loop optimum over the grid and the speeds flown beyond it; ``bracketed`` 1 when flown
speeds lie on both sides), its ``evidence`` as text; summaries ``exp2.opt.<set>.{v_lo,v_hi,n,
n_bracketed,n_inside}`` over the paper's platforms; ``exp2.eq.<platform>.<payload>.{v,e}`` and
``exp2.eq.{v_lo,v_hi}`` (Eqs. (3)-(9) as written); ``exp2.vehicle.<set>.<platform>.<payload>.*``;
``exp3.change.<set>.<scenario>.<platform>`` (penalty at the calm optimum's ground speed, NaN
unless its status is ``ok``) with ``.status``, ``.at_paper``, ``.own``, ``.saving`` and ranges
``exp3.change.<set>.<scenario>.{lo,hi,n_ok,n}``; ``exp3.density.<scenario>.*``. A payload is
written ``0p5`` for 0.5 kg.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from sim.experiments.exp23.evidence import headline_speed
from sim.quoting import QuoteSet

__all__ = ["PAPER_PLATFORMS", "exp2_quotes", "exp3_quotes", "payload_key"]

#: The paper's three platforms (its verdicts are about these).
PAPER_PLATFORMS = ("iris", "typhoon_h480", "octocopter")


def payload_key(m: float) -> str:
    """``0.5 -> "0p5"``, ``5.0 -> "5"``."""
    return f"{float(m):g}".replace(".", "p")


def _f(x: Any) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v


def _bool(x: Any) -> bool:
    return str(x).strip().lower() in ("true", "1", "1.0")


def exp2_quotes(
    table4: pd.DataFrame,
    vehicles: pd.DataFrame,
    cfg: Mapping[str, Any],
    paper_quotes: Mapping[str, Any],
) -> QuoteSet:
    """Experiment 2's quoted numbers (module docstring)."""
    qs = QuoteSet("results/exp2/table4.csv")
    mission = cfg["mission"]
    qs.add("exp2.mission.distance_km", float(mission["distance_m"]) / 1000.0, "km", 0,
           "mission length", source="config exp2.mission")  # fmt: skip
    qs.add("exp2.mission.altitude_m", float(mission["altitude_m"]), "m", 0, "cruise altitude",
           source="config exp2.mission")  # fmt: skip
    sp = cfg["speeds"]
    grid = sorted(float(v) for v in sp) if isinstance(sp, Sequence) else [
        float(sp["min_ms"]), float(sp["max_ms"])]  # fmt: skip
    qs.add("exp2.grid.min", min(grid), "m/s", 0, "lowest grid speed", source="config")
    qs.add(
        "exp2.grid.max", max(grid), "m/s", 0, "highest grid speed (the paper's)", source="config"
    )
    if "transfer" in cfg:
        qs.add("exp2.transfer.reynolds_exponent", float(cfg["transfer"]["reynolds_exponent"]),
               "", 1, "Reynolds exponent of the blade profile drag transfer",
               source="config exp2.transfer")  # fmt: skip
    if "speeds_beyond" in cfg:
        b = cfg["speeds_beyond"]
        qs.add("exp2.beyond.extend_fraction_pct", 100.0 * float(b["extend_fraction_of_max"]), "%",
               0, "highest airspeed flown, share of the maximum level airspeed",
               source="config exp2.speeds_beyond")  # fmt: skip
        qs.add("exp2.beyond.fraction_pct", 100.0 * float(b["fraction_of_max"]), "%", 0,
               "airspeed up to which every beyond-grid speed is flown",
               source="config exp2.speeds_beyond")  # fmt: skip
    pv = paper_quotes["optimal_speed"]["values"]
    t4 = table4.assign(v_head=headline_speed(table4))
    sim = t4[t4["model"] == "sim"]
    for r in sim.to_dict("records"):
        key = f"exp2.opt.{r['parameter_set']}.{r['platform']}.{payload_key(r['payload_kg'])}"
        ev = str(r.get("evidence", "")) or "inside"
        bracketed = _bool(r.get("interior_closed_loop", r.get("interior")))
        e = _f(r.get("e_min_closed_loop_wh"))
        e = e if math.isfinite(e) else _f(r["e_min_wh"])
        qs.add(f"{key}.v", r["v_head"], "m/s", 1, f"optimum {key}", evidence=ev)
        qs.add(f"{key}.e", e, "Wh", 1, f"minimum energy {key}", evidence=ev)
        qs.add(f"{key}.bracketed", float(bracketed), "", 0, f"optimum bracketed ({key})")
        qs.add_text(f"{key}.evidence", ev, f"evidence class of {key}")
        for band in ("form", "cal"):
            for side in ("lo", "hi"):
                qs.add(f"{key}.{band}_{side}", _f(r.get(f"v_opt_{band}_{side}")), "m/s", 1,
                       f"{band} band ({side}) of {key}", evidence=ev)  # fmt: skip
    lo_paper, hi_paper = float(pv["v_lo_ms"]) - 0.5, float(pv["v_hi_ms"]) + 0.5
    for ps, g in sim[sim["platform"].isin(PAPER_PLATFORMS)].groupby("parameter_set"):
        v = g["v_head"].astype(float)
        qs.add(f"exp2.opt.{ps}.v_lo", v.min(), "m/s", 1, f"lowest optimum ({ps})")
        qs.add(f"exp2.opt.{ps}.v_hi", v.max(), "m/s", 1, f"highest optimum ({ps})")
        qs.add(f"exp2.opt.{ps}.n", len(g), "", 0, f"cases ({ps})")
        br = g.get("interior_closed_loop", g["interior"]).map(_bool)
        qs.add(f"exp2.opt.{ps}.n_bracketed", int(br.sum()), "", 0, f"bracketed optima ({ps})")
        qs.add(f"exp2.opt.{ps}.n_inside", int((g.get("evidence") == "inside").sum()), "", 0,
               f"optima inside the validated envelope ({ps})")  # fmt: skip
        qs.add(f"exp2.opt.{ps}.n_in_paper_range", int(((v >= lo_paper) & (v <= hi_paper)).sum()),
               "", 0, f"optima within the paper's 8-10 m/s (+-0.5) ({ps})")  # fmt: skip
    eq = t4[t4["model"] == "paper"]
    for r in eq.to_dict("records"):
        key = f"exp2.eq.{r['platform']}.{payload_key(r['payload_kg'])}"
        qs.add(f"{key}.v", r["v_head"], "m/s", 1, f"Eqs. (3)-(9) optimum {key}",
               evidence="arithmetic")  # fmt: skip
        qs.add(f"{key}.e", _f(r["e_min_wh"]), "Wh", 1, f"Eqs. (3)-(9) energy {key}",
               evidence="arithmetic")  # fmt: skip
    eqp = eq[eq["platform"].isin(PAPER_PLATFORMS)]
    present = [p for p in PAPER_PLATFORMS if p in set(t4["platform"])]
    qs.add_text("exp2.platforms", ",".join(present), "the paper's platforms flown")
    qs.add("exp2.eq.v_lo", eqp["v_head"].min(), "m/s", 1, "lowest Eqs. (3)-(9) optimum",
           evidence="arithmetic")  # fmt: skip
    qs.add("exp2.eq.v_hi", eqp["v_head"].max(), "m/s", 1, "highest Eqs. (3)-(9) optimum",
           evidence="arithmetic")  # fmt: skip
    for p, g in eqp.groupby("platform"):
        qs.add(f"exp2.eq.{p}.v_lo", g["v_head"].min(), "m/s", 1, f"Eqs. optimum {p}, low",
               evidence="arithmetic")  # fmt: skip
        qs.add(f"exp2.eq.{p}.v_hi", g["v_head"].max(), "m/s", 1, f"Eqs. optimum {p}, high",
               evidence="arithmetic")  # fmt: skip
    vsrc = "results/exp2/vehicles.csv"
    for r in vehicles.to_dict("records"):
        key = f"exp2.vehicle.{r['parameter_set']}.{r['platform']}.{payload_key(r['payload_kg'])}"
        for col, unit, dec in (("v_max_ms", "m/s", 1), ("v_min_power_ms", "m/s", 1),
                               ("figure_of_merit", "", 2), ("drag_area_m2", "m²", 3),
                               ("disc_loading_n_m2", "N/m²", 0)):  # fmt: skip
            qs.add(f"{key}.{col}", _f(r[col]), unit, dec, f"{col} of {key}", source=vsrc)
    return qs


def _status_ok(s: Any) -> bool:
    return str(s) == "ok"


def exp3_quotes(
    table3: pd.DataFrame, densities: pd.DataFrame, paper_quotes: Mapping[str, Any]
) -> QuoteSet:
    """Experiment 3's quoted numbers (module docstring)."""
    qs = QuoteSet("results/exp3/table3.csv")
    present = [p for p in PAPER_PLATFORMS if p in set(table3["platform"])]
    qs.add_text("exp3.platforms", ",".join(present), "the paper's platforms of Experiment 3")
    sim = table3[table3["model"] == "sim"]
    for r in sim.to_dict("records"):
        key = f"exp3.change.{r['parameter_set']}.{r['scenario']}.{r['platform']}"
        ok = _status_ok(r.get("change_status", "ok"))
        ev = str(r.get("evidence", ""))
        qs.add(key, _f(r["change_pct"]) if ok else math.nan, "%", 1,
               f"penalty at the calm optimum's ground speed: {key}", evidence=ev)  # fmt: skip
        qs.add_text(f"{key}.status", str(r.get("change_status", "ok")), f"status of {key}")
        qs.add(f"{key}.at_paper", _f(r["change_at_paper_speed_pct"]), "%", 1,
               f"penalty at the paper's optimal speed: {key}", evidence=ev)  # fmt: skip
        qs.add(f"{key}.own", _f(r["change_own_opt_pct"]), "%", 1,
               f"change of the re-optimised minimum: {key}", evidence=ev)  # fmt: skip
        qs.add(f"{key}.saving", _f(r["adapt_saving_pct"]), "%", 1,
               f"saving of re-optimising the speed: {key}", evidence=ev)  # fmt: skip
        qs.add(f"{key}.v_base", _f(r["v_base_opt_ms"]), "m/s", 1,
               f"calm-air optimum ground speed of {key}")  # fmt: skip
    for (ps, scn), g in sim[sim["platform"].isin(PAPER_PLATFORMS)].groupby(
        ["parameter_set", "scenario"]
    ):
        ok = g[g.get("change_status", pd.Series("ok", index=g.index)).map(_status_ok)]
        c = ok["change_pct"].astype(float)
        key = f"exp3.change.{ps}.{scn}"
        qs.add(f"{key}.lo", c.min() if len(c) else math.nan, "%", 1, f"lowest penalty {key}")
        qs.add(f"{key}.hi", c.max() if len(c) else math.nan, "%", 1, f"highest penalty {key}")
        qs.add(f"{key}.n_ok", len(ok), "", 0, f"penalties that are numbers ({key})")
        qs.add(f"{key}.n", len(g), "", 0, f"cases ({key})")
        ap = g["change_at_paper_speed_pct"].astype(float)
        qs.add(f"{key}.at_paper_lo", ap.min(), "%", 1, f"lowest penalty at the paper's speed {key}")
        qs.add(
            f"{key}.at_paper_hi", ap.max(), "%", 1, f"highest penalty at the paper's speed {key}"
        )
    eq = table3[table3["model"] == "paper"]
    for r in eq.to_dict("records"):
        key = f"exp3.eq.{r['scenario']}.{r['platform']}"
        qs.add(key, _f(r["change_pct"]), "%", 1, f"Eqs. (3)-(9) penalty {key}",
               evidence="arithmetic")  # fmt: skip
    dsrc = "results/exp3/densities.csv"
    with_paper = [str(r["scenario"]) for r in densities.to_dict("records")
                  if r["scenario"] != "baseline" and _f(r.get("paper_change_pct")) == _f(
                      r.get("paper_change_pct"))]  # fmt: skip
    qs.add_text(
        "exp3.density.scenarios",
        ",".join(with_paper),
        "scenarios whose density change the paper states",
        source=dsrc,
    )
    for r in densities.to_dict("records"):
        key = f"exp3.density.{r['scenario']}"
        qs.add(f"{key}.rho", _f(r["rho_kgm3"]), "kg/m³", 3, f"air density {key}", source=dsrc)
        qs.add(f"{key}.change", _f(r["change_pct"]), "%", 1, f"density change {key}",
               evidence="arithmetic", source=dsrc)  # fmt: skip
        qs.add(f"{key}.paper", _f(r.get("paper_change_pct")), "%", 1,
               f"the paper's density change {key}", source=dsrc)  # fmt: skip
    return qs


def finite_range(values: Sequence[float]) -> tuple[float, float]:
    """(min, max) of the finite values (NaN, NaN when none)."""
    a = np.asarray(values, dtype=float)
    a = a[np.isfinite(a)]
    return (float(a.min()), float(a.max())) if a.size else (math.nan, math.nan)


#: mass bases of the external check, in the report's order
_MASS_BASES = ("platform file", "hover matched")


def external_quotes(summary: pd.DataFrame) -> QuoteSet:
    """The external held-out check's quoted numbers (``exp2.external.*``): per source, the
    paper set and the primary realistic set, at the platform file's mass and at the
    hover-matched mass: the model's and the data's ratio at the top speed, the RMS ratio
    difference above the envelope's speed, the speed of least energy per metre."""
    qs = QuoteSet("results/exp2/external_summary.csv")
    sel = summary[(summary["parameter_set"] == "paper") | summary["primary"].map(
        lambda x: str(x).lower() == "true")]  # fmt: skip
    for r in sel.to_dict("records"):
        if r["mass_basis"] not in _MASS_BASES:
            continue
        basis = str(r["mass_basis"]).replace(" ", "_")
        key = f"exp2.external.{r['source']}.{r['parameter_set']}.{basis}"
        qs.add(f"{key}.mass", _f(r["mass_kg"]), "kg", 2, f"mass of {key}")
        qs.add(f"{key}.ratio_model_top", _f(r["ratio_model_top"]), "", 2,
               f"model P(V_top)/P(ref) {key}", evidence="extrapolated")  # fmt: skip
        qs.add(f"{key}.ratio_data_top", _f(r["ratio_data_top"]), "", 2,
               f"data P(V_top)/P(ref) {key}", evidence="data")  # fmt: skip
        qs.add(f"{key}.rms_above", _f(r["rms_diff_above"]), "", 2,
               f"RMS ratio difference above {r['above_ms']} m/s {key}")  # fmt: skip
        qs.add(
            f"{key}.v_per_m_model",
            _f(r["v_opt_per_m_model_ms"]),
            "m/s",
            1,
            f"model speed of least cruise energy per metre {key}",
            evidence="extrapolated",
        )
        qs.add(
            f"{key}.v_per_m_data",
            _f(r["v_opt_per_m_data_ms"]),
            "m/s",
            1,
            f"data speed of least cruise energy per metre {key}",
            evidence="data",
        )
        qs.add(f"{key}.top_speed", _f(r["top_speed_ms"]), "m/s", 0, f"top data speed {key}")
        qs.add(
            f"{key}.mu_top",
            _f(r["advance_ratio_top"]),
            "",
            2,
            f"model advance ratio at the top speed {key}",
            evidence="extrapolated",
        )
    if len(summary):
        qs.add(
            "exp2.external.above_ms",
            _f(summary["above_ms"].iloc[0]),
            "m/s",
            0,
            "speed above which the high-speed metrics are taken",
        )
    return qs
