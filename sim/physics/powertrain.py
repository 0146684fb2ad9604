"""Motor and ESC losses: shaft power -> motor electrical input -> ESC input.

Motor: a brushless DC motor with speed constant Kv, winding resistance R and no-load current I0
(the standard first-order DC-motor model, e.g. Drela, "First-order DC electric motor model",
MIT 2007):

    Q = P_shaft / Omega,   I = Q * Kv_si + I0,   V = I R + Omega / Kv_si,   P_in = V I,

with Kv_si in (rad/s)/V (its inverse is the torque constant in N m/A). Copper loss I^2 R and the
no-load loss I0 V_emf are therefore explicit. The ESC is a constant efficiency (a stated,
engineering-estimate value per platform). Regeneration is not modelled: a rotor that would
deliver power (windmilling, P_shaft < 0) draws only its no-load power.

Array-first: shaft power and rotor speed may be floats or arrays of any (broadcast) shape.
"""

from __future__ import annotations

import numpy as np

from sim.physics.jit import kernel
from sim.vehicle.spec import MotorSpec

__all__ = ["esc_input_power", "motor_input", "motor_input_power"]


@kernel
def motor_input(shaft_power_w, omega_rad_s, kv_si, resistance_ohm, i0_a):
    """Motor electrical (power W, current A, voltage V) for a shaft power at a rotor speed.

    Zeros where the rotor is stopped (``omega_rad_s <= 0``). Negative shaft power is clipped to
    0 (no regeneration). (The guard is a product with the comparison, so that the same code runs
    on arrays and, compiled, on floats: ``sim.physics.jit``.)
    """
    turning = omega_rad_s > 0.0
    omega = np.maximum(omega_rad_s, 1e-300)
    current = (np.maximum(shaft_power_w, 0.0) * turning / omega * kv_si + i0_a) * turning
    voltage = (current * resistance_ohm + omega_rad_s * (1.0 / kv_si)) * turning
    return voltage * current, current, voltage


def motor_input_power(shaft_power_w, omega_rad_s, motor: MotorSpec):
    """Motor electrical input power (W) for ``motor`` (see :func:`motor_input`)."""
    return motor_input(
        shaft_power_w, omega_rad_s, motor.kv_si, motor.resistance_ohm, motor.no_load_current_a
    )[0]


@kernel
def esc_input_power(motor_power_w, esc_efficiency):
    """ESC input power (W) = motor input power / ESC efficiency (as a product by 1/eta)."""
    if not 0.0 < esc_efficiency <= 1.0:
        raise ValueError("esc_efficiency must be in (0, 1]")
    return motor_power_w * (1.0 / esc_efficiency)
