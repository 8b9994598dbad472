# Conda environment for `snakemake --use-conda`. Not exercised in CI here: CI
# and the README install the package into a virtual environment instead.
# The dependencies match pyproject.toml; the package itself is installed from
# the repository (the path is relative to this file's directory).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - numpy>=1.26,<3
  - scipy>=1.11,<2
  - pandas>=2.1,<4
  - matplotlib-base>=3.8,<4
  - tqdm>=4.66,<5
  - pyyaml>=6.0,<7
  - pip:
      - mujoco>=4.0,<5
      - ribs>=0.12,<0.13
      - -e ../..
