rule adapt:
    input:
        map="results/maps/{variant}/map.csv",
    output:
        "results/adaptation/{variant}/{damage}/seed{seed}.json",
    log:
        "results/logs/adapt/{variant}/{damage}/seed{seed}.log",
    benchmark:
        "results/benchmarks/adapt/{variant}/{damage}/seed{seed}.tsv"
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        settings=settings_params("simulation", "reality_gap", "adaptation"),
        method="mboa",
    script:
        "../scripts/adapt.py"


# One job per method and variant runs every damage and seed: each experiment
# is a single trial (none, map-best) or a short random search, far cheaper
# than starting a process for it.
rule baseline:
    input:
        map="results/maps/{variant}/map.csv",
    output:
        expand(
            "results/baselines/{{method}}/{{variant}}/{damage}/seed{seed}.json",
            damage=DAMAGES,
            seed=SEEDS,
        ),
    log:
        "results/logs/baseline/{method}/{variant}.log",
    benchmark:
        "results/benchmarks/baseline/{method}/{variant}.tsv"
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        settings=settings_params("simulation", "reality_gap", "adaptation"),
        damages=DAMAGES,
        seeds=SEEDS,
    script:
        "../scripts/baseline.py"
