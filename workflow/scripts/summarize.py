"""Snakemake job: the summary table of adaptation results, or of the baselines."""

import pandas as pd
from _job import logged, result_entry

from ite import analysis

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    by_method: dict = {}
    for path in snakemake.input:  # noqa: F821
        entry = result_entry(path)
        by_method.setdefault(entry["method"], []).append(
            (entry["variant"], entry["damage"], entry["seed"], path)
        )
    tables = []
    for method, entries in sorted(by_method.items(), key=lambda item: str(item[0])):
        table = analysis.summary_table(entries)
        if method is not None:
            table.insert(0, "method", method)
        tables.append(table)
    table = pd.concat(tables, ignore_index=True)
    table.to_csv(snakemake.output[0], index=False)  # noqa: F821
    print(f"{len(table)} rows")
