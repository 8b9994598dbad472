# A tiny robustness study for the test suite, layered on config/smoke.yaml:
# two map replicates, five scenarios (one of no overrides, one with its own
# maps, one sharing the first's maps, and the first two again with maps
# extracted from a Pareto map per seed), one baseline. Not a result.
map_seeds: 2
baselines: [map-best]
map_elites:
  evaluations: 600
  random_init: 200
adaptation:
  max_trials: 5
  kappa: 0.07
damages: [leg-1]
scenarios:
  base: {}
  unit-cm:
    fitness: {length_unit: cm}
  rho-0.4:
    adaptation: {length_scale: 0.4}
    seeds: 3
  base-pareto:
    maps: {source: pareto}
  unit-cm-pareto:
    fitness: {length_unit: cm}
    maps: {source: pareto}
# One of its maps is shipped (tests/data/shipped-maps, made by `ite ship-map`):
# the study restores it instead of building it.
shipped_maps:
  restore: true
  folder: tests/data/shipped-maps
