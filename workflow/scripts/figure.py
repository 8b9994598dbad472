"""Snakemake job: one figure, as PNG and PDF, from files in results/."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
from _job import logged

from ite import plots

BY_DAMAGE = {
    "fig5_iterations": ("iterations", 5, "trials to adapt", False),
    "fig6_distance": ("max_forward", 6, "maximum distance forward (m)", False),
    "fig7_variance": ("lateral_variance", 7, "lateral variance, mean x^2 (m^2)", True),
}


def make_figure(name, inputs, params):
    if name == "fig1_robot":
        from ite.rendering import RenderingError
        from ite.robot import build_model
        from ite.settings import Settings

        settings = Settings.from_mapping(params.settings)
        model = build_model(timestep=settings.simulation.timestep)
        image = None
        if not params.render:
            print("figures.render is false: drawing the geoms only")
        else:
            try:
                image = plots.render_robot(model)
                print("MuJoCo rendering beside the drawing")
            except RenderingError as error:
                print(f"no MuJoCo rendering, drawing the geoms only: {error}")
        return plots.plot_robot(model, image)
    if name == "fig2_map":
        from ite.maps import load_map

        return plots.plot_maps({v: load_map(p) for v, p in zip(params.variants, inputs.maps, strict=True)})
    if name in ("fig3_paths", "fig4_paths"):
        paths = {}
        for variant, directory in zip(params.variants, inputs.results, strict=True):
            files = [Path(directory) / params.damage / f"seed{seed}.json" for seed in params.seeds]
            paths[variant] = [np.asarray(json.loads(f.read_text())["path"], float) for f in files]
        return plots.plot_paths(paths, params.damage, params.number)
    if name in BY_DAMAGE:
        metric, number, label, include_all = BY_DAMAGE[name]
        summary = pd.read_csv(inputs.summary)
        return plots.plot_metric_by_damage(summary, metric, number, label, include_all)
    if name == "figS1_map_progress":
        logs = {v: pd.read_csv(p) for v, p in zip(params.variants, inputs.logs, strict=True)}
        return plots.plot_map_progress(logs, params.unit)
    if name == "figS2_baselines":
        adapted = pd.read_csv(inputs.summary)
        adapted.insert(0, "method", "mboa")
        return plots.plot_baselines(pd.concat([adapted, pd.read_csv(inputs.baselines)], ignore_index=True))
    if name == "figS3_map_measures":
        from ite.maps import load_map
        from ite.plots_robustness import plot_map_measures

        return plot_map_measures([load_map(path) for path in inputs.maps])
    if name == "figS4_robustness":
        from ite.plots_robustness import plot_robustness

        return plot_robustness(pd.read_csv(inputs.claims))
    raise ValueError(f"no figure called {name}")


with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    # Every PNG output is one figure, saved beside the PDF of the same name.
    for png in (Path(p) for p in snakemake.output if p.endswith(".png")):  # noqa: F821
        name = png.stem
        name = "fig3_paths" if name.startswith("fig3_paths") else name
        name = "fig4_paths" if name.startswith("fig4_paths") else name
        figure = make_figure(name, snakemake.input, snakemake.params)  # noqa: F821
        figure.savefig(png, dpi=150)
        figure.savefig(png.with_suffix(".pdf"))
        print(f"wrote {png} and its PDF")
