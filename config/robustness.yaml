# The robustness study at the paper's scale: would another map seed, another
# reading of the paper's open choices or a larger reality gap change the
# verdict? Layered on the main config:
#   snakemake --cores all --configfile config/robustness.yaml
# 5 maps per variant and point of eq 7: 40 distinct maps of 300,000
# evaluations (5 original maps, stored in metres and read in every unit, and
# 5 modified maps for each of the 7 points: m, dm, cm, mm, 3.16 and 31.6
# units per metre, and weights 0.8 / 0.2; 20-40 minutes each on 2 cores,
# so about 13-27 hours to build them all), 6 legs x 10 seeds per map.
# The maps the project ships in maps/ are restored instead of built
# (maps/README.md lists them). Results: results/scenarios/{name}/ and
# results/robustness/. config/README.md explains every key.
map_seeds: 5
shipped_maps:
  restore: true
scenarios:
  # The paper's settings as the main config reads them.
  paper: {}
  # Eq 7 in centimetres and millimetres: the 0.4 mean x^2 penalty weighs 100
  # and 1,000 times more against 0.6 max y than in metres. The GP keeps
  # seeing metres (adaptation.gp_units), so only the fitness's shape changes.
  unit-cm:
    fitness: {length_unit: cm}
  unit-mm:
    fitness: {length_unit: mm}
  # The sweep of eq 7's penalty weight lambda = s w_v / w_d (s units per
  # metre): with w_d = 0.6 kept, moving the unit moves lambda alone, and
  # M-BOA sees the same scale at every point. Decimetres (lambda 6.67) and
  # the half-decade points s = 3.16 and 31.6 (lambda 2.11 and 21.1) lie
  # between the named units.
  unit-dm:
    fitness: {length_unit: dm}
  unit-3.16:
    fitness: {length_unit: 3.16}
  unit-31.6:
    fitness: {length_unit: 31.6}
  # Centimetres with the GP on the raw fitness: noise 0.01, kappa and the
  # signal variance of 1 then mean 100 times less.
  unit-cm-raw-gp:
    fitness: {length_unit: cm}
    adaptation: {gp_units: fitness}
  # The original IT&E's kernel length scale, and its whole GP.
  rho-0.4:
    adaptation: {length_scale: 0.4}
  cully-gp:
    adaptation: {length_scale: 0.4, noise: 0.001}
  # Every range of the reality gap doubled.
  gap-x2:
    reality_gap: {friction: 0.4, mass: 0.2, gain: 0.2, heading_deg: 10.0}
  # Eq 7 with other weights.
  weights-0.8-0.2:
    fitness: {w_distance: 0.8, w_variance: 0.2}
  # The paper's maps against other damages than a lost leg.
  damage-kinds:
    damages: [short-1, short-4, blocked-2-knee, unpowered-5-hip, "leg-1,leg-4"]
