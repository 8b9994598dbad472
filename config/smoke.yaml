# CI smoke run: the same rules on a tiny study (well under 3 minutes on 2
# cores). Not a result: the maps are far too small to say anything.
#   snakemake --configfile config/smoke.yaml
damages: [leg-1, leg-3]
seeds: 2
map_elites:
  evaluations: 2500
  random_init: 500
  checkpoint_every: 1000
adaptation:
  max_trials: 8
statistics:
  bootstrap: 200
figures:
  render: false
