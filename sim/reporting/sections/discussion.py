"""Discussion: the paper's claims against our numbers, under both parameter sets.

Each claim is quoted verbatim from ``report/paper_quotes.yaml`` (checked against the preprint's
text by the tests), set beside the paper's value, ours with the paper's parameters (``paper``
set), ours with the M100-learned efficiencies (``realistic`` set), and a verdict for each set.
Every number comes from the experiments' result tables and the paper's values
(``workflow/resources/paper_values.yaml``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.reporting.formatting import MISSING, Column, change_by, integer, join_words, num, span
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section
from sim.reporting.sections._common import (
    PAPER_VALUES,
    as_bool,
    outside_range,
    paper_range,
    parameter_sets,
    platform_name,
    read_paper_values,
    results_path,
)

PAPER_QUOTES = "report/paper_quotes.yaml"
QUOTE_KEYS = (
    "validation",
    "statistics",
    "optimal_speed",
    "headwind",
    "cold_dry",
    "density_hot",
    "density_cold",
    "octocopter_5kg",
)
#: An optimum counts as the paper's when it is within half the speed grid step (1 m/s, Choi 2026
#: sec. 2.2) of the published speed or range.
V_MATCH_MS = 0.5
#: The platform the paper calls lightweight in its cold-dry claim (its Table 3 column).
LIGHTWEIGHT = "iris"
HEAVY = "octocopter"


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table2": results_path(config, "exp1/table2.csv"),
        "table2_planning": results_path(config, "exp1/table2_planning.csv"),
        "peers": results_path(config, "exp1/peer_models.csv"),
        "table4": results_path(config, "exp2/table4.csv"),
        "curves2": results_path(config, "exp2/speed_curves.csv"),
        "table3": results_path(config, "exp3/table3.csv"),
        "densities": results_path(config, "exp3/densities.csv"),
        "paper": PAPER_VALUES,
        "quotes": PAPER_QUOTES,
    }


def read_quotes(ctx: BuildContext) -> dict[str, Any]:
    """The paper's quotations (YAML), checked to carry every key the Discussion uses."""
    data = read_paper_values(ctx.path("quotes"), QUOTE_KEYS)
    for key in QUOTE_KEYS:
        items = data[key] if isinstance(data[key], list) else [data[key]]
        for q in items:
            if not isinstance(q, Mapping) or not q.get("quote") or not q.get("where"):
                raise ReportInputError(f"{ctx.path('quotes')}: {key!r} needs 'quote' and 'where'")
    return data


def _mape(peers: pd.DataFrame, kind: str) -> float:
    sel = peers.loc[peers["kind"].astype(str) == kind, "mape_all_pct"]
    return float(sel.iloc[0]) if len(sel) else float("nan")


def _verdict(holds: Mapping[str, bool | None]) -> str:
    """One verdict over the parameter sets: ``{"paper": True, "realistic": False}`` ->
    "holds with the paper set only"."""
    known = {k: v for k, v in holds.items() if v is not None}
    if not known:
        return "not evaluated"
    if all(known.values()):
        return "holds" + (" under both sets" if len(known) > 1 else f" ({next(iter(known))} set)")
    if not any(known.values()):
        return "does not hold" + (
            " under either set" if len(known) > 1 else f" ({next(iter(known))} set)"
        )
    yes = [k for k, v in known.items() if v]
    return f"holds under the {join_words(yes)} set only"


def _equations_verdict(eq_mape: float, eq_fair: float, threshold: float) -> str:
    """The validation verdict for Eqs. (3)-(9): as the paper compares them (cruise energy with
    whole flights) and, when available, with the simulated non-cruise energy added."""
    if np.isfinite(eq_fair):
        return (
            "; Eqs. (3)–(9) "
            + ("meet it" if eq_fair < threshold else "miss it")
            + " once the non-cruise energy they lack is added"
        )
    return "; not for Eqs. (3)–(9), which give cruise energy only" if eq_mape >= threshold else ""


