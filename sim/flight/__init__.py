"""Flying a mission in closed loop.

- :mod:`sim.flight.control`  PX4-like cascaded controller and mixer
- :mod:`sim.flight.trajectory`  segments, the public TrajectoryBuilder, set-point sampling
- :mod:`sim.flight.mission`  straight, hover and waypoint missions
- :mod:`sim.flight.status`   :class:`ExitStatus`, how a flight ended
- :mod:`sim.flight.result`   SimConfig, Result, the log columns, Eq. (1)
- :mod:`sim.flight.runner`   public API: simulate, simulate_batch (lockstep), simulate_many, Job
- :mod:`sim.flight.lockstep` the loop: K flights in lockstep (MuJoCo + controller + aerodynamics
  + power chain)
"""
