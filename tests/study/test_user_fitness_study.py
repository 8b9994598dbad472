"""docs/extending.md's example end to end: a scenario whose modified arm is a user's fitness function."""

import shutil
import time

import pandas as pd
import pytest
from conftest import ROOT, SMOKE, job_counts, snakemake

from ite.qd.maps import read_map_file

EXAMPLE = ROOT / "docs" / "examples"
TINY = ROOT / "tests" / "data" / "heading-tiny.yaml"
FUNCTION = "docs/examples/heading.py:heading_penalty"


@pytest.fixture(scope="module")
def heading(tmp_path_factory):
    """The example's config on the smoke settings, tiny, run once from a copy of the example's folder."""
    work = tmp_path_factory.mktemp("heading")
    # The function's path is relative to the working directory, as from the repository root.
    shutil.copytree(EXAMPLE, work / "docs" / "examples")
    configs = ("--configfile", str(SMOKE), str(EXAMPLE / "heading.yaml"), str(TINY))
    started = time.perf_counter()
    result = snakemake(work, *configs, "--cores", "2", check=False)
    print(f"example workflow: {time.perf_counter() - started:.0f} s")
    assert result.returncode == 0, result.stderr[-4000:]
    return work, configs


def test_the_modified_maps_name_the_function_and_its_version(heading):
    work, _ = heading
    maps = pd.read_csv(work / "results" / "robustness" / "maps.csv")
    mine = maps[maps.scenarios == "heading"]
    assert set(mine.variant) == {"modified"} and sorted(mine.map_seed) == [0, 1]
    for name in mine["map"]:
        _, _, metadata, _ = read_map_file(work / "results" / "maps" / name / "map.csv")
        assert metadata["fitness_function"] == {"name": FUNCTION, "params": {"weight": 0.5}, "version": "1"}
    # The base's modified maps are eq 7's, with no function recorded.
    for name in maps[(maps.variant == "modified") & (maps.scenarios == "base")]["map"]:
        _, _, metadata, _ = read_map_file(work / "results" / "maps" / name / "map.csv")
        assert "fitness_function" not in metadata


def test_the_claims_table_has_the_scenarios_three_rows(heading):
    work, _ = heading
    claims = pd.read_csv(work / "results" / "robustness" / "claims.csv")
    assert len(claims[claims.scenario == "heading"]) == 3


def test_a_new_version_plans_a_rebuild_of_the_functions_maps_only(heading, tmp_path):
    work, configs = heading
    unchanged = snakemake(work, *configs, "-n", check=False)
    assert unchanged.returncode == 0, unchanged.stderr[-4000:]
    assert "build_map" not in unchanged.stdout
    bumped = tmp_path / "version-2.yaml"
    bumped.write_text('scenarios:\n  heading:\n    fitness: {version: "2"}\n')
    dry = snakemake(work, *configs, str(bumped), "-n", check=False)
    assert dry.returncode == 0, dry.stderr[-4000:]
    assert job_counts(dry.stdout)["build_map"] == 2
