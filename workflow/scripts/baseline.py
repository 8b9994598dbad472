"""Snakemake job: one baseline method on one variant's map, every damage and seed."""

import json

from _job import logged, result_entry

from ite.experiments import experiment_document
from ite.maps import load_elites
from ite.settings import Settings

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    settings = Settings.from_mapping(snakemake.params.settings)  # noqa: F821
    method = snakemake.wildcards.method  # noqa: F821
    elites = load_elites(snakemake.input.map, settings)  # noqa: F821
    for path in snakemake.output:  # noqa: F821
        entry = result_entry(path)
        document = experiment_document(elites, entry["damage"], entry["seed"], settings, method)
        with open(path, "w") as out:
            json.dump(document, out, indent=1, allow_nan=False)
            out.write("\n")
        print(f"{method} {entry['damage']} seed {entry['seed']}: {document['iterations']} trials")
