"""Declared schemas of the tables that cross a rule boundary, checked where written AND read.

One line each way::

    from sim.tables import read_table, write_table
    summary = read_table("data/processed/flight_summary.csv", "flight_summary")
    write_table(df, "results/exp2/table4.csv", "exp2_table4")

A :class:`TableSchema` declares a table's columns (:class:`Column`: dtype ``int``, ``float``,
``str`` or ``bool``; nullability; an inclusive range; allowed values; uniqueness), whether
undeclared columns are allowed, a key column that names rows in messages and optional
cross-column :class:`RowCheck` s. :func:`validate` checks a frame vectorised (a 260,000-row
parquet in well under a second) and raises ONE :class:`TableError` that names the file, the
table, every failing column and its first rows (CSV line numbers, the header being line 1,
and the key's value), for example::

    data/processed/flight_summary.csv (table flight_summary): 2 problems
      column 'energy_wh': 5 empty values (NaN) at lines 5, 19, 44, 90, 121 (flight 4, 22, ...)
      2 blank rows (every cell empty) at lines 211, 212

:func:`write_table` validates before it writes (atomically, :mod:`sim.io`), so a bad table is
never written and the previous file is left as it was; :func:`read_table` validates after it
reads and returns the frame with the declared dtypes (nullable text columns as ``""``).

Schemas live in the modules of this package (``data`` for the data layer, ``exp23`` for
Experiments 2-3); every module that defines ``SCHEMAS`` (a sequence of :class:`TableSchema`)
is registered by name automatically, so a new table needs only a new entry (or module).
A plain-pandas implementation rather than pandera: it needs no new dependency, and the
messages are written for this project's operators (file, column, CSV line, flight id).
"""

from __future__ import annotations

import functools
import importlib
import os
import pkgutil
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd

from sim.io import FULL_PRECISION, atomic_path, write_csv_atomic

__all__ = [
    "Column",
    "RowCheck",
    "TableError",
    "TableSchema",
    "read_table",
    "schema",
    "schema_names",
    "validate",
    "write_table",
]

Dtype = Literal["int", "float", "str", "bool"]
#: Rows listed per problem in a message (the count is always given in full).
MAX_LISTED_ROWS = 8
_TRUE, _FALSE = frozenset({"true", "1"}), frozenset({"false", "0"})


class TableError(ValueError):
    """A table does not match its declared schema, or cannot be read (names file and column)."""


@dataclass(frozen=True)
class Column:
    """One declared column. ``min``/``max`` are inclusive; ``values`` lists the allowed values
    of a text column; ``nullable`` allows empty cells (NaN; ``""`` for text)."""

    name: str
    dtype: Dtype
    nullable: bool = False
    min: float | None = None
    max: float | None = None
    values: tuple[str, ...] | None = None
    unique: bool = False
    description: str = ""


@dataclass(frozen=True)
class RowCheck:
    """A cross-column rule: ``bad(frame)`` returns a boolean Series, True on violating rows."""

    description: str
    bad: Callable[[pd.DataFrame], pd.Series]


@dataclass(frozen=True)
class TableSchema:
    """A table's declared shape (see the module docstring)."""

    name: str
    description: str
    columns: tuple[Column, ...]
    key: str | None = None
    extra_columns: bool = False
    min_rows: int = 1
    float_format: str | None = FULL_PRECISION
    checks: tuple[RowCheck, ...] = field(default_factory=tuple)

    def column(self, name: str) -> Column:
        """The declared column ``name`` (KeyError if undeclared)."""
        for c in self.columns:
            if c.name == name:
                return c
        raise KeyError(f"table {self.name} declares no column {name!r}")

    @property
    def names(self) -> list[str]:
        """Declared column names in declaration order."""
        return [c.name for c in self.columns]


# ----- registry ------------------------------------------------------------------------------


@functools.cache
def _registry() -> dict[str, TableSchema]:
    out: dict[str, TableSchema] = {}
    for mod in sorted(m.name for m in pkgutil.iter_modules(__path__)):
        for s in getattr(importlib.import_module(f"{__name__}.{mod}"), "SCHEMAS", ()):
            if s.name in out:
                raise RuntimeError(f"table schema {s.name!r} is declared twice")
            out[s.name] = s
    return out


