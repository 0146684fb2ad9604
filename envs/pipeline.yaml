# Conda environment for every rule of the pipeline. It must list the same packages and version
# ranges as pyproject.toml ([project] dependencies + the dev extra); tests/test_environment.py checks it.
name: uav-energy
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - mujoco==4.0.1
  - numba>=0.68,<0.69
  - snakemake>=9.27,<9.28
  - pandas>=3.0,<4
  - numpy>=2.0,<3
  - scipy>=1.17,<2
  - statsmodels>=0.15,<0.16
  - matplotlib>=3.11,<4
  - jinja2>=3.1,<4
  - pooch>=1.9,<2
  - pyarrow>=26,<27
  - pyyaml>=6.0,<7
  - jsonschema>=4.26,<5
  - tqdm>=4.70,<5
  - typer>=0.28,<0.29
  - weasyprint>=70,<71
  - pytest>=9.2,<10
  - pytest-xdist>=3.9,<4
  - ruff>=0.17,<0.18
  - pypdf>=7.3,<8
  - check-jsonschema>=0.39,<0.40
  - pip:
      # not on conda-forge as separate packages at these versions; installed from PyPI
      - mujoco-core==4.0.1
      - snakemake-executor-plugin-cluster-generic>=1.0.9,<2
      - snakemake-executor-plugin-slurm>=2.8,<3
      # flight-log adapters (sim/logs), installed from PyPI like the project
      - pyulog>=1.3,<1.4
      - pymavlink>=2.4.50,<2.5
      # the route geodesics (sim/planner/routes.py); pure Python, taken from PyPI like the above
      - geographiclib>=2.1,<3
      - -e ..
