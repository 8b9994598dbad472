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
    points = pd.DataFrame(list(params.points), columns=list(sweep.POINT_COLUMNS))
    pareto = pd.DataFrame(list(params.pareto_points), columns=list(sweep.POINT_COLUMNS))
    pairs = dict(params.source_pairs)
    checks = list(params.checks)
    tables = robustness.study_tables(
        summaries, statistics, points, options, pairs, pareto, params.curve_maps, checks
    )
    claims = tables["claims"]
    records = [
        robustness.MapRecord(name, studies, load_map(path))
        for name, studies, path in zip(params.map_names, params.map_studies, inputs.maps, strict=True)
    ]
    maps = robustness.maps_table(records)
    outputs = snakemake.output  # noqa: F821
    for name in robustness.STUDY_TABLES:
        tables[name].to_csv(getattr(outputs, name), index=False)
    maps.to_csv(outputs.maps, index=False)
    budgets = ", ".join(f"{e:,}" for e in sorted(set(maps["evaluations"])))
    seeds = ", ".join(map(str, params.map_seeds))
    scale = (
        f"{len(summaries)} scenarios; {len(maps)} distinct maps of {budgets} evaluations; "
        f"map seeds {seeds}; {int(claims['n_experiments'].max())} paired experiments in the "
        "largest scenario."
    )
    if len(summaries) < len(params.config_scenarios):
        # scenarios_only: the study-wide tables hold these alone, and say so.
        scale += (
            f" Only {', '.join(summaries)} of the config's {len(params.config_scenarios)} scenarios "
            "(scenarios_only): the study-wide Holm p and lambda* are over these alone."
        )
    with open(outputs.verdict, "w") as out:
        page = robustness.verdict_markdown(
            claims, scale, options["alpha"], maps, params.placebos, points, checks
        )
        out.write(page)
    print(f"{len(claims)} claims rows, {len(tables['replicates'])} replicate rows, {len(maps)} maps")
