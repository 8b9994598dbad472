"""Which scenarios of a study adapt the same maps, read from ``maps.csv``.

Scenarios that share every map of a variant are not independent
replications of each other: they adapt the same maps again under other
settings. :func:`maps_by_scenario` reads the table's ``scenarios`` column
(every page that says which maps are shared reads it through this one
function); :func:`shared_maps` puts each group in a sentence for the verdict
page.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd


def _seeds(seeds: Sequence[int]) -> str:
    """Map seeds in words: '0-4' for a run, else a list."""
    seeds = sorted(int(s) for s in seeds)
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


def maps_by_scenario(maps: pd.DataFrame) -> dict[str, dict[str, set[str]]]:
    """Scenario -> variant -> the names of the maps it adapts, from ``maps.csv`` (its ``scenarios``
    column lists each map's scenarios, ``;``-separated), in the order the scenarios first appear."""
    out: dict[str, dict[str, set[str]]] = {}
    for row in maps.itertuples():
        for scenario in str(row.scenarios).split(";"):
            out.setdefault(scenario, {}).setdefault(row.variant, set()).add(row.map)
    return out


def shared_maps(maps: pd.DataFrame, display: Mapping[str, str] | None = None) -> list[str]:
    """Which scenarios adapt the same maps (from ``maps.csv``), one sentence per group of them.

    ``display`` gives a scenario's name on the page where it is not its config name (a point of the sweep).

    Scenarios that share every map of a variant are not independent replications of each other:
    the same maps adapted again under other settings.
    """
    lines = []
    for variant in ("original", "modified"):
        rows = maps[maps["variant"] == variant]
        by_scenario = {scenario: of[variant] for scenario, of in maps_by_scenario(rows).items()}
        groups: dict[frozenset[str], list[str]] = {}
        for scenario, names in by_scenario.items():
            groups.setdefault(frozenset(names), []).append(scenario)
        for names, scenarios in groups.items():
            if len(scenarios) < 2:
                continue
            seeds = _seeds(rows[rows["map"].isin(names)]["map_seed"])
            if len(scenarios) == len(by_scenario):
                who = f"every scenario ({len(scenarios)})"
            else:
                # Semicolons: a point's name may hold a comma ("m (lambda 0.667), the default reading").
                who = "; ".join((display or {}).get(scenario, scenario) for scenario in scenarios)
            lines.append(
                f"- The same {len(names)} {variant} maps (map seeds {seeds}) serve {who}: across "
                "these scenarios they are the same maps adapted again, not independent replications."
            )
    return lines
