"""Helpers of the section builders: result paths, the paper's published values, cell formats.

Nothing here computes a statistic or builds a sentence: these pick rows, read files and format
single cells.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from sim.reporting.formatting import MISSING, num
from sim.reporting.inputs import ReportInputError, check_file

#: The paper's published values, transcribed (a declared input of the sections that show them).
PAPER_VALUES = "workflow/resources/paper_values.yaml"
PAPER_QUOTES = "report/paper_quotes.yaml"
#: The paper's three platforms, in the order of its tables.
PAPER_PLATFORMS = ("iris", "typhoon_h480", "octocopter")
SETS = ("realistic", "paper")


def results_path(config: Mapping[str, Any], rel: str) -> str:
    """``<paths.results>/<rel>``."""
    return f"{config['paths']['results']}/{rel}"


def read_yaml_input(path: Path, required_keys: tuple[str, ...] = ()) -> dict[str, Any]:
    """A declared YAML input (mapping), checked for ``required_keys``."""
    from sim.yamlio import YamlFileError, read_yaml

    p = check_file(path, "YAML input")
    try:
        data = read_yaml(p, "report input")
    except YamlFileError as exc:
        raise ReportInputError(str(exc)) from exc
    if not isinstance(data, dict):
        raise ReportInputError(f"{p}: expected a mapping at the top level")
    missing = [k for k in required_keys if k not in data]
    if missing:
        raise ReportInputError(f"{p} lacks required key(s): {', '.join(missing)}")
    return data


def as_bool(series: pd.Series) -> pd.Series:
    """A CSV boolean column (``True``/``False`` strings or bools) as bools."""
    return series.astype(str).str.strip().str.lower().isin(("true", "1", "1.0"))


def is_true(x: Any) -> bool:
    """One CSV boolean cell."""
    return str(x).strip().lower() in ("true", "1", "1.0")


def fnum(x: Any) -> float:
    """A cell as float (NaN when empty or not a number)."""
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def p_cell(p: Any) -> str:
    """A p-value cell: two significant digits, ``< 0.001`` below."""
    v = fnum(p)
    if not math.isfinite(v):
        return MISSING
    if v < 0.001:
        return "< 0.001"
    digits = max(0, 1 - math.floor(math.log10(v)))
    return num(v, digits)


def range_cell(lo: Any, hi: Any, decimals: int = 1) -> str:
    """``"14.2–15.7"``, one value when both ends format alike, ``"< x"`` / ``"> x"`` open."""
    a, b = num(lo, decimals), num(hi, decimals)
    if a == MISSING and b == MISSING:
        return MISSING
    if a == MISSING:
        return f"< {b}"
    if b == MISSING:
        return f"> {a}"
    if a == b:
        return a
    return f"{a} to {b}" if a.startswith("−") else f"{a}–{b}"


def marked(text: str, *marks: str) -> str:
    """A cell with its footnote marks appended (one mark per cause)."""
    return text + "".join(m for m in marks if m)
