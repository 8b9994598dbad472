"""Snakemake job: the summary table of a study's adaptation results, or of its baselines."""

import pandas as pd
from _job import logged

from ite import analysis

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    by_method: dict = {}
    for path in snakemake.params.files:  # noqa: F821
        document = analysis.read_result(path)
        try:
            row = analysis.summary_row(document)
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from None
        by_method.setdefault(document.get("method"), []).append(row)
    tables = []
    for method, rows in sorted(by_method.items()):
        table = analysis.summary_frame(rows)
        if method != "mboa":
            table.insert(0, "method", method)
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table.to_csv(snakemake.output[0], index=False)  # noqa: F821
    print(f"{len(table)} rows")
