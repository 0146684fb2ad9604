"""The battery over a quasi-steady flight: state of charge, voltage and current, cut-off.

The electrical power the flight demands at the battery terminals does not depend on the battery
(:mod:`sim.planner.qs_mission`), so the battery is integrated afterwards, over that power, with
the closed loop's own battery: :class:`sim.physics.battery.TheveninBattery` (OCV table, R0 and
one RC pair, temperature on capacity and resistance, cut-off), stepped at constant power over
each interval, in steps of at most ``BATTERY_STEP_S`` (the power is constant over a cruise for
minutes; the battery's step is exact for a constant current and its RC update exact, so the
steps only resolve the slow drift of the OCV and the current).

Cut-off as in the closed loop: the step whose terminal voltage, solved at its start, is at or
below the cut-off (or whose power cannot be delivered) ends the flight at the start of that
step; the step before it is then re-flown in ``REFINE_STEPS`` sub-steps, so the cut-off time is
resolved to ``BATTERY_STEP_S / REFINE_STEPS``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.physics.battery import TheveninBattery
from sim.physics.constants import J_PER_WH
from sim.planner.qs_mission import PowerTimeline
from sim.vehicle.spec import BatterySpec

__all__ = ["BATTERY_STEP_S", "REFINE_STEPS", "Discharge", "discharge"]

#: Longest battery step (s) over a constant-power interval.
BATTERY_STEP_S = 2.0
#: Sub-steps of the last step before the cut-off (the cut-off time to 0.04 s).
REFINE_STEPS = 50


@dataclass(frozen=True)
class Discharge:
    """The battery over a flight, step by step (values held over each step, like the log).

    Attributes:
        t_s, dt_s: step start and length (s).
        power_w, voltage_v, current_a: terminal power, voltage and current over the step.
        soc_start: state of charge at the step start; ``soc_end`` at its end.
        phase: phase index of the step.
        depleted: the battery reached its cut-off before the end of the flight.
        end_s: end of the flight, or the cut-off time.
        soc_final: state of charge at ``end_s``.
    """

    t_s: np.ndarray
    dt_s: np.ndarray
    power_w: np.ndarray
    voltage_v: np.ndarray
    current_a: np.ndarray
    soc_start: np.ndarray
    soc_end: np.ndarray
    phase: np.ndarray
    depleted: bool
    end_s: float
    soc_final: float

    @property
    def energy_wh(self) -> float:
        """Energy drawn until ``end_s`` (Wh)."""
        return float(np.sum(self.power_w * self.dt_s) / J_PER_WH)

    @property
    def peak_current_a(self) -> float:
        """Largest current (A)."""
        return float(np.max(self.current_a)) if len(self.current_a) else math.nan

    def time_at_soc(self, level: float) -> float:
        """First time (s) the state of charge reaches ``level``; NaN if it never does."""
        k = np.nonzero(self.soc_end <= level)[0]
        if k.size == 0:
            return math.nan
        i = int(k[0])
        s0, s1 = float(self.soc_start[i]), float(self.soc_end[i])
        frac = 1.0 if s0 <= level or s0 == s1 else (s0 - level) / (s0 - s1)
        return float(self.t_s[i] + min(max(frac, 0.0), 1.0) * self.dt_s[i])

    def energy_until_wh(self, t_s: float) -> float:
        """Energy drawn from the start until ``t_s`` (Wh)."""
        part = np.clip(t_s - self.t_s, 0.0, self.dt_s)
        return float(np.sum(self.power_w * part) / J_PER_WH)


def discharge(
    battery: BatterySpec,
    temperature_c: float,
    timeline: PowerTimeline,
    soc0: float = 1.0,
) -> Discharge:
    """Fly the battery over ``timeline`` from ``soc0`` until its end or the cut-off."""
    bat = TheveninBattery(battery, temperature_c, soc0)
    dt = timeline.dt_s
    n = np.maximum(1, np.ceil(dt / BATTERY_STEP_S - 1e-9)).astype(np.int64)
    piece = np.repeat(np.arange(len(dt)), n)
    j = np.arange(len(piece)) - np.repeat(np.cumsum(n) - n, n)  # step within its interval
    h = (dt / n)[piece]
    t = timeline.t0_s[piece] + j * h
    p = timeline.power_w[piece]
    ph = timeline.phase[piece].astype(np.int64)
    # the steps until the first whose power cannot be held above the cut-off (one kernel call)
    steps, depleted, _ = bat.step_power_series(p, h)
    k = len(steps) - 1 if depleted else len(steps)
    rows = [np.column_stack([t[:k], h[:k], p[:k], steps[:k, 0:2], steps[:k, 2], steps[:k, 4],
                             ph[:k], steps[:k, 3]])]  # fmt: skip
    end = timeline.duration_s
    if depleted:
        end = float(t[k])
        bat.soc, bat.v_rc = float(steps[k, 2]), float(steps[k, 3])
        if k > 0:  # re-fly the step before the cut-off in REFINE_STEPS sub-steps
            rows[0] = rows[0][:-1]
            bat.soc, bat.v_rc = float(steps[k - 1, 2]), float(steps[k - 1, 3])
            kk = h[k - 1] / REFINE_STEPS
            sub_p = np.full(REFINE_STEPS, p[k - 1])
            sub, dep, _ = bat.step_power_series(sub_p, np.full(REFINE_STEPS, kk))
            m = len(sub) - 1 if dep else len(sub)
            ts = t[k - 1] + np.arange(m) * kk
            rows.append(np.column_stack([ts, np.full(m, kk), sub_p[:m], sub[:m, 0:2],
                                         sub[:m, 2], sub[:m, 4], np.full(m, ph[k - 1]),
                                         sub[:m, 3]]))  # fmt: skip
            if dep:
                end = float(t[k - 1] + m * kk)
                bat.soc, bat.v_rc = float(sub[m, 2]), float(sub[m, 3])
    arr = np.concatenate(rows).reshape(-1, 9)
    return Discharge(
        t_s=arr[:, 0],
        dt_s=arr[:, 1],
        power_w=arr[:, 2],
        voltage_v=arr[:, 3],
        current_a=arr[:, 4],
        soc_start=arr[:, 5],
        soc_end=arr[:, 6],
        phase=arr[:, 7].astype(np.int8),
        depleted=depleted,
        end_s=end,
        soc_final=float(bat.soc),
    )
