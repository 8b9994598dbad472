# The map seeds behind the committed snapshot (docs/results/): as many as
# maps/ holds for each reading. Layered last, after the two paper-scale
# robustness configs:
#   snakemake --cores all --configfile config/robustness-shared-maps.yaml \
#       config/robustness-units.yaml config/robustness-snapshot.yaml
# It gives every scenario from the shipped maps alone (no map is built).
# Raised as more maps are shipped; config/robustness-units.yaml names the
# goal, 5 per reading.
map_seeds: 5
scenarios:
  unit-cm:
    map_seeds: 3
