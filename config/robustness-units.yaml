# The readings that decide claim 1, at the paper's scale: eq 7 in metres
# (the paper's settings as the main config reads them) and in centimetres,
# with 5 maps of 300,000 evaluations per variant and reading (15 distinct
# maps: 5 original, stored in metres and shared, 5 modified in m, 5 in cm),
# 6 legs x 10 seeds per map. The same two scenarios as config/robustness.yaml,
# whose maps it shares. Layered on the main config:
#   snakemake --cores all --configfile config/robustness-units.yaml
# With fewer maps shipped, run at the R they reach, e.g. --config map_seeds=2.
map_seeds: 5
baselines: []
shipped_maps:
  restore: true
scenarios:
  paper: {}
  unit-cm:
    fitness: {length_unit: cm}