def _quote(q: Mapping[str, Any]) -> str:
    return f"“{q['quote']}” ({q['where']})"


def _beyond_grid(s: pd.DataFrame, closed_loop: str, extended: str) -> pd.Series:
    """The optimum over the closed-loop speeds flown beyond the grid where the run has them,
    else the quasi-steady extended search (the check)."""
    ext = pd.to_numeric(s[extended], errors="coerce")
    if closed_loop not in s:
        return ext
    return pd.to_numeric(s[closed_loop], errors="coerce").fillna(ext)


def _speed_claim(t4: pd.DataFrame, sets: list[str], q: Mapping[str, Any]) -> dict[str, Any]:
    lo, hi = float(q["values"]["v_lo_ms"]), float(q["values"]["v_hi_ms"])
    cells, holds = {}, {}
    for ps in sets:
        s = t4[(t4["model"] == "sim") & (t4["parameter_set"] == ps)]
        if s.empty:
            cells[ps], holds[ps] = MISSING, None
            continue
        grid = s["v_opt_ms"].astype(float)
        ext = _beyond_grid(s, "v_opt_closed_loop_ms", "v_opt_extended_ms")
        n_edge = int((~as_bool(s["interior"])).sum())
        inside = int(
            sum(outside_range(v, lo - V_MATCH_MS, hi + V_MATCH_MS) == 0.0 for v in ext.dropna())
        )
        cells[ps] = (
            f"{span(grid.min(), grid.max(), decimals=1)} m/s on the grid ({n_edge} of {len(s)} "
            f"at its edge); {span(ext.min(), ext.max(), decimals=1)} m/s beyond it, "
            f"{inside} of {int(ext.notna().sum())} within the paper's range"
        )
        holds[ps] = inside == int(ext.notna().sum()) and inside > 0
    return {"cells": cells, "holds": holds, "paper": f"{span(lo, hi, decimals=0)} m/s"}


def _energy_claim(t4: pd.DataFrame, sets: list[str], paper: Mapping[str, Any]) -> dict[str, Any]:
    cells, holds = {}, {}
    for ps in sets:
        s = t4[(t4["model"] == "sim") & (t4["parameter_set"] == ps)]
        if s.empty:
            cells[ps], holds[ps] = MISSING, None
            continue
        lo, hi = s["paper_e_min_lo_wh"], s["paper_e_min_hi_wh"]
        grid = [
            outside_range(float(e), a, b) == 0.0
            for e, a, b in zip(s["e_min_wh"], lo, hi, strict=True)
        ]
        e_beyond = _beyond_grid(s, "e_min_closed_loop_wh", "e_min_extended_wh")
        ext = [
            outside_range(float(e), a, b) == 0.0
            for e, a, b in zip(e_beyond, lo, hi, strict=True)
            if pd.notna(e)
        ]
        cells[ps] = (
            f"inside in {sum(grid)} of {len(grid)} cases on the grid, {sum(ext)} of {len(ext)} "
            "beyond it"
        )
        holds[ps] = bool(ext) and all(ext)
    ranges = "; ".join(
        f"{platform_name(p)} {paper_range(*v['e_min_wh'])} Wh" for p, v in paper["table4"].items()
    )
    return {"cells": cells, "holds": holds, "paper": ranges}


def _scenario_changes(t3: pd.DataFrame, ps: str, scenario: str) -> pd.DataFrame:
    return t3[
        (t3["model"] == "sim") & (t3["parameter_set"] == ps) & (t3["scenario"] == scenario)
    ].dropna(subset=["change_pct"])


