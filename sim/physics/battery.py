"""Thevenin LiPo battery: OCV(SoC) - I R0 - V_RC with one RC pair, temperature effects.

Per step of length dt with a constant electrical power demand P (W) at the terminals:

1. E = n_cells OCV(SoC) - V_RC (OCV piecewise-linear in the platform's per-cell table);
2. current from P = (E - R0 I) I, the smaller root I = 2P / (E + sqrt(E^2 - 4 R0 P))
   (no real root: the power cannot be delivered -> depleted);
3. terminal voltage V = E - R0 I (held over the step, so V I dt = P dt exactly);
4. SoC -= I dt / (3600 C_eff) (coulomb counting, exact for constant I);
5. V_RC relaxes exactly for constant I: V_RC <- V_RC e^{-dt/tau} + I R1 (1 - e^{-dt/tau}).

Temperature (from the platform's BatterySpec): C_eff = C f_C(T) with
f_C = clip(1 + alpha (T - T_ref), f_min, f_max); R0, R1 scaled by the Arrhenius factor
exp(Ea/R (1/T - 1/T_ref)) (T in kelvin); C1 is scaled inversely so tau = R1 C1 is unchanged.
Depleted when the loaded terminal voltage falls to n_cells * cutoff_v_per_cell, the SoC reaches
0, or the power cannot be delivered.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from sim.physics import jit
from sim.physics.constants import KELVIN_OFFSET, SECONDS_PER_HOUR
from sim.vehicle.spec import BatterySpec

__all__ = [
    "BatteryBank",
    "BatteryStep",
    "TheveninBattery",
    "capacity_factor",
    "ocv_per_cell",
    "resistance_factor",
    "solve_current",
]

# The step equations are scalar kernels (sim.physics.jit: interpreted or compiled, the same
# bits): the single battery (:class:`TheveninBattery`), the batch of K batteries
# (:class:`BatteryBank`) and the closed loop's compiled step (one per vehicle) run the same code.


@jit.kernel
def _ocv(soc, xs, ys, m):
    """Per-cell OCV at ``soc``: piecewise-linear in the first ``m`` table points."""
    if soc <= 0.0:
        return ys[0]
    if soc >= 1.0:
        return ys[m - 1]
    lo, hi = 0, m - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xs[mid] <= soc:
            lo = mid
        else:
            hi = mid
    x0 = xs[lo]
    return ys[lo] + (soc - x0) / (xs[hi] - x0) * (ys[hi] - ys[lo])


@jit.kernel
def _solve_current(power_w, emf_v, r0_ohm):
    """Smaller root of R0 I^2 - E I + P = 0; NaN if the power exceeds E^2 / (4 R0)."""
    if r0_ohm <= 0.0:
        return power_w / emf_v
    disc = emf_v * emf_v - 4.0 * r0_ohm * power_w
    if disc < 0.0:
        return math.nan
    return 2.0 * power_w / (emf_v + math.sqrt(disc))


@jit.kernel
def _advance(soc, v_rc, current, dt, cap_as, r1, tau):
    """Coulomb count and exact RC relaxation over ``dt`` at constant current: (soc, v_rc)."""
    soc -= current * dt / cap_as
    if soc < 0.0:
        soc = 0.0
    if tau > 0.0:
        a = math.exp(-dt / tau)
        v_rc = v_rc * a + current * r1 * (1.0 - a)
    else:
        v_rc = current * r1
    return soc, v_rc


@jit.kernel
def _step_power(soc, v_rc, power_w, dt, n_cells, xs, ys, m, r0, r1, tau, cap_as, cutoff_v):
    """One constant-power step (module docstring): (V, I, soc, v_rc, depleted)."""
    e = n_cells * _ocv(soc, xs, ys, m) - v_rc
    current = _solve_current(power_w, e, r0)
    if math.isnan(current):
        # cannot be delivered: report the maximum-power point, do not advance the charge
        current = e / (2.0 * r0)
        return e - r0 * current, current, soc, v_rc, True
    v = e - r0 * current
    soc, v_rc = _advance(soc, v_rc, current, dt, cap_as, r1, tau)
    return v, current, soc, v_rc, (v <= cutoff_v or soc <= 0.0)


def _step_power_bank(soc, v_rc, power_w, dt, n_cells, xs, ys, m, r0, r1, tau, cap, cut, out):
    """:func:`_step_power` for every battery of a bank; ``out`` (K, 3) = V, I, depleted."""
    for k in range(soc.shape[0]):
        v, i, sk, vk, dep = _step_power(
            soc[k], v_rc[k], power_w[k], dt, n_cells[k], xs[k], ys[k], m[k], r0[k], r1[k],
            tau[k], cap[k], cut[k],
        )  # fmt: skip
        soc[k] = sk
        v_rc[k] = vk
        out[k, 0] = v
        out[k, 1] = i
        out[k, 2] = 1.0 if dep else 0.0


def _step_power_series(soc, v_rc, power_w, dt, n_cells, xs, ys, m, r0, r1, tau, cap, cut, out):
    """:func:`_step_power` over a series of (power, duration) until the first depleted step;
    ``out`` (n, 5) = V, I, SoC and RC voltage before the step, SoC after it. Returns (steps
    done, the last one depleted, soc, v_rc after it, charge drawn (A s))."""
    charge = 0.0
    for k in range(power_w.shape[0]):
        out[k, 2] = soc
        out[k, 3] = v_rc
        v, i, soc, v_rc, dep = _step_power(
            soc, v_rc, power_w[k], dt[k], n_cells, xs, ys, m, r0, r1, tau, cap, cut
        )
        out[k, 0] = v
        out[k, 1] = i
        out[k, 4] = soc
        charge += i * dt[k]
        if dep:
            return k + 1, True, soc, v_rc, charge
    return power_w.shape[0], False, soc, v_rc, charge


def ocv_per_cell(soc: float, spec: BatterySpec) -> float:
    """Open-circuit voltage per cell (V) at state of charge ``soc`` (clamped to [0, 1])."""
    xs = np.asarray(spec.ocv_soc, dtype=float)
    return float(_ocv(float(soc), xs, np.asarray(spec.ocv_v_per_cell, dtype=float), len(xs)))


def capacity_factor(temperature_c: float, spec: BatterySpec) -> float:
    """Usable-capacity factor at ``temperature_c`` (linear fit, clipped)."""
    f = 1.0 + spec.capacity_temp_coeff_per_k * (temperature_c - spec.reference_temperature_c)
    return min(max(f, spec.capacity_factor_min), spec.capacity_factor_max)


def resistance_factor(temperature_c: float, spec: BatterySpec) -> float:
    """Arrhenius resistance factor exp(Ea/R (1/T - 1/T_ref)) at ``temperature_c``."""
    t = temperature_c + KELVIN_OFFSET
    t_ref = spec.reference_temperature_c + KELVIN_OFFSET
    if t <= 0.0:
        raise ValueError(f"temperature_c must be above absolute zero, got {temperature_c!r}")
    return math.exp(spec.resistance_activation_k * (1.0 / t - 1.0 / t_ref))


def solve_current(power_w: float, emf_v: float, r0_ohm: float) -> float | None:
    """Current (A) drawing ``power_w`` from a source of EMF ``emf_v`` behind ``r0_ohm``.

    Smaller root of R0 I^2 - E I + P = 0; ``None`` if the power exceeds E^2 / (4 R0).
    """
    i = float(_solve_current(float(power_w), float(emf_v), float(r0_ohm)))
    return None if math.isnan(i) else i


class BatteryStep(NamedTuple):
    """Result of one battery step."""

    voltage_v: float
    current_a: float
    soc: float
    depleted: bool


class TheveninBattery:
    """Stateful Thevenin battery (see module docstring)."""

    __slots__ = (
        "_c1",
        "_cap_as",
        "_cutoff_v",
        "_n",
        "_r0",
        "_r1",
        "_tau",
        "_xs",
        "_ys",
        "soc",
        "spec",
        "temperature_c",
        "v_rc",
    )

    def __init__(self, spec: BatterySpec, temperature_c: float = 25.0, soc0: float = 1.0) -> None:
        if not 0.0 <= soc0 <= 1.0:
            raise ValueError(f"soc0 must be in [0, 1], got {soc0!r}")
        self.spec = spec
        self.temperature_c = float(temperature_c)
        rf = resistance_factor(temperature_c, spec)
        self._r0 = spec.r0_ohm * rf
        self._r1 = spec.r1_ohm * rf
        self._c1 = spec.c1_farad / rf
        self._tau = self._r1 * self._c1
        self._cap_as = spec.capacity_ah * capacity_factor(temperature_c, spec) * SECONDS_PER_HOUR
        self._n = spec.cells_series
        self._cutoff_v = spec.cells_series * spec.cutoff_v_per_cell
        self._xs = np.asarray(spec.ocv_soc, dtype=float)
        self._ys = np.asarray(spec.ocv_v_per_cell, dtype=float)
        self.soc = float(soc0)
        self.v_rc = 0.0

    @property
    def r0_ohm(self) -> float:
        """Series resistance at the battery temperature."""
        return self._r0

    @property
    def r1_ohm(self) -> float:
        """RC-pair resistance at the battery temperature."""
        return self._r1

    @property
    def cutoff_v(self) -> float:
        """Pack cut-off voltage (V)."""
        return self._cutoff_v

    def emf(self) -> float:
        """OCV of the pack minus the RC-pair voltage (V)."""
        return self._n * float(_ocv(self.soc, self._xs, self._ys, len(self._xs))) - self.v_rc

    def step_power(self, power_w: float, dt: float) -> BatteryStep:
        """Deliver ``power_w`` (W, >= 0) for ``dt`` seconds; returns V, I held over the step."""
        v, i, self.soc, self.v_rc, dep = _step_power(
            self.soc, self.v_rc, float(power_w), float(dt), self._n, self._xs, self._ys,
            len(self._xs), self._r0, self._r1, self._tau, self._cap_as, self._cutoff_v,
        )  # fmt: skip
        return BatteryStep(v, i, self.soc, dep)

    def step_power_series(
        self, power_w: np.ndarray, dt_s: np.ndarray
    ) -> tuple[np.ndarray, bool, float]:
        """:meth:`step_power` for each (power, duration) in turn until a step is depleted (that
        step included): (rows (n_done, 5): V, I, SoC and RC voltage before the step, SoC after
        it; whether the last row is depleted; the charge drawn (A s)). The state advances
        likewise; one compiled call for a long series (:mod:`sim.physics.jit`)."""
        p = np.ascontiguousarray(power_w, dtype=float)
        dt = np.ascontiguousarray(dt_s, dtype=float)
        out = np.empty((len(p), 5))
        run = jit.njit(_step_power_series) if jit.use_compiled(len(p)) else _step_power_series
        n, dep, self.soc, self.v_rc, charge = run(
            self.soc, self.v_rc, p, dt, float(self._n), self._xs, self._ys, len(self._xs),
            self._r0, self._r1, self._tau, self._cap_as, self._cutoff_v, out,
        )  # fmt: skip
        return out[:n], bool(dep), float(charge)

    def step_current(self, current_a: float, dt: float) -> BatteryStep:
        """Draw a constant ``current_a`` (A) for ``dt`` seconds (coulomb counting)."""
        v = self.emf() - self._r0 * current_a
        self.soc, self.v_rc = _advance(
            self.soc, self.v_rc, float(current_a), float(dt), self._cap_as, self._r1, self._tau
        )
        depleted = v <= self._cutoff_v or self.soc <= 0.0
        return BatteryStep(v, current_a, self.soc, depleted)


class BatteryBank:
    """K independent Thevenin batteries stepped in one compiled call (one per vehicle).

    Built from :class:`TheveninBattery` objects (their parameters and current state); each
    element runs :class:`TheveninBattery`'s own step, so a bank's battery k evolves exactly
    as the single battery would. :meth:`select` keeps a subset.
    """

    _FIELDS = ("soc", "v_rc", "n_cells", "xs", "ys", "m", "r0", "r1", "tau", "cap", "cut")

    def __init__(self, batteries: Sequence[TheveninBattery]) -> None:
        if not batteries:
            raise ValueError("BatteryBank needs at least one battery")
        mmax = max(len(b._xs) for b in batteries)
        self.xs = np.zeros((len(batteries), mmax))
        self.ys = np.zeros((len(batteries), mmax))
        for k, b in enumerate(batteries):
            self.xs[k, : len(b._xs)] = b._xs
            self.ys[k, : len(b._ys)] = b._ys
        self.m = np.array([len(b._xs) for b in batteries], dtype=np.int64)
        self.soc = np.array([b.soc for b in batteries])
        self.v_rc = np.array([b.v_rc for b in batteries])
        self.n_cells = np.array([float(b._n) for b in batteries])
        self.r0 = np.array([b._r0 for b in batteries])
        self.r1 = np.array([b._r1 for b in batteries])
        self.tau = np.array([b._tau for b in batteries])
        self.cap = np.array([b._cap_as for b in batteries])
        self.cut = np.array([b._cutoff_v for b in batteries])

    def select(self, keep: np.ndarray) -> None:
        """Keep only the batteries ``keep`` (indices or a boolean mask), in that order."""
        for name in self._FIELDS:
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[keep]))

    def step_power(self, power_w: np.ndarray, dt: float) -> tuple[np.ndarray, ...]:
        """Every battery delivers its ``power_w[k]`` for ``dt``: arrays (V, I, soc, depleted)."""
        out = np.empty((len(self.soc), 3))
        bank = jit.njit(_step_power_bank) if jit.use_compiled(len(self.soc)) else _step_power_bank
        bank(
            self.soc, self.v_rc, np.ascontiguousarray(power_w, dtype=float), float(dt),
            self.n_cells, self.xs, self.ys, self.m, self.r0, self.r1, self.tau, self.cap,
            self.cut, out,
        )  # fmt: skip
        return out[:, 0], out[:, 1], self.soc.copy(), out[:, 2] != 0.0
