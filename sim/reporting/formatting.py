"""Number and table formatting for the report.

Every number that appears in a sentence or a table of the report passes through these functions,
so that the text is generated from the result files and formatted consistently: a true minus sign,
a fixed number of decimals per quantity, an en dash for missing values, and thin spaces between
thousands groups are *not* used (plain digits extract cleanly from the PDF and are what a reader
searches for).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from numbers import Real
from typing import Any

MISSING = "–"  # en dash for a missing / non-finite value
MINUS = "−"  # U+2212, the typographic minus sign


class FormatError(ValueError):
    """A value could not be formatted as a number (names the value and what was expected)."""


def _as_float(value: Any, what: str = "value") -> float | None:
    """Return ``value`` as a float, ``None`` for missing values; raise for non-numbers."""
    if value is None:
        return None
    if isinstance(value, bool):
        raise FormatError(f"{what}: expected a number, got the boolean {value!r}")
    if isinstance(value, Real):
        out = float(value)
    else:
        try:
            out = float(value)
        except (TypeError, ValueError) as exc:
            raise FormatError(f"{what}: expected a number, got {value!r}") from exc
    if math.isnan(out):
        return None
    return out


def num(value: Any, decimals: int = 1, *, signed: bool = False) -> str:
    """Format a number with a fixed number of decimals.

    ``num(-3.14159, 2) == "−3.14"``; ``num(float("nan")) == "–"``; with ``signed=True`` a positive
    value gets a leading ``+`` (for differences and changes).
    """
    if decimals < 0:
        raise FormatError(f"decimals must be >= 0, got {decimals}")
    x = _as_float(value)
    if x is None:
        return MISSING
    if math.isinf(x):
        return ("" if x > 0 else MINUS) + "∞"
    text = f"{abs(x):.{decimals}f}"
    is_zero = float(text) == 0.0
    if x < 0 and not is_zero:
        return MINUS + text
    if signed and x > 0 and not is_zero:
        return "+" + text
    return text


def integer(value: Any) -> str:
    """Format a count (rounded to the nearest integer)."""
    x = _as_float(value)
    if x is None:
        return MISSING
    if math.isinf(x):
        return num(x)
    return num(round(x), 0)


def sig(value: Any, digits: int = 3) -> str:
    """Format a number to ``digits`` significant figures, without switching to exponent notation
    for magnitudes between 1e-4 and 1e9."""
    if digits < 1:
        raise FormatError(f"significant digits must be >= 1, got {digits}")
    x = _as_float(value)
    if x is None:
        return MISSING
    if x == 0.0 or math.isinf(x):
        return num(x, 0)
    magnitude = math.floor(math.log10(abs(x)))
    if not -4 <= magnitude < 9:
        mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
        mantissa = mantissa.replace("-", MINUS)
        return f"{mantissa}×10^{int(exponent)}"
    decimals = digits - 1 - magnitude
    return num(round(x, decimals), max(decimals, 0))


def pct(value: Any, decimals: int = 1, *, signed: bool = False, fraction: bool = False) -> str:
    """Format a percentage: ``pct(12.345) == "12.3 %"``; ``fraction=True`` multiplies by 100."""
    x = _as_float(value)
    if x is None:
        return MISSING
    return num(x * 100.0 if fraction else x, decimals, signed=signed) + " %"


def qty(value: Any, unit: str, decimals: int = 1, *, signed: bool = False) -> str:
    """A number with its unit, separated by a no-break space: ``qty(8, "m/s", 0) == "8 m/s"``."""
    text = num(value, decimals, signed=signed)
    return text if text == MISSING else f"{text}\u00a0{unit}"


def span(low: Any, high: Any, unit: str = "", decimals: int = 1) -> str:
    """A range ``low–high unit`` (one unit at the end), or a single value if both are equal."""
    lo, hi = num(low, decimals), num(high, decimals)
    text = lo if lo == hi else f"{lo}–{hi}"
    return f"{text}\u00a0{unit}" if unit else text


@dataclass(frozen=True)
class Change:
    """A signed change in words: ``verb`` ("raises" / "lowers" / "changes") and the unsigned
    ``amount`` ("3.4 %", "3.4–38.5 %", or, when the signs differ, "−3.4 to +38.5 %")."""

    verb: str
    amount: str

    def __str__(self) -> str:
        return f"{self.verb} by {self.amount}"


def change_by(
    low: Any,
    high: Any = None,
    *,
    decimals: int = 1,
    unit: str = "%",
    verbs: tuple[str, str, str] = ("raises", "lowers", "changes"),
) -> Change:
    """Sign-aware wording of a change (or of a range of changes ``low``..``high``): a negative
    change is "lowers by 3.4 %", never "raises by −3.4 %"; a range across zero "changes by
    −3.4 to +38.5 %". ``verbs``: the words for up, down and mixed. A missing value gives the
    mixed verb and the missing-value dash."""
    lo = _as_float(low)
    hi = lo if high is None else _as_float(high)
    up, down, mixed = verbs
    suffix = f"\u00a0{unit}" if unit else ""
    if lo is None or hi is None:
        return Change(mixed, MISSING)
    lo, hi = min(lo, hi), max(lo, hi)
    if lo >= 0.0 or hi <= 0.0:
        verb = up if hi > 0.0 else down if lo < 0.0 else mixed
        a, b = sorted((abs(lo), abs(hi)))
        ta, tb = num(a, decimals), num(b, decimals)
        return Change(verb, (ta if ta == tb else f"{ta}–{tb}") + suffix)
    return Change(mixed, f"{num(lo, decimals)} to {num(hi, decimals, signed=True)}{suffix}")


def join_words(items: Iterable[str], conjunction: str = "and") -> str:
    """``["a", "b", "c"] -> "a, b and c"``."""
    words = [str(w) for w in items]
    if not words:
        return ""
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + f" {conjunction} " + words[-1]


def plural(count: int, singular: str, plural_form: str | None = None) -> str:
    """``plural(1, "flight") == "1 flight"``, ``plural(3, "flight") == "3 flights"``."""
    word = singular if count == 1 else (plural_form or singular + "s")
    return f"{integer(count)} {word}"


Formatter = Callable[[Any], str]


def fixed(decimals: int) -> Formatter:
    """A column formatter with a fixed number of decimals."""
    return lambda v: num(v, decimals)


def mean_sd(decimals: int = 1) -> Formatter:
    """A formatter for ``(mean, sd)`` pairs: ``"25.3 ± 2.3"``; ``"25.3"`` when the SD is missing
    (a single observation); the missing-value dash when the mean is missing."""

    def fmt(value: Any) -> str:
        try:
            mean, sd = value
        except (TypeError, ValueError) as exc:
            raise FormatError(f"expected a (mean, sd) pair, got {value!r}") from exc
        m = num(mean, decimals)
        if m == MISSING:
            return MISSING
        s = num(sd, decimals)
        return m if s == MISSING else f"{m} ± {s}"

    return fmt


@dataclass(frozen=True)
class Column:
    """One table column: ``key`` in the row mapping, a header, an optional unit (shown under the
    header), a formatter, and whether it is numeric (right-aligned, tabular figures)."""

    key: str
    header: str
    unit: str = ""
    fmt: Formatter = str
    numeric: bool = True
    css_class: str = ""
    group: str = ""

    @property
    def cell_class(self) -> str:
        """CSS classes of this column's cells."""
        return " ".join(filter(None, ("num" if self.numeric else "txt", self.css_class)))


