"""The study a config describes (ite.study.design): layering, scenario checks, map identity and sharing."""

import copy
import re
from pathlib import Path

import pytest

from ite.qd.identity import MapIdentity
from ite.settings import ConfigError, read_config
from ite.study import design as study

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def base():
    return read_config(ROOT / "config" / "config.yaml")


def with_scenarios(base, scenarios, **top):
    config = copy.deepcopy(base)
    config.update(top, scenarios=scenarios)
    return config


def test_layering_merges_sections_key_by_key_and_replaces_the_rest(base):
    base["adaptation"]["kappa"] = 0.2
    before = copy.deepcopy(base)
    layered = study.layer(base, {"adaptation": {"length_scale": 0.4}, "damages": ["leg-2"], "seeds": 3})
    assert layered["adaptation"] == {**base["adaptation"], "length_scale": 0.4}
    assert layered["adaptation"]["kappa"] == 0.2  # the base's value, not the default
    assert layered["damages"] == ["leg-2"] and layered["seeds"] == 3
    assert "scenarios" not in layered and base == before


def test_without_scenarios_the_study_is_the_base_in_results(base):
    plan = study.plan(base)
    assert not plan.scenarios and [s.root for s in plan.studies] == ["results"]
    (only,) = plan.studies
    assert sorted(plan.maps) == ["modified", "original"]
    assert only.adaptation_dir("original", 0) == "results/adaptation/original"
    assert only.baseline_dir("none", "modified", 0) == "results/baselines/none/modified"
    assert only.result_files("d")[:2] == ["d/leg-1/seed0.json", "d/leg-1/seed1.json"]
    assert plan.maps["original"].sections == {
        "simulation": base["simulation"],
        "fitness": base["fitness"],
        "map_elites": {k: v for k, v in base["map_elites"].items() if k != "checkpoint_every"},
    }
    assert plan.maps["original"].seed == 0 and plan.maps["original"].path == "results/maps/original/map.csv"


def test_replicates_get_their_own_maps_and_paths(base):
    plan = study.plan({**base, "map_seeds": 3, "map_seed": 4})
    (only,) = plan.studies
    assert only.map_seeds == (4, 5, 6)
    assert only.maps[("original", 4)] == "original"
    other = only.maps[("original", 6)]
    assert other.startswith("original-seed6-") and len(other) == len("original-seed6-") + 16
    assert plan.maps[other].seed == 6
    assert only.adaptation_dir("modified", 5) == "results/adaptation/map-seed5/modified"
    assert only.baseline_dir("map-best", "original", 6) == "results/baselines/map-seed6/map-best/original"
    assert len(plan.maps) == 6


def test_maps_are_shared_by_what_they_depend_on(base):
    scenarios = {
        "paper": {},
        "rho": {"adaptation": {"length_scale": 0.4}},
        "gap": {"reality_gap": {"friction": 0.4}},
        "legs": {"damages": ["short-1"], "seeds": 2},
        "weights": {"fitness": {"w_distance": 0.8, "w_variance": 0.2}},
        "cm": {"fitness": {"length_unit": "cm"}},
        "budget": {"map_elites": {"checkpoint_every": 77}},
    }
    plan = study.plan(with_scenarios(base, scenarios))
    by_name = {s.name: s for s in plan.studies}
    paper = by_name["paper"].maps
    for name in ("rho", "gap", "legs", "budget"):
        assert by_name[name].maps == paper, name
    # The original fitness ignores the eq 7 weights, the modified one does not.
    assert by_name["weights"].maps[("original", 0)] == paper[("original", 0)]
    assert by_name["weights"].maps[("modified", 0)] != paper[("modified", 0)]
    # It scales with the length unit: its map, stored in metres, serves centimetres too.
    assert by_name["cm"].maps[("original", 0)] == paper[("original", 0)]
    assert by_name["cm"].maps[("modified", 0)] != paper[("modified", 0)]
    assert len(plan.maps) == 2 + 1 + 1
    assert paper[("original", 0)] == "original"  # the base's settings keep the plain name
    assert set(plan.maps["original"].studies) == {"paper", "rho", "gap", "legs", "weights", "cm", "budget"}
    assert plan.maps["original"].sections["fitness"]["length_unit"] == "m"
    assert plan.maps[by_name["weights"].maps[("original", 0)]].sections["fitness"]["w_distance"] == 0.6
    assert by_name["legs"].root == "results/scenarios/legs" and by_name["legs"].seeds == [0, 1]