def _headwind_claim(t3: pd.DataFrame, sets: list[str], q: Mapping[str, Any]) -> dict[str, Any]:
    cap = float(q["values"]["change_max_pct"])
    cells, holds = {}, {}
    for ps in sets:
        h = _scenario_changes(t3, ps, "head_5")
        if h.empty:
            cells[ps], holds[ps] = MISSING, None
            continue
        c = h["change_pct"].astype(float)
        at_paper = pd.to_numeric(h["change_at_paper_speed_pct"], errors="coerce").dropna()
        ch, chp = change_by(c.min(), c.max()), change_by(at_paper.min(), at_paper.max())
        cells[ps] = f"a 5 m/s headwind {ch.verb} the energy by {ch.amount} at the calm-air " + (
            f"optimum, {chp.verb} it by {chp.amount} at the paper's speeds"
            if len(at_paper)
            else "optimum"
        )
        holds[ps] = bool((c > 0).all() and (c <= cap).all())
    return {"cells": cells, "holds": holds, "paper": f"up to +{num(cap, 0)} %"}


def _cold_claim(t3: pd.DataFrame, sets: list[str], q: Mapping[str, Any]) -> dict[str, Any]:
    ref = float(q["values"]["change_max_pct"])
    cells, holds = {}, {}
    for ps in sets:
        c = _scenario_changes(t3, ps, "cold_dry_head_5")
        c = c[c["platform"] == LIGHTWEIGHT]
        if c.empty:
            cells[ps], holds[ps] = MISSING, None
            continue
        v = float(c["change_pct"].iloc[0])
        cells[ps] = f"{platform_name(LIGHTWEIGHT)}: {num(v, 1, signed=True)} %"
        holds[ps] = round(v) == round(ref)  # at the paper's precision
    return {
        "cells": cells,
        "holds": holds,
        "paper": f"+{num(ref, 0)} % ({platform_name(LIGHTWEIGHT)})",
    }


def _table3_claim(t3: pd.DataFrame, sets: list[str], where: str) -> dict[str, Any]:
    cells, holds = {}, {}
    for ps in sets:
        s = t3[
            (t3["model"] == "sim") & (t3["parameter_set"] == ps) & (t3["scenario"] != "baseline")
        ]
        s = s[s["paper_change_lo_pct"].notna() | s["paper_change_hi_pct"].notna()]
        s = s.dropna(subset=["change_pct"])
        if s.empty:
            cells[ps], holds[ps] = MISSING, None
            continue
        n_in = sum(
            outside_range(
                float(r["change_pct"]), r["paper_change_lo_pct"], r["paper_change_hi_pct"]
            )
            == 0.0
            for _, r in s.iterrows()
        )
        cells[ps] = f"change inside the paper's range in {n_in} of {len(s)} cases"
        holds[ps] = n_in == len(s)
    return {"cells": cells, "holds": holds, "paper": f"ranges per scenario ({where})"}


def _octocopter(curves: pd.DataFrame, t4: pd.DataFrame, sets: list[str], quotes: list) -> dict:
    """The paper's three energies for the Octocopter with 5 kg, and ours at the same speeds."""
    speeds = sorted({float(q["values"]["speed_ms"]) for q in quotes if "speed_ms" in q["values"]})
    ours = {}
    for ps in sets:
        c = curves[
            (curves["platform"] == HEAVY)
            & (curves["payload_kg"] == 5.0)
            & (curves["model"] == "sim")
            & (curves["parameter_set"] == ps)
        ]
        o = t4[
            (t4["platform"] == HEAVY)
            & (t4["payload_kg"] == 5.0)
            & (t4["model"] == "sim")
            & (t4["parameter_set"] == ps)
        ]
        if c.empty and o.empty:
            continue
        at = {v: c.loc[c["speed_ms"] == v, "energy_wh"] for v in speeds}
        ours[ps] = {
            "at": {v: float(e.iloc[0]) for v, e in at.items() if len(e) and np.isfinite(e.iloc[0])},
            "e_min": float(o["e_min_wh"].iloc[0]) if len(o) else float("nan"),
            "v_opt": float(o["v_opt_ms"].iloc[0]) if len(o) else float("nan"),
        }
    values = sorted({float(q["values"]["energy_wh"]) for q in quotes})
    return {
        "quotes": quotes,
        "values": values,
        "spread_pct": 100.0 * (max(values) / min(values) - 1.0) if values else float("nan"),
        "ours": ours,
        "speeds": speeds,
    }