@dataclass
class Table:
    """A captioned table whose cells are formatted from raw values by its columns' formatters.

    ``label`` is the cross-reference key (``ref('tab:...')`` in templates); ``number`` is assigned
    by the renderer in document order; ``notes`` is printed under the table (source, definitions).
    """

    label: str
    caption: str
    columns: Sequence[Column]
    rows: Sequence[Mapping[str, Any]]
    notes: str = ""
    number: int | str = 0
    #: extra CSS classes of the table's wrapper: ``small`` (smaller type, for wide tables)
    css_class: str = ""
    #: lines printed under the notes, each on its own line in monospace (full hashes etc.)
    mono_notes: Sequence[str] = ()
    #: the result file(s) the rows come from (printed under the table)
    source: str = ""
    kind: str = field(default="table", init=False)

    #: Tables with at most this many columns are set at their natural width, not the text width.
    COMPACT_MAX_COLUMNS = 3

    @property
    def compact(self) -> bool:
        """Whether the table is narrow enough to be set at its natural width."""
        return len(self.columns) <= self.COMPACT_MAX_COLUMNS

    def __post_init__(self) -> None:
        if not self.columns:
            raise FormatError(f"table {self.label!r} has no columns")
        for i, row in enumerate(self.rows):
            missing = [c.key for c in self.columns if c.key not in row]
            if missing:
                raise FormatError(f"table {self.label!r}, row {i}: missing column(s) {missing}")

    @property
    def header_cells(self) -> list[Column]:
        """The columns (for the template's header row)."""
        return list(self.columns)

    @property
    def header_groups(self) -> list[tuple[str, int]] | None:
        """``(label, span)`` runs of the spanning header row, or None if no column has a group."""
        if not any(c.group for c in self.columns):
            return None
        runs: list[tuple[str, int]] = []
        for c in self.columns:
            if runs and c.group and runs[-1][0] == c.group:
                runs[-1] = (c.group, runs[-1][1] + 1)
            else:
                runs.append((c.group, 1))
        return runs

    @property
    def body(self) -> list[list[tuple[str, str]]]:
        """Formatted cells, row by row, as ``(text, css classes)`` pairs."""
        out = []
        for row in self.rows:
            cells = []
            for c in self.columns:
                value = row[c.key]
                try:
                    text = c.fmt(value)
                except FormatError as exc:
                    raise FormatError(f"table {self.label!r}, column {c.key!r}: {exc}") from exc
                cells.append((text, c.cell_class))
            out.append(cells)
        return out


FILTERS: dict[str, Callable[..., str]] = {
    "num": num,
    "integer": integer,
    "sig": sig,
    "pct": pct,
    "qty": qty,
    "join_words": join_words,
    "change_by": change_by,
}
"""Jinja2 filters registered by the renderer (``{{ x | num(2) }}`` etc.)."""
