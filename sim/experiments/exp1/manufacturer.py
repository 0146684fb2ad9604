"""Manufacturer check: the M100-learned efficiencies against DJI's published flight times.

DJI's "Payload & Flight Time" table (sim/vehicle/platforms/SOURCES.md) gives the Matrice 100's
flight time for three batteries and several take-off masses. DJI does not state the flight
profile; we treat it as hover, in still air at sea level and 25 C, until a low-battery landing,
and give both the time to the pack's cut-off and the time to a 10 % reserve.

The vehicles are stock (``m100``, ``m100_tb47d``, ``m100_dual_tb48d``: DJI's masses and packs);
the efficiencies are the ones Experiment 1 learned on the instrumented vehicle (rotor factor,
rotor drag, drag area, interference, avionics). This is an out-of-sample test: none of these
masses, packs or times entered the calibration. The hover power is the quasi-steady trim of the
same physics (:func:`sim.physics.quasi_steady.trim_power`); the battery (Thevenin, rated-energy
OCV table, cut-off) is integrated at that constant power.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import pandas as pd

from sim.experiments.exp1.calibration import Calibration, apply_calibration
from sim.physics.atmosphere import Environment
from sim.physics.battery import TheveninBattery
from sim.physics.quasi_steady import trim_power
from sim.vehicle.spec import load_platform

__all__ = ["DJI_FLIGHT_TIMES", "hover_times", "manufacturer_table"]

#: (platform file, battery, take-off mass g, payload g, published minutes)
DJI_FLIGHT_TIMES: tuple[tuple[str, str, int, int, float], ...] = (
    ("m100_tb47d", "TB47D", 2355, 0, 22.0),
    ("m100_tb47d", "TB47D", 2855, 500, 17.0),
    ("m100_tb47d", "TB47D", 3355, 1000, 13.0),
    ("m100", "TB48D", 2431, 0, 28.0),
    ("m100", "TB48D", 2931, 500, 20.0),
    ("m100", "TB48D", 3431, 1000, 16.0),
    ("m100_dual_tb48d", "2 x TB48D", 3267, 0, 40.0),
)
_DT_S = 1.0


def hover_times(
    spec, payload_kg: float, env: Environment, reserve: float
) -> tuple[float, float, float]:
    """(hover power W, minutes to cut-off, minutes to ``reserve`` state of charge)."""
    p = trim_power(spec, payload_kg, 0.0, env=env).electrical_power_w
    bat = TheveninBattery(spec.battery, env.temperature_c, 1.0)
    t, t_res = 0.0, float("nan")
    max_s = 24 * 3600.0
    while t < max_s:
        st = bat.step_power(p, _DT_S)
        if st.depleted:
            break
        t += _DT_S
        if t_res != t_res and st.soc <= reserve:
            t_res = t
    return p, t / 60.0, t_res / 60.0


def manufacturer_table(
    cal: Calibration,
    env: Environment | None = None,
    reserve: float = 0.1,
    avionics_alternatives_w: Sequence[float] = (20.0,),
) -> pd.DataFrame:
    """Predicted vs published flight time for every row of :data:`DJI_FLIGHT_TIMES`.

    Columns: ``platform, battery, takeoff_mass_g, payload_g, published_min, avionics_w,
    hover_power_w, cutoff_min, reserve_min, error_cutoff_pct, error_reserve_pct``; one block of
    rows with the calibrated avionics load and one per ``avionics_alternatives_w``.
    """
    env = env or Environment()
    rows = []
    for av in (cal.avionics_power_w, *avionics_alternatives_w):
        c = replace(cal, avionics_power_w=float(av))
        for name, battery, mass_g, pay_g, minutes in DJI_FLIGHT_TIMES:
            base = load_platform(name)
            if abs(base.total_mass(pay_g / 1000.0) * 1000.0 - mass_g) > 0.5:
                raise ValueError(f"{name}: mass {base.mass_kg} kg + {pay_g} g is not {mass_g} g")
            spec = apply_calibration(base, c, 0.0)  # hover: no package drag
            p, t_cut, t_res = hover_times(spec, pay_g / 1000.0, env, reserve)
            rows.append({
                "platform": name, "battery": battery, "takeoff_mass_g": mass_g,
                "payload_g": pay_g, "published_min": minutes, "avionics_w": float(av),
                "hover_power_w": p, "cutoff_min": t_cut, "reserve_min": t_res,
                "error_cutoff_pct": 100.0 * (t_cut / minutes - 1.0),
                "error_reserve_pct": 100.0 * (t_res / minutes - 1.0),
            })  # fmt: skip
    return pd.DataFrame(rows)
