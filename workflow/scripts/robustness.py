"""Snakemake job: the robustness tables and verdict over every scenario and map replicate."""

import pandas as pd
from _job import logged

from ite.qd.maps import load_map
from ite.study import robustness, sweep

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    inputs, params = snakemake.input, snakemake.params  # noqa: F821
    summaries = {s: pd.read_csv(p) for s, p in zip(params.scenarios, inputs.summaries, strict=True)}
    statistics = {s: pd.read_csv(p) for s, p in zip(params.scenarios, inputs.statistics, strict=True)}
    options = params.statistics
    claims, replicates, damages = robustness.claims_table(
        summaries, statistics, options["map_interval"], options["alpha"]
    )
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
    points = pd.DataFrame(list(params.points), columns=list(sweep.POINT_COLUMNS))
    sweep.sweep_table(claims, points).to_csv(outputs.sweep, index=False)
    # The penalty weight at which the lateral variance falls four-fold, by the primary interval's pairing.
    pairing = "t-paired" if options["map_interval"] == "t-paired" else "t-welch"
    star = sweep.lambda_star(replicates, points, method=pairing)
    sweep.lambda_star_frame(star).to_csv(outputs.lambda_star, index=False)
    budgets = ", ".join(f"{e:,}" for e in sorted(set(maps["evaluations"])))
    seeds = ", ".join(map(str, params.map_seeds))
    scale = (
        f"{len(summaries)} scenarios; {len(maps)} distinct maps of {budgets} evaluations; "
        f"map seeds {seeds}; {int(claims['n_experiments'].max())} paired experiments in the "
        "largest scenario."
    )
    with open(outputs.verdict, "w") as out:
        out.write(robustness.verdict_markdown(claims, scale, options["alpha"], maps))
    print(f"{len(claims)} claims rows, {len(replicates)} replicate rows, {len(maps)} maps")
