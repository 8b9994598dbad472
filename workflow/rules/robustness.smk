# The robustness study (config with scenarios): the claims in every scenario,
# per map replicate, the maps' quality, the sweep of eq 7's penalty weight,
# and Figures S3, S4 and S5.
rule robustness:
    input:
        summaries=expand("{root}/summary.csv", root=[s.root for s in PLAN.studies]),
        statistics=expand("{root}/statistics.csv", root=[s.root for s in PLAN.studies]),
        maps=[spec.path for spec in FITNESS_MAPS.values()],
    output:
        claims=report(
            "results/robustness/claims.csv",
            caption="../report/claims.rst",
            category="Robustness",
        ),
        replicates=report(
            "results/robustness/replicates.csv",
            caption="../report/replicates.rst",
            category="Robustness",
        ),
        damages=report(
            "results/robustness/damages.csv",
            caption="../report/damages.rst",
            category="Robustness",
        ),
        maps=report(
            "results/robustness/maps.csv",
            caption="../report/maps.rst",
            category="Robustness",
        ),
        verdict=report(
            "results/robustness/verdict.md",
            caption="../report/robustness_verdict.rst",
            category="Robustness",
        ),
        sweep=report(
            "results/robustness/sweep.csv",
            caption="../report/sweep.rst",
            category="Robustness",
        ),
        lambda_star=report(
            "results/robustness/lambda_star.csv",
            caption="../report/lambda_star.rst",
            category="Robustness",
        ),
        zero_dose=report(
            "results/robustness/zero_dose.csv",
            caption="../report/zero_dose.rst",
            category="Robustness",
        ),
        sources=report(
            "results/robustness/sources.csv",
            caption="../report/sources.rst",
            category="Robustness",
        ),
        pareto_sweep=report(
            "results/robustness/pareto_sweep.csv",
            caption="../report/pareto_sweep.rst",
            category="Robustness",
        ),
    log:
        "results/logs/robustness.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        scenarios=[s.name for s in PLAN.studies],
        config_scenarios=SCENARIOS_OF_CONFIG,
        placebos=[s.name for s in PLAN.studies if s.placebo],
        map_names=list(FITNESS_MAPS),
        map_studies=[list(spec.studies) for spec in FITNESS_MAPS.values()],
        map_seeds=sorted({spec.seed for spec in FITNESS_MAPS.values()}),
        statistics=config["statistics"],
        points=SWEEP_POINTS,
        source_pairs=SOURCE_PAIRS,
        pareto_points=PARETO_POINTS,
        curve_maps=ite_study.map_source(PLAN.base_config),
        checks=PARETO_CHECKS,
    script:
        "../scripts/robustness.py"


rule figure_map_measures:
    input:
        maps=[spec.path for spec in DEDICATED_MAPS.values()],
    output:
        png=report(
            "results/figures/figS3_map_measures.png",
            caption="../report/figS3_map_measures.rst",
            category="Robustness",
        ),
        pdf="results/figures/figS3_map_measures.pdf",
    log:
        "results/logs/figures/figS3_map_measures.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        # A modified map of other eq 7 weights than the base's is drawn apart.
        base_weights=[PLAN.base.fitness.w_distance, PLAN.base.fitness.w_variance],
    script:
        "../scripts/figure.py"


rule figure_robustness:
    input:
        claims="results/robustness/claims.csv",
        replicates="results/robustness/replicates.csv",
        sweep="results/robustness/sweep.csv",
    output:
        png=report(
            "results/figures/figS4_robustness.png",
            caption="../report/figS4_robustness.rst",
            category="Robustness",
        ),
        pdf="results/figures/figS4_robustness.pdf",
    log:
        "results/logs/figures/figS4_robustness.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        checks=PARETO_CHECKS,
    script:
        "../scripts/figure.py"


rule figure_sweep:
    input:
        sweep="results/robustness/sweep.csv",
        replicates="results/robustness/replicates.csv",
        lambda_star="results/robustness/lambda_star.csv",
        pareto_sweep="results/robustness/pareto_sweep.csv",
    output:
        png=report(
            "results/figures/figS5_sweep.png",
            caption="../report/figS5_sweep.rst",
            category="Robustness",
        ),
        pdf="results/figures/figS5_sweep.pdf",
    log:
        "results/logs/figures/figS5_sweep.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    script:
        "../scripts/figure.py"


# Maps extracted from Pareto maps against the dedicated maps they stand in for (maps: {source:
# pareto} beside a dedicated twin): the maps themselves, then Figure S6 with the adaptation.
rule map_sources:
    input:
        extracted=[PLAN.maps[p["extracted_map"]].path for p in MAP_SOURCE_PAIRS],
        dedicated=[PLAN.maps[p["dedicated_map"]].path for p in MAP_SOURCE_PAIRS],
    output:
        table=report(
            "results/robustness/map_sources.csv",
            caption="../report/map_sources.rst",
            category="Robustness",
        ),
    log:
        "results/logs/map_sources.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        labels=MAP_SOURCE_PAIRS,
    script:
        "../scripts/map_sources.py"


rule figure_sources:
    input:
        sources="results/robustness/sources.csv",
        map_sources="results/robustness/map_sources.csv",
        pareto_sweep="results/robustness/pareto_sweep.csv",
    output:
        png=report(
            "results/figures/figS6_sources.png",
            caption="../report/figS6_sources.rst",
            category="Robustness",
        ),
        pdf="results/figures/figS6_sources.pdf",
    log:
        "results/logs/figures/figS6_sources.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    script:
        "../scripts/figure.py"
