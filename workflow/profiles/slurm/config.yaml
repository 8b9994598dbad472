# Run the workflow on a Slurm cluster through snakemake-executor-plugin-slurm
# (pip install -e '.[slurm]'), from a login node, on a shared file system:
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/robustness.yaml
# It names no partition or account: the cluster's defaults apply. Add yours
# on the command line or in a profile of your own layered after this one
# (docs/cluster.md):
#   --default-resources slurm_partition=NAME slurm_account=NAME
executor: slurm
# At most this many jobs queued or running at once.
jobs: 100
# Map jobs take this many cores each, and use exactly these; the map does
# not depend on it. One map per 32-core node: change to the nodes you have.
set-threads:
  build_map: 32
# Summaries, statistics and figures run on the login node (localrule: True
# in the rules); everything else is a Slurm job sized by its rule's
# resources (runtime, mem_mb), scaled by the attempt when retried.
retries: 2
# Without accounting (slurmdbd), sacct knows no job: squeue works, if the
# cluster keeps finished jobs visible long enough (MinJobAge). Where
# accounting exists, sacct is the more reliable choice.
slurm-status-command: squeue
# Files written on a compute node may show up late on the login node.
latency-wait: 60
# As the default profile, where they still apply.
rerun-incomplete: true
keep-going: false
printshellcmds: true
show-failed-logs: true
