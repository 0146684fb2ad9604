"""Evidence classes of Experiments 2-3 rows, the penalties' status, and the verdicts on the
paper's claims (sim.experiments.exp23.evidence, exp3._table3, sim.experiments.verdicts)."""

import math

import numpy as np
import pandas as pd
import pytest

from sim.analysis.envelope import Envelope
from sim.experiments.exp23.evidence import add_evidence, row_evidence
from sim.experiments.exp23.exp3 import _table3
from sim.experiments.exp23.points import Scenario
from sim.experiments.verdicts import claims_table
from sim.vehicle.spec import load_platform

ENV = Envelope(
    "m100_rodrigues",
    {"airspeed_ms": (0.0, 11.0), "advance_ratio": (0.0, 0.14), "wind_ms": (0.0, 7.0),
     "disc_loading_n_m2": (100.0, 125.0)},
    vehicles=("m100",),
)  # fmt: skip


def spec_of(platform: str, parameter_set: str):
    return load_platform(platform)


def test_row_evidence_classes():
    eq = row_evidence(ENV, spec_of, "iris", "paper", "paper", 0.3, 12.0)
    assert eq["evidence"] == "arithmetic"
    slow = row_evidence(ENV, spec_of, "m100_rodrigues", "realistic", "sim", 0.25, 6.0)
    assert slow["evidence"] == "inside" and slow["evidence_detail"] == ""
    fast = row_evidence(ENV, spec_of, "m100_rodrigues", "realistic", "sim", 0.25, 15.0)
    assert fast["evidence"] == "extrapolated" and "airspeed" in fast["evidence_outside"]
    # a 5 m/s headwind at 8 m/s ground speed is 13 m/s through the air
    head = row_evidence(ENV, spec_of, "m100_rodrigues", "realistic", "sim", 0.25, 8.0, -5.0)
    assert head["evidence"] == "extrapolated" and "13 m/s > 11" in head["evidence_detail"]
    other = row_evidence(ENV, spec_of, "iris", "realistic", "sim", 0.3, 5.0)
    assert other["evidence_outside"].startswith("vehicle")
    none = row_evidence(ENV, spec_of, "iris", "realistic", "sim", 0.3, math.nan)
    assert none["evidence"] == "n/a"


def test_add_evidence_covers_every_row():
    df = pd.DataFrame({"platform": ["m100_rodrigues", "iris"], "parameter_set": "realistic",
                       "model": ["sim", "paper"], "payload_kg": [0.0, 0.3],
                       "speed_ms": [5.0, 12.0]})  # fmt: skip
    out = add_evidence(df, ENV, spec_of, "speed_ms")
    assert list(out["evidence"]) == ["inside", "arithmetic"]


def _curves(energy_calm, energy_head, feasible_head=None):
    v = np.arange(4.0, 12.0)
    rows = []
    for name, e, _wa in (("baseline", energy_calm, 0.0), ("head_5", energy_head, -5.0)):
        for i, (sp, en) in enumerate(zip(v, e, strict=True)):
            ok = True if feasible_head is None or name == "baseline" else feasible_head[i]
            rows.append({"platform": "iris", "payload_kg": 0.5, "model": "sim",
                         "parameter_set": "realistic", "scenario": name, "speed_ms": sp,
                         "energy_wh": en, "feasible": ok, "rho_kgm3": 1.18})  # fmt: skip
    return pd.DataFrame(rows), [Scenario("baseline"), Scenario("head_5", wind_along_ms=-5.0)]


PAPER = {"table4": {"iris": {"v_opt_ms": 9.0}}, "table3": {}, "table3_ref": ""}


def test_penalty_status_and_saving():
    v = np.arange(4.0, 12.0)
    calm = 10.0 + (v - 8.0) ** 2
    head = 12.0 + (v - 7.0) ** 2
    ev, scn = _curves(calm, head)
    t = _table3(ev, scn, scn[0], PAPER).set_index("scenario")
    assert t.loc["head_5", "change_status"] == "ok"
    assert t.loc["head_5", "change_pct"] == pytest.approx(100 * (13.0 - 10.0) / 10.0, rel=1e-6)
    assert t.loc["head_5", "adapt_saving_pct"] >= 0.0
    # a failed run at the calm optimum's speed: not comparable, and no value is read across it
    head_failed = head.copy()
    head_failed[4] = np.nan  # 8 m/s
    ev, scn = _curves(calm, head_failed)
    t = _table3(ev, scn, scn[0], PAPER).set_index("scenario")
    assert t.loc["head_5", "change_status"].startswith("not comparable: no valid run")
    assert math.isnan(t.loc["head_5", "change_pct"])
    # calm optimum at the grid edge: flagged, not a plain number
    ev, scn = _curves(30.0 - v, head)
    t = _table3(ev, scn, scn[0], PAPER).set_index("scenario")
    assert t.loc["head_5", "change_status"].startswith("calm-air optimum not bracketed")
    # the real pack cannot fly it at that speed
    ev, scn = _curves(calm, head, feasible_head=[v_ > 8.5 for v_ in v])
    t = _table3(ev, scn, scn[0], PAPER).set_index("scenario")
    assert t.loc["head_5", "change_status"].endswith("cannot complete the mission")


