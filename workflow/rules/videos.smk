# Videos of the base study (figures.render): for each damage of Figures 3
# and 4, the original map's answer beside the modified map's for one seed
# (figures.video_seed); and the intact robot's tripod. Each MP4 comes with an
# HTML page that plays it in the report.


rule video_paths:
    input:
        results=adaptation_dirs(BASE, [BASE.map_seeds[0]]) if BASE else [],
    output:
        video="results/videos/{tag}.mp4",
        page=report(
            "results/videos/{tag}.html",
            caption="../report/video_paths.rst",
            category="Videos",
        ),
    log:
        "results/logs/videos/{tag}.log",
    wildcard_constraints:
        tag="|".join(VIDEO_TAGS) or "no-video",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        damage=lambda wildcards: VIDEO_TAGS[wildcards.tag],
        seed=config["figures"]["video_seed"],
        variants=VARIANTS,
    script:
        "../scripts/video.py"


rule video_tripod:
    output:
        video="results/videos/intact_tripod.mp4",
        page=report(
            "results/videos/intact_tripod.html",
            caption="../report/video_tripod.rst",
            category="Videos",
        ),
    log:
        "results/logs/videos/intact_tripod.log",
    localrule: True
    conda:
        "../envs/ite.yaml"
    threads: 1
    params:
        settings=lambda wildcards: PLAN.studies[0].sections("simulation"),
    script:
        "../scripts/video.py"
