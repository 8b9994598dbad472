"""Snakemake job: the summary table of a study's adaptation results, or of its baselines."""

from pathlib import Path

import pandas as pd
from _job import logged

from ite.study import analysis

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    params = snakemake.params  # noqa: F821
    by_method: dict = {}
    for path in params.files:
        result = analysis.read_result(path)
        # A result lies in {job directory}/{damage}/seed{S}.json; the directory names its arm.
        arm = params.arms[str(Path(path).parent.parent)]
        row = analysis.summary_row(result, **analysis.arm_of(result, arm, params.placebo))
        by_method.setdefault(result.method, []).append(row)
    tables = []
    for method, rows in sorted(by_method.items()):
        table = analysis.summary_frame(rows)
        if method != "mboa":
            table.insert(0, "method", method)
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table.to_csv(snakemake.output[0], index=False)  # noqa: F821
    print(f"{len(table)} rows")