def build(ctx: BuildContext) -> dict[str, Any]:
    """The claims table and the numbers that decide each claim."""
    t2 = ctx.csv("table2", ("payload_g", "n", "mape_pct", "paired_p", "tost_p", "tost_verdict"))
    t2p = ctx.csv("table2_planning", ("payload_g", "mape_pct", "tost_verdict", "mode"))
    peers = ctx.csv("peers", ("kind", "mape_all_pct"))
    t4 = ctx.csv(
        "table4",
        (
            "model",
            "parameter_set",
            "platform",
            "payload_kg",
            "v_opt_ms",
            "e_min_wh",
            "interior",
            "v_opt_extended_ms",
            "e_min_extended_wh",
            "paper_e_min_lo_wh",
            "paper_e_min_hi_wh",
        ),
    )
    curves = ctx.csv(
        "curves2", ("platform", "parameter_set", "payload_kg", "speed_ms", "model", "energy_wh")
    )
    t3 = ctx.csv(
        "table3",
        (
            "platform",
            "scenario",
            "model",
            "parameter_set",
            "change_pct",
            "change_at_paper_speed_pct",
            "paper_change_lo_pct",
            "paper_change_hi_pct",
        ),
    )
    dens = ctx.csv("densities", ("scenario", "change_pct"))
    paper = read_paper_values(ctx.path("paper"), ("table2", "table4", "densities", "rho_eq3_kgm3"))
    quotes = read_quotes(ctx)
    sets = parameter_sets(t4, ctx.path("table4"))

    overall = t2[t2["payload_g"].astype(str) == "all"]
    plan = t2p[(t2p["payload_g"].astype(str) == "all") & (t2p["mode"].astype(str) == "plan")]
    if overall.empty or plan.empty:
        raise ReportInputError(f"{ctx.path('table2')}: no 'all' row (replay or plan)")
    threshold = float(quotes["validation"]["values"]["mape_pct"])
    mape_rep, mape_plan = float(overall["mape_pct"].iloc[0]), float(plan["mape_pct"].iloc[0])
    eq_mape = _mape(peers, "paper")
    eq_fair = _mape(peers, "paper + simulated non-cruise")
    paper_mapes = [float(v["mape_pct"]) for v in paper["table2"].values()]
    paper_ps = [float(v["p_value"]) for v in paper["table2"].values()]
    tested = pd.concat([t2.assign(mode="replay"), t2p])
    tested = tested[
        (tested["payload_g"].astype(str) != "all")
        & pd.to_numeric(tested["tost_p"], errors="coerce").notna()
    ]
    n_equiv = int((tested["tost_verdict"].astype(str) == "equivalent").sum())

    speed = _speed_claim(t4, sets, quotes["optimal_speed"])
    energy = _energy_claim(t4, sets, paper)
    head = _headwind_claim(t3, sets, quotes["headwind"])
    cold = _cold_claim(t3, sets, quotes["cold_dry"])
    table3 = _table3_claim(t3, sets, ctx.ref("tab:exp3-table3"))
    d = dens.set_index(dens["scenario"].astype(str))
    dens_rows = [
        {"scenario": s, "ours": float(d.loc[s, "change_pct"]), "paper": float(v)}
        for s, v in paper["densities"].items()
        if s in d.index and s != "baseline"
    ]
    octo = _octocopter(curves, t4, sets, quotes["octocopter_5kg"])
    heavy = paper["table4"].get(HEAVY, {})
    octo["table4_range"] = paper_range(*heavy.get("e_min_wh", (None, None)))
    octo["table4_payloads"] = span(*heavy.get("payload_range_kg", (None, None)), decimals=1)
    octo["table4_v"] = heavy.get("v_opt_ms", float("nan"))

    both = lambda text: {ps: text for ps in sets}  # noqa: E731
    rows = [
        {
            "claim": _quote(quotes["validation"]),
            "paper": f"MAPE {span(min(paper_mapes), max(paper_mapes), decimals=2)} %",
            "cells": {
                "paper": f"Eqs. (3)–(9), M100 values: {num(eq_mape, 1)} % (cruise only, against "
                "whole flights)"
                + (
                    f"; {num(eq_fair, 1)} % with the simulated non-cruise energy added"
                    if np.isfinite(eq_fair)
                    else ""
                ),
                "realistic": f"calibrated model: plan {num(mape_plan, 2)} %, replay "
                f"{num(mape_rep, 2)} %",
            },
            "verdict": (
                "holds for the calibrated model"
                if mape_plan < threshold and mape_rep < threshold
                else "does not hold for the calibrated model"
            )
            + _equations_verdict(eq_mape, eq_fair, threshold),
        },
        {
            "claim": _quote(quotes["statistics"]),
            "paper": f"t-test p = {span(min(paper_ps), max(paper_ps), decimals=2)}",
            "cells": {
                "paper": "not tested (cruise only)",
                "realistic": f"TOST: equivalent in {n_equiv} of {len(tested)} payload–mode cases",
            },
            "verdict": "not a valid inference: p > 0.05 is not evidence of agreement",
        },
        {"claim": _quote(quotes["optimal_speed"]), **speed, "verdict": _verdict(speed["holds"])},
        {
            "claim": "Minimum energy of the 5 km mission (the paper's Table 4)",
            **energy,
            "verdict": _verdict(energy["holds"]),
        },
        {"claim": _quote(quotes["headwind"]), **head, "verdict": _verdict(head["holds"])},
        {"claim": _quote(quotes["cold_dry"]), **cold, "verdict": _verdict(cold["holds"])},
        {
            "claim": "Energy changes under the environmental scenarios (the paper's Table 3)",
            **table3,
            "verdict": _verdict(table3["holds"]),
        },
        {
            "claim": f"{_quote(quotes['density_cold'])}; {_quote(quotes['density_hot'])}",
            "paper": join_words(f"{num(r['paper'], 1, signed=True)} %" for r in dens_rows),
            "cells": both(
                join_words(f"{num(r['ours'], 1, signed=True)} %" for r in dens_rows)
                + " (moist-air formula; the same for both sets)"
            ),
            "verdict": "holds"
            if dens_rows and all(abs(r["ours"] - r["paper"]) < 0.05 for r in dens_rows)
            else "does not hold",
        },
    ]
    for r in rows:
        for ps in sets:
            r[f"ours_{ps}"] = r["cells"].get(ps, MISSING)
    set_cols = {"paper": "Ours, paper set", "realistic": "Ours, realistic set"}
    claims_table = ctx.table(
        "tab:claims",
        "The paper's claims, quoted, beside the paper's value, ours with the paper's parameters "
        "(paper set) and ours with the M100-learned efficiencies (realistic set; for the "
        "validation: the calibrated M100 model), and the verdict.",
        [
            Column("claim", "Claim (quoted)", numeric=False),
            Column("paper", "Paper", numeric=False),
            *(Column(f"ours_{ps}", set_cols[ps], numeric=False) for ps in sets),
            Column("verdict", "Verdict", numeric=False),
        ],
        rows,
        css_class="small claims",
        notes=f"An optimal speed counts as within the paper's range within ±{num(V_MATCH_MS, 1)} "
        "m/s (half the grid step); the verdicts on speed and energy use the optimum beyond "
        "the grid (closed-loop speeds flown past its edge; the quasi-steady extended search "
        "where none were flown), so no grid edge decides them. – : not in this run's "
        "configuration, or no optimum.",
    )
    return {
        "claims_table": claims_table,
        "octo": octo,
        "sets": sets,
        "dens_rows": dens_rows,
        "rho_eq3": float(paper["rho_eq3_kgm3"]),
        "speed": speed,
        "heavy": platform_name(HEAVY),
        "integer": integer,
    }


SECTION = Section(
    key="discussion",
    title="Discussion",
    order=80,
    template="sections/discussion.html.j2",
    build=build,
    inputs=_inputs,
)
