# Figures 1-4, S1 and S2 belong to the base study (results/figures); Figures
# 5-7 to every study, scenarios included ({study}/figures).

from ite.figures import captions as ite_captions


rule figure_robot:
    output:
        png=report(
            "results/figures/fig1_robot.png",
            caption="../report/fig1_robot.rst",
            category="Figures",
        ),
        pdf="results/figures/fig1_robot.pdf",
    log:
        "results/logs/figures/fig1_robot.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        settings=lambda wildcards: PLAN.studies[0].sections("simulation"),
        render=config["figures"]["render"],
    script:
        "../scripts/figure.py"


rule figure_map:
    input:
        maps=first_maps("map.csv"),
    output:
        png=report(
            "results/figures/fig2_map.png",
            caption="../report/fig2_map.rst",
            category="Figures",
        ),
        pdf="results/figures/fig2_map.pdf",
    log:
        "results/logs/figures/fig2_map.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        variants=VARIANTS,
    script:
        "../scripts/figure.py"


# Figures 3 and 4: the paths after each damage of figures.paths.
rule figure_paths:
    input:
        results=lambda wildcards: adaptation_dirs(BASE, [BASE.map_seeds[0]]),
    output:
        png=report(
            "results/figures/fig{number}_paths_{tag}.png",
            caption="../report/fig_paths.rst",
            category="Figures",
        ),
        pdf="results/figures/fig{number}_paths_{tag}.pdf",
    log:
        "results/logs/figures/fig{number}_paths_{tag}.log",
    wildcard_constraints:
        number="[34]",
        tag=DAMAGE_TAG_PATTERN,
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        number=lambda wildcards: int(wildcards.number),
        damage=lambda wildcards: path_figure_damage(wildcards),
        ordinal=lambda wildcards: ("first", "second")[int(wildcards.number) - 3],
        variants=VARIANTS,
        seeds=lambda wildcards: BASE.seeds,
        map_seed=lambda wildcards: BASE.map_seeds[0],
    script:
        "../scripts/figure.py"


# Figures 5-7 of a study in one job: three figures of one table.
rule figures_by_damage:
    input:
        summary="{study}/summary.csv",
    output:
        fig5=report(
            "{study}/figures/fig5_iterations.png",
            caption="../report/fig5_iterations.rst",
            category="Figures",
            subcategory="{study}",
        ),
        fig5_pdf="{study}/figures/fig5_iterations.pdf",
        fig6=report(
            "{study}/figures/fig6_distance.png",
            caption="../report/fig6_distance.rst",
            category="Figures",
            subcategory="{study}",
        ),
        fig6_pdf="{study}/figures/fig6_distance.pdf",
        fig7=report(
            "{study}/figures/fig7_variance.png",
            caption="../report/fig7_variance.rst",
            category="Figures",
            subcategory="{study}",
        ),
        fig7_pdf="{study}/figures/fig7_variance.pdf",
    log:
        "{study}/logs/figures/figures_by_damage.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        unit=lambda wildcards: study_of(wildcards).settings.fitness.length_unit,
        # The captions' words for what the figures rest on; the figures print the same.
        scope=lambda wildcards: ite_captions.map_scope(
            study_of(wildcards).map_seeds,
            study_of(wildcards).settings.fitness.length_unit,
        ),
    script:
        "../scripts/figure.py"


rule figure_map_progress:
    input:
        logs=first_maps("log.csv"),
    output:
        png=report(
            "results/figures/figS1_map_progress.png",
            caption="../report/figS1_map_progress.rst",
            category="Supplementary figures",
        ),
        pdf="results/figures/figS1_map_progress.pdf",
    log:
        "results/logs/figures/figS1_map_progress.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        variants=VARIANTS,
        unit=lambda wildcards: PLAN.studies[0].settings.fitness.length_unit,
    script:
        "../scripts/figure.py"


rule figure_baselines:
    input:
        summary="results/summary.csv",
        baselines="results/baselines.csv",
    output:
        png=report(
            "results/figures/figS2_baselines.png",
            caption="../report/figS2_baselines.rst",
            category="Supplementary figures",
        ),
        pdf="results/figures/figS2_baselines.pdf",
    log:
        "results/logs/figures/figS2_baselines.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    script:
        "../scripts/figure.py"
