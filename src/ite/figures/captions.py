"""Words a figure and its report caption share, so that the two cannot say different things.

Light on purpose (no matplotlib, no MuJoCo): the workflow's rule files import
it to fill the captions' parameters, and the figure functions of
:mod:`ite.figures.plots` print the same words in their titles.
"""

from __future__ import annotations

from collections.abc import Iterable

from ite.settings import unit_label


def seed_list(seeds: Iterable[int]) -> str:
    """``0``, ``0 and 3``, ``0-4`` (a run of consecutive seeds) or ``0, 2 and 5``."""
    seeds = sorted({int(s) for s in seeds})
    if not seeds:
        raise ValueError("no map seed")
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    if len(seeds) == 1:
        return str(seeds[0])
    return f"{', '.join(map(str, seeds[:-1]))} and {seeds[-1]}"


def map_scope(map_seeds: Iterable[int], unit: str | float) -> str:
    """What a per-damage figure rests on: the map seeds, eq 7's unit, what its intervals hold fixed.

    With one map seed, one map per fitness: every interval is conditional on
    it and says nothing of another map seed. With several, the experiments of
    every map seed are pooled, and the intervals (experiments resampled) are
    conditional on those maps.

    Parameters
    ----------
    map_seeds : iterable of int
        The map seeds of the experiments (a summary's ``map_seed`` column, or
        a study's ``map_seeds``).
    unit : str or float
        ``fitness.length_unit``: the unit eq 7's lengths are measured in.
    """
    seeds = sorted({int(s) for s in map_seeds})
    length = f"eq 7's lengths in {unit_label(unit)}"
    if len(seeds) == 1:
        return f"map seed {seeds[0]}, {length}; conditional on one map per fitness"
    return (
        f"map seeds {seed_list(seeds)} pooled ({len(seeds)} maps per fitness), {length}; "
        "conditional on these maps"
    )