def schema(name: str | TableSchema) -> TableSchema:
    """The registered schema ``name`` (a :class:`TableSchema` is returned as is)."""
    if isinstance(name, TableSchema):
        return name
    try:
        return _registry()[name]
    except KeyError:
        raise KeyError(f"no table schema {name!r}; known: {', '.join(schema_names())}") from None


def schema_names() -> list[str]:
    """Names of every registered table schema."""
    return sorted(_registry())


# ----- validation ----------------------------------------------------------------------------


def _where(frame: pd.DataFrame, mask: np.ndarray, key: str | None, csv: bool) -> str:
    idx = np.flatnonzero(mask)
    shown = idx[:MAX_LISTED_ROWS]
    unit = "line" if csv else "row"
    nums = [str(i + 2) if csv else str(i + 1) for i in shown]
    text = f"{unit}{'s' if len(idx) > 1 else ''} {', '.join(nums)}"
    if len(idx) > len(shown):
        text += f", ... ({len(idx) - len(shown)} more)"
    if key is not None and key in frame.columns:
        vals = frame[key].to_numpy()[shown]
        if all(pd.isna(v) for v in vals):
            text += " (a blank row?)" if len(shown) == 1 else " (blank rows?)"
        else:
            text += f" ({key} {', '.join('?' if pd.isna(v) else _fmt(v) for v in vals)})"
    return text


def _fmt(v: object) -> str:
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return str(v)


def _coerce(s: pd.Series, col: Column) -> tuple[pd.Series, np.ndarray]:
    """The column in its declared dtype (nulls kept as NaN / None) and a mask of cells that
    are present but not of that dtype."""
    present = s.notna().to_numpy()
    if col.dtype in ("int", "float"):
        if pd.api.types.is_bool_dtype(s):
            return s, present
        num = pd.to_numeric(s, errors="coerce")
        wrong = present & num.isna().to_numpy()
        if col.dtype == "int":
            vals = num.to_numpy(dtype=float)
            frac = np.zeros(len(s), dtype=bool)
            ok = np.isfinite(vals)
            frac[ok] = vals[ok] != np.round(vals[ok])
            wrong |= frac
        return num, wrong
    if col.dtype == "bool":
        if pd.api.types.is_bool_dtype(s):
            return s, np.zeros(len(s), dtype=bool)
        low = s.astype("string").str.strip().str.lower()
        t = low.isin(_TRUE).to_numpy(dtype=bool)
        f = low.isin(_FALSE).to_numpy(dtype=bool)
        out = pd.Series(np.where(t, True, np.where(f, False, None)), index=s.index, dtype=object)
        return out, present & ~(t | f)
    # text: anything present is acceptable as text
    return s.astype("string"), np.zeros(len(s), dtype=bool)


