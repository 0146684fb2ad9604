"""The quasi-steady model against the closed loop on the whole agreement grid (slow).

Every platform x two payloads x 2-16 m/s x calm/head/tail/cross wind on a three-leg route, plus
hover endurance and straight-line range (sim/planner/agreement.py): every relative difference
in energy and time (or time and energy to a mid-mission cut-off), endurance and range below
1 %, and both models agree whether the flight completes.  A mid-mission cut-off that only
grazes a power peak is ill-conditioned (see the module): there the closed loop's cut-off must
lie in the quasi-steady bracket.  ``python -m sim.planner.agreement -o table.csv`` writes the
same table.
"""

from __future__ import annotations

import math
import os

import pytest

from sim.parallel import map_processes
from sim.planner.agreement import TOLERANCE, cases, compared, run_case, summary

pytestmark = pytest.mark.slow

#: The full grid (518 cases) takes ~20 min on 2 cores; by default the test flies every
#: STRIDE-th case (a deterministic subset over every platform, kind, speed and wind), and
#: ``UAV_ENERGY_FULL_AGREEMENT=1`` flies them all.
STRIDE = 1 if os.environ.get("UAV_ENERGY_FULL_AGREEMENT") else 11


def test_quasi_steady_agrees_with_the_closed_loop_on_the_grid() -> None:
    grid = cases()[::STRIDE]
    assert {c.platform for c in grid} == {c.platform for c in cases()}
    rows = map_processes(run_case, grid, os.cpu_count() or 1)
    done = [r for r in rows if not r["skipped"]]
    assert len(done) > 0.9 * len(rows)  # only cases beyond a platform are skipped
    ill = [r for r in done if r.get("cutoff_ill_conditioned")]
    assert len(ill) < 0.02 * len(done)  # rare: a cut-off that only grazes a power peak
    for r in done:
        assert r["status_agree"], r
        assert r.get("cutoff_bracketed", True), r
        for q, v in compared(r).items():
            assert math.isfinite(v) and abs(v) < TOLERANCE, (q, r)
    assert summary(rows)["max_abs_error"] < TOLERANCE
