# The robustness study's scenarios at a small scale, complete on its own (it
# does not need config/robustness.yaml). Layered on the main config:
#   snakemake --cores all --configfile config/robustness-quick.yaml
# 3 maps of 25,000 evaluations per variant and point of eq 7, at every point
# (robustness.yaml's ten maps at two points are the paper scale's; 33 distinct
# maps: 6 original, the placebo's three among them, and 27 modified),
# 6 legs x 4 seeds per map; measured time in docs/performance.md. Not
# the paper's scale: its verdict is a preview.
map_seeds: 3
seeds: 4
baselines: [map-best]
map_elites:
  evaluations: 25000
  checkpoint_every: 5000
statistics:
  bootstrap: 2000
scenarios:
  paper: {}
  unit-cm:
    fitness: {length_unit: cm}
  unit-mm:
    fitness: {length_unit: mm}
  unit-dm:
    fitness: {length_unit: dm}
  unit-3.16:
    fitness: {length_unit: 3.16}
  unit-31.6:
    fitness: {length_unit: 31.6}
  unit-24:
    fitness: {length_unit: 24}
  no-penalty:
    fitness: {w_variance: 0}
  placebo:
    placebo: {map_seed: 5}
  unit-cm-raw-gp:
    fitness: {length_unit: cm}
    adaptation: {gp_units: fitness}
  rho-0.4:
    adaptation: {length_scale: 0.4}
  cully-gp:
    adaptation: {length_scale: 0.4, noise: 0.001}
  gap-x2:
    reality_gap: {friction: 0.4, mass: 0.2, gain: 0.2, heading_deg: 10.0}
  weights-0.8-0.2:
    fitness: {w_distance: 0.8, w_variance: 0.2}
  damage-kinds:
    damages: [short-1, short-4, blocked-2-knee, unpowered-5-hip, "leg-1,leg-4"]
