"""Snakemake job: each extracted map against the dedicated map it stands in for (map_sources.csv)."""

import pandas as pd
from _job import logged

from ite.qd.maps import load_map
from ite.study.map_comparison import comparison_table

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    inputs, params = snakemake.input, snakemake.params  # noqa: F821
    paths = zip(params.labels, inputs.extracted, inputs.dedicated, strict=True)
    table = pd.concat(
        [
            # Each pair's QD-score with its own scenario's offset (the labels' qd_offset).
            comparison_table([(labels, load_map(extracted), load_map(dedicated))], float(labels["qd_offset"]))
            for labels, extracted, dedicated in paths
        ],
        ignore_index=True,
    )
    table.to_csv(snakemake.output.table, index=False)  # noqa: F821
    print(f"{len(table)} extracted maps against their dedicated twins")
