"""Extracted maps against dedicated ones, at the map level, for every shipped pair.

For each map seed with a shipped Pareto map, extracts the map of the
original fitness and of eq 7 at each shipped reading that has a dedicated
map of the same seed, and compares the two (:mod:`ite.study.map_comparison`:
coverage, QD-score, the share of the dedicated map's cells the extracted
one fills, the fitness difference in shared cells). Prints one row per pair
and writes them as CSV with ``--out``. Needs nothing but ``maps/``.

    python benchmarks/pareto_check.py                    # maps/ of this checkout
    python benchmarks/pareto_check.py --folder maps --out pareto-check.csv
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from ite.qd import shipped
from ite.qd.extraction import extract_map
from ite.qd.maps import map_from_bytes
from ite.qd.pareto_maps import pareto_from_bytes
from ite.study.map_comparison import comparison_table


def shipped_pairs(folder: Path):
    """``(labels, extracted, dedicated)`` for every dedicated map whose seed has a shipped Pareto map."""
    entries = shipped.read_manifest(folder)
    paretos = {e.identity.seed: e for e in entries.values() if e.identity.is_pareto}
    for entry in sorted(entries.values(), key=lambda e: (e.identity.seed, e.name)):
        identity = entry.identity
        if identity.is_pareto or identity.source is not None or identity.seed not in paretos:
            continue
        source = paretos[identity.seed]
        if source.identity != identity.pareto():
            continue  # another budget or simulation: not the same search
        pareto = pareto_from_bytes(shipped.verify(folder, source)[0], source.name)
        dedicated = map_from_bytes(shipped.verify(folder, entry)[0], entry.name)
        fitness = identity.fitness
        if fitness is not None and fitness.function is not None:
            continue  # a Pareto map cannot serve a function of the whole path
        extracted = extract_map(pareto, identity.variant, fitness)
        labels = {
            "map_seed": identity.seed,
            "variant": identity.variant,
            "length_unit": fitness.length_unit if fitness else "any",
            "lambda": fitness.penalty_weight if fitness else float("nan"),
            "dedicated": entry.name,
            "pareto": source.name,
        }
        yield labels, extracted, dedicated


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--folder", type=Path, default=Path("maps"), help="shipped-map folder (default maps)")
    parser.add_argument("--out", type=Path, help="write the table as CSV here")
    args = parser.parse_args()
    pairs = list(shipped_pairs(args.folder))
    if not pairs:
        raise SystemExit(f"{args.folder} ships no Pareto map with a dedicated map of its seed to compare")
    qd_offset = pairs[0][2].attrs["map_elites"]["qd_offset"]
    table = comparison_table(pairs, qd_offset)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(
            table.drop(columns=["dedicated", "pareto"]).to_string(index=False, float_format="{:.4g}".format)
        )
    if args.out:
        table.to_csv(args.out, index=False)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
