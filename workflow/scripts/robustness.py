"""Snakemake job: the robustness tables and verdict over every scenario and map replicate."""

import pandas as pd
from _job import logged

from ite.qd.maps import load_map
from ite.study import robustness

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    inputs, params = snakemake.input, snakemake.params  # noqa: F821
    summaries = {s: pd.read_csv(p) for s, p in zip(params.scenarios, inputs.summaries, strict=True)}
    statistics = {s: pd.read_csv(p) for s, p in zip(params.scenarios, inputs.statistics, strict=True)}
    options = params.statistics
    claims, replicates, damages = robustness.claims_table(summaries, statistics, options["map_interval"])
    records = [
        robustness.MapRecord(name, studies, load_map(path))
        for name, studies, path in zip(params.map_names, params.map_studies, inputs.maps, strict=True)
    ]
    maps = robustness.maps_table(records)
    outputs = snakemake.output  # noqa: F821
    claims.to_csv(outputs.claims, index=False)
    replicates.to_csv(outputs.replicates, index=False)
    damages.to_csv(outputs.damages, index=False)
    maps.to_csv(outputs.maps, index=False)
    budgets = ", ".join(f"{e:,}" for e in sorted(set(maps["evaluations"])))
    seeds = ", ".join(map(str, params.map_seeds))
    scale = (
        f"{len(summaries)} scenarios; {len(maps)} distinct maps of {budgets} evaluations; "
        f"map seeds {seeds}; {int(claims['n_experiments'].max())} paired experiments in the "
        "largest scenario."
    )
    with open(outputs.verdict, "w") as out:
        out.write(robustness.verdict_markdown(claims, scale, options["alpha"]))
    print(f"{len(claims)} claims rows, {len(replicates)} replicate rows, {len(maps)} maps")
