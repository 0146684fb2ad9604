"""Helpers shared by the experiment sections of the report (not a section: the leading underscore
keeps it out of discovery).

Paths of the experiment outputs, readable names of platforms and scenarios, the published values
of Choi (2026) from ``workflow/resources/paper_values.yaml`` and small statistics used in
generated sentences.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from sim.reporting.formatting import MINUS, MISSING, num, sig
from sim.reporting.inputs import ReportInputError, check_file

#: The paper's published values, transcribed (a declared input of every section that uses them).
PAPER_VALUES = "workflow/resources/paper_values.yaml"

PLATFORM_NAMES = {
    "iris": "Iris",
    "typhoon_h480": "Typhoon H480",
    "octocopter": "Octocopter",
    "m100": "Matrice 100",
}
MODEL_NAMES = {"sim": "simulator", "paper": "Eqs. (3)–(9)"}
#: Readable names of Experiment 1's peer models (peer_models.csv ``model``), cited in the text.
PEER_NAMES = {
    "liu2017": "Liu et al. 2017",
    "stolaroff2018": "Stolaroff et al. 2018",
    "dorling2017": "Dorling et al. 2017",
    "dandrea2014": "D'Andrea 2014",
    "kirschstein2020": "Kirschstein 2020",
}
#: Parameter sets of Experiments 2-3 (``parameter_set`` column): the paper's parameters, and the
#: M100-learned efficiencies transferred to each platform (rule transfer_platforms).
PARAMETER_SETS: tuple[str, ...] = ("paper", "realistic")
SET_NAMES = {"paper": "paper set", "realistic": "realistic set"}
SET_WORDS = {
    "paper": "the paper's parameters",
    "realistic": "the M100-learned efficiencies transferred to the platform",
}
_WIND_WORDS = {"head": "headwind", "tail": "tailwind", "cross": "crosswind"}
_CLIMATE_WORDS = {"cold_dry": "cold-dry", "hot_humid": "hot-humid"}


def parameter_sets(df: pd.DataFrame, source: str | Path) -> list[str]:
    """The parameter sets present in ``df`` (``parameter_set`` column), in report order; raises
    naming ``source`` on a set the report does not know."""
    present = list(dict.fromkeys(df["parameter_set"].astype(str)))
    unknown = [s for s in present if s not in PARAMETER_SETS]
    if unknown:
        raise ReportInputError(f"{source}: unknown parameter set(s) {unknown}")
    return [s for s in PARAMETER_SETS if s in present]


def results_path(config: Mapping[str, Any], rel: str) -> str:
    """``<paths.results>/<rel>``."""
    return f"{config['paths']['results']}/{rel}"


def platform_name(key: str) -> str:
    """Readable platform name (``typhoon_h480 -> "Typhoon H480"``); unknown keys unchanged."""
    return PLATFORM_NAMES.get(str(key), str(key))


def scenario_name(key: str) -> str:
    """Readable scenario name: ``head_5 -> "headwind 5 m/s"``,
    ``cold_dry_head_5 -> "cold-dry, headwind 5 m/s"``, ``baseline -> "baseline (calm)"``."""
    key = str(key)
    if key == "baseline":
        return "baseline (calm)"
    m = re.fullmatch(r"(?:(cold_dry|hot_humid)_)?(head|tail|cross)_(\d+(?:\.\d+)?)", key)
    if not m:
        return key.replace("_", " ")
    climate, wind, speed = m.groups()
    text = f"{_WIND_WORDS[wind]} {speed} m/s"
    return f"{_CLIMATE_WORDS[climate]}, {text}" if climate else text


def scenario_short(key: str) -> str:
    """Scenario name for table cells (wind speed in m/s): ``head_5 -> "head 5"``,
    ``cold_dry_head_5 -> "cold-dry, head 5"``, ``baseline -> "baseline"``."""
    key = str(key)
    m = re.fullmatch(r"(?:(cold_dry|hot_humid)_)?(head|tail|cross)_(\d+(?:\.\d+)?)", key)
    if not m:
        return key.replace("_", " ")
    climate, wind, speed = m.groups()
    text = f"{wind} {speed}"
    return f"{_CLIMATE_WORDS[climate]}, {text}" if climate else text


def magnitude_decimals(value: float, decimals: int = 1, large: float = 100.0) -> int:
    """``decimals`` for values below ``large`` in magnitude, 0 above (keeps wide tables narrow)."""
    try:
        return 0 if abs(float(value)) >= large else decimals
    except (TypeError, ValueError):
        return decimals


def value_span(lo: float, hi: float, decimals: int = 1, *, signed: bool = False) -> str:
    """``"+10.0 to +20.0"``, or one value when both ends format alike."""
    a, b = num(lo, decimals, signed=signed), num(hi, decimals, signed=signed)
    return a if a == b else f"{a} to {b}"


#: p-values below this are printed as "< 0.001" (more digits carry no information).
P_FLOOR = 0.001


def p_value(p: Any) -> str:
    """A p-value: two significant digits, ``"< 0.001"`` below :data:`P_FLOOR`."""
    try:
        x = float(p)
    except (TypeError, ValueError):
        return MISSING
    if math.isnan(x):
        return MISSING
    return f"< {P_FLOOR:g}" if x < P_FLOOR else sig(x, 2)


def read_paper_values(path: Path, required_keys: tuple[str, ...] = ()) -> dict[str, Any]:
    """Read the paper's published values (YAML); raise naming the file and a missing key."""
    p = check_file(path, "paper values (YAML)")
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise ReportInputError(f"cannot parse YAML {p}: {exc}") from exc
    if not isinstance(data, dict):
        raise ReportInputError(f"{p}: expected a mapping at the top level")
    missing = [k for k in required_keys if k not in data]
    if missing:
        raise ReportInputError(f"{p} lacks required key(s): {', '.join(missing)}")
    return data


