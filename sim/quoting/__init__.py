"""Quoted numbers: every number the report's text quotes, computed upstream.

An experiment's ``<part>_quoted`` rule computes, from its result tables, each number the report
states in a sentence and writes it to ``results/<part>/quoted.csv`` (schema
:mod:`sim.tables.quoted`): the pattern of a script writing a value and the document placing it.
Tables are shown from their result files directly; only sentences need quoted numbers.

    qs = QuoteSet("results/exp1/table2.csv")
    qs.add("exp1.replay.mape.all", 2.153, "%", 2, "held-out replay MAPE, all route flights",
           evidence="inside")
    qs.write("results/exp1/quoted.csv")

A key is dotted (``<part>.<topic>.<name>``, lower case, digits, ``_`` and ``-``); the report
reads it with ``q("exp1.replay.mape.all")`` and fails naming the key when it is missing.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass

import pandas as pd

from sim.tables import read_table, write_table

__all__ = ["KEY_PATTERN", "Quote", "QuoteSet", "read_quoted"]

KEY_PATTERN = re.compile(r"^[a-z0-9_\-]+(\.[a-z0-9_\-]+)+$")


@dataclass(frozen=True)
class Quote:
    """One quoted number (or a short text such as a platform list)."""

    key: str
    value: float
    unit: str
    decimals: int
    what: str
    source: str
    evidence: str = ""
    text: str = ""

    def __post_init__(self) -> None:
        if not KEY_PATTERN.match(self.key):
            raise ValueError(f"quoted key {self.key!r} must be dotted lower-case words")
        if not isinstance(self.decimals, int) or not 0 <= self.decimals <= 12:
            raise ValueError(f"quoted {self.key}: decimals must be 0-12, got {self.decimals!r}")


class QuoteSet:
    """An ordered set of :class:`Quote` s of one part of the pipeline."""

    def __init__(self, default_source: str = "") -> None:
        self.default_source = default_source
        self._items: dict[str, Quote] = {}

    def add(
        self,
        key: str,
        value: float | int | bool | None,
        unit: str = "",
        decimals: int = 2,
        what: str = "",
        *,
        evidence: str = "",
        source: str | None = None,
    ) -> None:
        """Add a number (``None`` and NaN are stored as empty: the report prints a dash)."""
        if key in self._items:
            raise ValueError(f"quoted key {key!r} added twice")
        v = math.nan if value is None else float(value)
        self._items[key] = Quote(key, v, unit, int(decimals), what or key,
                                 source or self.default_source, evidence)  # fmt: skip

    def add_text(self, key: str, text: str, what: str = "", *, source: str | None = None) -> None:
        """Add a short text value (e.g. a list of platform keys, a limit's name)."""
        if key in self._items:
            raise ValueError(f"quoted key {key!r} added twice")
        self._items[key] = Quote(key, math.nan, "", 0, what or key,
                                 source or self.default_source, "", str(text))  # fmt: skip

    def extend(self, quotes: Iterable[Quote]) -> None:
        """Add ready quotes (keys must be new)."""
        for q in quotes:
            if q.key in self._items:
                raise ValueError(f"quoted key {q.key!r} added twice")
            self._items[q.key] = q

    def __iter__(self):
        return iter(list(self._items.values()))

    def __len__(self) -> int:
        return len(self._items)

    def __contains__(self, key: str) -> bool:
        return key in self._items

    def __getitem__(self, key: str) -> Quote:
        return self._items[key]

    def frame(self) -> pd.DataFrame:
        """The quotes as a table (schema ``quoted``)."""
        rows = [
            {"key": q.key, "value": q.value, "text": q.text, "unit": q.unit,
             "decimals": q.decimals, "what": q.what, "evidence": q.evidence, "source": q.source}
            for q in self._items.values()
        ]  # fmt: skip
        cols = ["key", "value", "text", "unit", "decimals", "what", "evidence", "source"]
        return pd.DataFrame(rows, columns=cols)

    def write(self, path: str | os.PathLike[str]) -> None:
        """Write atomically (schema-checked)."""
        write_table(self.frame(), path, "quoted")


def read_quoted(path: str | os.PathLike[str]) -> pd.DataFrame:
    """A quoted-numbers file, schema-checked."""
    return read_table(path, "quoted")
