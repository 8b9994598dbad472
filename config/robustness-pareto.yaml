# The Pareto maps' check and curve (one Pareto map per map seed serves every
# weight), layered last, after the snapshot's robustness configs:
#   snakemake --cores all --configfile config/robustness-shared-maps.yaml \
#       config/robustness-units.yaml config/robustness-snapshot.yaml \
#       config/robustness-pareto.yaml
# Every scenario here takes its maps from the Pareto maps of map seeds 0-4
# (ite build-map --fitness pareto; maps/README.md lists those shipped), so
# it builds nothing but those five and extracts the rest in seconds.
# - Twins: each point of the sweep again from extracted maps. Each is set
#   beside its dedicated twin over their common map seeds (sources.csv:
#   extracted / dedicated, as good / worse / better / undecided).
# - The curve: eq 7 at 21 values of lambda, 10^(k/5) for k = -5..15 (0.1 to
#   1000), with w_d 0.6 kept (length_unit s = 1.5 lambda). With the twins
#   and the zero dose these make pareto_sweep.csv, its lambda* and Figure
#   S5's purple line.
# The snapshot's own maps: config/robustness-snapshot.yaml.
scenarios:
  # The twins, named after the dedicated scenario they mirror.
  paper-pareto:
    map_seeds: 5
    maps: {source: pareto}
  unit-3.16-pareto:
    fitness: {length_unit: 3.16}
    map_seeds: 5
    maps: {source: pareto}
  unit-dm-pareto:
    fitness: {length_unit: dm}
    map_seeds: 5
    maps: {source: pareto}
  unit-24-pareto:
    fitness: {length_unit: 24}
    map_seeds: 5
    maps: {source: pareto}
  unit-31.6-pareto:
    fitness: {length_unit: 31.6}
    map_seeds: 5
    maps: {source: pareto}
  unit-cm-pareto:
    fitness: {length_unit: cm}
    map_seeds: 5
    maps: {source: pareto}
  unit-mm-pareto:
    fitness: {length_unit: mm}
    map_seeds: 5
    maps: {source: pareto}
  weights-0.8-0.2-pareto:
    fitness: {w_distance: 0.8, w_variance: 0.2}
    map_seeds: 5
    maps: {source: pareto}
  no-penalty-pareto:
    fitness: {w_variance: 0}
    map_seeds: 5
    maps: {source: pareto}
  # The curve between the points.
  pareto-lambda-0.100:
    fitness: {length_unit: 0.15}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-0.158:
    fitness: {length_unit: 0.237734}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-0.251:
    fitness: {length_unit: 0.376783}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-0.398:
    fitness: {length_unit: 0.597161}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-0.631:
    fitness: {length_unit: 0.946436}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-1.00:
    fitness: {length_unit: 1.5}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-1.58:
    fitness: {length_unit: 2.37734}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-2.51:
    fitness: {length_unit: 3.76783}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-3.98:
    fitness: {length_unit: 5.97161}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-6.31:
    fitness: {length_unit: 9.46436}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-10.0:
    fitness: {length_unit: 15}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-15.8:
    fitness: {length_unit: 23.7734}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-25.1:
    fitness: {length_unit: 37.6783}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-39.8:
    fitness: {length_unit: 59.7161}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-63.1:
    fitness: {length_unit: 94.6436}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-100:
    fitness: {length_unit: 150}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-158:
    fitness: {length_unit: 237.734}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-251:
    fitness: {length_unit: 376.783}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-398:
    fitness: {length_unit: 597.161}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-631:
    fitness: {length_unit: 946.436}
    map_seeds: 5
    maps: {source: pareto}
  pareto-lambda-1000:
    fitness: {length_unit: 1500}
    map_seeds: 5
    maps: {source: pareto}
