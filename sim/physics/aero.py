"""Rotor and body aerodynamics: momentum-theory inflow, induced/profile power, drag, H-force.

Array-first: every function accepts floats or numpy arrays of any shape (broadcast together) and
returns a numpy scalar or array; each element's result is the one it would get alone.

Conventions. For one rotor, ``v_axial`` is the component of the rotor's velocity relative to the
air along its thrust axis (positive = moving "up" the axis, i.e. climb; air enters the disc from
above), ``v_inplane`` the magnitude of the in-plane component. In forward flight with the disc
tilted forward by the trim angle ``theta`` at airspeed ``V``, ``v_axial = V sin(theta)`` and
``v_inplane = V cos(theta)`` (Leishman's ``mu tan(alpha)`` term).

Induced velocity (ideal, i.e. without the induced power factor kappa) from Glauert's momentum
equation, in units of the hover induced velocity ``v_h = sqrt(T / (2 rho A))``:

    r^2 (m^2 + (x + r)^2) = 1,   x = v_axial / v_h,  m = v_inplane / v_h,  v_i = r v_h.

Root choice: in climb, level flight and shallow descent the equation has one positive root. In
steep descent (x < -2 sqrt(2) m) it can have three; we take the smallest, which is the windmill-
brake-state branch when it exists (it joins momentum theory's windmill solution
v_i = -V_c/2 - sqrt(V_c^2/4 - v_h^2) for x <= -2 at m = 0).

Vortex-ring state and descent (x < 0). Momentum theory is invalid for -2 < x < 0 at low in-plane
speed. For axial descent we use Leishman's empirical fit to measured induced velocity
(Leishman, Principles of Helicopter Aerodynamics, 2nd ed., 2006, sec. 2.14, Eq. 2.147, valid for
-2 <= V_c/v_h <= 0):

    v_i / v_h = kappa + k1 x + k2 x^2 + k3 x^3 + k4 x^4,
    kappa = 1.15, k1 = -1.125, k2 = -1.372, k3 = -1.718, k4 = -0.655,

divided by its own kappa (the fit describes MEASURED induced velocity, which includes the
non-ideal factor; our induced power is kappa T v_i) and corrected by a linear term
-(c(-2) - 1) x / (-2) so that it equals 1 at both x = 0 and x = -2 (the correction is 0.023 at
x = -2). For x <= -2 the windmill-brake momentum solution -x/2 - sqrt(x^2/4 - 1) continues it
(continuously: both are 1 at x = -2). In forward flight this axial curve r_ax(x) is scaled by the
level-flight Glauert ratio r_G(0, m) (so it joins the climb side at x = 0 for every m) and blended
into the pure Glauert root: r = w r_ax(x) r_G(0, m) + (1 - w) r_G(x, m), w = w(m) = 1 for
m <= 0.65, a smoothstep down to 0 at m = 1.2. VRS effects vanish once the in-plane speed exceeds
about v_h (Johnson, Model for Vortex Ring State Influence on Rotorcraft Flight Dynamics,
NASA/TP-2005-213477). The lower blend limit is set by continuity: Glauert's equation has a fold
(the windmill root disappears abruptly) only for m < 0.62 (at the onset of non-monotonicity,
x = -2 sqrt(2) m, the local maximum of r sqrt(m^2 + (x + r)^2) is 2.598 m^2), so for
m >= 0.65 its smallest root is continuous in x and m. The result is continuous and bounded
everywhere (with a kink at hover, x = 0, where the empirical slope differs from momentum theory).
"""

from __future__ import annotations

import math

import numpy as np

from sim.physics import jit
from sim.physics.jit import elementwise, kernel, scalar_form

__all__ = [
    "H_FORCE_PROFILE_K",
    "VRS_COEFFS",
    "advance_ratio",
    "axial_descent_ratio",
    "descent_weight",
    "disc_overlap",
    "glauert_inflow_ratio",
    "hover_induced_velocity",
    "ideal_hover_power",
    "induced_power",
    "induced_velocity",
    "induced_velocity_ratio",
    "inplane_force_coefficient",
    "level_flight_ratio",
    "parasite_drag",
    "parasite_drag_force",
    "profile_power",
    "rotor_inplane_force",
    "tip_speed_from_thrust",
    "vrs_empirical_ratio",
    "wake_alignment",
    "wake_interference_velocity",
    "wake_skew_sin2",
]