def test_the_robustness_study_builds_65_maps():
    config = read_config(ROOT / "config" / "config.yaml")
    overrides = read_config(ROOT / "config" / "robustness.yaml")
    config.update(overrides)
    plan = study.plan(config)
    # 10 original maps (seeds 0-9: the metre and s = 24 points have ten, the placebo's second arm
    # is seeds 5-9); modified: 10 in metres, 10 at s = 24, and 5 each at dm, cm, mm, 3.16, 31.6,
    # weights 0.8 / 0.2 and no penalty.
    assert len(plan.studies) == 15 and len(plan.maps) == 65
    names = list(plan.maps)
    assert len(set(names)) == 65 and not any(n.endswith(".checkpoint") or "/" in n for n in names)
    assert sorted(spec.seed for spec in plan.maps.values() if spec.variant == "original") == list(range(10))
    seeds = {s.name: s.map_seeds for s in plan.studies}
    assert seeds["paper"] == seeds["unit-24"] == tuple(range(10)) and seeds["unit-dm"] == tuple(range(5))
    # The five modified maps paper shares with the settings scenarios are its first five.
    paper, rho = plan.study("results/scenarios/paper"), plan.study("results/scenarios/rho-0.4")
    assert all(paper.maps[("modified", seed)] == rho.maps[("modified", seed)] for seed in range(5))


def test_a_scenario_may_start_its_map_seeds_elsewhere(base):
    plan = study.plan(with_scenarios(base, {"a": {}, "b": {"map_seed": 3, "map_seeds": 2}}, map_seeds=2))
    a, b = plan.studies
    assert a.map_seeds == (0, 1) and b.map_seeds == (3, 4)
    assert {plan.maps[name].seed for name in b.maps.values()} == {3, 4}
    assert b.replicate(3) == "" and b.replicate(4) == "map-seed4/"


