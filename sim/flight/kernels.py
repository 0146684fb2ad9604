"""The closed loop's kernels: the cascade controller, its mixer, and one control step of a vehicle.

Plain Python on floats and arrays (:mod:`sim.physics.jit`): compiled by numba for the closed loop
(:func:`compiled_step`), interpreted where one vehicle's controller is stepped by hand
(:class:`sim.flight.control.PositionController`). Every per-vehicle quantity is a named field
of a numpy structured record, so that the code that fills a record and the kernel that reads
it share the names, not an order:

- :data:`CASCADE_DTYPE`: the cascade's gains, limits, mixer and velocity integrals
  (:class:`sim.flight.control.PositionController` fills it);
- :data:`VEHICLE_DTYPE`: a flight's limits, environment, battery and loop state
  (:mod:`sim.flight.lockstep` fills it);
- the rotors, motors and ESCs shared by a batch: :data:`sim.physics.power_chain.CHAIN_DTYPE`.

The controller behind the loop is chosen by the type of its record: :func:`controller_update`
runs the update registered for that record's dtype (:func:`register_controller`), so a second
controller is a dtype, an update kernel with the signature of :func:`cascade_update` and one
registration; the compiled step specialises on it.

:func:`vehicle_step` is everything of a control step of one vehicle but the rigid body
(module docstring of :mod:`sim.flight.lockstep`, steps 1-7), in the order of the serial runner it
replaced; :func:`control_step` runs it for every vehicle still flying. Each vehicle's arithmetic is
its own (no quantity is reduced across vehicles), so its numbers do not depend on the batch.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from sim.flight.status import ExitStatus
from sim.flight.trajectory import IDLE_AFTER, IDLE_BEFORE, LAND, TAKEOFF
from sim.physics import jit
from sim.physics.aero import parasite_drag
from sim.physics.atmosphere import air_density, dryden_advance, dryden_output
from sim.physics.battery import _step_power
from sim.physics.constants import STANDARD_GRAVITY_MS2 as GRAVITY_MS2
from sim.physics.power_chain import MAX_ROTORS, chain_power, rotors_inplane_force

__all__ = [
    "CASCADE_DTYPE",
    "EXIT_STATUSES",
    "LOG_WIDTH",
    "MAX_OCV_POINTS",
    "VEHICLE_DTYPE",
    "cascade_update",
    "compiled_step",
    "control_step",
    "controller_update",
    "mix",
    "register_controller",
    "vehicle_step",
]

#: Exit codes of the step: 0 = still flying, else 1 + the index in this tuple.
EXIT_STATUSES: tuple[ExitStatus, ...] = tuple(ExitStatus)
_C = {st: 1 + n for n, st in enumerate(EXIT_STATUSES)}
C_OK, C_DIV, C_BAT = _C[ExitStatus.OK], _C[ExitStatus.DIVERGED], _C[ExitStatus.BATTERY_DEPLETED]
C_TILT, C_ALT = _C[ExitStatus.TILT_LIMIT], _C[ExitStatus.ALTITUDE_LIMIT]
C_TRK, C_WP = _C[ExitStatus.TRACKING_ERROR], _C[ExitStatus.WAYPOINT_MISSED]
C_GND, C_NOTD = _C[ExitStatus.GROUND_CONTACT], _C[ExitStatus.NO_TOUCHDOWN]
C_TIME = _C[ExitStatus.TIME_LIMIT]

#: Columns of a log row (:data:`sim.flight.result.LOG_COLUMNS`, checked there).
LOG_WIDTH = 24
#: Points of a battery's OCV table a vehicle record holds.
MAX_OCV_POINTS = 32

F8 = np.float64
#: The cascade controller of one vehicle: gains, limits, mixer, state.
CASCADE_DTYPE = np.dtype(
    [
        ("kp_xy", F8), ("kp_z", F8), ("kv_xy", F8), ("kv_z", F8), ("ki_xy", F8), ("ki_z", F8),
        ("k_att", F8), ("k_att_yaw", F8), ("k_rate", F8), ("k_rate_yaw", F8),
        ("mass_kg", F8), ("jx", F8), ("jy", F8), ("jz", F8),
        ("max_velocity_correction_ms", F8), ("f_min", F8), ("f_max", F8), ("tan_tilt", F8),
        ("dt", F8), ("integral_limit_xy", F8), ("integral_limit_z", F8),
        ("n_rotors", np.int64), ("max_thrust_n", F8), ("mixer", F8, (MAX_ROTORS, 4)),
        ("integral", F8, (3,)), ("saturated", np.bool_),
    ]
)  # fmt: skip

#: One flight of the closed loop: limits, environment, battery, and the loop's state.
VEHICLE_DTYPE = np.dtype(
    [
        # limits and schedule (SimConfig, trajectory)
        ("z0", F8), ("track2", F8), ("wptol2", F8), ("cos_tilt", F8), ("z_max", F8),
        ("t_limit", F8), ("t_hard", F8), ("t_track", F8), ("land_tol", F8), ("land_need", F8),
        ("idle_after", F8), ("grace", F8), ("n_checkpoints", np.int64),
        # air and body
        ("drag_area_m2", F8), ("temperature_c", F8), ("humidity_pct", F8), ("pressure_pa", F8),
        ("elevation_m", F8), ("wind_mean", F8, (3,)), ("sigma_ms", F8), ("wind_ux", F8),
        ("wind_uy", F8),
        # battery (sim.physics.battery, at the flight's temperature) and avionics
        ("n_cells", F8), ("ocv_soc", F8, (MAX_OCV_POINTS,)), ("ocv_v", F8, (MAX_OCV_POINTS,)),
        ("ocv_n", np.int64), ("r0", F8), ("r1", F8), ("tau", F8), ("capacity_as", F8),
        ("cutoff_v", F8), ("soc", F8), ("v_rc", F8), ("avionics_w", F8),
        ("inflow_guess", F8, (MAX_ROTORS,)),
        # loop state
        ("status", np.int64), ("phase", np.int64), ("wind", F8, (3,)), ("airspeed", F8),
        ("rho", F8), ("volt", F8), ("amp", F8), ("p_el", F8), ("shaft", F8), ("depleted", F8),
        ("e_ctrl", F8), ("p_prev", F8), ("max_err2", F8), ("land_timer", F8),
        ("touch_t", F8), ("armed_t", F8), ("touch_x", F8), ("touch_y", F8), ("t_end_idle", F8),
        ("ctrl_on", F8), ("checkpoint", np.int64), ("ground_contact", F8),
        # Dryden turbulence state (sim.physics.atmosphere.WindField)
        ("turb_t", F8), ("xu", F8), ("xv1", F8), ("xv2", F8), ("xw1", F8), ("xw2", F8),
    ]
)  # fmt: skip


@jit.kernel
def mix(c, collective, tx, ty, tz, out):
    """Mixer law of the cascade record ``c`` (pseudo-inverse rows ``c["mixer"]``, first
    ``c["n_rotors"]`` used) into ``out[:n]``: roll/pitch prioritised over collective over yaw
    (:class:`sim.flight.control.Mixer`)."""
    rows = c["mixer"]
    n = c["n_rotors"]
    tmax = c["max_thrust_n"]
    lo, hi = math.inf, -math.inf
    for i in range(n):
        o = rows[i, 0] * collective + rows[i, 1] * tx + rows[i, 2] * ty + rows[i, 3] * tz
        out[i] = o
        lo = min(lo, o)
        hi = max(hi, o)
    if lo >= 0.0 and hi <= tmax:  # fast path: the full demand fits
        return
    u = np.empty(n)
    lo, hi = math.inf, -math.inf
    for i in range(n):
        u[i] = rows[i, 0] * collective + rows[i, 1] * tx + rows[i, 2] * ty
        lo = min(lo, u[i])
        hi = max(hi, u[i])
    if lo < 0.0 or hi > tmax:
        att = np.empty(n)
        a_lo, a_hi = math.inf, -math.inf
        for i in range(n):
            att[i] = rows[i, 1] * tx + rows[i, 2] * ty
            a_lo = min(a_lo, att[i])
            a_hi = max(a_hi, att[i])
        span = a_hi - a_lo
        if span > tmax:  # roll/pitch alone exceed the range: scale it to fit
            s = tmax / span
            for i in range(n):
                att[i] = att[i] * s
        # uniform shift (collective change) to bring everything into range
        b_lo, b_hi = math.inf, -math.inf
        for i in range(n):
            b = rows[i, 0] * collective + att[i]
            b_lo = min(b_lo, b)
            b_hi = max(b_hi, b)
        shift = 0.0
        if b_lo < 0.0:
            shift = -b_lo
        elif b_hi > tmax:
            shift = tmax - b_hi
        for i in range(n):
            u[i] = rows[i, 0] * collective + att[i] + shift
    k = 1.0
    for i in range(n):
        yi = rows[i, 3] * tz
        if yi > 0.0:
            room = tmax - u[i]
            if room < k * yi:
                k = max(room, 0.0) / yi
        elif yi < 0.0:
            room = u[i]
            if room < -k * yi:
                k = max(room, 0.0) / -yi
    for i in range(n):
        t = u[i] + k * (rows[i, 3] * tz)
        out[i] = 0.0 if t < 0.0 else (tmax if t > tmax else t)


@jit.kernel
def cascade_update(c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out):
    """The whole cascade for one vehicle (:mod:`sim.flight.control`); returns the thrust
    saturation (also in ``c["saturated"]``).

    ``c`` the :data:`CASCADE_DTYPE` record (its integrals are updated), ``p``, ``v`` position
    and velocity (first 3 entries), ``rmat`` (9,) body-to-world rotation row-major, ``w`` (3,)
    body rates, ``ref`` (9,) set-point (position, velocity, acceleration), ``yaw_ref`` the
    commanded yaw, ``integrate`` False freezes the integrals (on the ground), ``out`` the rotor
    thrusts (first ``c["n_rotors"]``). ``grounded``: the landing vehicle has touched the ground
    (PX4's "flying but ground contact"): the position and velocity loops are off, the integrals
    are reset, the thrust vector is vertical at the minimum collective (``f_min``), so the
    attitude loop holds the vehicle level on its feet at idle thrust until the land detector
    disarms it.
    """
    kp_xy, kp_z, kv_xy, kv_z = c["kp_xy"], c["kp_z"], c["kv_xy"], c["kv_z"]
    ki_xy, ki_z, m = c["ki_xy"], c["ki_z"], c["mass_kg"]
    vmax, f_min, f_max = c["max_velocity_correction_ms"], c["f_min"], c["f_max"]
    integ = c["integral"]
    px, py, pz = p[0], p[1], p[2]
    # --- position P -> velocity command
    cx = kp_xy * (ref[0] - px)
    cy = kp_xy * (ref[1] - py)
    cz = kp_z * (ref[2] - pz)
    ch = cx * cx + cy * cy
    if ch > vmax * vmax:
        s = vmax / math.sqrt(ch)
        cx *= s
        cy *= s
    if cz > vmax:
        cz = vmax
    elif cz < -vmax:
        cz = -vmax
    ex = ref[3] + cx - v[0]
    ey = ref[4] + cy - v[1]
    ez = ref[5] + cz - v[2]
    # --- velocity PI + feed-forward -> acceleration -> thrust vector
    fx = m * (ref[6] + kv_xy * ex + ki_xy * integ[0])
    fy = m * (ref[7] + kv_xy * ey + ki_xy * integ[1])
    fz = m * (ref[8] + kv_z * ez + ki_z * integ[2] + GRAVITY_MS2)
    if grounded:
        # Ground contact while landing (PX4 MulticopterPositionControl, flying_but_ground_contact:
        # empty set-point, a large downward acceleration so the thrust sits at its minimum, no
        # horizontal correction, resetIntegral). Without it the cascade kept ~0.8 of hover thrust
        # and its position/wind corrections on a vehicle standing on its downwind feet: thrust
        # through the CoM then tips it over those feet (issue 20: octocopter, 5 m/s crosswind).
        fx = 0.0
        fy = 0.0
        fz = f_min
        integ[0] = 0.0
        integ[1] = 0.0
        integ[2] = 0.0
        integrate = False
    st = False
    if fz < f_min:
        fz = f_min
        st = True
    elif fz > f_max:
        fz = f_max
        st = True
    fh2 = fx * fx + fy * fy
    fh_max = fz * c["tan_tilt"]
    room2 = f_max * f_max - fz * fz
    if room2 < fh_max * fh_max:
        fh_max = math.sqrt(room2) if room2 > 0.0 else 0.0
    if fh2 > fh_max * fh_max:
        s = fh_max / math.sqrt(fh2)
        fx *= s
        fy *= s
        st = True
    if integrate and not st:
        dt = c["dt"]
        ixy_lim, iz_lim = c["integral_limit_xy"], c["integral_limit_z"]
        ix = integ[0] + ex * dt
        iy = integ[1] + ey * dt
        iz = integ[2] + ez * dt
        integ[0] = ixy_lim if ix > ixy_lim else (-ixy_lim if ix < -ixy_lim else ix)
        integ[1] = ixy_lim if iy > ixy_lim else (-ixy_lim if iy < -ixy_lim else iy)
        integ[2] = iz_lim if iz > iz_lim else (-iz_lim if iz < -iz_lim else iz)
    # --- desired attitude: b3 along f, heading from yaw_ref
    fn = math.sqrt(fx * fx + fy * fy + fz * fz)
    b3x = fx / fn
    b3y = fy / fn
    b3z = fz / fn
    if yaw_ref == 0.0:
        hx, hy = 1.0, 0.0
    else:
        hx = math.cos(yaw_ref)
        hy = math.sin(yaw_ref)
    # b2 = normalize(b3 x h), h = (hx, hy, 0)
    b2x = -b3z * hy
    b2y = b3z * hx
    b2z = b3x * hy - b3y * hx
    n2 = 1.0 / math.sqrt(b2x * b2x + b2y * b2y + b2z * b2z)
    b2x *= n2
    b2y *= n2
    b2z *= n2
    # b1 = b2 x b3
    b1x = b2y * b3z - b2z * b3y
    b1y = b2z * b3x - b2x * b3z
    b1z = b2x * b3y - b2y * b3x
    r00, r01, r02 = rmat[0], rmat[1], rmat[2]
    r10, r11, r12 = rmat[3], rmat[4], rmat[5]
    r20, r21, r22 = rmat[6], rmat[7], rmat[8]
    # M = Rd^T R, M_ij = b_i . r_j (r_j = column j of R); e_R = 1/2 vee(M - M^T)
    erx = 0.5 * ((b3x * r01 + b3y * r11 + b3z * r21) - (b2x * r02 + b2y * r12 + b2z * r22))
    ery = 0.5 * ((b1x * r02 + b1y * r12 + b1z * r22) - (b3x * r00 + b3y * r10 + b3z * r20))
    erz = 0.5 * ((b2x * r00 + b2y * r10 + b2z * r20) - (b1x * r01 + b1y * r11 + b1z * r21))
    # --- attitude P -> body rate command; rate P + gyroscopic term -> torque
    jx, jy, jz = c["jx"], c["jy"], c["jz"]
    k_att, k_rate = c["k_att"], c["k_rate"]
    wx, wy, wz = w[0], w[1], w[2]
    tx = jx * k_rate * (-k_att * erx - wx) + (jz - jy) * wy * wz
    ty = jy * k_rate * (-k_att * ery - wy) + (jx - jz) * wz * wx
    tz = jz * c["k_rate_yaw"] * (-c["k_att_yaw"] * erz - wz) + (jy - jx) * wx * wy
    # --- collective: projection of f on the current body z axis
    coll = fx * r02 + fy * r12 + fz * r22
    if coll < 0.0:
        coll = 0.0
    mix(c, coll, tx, ty, tz, out)
    c["saturated"] = st
    return st


_UPDATES: dict[np.dtype, Callable] = {}


def register_controller(dtype: np.dtype, update: Callable) -> None:
    """Make ``update`` (a :func:`sim.physics.jit.kernel` with :func:`cascade_update`'s
    signature) the controller of records of ``dtype`` in the closed loop."""
    _UPDATES[np.dtype(dtype)] = update
    if jit.is_compiled():
        _overload_controller()


def controller_update(c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out):
    """The update of the controller whose record ``c`` is (:func:`register_controller`)."""
    return _UPDATES[c.dtype](c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out)


register_controller(CASCADE_DTYPE, cascade_update)
_overloaded: list[bool] = []


def _overload_controller() -> None:
    if _overloaded:
        return
    _overloaded.append(True)
    from numba.extending import overload
    from numba.np.numpy_support import as_dtype

    def typer(c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out):
        update = _UPDATES[as_dtype(c)]
        return lambda c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out: update(
            c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out
        )

    overload(controller_update)(typer)


@jit.kernel
def vehicle_step(t, cdt, log_now, power_now, pdt, V, C, chain, q, qv, r, act, ncon, ref,
                 ph_sched, normals, cps, ctrl, xfrc, log_row, work):  # fmt: skip
    """One control step of one vehicle (everything but the rigid body): wind, air, density,
    power chain, in-plane rotor force and body drag, log row, termination and divergence
    checks (in this order), landing detection, the controller and the external force.

    ``V`` its :data:`VEHICLE_DTYPE` record, ``C`` its controller's record, ``chain`` the
    :data:`sim.physics.power_chain.CHAIN_DTYPE` record; ``q``, ``qv``, ``r``, ``act``, ``ncon``:
    MuJoCo's ``qpos``, ``qvel``, the body's ``xmat``, ``act`` and ``ncon`` as left by the last
    step; ``ref`` (9,) and ``ph_sched`` the set-point and its phase; ``normals`` (5,) the
    turbulence draws of this step; ``cps`` (n, 4) the checkpoints (time, x, y, z); writes
    ``ctrl`` (rotor thrusts), ``xfrc`` (force at the CoM, world), ``log_row`` (when
    ``log_now``) and ``V["status"]`` (0 = flying, else 1 + index in :data:`EXIT_STATUSES`).
    """
    x, y, z = q[0], q[1], q[2]
    z0 = V["z0"]
    h = z - z0
    wind = V["wind"]
    # ---- wind: constant, or with Dryden turbulence advanced to t at the last airspeed
    if V["sigma_ms"] > 0.0:
        dt_w = t - V["turb_t"]
        if dt_w > 0.0:
            V["xu"], V["xv1"], V["xv2"], V["xw1"], V["xw2"] = dryden_advance(
                dt_w, h, V["airspeed"], V["sigma_ms"], V["xu"], V["xv1"], V["xv2"], V["xw1"],
                V["xw2"], normals[0], normals[1], normals[2], normals[3], normals[4],
            )  # fmt: skip
            V["turb_t"] = t
        tx, ty, tz = dryden_output(h, V["sigma_ms"], V["xu"], V["xv1"], V["xv2"], V["xw1"],
                                   V["xw2"], V["wind_ux"], V["wind_uy"])  # fmt: skip
        mean = V["wind_mean"]
        wind[0], wind[1], wind[2] = mean[0] + tx, mean[1] + ty, mean[2] + tz
    # ---- NaN/inf check, air-relative velocity (world and body), airspeed
    chk = z + qv[0] + qv[1] + qv[2] + r[8] + qv[3] + qv[4] + qv[5]
    if chk * 0.0 != 0.0:
        V["status"] = C_DIV
        return
    rx = qv[0] - wind[0]
    ry = qv[1] - wind[1]
    rz = qv[2] - wind[2]
    V["airspeed"] = math.sqrt(rx * rx + ry * ry + rz * rz)
    vbx = r[0] * rx + r[3] * ry + r[6] * rz
    vby = r[1] * rx + r[4] * ry + r[7] * rz
    vbz = r[2] * rx + r[5] * ry + r[8] * rz
    # ---- density at the log rate (it changes by ~1e-4 per metre of height)
    if log_now:
        V["rho"] = air_density(V["temperature_c"], V["humidity_pct"], V["pressure_pa"],
                               V["elevation_m"], h if h > 0.0 else 0.0)  # fmt: skip
    rho = V["rho"]
    # ---- power chain, held over its period
    if power_now:
        chain_power(act, vbx, vby, vbz, rho, V["inflow_guess"], chain, V["avionics_w"], work,
                    work[MAX_ROTORS + 2])  # fmt: skip
        volt, amp, soc, v_rc, dep = _step_power(
            V["soc"], V["v_rc"], work[MAX_ROTORS + 2, 0], pdt, V["n_cells"], V["ocv_soc"],
            V["ocv_v"], V["ocv_n"], V["r0"], V["r1"], V["tau"], V["capacity_as"], V["cutoff_v"],
        )  # fmt: skip
        V["soc"], V["v_rc"] = soc, v_rc
        p_el = volt * amp
        if t > 0.0:
            V["e_ctrl"] += 0.5 * (p_el + V["p_prev"]) * pdt
        V["p_prev"] = p_el
        V["volt"], V["amp"], V["p_el"] = volt, amp, p_el
        V["shaft"] = work[MAX_ROTORS + 2, 1]
        if dep:
            V["depleted"] = 1.0
    hx, hy = rotors_inplane_force(act, vbx, vby, rho, chain)
    dx, dy, dz = parasite_drag(rx, ry, rz, rho, V["drag_area_m2"])
    # ---- log row, checks, landing detection, controller
    vz = qv[2]
    touched = V["touch_t"] == V["touch_t"]
    ph = IDLE_AFTER if touched else ph_sched
    V["phase"] = ph
    if log_now:
        log_row[0] = t
        log_row[1], log_row[2], log_row[3] = x, y, h
        log_row[4], log_row[5], log_row[6] = qv[0], qv[1], vz
        log_row[7] = math.atan2(r[7], r[8])
        log_row[8] = math.asin(max(-1.0, min(1.0, -r[6])))
        log_row[9] = math.atan2(r[3], r[0])
        log_row[10] = V["airspeed"]
        log_row[11], log_row[12], log_row[13] = V["volt"], V["amp"], V["p_el"]
        log_row[14] = V["soc"]
        log_row[15], log_row[16], log_row[17] = ref[0], ref[1], ref[2] - z0
        s = 0.0
        for j in range(chain["n_rotors"]):
            s += act[j]
        log_row[18] = s
        log_row[19] = V["shaft"]
        log_row[20] = rho
        log_row[21], log_row[22], log_row[23] = wind[0], wind[1], wind[2]
    if V["depleted"] != 0.0:
        V["status"] = C_BAT
        return
    if t >= V["t_end_idle"]:
        V["status"] = C_OK
        return
    if r[8] < V["cos_tilt"]:
        V["status"] = C_TILT
        return
    if z > V["z_max"]:
        V["status"] = C_ALT
        return
    if ph == IDLE_BEFORE or ph == IDLE_AFTER:
        if V["ctrl_on"] != 0.0:
            for j in range(ctrl.shape[0]):
                ctrl[j] = 0.0
            V["ctrl_on"] = 0.0
    else:
        if V["armed_t"] != V["armed_t"]:
            V["armed_t"] = t
        if t < V["t_track"]:
            ex = x - ref[0]
            ey = y - ref[1]
            ez = z - ref[2]
            e2 = ex * ex + ey * ey + ez * ez
            if e2 > V["max_err2"]:
                V["max_err2"] = e2
                if e2 > V["track2"]:
                    V["status"] = C_TRK
                    return
        while True:
            kc = V["checkpoint"]
            if kc >= V["n_checkpoints"] or t < cps[kc, 0] - V["grace"]:
                break
            d2 = (x - cps[kc, 1]) ** 2 + (y - cps[kc, 2]) ** 2 + (z - cps[kc, 3]) ** 2
            if d2 <= V["wptol2"]:
                V["checkpoint"] = kc + 1
            elif t > cps[kc, 0] + V["grace"]:
                V["status"] = C_WP
                return
            else:
                break
        on_ground = ncon > 0
        if on_ground and ph != TAKEOFF and ph != LAND:
            V["status"] = C_GND
            return
        if ph == LAND and on_ground:
            # ground contact while landing, latched until the land detector disarms: the
            # controller idles the thrust and stops correcting (cascade_update's ``grounded``)
            V["ground_contact"] = 1.0
        tol = V["land_tol"]
        if ph == LAND and on_ground and -tol < vz < tol:
            V["land_timer"] += cdt
            if V["land_timer"] >= V["land_need"]:
                V["touch_t"] = t
                V["touch_x"] = x
                V["touch_y"] = y
                V["t_end_idle"] = t + V["idle_after"]
                for j in range(ctrl.shape[0]):
                    ctrl[j] = 0.0
                V["ctrl_on"] = 0.0
        else:
            V["land_timer"] = 0.0
        if V["touch_t"] != V["touch_t"]:
            controller_update(C, q, qv, r, qv[3:6], ref, 0.0, not on_ground,
                              V["ground_contact"] != 0.0, ctrl)  # fmt: skip
            V["ctrl_on"] = 1.0
            if ph == LAND and t > V["t_limit"]:
                V["status"] = C_NOTD
                return
    if t > V["t_hard"]:
        V["status"] = C_TIME
        return
    # ---- external aerodynamic force (world frame, at the CoM): parasite drag + the rotors'
    # in-plane force (body frame -> world: R h, h = (hx, hy, 0))
    xfrc[0] = dx + r[0] * hx + r[1] * hy + r[2] * 0.0
    xfrc[1] = dy + r[3] * hx + r[4] * hy + r[5] * 0.0
    xfrc[2] = dz + r[6] * hx + r[7] * hy + r[8] * 0.0


def control_step(t, cdt, log_now, power_now, pdt, active, V, C, chain, qpos, qvel, xmat, act,
                 ncon, body, ctrl, xfrc, ref, ph, normals, cps, log_row, log_ph,
                 work):  # fmt: skip
    """:func:`vehicle_step` for the vehicles ``active`` (row indices of every array; ``chain``
    the batch's power chain, a one-element array); returns how many of them stopped at this
    step (their ``V["status"]`` is set)."""
    stopped = 0
    chain = chain[0]
    for k in active:
        vk = V[k]
        vehicle_step(t, cdt, log_now, power_now, pdt, vk, C[k], chain, qpos[k], qvel[k],
                     xmat[k, body], act[k], ncon[k], ref[k], ph[k], normals[k], cps[k], ctrl[k],
                     xfrc[k, body], log_row[k], work)  # fmt: skip
        if log_now:
            log_ph[k] = vk["phase"]
        if vk["status"] != 0:
            stopped += 1
    return stopped


def compiled_step() -> Any:
    """The compiled :func:`control_step` (numba, cached)."""
    jit.compiled()
    _overload_controller()
    return jit.njit(control_step)
