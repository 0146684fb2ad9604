"""Glossary: every symbol and term of the report with its definition (``report/labels.yaml``)."""

from __future__ import annotations

from typing import Any

from sim.reporting.formatting import Column
from sim.reporting.registry import BuildContext, Section

#: label kinds whose entries with a definition are listed, in this order
KINDS = ("symbol", "parameter_set", "mode", "variant", "evidence")


def build(ctx: BuildContext) -> dict[str, Any]:
    """The glossary table."""
    rows = []
    for kind in KINDS:
        for key in ctx.labels.keys(kind):
            d = ctx.labels.definition(kind, key)
            if d:
                rows.append({"term": ctx.labels.name(kind, key), "definition": d})
    table = ctx.table(
        "tab:glossary",
        [Column("term", "Term", numeric=False), Column("definition", "Meaning", numeric=False)],
        rows,
        css_class="small glossary",
        source="report/labels.yaml",
    )
    return {"glossary": table}


SECTION = Section(
    key="glossary",
    title="Glossary",
    order=85,
    template="main/glossary.html.j2",
    build=build,
    numbered=False,
)
