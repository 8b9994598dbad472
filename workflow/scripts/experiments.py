"""Snakemake job: one method on one map, every damage and seed; a JSON document per experiment."""

from pathlib import Path

from _job import logged
from tqdm import tqdm

from ite.adapt.experiments import experiment_result
from ite.qd.elites import load_elites
from ite.settings import Settings

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    params = snakemake.params  # noqa: F821
    settings = Settings.from_mapping(params.settings)
    # An original map is stored in metres and read in the study's unit.
    elites = load_elites(snakemake.input.map, settings, settings.fitness)  # noqa: F821
    out = Path(snakemake.output[0])  # noqa: F821
    runs = [(damage, seed) for damage in params.damages for seed in params.seeds]
    for damage, seed in tqdm(runs, desc=f"{params.method} {out}", unit="experiment", mininterval=5):
        result = experiment_result(elites, damage, seed, settings, params.method)
        path = out / damage / f"seed{seed}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        result.write(path)
        tqdm.write(f"{damage} seed {seed}: {result.iterations} trials, stopped by {result.stopped_by}")
