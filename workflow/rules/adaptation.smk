# One job per study, map replicate and variant runs every damage and seed of
# M-BOA; one job per method does the same for a baseline. An experiment takes
# a fraction of a second, far less than starting a process for it, and a
# killed job reruns whole in seconds.
rule adapt:
    input:
        map=experiment_map,
    output:
        directory("{study}/adaptation/{replicate}{variant}"),
    log:
        "{study}/logs/adapt/{replicate}{variant}.log",
    benchmark:
        "{study}/benchmarks/adapt/{replicate}{variant}.tsv"
    conda:
        "../envs/ite.yaml"
    threads: 1
    resources:
        runtime=experiments_runtime,
        mem_mb=experiments_mem_mb,
    params:
        settings=lambda wildcards: study_of(wildcards).sections(
            "simulation", "reality_gap", "fitness", "adaptation"
        ),
        damages=lambda wildcards: study_of(wildcards).damages,
        seeds=lambda wildcards: study_of(wildcards).seeds,
        method="mboa",
    script:
        "../scripts/experiments.py"


rule baseline:
    input:
        map=experiment_map,
    output:
        directory("{study}/baselines/{replicate}{method}/{variant}"),
    log:
        "{study}/logs/baseline/{replicate}{method}/{variant}.log",
    benchmark:
        "{study}/benchmarks/baseline/{replicate}{method}/{variant}.tsv"
    conda:
        "../envs/ite.yaml"
    threads: 1
    resources:
        runtime=experiments_runtime,
        mem_mb=experiments_mem_mb,
    params:
        settings=lambda wildcards: study_of(wildcards).sections(
            "simulation", "reality_gap", "fitness", "adaptation"
        ),
        damages=lambda wildcards: study_of(wildcards).damages,
        seeds=lambda wildcards: study_of(wildcards).seeds,
        method=lambda wildcards: wildcards.method,
    script:
        "../scripts/experiments.py"
