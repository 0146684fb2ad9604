"""Schema of the quoted-numbers files ``results/<part>/quoted.csv`` (:mod:`sim.quoting`).

One row per number the report quotes in its text: a dotted key, the value, its unit, the
decimals it is quoted with, what it is, the evidence class of the number (``arithmetic``,
``inside``, ``extrapolated``, ``data``, ``n/a``) and the result table it is read or computed
from. The report places these numbers; it computes none.
"""

from __future__ import annotations

from sim.tables import Column, TableSchema

EVIDENCE = ("data", "arithmetic", "inside", "extrapolated", "n/a", "")

QUOTED = TableSchema(
    "quoted",
    "Numbers the report quotes in its text (results/<part>/quoted.csv, sim.quoting).",
    (
        Column("key", "str", unique=True),
        Column("value", "float", nullable=True),
        Column("text", "str", nullable=True),
        Column("unit", "str", nullable=True),
        Column("decimals", "int", min=0, max=12),
        Column("what", "str"),
        Column("evidence", "str", nullable=True, values=EVIDENCE),
        Column("source", "str"),
    ),
    key="key",
)

SCHEMAS = (QUOTED,)
