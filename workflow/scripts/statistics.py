"""Snakemake job: original against modified, per damage and overall, and the verdict."""

import pandas as pd
from _job import logged

from ite.study import analysis, claims, verdict

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    options = snakemake.params.statistics  # noqa: F821
    summary = pd.read_csv(snakemake.input.summary)  # noqa: F821
    table = analysis.statistics_table(summary, seed=options["seed"], resamples=options["bootstrap"])
    table.to_csv(snakemake.output.statistics, index=False)  # noqa: F821
    assessments = claims.assess(summary, table, options["map_interval"], options["alpha"])
    page = verdict.verdict_markdown(
        table,
        summary,
        assessments,
        alpha=options["alpha"],
        map_evaluations=snakemake.params.map_evaluations,  # noqa: F821
    )
    with open(snakemake.output.verdict, "w") as out:  # noqa: F821
        out.write(page)
    print(f"{len(table)} rows of statistics")
