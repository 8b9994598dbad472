"""Snakemake job: original against modified, per damage and overall, and the verdict."""

import sys

import pandas as pd

from ite import analysis

with open(snakemake.log[0], "w") as log:  # noqa: F821 - injected by Snakemake
    sys.stdout = sys.stderr = log
    options = snakemake.params.statistics  # noqa: F821
    summary = pd.read_csv(snakemake.input.summary)  # noqa: F821
    table = analysis.statistics_table(summary, seed=options["seed"], resamples=options["bootstrap"])
    table.to_csv(snakemake.output.statistics, index=False)  # noqa: F821
    with open(snakemake.output.verdict, "w") as out:  # noqa: F821
        out.write(analysis.verdict_markdown(table, summary, alpha=options["alpha"]))
    print(f"{len(table)} rows of statistics")
