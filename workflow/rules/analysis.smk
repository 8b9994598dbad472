rule summarize:
    input:
        lambda wildcards: adaptation_dirs(study_of(wildcards)),
    output:
        report(
            "{study}/summary.csv",
            caption="../report/summary.rst",
            category="Tables",
            subcategory="{study}",
        ),
    log:
        "{study}/logs/summarize.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        files=lambda wildcards, input: result_files(study_of(wildcards), input),
        arms=lambda wildcards, input: arm_labels(study_of(wildcards), input),
        placebo=lambda wildcards: study_of(wildcards).placebo,
    script:
        "../scripts/summarize.py"


rule summarize_baselines:
    input:
        lambda wildcards: baseline_dirs(study_of(wildcards)),
    output:
        report(
            "{study}/baselines.csv",
            caption="../report/baselines.rst",
            category="Tables",
            subcategory="{study}",
        ),
    log:
        "{study}/logs/summarize_baselines.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        files=lambda wildcards, input: result_files(study_of(wildcards), input),
        arms=lambda wildcards, input: arm_labels(study_of(wildcards), input),
        placebo=lambda wildcards: study_of(wildcards).placebo,
    script:
        "../scripts/summarize.py"


rule statistics:
    input:
        summary="{study}/summary.csv",
    output:
        statistics=report(
            "{study}/statistics.csv",
            caption="../report/statistics.rst",
            category="Tables",
            subcategory="{study}",
        ),
        verdict=report(
            "{study}/verdict.md",
            caption="../report/verdict.rst",
            category="Verdict",
            subcategory="{study}",
        ),
    log:
        "{study}/logs/statistics.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        statistics=config["statistics"],
        map_evaluations=lambda wildcards: study_of(
            wildcards
        ).settings.map_elites.evaluations,
    script:
        "../scripts/statistics.py"
