"""Physics of a multirotor, one effect per function, array-first.

- :mod:`sim.physics.constants`   physical constants and unit factors, defined once
- :mod:`sim.physics.atmosphere`  moist-air density, ISA pressure, wind and Dryden turbulence
- :mod:`sim.physics.aero`        rotor inflow (Glauert + vortex-ring), induced/profile power,
  parasite drag, H-force
- :mod:`sim.physics.powertrain`  motor and ESC losses
- :mod:`sim.physics.battery`     Thevenin LiPo battery
- :mod:`sim.physics.power_chain` rotors -> motors -> ESCs -> battery (closed loop) and the
  quasi-steady level-flight trim built from the same functions
- :mod:`sim.physics.jit`         the scalar kernels' two runs: interpreted (a planner answer
  imports no numba) or compiled (large arrays, the closed loop), the same bits

Every formula accepts numpy arrays of any shape (broadcasting) as well as floats, so one
function serves the closed loop (one vehicle's rotors, compiled), the quasi-steady trim and the
calibration fit (all measured states at once).
"""