# The part of the profile-power factor K in (1 + K mu^2) that is the work of the profile H-force
# (blade element: torque gives 1 + mu^2, the H-force H V = 2 mu^2 more; Leishman 2006 sec 5.4).
# Where the H-force is applied to the vehicle as a force, its work returns through the thrust's
# axial term T v_axial, so the shaft profile power keeps only 1 + (K - 2) mu^2.
H_FORCE_PROFILE_K = 2.0

# Leishman (2006) sec 2.14, Eq. 2.147: measured induced velocity in axial descent,
# v_i/v_h = kappa + k1 x + k2 x^2 + k3 x^3 + k4 x^4 for -2 <= x = V_c/v_h <= 0.
VRS_COEFFS = (1.15, -1.125, -1.372, -1.718, -0.655)
# In-plane speed band (in units of v_h) over which the descent treatment fades out: full below
# VRS_INPLANE_FULL (must exceed 0.62, where Glauert's fold ends), none above VRS_INPLANE_LIMIT
# (VRS boundaries close near V_inplane ~ v_h; Johnson 2005, NASA/TP-2005-213477).
VRS_INPLANE_FULL = 0.65
VRS_INPLANE_LIMIT = 1.2
_NEWTON_TOL = 1e-10
_NEWTON_MAXIT = 60

# The inflow solve is scalar kernels (sim.physics.jit): each element runs its own bracketed
# Newton iteration and stops on its own criterion, so an element's result never depends on the
# other elements of an array. The array forms below broadcast like numpy ufuncs; compiled, a
# vehicle's 4-8 rotors cost ~1 us, where numpy element-wise code with per-element convergence
# masks cost ~50 us; interpreted (a planner answer) ~1 us per element.


@kernel
def _glauert(x: float, m: float, guess: float) -> float:
    m = abs(m)
    m2 = m * m
    # bracket [lo, hi] on which g is increasing and changes sign
    if x >= 0.0 or x * x <= 8.0 * m2:
        lo, hi = 0.0, 1.0 + max(0.0, -x)
    else:
        disc = math.sqrt(x * x - 8.0 * m2)
        v1 = (-3.0 * x - disc) / 4.0
        v2 = (-3.0 * x + disc) / 4.0
        s1 = x + v1
        if v1 * v1 * (m2 + s1 * s1) - 1.0 >= 0.0:
            lo, hi = 0.0, v1
        else:
            lo, hi = v2, 1.0 - x
    r = guess if lo < guess < hi else 0.5 * (lo + hi)
    for _ in range(_NEWTON_MAXIT):
        s = x + r
        q = m2 + s * s
        g = r * r * q - 1.0
        if g < 0.0:
            lo = r
        elif g > 0.0:
            hi = r
        else:
            return r
        dg = 2.0 * r * (q + r * s)
        if dg > 0.0:
            step = g / dg
            rn = r - step
            if lo <= rn <= hi:
                if abs(step) <= _NEWTON_TOL * (1.0 + r):
                    return rn
                r = rn
                continue
        r = 0.5 * (lo + hi)
        if hi - lo <= _NEWTON_TOL * (1.0 + r):
            return r
    return r


@kernel
def _vrs_empirical(x: float) -> float:
    k0, k1, k2, k3, k4 = VRS_COEFFS
    return (k0 + x * (k1 + x * (k2 + x * (k3 + x * k4)))) / k0


# linear correction making the normalised fit exactly 1 at x = -2 (it is 1 at x = 0 already)
_VRS_END_CORRECTION = (_vrs_empirical(-2.0) - 1.0) / -2.0


@kernel
def _axial_descent(x: float) -> float:
    if x <= -2.0:
        return -0.5 * x - math.sqrt(0.25 * x * x - 1.0)
    return _vrs_empirical(x) - _VRS_END_CORRECTION * x


@kernel
def _level_flight(m: float) -> float:
    m2 = m * m
    return math.sqrt(0.5 * (math.sqrt(m2 * m2 + 4.0) - m2))


