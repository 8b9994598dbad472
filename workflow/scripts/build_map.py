"""Snakemake job: one behaviour-performance map (phase 1) for one fitness variant."""

from pathlib import Path

from _job import logged

from ite.qd.map_build import build_map
from ite.settings import Settings

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    sections = dict(snakemake.params.settings)  # noqa: F821
    # The checkpoint interval does not change the map, so it is read from the
    # config rather than passed as a param that would trigger a rebuild.
    checkpoint_every = snakemake.config["map_elites"]["checkpoint_every"]  # noqa: F821
    sections["map_elites"] = {**sections["map_elites"], "checkpoint_every": checkpoint_every}
    settings = Settings.from_mapping(sections)
    frame = build_map(
        snakemake.wildcards.variant,  # noqa: F821
        settings.map_elites.evaluations,
        snakemake.params.seed,  # noqa: F821
        Path(snakemake.output.map).parent,  # noqa: F821
        settings,
        threads=snakemake.threads,  # noqa: F821
    )
    attrs = frame.attrs
    if snakemake.wildcards.variant == "pareto":  # noqa: F821
        print(f"{attrs['elites']} members in {attrs['cells']} cells, best y_T {attrs['best_fitness']:.4g} m")
    else:
        print(f"{attrs['elites']} elites, best fitness {attrs['best_fitness']:.4g}")
