# The Slurm profile of workflow/profiles/slurm, sized for the tests' one-node
# Slurm of 2 cores and polling far more often, so that short jobs do not wait
# on the poll. Not for real clusters.
executor: slurm
jobs: 10
set-threads:
  build_map: 2
retries: 0
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 1
seconds-between-status-checks: 1
latency-wait: 5
rerun-incomplete: true
keep-going: false
printshellcmds: true
show-failed-logs: true
