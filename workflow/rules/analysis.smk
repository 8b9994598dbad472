rule summarize:
    input:
        adaptation_results(),
    output:
        report(
            "results/summary.csv",
            caption="../report/summary.rst",
            category="Tables",
        ),
    log:
        "results/logs/summarize.log",
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        variants=VARIANTS,
        damages=DAMAGES,
        seeds=SEEDS,
    script:
        "../scripts/summarize.py"


rule summarize_baselines:
    input:
        baseline_results(),
    output:
        report(
            "results/baselines.csv",
            caption="../report/baselines.rst",
            category="Tables",
        ),
    log:
        "results/logs/summarize_baselines.log",
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        methods=BASELINES,
        variants=VARIANTS,
        damages=DAMAGES,
        seeds=SEEDS,
    script:
        "../scripts/summarize.py"


rule statistics:
    input:
        summary="results/summary.csv",
    output:
        statistics=report(
            "results/statistics.csv",
            caption="../report/statistics.rst",
            category="Tables",
        ),
        verdict=report(
            "results/verdict.md",
            caption="../report/verdict.rst",
            category="Verdict",
        ),
    log:
        "results/logs/statistics.log",
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        statistics=config["statistics"],
        map_evaluations=config["map_elites"]["evaluations"],
    script:
        "../scripts/statistics.py"
