"""Snakemake job: one method on one map, every damage and seed; a JSON document per experiment."""

import json
from pathlib import Path

from _job import logged
from tqdm import tqdm

from ite.experiments import experiment_document
from ite.files import write_atomic
from ite.maps import load_elites
from ite.settings import Settings

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    params = snakemake.params  # noqa: F821
    settings = Settings.from_mapping(params.settings)
    # An original map is stored in metres and read in the study's unit.
    elites = load_elites(snakemake.input.map, settings, settings.fitness)  # noqa: F821
    out = Path(snakemake.output[0])  # noqa: F821
    runs = [(damage, seed) for damage in params.damages for seed in params.seeds]
    for damage, seed in tqdm(runs, desc=f"{params.method} {out}", unit="experiment", mininterval=5):
        document = experiment_document(elites, damage, seed, settings, params.method)
        path = out / damage / f"seed{seed}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, json.dumps(document, indent=1, allow_nan=False) + "\n")
        trials, stop = document["iterations"], document["stopped_by"]
        tqdm.write(f"{damage} seed {seed}: {trials} trials, stopped by {stop}")
