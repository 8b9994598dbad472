"""Snakemake job: one behaviour-performance map (phase 1) for one fitness variant."""

import sys
from pathlib import Path

from ite.map_elites import build_map
from ite.settings import Settings

with open(snakemake.log[0], "w") as log:  # noqa: F821 - injected by Snakemake
    sys.stdout = sys.stderr = log
    settings = Settings.from_mapping(snakemake.params.settings)  # noqa: F821
    out = Path(snakemake.output.map).parent  # noqa: F821
    frame = build_map(
        snakemake.wildcards.variant,  # noqa: F821
        settings.map_elites.evaluations,
        snakemake.params.seed,  # noqa: F821
        out,
        settings,
        threads=snakemake.threads,  # noqa: F821
    )
    print(f"{len(frame)} elites, best fitness {frame['fitness'].max():.4g}")
