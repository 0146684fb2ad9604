"""uav-energy simulation library.

Layers (lowest first; each imports only from the layers above it in this list):

- ``sim.physics``      constants, atmosphere, aerodynamics, powertrain, battery, power chain
  (one effect per function, array-first)
- ``sim.vehicle``      platform specifications (``sim/vehicle/platforms/*.yaml``) and the MJCF
  builder
- ``sim.flight``       controller, missions and trajectory builders, the closed-loop runner,
  ``ExitStatus``
- ``sim.models``       energy models other than the simulator: the paper's Eqs. (3)-(9) and the
  five published peer models
- ``sim.data``         the Rodrigues et al. (2021) DJI Matrice 100 dataset
- ``sim.analysis``     statistics (MAPE, bootstrap, t-tests, TOST, spline optima), cross-validation
- ``sim.experiments``  Experiment 1 (``exp1``) and Experiments 2-3 (``exp23``)
- ``sim.planner``      the mission-planning API behind the ``uav-energy`` command (``sim.cli``)
- ``sim.reporting``    the report

Shared small modules: ``sim.phases`` (phase names), ``sim.io`` (atomic files),
``sim.plot_style`` (figure style), ``sim.parallel`` (the process pool), ``sim.bench``.
"""

__version__ = "0.1.0"
