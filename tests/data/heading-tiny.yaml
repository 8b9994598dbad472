# Layered on config/smoke.yaml and docs/examples/heading.yaml by
# tests/study/test_user_fitness_study.py: two map replicates, one damage,
# small maps, few trials and no baselines. Not a result.
map_seeds: 2
damages: [leg-1]
map_elites:
  evaluations: 600
  random_init: 200
adaptation:
  max_trials: 5
baselines: []
