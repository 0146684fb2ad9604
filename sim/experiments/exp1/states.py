"""Measured flight states of the M100 logs, and the model's power and tilt at those states.

:func:`measured_states` resamples one flight's airborne phases to a uniform grid (energy-
preserving mean power per interval) and adds what the calibration compares the model with:

- the air-relative velocity ``v_air = v_gps - w`` (w = the flight's constant mean wind, ENU),
  the acceleration (central differences of the GPS velocity over one grid step), the density;
- the nose direction (body +x) from the attitude quaternion of the tidy flight-log schema
  (:mod:`sim.logs.schema`: scalar-last, body FLU -> ENU; the Rodrigues samples are brought into
  it by :func:`sim.logs.rodrigues.from_rodrigues`, whose body frame is x right, y nose);
- ``tilt_along``: the tangent of the measured thrust-axis tilt towards the air-relative
  velocity, ``(z_b . u) / z_b,z`` with u the unit horizontal air velocity. In steady level
  flight it equals (drag force along the path) / weight, so it measures the drag the rotors
  balance, independent of the power;
- ``steady``: cruise samples on a straight leg with horizontal acceleration below
  ``steady_accel_ms2`` and |climb rate| below ``steady_vz_ms``;
- ``leg``: the data layer's straight-leg index (-1 elsewhere).

:func:`state_model` evaluates the model at those states with the quasi-steady balance of
:mod:`sim.physics.quasi_steady` (the same per-rotor physics as the closed loop's power chain):
the rotors must produce ``m (a + g e_z)`` minus the body drag; the package (its drag area is
added for a payload > 0) and the platform's mass come from the spec.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from sim.physics.atmosphere import Environment
from sim.physics.quasi_steady import quasi_steady, required_rotor_force
from sim.vehicle.spec import PlatformSpec

__all__ = ["AIRBORNE", "measured_states", "state_model"]

# "hover": the whole airborne part of the hover-only flights (sim.experiments.exp1.paper_set)
AIRBORNE: tuple[str, ...] = ("takeoff", "hover_start", "cruise", "hover_end", "landing", "hover")
_VEL = ("vel_east_ms", "vel_north_ms", "vel_up_ms")
_QUAT = ("qx", "qy", "qz", "qw")


def _quat_axes(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(thrust axis z_b, nose axis x_b) in ENU of scalar-last body FLU -> ENU quaternions."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    zb = np.column_stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
    xb = np.column_stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])
    return zb, xb


def measured_states(
    samples: pd.DataFrame,
    payload_kg: float,
    environment: Environment,
    grid_s: float = 2.0,
    steady_accel_ms2: float = 0.3,
    steady_vz_ms: float = 0.5,
) -> pd.DataFrame:
    """Measured states of one flight on a uniform grid (airborne phases; module docstring).

    ``samples``: one flight in the tidy schema (:mod:`sim.logs.schema`) with the data layer's
    ``phase``, ``leg`` and ``height_m`` (:func:`sim.data.phases.segment`).

    Columns: ``t_s, payload_kg, rho, vax, vay, vaz, ax, ay, az, nose_x, nose_y, tilt_along,
    power_w, phase, leg, steady``.

    Raises:
        ValueError: ``grid_s`` not positive, fewer than 3 airborne samples, an airborne window
            shorter than three grid steps, or a missing column (named).
    """
    if grid_s <= 0:
        raise ValueError(f"grid_s must be > 0, got {grid_s}")
    need = ["t_s", "phase", "power_w", "height_m", "leg", *_VEL, *_QUAT]
    missing = [c for c in need if c not in samples.columns]
    if missing:
        raise ValueError(f"measured_states: samples lack column(s) {missing}")
    t = samples["t_s"].to_numpy(float)
    ph = samples["phase"].astype(str).to_numpy()
    air = np.isin(ph, AIRBORNE)
    if air.sum() < 3:
        raise ValueError("fewer than 3 airborne samples")
    ta, tb = t[air][0], t[air][-1]
    grid = np.arange(ta + grid_s, tb - grid_s, grid_s)
    if len(grid) < 1:
        raise ValueError("airborne window shorter than 3 grid steps")
    vel = [samples[c].to_numpy(float) for c in _VEL]
    v = np.column_stack([np.interp(grid, t, c) for c in vel])
    vp = np.column_stack([np.interp(grid + 0.5 * grid_s, t, c) for c in vel])
    vm = np.column_stack([np.interp(grid - 0.5 * grid_s, t, c) for c in vel])
    acc = (vp - vm) / grid_s
    pw = samples["power_w"].to_numpy(float)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (pw[1:] + pw[:-1]) * np.diff(t))])
    power = np.interp(grid + 0.5 * grid_s, t, cum) - np.interp(grid - 0.5 * grid_s, t, cum)
    h = np.interp(grid, t, samples["height_m"].to_numpy(float))
    rho = np.array([environment.density(max(float(x), 0.0)) for x in h])
    w = environment.wind_enu_ms
    vair = v - np.asarray(w, dtype=float)
    quat = np.column_stack([np.interp(grid, t, samples[c].to_numpy(float)) for c in _QUAT])
    zb, xb = _quat_axes(quat)
    nose = xb[:, :2] / np.linalg.norm(xb[:, :2], axis=1, keepdims=True)
    vh = np.hypot(vair[:, 0], vair[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        tilt = (zb[:, 0] * vair[:, 0] + zb[:, 1] * vair[:, 1]) / (vh * zb[:, 2])
    idx = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 1)
    phase = ph[idx]
    leg = samples["leg"].to_numpy()[idx].astype(int)
    steady = (
        (phase == "cruise")
        & (leg >= 0)
        & (np.hypot(acc[:, 0], acc[:, 1]) < steady_accel_ms2)
        & (np.abs(v[:, 2]) < steady_vz_ms)
        & (vh > 0.5)
    )
    return pd.DataFrame(
        {
            "t_s": grid,
            "payload_kg": float(payload_kg),
            "rho": rho,
            "vax": vair[:, 0],
            "vay": vair[:, 1],
            "vaz": vair[:, 2],
            "ax": acc[:, 0],
            "ay": acc[:, 1],
            "az": acc[:, 2],
            "nose_x": nose[:, 0],
            "nose_y": nose[:, 1],
            "tilt_along": tilt,
            "power_w": power / grid_s,
            "phase": phase,
            "leg": leg,
            "steady": steady,
        }
    )


def state_model(
    spec: PlatformSpec, states: pd.DataFrame, package_drag_area_m2: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """(electrical power W, tilt tangent along the airspeed) of ``spec`` at each state.

    The drag area is ``spec``'s plus ``package_drag_area_m2`` for states with a payload.
    """
    pay = states["payload_kg"].to_numpy(float)
    rho = states["rho"].to_numpy(float)
    v = states[["vax", "vay", "vaz"]].to_numpy(float)
    acc = states[["ax", "ay", "az"]].to_numpy(float)
    parcel = np.where(pay > 0.0, package_drag_area_m2, 0.0)
    force = required_rotor_force(spec, pay, acc, v, rho, parcel)
    nose = states[["nose_x", "nose_y"]].to_numpy(float)
    q = quasi_steady(spec, force, v, rho, nose)
    z = q.thrust_axis
    vh = np.hypot(v[:, 0], v[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        tilt = (z[:, 0] * v[:, 0] + z[:, 1] * v[:, 1]) / (vh * z[:, 2])
    return q.electrical_power_w, tilt