QUOTES = {
    "validation": {"values": {"mape_pct": 11.0}},
    "optimal_speed": {"values": {"v_lo_ms": 8.0, "v_hi_ms": 10.0}},
    "headwind": {"values": {"change_max_pct": 25.0}},
    "cold_dry": {"values": {"change_max_pct": 53.0}},
}


def _t4():
    rows = []
    for p, v_eq, v_sim, br in (("iris", 12.0, 14.0, True), ("octocopter", 16.0, 22.0, False)):
        rows.append({"platform": p, "parameter_set": "paper", "payload_kg": 0.5, "model": "paper",
                     "v_opt_ms": v_eq, "e_min_wh": 30.0, "interior": True, "evidence": "arithmetic",
                     "paper_e_min_lo_wh": 30.0, "paper_e_min_hi_wh": 36.0})  # fmt: skip
        rows.append({"platform": p, "parameter_set": "realistic", "payload_kg": 0.5,
                     "model": "sim", "v_opt_ms": 16.0, "e_min_wh": 25.0, "interior": False,
                     "v_opt_closed_loop_ms": v_sim, "e_min_closed_loop_wh": 24.0,
                     "interior_closed_loop": br, "evidence": "extrapolated",
                     "paper_e_min_lo_wh": 30.0, "paper_e_min_hi_wh": 36.0})  # fmt: skip
    return pd.DataFrame(rows)


def _t3(status="ok"):
    rows = []
    for p, st in (("iris", "ok"), ("octocopter", status)):
        rows.append({"platform": p, "scenario": "head_5", "model": "sim",
                     "parameter_set": "realistic", "change_pct": 12.0, "change_status": st,
                     "evidence": "extrapolated"})  # fmt: skip
    return pd.DataFrame(rows)


def test_claims_say_their_evidence_and_never_rest_on_failed_runs():
    quoted = {"exp1.mape.plan.all": 2.8, "exp1.mape.replay.all": 2.2, "exp1.eq.mass.paper": 2.4,
              "exp1.eq.mass.flown": 3.71, "exp1.eq.paper.whole.all": 74.0,
              "exp1.eq.paper.full.all": 27.0, "exp1.eq.paper.cruise.all": 50.0,
              "exp1.eq.flown.whole.all": 55.0, "exp1.eq.flown.full.all": 8.0,
              "exp1.eq.flown.cruise.all": 14.0, "exp1.tests.n": 9,
              "exp1.tests.tost_equivalent": 9}  # fmt: skip
    dens = pd.DataFrame({"scenario": ["baseline", "cold_dry_head_5"], "change_pct": [0.0, 9.7],
                         "paper_change_pct": [0.0, 9.7]})  # fmt: skip
    c = claims_table(quoted, _t4(), _t3(), dens, QUOTES)
    assert set(c["kind"]) <= {"arithmetic", "inside", "extrapolated", "method"}
    val = c[(c["claim"] == "validation") & (c["kind"] == "arithmetic")]
    # Eqs. (3)-(9) against the flights at both masses; the verdict flips with the mass
    assert set(val["mass_kg"]) == {2.4, 3.71}
    full = val[val["subject"].str.contains("non-cruise")].set_index("mass_kg")["verdict"]
    assert full[2.4] == "does not hold" and full[3.71] == "holds"
    speed = c[c["claim"] == "optimal_speed"].set_index("kind")
    assert speed.loc["arithmetic", "verdict"] == "does not hold"
    # the octocopter's optimum is not bracketed: the model's verdict uses the bracketed only
    assert speed.loc["extrapolated", "n"] == 2 and speed.loc["extrapolated", "ours_hi"] == 14.0
    assert speed.loc["extrapolated", "verdict"] == "not comparable"
    head = c[(c["claim"] == "headwind") & (c["kind"] == "extrapolated")]
    assert head["verdict"].iloc[0] == "holds"
    failed = claims_table(quoted, _t4(), _t3("not comparable: no valid run"), dens, QUOTES)
    h2 = failed[(failed["claim"] == "headwind") & (failed["kind"] == "extrapolated")]
    assert h2["verdict"].iloc[0] == "not comparable"
