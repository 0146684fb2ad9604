"""The paper's claims against our results, each verdict with the evidence it rests on.

Rule ``verdicts`` writes ``results/discussion/claims.csv``: one row per claim and kind of
statement, never mixing them (issue 20):

- ``arithmetic``: the paper's own Eqs. (3)-(9), evaluated exactly as written (for the
  validation: against the real flights, at the paper's 2.4 kg and at the flown 3.71 kg);
- ``inside``: our model inside the validated envelope (tested on the real M100 flights);
- ``extrapolated``: our model beyond it (other vehicles, faster): model-dependent, and
  ``depends_on`` names what it depends on;
- ``method``: a statement about the paper's inference, not a number.

A verdict is decided from numbers only where every number behind it is a number to quote: an
optimum bracketed by flown speeds, a penalty whose calm-air optimum is bracketed and whose
runs completed (``exp3 change_status == ok``); otherwise the row says ``not comparable`` and
why. Verdicts: ``holds``, ``does not hold``, ``partly`` (some cases inside the paper's range),
``not comparable``, ``not a valid inference``. The claims table's cells are formatted by the
report from these columns.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from sim.analysis.stats import DEFAULT_ALPHA
from sim.experiments.exp23.evidence import headline_speed
from sim.experiments.exp23.quoted import PAPER_PLATFORMS
from sim.quoting import QuoteSet

__all__ = ["CLAIM_COLUMNS", "claims_table", "verdict_quotes"]

CLAIM_COLUMNS = [
    "claim", "order", "kind", "subject", "parameter_set", "mass_kg", "paper_lo", "paper_hi",
    "ours_lo", "ours_hi", "unit", "n", "n_consistent", "verdict", "depends_on", "note",
]  # fmt: skip
#: An optimal speed is within the paper's range when within half the grid step of it.
V_MATCH_MS = 0.5
_SETS = ("realistic", "paper")


def _row(**kw: Any) -> dict[str, Any]:
    base = dict.fromkeys(CLAIM_COLUMNS, "")
    base.update(mass_kg=math.nan, paper_lo=math.nan, paper_hi=math.nan, ours_lo=math.nan,
                ours_hi=math.nan, n=0, n_consistent=0)  # fmt: skip
    base.update(kw)
    return base


def _range_verdict(values: np.ndarray, lo: float, hi: float, n_total: int) -> tuple[str, int]:
    inside = int(((values >= lo) & (values <= hi)).sum())
    if len(values) < n_total:
        return "not comparable", inside
    if inside == len(values) and inside > 0:
        return "holds", inside
    return ("partly" if inside else "does not hold"), inside


def _q(quoted: Mapping[str, float], key: str) -> float:
    v = quoted.get(key, math.nan)
    return float(v) if v is not None else math.nan


def _validation_rows(quoted: Mapping[str, float], quotes: Mapping[str, Any]) -> list[dict]:
    cap = float(quotes["validation"]["values"]["mape_pct"])
    rows = []
    for mode in ("plan", "replay"):
        v = _q(quoted, f"exp1.mape.{mode}.all")
        rows.append(_row(
            claim="validation", order=1, kind="inside",
            subject=f"a calibrated model (ours), {mode}, route flights", paper_hi=cap,
            ours_lo=v, ours_hi=v, unit="%", n=1, n_consistent=int(v < cap),
            verdict=("holds (another model)" if v < cap else "does not hold (another model)"),
            depends_on="calibration on the training folds",
            note="says what a model can reach on these flights, not what the paper's reached",
        ))  # fmt: skip
    ours0 = _q(quoted, "exp1.paperset.plan.paper.0")
    paper0 = _q(quoted, "exp1.paper.table2.0")
    if math.isfinite(ours0) and math.isfinite(paper0):
        rows.append(_row(
            claim="validation", order=1, kind="inside",
            subject="a calibrated model (ours), planning, on the paper's flight set at 0 g",
            paper_lo=paper0, paper_hi=paper0, ours_lo=ours0, ours_hi=ours0, unit="%", n=1,
            n_consistent=int(ours0 <= paper0), verdict="not reproducible",
            depends_on="the ground tests' near-zero energies",
            note="like for like with the paper's set: its per-payload MAPE is not a flight MAPE",
        ))  # fmt: skip
    for tag in ("paper", "flown"):
        mass = _q(quoted, f"exp1.eq.mass.{tag}")
        if not math.isfinite(mass):
            continue
        whole = _q(quoted, f"exp1.eq.{tag}.whole.all")
        full = _q(quoted, f"exp1.eq.{tag}.full.all")
        cruise = _q(quoted, f"exp1.eq.{tag}.cruise.all")
        for subject, v, why in (
            ("Eqs. (3)-(9) vs whole flights", whole, "as the paper compares them"),
            ("Eqs. (3)-(9) + simulated non-cruise energy", full,
             f"the missing phases added; cruise against cruise {cruise:.1f} %"),
        ):  # fmt: skip
            rows.append(_row(
                claim="validation", order=1, kind="arithmetic", subject=subject, mass_kg=mass,
                paper_hi=cap, ours_lo=v, ours_hi=v, unit="%", n=1, n_consistent=int(v < cap),
                verdict="holds" if v < cap else "does not hold", depends_on="vehicle mass",
                note=why,
            ))  # fmt: skip
    n = _q(quoted, "exp1.tests.n")
    eqv = _q(quoted, "exp1.tests.tost_equivalent")
    rows.append(_row(
        claim="statistics", order=2, kind="method", subject=f"paired t-test p > {DEFAULT_ALPHA:g}",
        n=int(n) if math.isfinite(n) else 0, n_consistent=int(eqv) if math.isfinite(eqv) else 0,
        verdict="not a valid inference",
        depends_on="", note="a test that fails to reject is no evidence of agreement; TOST",
    ))  # fmt: skip
    return rows


def _speed_rows(t4: pd.DataFrame, quotes: Mapping[str, Any]) -> list[dict]:
    lo = float(quotes["optimal_speed"]["values"]["v_lo_ms"])
    hi = float(quotes["optimal_speed"]["values"]["v_hi_ms"])
    t4 = t4.assign(v_head=headline_speed(t4))
    rows = []
    eq = t4[(t4["model"] == "paper") & t4["platform"].isin(PAPER_PLATFORMS)]
    v = eq["v_head"].astype(float).to_numpy()
    verdict, inside = _range_verdict(v, lo - V_MATCH_MS, hi + V_MATCH_MS, len(eq))
    rows.append(_row(
        claim="optimal_speed", order=3, kind="arithmetic", subject="Eqs. (3)-(9) as written",
        parameter_set="paper", paper_lo=lo, paper_hi=hi, ours_lo=float(np.nanmin(v)),
        ours_hi=float(np.nanmax(v)), unit="m/s", n=len(eq), n_consistent=inside,
        verdict=verdict, depends_on="", note="the paper's equations and parameters",
    ))  # fmt: skip
    sim = t4[t4["model"] == "sim"]
    for ps in _SETS:
        s = sim[(sim["parameter_set"] == ps) & sim["platform"].isin(PAPER_PLATFORMS)]
        if s.empty:
            continue
        br = s.get("interior_closed_loop", s["interior"]).astype(str).str.lower() == "true"
        vs = s.loc[br, "v_head"].astype(float).to_numpy()
        verdict, inside = _range_verdict(vs, lo - V_MATCH_MS, hi + V_MATCH_MS, len(s))
        ev = "inside" if (s["evidence"] == "inside").all() else "extrapolated"
        rows.append(_row(
            claim="optimal_speed", order=3, kind=ev, subject="simulator, closed loop",
            parameter_set=ps, paper_lo=lo, paper_hi=hi,
            ours_lo=float(np.nanmin(vs)) if len(vs) else math.nan,
            ours_hi=float(np.nanmax(vs)) if len(vs) else math.nan, unit="m/s", n=len(s),
            n_consistent=inside, verdict=verdict,
            depends_on="transfer; drag split above the flown airspeeds",
            note=f"{int(br.sum())} of {len(s)} optima bracketed by flown speeds",
        ))  # fmt: skip
    own = sim[~sim["platform"].isin(PAPER_PLATFORMS)]
    if len(own):
        vs = own["v_head"].astype(float).to_numpy()
        ev = "inside" if (own["evidence"] == "inside").all() else "extrapolated"
        rows.append(_row(
            claim="optimal_speed", order=3, kind=ev, subject="the M100's own model optimum",
            parameter_set="realistic", paper_lo=lo, paper_hi=hi, ours_lo=float(np.nanmin(vs)),
            ours_hi=float(np.nanmax(vs)), unit="m/s", n=len(own),
            n_consistent=int(((vs >= lo - V_MATCH_MS) & (vs <= hi + V_MATCH_MS)).sum()),
            verdict="not comparable",
            depends_on="airspeed above the validated envelope",
            note="not one of the paper's platforms: the vehicle that flew",
        ))  # fmt: skip
    return rows


def _energy_rows(t4: pd.DataFrame) -> list[dict]:
    rows = []
    sim = t4[(t4["model"] == "sim") & t4["platform"].isin(PAPER_PLATFORMS)]
    for ps in _SETS:
        s = sim[sim["parameter_set"] == ps]
        if s.empty:
            continue
        e = pd.to_numeric(s["e_min_closed_loop_wh"], errors="coerce").fillna(
            pd.to_numeric(s["e_min_wh"], errors="coerce"))  # fmt: skip
        lo, hi = s["paper_e_min_lo_wh"].astype(float), s["paper_e_min_hi_wh"].astype(float)
        ok = (e >= lo) & (e <= hi)
        verdict = "holds" if ok.all() else ("partly" if ok.any() else "does not hold")
        rows.append(_row(
            claim="energy", order=4, kind="extrapolated", subject="simulator, closed loop",
            parameter_set=ps, ours_lo=float(e.min()), ours_hi=float(e.max()), unit="Wh",
            paper_lo=float(lo.min()), paper_hi=float(hi.max()), n=len(s),
            n_consistent=int(ok.sum()), verdict=verdict,
            depends_on="transfer; the platform's pack",
            note="minimum mission energy within the paper's Table 4 range of its platform",
        ))  # fmt: skip
    return rows


def _scenario_rows(
    t3: pd.DataFrame, claim: str, scenario: str, cap: float, platforms: tuple[str, ...]
) -> list[dict]:
    rows = []
    sel = t3[(t3["scenario"] == scenario) & t3["platform"].isin(platforms)]
    eq = sel[sel["model"] == "paper"]
    if len(eq):
        c = eq["change_pct"].astype(float)
        rows.append(_row(
            claim=claim, order=5 if claim == "headwind" else 6, kind="arithmetic",
            subject="Eqs. (3)-(9), airspeed = ground speed - wind (our extension)",
            parameter_set="paper", paper_hi=cap, ours_lo=float(c.min()), ours_hi=float(c.max()),
            unit="%", n=len(eq), n_consistent=int(((c > 0) & (c <= cap)).sum()),
            verdict=_cap_verdict(c, cap), depends_on="fixed ground speed",
            note="the paper does not state how wind enters its equations",
        ))  # fmt: skip
    sim = sel[sel["model"] == "sim"]
    for ps in _SETS:
        s = sim[sim["parameter_set"] == ps]
        if s.empty:
            continue
        ok = s[s["change_status"].astype(str) == "ok"]
        c = ok["change_pct"].astype(float)
        verdict = _cap_verdict(c, cap) if len(ok) == len(s) else "not comparable"
        ev = "inside" if (s["evidence"] == "inside").all() else "extrapolated"
        why = "; ".join(sorted({str(x) for x in s["change_status"] if str(x) != "ok"}))
        rows.append(_row(
            claim=claim, order=5 if claim == "headwind" else 6, kind=ev,
            subject="simulator, closed loop", parameter_set=ps, paper_hi=cap,
            ours_lo=float(c.min()) if len(c) else math.nan,
            ours_hi=float(c.max()) if len(c) else math.nan, unit="%", n=len(s),
            n_consistent=int(((c > 0) & (c <= cap)).sum()), verdict=verdict,
            depends_on="fixed ground speed; transfer; airspeed above the flown",
            note=why,
        ))  # fmt: skip
    return rows


def _cap_verdict(c: pd.Series, cap: float) -> str:
    """'Up to +cap %': holds when every change is an increase of at most ``cap``."""
    if c.empty:
        return "not comparable"
    return "holds" if bool(((c > 0) & (c <= cap + 0.5)).all()) else "does not hold"


def _density_rows(dens: pd.DataFrame) -> list[dict]:
    rows = []
    for r in dens.to_dict("records"):
        if r["scenario"] == "baseline" or not math.isfinite(
            float(r.get("paper_change_pct", "nan"))
        ):
            continue
        ours, paper = float(r["change_pct"]), float(r["paper_change_pct"])
        rows.append(_row(
            claim="density", order=7, kind="arithmetic", subject=str(r["scenario"]),
            paper_lo=paper, paper_hi=paper, ours_lo=ours, ours_hi=ours, unit="%", n=1,
            n_consistent=int(abs(ours - paper) < 0.05),
            verdict="holds" if abs(ours - paper) < 0.05 else "does not hold",
            depends_on="", note="moist-air density against the paper's reference",
        ))  # fmt: skip
    return rows


def claims_table(
    quoted: Mapping[str, float],
    table4: pd.DataFrame,
    table3: pd.DataFrame,
    densities: pd.DataFrame,
    quotes: Mapping[str, Any],
) -> pd.DataFrame:
    """``claims.csv`` (module docstring). ``quoted``: key -> value of the experiments' quoted
    numbers; ``quotes``: ``report/paper_quotes.yaml``."""
    rows = _validation_rows(quoted, quotes)
    rows += _speed_rows(table4, quotes)
    rows += _energy_rows(table4)
    head_cap = float(quotes["headwind"]["values"]["change_max_pct"])
    rows += _scenario_rows(table3, "headwind", "head_5", head_cap, PAPER_PLATFORMS)
    cold_cap = float(quotes["cold_dry"]["values"]["change_max_pct"])
    rows += _scenario_rows(table3, "cold_dry", "cold_dry_head_5", cold_cap, ("iris",))
    rows += _density_rows(densities)
    return pd.DataFrame(rows, columns=CLAIM_COLUMNS)


def verdict_quotes(claims: pd.DataFrame, paper_quotes: Mapping[str, Any]) -> QuoteSet:
    """Counts of the claims table the Discussion quotes (``discussion.*``)."""
    qs = QuoteSet("results/discussion/claims.csv")
    for key, q in paper_quotes.items():
        for name, value in (q.get("values") or {}).items() if isinstance(q, Mapping) else ():
            unit = "%" if name.endswith("_pct") else "m/s" if name.endswith("_ms") else ""
            qs.add(
                f"paper.{key}.{name.rsplit('_', 1)[0]}",
                float(value),
                unit,
                0,
                f"the paper's {key} claim: {name}",
                source="report/paper_quotes.yaml",
            )
    qs.add("discussion.n_claims", claims["claim"].nunique(), "", 0, "claims examined")
    for kind in ("arithmetic", "inside", "extrapolated", "method"):
        qs.add(f"discussion.n_rows.{kind}", int((claims["kind"] == kind).sum()), "", 0,
               f"verdict rows resting on {kind} evidence")  # fmt: skip
    return qs
