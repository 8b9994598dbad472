# Quick look: every output of the paper-scale study at a small scale
# (9 min 42 s measured on 2 cores). Layer it on the main config:
#   snakemake --configfile config/quick.yaml
seeds: 5
map_elites:
  evaluations: 60000
  checkpoint_every: 10000
statistics:
  bootstrap: 2000
