"""Discussion: the paper's claims, each verdict with the evidence it rests on.

The verdicts are decided upstream (rule ``verdicts``, ``results/discussion/claims.csv``); this
builder formats them: the claim quoted verbatim (``report/paper_quotes.yaml``), the kind of
evidence, what was evaluated, the paper's value, ours, the verdict and what it depends on.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sim.reporting.formatting import MISSING, Column, num
from sim.reporting.registry import BuildContext, Section
from sim.reporting.sections._shared import (
    PAPER_QUOTES,
    fnum,
    range_cell,
    read_yaml_input,
    results_path,
)

#: claim key -> the key of its quotation in paper_quotes.yaml (None: described, not quoted)
QUOTE_OF = {
    "validation": "validation",
    "statistics": "statistics",
    "optimal_speed": "optimal_speed",
    "energy": None,
    "headwind": "headwind",
    "cold_dry": "cold_dry",
    "density": "density_cold",
}


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {"claims": results_path(config, "discussion/claims.csv"), "quotes": PAPER_QUOTES}


def _decimals(unit: str) -> int:
    return {"%": 1, "m/s": 1, "Wh": 0}.get(unit, 1)


def _value(lo: Any, hi: Any, unit: str, bound: str = "") -> str:
    d = _decimals(unit)
    a, b = fnum(lo), fnum(hi)
    if a != a and b != b:
        return MISSING
    if a != a:
        return f"{bound or '≤'} {num(b, d)} {unit}".strip()
    return f"{range_cell(a, b, d)} {unit}".strip()


def build(ctx: BuildContext) -> dict[str, Any]:
    """The claims table."""
    claims = ctx.csv("claims", ("claim", "order", "kind", "subject", "verdict"))
    quotes = read_yaml_input(ctx.path("quotes"))
    rows, last = [], None
    for r in claims.sort_values(["order"], kind="stable").to_dict("records"):
        claim = str(r["claim"])
        qkey = QUOTE_OF.get(claim)
        first = claim != last
        last = claim
        quote = quotes.get(qkey) if qkey else None
        what = str(r["subject"])
        if (
            isinstance(r.get("parameter_set"), str)
            and r["parameter_set"]
            and r["kind"] != "arithmetic"
        ):
            what += f", {ctx.labels.short('parameter_set', r['parameter_set'])}"
        mass = fnum(r.get("mass_kg"))
        if mass == mass:
            what += f", {num(mass, 2)} kg"
        unit = "" if str(r.get("unit")) == "nan" else str(r.get("unit") or "")
        n, n_ok = int(fnum(r.get("n")) or 0), int(fnum(r.get("n_consistent")) or 0)
        rows.append({
            "claim": (f"“{quote['quote']}” ({quote['where']})" if quote else
                      ctx.labels.name("claim", claim)) if first else "",
            "kind": ctx.labels.name("evidence", r["kind"]) if r["kind"] != "method" else "method",
            "what": what,
            "paper": _value(r.get("paper_lo"), r.get("paper_hi"), unit),
            "ours": _value(r.get("ours_lo"), r.get("ours_hi"), unit),
            "count": f"{n_ok}/{n}" if n > 1 else MISSING,
            "verdict": str(r["verdict"]),
            "depends": str(r.get("depends_on") or "") if str(r.get("depends_on")) != "nan" else "",
        })  # fmt: skip
    table = ctx.table(
        "tab:claims",
        [
            Column("claim", "Claim (quoted)", numeric=False),
            Column("kind", "Evidence", numeric=False),
            Column("what", "Evaluated", numeric=False),
            Column("paper", "Paper", numeric=False),
            Column("ours", "Ours", numeric=False),
            Column("count", "in range", numeric=False),
            Column("verdict", "Verdict", numeric=False),
            Column("depends", "Depends on", numeric=False),
        ],
        rows,
        css_class="small claims long",
        source="results/discussion/claims.csv",
    )
    return {"claims_table": table}


SECTION = Section(
    key="discussion",
    title="Discussion: the paper's claims",
    order=60,
    template="main/discussion.html.j2",
    build=build,
    inputs=_inputs,
)
