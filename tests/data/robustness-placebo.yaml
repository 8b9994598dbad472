# A tiny placebo for the test suite, layered on config/smoke.yaml: the
# original fitness against itself, original maps of seeds 0-1 against those of
# seeds 2-3. Not a result.
map_seeds: 2
seeds: 2
baselines: [map-best]
map_elites:
  evaluations: 600
  random_init: 200
adaptation:
  max_trials: 5
damages: [leg-1]
scenarios:
  placebo:
    placebo: {map_seed: 2}
