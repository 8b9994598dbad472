# The part of the robustness study a 2-core machine runs in about two hours,
# at the paper's scale: 2 maps of 300,000 evaluations per variant (map seeds
# 0 and 1; seed 0's are the main config's maps, built once for both) and the
# scenarios that need no maps beyond the paper's. Layered on the main config:
#   snakemake --cores all --configfile config/robustness-shared-maps.yaml
# config/robustness.yaml is the whole study (25 maps). Shipped maps (maps/)
# are restored instead of built.
map_seeds: 2
shipped_maps:
  restore: true
scenarios:
  paper: {}
  rho-0.4:
    adaptation: {length_scale: 0.4}
  cully-gp:
    adaptation: {length_scale: 0.4, noise: 0.001}
  gap-x2:
    reality_gap: {friction: 0.4, mass: 0.2, gain: 0.2, heading_deg: 10.0}
  damage-kinds:
    damages: [short-1, short-4, blocked-2-knee, unpowered-5-hip, "leg-1,leg-4"]
