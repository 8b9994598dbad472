"""Snakemake job: the summary table of adaptation results, or of the baselines."""

import itertools
import sys

import pandas as pd

from ite import analysis

with open(snakemake.log[0], "w") as log:  # noqa: F821 - injected by Snakemake
    sys.stdout = sys.stderr = log
    params = snakemake.params  # noqa: F821
    files = iter(snakemake.input)  # noqa: F821
    methods = params.get("methods", [None])
    tables = []
    # Inputs come in the order the rule expands them: method, variant, damage, seed.
    for method in methods:
        entries = [
            (variant, damage, seed, next(files))
            for variant, damage, seed in itertools.product(params.variants, params.damages, params.seeds)
        ]
        table = analysis.summary_table(entries)
        if method is not None:
            table.insert(0, "method", method)
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table.to_csv(snakemake.output[0], index=False)  # noqa: F821
    print(f"{len(table)} rows")
