"""Snakemake job: one baseline method on one variant's map, every damage and seed."""

import json
import sys

from ite import mboa
from ite.settings import Settings

with open(snakemake.log[0], "w") as log:  # noqa: F821 - injected by Snakemake
    sys.stdout = sys.stderr = log
    settings = Settings.from_mapping(snakemake.params.settings)  # noqa: F821
    method = snakemake.wildcards.method  # noqa: F821
    elites = mboa.load_elites(snakemake.input.map, settings)  # noqa: F821
    outputs = iter(snakemake.output)  # noqa: F821
    # The outputs are listed damage-major, seed-minor, as the rule expands them.
    for damage in snakemake.params.damages:  # noqa: F821
        for seed in snakemake.params.seeds:  # noqa: F821
            document = mboa.experiment_document(elites, damage, seed, settings, method)
            with open(next(outputs), "w") as out:
                json.dump(document, out, indent=1, allow_nan=False)
                out.write("\n")
            print(f"{method} {damage} seed {seed}: {document['iterations']} trials")
