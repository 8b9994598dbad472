"""The config files, the schema and the settings module agree on every default."""

from pathlib import Path

import yaml

from ite.settings import Settings, load_settings

ROOT = Path(__file__).resolve().parents[2]


def schema_defaults(node):
    """The defaults a schema fills in; a key without one (fitness.function and its params) is left out."""
    if node.get("type") == "object" and "properties" in node:
        return {
            key: schema_defaults(child)
            for key, child in node["properties"].items()
            if "default" in child or "properties" in child
        }
    return node.get("default")


def test_schema_defaults_equal_the_settings_defaults():
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    defaults = schema_defaults(schema)
    # Settings.as_dict leaves out the fitness function's keys when none is set, as the schema does.
    for section, values in Settings().as_dict().items():
        assert defaults[section] == values, section


def test_main_config_is_the_papers_and_the_defaults():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert config == schema_defaults(schema)
    assert load_settings(ROOT / "config" / "config.yaml") == Settings()
    assert config["map_elites"]["evaluations"] == 300_000 and config["seeds"] == 10


def test_every_key_is_explained_in_the_config_readme():
    readme = (ROOT / "config" / "README.md").read_text()
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for key, value in config.items():
        assert f"`{key}`" in readme, key
        if isinstance(value, dict):
            for inner in value:
                assert f"`{inner}`" in readme, f"{key}.{inner}"


def test_smaller_configs_load_as_settings():
    for name in (
        "quick.yaml",
        "smoke.yaml",
        "robustness.yaml",
        "robustness-quick.yaml",
        "robustness-shared-maps.yaml",
        "robustness-units.yaml",
        "robustness-snapshot.yaml",
    ):
        load_settings(ROOT / "config" / name)


def test_the_quick_robustness_config_has_the_full_ones_scenarios():
    def settings(overrides):
        # What a scenario is, less its number of maps: each config runs at its own scale.
        return {key: value for key, value in (overrides or {}).items() if key != "map_seeds"}

    full = yaml.safe_load((ROOT / "config" / "robustness.yaml").read_text())
    quick = yaml.safe_load((ROOT / "config" / "robustness-quick.yaml").read_text())
    assert {name: settings(o) for name, o in full["scenarios"].items()} == quick["scenarios"]
    assert full["map_seeds"] == 5 and "map_elites" not in full  # the paper's 300,000 evaluations
    assert full["scenarios"]["paper"]["map_seeds"] == full["scenarios"]["unit-24"]["map_seeds"] == 10
    shared = yaml.safe_load((ROOT / "config" / "robustness-shared-maps.yaml").read_text())
    for name, overrides in shared["scenarios"].items():
        assert settings(full["scenarios"][name]) == overrides and "fitness" not in overrides, name
    units = yaml.safe_load((ROOT / "config" / "robustness-units.yaml").read_text())
    assert sorted(units["scenarios"]) == ["paper", "unit-cm"] and units["map_seeds"] == 5
    for name, overrides in units["scenarios"].items():
        assert settings(full["scenarios"][name]) == overrides, name