@kernel
def _descent_weight(m: float) -> float:
    if m <= VRS_INPLANE_FULL:
        return 1.0
    if m >= VRS_INPLANE_LIMIT:
        return 0.0
    s = (VRS_INPLANE_LIMIT - m) / (VRS_INPLANE_LIMIT - VRS_INPLANE_FULL)
    return s * s * (3.0 - 2.0 * s)


@kernel
def _ratio(x: float, m: float, guess: float) -> float:
    m = abs(m)
    if x >= 0.0:
        return _glauert(x, m, guess)
    w = _descent_weight(m)
    if w == 0.0:
        return _glauert(x, m, guess)
    r_d = _axial_descent(x) * _level_flight(m)
    if w == 1.0:
        return r_d
    return w * r_d + (1.0 - w) * _glauert(x, m, guess)


_glauert_ufunc = elementwise(_glauert, 3)
_ratio_ufunc = elementwise(_ratio, 3)
vrs_empirical_ratio = elementwise(
    _vrs_empirical,
    1,
    "Leishman's axial-descent fit divided by its kappa: ideal-equivalent v_i/v_h, -2<=x<=0.",
)
axial_descent_ratio = elementwise(
    _axial_descent,
    1,
    "Induced velocity ratio in pure axial descent (x <= 0): corrected fit, then windmill.",
)
level_flight_ratio = elementwise(
    _level_flight,
    1,
    "Glauert ratio at zero axial velocity, closed form: r^2 = (sqrt(m^4 + 4) - m^2) / 2.",
)
descent_weight = elementwise(
    _descent_weight, 1, "Weight of the empirical descent curve versus pure Glauert at ``m``."
)


@kernel
def hover_induced_velocity(thrust_n, rho, disc_area_m2):
    """Ideal hover induced velocity v_h = sqrt(T / (2 rho A)) (m/s); 0 where T <= 0."""
    return np.sqrt(np.maximum(thrust_n, 0.0) / (2.0 * rho * disc_area_m2))


def ideal_hover_power(thrust_n, rho, disc_area_m2):
    """Ideal (momentum-theory) hover power T sqrt(T) / sqrt(2 rho A) (W), T >= 0."""
    return thrust_n * np.sqrt(thrust_n) / np.sqrt(2.0 * rho * disc_area_m2)


def glauert_inflow_ratio(x, m, guess=0.0):
    """Smallest positive root r of r^2 (m^2 + (x + r)^2) = 1 (pure Glauert momentum theory).

    ``x`` = axial velocity / v_h (climb positive), ``m`` = in-plane speed / v_h (sign ignored).
    ``guess`` (> 0) warm-starts a bracketed (safeguarded) Newton iteration per element.
    """
    return _glauert_ufunc(x, m, guess)


def induced_velocity_ratio(x, m, guess=0.0):
    """Ideal induced velocity ratio v_i/v_h with the descent treatment (module docstring)."""
    return _ratio_ufunc(x, m, guess)


scalar_form(induced_velocity_ratio, _ratio)


def induced_velocity(thrust_n, v_inplane_ms, v_axial_ms, rho, disc_area_m2, guess=0.0):
    """Ideal induced velocity (m/s) of one rotor in forward flight / climb / descent."""
    vh = hover_induced_velocity(thrust_n, rho, disc_area_m2)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = induced_velocity_ratio(v_axial_ms / vh, v_inplane_ms / vh, guess)
    return np.where(vh > 0.0, vh * r, 0.0)[()]


def induced_power(thrust_n, v_inplane_ms, v_axial_ms, rho, disc_area_m2, kappa):
    """Induced power kappa T v_i (W) of one rotor (multiplied in the power chain's order)."""
    vh = hover_induced_velocity(thrust_n, rho, disc_area_m2)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = induced_velocity_ratio(v_axial_ms / vh, v_inplane_ms / vh)
    return np.where(vh > 0.0, kappa * thrust_n * r * vh, 0.0)[()]


@kernel
def tip_speed_from_thrust(thrust_n, rho, disc_area_m2, thrust_coefficient):
    """Blade tip speed Omega R = sqrt(T / (C_T rho A)) (m/s) for a constant thrust coefficient."""
    return np.sqrt(np.maximum(thrust_n, 0.0) / (thrust_coefficient * rho * disc_area_m2))


