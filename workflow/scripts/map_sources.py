"""Snakemake job: each extracted map against the dedicated map it stands in for (map_sources.csv)."""

from _job import logged

from ite.qd.maps import load_map
from ite.study.map_comparison import comparison_table

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    inputs, params = snakemake.input, snakemake.params  # noqa: F821
    paths = zip(params.labels, inputs.extracted, inputs.dedicated, strict=True)
    pairs = ((labels, load_map(extracted), load_map(dedicated)) for labels, extracted, dedicated in paths)
    table = comparison_table(pairs, qd_offset=float(params.qd_offset))
    table.to_csv(snakemake.output.table, index=False)  # noqa: F821
    print(f"{len(table)} extracted maps against their dedicated twins")
