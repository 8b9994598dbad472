# One new point of eq 7's penalty-weight sweep, run alone: eq 7 at 50 units per
# metre (lambda = 50 x 0.4 / 0.6 = 33.3), layered on the robustness study:
#   snakemake --cores all --configfile config/robustness.yaml config/examples/new-point.yaml
# Snakemake merges the files key by key, so the point joins the study's
# scenarios; scenarios_only then runs it alone. Its five original maps are the
# shipped ones (maps/), restored; only its five modified maps are built. Add
# `paper` to scenarios_only to see it beside the metre reading, and the
# study-wide tables (claims.csv, sweep.csv, lambda*) hold those two.
# config/README.md explains every key.
scenarios:
  unit-50:
    fitness: {length_unit: 50}
scenarios_only: [unit-50]
