"""The words Figures 5-7 and their report captions share, and the captions that print them."""

import pytest
from conftest import ROOT

from ite.figures.captions import map_scope, seed_list

REPORT = ROOT / "workflow" / "report"


@pytest.mark.parametrize(
    ("seeds", "text"),
    [([0], "0"), ([3, 0], "0 and 3"), (range(5), "0-4"), ([0, 2, 5], "0, 2 and 5"), ([4, 4, 4], "4")],
)
def test_map_seeds_are_listed_as_a_reader_writes_them(seeds, text):
    assert seed_list(seeds) == text


def test_one_map_seed_says_the_intervals_are_conditional_on_one_map_per_fitness():
    assert map_scope([0] * 120, "m") == "map seed 0, eq 7's lengths in m; conditional on one map per fitness"
    assert map_scope([2], 3.16).startswith("map seed 2, eq 7's lengths in 1/3.16 m;")
    several = map_scope([0, 1, 2, 3, 4, 4], "cm")
    assert several == (
        "map seeds 0-4 pooled (5 maps per fitness), eq 7's lengths in cm; conditional on these maps"
    )
    with pytest.raises(ValueError, match="no map seed"):
        map_scope([], "m")


@pytest.mark.parametrize("name", ["fig5_iterations", "fig6_distance", "fig7_variance"])
def test_captions_of_figures_5_to_7_print_the_scope_and_the_papers_mark(name):
    text = (REPORT / f"{name}.rst").read_text()
    assert "{{ snakemake.params.scope }}" in text
    assert '"all damages"' in text and "the paper's claim" in " ".join(text.split())


def test_the_path_captions_put_the_original_first_and_explain_the_dots():
    text = " ".join((REPORT / "fig_paths.rst").read_text().split())
    assert "(a) original fitness, (b) modified fitness" in text
    assert "A dot marks where each walk ended" in text
    assert "map seed {{ snakemake.params.map_seed }}" in text