def as_bool(series: pd.Series) -> pd.Series:
    """A CSV boolean column (``True``/``False`` strings or bools) as bools."""
    return series.astype(str).str.strip().str.lower().isin(("true", "1", "1.0"))


def paper_range(lo: Any, hi: Any, decimals: int = 0) -> str:
    """The paper's value or range: ``"30–36"``, ``"44"``, ``"< 230"``, ``"–"``."""
    lo_t, hi_t = num(lo, decimals), num(hi, decimals)
    if lo_t == MISSING and hi_t == MISSING:
        return MISSING
    if lo_t == MISSING:
        return f"< {hi_t}"
    if hi_t == MISSING:
        return f"> {lo_t}"
    if lo_t == hi_t:
        return lo_t
    # an en dash between negative numbers ("−7–−5") reads badly: "−7 to −5"
    return f"{lo_t} to {hi_t}" if lo_t.startswith(MINUS) else f"{lo_t}–{hi_t}"


def outside_range(value: float, lo: Any, hi: Any) -> float:
    """Signed distance of ``value`` from the interval [lo, hi] (0 inside; NaN if no interval).
    A missing bound is open."""
    lo_f = float(lo) if lo is not None and not _isnan(lo) else -math.inf
    hi_f = float(hi) if hi is not None and not _isnan(hi) else math.inf
    if math.isinf(lo_f) and math.isinf(hi_f):
        return float("nan")
    if value < lo_f:
        return value - lo_f
    if value > hi_f:
        return value - hi_f
    return 0.0


def _isnan(x: Any) -> bool:
    try:
        return math.isnan(float(x))
    except (TypeError, ValueError):
        return True


def interval(value: Any, lo: Any, hi: Any, decimals: int = 1) -> str:
    """``"14.1 (13.0–15.5)"``; just the value when the interval is missing."""
    v = num(value, decimals)
    lo_t, hi_t = num(lo, decimals), num(hi, decimals)
    if MISSING in (lo_t, hi_t) or v == MISSING:
        return v
    return f"{v} ({lo_t}–{hi_t})"


def linear_trend(x: pd.Series, y: pd.Series) -> dict[str, float]:
    """Least-squares slope, intercept, Pearson r and its two-sided p of ``y`` on ``x`` (finite
    pairs only); raises when fewer than three pairs remain."""
    from scipy import stats

    xy = pd.DataFrame(
        {"x": pd.to_numeric(x, errors="coerce"), "y": pd.to_numeric(y, errors="coerce")}
    )
    xy = xy[np.isfinite(xy["x"]) & np.isfinite(xy["y"])]
    if len(xy) < 3 or xy["x"].nunique() < 2:
        raise ReportInputError(f"linear trend needs 3+ distinct points, got {len(xy)}")
    res = stats.linregress(xy["x"], xy["y"])
    return {
        "slope": float(res.slope),
        "intercept": float(res.intercept),
        "r": float(res.rvalue),
        "p": float(res.pvalue),
        "n": len(xy),
        "x_min": float(xy["x"].min()),
        "x_max": float(xy["x"].max()),
    }
