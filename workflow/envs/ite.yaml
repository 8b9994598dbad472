# Conda environment for `snakemake --use-conda`. Never exercised here: CI and
# the README install the package into a virtual environment instead, and
# .snakemake-workflow-catalog.yml does not claim conda deployment (conda: false).
# The dependencies match pyproject.toml's (Snakemake aside: it runs the jobs,
# not in them); the package itself is installed from
# the repository (the path is relative to this file's directory).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - numpy>=1.26,<3
  - scipy>=1.11,<2
  - pandas>=2.1,<4
  - matplotlib-base>=3.8,<4
  - tqdm>=4.66,<5
  - pyyaml>=6.0,<7
  - pygments>=2.15,<3
  - imageio>=2.31,<3
  - pillow>=10.1
  - pip
  - pip:
      - mujoco==4.0.1
      - ribs>=0.12,<0.13
      # Its wheel ships the ffmpeg the videos are encoded with.
      - imageio-ffmpeg>=0.5,<1
      - -e ../..