def _problems(frame: pd.DataFrame, sch: TableSchema, csv: bool) -> tuple[list[str], pd.DataFrame]:
    probs: list[str] = []
    missing = [c for c in sch.names if c not in frame.columns]
    if missing:
        probs.append(
            f"missing column{'s' if len(missing) > 1 else ''} "
            + ", ".join(repr(c) for c in missing)
            + f" (the table has {len(frame.columns)} columns: "
            + ", ".join(map(str, frame.columns[:12]))
            + (", ..." if len(frame.columns) > 12 else "")
            + ")"
        )
    dup = sorted({str(c) for c in frame.columns[frame.columns.duplicated()]})
    if dup:
        probs.append(f"duplicate column name(s) {', '.join(map(repr, dup))}")
    if not sch.extra_columns:
        extra = [str(c) for c in frame.columns if c not in sch.names]
        if extra:
            probs.append(f"undeclared column(s) {', '.join(map(repr, extra))}")
    if len(frame) < sch.min_rows:
        probs.append(f"{len(frame)} rows, at least {sch.min_rows} expected")
    out = frame.copy()
    key = sch.key
    # a row with every cell empty is one problem, not one per column
    cells = frame.astype(object)
    blank = (
        (cells.isna() | cells.map(lambda v: isinstance(v, str) and not v.strip()))
        .all(axis=1)
        .to_numpy(dtype=bool)
        if len(frame.columns)
        else np.zeros(len(frame), dtype=bool)
    )
    if blank.any():
        n = int(blank.sum())
        probs.append(f"{n} blank row{'s' if n > 1 else ''} (every cell empty) at "
                     f"{_where(frame, blank, None, csv)}")  # fmt: skip
    for col in sch.columns:
        if col.name not in frame.columns or col.name in dup:
            continue
        s = frame[col.name]
        name = f"column {col.name!r}"
        typed, wrong = _coerce(s, col)
        wrong &= ~blank
        if wrong.any():
            bad = s[wrong].astype(str).unique()[:3]
            probs.append(
                f"{name}: {int(wrong.sum())} value(s) not of type {col.dtype} "
                f"(e.g. {', '.join(map(repr, bad))}) at {_where(frame, wrong, key, csv)}"
            )
        null = typed.isna().to_numpy(dtype=bool) & ~wrong
        if col.dtype == "str":
            null |= (typed.fillna("") == "").to_numpy(dtype=bool) & ~col.nullable & s.notna()
        null &= ~blank
        if null.any() and not col.nullable:
            probs.append(
                f"{name}: {int(null.sum())} empty value(s) (NaN) at {_where(frame, null, key, csv)}"
            )
        ok = ~null & ~wrong & ~blank
        if col.dtype in ("int", "float") and (col.min is not None or col.max is not None):
            v = typed.to_numpy(dtype=float)
            lo = -np.inf if col.min is None else col.min
            hi = np.inf if col.max is None else col.max
            with np.errstate(invalid="ignore"):
                out_of = ok & ~((v >= lo) & (v <= hi))
            if out_of.any():
                shown = ", ".join(_fmt(x) for x in v[out_of][:3])
                probs.append(
                    f"{name}: {int(out_of.sum())} value(s) outside [{_fmt(lo)}, {_fmt(hi)}] "
                    f"(e.g. {shown}) at {_where(frame, out_of, key, csv)}"
                )
        if col.dtype in ("int", "float"):
            v = typed.to_numpy(dtype=float)
            inf = ok & np.isinf(v)
            if inf.any() and (col.min is None and col.max is None):
                probs.append(f"{name}: {int(inf.sum())} infinite value(s) at "
                             f"{_where(frame, inf, key, csv)}")  # fmt: skip
        if col.values is not None:
            txt = typed.astype("string")
            notin = ok & ~txt.isin(col.values).to_numpy(dtype=bool)
            if col.nullable:
                notin &= (txt.fillna("") != "").to_numpy(dtype=bool)
            if notin.any():
                bad = txt[notin].unique()[:3]
                probs.append(
                    f"{name}: {int(notin.sum())} value(s) not among {list(col.values)} "
                    f"(e.g. {', '.join(map(repr, bad))}) at {_where(frame, notin, key, csv)}"
                )
        if col.unique:
            d = (typed.duplicated(keep=False) & typed.notna()).to_numpy(dtype=bool) & ~blank
            if d.any():
                probs.append(f"{name}: duplicated values at {_where(frame, d, key, csv)}")
        out[col.name] = _finish(typed, col, ok)
    if not probs:
        for chk in sch.checks:
            bad = np.asarray(chk.bad(out), dtype=bool)
            if bad.any():
                probs.append(f"{chk.description}: violated at {_where(frame, bad, key, csv)}")
    return probs, out


def _finish(typed: pd.Series, col: Column, ok: np.ndarray) -> pd.Series:
    """The validated column in its final dtype."""
    if col.dtype == "int":
        return typed.astype("int64") if ok.all() else typed.astype("float64")
    if col.dtype == "float":
        return typed.astype("float64")
    if col.dtype == "bool":
        return typed.astype(bool) if ok.all() else typed
    return typed.fillna("").astype(str) if col.nullable else typed.astype(str)


def validate(
    frame: pd.DataFrame,
    table: str | TableSchema,
    where: str | os.PathLike[str] = "<frame>",
    *,
    csv_lines: bool = True,
) -> pd.DataFrame:
    """Check ``frame`` against schema ``table``; return it with the declared dtypes.

    ``where`` (usually the file) heads the message; ``csv_lines`` numbers rows as CSV lines.

    Raises:
        TableError: naming ``where``, the table, and every failing column with its rows.
    """
    sch = schema(table)
    probs, out = _problems(frame, sch, csv_lines)
    if probs:
        head = f"{where} (table {sch.name}): "
        if len(probs) == 1:
            raise TableError(head + probs[0])
        raise TableError(head + f"{len(probs)} problems\n  " + "\n  ".join(probs))
    return out


