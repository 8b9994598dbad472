"""Snakemake job: the summary table of a study's adaptation results, or of its baselines."""

import pandas as pd
from _job import logged

from ite.study import analysis

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    by_method: dict = {}
    for path in snakemake.params.files:  # noqa: F821
        result = analysis.read_result(path)
        by_method.setdefault(result.method, []).append(analysis.summary_row(result))
    tables = []
    for method, rows in sorted(by_method.items()):
        table = analysis.summary_frame(rows)
        if method != "mboa":
            table.insert(0, "method", method)
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table.to_csv(snakemake.output[0], index=False)  # noqa: F821
    print(f"{len(table)} rows")
