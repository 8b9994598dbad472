# The base study behind the committed snapshot (docs/results/): the main
# config with the maps the project ships restored instead of built, so that
# the snapshot reruns from the repository alone on any machine (a map rebuilt
# on another kind of CPU can differ in its last bits). Layered on the main
# config:
#   snakemake --cores all --configfile config/snapshot-main.yaml
# docs/results/SNAPSHOT.md gives the whole sequence of commands.
shipped_maps:
  restore: true