# ----- files ---------------------------------------------------------------------------------


def read_table(
    path: str | os.PathLike[str],
    table: str | TableSchema,
    *,
    columns: Sequence[str] | None = None,
    filters: list[tuple[str, str, object]] | None = None,
) -> pd.DataFrame:
    """Read a CSV or parquet table and validate it against schema ``table``.

    For parquet, ``columns`` reads only those (each must be declared; only they are checked)
    and ``filters`` is passed to :func:`pandas.read_parquet`.

    Raises:
        TableError: unreadable file or a schema violation (names file, column and rows).
    """
    p = Path(path)
    sch = schema(table)
    if not p.is_file():
        raise TableError(f"{p} (table {sch.name}): file does not exist")
    if p.stat().st_size == 0:
        raise TableError(f"{p} (table {sch.name}): file is empty")
    if p.suffix == ".parquet":
        return _read_parquet(p, sch, columns, filters)
    text_cols = {c.name: "string" for c in sch.columns if c.dtype == "str"}
    try:
        frame = pd.read_csv(p, keep_default_na=True, dtype=text_cols, skip_blank_lines=False)
    except UnicodeDecodeError as exc:
        raise TableError(f"{p} (table {sch.name}): not a text CSV file ({exc})") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, ValueError) as exc:
        msg = " ".join(str(exc).split())
        raise TableError(f"{p} (table {sch.name}): cannot parse as CSV: {msg}") from None
    return validate(frame, sch, p, csv_lines=True)


def _read_parquet(
    p: Path,
    sch: TableSchema,
    columns: Sequence[str] | None,
    filters: list[tuple[str, str, object]] | None,
) -> pd.DataFrame:
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        names = pq.read_schema(p).names
    except (pa.ArrowException, OSError) as exc:
        raise TableError(f"{p} (table {sch.name}): not a readable parquet file ({exc})") from None
    want = list(columns) if columns is not None else None
    sub = sch
    if want is not None:
        undeclared = [c for c in want if c not in sch.names]
        if undeclared:
            raise TableError(f"{p} (table {sch.name}): column(s) {undeclared} are not declared")
        sub = TableSchema(
            sch.name, sch.description, tuple(sch.column(c) for c in want), sch.key, True,
            sch.min_rows, sch.float_format,
        )  # fmt: skip
        missing = [c for c in want if c not in names]
        if missing:
            raise TableError(
                f"{p} (table {sch.name}): missing column{'s' if len(missing) > 1 else ''} "
                + ", ".join(repr(c) for c in missing)
            )
    try:
        frame = pd.read_parquet(p, columns=want, filters=filters)
    except (pa.ArrowException, OSError, ValueError) as exc:
        raise TableError(f"{p} (table {sch.name}): cannot read parquet ({exc})") from None
    if filters is not None:
        sub = TableSchema(sub.name, sub.description, sub.columns, sub.key, sub.extra_columns, 0,
                          sub.float_format, sub.checks)  # fmt: skip
    out = validate(frame, sub, p, csv_lines=False)
    if "phase" in frame.columns and isinstance(frame["phase"].dtype, pd.CategoricalDtype):
        out["phase"] = frame["phase"]  # keep the categorical dtype the writer gave it
    return out


def write_table(
    frame: pd.DataFrame,
    path: str | os.PathLike[str],
    table: str | TableSchema,
) -> None:
    """Validate ``frame`` against schema ``table`` and write it atomically (CSV with the
    table's float format, or zstd parquet for a ``.parquet`` path).

    Raises:
        TableError: the frame violates the schema; nothing is written, an existing file is
            left as it was.
    """
    p = Path(path)
    sch = schema(table)
    validate(frame, sch, f"refusing to write {p}", csv_lines=p.suffix != ".parquet")
    if p.suffix == ".parquet":
        with atomic_path(p) as tmp:
            frame.to_parquet(tmp, index=False, compression="zstd", engine="pyarrow")
    else:
        write_csv_atomic(frame, p, sch.float_format)
