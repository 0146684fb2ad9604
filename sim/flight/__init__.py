"""Flying a mission in closed loop.

- :mod:`sim.flight.control`  the controller interface and the PX4-like cascade and mixer
- :mod:`sim.flight.kernels`  the compiled kernels, by name: the cascade, the mixer, one control
  step of a vehicle
- :mod:`sim.flight.trajectory`  segments, the public TrajectoryBuilder, set-point sampling
- :mod:`sim.flight.mission`  straight, hover and waypoint missions
- :mod:`sim.flight.status`   :class:`ExitStatus`, how a flight ended
- :mod:`sim.flight.result`   SimConfig, Result, the log columns, Eq. (1)
- :mod:`sim.flight.runner`   public API: simulate, simulate_batch (lockstep), simulate_many, Job
- :mod:`sim.flight.lockstep` the loop: K flights in lockstep (MuJoCo's batch + one compiled
  step per control step)
"""
