"""The reference lists of the report and of the supplement (entries: report/bibliography.yaml)."""

from __future__ import annotations

from typing import Any

from sim.reporting.registry import BuildContext, Section


def _nothing(ctx: BuildContext) -> dict[str, Any]:
    return {}


SECTIONS = [
    Section(key="references", title="References", order=99, template="references.html.j2",
            build=_nothing, numbered=False),
    Section(key="s_references", title="References", order=99, template="references.html.j2",
            build=_nothing, numbered=False, document="supplement"),
]  # fmt: skip