def advance_ratio(v_inplane_ms, tip_speed_ms):
    """Advance ratio mu = V_inplane / (Omega R); 0 where the rotor is stopped."""
    tip = np.asarray(tip_speed_ms, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(tip > 0.0, v_inplane_ms / tip, 0.0)[()]


@kernel
def profile_power(rho, disc_area_m2, tip_speed_ms, solidity, blade_cd0, mu, k):
    """Profile power sigma Cd0/8 rho A (Omega R)^3 (1 + K mu^2) (W).

    Leishman (2006) sec 5.4 (Bramwell): K = 4.65 accounts for radial flow and reverse flow;
    K = 3 is the simple blade-element result.
    """
    c = solidity * blade_cd0 * 0.125 * disc_area_m2 * rho
    return c * tip_speed_ms * tip_speed_ms * tip_speed_ms * (1.0 + k * mu * mu)


@kernel
def parasite_drag(vx, vy, vz, rho, drag_area_m2):
    """Body parasite drag -1/2 rho Cd A |v| v (N) by components (v relative to the air)."""
    k = -0.5 * drag_area_m2 * rho * np.sqrt(vx * vx + vy * vy + vz * vz)
    return k * vx, k * vy, k * vz


def parasite_drag_force(v_air_world, rho, cd, area):
    """:func:`parasite_drag` of velocity vectors (last axis of length 3) as one array."""
    v = np.asarray(v_air_world, dtype=float)
    if v.shape[-1:] != (3,):
        raise ValueError(f"v_air_world must have shape (..., 3), got {v.shape}")
    return np.stack(parasite_drag(v[..., 0], v[..., 1], v[..., 2], rho, cd * area), axis=-1)


@kernel
def inplane_force_coefficient(solidity, blade_cd0, thrust_coefficient, rotor_drag_coefficient):
    """c in the in-plane rotor force H = c T mu (dimensionless), against the in-plane airflow.

    Two parts: the blade-element profile H-force sigma Cd0/4 rho A (Omega R)^2 mu (Leishman 2006
    sec 5.4), which is ``sigma Cd0 / (4 C_T) T mu`` at a constant C_T; and the rotor drag of the
    quadrotor literature (blade flapping and induced drag, linear in the rotor speed and the
    in-plane velocity: Martin & Salauen 2010, "The true role of accelerometer feedback in
    quadrotor control", ICRA; Mahony, Kumar & Corke 2012, IEEE Robot. Autom. Mag. 19(3)),
    written per unit thrust and advance ratio as ``rotor_drag_coefficient`` so that one value
    transfers between rotors of different size (H = c T V / (Omega R) = c sqrt(C_T rho A T) V).
    """
    return solidity * blade_cd0 / (4.0 * thrust_coefficient) + rotor_drag_coefficient


@kernel
def rotor_inplane_force(thrust_n, tip_speed_ms, v_inplane_x, v_inplane_y, coefficient):
    """In-plane force of rotors (N, body axes): ``-c T / (Omega R) (v_x, v_y)``.

    ``v_inplane_*`` are the in-plane components of the vehicle's air-relative velocity; the force
    opposes them. Linear in ``T / (Omega R)``, so a vehicle's total is this function of the sum of
    that ratio over its rotors. Zero for a stopped rotor (tip speed 0).
    """
    k = -coefficient * thrust_n * (tip_speed_ms > 0.0) / np.maximum(tip_speed_ms, 1e-300)
    return k * v_inplane_x, k * v_inplane_y


@kernel
def _disc_overlap(d_over_r: float) -> float:
    d = min(abs(d_over_r), 2.0)
    return (2.0 * math.acos(0.5 * d) - 0.5 * d * math.sqrt(4.0 - d * d)) / math.pi


disc_overlap = elementwise(
    _disc_overlap,
    1,
    "Area fraction two equal discs share when their centres are ``d`` apart (d in radii).",
)


@kernel
def _wake_pair(dx: float, dy: float, ux: float, uy: float, radius_m: float) -> float:
    """Share of a rotor's disc at ``(dx, dy)`` from another rotor in that rotor's wake lane, for
    the unit in-plane flow direction ``(ux, uy)`` (:func:`wake_alignment`)."""
    behind = -(dx * ux + dy * uy) / radius_m  # > 0: downstream
    lateral = abs(dx * uy - dy * ux) / radius_m
    s = min(max(behind, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s) * _disc_overlap(lateral)


_wake_pair_ufunc = elementwise(_wake_pair, 5)


def wake_alignment(rotor_xy, flow_dir_xy, radius_m):
    """a[..., i, j]: share of rotor j's disc in the wake lane of rotor i (0..1).

    ``rotor_xy`` (n, 2) hub positions in body axes; ``flow_dir_xy`` (..., 2) the unit direction
    of the vehicle's in-plane air-relative velocity (body axes; the air streams the other way).
    Rotor j is in rotor i's lane when it lies downstream of it, by the overlap of the two discs
    projected across the stream (:func:`disc_overlap` of the lateral offset); the onset is
    smoothed over one radius of streamwise separation so that side-by-side rotors switch
    continuously as the flow direction turns.
    """
    p = np.asarray(rotor_xy, dtype=float)
    u = np.asarray(flow_dir_xy, dtype=float)
    d = p[None, :, :] - p[:, None, :]  # d[i, j] = p_j - p_i
    ux = u[..., 0][..., None, None]
    uy = u[..., 1][..., None, None]
    return _wake_pair_ufunc(d[..., 0], d[..., 1], ux, uy, radius_m)


@kernel
def _wake_skew_sin2(v_inplane_ms: float, induced_velocity_ms: float, v_axial_ms: float) -> float:
    lam = induced_velocity_ms + v_axial_ms
    vin2 = v_inplane_ms * v_inplane_ms
    if vin2 > 0.0:
        return vin2 / (vin2 + lam * lam)
    return 0.0


wake_skew_sin2 = elementwise(
    _wake_skew_sin2,
    3,
    """sin^2 of a rotor's wake skew angle chi, tan(chi) = V_inplane / (v_i + V_axial).

    0 in hover (the wake goes straight down), towards 1 in fast edgewise flight (the wake
    streams back in the rotor plane); ``v_axial`` > 0 is climb (air entering from above).
    """,
)


@kernel
def wake_inflow(j, induced_velocity_ms, skew_sin2, alignment, strength):
    """Extra inflow (m/s) rotor ``j`` meets in the wakes of the rotors upstream of it.

    ``dv_j = strength * sum_i a_ij sin^2(chi_i) v_i,i`` over the vehicle's rotors (1-D arrays
    ``induced_velocity_ms`` and ``skew_sin2`` of length n, ``alignment`` (n, n) from
    :func:`wake_alignment`), summed in rotor order. A rotor in the far, fully developed wake of
    another would meet twice that rotor's induced velocity (momentum theory), so ``strength``
    is at most 2; in the far-field limit this reproduces Munk's stagger theorem for rotors in
    tandem. The skew factor makes it vanish in hover, where the wakes go straight down.
    Reasoned model: the strength is calibrated on real flights, not taken from a measurement.
    """
    acc = 0.0
    for i in range(induced_velocity_ms.shape[0]):
        acc += alignment[i, j] * (skew_sin2[i] * induced_velocity_ms[i])
    return strength * acc


def _wake_rows(vi, s2, align, strength, out):
    """:func:`wake_inflow` of every rotor of every row (vehicle) of the arrays."""
    for k in range(vi.shape[0]):
        for j in range(vi.shape[1]):
            out[k, j] = wake_inflow(j, vi[k], s2[k], align[k], strength)


def wake_interference_velocity(induced_velocity_ms, skew_sin2, alignment, strength):
    """:func:`wake_inflow` of every rotor, over leading axes: arrays ``(..., n)`` and
    ``(..., n, n)``; returns ``(..., n)``."""
    vi, s2, a = np.broadcast_arrays(
        np.asarray(induced_velocity_ms, dtype=float)[..., None],
        np.asarray(skew_sin2, dtype=float)[..., None],
        np.asarray(alignment, dtype=float),
    )
    shape = vi.shape[:-1]
    n = shape[-1]
    vi = np.array(vi[..., 0], order="C").reshape(-1, n)  # copies: broadcast views are
    s2 = np.array(s2[..., 0], order="C").reshape(-1, n)  # read-only
    a = np.array(a, order="C").reshape(-1, n, n)
    out = np.empty(vi.shape)
    rows = jit.njit(_wake_rows) if jit.use_compiled(vi.size) else _wake_rows
    rows(vi, s2, a, float(strength), out)
    return out.reshape(shape)[()]
