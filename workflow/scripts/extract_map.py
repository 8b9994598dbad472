"""Snakemake job: the map of one fitness, extracted from a Pareto map (maps: {source: pareto})."""

from pathlib import Path

from _job import logged

from ite.qd.extraction import write_extracted_map
from ite.settings import FitnessSettings

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    params = snakemake.params  # noqa: F821
    frame = write_extracted_map(
        snakemake.input.pareto,  # noqa: F821
        params.variant,
        Path(snakemake.output.map).parent,  # noqa: F821
        FitnessSettings(**params.fitness),
    )
    print(
        f"{params.variant} map extracted from {frame.attrs['source']}: {frame.attrs['elites']} elites, "
        f"best fitness {frame.attrs['best_fitness']:.4g}"
    )
