rule build_map:
    output:
        map="results/maps/{variant}/map.csv",
        progress="results/maps/{variant}/log.csv",
    log:
        "results/logs/build_map/{variant}.log",
    benchmark:
        "results/benchmarks/build_map/{variant}.tsv"
    conda:
        "../envs/ite.yaml"
    # Snakemake caps this at --cores; the map is the same whatever the thread count.
    threads: 256
    params:
        settings=map_params(),
        seed=config["map_seed"],
    script:
        "../scripts/build_map.py"
