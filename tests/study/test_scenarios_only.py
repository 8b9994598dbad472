"""One scenario, one new point: scenarios_only, config/examples/new-point.yaml and a scenario's own target."""

import pandas as pd
import pytest
from conftest import ROOT, SMOKE, job_counts, snakemake

from ite.settings import ConfigError
from ite.study import design

ROBUSTNESS = ROOT / "config" / "robustness.yaml"
NEW_POINT = ROOT / "config" / "examples" / "new-point.yaml"


def test_scenarios_only_keeps_the_named_scenarios_in_the_configs_order():
    config = {"scenarios": {"a": {}, "b": {"seeds": 2}, "c": None}}
    assert list(design.only_scenarios({**config, "scenarios_only": "c, a"})) == ["a", "c"]
    assert list(design.only_scenarios({**config, "scenarios_only": ["b"]})) == ["b"]
    assert list(design.only_scenarios({**config, "scenarios_only": None})) == ["a", "b", "c"]
    with pytest.raises(
        ConfigError, match="names d, e, which are no scenario of the config; its scenarios: a, b, c"
    ):
        design.only_scenarios({**config, "scenarios_only": "a,d,e"})
    with pytest.raises(ConfigError, match="but the config has no scenarios"):
        design.only_scenarios({"scenarios": {}, "scenarios_only": "a"})
    with pytest.raises(ConfigError, match="must name scenarios"):
        design.only_scenarios({**config, "scenarios_only": ","})


def test_scenarios_only_runs_those_scenarios_alone(tmp_path):
    result = snakemake(
        tmp_path,
        "-n",
        "--cores",
        "2",
        "--configfile",
        str(ROBUSTNESS),
        "--config",
        "scenarios_only=unit-cm,unit-24",
    )
    counts = job_counts(result.stdout)
    # unit-cm at five maps, unit-24 at ten: 15 replicates per arm, one robustness job over the two.
    assert counts["statistics"] == 2 and counts["adapt"] == 2 * 15 and counts["robustness"] == 1
    assert "results/scenarios/unit-cm/summary.csv" in result.stdout
    assert "results/scenarios/paper/" not in result.stdout


def test_a_name_that_is_no_scenario_is_refused_naming_the_known_ones(tmp_path):
    result = snakemake(
        tmp_path,
        "-n",
        "--configfile",
        str(ROBUSTNESS),
        "--config",
        "scenarios_only=unit-cm,unit-7",
        check=False,
    )
    said = result.stdout + result.stderr
    assert result.returncode != 0 and "scenarios_only names unit-7, which is no scenario" in said
    assert "its scenarios: paper, unit-cm, unit-mm" in said and not (tmp_path / "results").exists()


def test_one_scenarios_tables_are_a_target_of_their_own(tmp_path):
    target = "results/scenarios/unit-dm/verdict.md"
    counts = job_counts(snakemake(tmp_path, "-n", "--configfile", str(ROBUSTNESS), "--", target).stdout)
    assert counts["statistics"] == 1 and counts["adapt"] == 2 * 5 and "robustness" not in counts


def test_the_new_point_example_reuses_the_shipped_original_maps(tmp_path):
    result = snakemake(tmp_path, "-n", "--configfile", str(ROBUSTNESS), str(NEW_POINT))
    counts = job_counts(result.stdout)
    # Five original maps restored from maps/, five modified maps at 50 units per metre built.
    assert counts["restore_map"] == 5 and counts["build_map"] == 5
    assert counts["statistics"] == 1 and counts["figure_sweep"] == 1


def test_the_new_point_example_runs_end_to_end_on_the_smoke_settings(tmp_path):
    small = tmp_path / "small.yaml"
    small.write_text(
        "map_seeds: 2\nbaselines: []\ndamages: [leg-1]\nmap_elites: {evaluations: 600, random_init: 200}\n"
    )
    result = snakemake(
        tmp_path, "--cores", "2", "--configfile", str(SMOKE), str(NEW_POINT), str(small), check=False
    )
    assert result.returncode == 0, result.stderr[-3000:]
    claims = pd.read_csv(tmp_path / "results" / "robustness" / "claims.csv")
    assert set(claims.scenario) == {"unit-50"} and len(claims) == 3
    sweep = pd.read_csv(tmp_path / "results" / "robustness" / "sweep.csv")
    assert sweep.penalty_weight.unique().tolist() == pytest.approx([50 * 0.4 / 0.6])
