# Modified IT&E replication: maps, adaptation to damage, statistics, figures.
# Run from the repository root:  snakemake --cores all
# The rules live in workflow/rules; this file names the final targets only.

from snakemake.utils import min_version

min_version("9.0")


configfile: os.path.join(workflow.basedir, "config", "config.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/maps.smk"
include: "workflow/rules/adaptation.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/robustness.smk"
include: "workflow/rules/videos.smk"


rule all:
    default_target: True
    input:
        final_targets(),
    localrule: True
