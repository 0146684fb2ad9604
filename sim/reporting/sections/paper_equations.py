"""Section "the paper's equations against the paper's numbers".

For each platform: what Choi's Eqs. (3)-(9), evaluated as written, give (``model == paper`` rows of
Experiments 2 and 3), beside what the paper reports (its Tables 3 and 4, from
``workflow/resources/paper_values.yaml``), beside our simulator, beside the real M100 flights
(Experiment 1's peer-model table); and the air-density check of the paper's sec. 2.3.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from sim.models.paper import PAPER_RHO
from sim.reporting.formatting import MISSING, Column, fixed, join_words, num, span
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section
from sim.reporting.sections._common import (
    PAPER_VALUES,
    SET_NAMES,
    outside_range,
    paper_range,
    parameter_sets,
    platform_name,
    read_paper_values,
    results_path,
    scenario_name,
)
from sim.reporting.sections._exp1_parts import cruise_share

T4_COLUMNS = (
    "platform",
    "parameter_set",
    "payload_kg",
    "model",
    "v_opt_ms",
    "e_min_wh",
    "interior",
)
T3_COLUMNS = (
    "platform",
    "payload_kg",
    "scenario",
    "model",
    "parameter_set",
    "energy_wh",
    "change_pct",
)
#: The equations are evaluated with the paper's parameters only (``model == paper`` rows carry
#: ``parameter_set == paper``).
EQ_SET = "paper"
EQ_GROUP = "Eqs. (3)–(9), cruise only"
DENSITY_COLUMNS = ("scenario", "temperature_c", "relative_humidity_pct", "rho_kgm3", "change_pct")
PEER_COLUMNS = ("model", "kind", "n", "mape_all_pct")
#: An optimum counts as the paper's when it is within half the speed grid step (1 m/s, Choi 2026
#: sec. 2.2) of the published speed.
V_MATCH_MS = 0.5
ZERO_C_IN_K = 273.15  # K, as in the paper's density formula (sec. 2.3 item 2)


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "table4": results_path(config, "exp2/table4.csv"),
        "table3": results_path(config, "exp3/table3.csv"),
        "densities": results_path(config, "exp3/densities.csv"),
        "peers": results_path(config, "exp1/peer_models.csv"),
        "flights": results_path(config, "exp1/validation_by_flight.csv"),
        "paper": PAPER_VALUES,
    }


def _one(df: pd.DataFrame, source: str, **keys: Any) -> pd.Series | None:
    sel = df
    for k, v in keys.items():
        sel = sel[sel[k] == v]
    if len(sel) > 1:
        raise ReportInputError(f"{source}: {len(sel)} rows for {keys}, expected one")
    return sel.iloc[0] if len(sel) else None


def _edge(row: pd.Series | None) -> str:
    """``"16.0*"`` for an optimum at the edge of the speed grid (no interior minimum)."""
    if row is None:
        return MISSING
    text = num(row["v_opt_ms"], 1)
    interior = str(row["interior"]).strip().lower() in ("true", "1")
    return text if interior else text + "*"


def _table3_rows(
    ctx: BuildContext, t3: pd.DataFrame, paper: dict[str, Any], src3: str, sets: list[str]
) -> dict[str, Any]:
    """The paper's Table 3 scenarios at its payloads: the equations, the paper, the simulator
    under each parameter set (energy at the set's calm-air optimum and change)."""
    rows3 = []
    for plat in list(dict.fromkeys(t3["platform"].astype(str))):
        sub = t3[t3["platform"].astype(str) == plat]
        for scen in [s for s in paper["table3"] if s in set(sub["scenario"].astype(str))]:
            pv = paper["table3"][scen].get(plat)
            eq = _one(sub, src3, scenario=scen, model="paper", parameter_set=EQ_SET)
            row = {
                "platform": platform_name(plat),
                "payload": float(sub["payload_kg"].iloc[0]),
                "scenario": scenario_name(scen),
                "eq_e": eq["energy_wh"] if eq is not None else float("nan"),
                "eq_c": eq["change_pct"] if eq is not None else float("nan"),
                "paper_e": paper_range(*pv["energy_wh"]) if pv else MISSING,
                "paper_c": paper_range(*pv["change_pct"]) if pv else MISSING,
            }
            for ps in sets:
                sim = _one(sub, src3, scenario=scen, model="sim", parameter_set=ps)
                row[f"sim_e_{ps}"] = sim["energy_wh"] if sim is not None else float("nan")
                row[f"sim_c_{ps}"] = sim["change_pct"] if sim is not None else float("nan")
            rows3.append(row)
    for i, r in enumerate(rows3):
        r["_plat"] = r["platform"]
        if i and rows3[i - 1]["_plat"] == r["_plat"]:
            r["platform"] = ""
    signed = lambda v: num(v, 1, signed=True)  # noqa: E731
    energy = lambda v: num(v, 0 if abs(float(v)) >= 100 else 1) if pd.notna(v) else MISSING  # noqa: E731
    table3 = ctx.table(
        "tab:eq-table3",
        "Energy of the 5 km mission at the calm-air optimal speed and its change from the "
        f"baseline in each scenario of {ctx.paper_ref('Table', 3)}: Eqs. (3)–(9) as written "
        "(cruise only, with the scenario's air density and, as our extension, its wind), the "
        "paper's values and our simulator under each parameter set (whole mission).",
        [
            Column("platform", "Platform", numeric=False, css_class="nowrap"),
            Column("scenario", "Scenario", numeric=False),
            Column("eq_e", "E", "Wh", energy, group=EQ_GROUP),
            Column("eq_c", "Δ", "%", signed, group=EQ_GROUP),
            Column("paper_e", "E", "Wh", group=ctx.paper_ref("Table", 3, cap=True)),
            Column("paper_c", "Δ", "%", group=ctx.paper_ref("Table", 3, cap=True)),
            *(
                col
                for ps in sets
                for col in (
                    Column(f"sim_e_{ps}", "E", "Wh", energy, group=f"Simulator, {SET_NAMES[ps]}"),
                    Column(f"sim_c_{ps}", "Δ", "%", signed, group=f"Simulator, {SET_NAMES[ps]}"),
                )
            ),
        ],
        rows3,
        css_class="small",
        notes=f"Payloads as in {ctx.paper_ref('Table', 3)}. "
        "The paper's Eqs. (3)–(9) have no wind term: the equations' wind cases are ours, "
        "E = P(v_air) d / v_ground with the airspeed v_air of the scenario. – : no optimum "
        "(too few speeds of the grid can be flown in the scenario; Experiment 3).",
    )

    return {"signed": signed, "table3": table3}


def build(ctx: BuildContext) -> dict[str, Any]:
    """Tables and generated sentences of the paper-equations section."""
    t4 = ctx.csv("table4", T4_COLUMNS)
    t3 = ctx.csv("table3", T3_COLUMNS)
    dens = ctx.csv("densities", DENSITY_COLUMNS)
    peers = ctx.csv("peers", PEER_COLUMNS)
    paper = read_paper_values(
        ctx.path("paper"),
        ("table4", "table3", "densities", "rho_eq3_kgm3", "density_formula", "table2"),
    )
    src4, src3 = str(ctx.path("table4")), str(ctx.path("table3"))

    sets = parameter_sets(t4, src4)
    # --- Table 4: optimum per platform and payload ------------------------------------------
    rows4 = []
    platforms = list(dict.fromkeys(t4["platform"].astype(str)))
    for plat in platforms:
        pv = paper["table4"].get(plat)
        sub = t4[t4["platform"].astype(str) == plat]
        for payload in sorted(sub["payload_kg"].unique()):
            eq = _one(sub, src4, payload_kg=payload, model="paper", parameter_set=EQ_SET)
            row = {
                "platform": platform_name(plat) if not rows4 or rows4[-1]["_plat"] != plat else "",
                "_plat": plat,
                "payload": payload,
                "eq_v": _edge(eq),
                "eq_e": eq["e_min_wh"] if eq is not None else float("nan"),
                "paper_v": num(pv["v_opt_ms"], 0) if pv else MISSING,
                "paper_e": paper_range(*pv["e_min_wh"]) if pv else MISSING,
                "_eq": eq,
                "_pv": pv,
            }
            for ps in sets:
                sim = _one(sub, src4, payload_kg=payload, model="sim", parameter_set=ps)
                row[f"sim_v_{ps}"] = _edge(sim)
                row[f"sim_e_{ps}"] = sim["e_min_wh"] if sim is not None else float("nan")
            rows4.append(row)
    energy = lambda v: num(v, 0 if abs(float(v)) >= 100 else 1) if pd.notna(v) else MISSING  # noqa: E731
    table4 = ctx.table(
        "tab:eq-table4",
        "Optimal cruise speed on the speed grid and the energy of a 5 km mission at it (calm, "
        "25 °C): Choi's Eqs. (3)–(9) as written (cruise only, the paper's parameters), the "
        f"values the paper reports ({ctx.paper_ref('Table', 4)}: one speed and one energy "
        "range per platform over its payloads) and our simulator (whole mission) under each "
        "parameter set.",
        [
            Column("platform", "Platform", numeric=False, css_class="nowrap"),
            Column("payload", "Payload", "kg", fixed(1)),
            Column("eq_v", "Speed", "m/s", group=EQ_GROUP),
            Column("eq_e", "Energy", "Wh", energy, group=EQ_GROUP),
            Column("paper_v", "Speed", "m/s", group=ctx.paper_ref("Table", 4, cap=True)),
            Column("paper_e", "Energy", "Wh", group=ctx.paper_ref("Table", 4, cap=True)),
            *(
                col
                for ps in sets
                for col in (
                    Column(f"sim_v_{ps}", "Speed", "m/s", group=f"Simulator, {SET_NAMES[ps]}"),
                    Column(
                        f"sim_e_{ps}", "Energy", "Wh", energy, group=f"Simulator, {SET_NAMES[ps]}"
                    ),
                )
            ),
        ],
        rows4,
        css_class="small",
        notes=(
            "* : no interior minimum on the speed grid; the value is the grid edge "
            "(Experiment 2 extends the range). "
            if any(str(v).endswith("*") for r in rows4 for k, v in r.items() if "_v" in k)
            else ""
        )
        + "The equations' energy is that of cruise alone; the simulator's includes take-off, "
        "climb, descent and landing.",
    )
    # per-platform summary sentences: do the equations reproduce the paper's numbers?
    eq_claims = []
    for plat in platforms:
        rs = [r for r in rows4 if r["_plat"] == plat and r["_eq"] is not None]
        pv = paper["table4"].get(plat)
        if not rs or not pv:
            continue
        vs = [float(r["_eq"]["v_opt_ms"]) for r in rs]
        es = [float(r["_eq"]["e_min_wh"]) for r in rs]
        lo, hi = pv["e_min_wh"]
        eq_claims.append(
            {
                "platform": platform_name(plat),
                "v_text": span(min(vs), max(vs), decimals=1),
                "e_text": span(min(es), max(es), decimals=1),
                "v_lo": min(vs),
                "v_hi": max(vs),
                "paper_v": pv["v_opt_ms"],
                "e_lo": min(es),
                "e_hi": max(es),
                "paper_e": paper_range(lo, hi),
                "e_ratio": (sum(es) / len(es)) / ((lo + hi) / 2) if lo and hi else float("nan"),
                "n": len(es),
                "n_in": sum(outside_range(e, lo, hi) == 0.0 for e in es),
                "n_v": sum(abs(v - float(pv["v_opt_ms"])) <= V_MATCH_MS for v in vs),
            }
        )

    _r = _table3_rows(ctx, t3, paper, src3, parameter_sets(t3, src3))
    signed = _r["signed"]
    table3 = _r["table3"]
    # --- real data (M100) ----------------------------------------------------------------
    kinds = peers["kind"].astype(str)

    def mape(kind: str) -> float:
        sel = peers.loc[kinds == kind, "mape_all_pct"]
        return float(sel.iloc[0]) if len(sel) else float("nan")

    real = {
        "paper_eq": mape("paper"),
        "paper_eq_fair": mape("paper + simulated non-cruise"),
        "paper_eq_cruise": mape("paper vs measured cruise"),
        "sim": mape("simulator"),
        "floor": mape("floor"),
        "n": int(peers.loc[kinds == "paper", "n"].iloc[0]) if (kinds == "paper").any() else 0,
        "paper_claim_hi": max(v["mape_pct"] for v in paper["table2"].values()),
        "share": cruise_share(ctx.csv("flights", ("energy_real_wh", "real_cruise_wh"), min_rows=1)),
    }

    # --- air density -------------------------------------------------------------------
    dens = dens.copy()
    paper_d = paper["densities"]
    shown = [s for s in dens["scenario"].astype(str) if s in paper_d]
    drows = []
    for scen in shown:
        r = dens[dens["scenario"].astype(str) == scen].iloc[0]
        drows.append(
            {
                "scenario": scenario_name(scen),
                "t": r["temperature_c"],
                "rh": r["relative_humidity_pct"],
                "rho": r["rho_kgm3"],
                "rho_dry": r.get("rho_dry_kgm3", float("nan")),
                "ours": r["change_pct"],
                "dry": r.get("change_dry_formula_pct", float("nan")),
                "paper": paper_d[scen],
                "_scen": scen,
            }
        )
    if not drows:
        raise ReportInputError(
            f"{ctx.path('densities')}: none of the paper's density scenarios {list(paper_d)}"
        )
    dtable = ctx.table(
        "tab:eq-density",
        "Air density of the thermal scenarios (moist-air formula of the paper's sec. 2.3 with "
        "its saturation-pressure formula) and its change from the 25 °C / 50 % RH reference, "
        "beside the dry-air formula and the changes the paper states.",
        [
            Column("scenario", "Scenario", numeric=False),
            Column("t", "T", "°C", fixed(0)),
            Column("rh", "RH", "%", fixed(0)),
            Column("rho", "ρ moist", "kg/m³", fixed(4)),
            Column("rho_dry", "ρ dry", "kg/m³", fixed(4)),
            Column("ours", "Δρ moist", "%", signed),
            Column("dry", "Δρ dry", "%", signed),
            Column("paper", "Δρ paper", "%", signed),
        ],
        drows,
    )
    base = next((r for r in drows if r["_scen"] == "baseline"), None)
    rho_eq3 = float(paper["rho_eq3_kgm3"])
    formula = paper["density_formula"]
    t_of_rho = float(formula["p_pa"]) / (float(formula["r_jkgk"]) * rho_eq3) - ZERO_C_IN_K
    density = {
        "rho_eq3": rho_eq3,
        "stated_t": paper.get("rho_eq3_stated_temperature_c", float("nan")),
        "t_of_rho": t_of_rho,
        "base_rho": base["rho"] if base else float("nan"),
        "excess_pct": 100 * (rho_eq3 / base["rho"] - 1) if base else float("nan"),
        "rows": [r for r in drows if r["_scen"] != "baseline"],
        "exp_rho": sorted(
            {
                round(float(x), 4)
                for x in t3.loc[t3["scenario"].astype(str) == "baseline", "rho_kgm3"]
            }
        )
        if "rho_kgm3" in t3.columns
        else [],
        "max_dev": max(abs(float(r["ours"]) - float(r["paper"])) for r in drows),
    }
    ctx.summarise(
        "Evaluated as written with the paper's parameters, its Eqs. (3)–(9) give optimal "
        "speeds of "
        + join_words(
            f"{c['v_text']} m/s for the {c['platform']} (paper: {num(c['paper_v'], 0)} m/s)"
            for c in eq_claims
        )
        + "."
    )
    return {
        "table4": table4,
        "table3": table3,
        "dtable": dtable,
        "eq_claims": eq_claims,
        "real": real,
        "density": density,
        "v_match": V_MATCH_MS,
        "paper_rho": PAPER_RHO,  # Experiment 2 evaluates the equations at the paper's value
    }


SECTION = Section(
    key="paper_equations",
    title="The paper's equations against the paper's numbers",
    order=40,
    template="sections/paper_equations.html.j2",
    build=build,
    inputs=_inputs,
)
