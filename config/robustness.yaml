# The robustness study at the paper's scale: would another map seed, another
# reading of the paper's open choices or a larger reality gap change the
# verdict? Layered on the main config:
#   snakemake --cores all --configfile config/robustness.yaml
# 5 maps per variant and point of eq 7, and 10 where the claims are decided
# (the metre reading and s = 24): 65 distinct maps of 300,000 evaluations
# (10 original maps, stored in metres and read in every unit; 10 modified
# maps in metres and 10 at s = 24; 5 for each of the other points: dm, cm,
# mm, 3.16 and 31.6 units per metre, weights 0.8 / 0.2 and no penalty),
# 6 legs x 10 seeds per map. docs/performance.md has the build times.
# The maps the project ships in maps/ are restored instead of built
# (maps/README.md lists them). Results: results/scenarios/{name}/ and
# results/robustness/. config/README.md explains every key.
map_seeds: 5
shipped_maps:
  restore: true
scenarios:
  # The paper's settings as the main config reads them, at ten maps per
  # fitness (map seeds 0-9): one of the two points where the claims are
  # decided.
  paper:
    map_seeds: 10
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
  # The measured four-fold point: 24 units per metre (lambda 16.0, where the
  # sweep's interpolation put a ratio of 4), at ten maps per fitness.
  unit-24:
    fitness: {length_unit: 24}
    map_seeds: 10
  # The zero dose: eq 7 without its penalty (0.6 max y, lambda 0). The
  # original fitness is y at 5 s, not max y, so this separates the switch
  # from y_T to max y from the penalty itself.
  no-penalty:
    fitness: {w_variance: 0}
  # The placebo: the original fitness against itself, the original maps of
  # seeds 0-4 against those of seeds 5-9 through the same experiments and
  # rules. There is no true difference; it shows what the rules say then.
  placebo:
    placebo: {map_seed: 5}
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
