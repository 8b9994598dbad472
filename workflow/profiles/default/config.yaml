# Defaults for every run from the repository root (Snakemake reads
# workflow/profiles/default automatically).
cores: all
rerun-incomplete: true
keep-going: false
printshellcmds: true
show-failed-logs: true
latency-wait: 5
