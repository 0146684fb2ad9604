"""The quasi-steady model against the closed loop on the whole agreement grid (slow).

Every platform x two payloads x 2-16 m/s x calm/head/tail/cross wind on a three-leg route, plus
hover endurance and straight-line range (sim/planner/agreement.py): every relative difference
in energy (or time and energy to the cut-off), endurance and range below 1 %, and both models
agree whether the flight completes.  ``python -m sim.planner.agreement -o table.csv`` writes the
same table.
"""

from __future__ import annotations

import math
import os

import pytest

from sim.parallel import map_processes
from sim.planner.agreement import QUANTITIES, TOLERANCE, cases, run_case, summary

pytestmark = pytest.mark.slow


def test_quasi_steady_agrees_with_the_closed_loop_on_the_grid() -> None:
    rows = map_processes(run_case, cases(), os.cpu_count() or 1)
    compared = [r for r in rows if not r["skipped"]]
    assert len(compared) > 0.9 * len(rows)  # only cases beyond a platform are skipped
    for r in compared:
        assert r["status_agree"], r
        for q in QUANTITIES[r["kind"]]:
            assert math.isfinite(r[q]) and abs(r[q]) < TOLERANCE, (q, r)
    assert summary(rows)["max_abs_error"] < TOLERANCE
