"""The numbers the report quotes in its text, read from the quoted-numbers files.

Every number in a sentence of the report is computed upstream by a pipeline rule and written to
``results/<part>/quoted.csv`` (:mod:`sim.quoting`); the templates place them with ``q("key")``,
which formats the value with the decimals and unit its producer chose and marks it in the HTML
(``<span class="q" data-q="key">``), so that a test can check that no number of the text comes
from anywhere else. A missing key stops the report naming it. ``qv("key")`` gives the raw value
for a template's conditions (``{% if qv("x") > 0 %}``), ``qt("key")`` a quoted text.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
from markupsafe import Markup, escape

from sim.reporting.formatting import MISSING, num
from sim.reporting.inputs import ReportInputError, read_csv

__all__ = ["Quoted", "QuotedStore"]

_COLUMNS = ("key", "value", "text", "unit", "decimals", "what", "evidence", "source")
#: units printed without a space before them
_TIGHT_UNITS = ("%",)


@dataclass(frozen=True)
class Quoted:
    """One quoted number or text."""

    key: str
    value: float
    text: str
    unit: str
    decimals: int
    what: str
    evidence: str
    source: str

    def formatted(
        self, decimals: int | None = None, *, signed: bool = False, unit: bool = True,
        absolute: bool = False,
    ) -> str:  # fmt: skip
        """The value as text (``"2.15 %"``, ``"14.3 m/s"``); the dash when missing."""
        if self.text:
            return self.text
        v = abs(self.value) if absolute and math.isfinite(self.value) else self.value
        t = num(v, self.decimals if decimals is None else decimals, signed=signed)
        if t == MISSING or not unit or not self.unit or self.unit == "-":
            return t
        return f"{t}\u00a0{self.unit}"


class QuotedStore:
    """The quoted numbers of the run, from one or more ``quoted.csv`` files."""

    def __init__(self, paths: Iterable[str | Path]) -> None:
        frames = []
        for p in paths:
            df = read_csv(p, _COLUMNS, min_rows=0)
            frames.append(df.assign(_file=str(p)))
        df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=_COLUMNS)
        dup = df["key"][df["key"].duplicated()]
        if len(dup):
            raise ReportInputError(f"quoted key(s) in more than one file: {sorted(set(dup))[:5]}")
        self.items: dict[str, Quoted] = {}
        for r in df.itertuples():
            text = "" if pd.isna(r.text) else str(r.text)
            self.items[str(r.key)] = Quoted(
                str(r.key), float(r.value) if pd.notna(r.value) else math.nan, text,
                "" if pd.isna(r.unit) else str(r.unit), int(r.decimals), str(r.what),
                "" if pd.isna(r.evidence) else str(r.evidence), str(r.source),
            )  # fmt: skip
        self.used: set[str] = set()

    def get(self, key: str) -> Quoted:
        """The quoted item ``key``; raises naming the key (and the files read)."""
        try:
            item = self.items[key]
        except KeyError:
            raise ReportInputError(
                f"the report quotes {key!r}, which no quoted.csv holds (add it to the part's "
                "quoted rule, sim/experiments/*/quoted.py)"
            ) from None
        self.used.add(key)
        return item

    def __call__(
        self, key: str, decimals: int | None = None, *, signed: bool = False, unit: bool = True,
        absolute: bool = False,
    ) -> Markup:  # fmt: skip
        """``q("key")`` in templates: the formatted value, marked with its key."""
        item = self.get(key)
        text = item.formatted(decimals, signed=signed, unit=unit, absolute=absolute)
        return Markup(f'<span class="q" data-q="{escape(key)}">{escape(text)}</span>')

    def range(self, lo_key: str, hi_key: str, *, signed: bool = False) -> Markup:
        """``qr("lo", "hi")``: ``"14.2–15.7 m/s"``; one value when both ends print alike;
        ``"−7.0 to +5.4 %"`` when an end is negative or signs are asked for."""
        lo, hi = self.get(lo_key), self.get(hi_key)
        a = lo.formatted(signed=signed, unit=False)
        b = hi.formatted(signed=signed, unit=False)
        unit = hi.unit if hi.unit and hi.unit != "-" else ""
        sep = " to " if (signed or a.startswith("−") or b.startswith("−")) else "–"
        text = a if a == b else f"{a}{sep}{b}"
        if unit and text != MISSING:
            text += f"\u00a0{unit}"
        keys = escape(f"{lo_key} {hi_key}")
        return Markup(f'<span class="q" data-q="{keys}">{escape(text)}</span>')

    def value(self, key: str) -> float:
        """``qv("key")``: the raw value (NaN when missing) for conditions in templates."""
        return self.get(key).value

    def has(self, key: str) -> bool:
        """``qhas("key")``: whether the run quotes ``key`` (a case the configuration may leave
        out, e.g. a platform of a reduced run)."""
        return key in self.items

    def text(self, key: str) -> str:
        """``qt("key")``: a quoted text value."""
        return self.get(key).text
