"""Planner defaults, its error type and small helpers shared by its modules.

Imports nothing heavy (no numpy): the command line reads its option defaults from here.
"""

from __future__ import annotations

import math
import pathlib
from typing import Any

#: Default battery reserve at landing, a fraction of the charge (20 %: common multirotor
#: operator planning practice; configurable everywhere via ``reserve_fraction``).
DEFAULT_RESERVE_FRACTION = 0.20
#: Choi (2026)'s speed grid (sec. 2.3): 2-16 m/s in 1 m/s increments.  The planner's optimum
#: searches up to each vehicle's own maximum level airspeed instead (``optimal.default_grid``).
DEFAULT_SPEED_GRID_MS: tuple[float, ...] = tuple(float(v) for v in range(2, 17))
#: Default tolerance of the optimal-speed interval: speeds within 1 % of the minimum energy.
DEFAULT_INTERVAL_TOLERANCE = 0.01
#: Default calibrated-parameters file, relative to the repository root ({name} = platform).
DEFAULT_CALIBRATION_TEMPLATE = "results/exp1/{name}_calibrated.yaml"
#: Environment variable that overrides :data:`DEFAULT_CALIBRATION_TEMPLATE`.
CALIBRATION_ENV_VAR = "UAV_ENERGY_CALIBRATION"
#: Default cruise altitude (m): Choi (2026) Exp. 1 / Rodrigues et al. flew 25-100 m; 50 m is
#: the middle of that range and the runner's default.
DEFAULT_ALTITUDE_M = 50.0
#: Upper bound of the simulated time of an endurance/range run, as a multiple of the time the
#: full battery would last at the IDEAL (momentum-theory, figure of merit 1) hover power.  Real
#: electrical power is above the ideal hover power for these vehicles at any speed of interest
#: (figure of merit < 0.8 and motor/ESC losses), so the battery empties well before this; the
#: bound only sizes the log buffer and stops a run that could never end.
ENDURANCE_TIME_BOUND_FACTOR = 3.0
#: Points of the fine grid on which the spline interval is evaluated (closed-loop optimum).
INTERVAL_GRID_POINTS = 2001
#: The planner's models: the quasi-steady mission model (default, milliseconds per mission,
#: :mod:`sim.planner.qs_mission`) and the MuJoCo closed loop (:mod:`sim.planner.closed_loop`).
QUASI_STEADY = "quasi_steady"
CLOSED_LOOP = "closed_loop"
MODELS: tuple[str, ...] = (QUASI_STEADY, CLOSED_LOOP)
DEFAULT_MODEL = QUASI_STEADY
#: Step of the quasi-steady optimal-speed scan (m/s) over the range of the speed grid; the
#: bounded minimisation then refines the best scan point to ``OPTIMUM_XTOL_MS``.
SCAN_STEP_MS = 0.25
#: Absolute tolerance (m/s) of the bounded minimisation of the quasi-steady optimum.
OPTIMUM_XTOL_MS = 1e-3

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]


class PlannerError(ValueError):
    """Bad planner input (the message is one line and names what is wrong)."""


def rel_path(path: pathlib.Path) -> str:
    """``path`` relative to the repository root when it is inside it, else as given."""
    try:
        return str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


def one_line(exc: BaseException) -> str:
    """An exception's message on one line."""
    return " ".join(str(exc).split())


def jsonable(d: Any) -> Any:
    """``d`` with tuples as lists and non-finite floats as None (plain JSON)."""
    if isinstance(d, dict):
        return {k: jsonable(v) for k, v in d.items()}
    if isinstance(d, list | tuple):
        return [jsonable(v) for v in d]
    if isinstance(d, float) and not math.isfinite(d):
        return None
    return d
