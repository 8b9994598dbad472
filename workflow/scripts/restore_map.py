"""Snakemake job: restore one shipped map (checked again here) into its map directory."""

from pathlib import Path

from _job import logged

from ite.qd import shipped

with logged(snakemake.log[0]):  # noqa: F821 - injected by Snakemake
    params = snakemake.params  # noqa: F821
    entry = shipped.read_manifest(params.folder)[params.shipped]
    path = shipped.restore(params.folder, entry, Path(snakemake.output.map).parent)  # noqa: F821
    summary = entry.summary
    print(
        f"restored {entry.name} into {path}: {summary['elites']} elites, "
        f"{summary['evaluations']:,} evaluations (built in {summary['build_seconds']:.0f} s)"
    )