def test_a_placebo_adapts_its_second_arm_with_original_maps_of_other_seeds(base):
    plan = study.plan(
        with_scenarios(base, {"paper": {}, "placebo": {"placebo": {"map_seed": 5}}}, map_seeds=3)
    )
    paper, placebo = plan.studies
    assert placebo.placebo and not paper.placebo
    second = [plan.maps[placebo.maps[("modified", seed)]] for seed in placebo.map_seeds]
    assert [(spec.variant, spec.seed) for spec in second] == [
        ("original", 5),
        ("original", 6),
        ("original", 7),
    ]
    # Its first arm is paper's original arm: the same maps.
    assert all(placebo.maps[("original", s)] == paper.maps[("original", s)] for s in paper.map_seeds)
    assert len(plan.maps) == 3 + 3 + 3  # original 0-2, modified 0-2 (paper), original 5-7


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (
            {"placebo": {"map_seed": 1}},
            "the placebo's original maps (map seeds 1-3) overlap the first arm's (0-2)",
        ),
        ({"placebo": {"map_seed": -1}}, "placebo.map_seed must be an integer >= 0, got -1"),
        ({"placebo": {"map_seed": 2.5}}, "placebo.map_seed must be an integer >= 0, got 2.5"),
        ({"placebo": {"seed": 5}}, "placebo must be {map_seed: P}"),
        ({"placebo": 5}, "placebo must be {map_seed: P}"),
        ({"map_seed": -2}, "scenario 'a': map_seed must be an integer >= 0, got -2"),
        ({"map_seed": 1.5}, "scenario 'a': map_seed must be an integer >= 0, got 1.5"),
        ({"map_seeds": -1}, "scenario 'a': map_seeds must be an integer >= 1, got -1"),
        ({"map_seeds": True}, "scenario 'a': map_seeds must be an integer >= 1, got True"),
    ],
)
def test_bad_map_seed_settings_are_refused_naming_the_scenario(base, overrides, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        study.plan(with_scenarios(base, {"a": overrides}, map_seeds=3))


def test_maps_neither_shipped_nor_built_are_named_by_study_and_seed(base):
    plan = study.plan(with_scenarios(base, {"a": {}, "b": {"map_seeds": 3}}, map_seeds=2))
    shipped = {name for name, spec in plan.maps.items() if spec.seed < 2}
    words = study.unavailable_maps(plan, shipped, lambda spec: False)
    assert words == "b (map seeds 0-2) lacks modified seed 2, original seed 2"
    assert study.unavailable_maps(plan, shipped, lambda spec: spec.seed == 2) == ""


def test_map_names_are_pinned():
    # Shipped maps are found by these names: a change of the identity's hash would orphan them.
    from ite.qd.identity import MapIdentity
    from ite.settings import FitnessSettings, Settings

    assert MapIdentity.of(Settings(), "modified", 1).name() == "modified-seed1-d67268d6e1a04eb3"
    assert MapIdentity.of(Settings(), "original", 0).name() == "original-seed0-5497c6cac210056e"
    centimetres = Settings(fitness=FitnessSettings(length_unit="cm"))
    assert MapIdentity.of(centimetres, "modified", 0).name() == "modified-seed0-bce9437eebdfdd3d"
    assert MapIdentity.of(centimetres, "original", 3) == MapIdentity.of(Settings(), "original", 3)
    # The sweep's new points: a named unit and a number of units per metre.
    decimetres = Settings(fitness=FitnessSettings(length_unit="dm"))
    assert MapIdentity.of(decimetres, "modified", 0).name() == "modified-seed0-7941ad88b073d69b"
    half_decade = Settings(fitness=FitnessSettings(length_unit=3.16))
    assert MapIdentity.of(half_decade, "modified", 0).name() == "modified-seed0-371cc2f758ad3aa6"
    assert MapIdentity.of(Settings(fitness=FitnessSettings(length_unit=10)), "modified", 0).name() == (
        "modified-seed0-7941ad88b073d69b"
    )
    assert MapIdentity.of(Settings(), "original", 0).name(plain=True) == "original"


def test_map_names_are_deterministic_and_tell_identities_apart(base):
    settings = study.plan(base).studies[0].settings
    one = MapIdentity.of(settings, "modified", 1)
    assert one.name() == MapIdentity.from_dict(copy.deepcopy(one.as_dict())).name()
    assert one.name() != MapIdentity.of(settings, "modified", 2).name()
    assert one.name(plain=True) == "modified"


@pytest.mark.parametrize(
    ("scenarios", "message"),
    [
        ({"Bad_Name": {}}, "scenario name 'Bad_Name' must match"),
        ({"-x": {}}, "scenario name '-x' must match"),
        ({"a": {"variants": ["original"]}}, "scenario 'a' changes variants"),
        ({"a": {"colour": "red"}}, "scenario 'a' sets 'colour'"),
        ({"a": {"baselines": []}}, "scenario 'a' sets 'baselines'"),
        ({"a": {"simulation": {"timestep": 0.003}}}, "scenario 'a': simulation.timestep 0.003"),
        ({"a": {"adaptation": {"gp_units": "feet"}}}, "scenario 'a': adaptation.gp_units"),
        ({"a": {"damages": ["leg-9"]}}, "scenario 'a': unknown damage 'leg-9'"),
        ({"a": {"map_seeds": 0}}, "scenario 'a': map_seeds must be an integer >= 1"),
        ({"a": [1, 2]}, "scenario 'a' must be a mapping"),
        ({"a": {"fitness": 3}}, "scenario 'a': fitness must be a mapping"),
    ],
)
def test_bad_scenarios_are_refused_naming_them(base, scenarios, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(".", r"\.")):
        study.plan(with_scenarios(base, scenarios))


def test_a_scenario_without_overrides_may_be_written_empty(base):
    plan = study.plan(with_scenarios(base, {"paper": None, "again": {}}))
    assert [s.name for s in plan.studies] == ["paper", "again"] and len(plan.maps) == 2
