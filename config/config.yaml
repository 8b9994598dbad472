# Paper-scale study: the main job. Every key is explained in config/README.md.
# Layer changes on top with --configfile (Snakemake merges the files).

variants: [original, modified]
damages: [leg-1, leg-2, leg-3, leg-4, leg-5, leg-6]
seeds: 10
baselines: [none, map-best, random-map]
map_seed: 0
map_seeds: 1
# Where the maps come from: dedicated (one MAP-Elites map per fitness and map
# seed) or pareto (one Pareto map per map seed; each fitness's map extracted).
maps:
  source: dedicated
# name -> partial config; when set, the study is the scenarios (see
# config/robustness.yaml and config/README.md).
scenarios: {}
# Run some of the scenarios alone: a list, or names separated by commas
# (--config scenarios_only=unit-cm,unit-24); empty runs them all.
scenarios_only:

simulation:
  timestep: 0.01
  duration: 5.0
  layout: "36"
  backend: mujoco

reality_gap:
  friction: 0.2
  mass: 0.1
  gain: 0.1
  heading_deg: 5.0

fitness:
  w_distance: 0.6
  w_variance: 0.4
  length_unit: m

map_elites:
  evaluations: 300000
  random_init: 1000
  batch_size: 256
  checkpoint_every: 10000
  null_performance: empty
  qd_offset: -1.0

adaptation:
  max_trials: 30
  stop_ratio: 0.9
  length_scale: 0.1
  kappa: 0.05
  noise: 0.01
  fall_performance: 0.0
  gp_units: metres

statistics:
  alpha: 0.05
  bootstrap: 10000
  seed: 0
  map_interval: t-welch

# Off here, so that this config rebuilds every map from scratch; the
# robustness configs restore the maps the project ships in maps/.
shipped_maps:
  restore: false
  build: true
  folder: maps

figures:
  paths: [leg-1, leg-3]
  render: true
  video_seed: 0
