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


def _groups(by_scenario: Mapping[str, set[str]]) -> dict[frozenset[str], list[str]]:
    """Map set -> the scenarios that adapt exactly that set, in the order the scenarios first appear."""
    groups: dict[frozenset[str], list[str]] = {}
    for scenario, names in by_scenario.items():
        groups.setdefault(frozenset(names), []).append(scenario)
    return groups


def _minimal_supersets(names: frozenset[str], sets: Sequence[frozenset[str]]) -> list[frozenset[str]]:
    """The sets in ``sets`` that strictly hold ``names`` with no other such set between them."""
    above = [other for other in sets if names < other]
    return [other for other in above if not any(names < middle < other for middle in above)]


def shared_maps(maps: pd.DataFrame, display: Mapping[str, str] | None = None) -> list[str]:
    """Which scenarios adapt the same maps (from ``maps.csv``), one sentence per group of them.

    ``display`` gives a scenario's name on the page where it is not its config name (a point of the sweep).

    Scenarios that share every map of a variant are not independent replications of each other:
    the same maps adapted again under other settings. Nor are scenarios whose maps are some of
    another's (five map seeds of ten): one sentence ties each set of maps to the smallest sets
    that hold it.
    """

    def who(scenarios: Sequence[str], everyone: int) -> str:
        if len(scenarios) == everyone:
            return f"every scenario ({len(scenarios)})"
        # Semicolons: a point's name may hold a comma ("m (lambda 0.667), the default reading").
        return "; ".join((display or {}).get(scenario, scenario) for scenario in scenarios)

    seed_of = dict(zip(maps["map"], maps["map_seed"], strict=True))

    def seeds(names: frozenset[str]) -> str:
        return _seeds([seed_of[name] for name in names])

    lines = []
    for variant in ("original", "modified"):
        rows = maps[maps["variant"] == variant]
        by_scenario = {scenario: of[variant] for scenario, of in maps_by_scenario(rows).items()}
        groups = _groups(by_scenario)
        for names, scenarios in groups.items():
            if len(scenarios) < 2:
                continue
            lines.append(
                f"- The same {len(names)} {variant} maps (map seeds {seeds(names)}) serve "
                f"{who(scenarios, len(by_scenario))}: across these scenarios they are the same maps "
                "adapted again, not independent replications."
            )
        for names, scenarios in groups.items():
            for larger in _minimal_supersets(names, list(groups)):
                holders = groups[larger]
                verb = "adapts" if len(holders) == 1 else "adapt"
                lines.append(
                    f"- The {len(names)} {variant} maps of {who(scenarios, len(by_scenario))} (map seeds "
                    f"{seeds(names)}) are {len(names)} of the {len(larger)} that "
                    f"{who(holders, len(by_scenario))} {verb} (map seeds {seeds(larger)}): those "
                    f"{len(names)} are the same maps adapted again, not independent replications."
                )
    return lines
