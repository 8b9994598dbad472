# Defaults for a run on this machine. With the Snakefile at the repository's
# root, Snakemake does not read this profile by itself (it looks for
# profiles/default beside the Snakefile, not in workflow/): pass
#   --workflow-profile workflow/profiles/default
cores: all
rerun-incomplete: true
keep-going: false
printshellcmds: true
show-failed-logs: true
latency-wait: 5
