# docs/extending.md's example: the smoke study with a scenario whose modified
# arm is scored by docs/examples/heading.py instead of eq 7.
#   snakemake --cores 2 --configfile config/smoke.yaml docs/examples/heading.yaml
# (from the repository root: the function's path is read relative to the
# working directory). Two maps per fitness, the fewest a map-level verdict
# needs. Not a result: the smoke maps are far too small.
map_seeds: 2
scenarios:
  base: {}
  heading:
    fitness:
      function: docs/examples/heading.py:heading_penalty
      params: {weight: 0.5}
      version: "1"
