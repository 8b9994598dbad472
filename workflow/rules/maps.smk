# One job per distinct map (ite.study.design names them): a map shared by several
# scenarios or replicates is built once.
rule build_map:
    output:
        map="results/maps/{variant}{suffix}/map.csv",
        progress="results/maps/{variant}{suffix}/log.csv",
    log:
        "results/logs/build_map/{variant}{suffix}.log",
    benchmark:
        "results/benchmarks/build_map/{variant}{suffix}.tsv"
    wildcard_constraints:
        # A Pareto map (maps: {source: pareto}) is built by the same job.
        variant="original|modified|pareto",
    conda:
        "../envs/ite.yaml"
    # Locally Snakemake caps this at --cores; a cluster profile sets it
    # (--set-threads build_map=N). The map is the same whatever the threads.
    threads: 256
    resources:
        runtime=map_runtime,
        mem_mb=map_mem_mb,
    params:
        settings=lambda wildcards: map_spec(wildcards).sections,
        seed=lambda wildcards: map_spec(wildcards).seed,
    script:
        "../scripts/build_map.py"


# With shipped_maps.restore, a map the project ships (whole identity equal,
# archives checked when the workflow starts) is restored in place of a build.
if SHIPPED:

    ruleorder: restore_map > build_map

    rule restore_map:
        input:
            unpack(shipped_files),
        output:
            map="results/maps/{shipped}/map.csv",
            progress="results/maps/{shipped}/log.csv",
        log:
            "results/logs/restore_map/{shipped}.log",
        wildcard_constraints:
            shipped="|".join(re.escape(name) for name in SHIPPED),
        localrule: True
        conda:
            "../envs/ite.yaml"
        threads: 1
        params:
            folder=shipped_folder(),
            shipped=lambda wildcards: SHIPPED[wildcards.shipped].name,
        script:
            "../scripts/restore_map.py"


# With maps: {source: pareto}, a study's maps are taken out of its Pareto maps
# (seconds each) instead of built.
if EXTRACTED:

    ruleorder: extract_map > build_map

    rule extract_map:
        input:
            unpack(pareto_files),
        output:
            map="results/maps/{extracted}/map.csv",
            progress="results/maps/{extracted}/log.csv",
        log:
            "results/logs/extract_map/{extracted}.log",
        wildcard_constraints:
            extracted="|".join(re.escape(name) for name in EXTRACTED),
        localrule: True
        conda:
            "../envs/ite.yaml"
        threads: 1
        params:
            variant=lambda wildcards: EXTRACTED[wildcards.extracted].variant,
            fitness=lambda wildcards: EXTRACTED[wildcards.extracted]
            .identity.fitness_settings()
            .as_dict(),
        script:
            "../scripts/extract_map.py"
