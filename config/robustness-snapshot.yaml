# The study behind the committed snapshot (docs/results/): as many map seeds
# as maps/ holds for each reading, and every scenario those maps allow.
# Layered last, after the two paper-scale robustness configs:
#   snakemake --cores all --configfile config/robustness-shared-maps.yaml \
#       config/robustness-units.yaml config/robustness-snapshot.yaml
# It gives every scenario from the shipped maps alone (no map is built).
# It holds the goal config/robustness.yaml names: 5 maps per reading, and 10
# at the metre reading and at s = 24.
map_seeds: 5
# Build nothing: a scenario asking for a map that maps/ does not ship stops the
# run before any job, naming it.
shipped_maps:
  build: false
scenarios:
  # The paper's settings at ten maps per fitness (map seeds 0-9), as in
  # config/robustness.yaml: one of the two points where the claims are
  # decided. The scenarios that share its maps (rho-0.4, cully-gp, gap-x2,
  # damage-kinds) keep the five of seeds 0-4.
  paper:
    map_seeds: 10
  # Eq 7 in millimetres, as in config/robustness.yaml: five modified maps of
  # its own, the original maps shared.
  unit-mm:
    fitness: {length_unit: mm}
  # Centimetres with the Gaussian process on the raw fitness, as in
  # config/robustness.yaml: the centimetre maps of unit-cm, nothing new.
  unit-cm-raw-gp:
    fitness: {length_unit: cm}
    adaptation: {gp_units: fitness}
  # Eq 7 in decimetres (lambda 6.67), as in config/robustness.yaml: the
  # sweep's point nearest four-fold, five modified maps of its own.
  unit-dm:
    fitness: {length_unit: dm}
  # The half-decade point between decimetres and centimetres, 31.6 units per
  # metre (lambda 21.1), as in config/robustness.yaml: five modified maps of
  # its own.
  unit-31.6:
    fitness: {length_unit: 31.6}
  # The half-decade point between metres and decimetres, 3.16 units per metre
  # (lambda 2.11), as in config/robustness.yaml: five modified maps of its
  # own.
  unit-3.16:
    fitness: {length_unit: 3.16}
  # Eq 7 with weights 0.8 / 0.2 in metres (lambda 0.25), as in
  # config/robustness.yaml: five modified maps of its own. Drawn apart from
  # the curve: it differs from the curve's point of that lambda through w_d
  # (0.8, not 0.6).
  weights-0.8-0.2:
    fitness: {w_distance: 0.8, w_variance: 0.2}
  # The measured four-fold point, 24 units per metre (lambda 16.0), as in
  # config/robustness.yaml: ten maps of each fitness (map seeds 0-9), where
  # the claims are decided.
  unit-24:
    fitness: {length_unit: 24}
    map_seeds: 10
  # The zero dose, as in config/robustness.yaml: eq 7 without its penalty
  # (0.6 max y, lambda 0), five modified maps of its own.
  no-penalty:
    fitness: {w_variance: 0}
  # The placebo, as in config/robustness.yaml: the original maps of map
  # seeds 0-4 against those of seeds 5-9, through the same experiments,
  # statistics and rules.
  placebo:
    placebo: {map_seed: 5}
