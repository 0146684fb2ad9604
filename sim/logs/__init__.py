"""Bring your own logs: flight logs of any PX4 or ArduPilot multirotor -> one tidy schema ->
cleaning -> phases -> the Experiment 1 calibration -> a platform file the planner uses.

Layers (each imports only from the ones before it):

- data: :mod:`~sim.logs.schema` (the tidy schema, :class:`~sim.logs.schema.FlightLog`),
  the adapters :mod:`~sim.logs.dataflash` (ArduPilot ``.BIN`` / ``.log``, pymavlink's
  DFReader), :mod:`~sim.logs.ulog` (PX4 ``.ulg``, pyulog), :mod:`~sim.logs.tlog` (MAVLink
  telemetry ``.tlog``, pymavlink), :mod:`~sim.logs.rodrigues` (the M100 data set: Experiment 1
  reads its flights through it), :mod:`~sim.logs.assemble` (per-message streams -> one time
  base), :func:`~sim.logs.read.read_log` (format detection), :mod:`~sim.logs.clean` (the named
  cleaning rules);
- product: :mod:`~sim.logs.calibrate` (phases, states, identifiability, grouped k-fold,
  the platform file), :mod:`~sim.logs.report` (HTML report and plots), :mod:`~sim.logs.cli`
  (``uav-energy calibrate``).

pyulog and pymavlink are imported inside the adapters only, so the planner starts without them.
"""
