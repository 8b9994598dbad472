"""Snakemake job: one adaptation experiment (M-BOA) on one damaged, perturbed robot."""

import json

from _job import logged

from ite.experiments import experiment_document
from ite.maps import load_elites
from ite.settings import Settings

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    settings = Settings.from_mapping(snakemake.params.settings)  # noqa: F821
    wildcards = snakemake.wildcards  # noqa: F821
    elites = load_elites(snakemake.input.map, settings)  # noqa: F821
    document = experiment_document(
        elites,
        wildcards.damage,
        int(wildcards.seed),
        settings,
        snakemake.params.method,  # noqa: F821
    )
    with open(snakemake.output[0], "w") as out:  # noqa: F821
        json.dump(document, out, indent=1, allow_nan=False)
        out.write("\n")
    print(f"{document['iterations']} trials, stopped by {document['stopped_by']}")
