"""Snakemake job: figures, as PNG and PDF, from files in results/; one drawing function per figure."""

import re
from functools import partial
from pathlib import Path

import pandas as pd
from _job import logged

from ite.adapt.result import AdaptationResult
from ite.figures import plots, plots_supplementary


def robot(inputs, params):
    from ite.figures import rendering
    from ite.figures.rendering import RenderingError
    from ite.settings import Settings
    from ite.sim.robot import build_model

    settings = Settings.from_mapping(params.settings)
    model = build_model(timestep=settings.simulation.timestep)
    image = None
    if not params.render:
        print("figures.render is false: drawing the geoms only")
    else:
        try:
            image = rendering.render_robot(model)
            print("MuJoCo rendering beside the drawing")
        except RenderingError as error:
            print(f"no MuJoCo rendering, drawing the geoms only: {error}")
    return plots.plot_robot(model, image)


def map_grid(inputs, params):
    from ite.qd.maps import load_map

    return plots.plot_maps({v: load_map(p) for v, p in zip(params.variants, inputs.maps, strict=True)})


def paths(inputs, params):
    by_variant = {}
    for variant, directory in zip(params.variants, inputs.results, strict=True):
        files = [Path(directory) / params.damage / f"seed{seed}.json" for seed in params.seeds]
        by_variant[variant] = [AdaptationResult.read(f).path_array() for f in files]
    return plots.plot_paths(by_variant, params.damage, params.number)


def by_damage(metric, number, label, inputs, params):
    summary = pd.read_csv(inputs.summary)
    return plots.plot_metric_by_damage(summary, metric, number, label, unit=params.unit)


def map_progress(inputs, params):
    logs = {v: pd.read_csv(p) for v, p in zip(params.variants, inputs.logs, strict=True)}
    return plots_supplementary.plot_map_progress(logs, params.unit)


def baselines(inputs, params):
    adapted = pd.read_csv(inputs.summary)
    adapted.insert(0, "method", "mboa")
    results = pd.concat([adapted, pd.read_csv(inputs.baselines)], ignore_index=True)
    return plots_supplementary.plot_baselines(results)


def map_measures(inputs, params):
    from ite.figures.plots_robustness import plot_map_measures
    from ite.qd.maps import load_map

    return plot_map_measures([load_map(path) for path in inputs.maps], tuple(params.base_weights))


def robustness(inputs, params):
    from ite.figures.plots_robustness import plot_robustness

    claims, replicates = pd.read_csv(inputs.claims), pd.read_csv(inputs.replicates)
    # The scenarios of maps extracted from Pareto maps check a method, which Figures S5 and S6 draw.
    checks = set(params.checks)
    claims, replicates = (table[~table["scenario"].isin(checks)] for table in (claims, replicates))
    return plot_robustness(claims, replicates, pd.read_csv(inputs.sweep))


def sweep(inputs, params):
    from ite.figures.plots_sweep import plot_sweep

    tables = (pd.read_csv(inputs.sweep), pd.read_csv(inputs.replicates), pd.read_csv(inputs.lambda_star))
    return plot_sweep(*tables, pareto=pd.read_csv(inputs.pareto_sweep))


def sources(inputs, params):
    from ite.figures.plots_sources import plot_sources

    tables = (pd.read_csv(inputs.sources), pd.read_csv(inputs.map_sources), pd.read_csv(inputs.pareto_sweep))
    return plot_sources(*tables)


#: Figure name (its PNG's name, less a damage tag) -> the function that draws it.
FIGURES = {
    "fig1_robot": robot,
    "fig2_map": map_grid,
    "fig3_paths": paths,
    "fig4_paths": paths,
    "fig5_iterations": partial(by_damage, "iterations", 5, "trials to adapt"),
    "fig6_distance": partial(by_damage, "max_forward", 6, "maximum distance forward (m)"),
    "fig7_variance": partial(by_damage, "lateral_variance", 7, "lateral variance, mean x^2 (m^2)"),
    "figS1_map_progress": map_progress,
    "figS2_baselines": baselines,
    "figS3_map_measures": map_measures,
    "figS4_robustness": robustness,
    "figS5_sweep": sweep,
    "figS6_sources": sources,
}


def figure_name(png: Path) -> str:
    """``fig3_paths_leg1.png`` -> ``fig3_paths``; other names are their PNG's stem."""
    return re.sub(r"^(fig[34]_paths)_.+$", r"\1", png.stem)


with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    # Every PNG output is one figure, saved beside the PDF of the same name.
    for png in (Path(p) for p in snakemake.output if p.endswith(".png")):  # noqa: F821
        draw = FIGURES.get(figure_name(png))
        if draw is None:
            raise ValueError(f"no figure called {figure_name(png)}; known: {', '.join(FIGURES)}")
        figure = draw(snakemake.input, snakemake.params)  # noqa: F821
        figure.savefig(png, dpi=150)
        figure.savefig(png.with_suffix(".pdf"))
        print(f"wrote {png} and its PDF")
