"""Manufacturer check: DJI's published Matrice 100 flight times against the M100 efficiencies
learned in Experiment 1 (``results/exp1/manufacturer_check.csv``, rule ``exp1_manufacturer``).

DJI does not state the flight profile of its times; the assumption the predictions rest on
(hover in still air at the :class:`sim.physics.atmosphere.Environment` defaults until a
low-battery landing) is stated in the text from the same defaults the rule uses.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from sim.physics.atmosphere import Environment
from sim.reporting.formatting import Column, fixed, integer, num
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import BuildContext, Section
from sim.reporting.sections._common import results_path

COLUMNS = (
    "platform",
    "battery",
    "takeoff_mass_g",
    "payload_g",
    "published_min",
    "avionics_w",
    "hover_power_w",
    "cutoff_min",
    "reserve_min",
    "error_cutoff_pct",
    "error_reserve_pct",
)


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {"table": results_path(config, "exp1/manufacturer_check.csv")}


def build(ctx: BuildContext) -> dict[str, Any]:
    """The comparison table and the count of cases within the target."""
    df = ctx.csv("table", COLUMNS)
    try:
        tol = float(ctx.config["report"]["targets"]["manufacturer_pct"])
        reserve = float(ctx.config["exp1"]["manufacturer"]["reserve"])
    except KeyError as exc:
        raise ReportInputError(
            f"configuration lacks {exc.args[0]!r} (report.targets.manufacturer_pct, "
            "exp1.manufacturer.reserve)"
        ) from exc
    loads = list(dict.fromkeys(pd.to_numeric(df["avionics_w"], errors="coerce")))
    if not loads:
        raise ReportInputError(f"{ctx.path('table')}: no avionics load")
    calibrated, others = loads[0], loads[1:]
    key = ["platform", "battery", "takeoff_mass_g", "payload_g", "published_min"]
    cases = df.drop_duplicates(key)[key]
    rows, checks = [], []
    signed = lambda v: num(v, 1, signed=True)  # noqa: E731
    for _, c in cases.iterrows():
        row: dict[str, Any] = {
            "battery": c["battery"],
            "payload": c["payload_g"],
            "mass": c["takeoff_mass_g"],
            "dji": c["published_min"],
        }
        for i, load in enumerate(loads):
            sel = df[(df[key] == c[key]).all(axis=1) & (df["avionics_w"] == load)]
            if sel.empty:
                raise ReportInputError(
                    f"{ctx.path('table')}: no row for {c['battery']}, {c['payload_g']} g at "
                    f"avionics {load} W"
                )
            r = sel.iloc[0]
            row[f"cut_{i}"] = r["cutoff_min"]
            row[f"ecut_{i}"] = r["error_cutoff_pct"]
            row[f"res_{i}"] = r["reserve_min"]
            row[f"eres_{i}"] = r["error_reserve_pct"]
            for what in ("cutoff", "reserve"):
                err = float(r[f"error_{what}_pct"])
                checks.append({"load": i, "what": what, "err": err, "ok": abs(err) <= tol})
        rows.append(row)
    groups = [f"calibrated avionics, {num(calibrated, 1)} W"] + [
        f"avionics {num(x, 1)} W" for x in others
    ]
    cols = [
        Column("battery", "Battery", numeric=False, css_class="nowrap"),
        Column("payload", "Payload", "g", fixed(0)),
        Column("mass", "Take-off", "g", fixed(0)),
        Column("dji", "DJI", "min", fixed(0)),
    ]
    for i, g in enumerate(groups):
        cols += [
            Column(f"cut_{i}", "Cut-off", "min", fixed(1), group=g),
            Column(f"ecut_{i}", "Error", "%", signed, group=g),
            Column(f"res_{i}", f"{num(100 * reserve, 0)} % left", "min", fixed(1), group=g),
            Column(f"eres_{i}", "Error", "%", signed, group=g),
        ]
    table = ctx.table(
        "tab:manufacturer",
        "DJI's published flight times of the Matrice 100 against the hover endurance predicted "
        "with the efficiencies learned on the instrumented vehicle (stock masses and packs): "
        f"time to the pack's cut-off and to {num(100 * reserve, 0)} % charge left.",
        cols,
        rows,
        css_class="small",
        notes=f"Error: predicted / published − 1. Target: within ±{num(tol, 0)} %.",
    )
    env = Environment()
    summary = {}
    for i, _load in enumerate(loads):
        for what in ("cutoff", "reserve"):
            sel = [c for c in checks if c["load"] == i and c["what"] == what]
            summary[f"{i}_{what}"] = {
                "n": len(sel),
                "ok": sum(c["ok"] for c in sel),
                "lo": min(c["err"] for c in sel),
                "hi": max(c["err"] for c in sel),
            }
    cut = summary["0_cutoff"]
    ctx.summarise(
        "Out of sample, the learned efficiencies predict DJI's published M100 flight times "
        f"(hover to cut-off) within ±{num(tol, 0)} % in {integer(cut['ok'])} of "
        f"{integer(cut['n'])} battery–payload cases "
        f"({num(cut['lo'], 1)} to {num(cut['hi'], 1, signed=True)} %)."
    )
    return {
        "table": table,
        "summary": summary,
        "loads": loads,
        "groups": groups,
        "tol": tol,
        "reserve_pct": 100.0 * reserve,
        "env": env,
        "n_cases": len(rows),
    }


SECTION = Section(
    key="manufacturer",
    title="Manufacturer check: DJI's published flight times",
    order=35,
    template="sections/manufacturer.html.j2",
    build=build,
    inputs=_inputs,
)
