"""The sections that are text only: the introduction, the limitations and the conclusions.

Their numbers are quoted numbers (``q("key")``), their words are in their partials.
"""

from __future__ import annotations

from typing import Any

from sim.reporting.registry import BuildContext, Section


def _nothing(ctx: BuildContext) -> dict[str, Any]:
    return {}


SECTIONS = [
    Section(key="introduction", title="Introduction", order=10,
            template="main/introduction.html.j2", build=_nothing),
    Section(key="limitations", title="Limitations", order=70,
            template="main/limitations.html.j2", build=_nothing),
    Section(key="conclusions", title="Conclusions", order=80,
            template="main/conclusions.html.j2", build=_nothing),
]  # fmt: skip
